#include "tessa/remesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <tuple>
#include <vector>

#include "tessa/features.h"
#include "tessa/io.h"
#include "tessa/quality.h"
#include "tessa/closest_point.h"
#include "tessa/topology.h"
#include "test_support.h"

namespace tessa {
namespace {

RemeshResult remesh(const Mesh& mesh, long long vertices, int threads = 0, unsigned seed = 1) {
  IsotropicOptions options;
  options.vertices = vertices;
  options.threads = threads;
  options.seed = seed;
  Progress progress;
  return remesh_isotropic(mesh, options, progress);
}

// At each count, the remeshed `input` keeps its genus-0 parts and their boundary loops without
// raising the count.
void expect_kept_at_first_try(const Mesh& input, std::initializer_list<long long> counts, long long components,
                              long long boundary_loops, double min_angle_deg = 0) {
  for (const long long vertices : counts) {
    const RemeshResult result = remesh(input, vertices);
    const QualityReport q = test::quality_of(result.mesh);
    EXPECT_TRUE(result.topology_kept) << vertices;
    EXPECT_EQ(result.refinements, 0) << vertices;
    EXPECT_EQ(q.components, components) << vertices;
    EXPECT_EQ(q.boundary_loops, boundary_loops) << vertices;
    EXPECT_EQ(q.genus, 0) << vertices;
    EXPECT_GE(q.min_angle_deg, min_angle_deg) << vertices;
  }
}

TEST(Remesh, SphereKeepsTopologyAndShape) {
  const Mesh sphere = test::icosphere(4);
  const RemeshResult result = remesh(sphere, 1000);
  const QualityReport q = test::quality_of(result.mesh);
  EXPECT_NEAR(double(q.vertices), 1000.0, 30.0);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  EXPECT_EQ(q.boundary_loops, 0);
  EXPECT_EQ(q.components, 1);
  ASSERT_TRUE(q.genus.has_value());
  EXPECT_EQ(*q.genus, 0);
  EXPECT_GE(q.q_mean, 0.92);
  EXPECT_GE(q.min_angle_deg, 25.0);
  EXPECT_EQ(q.pct_angles_below_30, 0.0);
  // The fit moves the vertices off the sphere by up to the chordal error of the triangles: 2.4e-3 at
  // the centre of one with 0.12-long edges (1,000 vertices).
  for (Eigen::Index v = 0; v < result.mesh.V.rows(); ++v) EXPECT_NEAR(result.mesh.V.row(v).norm(), 1.0, 2.5e-3);
}

// The fit to the surface moves the vertices of the same triangles off the input, which brings the
// mesh nearer to it; without it they are on the input.
TEST(Remesh, FitComesNearerThanVerticesOnTheSurface) {
  const Mesh sphere = test::icosphere(4);
  IsotropicOptions options;
  options.vertices = 1000;
  Progress progress;
  const RemeshResult fitted = remesh_isotropic(sphere, options, progress);
  options.fit = false;
  const RemeshResult on_surface = remesh_isotropic(sphere, options, progress);
  ASSERT_EQ(fitted.mesh.F, on_surface.mesh.F);
  const ClosestPoint input(sphere.V, sphere.F);
  double off = 0;
  for (Eigen::Index v = 0; v < on_surface.mesh.V.rows(); ++v)
    off = std::max(off, std::sqrt(input.squared_distance(on_surface.mesh.V.row(v).transpose())));
  EXPECT_LT(off, 1e-9);
  const QualityReport q_fitted = test::quality_of(fitted.mesh, &sphere), q_on = test::quality_of(on_surface.mesh, &sphere);
  EXPECT_LT(*q_fitted.hausdorff_pct_diag, 0.75 * *q_on.hausdorff_pct_diag);
  EXPECT_EQ(q_fitted.pct_angles_below_30, 0.0);
  EXPECT_GE(q_fitted.q_mean, q_on.q_mean - 0.002);
}

TEST(Remesh, TorusKeepsGenusOne) {
  const Mesh torus = test::torus(96, 32);
  const QualityReport q = test::quality_of(remesh(torus, 1500).mesh);
  ASSERT_TRUE(q.genus.has_value());
  EXPECT_EQ(*q.genus, 1);
  EXPECT_EQ(q.components, 1);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  EXPECT_GE(q.q_mean, 0.9);
}

TEST(Remesh, TooFewVerticesForATorusAreRaisedUntilItKeepsItsHandle) {
  const Mesh torus = test::torus(48, 24);
  const RemeshResult enough = remesh(torus, 300);
  EXPECT_EQ(enough.refinements, 0);
  for (const long long vertices : {8, 12, 20}) {
    const RemeshResult result = remesh(torus, vertices);
    const QualityReport q = test::quality_of(result.mesh);
    ASSERT_TRUE(q.genus.has_value()) << vertices;
    EXPECT_EQ(*q.genus, 1) << vertices;
    EXPECT_EQ(q.components, 1) << vertices;
    EXPECT_GE(result.refinements, 1) << vertices;
    EXPECT_TRUE(result.topology_kept) << vertices;
    EXPECT_LE(q.vertices, vertices << result.refinements << 1) << vertices;
  }
}

// A part set into a socket of another, like an eye in a head: the band's rim runs at 1/20 of the
// socket's radius from the socket's edge, closer than an output edge, on another sheet.
TEST(Remesh, ANestedPartKeepsItsRimNextToTheSocket) {
  const Mesh socket = test::annulus(64, 8);  // radii 1 to 2
  const Mesh band = test::grid(64, 8, true, false, [](double u, double v) {
    const double a = 2 * M_PI * u, t = 1.2 * v;  // from the rim down a sphere of radius 0.95
    return Eigen::Vector3d(0.95 * std::cos(t) * std::cos(a), 0.95 * std::cos(t) * std::sin(a), -0.95 * std::sin(t));
  });
  expect_kept_at_first_try(test::disjoint_union({socket, band}), {600, 1200, 2400}, 2, 4);
}

// Two spheres sharing one vertex: the input's faces meet there in two fans, and the remeshed
// spheres come apart, which is the topology to keep.
TEST(Remesh, SpheresTouchingAtAVertexComeApart) {
  const Mesh sphere = test::icosphere(3);
  const Eigen::Vector3d touching = sphere.V.row(0);  // -touching is a vertex too
  const Mesh input = test::disjoint_union({sphere, test::translated(sphere, 2 * touching)});
  const RemeshResult result = remesh(input, 1200);
  const QualityReport q = test::quality_of(result.mesh);
  EXPECT_TRUE(result.topology_kept);
  EXPECT_EQ(result.refinements, 0);
  EXPECT_EQ(q.components, 2);
  EXPECT_EQ(q.boundary_loops, 0);
  EXPECT_EQ(q.genus, 0);
}

TEST(Remesh, SquareKeepsItsBoundaryAndCorners) {
  const Mesh square = test::unit_square_grid(40);
  const RemeshResult result = remesh(square, 600);
  const QualityReport q = test::quality_of(result.mesh);
  EXPECT_EQ(q.boundary_loops, 1);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  EXPECT_GE(q.q_mean, 0.9);
  for (const auto& corner : std::vector<Eigen::Vector2d>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
    double nearest = 1;
    for (Eigen::Index v = 0; v < result.mesh.V.rows(); ++v)
      nearest = std::min(nearest, (result.mesh.V.row(v).head<2>().transpose() - corner).norm());
    EXPECT_LT(nearest, 1e-12) << "corner " << corner.transpose() << " is not a vertex";
  }
  // Every boundary vertex is on the square's boundary.
  for (const auto& loop : boundary_loops(result.mesh.F))
    for (int v : loop) {
      const double x = result.mesh.V(v, 0), y = result.mesh.V(v, 1);
      EXPECT_LT(std::min({x, 1 - x, y, 1 - y}), 1e-12);
    }
}

// A plate with a groove narrower than the spacing: its two creases end on each rim 0.6 of the
// spacing apart, too close for both corners to keep their seeds. The one that gave way cut the rim
// in two there, and the rim's edge skipped the seeds of the short piece between the corners: 1.38
// times the median rim edge at 400 vertices. The rim is seeded through it instead.
TEST(Remesh, GrooveEndsKeepTheRimEven) {
  const double width = 0.015;
  const Mesh plate = test::grid(200, 100, false, false, [&](double u, double v) {
    return Eigen::Vector3d(u, v, 1.5 * width * std::clamp((u - 0.5) / width, 0.0, 1.0));
  });
  const Mesh out = remesh(plate, 400).mesh;
  const QualityReport q = test::quality_of(out);
  EXPECT_EQ(q.boundary_loops, 1);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  std::vector<double> rim;
  for (const auto& loop : boundary_loops(out.F))
    for (size_t k = 0; k < loop.size(); ++k) rim.push_back((out.V.row(loop[k]) - out.V.row(loop[(k + 1) % loop.size()])).norm());
  std::sort(rim.begin(), rim.end());
  EXPECT_LT(rim.back(), 1.15 * rim[rim.size() / 2]);
}

// A box: its creases must come out crisp, every triangle flat on one of the box's faces.
TEST(Remesh, BoxKeepsItsCreasesCrisp) {
  const Mesh box = test::slab_with_holes(0);
  const Eigen::RowVector3d lo = box.V.colwise().minCoeff(), hi = box.V.colwise().maxCoeff();
  const RemeshResult result = remesh(box, 800);
  const QualityReport q = test::quality_of(result.mesh, &box);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  ASSERT_TRUE(q.genus.has_value());
  EXPECT_EQ(*q.genus, 0);
  EXPECT_LT(*q.hausdorff_pct_diag, 1e-6);
  auto on = [&](Eigen::Index v, int axis, double value) { return std::abs(result.mesh.V(v, axis) - value) < 1e-9; };
  for (Eigen::Index f = 0; f < result.mesh.F.rows(); ++f) {
    bool flat = false;
    for (int axis = 0; axis < 3 && !flat; ++axis)
      for (const double value : {lo[axis], hi[axis]})
        flat = flat || (on(result.mesh.F(f, 0), axis, value) && on(result.mesh.F(f, 1), axis, value) &&
                        on(result.mesh.F(f, 2), axis, value));
    EXPECT_TRUE(flat) << "face " << f << " cuts across a crease";
  }
}

TEST(Remesh, SameSeedSameResultWhateverTheThreads) {
  const Mesh sphere = test::icosphere(3);
  const RemeshResult one = remesh(sphere, 300, 1), two = remesh(sphere, 300, 2), again = remesh(sphere, 300, 2);
  EXPECT_TRUE(one.mesh.V == two.mesh.V);
  EXPECT_TRUE(one.mesh.F == two.mesh.F);
  EXPECT_TRUE(two.mesh.V == again.mesh.V);
  const RemeshResult other = remesh(sphere, 300, 2, 7);
  EXPECT_FALSE(other.mesh.V.rows() == one.mesh.V.rows() && other.mesh.V == one.mesh.V);
}

TEST(Remesh, CleansDuplicateVerticesAndDegenerateFaces) {
  Mesh sphere = test::icosphere(3);
  // A duplicate of vertex 0 used by one face, and a zero-area face.
  sphere.V.conservativeResize(sphere.V.rows() + 1, 3);
  sphere.V.row(sphere.V.rows() - 1) = sphere.V.row(0);
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (sphere.F(f, k) == 0 && f % 2 == 0) sphere.F(f, k) = int(sphere.V.rows() - 1);
  sphere.F.conservativeResize(sphere.F.rows() + 1, 3);
  sphere.F.row(sphere.F.rows() - 1) << 1, 1, 2;
  const RemeshResult result = remesh(sphere, 300);
  const QualityReport q = test::quality_of(result.mesh);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  ASSERT_TRUE(q.genus.has_value());
  EXPECT_EQ(*q.genus, 0);
  // Compared with the cleaned input (closed), not the raw one (holed at the duplicate).
  EXPECT_TRUE(result.topology_kept);
  EXPECT_EQ(result.refinements, 0);
}

TEST(Remesh, RejectsWhatItCannotDo) {
  IsotropicOptions options;
  Progress progress;
  const Mesh sphere = test::icosphere(2);
  options.vertices = 0;
  test::expect_input_error([&] { remesh_isotropic(sphere, options, progress); }, "vertex count or edge length");
  options.vertices = 2;
  test::expect_input_error([&] { remesh_isotropic(sphere, options, progress); }, "at least 4");
  options.vertices = 1'000'000'000;
  test::expect_input_error([&] { remesh_isotropic(sphere, options, progress); }, "memory");
  options.vertices = 100;
  test::expect_input_error([&] { remesh_isotropic(test::three_page_book(), options, progress); }, "non-manifold");
  Mesh broken = sphere;
  broken.V(3, 1) = std::nan("");
  test::expect_input_error([&] { remesh_isotropic(broken, options, progress); }, "non-finite");
  options.adaptivity = 2;
  test::expect_input_error([&] { remesh_isotropic(sphere, options, progress); }, "adaptivity");
}

TEST(Remesh, CancelStops) {
  IsotropicOptions options;
  options.vertices = 500;
  Progress progress([](double fraction) { return fraction < 0.3; });
  EXPECT_THROW(remesh_isotropic(test::icosphere(4), options, progress), Cancelled);
}

TEST(Features, BoxHasTwelveCreasesAndEightCorners) {
  const Mesh box = test::slab_with_holes(0);
  FeatureOptions options;
  options.resolution = 0.25;
  const FeatureCurves curves = detect_features(box.V, box.F, Eigen::MatrixX2i(0, 2), options);
  EXPECT_EQ(curves.corners.size(), 8u);
  EXPECT_EQ(curves.chains.size(), 12u);
}

TEST(Features, SeedsOnAStraightCreaseAreEquallySpaced) {
  const Mesh box = test::slab_with_holes(0);  // 1 × 3 × 1 cubes: edges of length 1 and 3
  FeatureOptions options;
  options.resolution = 0.25;
  const FeatureCurves curves = detect_features(box.V, box.F, Eigen::MatrixX2i(0, 2), options);
  const FeatureSeeds seeds = feature_seeds(box.V, curves, Eigen::VectorXd(), 0.25);
  // 4 edges of length 3 and 8 of length 1, at spacing 1/4: 8 + 4·11 + 8·3 seeds.
  EXPECT_EQ(seeds.points.rows(), 8 + 4 * 11 + 8 * 3);
  for (const auto& [a, b] : seeds.edges)
    EXPECT_NEAR((seeds.points.row(a) - seeds.points.row(b)).norm(), 0.25, 1e-9);
}

// Hand-made curves over a handful of points, each chain straight: a (begin, end) pair of V's rows,
// its corners at the ends, on sheet `sheet`.
FeatureCurves straight_chains(const std::vector<std::tuple<int, int, bool, int>>& chains) {
  FeatureCurves curves;
  for (const auto& [begin, end, boundary, sheet] : chains) {
    curves.chains.push_back({begin, end});
    curves.closed.push_back(0);
    curves.boundary.push_back(boundary);
    curves.sheet.push_back(sheet);
    curves.corners.push_back(begin);
    curves.corners.push_back(end);
  }
  return curves;
}

double longest_edge(const FeatureSeeds& seeds) {
  double longest = 0;
  for (const auto& [a, b] : seeds.edges) longest = std::max(longest, (seeds.points.row(a) - seeds.points.row(b)).norm());
  return longest;
}

// A crease ending 0.3 edges from a boundary: the boundary keeps all five seeds (0 to 4 along x)
// and its four unit edges, the crease's end gives way. On another sheet (an eye in its socket) the
// crease's end stays too.
TEST(Features, TheEndOfACreaseGivesWayToABoundary) {
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 4, 0, 0, 2, 0.3, 0, 2, 3.3, 0;
  const FeatureSeeds same =
      feature_seeds(V, straight_chains({{0, 1, true, 0}, {2, 3, false, 0}}), Eigen::VectorXd(), 1.0);
  EXPECT_EQ(same.points.rows(), 5 + 3);  // the crease: seeds at y = 1.3, 2.3, 3.3
  int boundary_edges = 0;
  for (size_t e = 0; e < same.edges.size(); ++e) {
    EXPECT_NEAR((same.points.row(same.edges[e].first) - same.points.row(same.edges[e].second)).norm(), 1.0, 1e-9);
    boundary_edges += same.boundary_edge[e];
  }
  EXPECT_EQ(boundary_edges, 4);
  const FeatureSeeds apart =
      feature_seeds(V, straight_chains({{0, 1, true, 0}, {2, 3, false, 1}}), Eigen::VectorXd(), 1.0);
  EXPECT_EQ(apart.points.rows(), 5 + 4);
  EXPECT_EQ(apart.edges.size(), 4u + 3u);
}

// A crease from x = 0 to 2 whose middle seed another curve's corner crowds out: a crease this short
// keeps no edge of length 2 across the gap unless asked to stay whole, and one six edges long keeps
// it too; the corner, 0.3 from that edge, then gives way to it.
TEST(Features, AShortCreaseLeavesAGapWhereItsSeedWasDropped) {
  Eigen::MatrixXd V(5, 3);
  V << 0, 0, 0, 2, 0, 0, 1, 0.3, 0, 1, 3.3, 0, 6, 0, 0;
  const FeatureCurves short_crease = straight_chains({{0, 1, false, 0}, {2, 3, false, 0}});
  const FeatureSeeds split = feature_seeds(V, short_crease, Eigen::VectorXd(), 1.0, false);
  EXPECT_EQ(split.points.rows(), 2 + 4);
  EXPECT_EQ(split.edges.size(), 3u);  // only the other curve's
  EXPECT_NEAR(longest_edge(split), 1.0, 1e-9);
  const FeatureSeeds whole = feature_seeds(V, short_crease, Eigen::VectorXd(), 1.0, true);
  EXPECT_EQ(whole.points.rows(), 2 + 3);
  EXPECT_EQ(whole.edges.size(), 1u + 2u);
  EXPECT_NEAR(longest_edge(whole), 2.0, 1e-9);
  // ... as does a short crease that goes on into a long one (a part's designed edges).
  Eigen::MatrixXd joined(6, 3);
  joined << V, 2, -60, 0;
  const FeatureCurves into_long = straight_chains({{0, 1, false, 0}, {2, 3, false, 0}, {1, 5, false, 0}});
  const FeatureSeeds network = feature_seeds(joined, into_long, Eigen::VectorXd(), 1.0, false);
  EXPECT_EQ(network.points.rows(), 2 + 3 + 60);
  EXPECT_EQ(network.edges.size(), 1u + 2u + 60u);
  EXPECT_NEAR(longest_edge(network), 2.0, 1e-9);
  V.row(2) << 3, 0.3, 0;
  V.row(3) << 3, 3.3, 0;
  const FeatureSeeds long_crease =
      feature_seeds(V, straight_chains({{0, 4, false, 0}, {2, 3, false, 0}}), Eigen::VectorXd(), 1.0, false);
  EXPECT_EQ(long_crease.points.rows(), 6 + 3);
  EXPECT_EQ(long_crease.edges.size(), 5u + 2u);
  EXPECT_NEAR(longest_edge(long_crease), 2.0, 1e-9);
}

// Suzanne's eyes are parts of their own whose rims sit in the head's sockets and touch the head at
// two vertices: each eye keeps its open rim at every resolution, without the flat sliver along it
// that once came out where a rim meets the head (0.4° at 1,000 vertices).
TEST(Remesh, SuzanneKeepsHerEyesApartAndOpen) {
  TESSA_SHARED_MESH_OR_SKIP(path, "suzanne.obj");
  expect_kept_at_first_try(read_mesh(path), {1000, 2000, 4000, 10000}, 3, 4, 10);
}

// At 6,000 vertices three free seeds on Suzanne's ear sit between four seeds of its rim crease,
// 0.44 of their spacing away from it: each cell crosses the crease and comes in a piece on either
// sheet, and the rim edges had a face on neither side. The gap between the copies of the rim was
// closed with a pair of flat triangles (0.1°, Q 0.002); such seeds are now moved off the crease.
TEST(Remesh, FreeSeedsAcrossACreaseMoveOffIt) {
  TESSA_SHARED_MESH_OR_SKIP(path, "suzanne.obj");
  const RemeshResult result = remesh(read_mesh(path), 6000);
  const QualityReport q = test::quality_of(result.mesh);
  EXPECT_EQ(q.nonmanifold_edges, 0);
  EXPECT_EQ(q.components, 3);
  EXPECT_EQ(q.boundary_loops, 4);
  EXPECT_GE(q.min_angle_deg, 15.0);
  EXPECT_GE(q.q_min, 0.3);
}

TEST(Remesh, SharedMeshesKeepTheirTopology) {
  for (const auto& [name, vertices] : std::vector<std::pair<std::string, long long>>{
           {"3holes.off", 2000}, {"camelhead.off", 2000}, {"fandisk.off", 2000}}) {
    const std::string path = test::shared_mesh_path(name);
    if (path.empty()) GTEST_SKIP() << "needs the shared test meshes from " TESSA_SHARED_MESHES ", absent in a fresh clone";
    const Mesh input = read_mesh(path);
    const QualityReport before = test::quality_of(input), after = test::quality_of(remesh(input, vertices).mesh, &input);
    EXPECT_EQ(after.nonmanifold_edges, 0) << name;
    EXPECT_EQ(after.boundary_loops, before.boundary_loops) << name;
    EXPECT_EQ(after.components, before.components) << name;
    EXPECT_EQ(after.genus, before.genus) << name;
    EXPECT_GE(after.q_mean, 0.9) << name;
    EXPECT_LT(*after.hausdorff_pct_diag, 1.0) << name;
  }
}

}  // namespace
// Without boundary seeds the dual leaves gaps along the boundary; the loops that stand for the
// input's stay open, the gaps close, and the boundary does not erode.
TEST(RemeshIsotropic, FreeBoundariesKeepTheirLoops) {
  const Mesh dome = test::grid(48, 12, true, false, [](double u, double v) {
    const double azimuth = 2 * M_PI * u, polar = 0.2 + 0.4 * M_PI * v;
    return Eigen::Vector3d(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar));
  });
  const Mesh ring = test::annulus(64, 8);
  for (const Mesh* input : {&dome, &ring}) {
    IsotropicOptions options;
    options.vertices = 1500;
    options.preserve_boundary = false;
    Progress progress;
    const RemeshResult result = remesh_isotropic(*input, options, progress);
    const Topology expected = mesh_topology(input->F, input->V.rows()), got = mesh_topology(result.mesh.F, result.mesh.V.rows());
    EXPECT_TRUE(result.topology_kept);
    EXPECT_EQ(got.boundary_loops, expected.boundary_loops);
    EXPECT_EQ(got.components, 1);
    EXPECT_EQ(got.nonmanifold_edges, 0);
    EXPECT_LT(*test::quality_of(result.mesh, input).hausdorff_pct_diag, 2.0);
  }
}

}  // namespace tessa
