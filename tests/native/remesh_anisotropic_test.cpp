#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "tessa/fitting_flips.h"
#include "tessa/io.h"
#include "tessa/polygon_edges.h"
#include "tessa/quad_dominant.h"
#include "tessa/quality.h"
#include "tessa/remesh.h"
#include "tessa/topology.h"
#include "test_support.h"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;

RemeshResult remesh(const Mesh& mesh, long long vertices, double anisotropy, int threads = 0, int lp = 0) {
  AnisotropicOptions options;
  options.vertices = vertices;
  options.anisotropy = anisotropy;
  options.threads = threads;
  options.lp = lp;
  Progress progress;
  return remesh_anisotropic(mesh, options, progress);
}

void expect_closed_manifold(const QualityReport& q, int genus) {
  EXPECT_EQ(q.nonmanifold_edges, 0);
  EXPECT_EQ(q.boundary_loops, 0);
  EXPECT_EQ(q.components, 1);
  ASSERT_TRUE(q.genus.has_value());
  EXPECT_EQ(*q.genus, genus);
}

// A torus with a thin tube: the surface bends fast around the tube and slowly along it.
Mesh thin_torus() {
  return test::grid(160, 24, true, true, [](double u, double v) {
    const double a = 2 * kPi * u, b = 2 * kPi * v, r = 0.15;
    return Eigen::Vector3d((1 + r * std::cos(b)) * std::cos(a), (1 + r * std::cos(b)) * std::sin(a), r * std::sin(b));
  });
}

// Umbilic everywhere: Lp-CVT's metrics come from the curvature field's arbitrary frames.
TEST(RemeshAnisotropic, SphereKeepsTopologyAndShape) {
  const Mesh sphere = test::icosphere(4);
  for (const int lp : {0, 6}) {
    const RemeshResult result = remesh(sphere, 800, 0.05, 0, lp);
    ASSERT_TRUE(result.mesh.V.allFinite());
    const QualityReport q = test::quality_of(result.mesh);
    EXPECT_NEAR(double(q.vertices), 800.0, 40.0) << "lp " << lp;
    expect_closed_manifold(q, 0);
    // On the sphere but for the fit to the surface, which moves them out by less than the chordal
    // error of edges this long (about 0.13: h²/4 = 4e-3).
    for (Eigen::Index v = 0; v < result.mesh.V.rows(); ++v) EXPECT_NEAR(result.mesh.V.row(v).norm(), 1.0, 4e-3);
  }
}

TEST(RemeshAnisotropic, ThinTorusIsCloserThanIsotropicAtTheSameCount) {
  const Mesh torus = thin_torus();
  const RemeshResult anisotropic = remesh(torus, 600, 0.1);
  IsotropicOptions iso;
  iso.vertices = 600;
  Progress progress;
  const RemeshResult isotropic = remesh_isotropic(torus, iso, progress);
  const QualityReport a = test::quality_of(anisotropic.mesh, &torus), i = test::quality_of(isotropic.mesh, &torus);
  expect_closed_manifold(a, 1);
  EXPECT_NEAR(double(a.vertices), double(i.vertices), 0.05 * double(i.vertices));
  EXPECT_LT(*a.hausdorff_pct_diag, 0.8 * *i.hausdorff_pct_diag);
}

// A thin open tube (radius 3% of its length): the lift stretches it around, where its normals turn,
// by 1.7 times, and not along it. The seeds of its two rims are spaced along the surface; spaced by
// the lift's edge length, as they were, each rim had 10 of them at 1,000 vertices, whose chords cut
// 0.15% of the diagonal inside the circle; 13 now, 0.09%.
TEST(RemeshAnisotropic, ThinTubeRimsAreAsFineAsTheSurface) {
  const double r = 0.03;
  const Mesh tube = test::grid(64, 400, true, false, [&](double u, double v) {
    return Eigen::Vector3d(r * std::cos(2 * kPi * u), r * std::sin(2 * kPi * u), v);
  });
  const Mesh out = remesh(tube, 1000, 0.04).mesh;
  const QualityReport q = test::quality_of(out, &tube);
  EXPECT_EQ(q.components, 1);
  EXPECT_EQ(q.boundary_loops, 2);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  const std::vector<int> partner = edge_partners(triangle_edges(out.F, out.V.rows()));
  const long long rim_edges = std::count(partner.begin(), partner.end(), -1);
  EXPECT_GE(rim_edges, 2 * 12);
  EXPECT_LT(*q.hausdorff_pct_diag, 0.12);
}

TEST(RemeshAnisotropic, FlatSquareKeepsBoundaryAndCornersWithoutNaN) {
  const Mesh square = test::unit_square_grid(40);
  const RemeshResult result = remesh(square, 500, 0.1);
  ASSERT_TRUE(result.mesh.V.allFinite());
  const QualityReport q = test::quality_of(result.mesh, &square);
  EXPECT_EQ(q.boundary_loops, 1);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  EXPECT_EQ(q.components, 1);
  // A flat surface lifts to a flat sheet: the cells are isotropic and the triangles good.
  EXPECT_GE(q.q_mean, 0.85);
  for (const auto& corner : std::vector<Eigen::Vector2d>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
    double nearest = 1;
    for (Eigen::Index v = 0; v < result.mesh.V.rows(); ++v)
      nearest = std::min(nearest, (result.mesh.V.row(v).head<2>().transpose() - corner).norm());
    EXPECT_LT(nearest, 1e-12) << "corner " << corner.transpose() << " is not a vertex";
  }
}

TEST(RemeshAnisotropic, BoxKeepsItsCreasesCrisp) {
  const Mesh box = test::slab_with_holes(0);
  const RemeshResult result = remesh(box, 800, 0.05);
  const QualityReport q = test::quality_of(result.mesh, &box);
  expect_closed_manifold(q, 0);
  EXPECT_LT(*q.hausdorff_pct_diag, 1e-6);
}

// The normals jump across a crease: were the lift to sweep through them over the faces beside it,
// those faces would draw seeds from everywhere else and the count would fall short once the ones
// on the crease are dropped.
TEST(RemeshAnisotropic, CreasesDoNotDrawTheSeeds) {
  const Mesh slab = test::slab_with_holes(2);
  const RemeshResult result = remesh(slab, 3000, 0.1);
  const QualityReport q = test::quality_of(result.mesh, &slab);
  EXPECT_NEAR(double(q.vertices), 3000.0, 150.0);
  EXPECT_LT(*q.hausdorff_pct_diag, 1e-6);  // every vertex on the slab's faces, no face across a crease
  EXPECT_EQ(q.nonmanifold_edges, 0);
  ASSERT_TRUE(q.genus.has_value());
  EXPECT_EQ(*q.genus, 2);
}

TEST(RemeshAnisotropic, TorusWithHolesAndTwoComponents) {
  const Mesh parts = test::disjoint_union({test::slab_with_holes(2), test::translated(test::icosphere(3), {0, 0, 6})});
  const QualityReport q = test::quality_of(remesh(parts, 1500, 0.05).mesh);
  EXPECT_EQ(q.components, 2);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  EXPECT_EQ(q.boundary_loops, 0);
  ASSERT_TRUE(q.genus.has_value());
  EXPECT_EQ(*q.genus, 2);  // genus summed over the components
}

// Suzanne's eyes sit in her head's sockets; the lift splits the sheet at their pupils, where the
// normals turn fast, into small closed bubbles (12 and 9 vertices at 5,000, 15 at 8,000), which go:
// she keeps her head and two eyes, each with its open rim, and her socket loops.
TEST(RemeshAnisotropic, SuzanneKeepsHerPartsInTheLift) {
  TESSA_SHARED_MESH_OR_SKIP(path, "suzanne.obj");
  const Mesh suzanne = read_mesh(path);
  for (const long long vertices : {2000, 5000}) {
    const RemeshResult result = remesh(suzanne, vertices, 0.04);
    const QualityReport q = test::quality_of(result.mesh);
    EXPECT_TRUE(result.topology_kept) << vertices;
    EXPECT_EQ(result.refinements, 0) << vertices;
    EXPECT_EQ(q.components, 3) << vertices;
    EXPECT_EQ(q.boundary_loops, 4) << vertices;
    EXPECT_EQ(q.nonmanifold_edges, 0) << vertices;
  }
}

// Pairs of faces across an edge that fold back onto each other (bending by more than 150°).
int folded_edges(const Mesh& m) {
  const std::vector<int> partner = edge_partners(triangle_edges(m.F, m.V.rows()));
  auto normal = [&](int f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    return Eigen::Vector3d((b - a).cross(c - a).normalized());
  };
  int folds = 0;
  for (int c = 0; c < int(partner.size()); ++c)
    if (partner[size_t(c)] > c && normal(c / 3).dot(normal(partner[size_t(c)] / 3)) < std::cos(150.0 * M_PI / 180.0))
      ++folds;
  return folds;
}

// Fandisk has no edge that bends by more than 150°. Where a row of the lift's seeds had faces on
// neither side, the gap filling closed each side with flat triangles between the seeds' copies,
// folded onto the others: 16 such edges at 2,000 vertices, 0.54% from the input where it is 0.33%
// elsewhere. The copies now close the gap themselves.
TEST(RemeshAnisotropic, FandiskComesOutWithoutFolds) {
  TESSA_SHARED_MESH_OR_SKIP(path, "fandisk.off");
  const Mesh fandisk = read_mesh(path);
  ASSERT_EQ(folded_edges(fandisk), 0);
  const Mesh out = remesh(fandisk, 2000, 0.04).mesh;
  EXPECT_EQ(folded_edges(out), 0);
  EXPECT_LT(*test::quality_of(out, &fandisk).hausdorff_pct_diag, 0.4);
}

// A corner of the bunny's ragged base rim, lifted apart from the normals around it, had a cell with
// no triangle in the dual at 2,000 vertices: the rim's edge skipped it, a chord 3.6% of the diagonal
// long, 1.2% off the input where the rest is within 0.76%. Such a seed goes back on that edge.
TEST(RemeshAnisotropic, BunnyRimKeepsItsCornersInTheLift) {
  TESSA_SHARED_MESH_OR_SKIP(path, "stanford-bunny.obj");
  const Mesh bunny = read_mesh(path);
  const RemeshResult result = remesh(bunny, 2000, 0.04);
  const QualityReport q = test::quality_of(result.mesh, &bunny);
  EXPECT_TRUE(result.topology_kept);
  EXPECT_EQ(q.boundary_loops, 5);
  EXPECT_LT(*q.hausdorff_pct_diag, 0.9);
}

TEST(RemeshAnisotropic, SharedMeshesKeepTheirTopology) {
  for (const std::string name : {"3holes.off", "camelhead.off", "fandisk.off", "bunny.off", "spot.obj"}) {
    const std::string path = test::shared_mesh_path(name);
    if (path.empty()) GTEST_SKIP() << "needs the shared test meshes from " TESSA_SHARED_MESHES ", absent in a fresh clone";
    const Mesh input = read_mesh(path);
    const QualityReport before = test::quality_of(input);
    for (const int lp : {0, 6}) {
      const QualityReport after = test::quality_of(remesh(input, 3000, 0.04, 0, lp).mesh, &input);
      EXPECT_NEAR(double(after.vertices), 3000.0, 240.0) << name << " lp " << lp;
      EXPECT_EQ(after.nonmanifold_edges, 0) << name << " lp " << lp;
      EXPECT_EQ(after.boundary_loops, before.boundary_loops) << name << " lp " << lp;
      EXPECT_EQ(after.components, before.components) << name << " lp " << lp;
      EXPECT_EQ(after.genus, before.genus) << name << " lp " << lp;
      EXPECT_LT(*after.hausdorff_pct_diag, 1.0) << name << " lp " << lp;
    }
  }
}

TEST(RemeshAnisotropic, SameResultWhateverTheThreads) {
  const Mesh sphere = test::icosphere(3);
  for (const int lp : {0, 6}) {
    const RemeshResult one = remesh(sphere, 300, 0.05, 1, lp), two = remesh(sphere, 300, 0.05, 2, lp);
    EXPECT_TRUE(one.mesh.V == two.mesh.V) << "lp " << lp;
    EXPECT_TRUE(one.mesh.F == two.mesh.F) << "lp " << lp;
  }
}

TEST(RemeshAnisotropic, RejectsBadOptions) {
  const Mesh sphere = test::icosphere(2);
  test::expect_input_error([&] { remesh(sphere, 100, -1); }, "anisotropy");
  test::expect_input_error([&] { remesh(sphere, 100, 1e6); }, "anisotropy");
  test::expect_input_error([&] { remesh(sphere, 100, std::numeric_limits<double>::quiet_NaN()); }, "anisotropy");
  test::expect_input_error([&] { remesh(sphere, 0, 0.05); }, "vertex count or edge length");
  test::expect_input_error([&] { remesh(test::three_page_book(), 100, 0.05); }, "non-manifold");
  for (const int lp : {-2, 1, 3, 10}) test::expect_input_error([&] { remesh(sphere, 100, 0.05, 0, lp); }, "the Lp exponent");
  AnisotropicOptions options;
  options.vertices = 100;
  options.curvature_radius = -1;
  Progress progress;
  test::expect_input_error([&] { remesh_anisotropic(sphere, options, progress); }, "curvature_radius");
}

// The largest deviation from 90° of the corner angles of the quads, measured here.
double quad_angle_deviation(const Eigen::MatrixXd& V, const QuadDominantFaces& faces) {
  double worst = 0;
  for (Eigen::Index p = 0, c = 0; p < faces.polygon_sizes.size(); c += faces.polygon_sizes[p++]) {
    if (faces.polygon_sizes[p] != 4) continue;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d here = V.row(faces.corner_vertices[c + k]).transpose();
      const Eigen::Vector3d next = V.row(faces.corner_vertices[c + (k + 1) % 4]).transpose();
      const Eigen::Vector3d previous = V.row(faces.corner_vertices[c + (k + 3) % 4]).transpose();
      const double angle = std::acos((next - here).normalized().dot((previous - here).normalized())) * 180 / kPi;
      worst = std::max(worst, std::abs(angle - 90));
    }
  }
  return worst;
}

TEST(QuadDominant, GridOfSplitSquaresBecomesAllQuads) {
  const Mesh square = test::unit_square_grid(10);
  const QuadDominantFaces q = pair_triangles(square.V, square.F, {});
  EXPECT_EQ(q.quads, 100);
  EXPECT_EQ(q.triangles, 0);
  EXPECT_NEAR(q.quad_area_fraction, 1.0, 1e-12);
  EXPECT_LT(q.max_angle_deviation, 1e-9);
  EXPECT_EQ(q.corner_vertices.size(), 400);
  // Each quad turns like its triangles (counter-clockwise seen from +z).
  for (Eigen::Index p = 0; p < 100; ++p) {
    const Eigen::Vector3d a = square.V.row(q.corner_vertices[4 * p]), b = square.V.row(q.corner_vertices[4 * p + 1]),
                          c = square.V.row(q.corner_vertices[4 * p + 2]);
    EXPECT_GT((b - a).cross(c - b).z(), 0);
  }
}

TEST(QuadDominant, SmoothingSquaresAJitteredGrid) {
  // The quads of a 10×10 grid with their interior corners moved by up to a third of a side: the
  // relaxation brings back the squares; the border stays, fixed or not, and so do fixed vertices.
  const Mesh square = test::unit_square_grid(10);
  const QuadDominantFaces quads = pair_triangles(square.V, square.F, {});
  ASSERT_EQ(quads.quads, 100);
  Eigen::MatrixXd V = square.V;
  std::vector<char> fixed(size_t(V.rows()), 0);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const double x = V(v, 0), y = V(v, 1);
    if (x < 1e-9 || y < 1e-9 || x > 1 - 1e-9 || y > 1 - 1e-9) continue;
    V(v, 0) += 0.033 * std::sin(37.0 * double(v));
    V(v, 1) += 0.033 * std::cos(53.0 * double(v));
  }
  const Eigen::MatrixXd jittered = V;
  EXPECT_GT(quad_angle_deviation(V, quads), 20);
  auto onto_plane = [](int, const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), p.y(), 0); };
  smooth_polygons(V, quads, fixed, onto_plane, 100, 25);
  EXPECT_LT(quad_angle_deviation(V, quads), 0.5);
  EXPECT_EQ(V.col(2).cwiseAbs().maxCoeff(), 0);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const double x = square.V(v, 0), y = square.V(v, 1);
    if (x < 1e-9 || y < 1e-9 || x > 1 - 1e-9 || y > 1 - 1e-9) EXPECT_EQ(V.row(v), square.V.row(v));
  }
  // A fixed vertex stays where it is, off the grid.
  V = jittered;
  const Eigen::Index middle = V.rows() / 2;
  fixed[size_t(middle)] = 1;
  smooth_polygons(V, quads, fixed, onto_plane, 100, 25);
  EXPECT_EQ(V.row(middle), jittered.row(middle));
  EXPECT_GT((jittered.row(middle) - square.V.row(middle)).norm(), 0.01);
}

TEST(QuadDominant, RhombiOfEquilateralTrianglesAndCreasesStayTriangles) {
  // Equilateral pairs make 60°/120° rhombi, 30° away from square.
  const Mesh strip = test::mesh_of({{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(0.75), 0}, {1.5, std::sqrt(0.75), 0}},
                                   {{0, 1, 2}, {2, 1, 3}});
  QuadDominantOptions options;
  options.max_angle_deviation = 25;
  EXPECT_EQ(pair_triangles(strip.V, strip.F, {}, options).quads, 0);
  options.max_angle_deviation = 35;
  EXPECT_EQ(pair_triangles(strip.V, strip.F, {}, options).quads, 1);
  // Two right triangles folded by 90° along their shared diagonal.
  const Mesh fold = test::mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}}, {{0, 1, 2}, {2, 1, 3}});
  EXPECT_EQ(pair_triangles(fold.V, fold.F, {}).quads, 0);
}

// Lp-CVT's cells, squares along the principal directions when not stretched, pair into more quads,
// and the relaxation of their quads makes most of them pass a bound of 25° (84% of the area without it).
class QuadDominantTorus : public testing::TestWithParam<std::tuple<int, double, double, double>> {};

TEST_P(QuadDominantTorus, IsAManifoldOfSquarishQuads) {
  const auto [lp, anisotropy, max_angle, min_quad_area] = GetParam();
  const Mesh torus = test::torus(96, 32);
  AnisotropicOptions options;
  options.vertices = 1500;
  options.anisotropy = anisotropy;
  options.lp = lp;
  options.quads = true;
  options.quad_options.max_angle_deviation = max_angle;
  Progress progress;
  const RemeshResult result = remesh_anisotropic(torus, options, progress);
  const QuadDominantFaces& q = result.polygons;
  EXPECT_EQ(q.quads + q.triangles, q.polygon_sizes.size());
  EXPECT_EQ(2 * q.quads + q.triangles, result.mesh.F.rows());
  EXPECT_GT(q.quad_area_fraction, min_quad_area);
  EXPECT_LE(quad_angle_deviation(result.mesh.V, q), max_angle + 1e-9);
  // Closed and manifold as polygons: every edge has two polygons, each using it once each way.
  const PolygonEdges edges = polygon_edges(q.corner_vertices, q.polygon_sizes, result.mesh.V.rows());
  std::vector<int> uses(size_t(edges.E.rows()), 0);
  for (Eigen::Index c = 0; c < edges.corner_edge.size(); ++c) ++uses[size_t(edges.corner_edge[c])];
  for (int u : uses) EXPECT_EQ(u, 2);
  // Euler characteristic of a torus.
  EXPECT_EQ(result.mesh.V.rows() - edges.E.rows() + q.polygon_sizes.size(), 0);
}

INSTANTIATE_TEST_SUITE_P(RemeshAnisotropic, QuadDominantTorus,
                         testing::Values(std::make_tuple(0, 0.04, 40.0, 0.6), std::make_tuple(6, 0.0, 40.0, 0.85),
                                         std::make_tuple(6, 0.0, 25.0, 0.9)));

// Mean deviation of the quads' edges from the nearer of the directions `angle` and angle + 90° (in
// the XY plane), in degrees.
double quad_edge_deviation(const Eigen::MatrixXd& V, const QuadDominantFaces& faces, double angle) {
  double sum = 0;
  int count = 0;
  for (Eigen::Index p = 0, c = 0; p < faces.polygon_sizes.size(); c += faces.polygon_sizes[p++]) {
    if (faces.polygon_sizes[p] != 4) continue;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d e = V.row(faces.corner_vertices[c + (k + 1) % 4]) - V.row(faces.corner_vertices[c + k]);
      const double turn = std::atan2(e.y(), e.x()) * 180 / kPi - angle;
      sum += std::abs(std::fmod(std::fmod(turn + 45, 90) + 90, 90) - 45);
      ++count;
    }
  }
  return count ? sum / count : 90;
}

TEST(RemeshAnisotropic, LpQuadsFollowAGivenField) {
  const Mesh square = test::unit_square_grid(40);
  for (const double angle : {0.0, 30.0}) {
    AnisotropicOptions options;
    options.vertices = 800;
    options.anisotropy = 0;
    options.lp = 6;
    options.quads = true;
    const Eigen::RowVector3d direction(std::cos(angle * kPi / 180), std::sin(angle * kPi / 180), 0);
    options.field = direction.replicate(square.F.rows(), 1);
    Progress progress;
    const RemeshResult result = remesh_anisotropic(square, options, progress);
    EXPECT_GT(result.polygons.quad_area_fraction, 0.8) << angle;
    EXPECT_LT(quad_edge_deviation(result.mesh.V, result.polygons, angle), 12) << angle;
  }
  AnisotropicOptions options;
  options.vertices = 100;
  options.field = Eigen::MatrixXd::Zero(square.F.rows(), 3);
  Progress progress;
  test::expect_input_error([&] { remesh_anisotropic(square, options, progress); }, "needs Lp-CVT");
  options.lp = 6;
  options.field.conservativeResize(3, 3);
  test::expect_input_error([&] { remesh_anisotropic(square, options, progress); }, "one 3D direction per face");
}

// A rhombus on a cylinder of radius 1 around z: the diagonal across the bend cuts inside, the one
// along the axis lies on the surface, so the flip goes that way unless the edge is locked.
TEST(FittingFlips, EdgesTurnAlongTheFlatDirection) {
  const double a = 0.3;
  const Mesh rhombus = test::mesh_of({{std::cos(a), -std::sin(a), 0}, {std::cos(a), std::sin(a), 0}, {1, 0, -0.3}, {1, 0, 0.3}},
                                     {{0, 1, 3}, {1, 0, 2}});
  auto distance = [](const Eigen::Vector3d& p, int, int) { return std::abs(p.head<2>().norm() - 1); };
  Eigen::MatrixXi F = rhombus.F;
  EXPECT_EQ(flip_towards_surface(rhombus.V, F, distance, [](int, int) { return false; }), 1);
  const auto has_edge = [&](int x, int y) {
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        if ((F(f, k) == x && F(f, (k + 1) % 3) == y) || (F(f, k) == y && F(f, (k + 1) % 3) == x)) return true;
    return false;
  };
  EXPECT_TRUE(has_edge(2, 3));
  EXPECT_FALSE(has_edge(0, 1));
  F = rhombus.F;
  EXPECT_EQ(flip_towards_surface(rhombus.V, F, distance, [](int x, int y) { return std::min(x, y) == 0 && std::max(x, y) == 1; }), 0);
  // On a plane both diagonals lie on the surface: nothing to gain.
  const Mesh square = test::unit_square_grid(4);
  F = square.F;
  auto plane = [](const Eigen::Vector3d& p, int, int) { return std::abs(p.z()); };
  EXPECT_EQ(flip_towards_surface(square.V, F, plane, [](int, int) { return false; }), 0);
}

}  // namespace
}  // namespace tessa
