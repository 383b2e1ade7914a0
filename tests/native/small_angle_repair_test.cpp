#include "tessa/small_angle_repair.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <set>

#include "tessa/quality.h"
#include "tessa/remesh.h"
#include "tessa/topology.h"
#include "test_support.h"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;

// χ = V − E + F over the vertices the faces use.
long long euler_characteristic(const Eigen::MatrixXi& F) {
  std::set<int> vertices;
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      vertices.insert(a);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  return (long long)vertices.size() - (long long)edges.size() + F.rows();
}

double min_angle_deg(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  return face_angle_extremes(V, F).col(0).minCoeff() * 180 / kPi;
}

// A flat disc: a centre vertex with `spokes` neighbours on the unit circle (angles of 360°/spokes
// at the centre) and as many on a boundary circle of radius 2 between them.
Mesh fan_disc(int spokes) {
  std::vector<Eigen::Vector3d> vertices{Eigen::Vector3d::Zero()};
  for (int i = 0; i < spokes; ++i) {
    const double angle = 2 * kPi * i / spokes;
    vertices.emplace_back(std::cos(angle), std::sin(angle), 0);
  }
  for (int i = 0; i < spokes; ++i) {
    const double angle = 2 * kPi * (i + 0.5) / spokes;
    vertices.emplace_back(2 * std::cos(angle), 2 * std::sin(angle), 0);
  }
  std::vector<std::array<int, 3>> faces;
  for (int i = 0; i < spokes; ++i) {
    const int inner = 1 + i, next_inner = 1 + (i + 1) % spokes, outer = 1 + spokes + i, next_outer = 1 + spokes + (i + 1) % spokes;
    faces.push_back({0, inner, next_inner});
    faces.push_back({inner, outer, next_inner});
    faces.push_back({outer, next_outer, next_inner});
  }
  return test::mesh_of(vertices, faces);
}

auto onto_plane = [](int, const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), p.y(), 0); };
auto nothing_locked = [](int, int) { return false; };

TEST(SmallAngleRepair, FixedVertexOfHighValenceLosesItsSmallAngles) {
  const Mesh disc = fan_disc(16);  // 22.5° at the centre
  Eigen::MatrixXd V = disc.V;
  Eigen::MatrixXi F = disc.F;
  std::vector<char> fixed(size_t(V.rows()), 0);
  fixed[0] = 1;
  for (int v = 17; v < 33; ++v) fixed[v] = 1;  // the boundary circle
  ASSERT_LT(min_angle_deg(V, F), 23.0);
  Progress progress;
  const SmallAngleResult result = repair_small_angles(V, F, fixed, nothing_locked, onto_plane, {}, progress);
  EXPECT_EQ(result.remaining, 0);
  EXPECT_GT(result.collapses, 0);
  EXPECT_GE(min_angle_deg(V, F), 30.0);
  EXPECT_GE(face_quality(V, F).minCoeff(), 0.5);
  EXPECT_EQ(euler_characteristic(F), 1);
  EXPECT_EQ(boundary_loops(F).size(), 1u);
  EXPECT_TRUE(V.row(0).isZero()) << "the fixed centre moved";
  EXPECT_TRUE((F.array() == 0).any()) << "the fixed centre was collapsed away";
  // The fixed boundary stays as it was.
  for (int v = 17; v < 33; ++v) EXPECT_TRUE(V.row(v) == disc.V.row(v)) << v;
  EXPECT_EQ(boundary_loops(F).front().size(), 16u);
}

TEST(SmallAngleRepair, WithoutCollapsesTheVertexCountStays) {
  const Mesh disc = fan_disc(16);
  Eigen::MatrixXd V = disc.V;
  Eigen::MatrixXi F = disc.F;
  std::vector<char> fixed(size_t(V.rows()), 0);
  fixed[0] = 1;
  SmallAngleOptions options;
  options.collapses = false;
  Progress progress;
  const SmallAngleResult result = repair_small_angles(V, F, fixed, nothing_locked, onto_plane, options, progress);
  EXPECT_EQ(result.collapses, 0);
  EXPECT_EQ(F.rows(), disc.F.rows());
  EXPECT_EQ(euler_characteristic(F), 1);
  EXPECT_TRUE(V.row(0).isZero());
}

// A grid whose vertex (2, 2) is pushed almost onto its neighbour's edge: needles and caps a move
// (or a flip) removes.
TEST(SmallAngleRepair, SliverOfAFreeVertexIsRemoved) {
  Mesh grid = test::unit_square_grid(4);
  Eigen::Index pushed = -1;
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v)
    if ((grid.V.row(v) - Eigen::RowVector3d(0.5, 0.5, 0)).norm() < 1e-9) pushed = v;
  ASSERT_GE(pushed, 0);
  grid.V(pushed, 0) = 0.72;
  Eigen::MatrixXd V = grid.V;
  Eigen::MatrixXi F = grid.F;
  std::vector<char> fixed(size_t(V.rows()), 0);
  ASSERT_LT(min_angle_deg(V, F), 15.0);
  SmallAngleOptions options;
  options.collapses = false;
  Progress progress;
  const SmallAngleResult result = repair_small_angles(V, F, fixed, nothing_locked, onto_plane, options, progress);
  EXPECT_EQ(result.remaining, 0);
  EXPECT_GE(min_angle_deg(V, F), 30.0);
  EXPECT_EQ(euler_characteristic(F), 1);
  EXPECT_EQ(boundary_loops(F).front().size(), 16u);
}

// A fixed boundary vertex 0.02 below the edge its neighbours share with the triangle above, a crease
// (no flip): its only triangle is a flat sliver (an angle of 177.7°). Within max_distance of that
// edge it goes; farther, the boundary stays as it is.
TEST(SmallAngleRepair, SliverAlongTheBoundaryIsTrimmedWithinMaxDistance) {
  const Mesh ear = test::mesh_of({{0, 0, 0}, {2, 0, 0}, {1, 1.5, 0}, {1, -0.02, 0}}, {{0, 1, 2}, {1, 0, 3}});
  for (const double max_distance : {0.05, 0.01}) {
    Eigen::MatrixXd V = ear.V;
    Eigen::MatrixXi F = ear.F;
    std::vector<char> fixed(size_t(V.rows()), 1);
    SmallAngleOptions options;
    options.max_distance = max_distance;
    Progress progress;
    auto crease = [](int a, int b) { return std::min(a, b) == 0 && std::max(a, b) == 1; };
    const SmallAngleResult result = repair_small_angles(V, F, fixed, crease, onto_plane, options, progress);
    if (max_distance > 0.02) {
      ASSERT_EQ(F.rows(), 1);
      EXPECT_EQ(F.row(0), Eigen::RowVector3i(0, 1, 2));
      EXPECT_EQ(result.remaining, 0);
    } else {
      EXPECT_EQ(F.rows(), 2);
      EXPECT_EQ(result.remaining, 1);
    }
    EXPECT_TRUE(V == ear.V);
  }
}

TEST(SmallAngleRepair, LockedEdgesAndFixedVerticesStay) {
  const Mesh disc = fan_disc(16);
  Eigen::MatrixXd V = disc.V;
  Eigen::MatrixXi F = disc.F;
  std::vector<char> fixed(size_t(V.rows()), 1);  // nothing may move: only flips of unlocked edges are left
  auto spokes_locked = [](int a, int b) { return a == 0 || b == 0; };
  Progress progress;
  const SmallAngleResult result = repair_small_angles(V, F, fixed, spokes_locked, onto_plane, {}, progress);
  EXPECT_EQ(result.collapses + result.moves, 0);
  EXPECT_TRUE(V == disc.V);
  for (int spoke = 1; spoke <= 16; ++spoke) {
    bool found = false;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      found = found || ((F.row(f).array() == 0).any() && (F.row(f).array() == spoke).any());
    EXPECT_TRUE(found) << "spoke " << spoke << " was flipped away";
  }
}

// The coarsest torus, 3 × 3 vertices: the ring around each edge's ends holds a third common
// neighbour, so that no collapse keeps the surface manifold (the link condition). Its triangles are
// poor, and what the repair does must leave a torus.
TEST(SmallAngleRepair, CollapsesKeepTheLinkCondition) {
  const Mesh torus = test::torus(3, 3);
  Eigen::MatrixXd V = torus.V;
  Eigen::MatrixXi F = torus.F;
  std::vector<char> fixed(size_t(V.rows()), 0);
  SmallAngleOptions options;
  options.max_distance = std::numeric_limits<double>::infinity();
  Progress progress;
  repair_small_angles(V, F, fixed, nothing_locked, [](int, const Eigen::Vector3d& p) { return p; }, options, progress);
  const Topology topology = mesh_topology(F, V.rows());
  EXPECT_EQ(topology.nonmanifold_edges, 0);
  EXPECT_EQ(topology.nonmanifold_vertices, 0);
  EXPECT_EQ(euler_characteristic(F), 0);
  EXPECT_EQ(F.rows(), 18);
}

TEST(SmallAngleRepair, CancelStops) {
  const Mesh disc = fan_disc(16);
  Eigen::MatrixXd V = disc.V;
  Eigen::MatrixXi F = disc.F;
  std::vector<char> fixed(size_t(V.rows()), 0);
  Progress progress;
  progress.cancel();
  EXPECT_THROW(repair_small_angles(V, F, fixed, nothing_locked, onto_plane, {}, progress), Cancelled);
}

RemeshResult remesh(const Mesh& mesh, long long vertices) {
  IsotropicOptions options;
  options.vertices = vertices;
  Progress progress;
  return remesh_isotropic(mesh, options, progress);
}

TEST(SmallAngleRepair, RemeshedTorusAndSphereHaveNoAngleBelowThirty) {
  for (const auto& [name, mesh, vertices, genus] :
       {std::tuple{"torus", test::torus(120, 40), 2500LL, 1LL}, std::tuple{"sphere", test::icosphere(5), 3000LL, 0LL}}) {
    const RemeshResult result = remesh(mesh, vertices);
    const QualityReport q = test::quality_of(result.mesh, &mesh);
    EXPECT_GE(q.min_angle_deg, 30.0) << name;
    EXPECT_GE(q.q_min, 0.5) << name;
    EXPECT_GE(q.q_mean, 0.945) << name;
    ASSERT_TRUE(q.genus.has_value()) << name;
    EXPECT_EQ(*q.genus, genus) << name;
    EXPECT_EQ(q.components, 1) << name;
    EXPECT_EQ(q.boundary_loops, 0) << name;
    EXPECT_NEAR(double(q.vertices), double(vertices), 0.03 * double(vertices)) << name;
    EXPECT_LT(*q.hausdorff_pct_diag, 0.3) << name;
  }
}

}  // namespace
}  // namespace tessa
