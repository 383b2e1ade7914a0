// Topology of meshes whose edges, loops, components and genus are known by construction.
#include <gtest/gtest.h>

#include <algorithm>

#include "tessa/errors.h"
#include "tessa/io.h"
#include "tessa/mesh_repair.h"
#include "tessa/topology.h"
#include "test_support.h"

namespace tessa {
namespace {

Topology topology_of(const Mesh& m) { return mesh_topology(m.F, m.V.rows()); }

// Euler characteristic of the referenced part, from the counts mesh_topology reports.
long long euler(const Mesh& m, const Topology& t) {
  return (m.V.rows() - t.unreferenced_vertices) - t.edges + m.F.rows();
}

TEST(Topology, Tetrahedron) {
  const Topology t = topology_of(test::tetrahedron());
  EXPECT_EQ(t.edges, 6);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.nonmanifold_vertices, 0);
  EXPECT_EQ(t.boundary_loops, 0);
  EXPECT_EQ(t.components, 1);
  EXPECT_TRUE(t.orientable);
  EXPECT_EQ(t.genus, 0);
}

// Faces {0,1,2}, {0,3,1}, {0,2,3}, {1,3,2}; vertex 4 is on none.
TEST(Topology, VertexFacesOfATetrahedron) {
  const std::vector<std::vector<int>> faces = vertex_faces(test::tetrahedron().F, 5);
  const std::vector<std::vector<int>> expected{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}, {}};
  EXPECT_EQ(faces, expected);
}

TEST(Topology, Icosphere) {
  const Mesh m = test::icosphere(3);
  ASSERT_EQ(m.V.rows(), 642);
  ASSERT_EQ(m.F.rows(), 1280);
  const Topology t = topology_of(m);
  EXPECT_EQ(t.edges, 1920);
  EXPECT_EQ(euler(m, t), 2);
  EXPECT_EQ(t.boundary_loops, 0);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, Torus) {
  const Mesh m = test::torus(24, 12);
  const Topology t = topology_of(m);
  EXPECT_EQ(t.edges, 3 * 24 * 12);
  EXPECT_EQ(euler(m, t), 0);
  EXPECT_EQ(t.boundary_loops, 0);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.nonmanifold_vertices, 0);
  EXPECT_EQ(t.genus, 1);
}

TEST(Topology, SlabsWithHoles) {
  for (int holes : {0, 1, 2, 3}) {
    const Topology t = topology_of(test::slab_with_holes(holes));
    EXPECT_EQ(t.nonmanifold_edges, 0) << holes;
    EXPECT_EQ(t.nonmanifold_vertices, 0) << holes;
    EXPECT_EQ(t.boundary_loops, 0) << holes;
    EXPECT_EQ(t.components, 1) << holes;
    EXPECT_EQ(t.genus, holes) << holes;
  }
}

TEST(Topology, NonOrientableSurfaces) {
  // χ = 0 and no boundary would say genus 1 for the Klein bottle; it has no orientable genus.
  const Mesh klein = test::klein_bottle(8, 6);
  const Topology k = topology_of(klein);
  EXPECT_EQ(euler(klein, k), 0);
  EXPECT_EQ(k.boundary_loops, 0);
  EXPECT_EQ(k.nonmanifold_edges, 0);
  EXPECT_EQ(k.nonmanifold_vertices, 0);
  EXPECT_FALSE(k.orientable);
  EXPECT_FALSE(k.genus.has_value());
  const Topology m = topology_of(test::moebius_strip(10, 2));
  EXPECT_EQ(m.boundary_loops, 1);  // one loop, twice as long as the strip
  EXPECT_EQ(m.boundary_edges, 20);
  EXPECT_FALSE(m.orientable);
  EXPECT_FALSE(m.genus.has_value());
}

TEST(Topology, FlippedFacesAreStillOrientable) {
  Mesh m = test::torus(12, 6);
  for (Eigen::Index f = 0; f < m.F.rows(); f += 3) std::swap(m.F(f, 0), m.F(f, 1));
  const Topology t = topology_of(m);
  EXPECT_TRUE(t.orientable);
  EXPECT_EQ(t.genus, 1);
}

TEST(Topology, ThreeHolesMesh) {
  TESSA_SHARED_MESH_OR_SKIP(path, "3holes.off");
  const Topology t = topology_of(read_mesh(path));
  EXPECT_EQ(t.boundary_loops, 0);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.genus, 3);
}

TEST(Topology, Disc) {
  const Mesh m = test::unit_square_grid(5);
  const Topology t = topology_of(m);
  EXPECT_EQ(t.boundary_edges, 20);
  EXPECT_EQ(t.boundary_loops, 1);
  EXPECT_EQ(euler(m, t), 1);
  EXPECT_EQ(t.genus, 0);
}

// A loop with one vertex that belongs on the boundary has no edge to keep: all of it is a gap.
TEST(MeshRepair, ALoopWithOneAnchorIsFilledWhole) {
  const Mesh disc = test::unit_square_grid(4);  // 16 boundary edges
  const Eigen::MatrixXi F = fill_boundary_gaps(
      disc.V, disc.F, [](int, int) { return false; }, [](int v) { return v == 0; });
  EXPECT_EQ(F.rows(), disc.F.rows() + 14);
  const Topology t = mesh_topology(F, disc.V.rows());
  EXPECT_EQ(t.boundary_loops, 0);
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.genus, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    EXPECT_TRUE(F(f, 0) != F(f, 1) && F(f, 1) != F(f, 2) && F(f, 2) != F(f, 0)) << f;
}

// A 5×5 grid with a slit along the middle of row y = 0.6, from x = 0.2 to 0.8: the faces above it
// use copies of its two inner vertices, as a dual whose seeds there have faces on neither side.
// The slit is one loop, 0.2 → 0.4 → 0.6 → 0.8 → 0.6' → 0.4'; the copies close it up again
// without a triangle added, where ear clipping alone fills it with flat ones.
TEST(MeshRepair, CopiesOnALoopCloseItsSlit) {
  Mesh slit = test::unit_square_grid(5);
  auto at = [&](double x, double y) {
    for (Eigen::Index v = 0; v < slit.V.rows(); ++v)
      if ((slit.V.row(v) - Eigen::RowVector3d(x, y, 0)).norm() < 1e-9) return int(v);
    return -1;
  };
  const int inner[2] = {at(0.4, 0.6), at(0.6, 0.6)};
  ASSERT_GE(std::min(inner[0], inner[1]), 0);
  const int n = int(slit.V.rows());
  std::vector<int> origin(size_t(n) + 2);
  for (int v = 0; v < n; ++v) origin[size_t(v)] = v;
  slit.V.conservativeResize(n + 2, 3);
  for (int c = 0; c < 2; ++c) slit.V.row(n + c) = slit.V.row(inner[c]), origin[size_t(n + c)] = inner[c];
  for (Eigen::Index f = 0; f < slit.F.rows(); ++f) {
    const double y = (slit.V(slit.F(f, 0), 1) + slit.V(slit.F(f, 1), 1) + slit.V(slit.F(f, 2), 1)) / 3;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 2; ++c)
        if (y > 0.6 && slit.F(f, k) == inner[c]) slit.F(f, k) = n + c;
  }
  ASSERT_EQ(mesh_topology(slit.F, slit.V.rows()).boundary_loops, 2);
  auto on_rim = [&](int v) {
    const double x = slit.V(v, 0), y = slit.V(v, 1);
    return x < 1e-9 || y < 1e-9 || x > 1 - 1e-9 || y > 1 - 1e-9;
  };
  auto keep = [&](int a, int b) { return on_rim(a) && on_rim(b); };
  const Eigen::MatrixXi closed = fill_boundary_gaps(slit.V, slit.F, keep, on_rim, origin);
  EXPECT_EQ(closed.rows(), slit.F.rows());
  const Topology t = mesh_topology(closed, slit.V.rows());
  EXPECT_EQ(t.boundary_loops, 1);
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.genus, 0);
  EXPECT_FALSE((closed.array() >= n).any());  // the copies are merged into their originals
  // Without the copies known, the slit is filled: with four triangles of no area.
  const Eigen::MatrixXi filled = fill_boundary_gaps(slit.V, slit.F, keep, on_rim);
  EXPECT_EQ(filled.rows(), slit.F.rows() + 4);
}

// A disc, a tetrahedron (4 vertices, closed), an icosahedron (12) and a cut-open tetrahedron (4, open):
// only closed parts of at most 8 vertices go, smallest first, and only while there are too many.
TEST(MeshRepair, ExtraClosedBubblesAreDropped) {
  const Mesh tetrahedron = test::mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
  Mesh open_tetrahedron = tetrahedron;
  open_tetrahedron.F.conservativeResize(3, 3);
  const Mesh all = test::disjoint_union({test::unit_square_grid(3), test::translated(tetrahedron, {3, 0, 0}),
                                         test::translated(test::icosphere(0), {6, 0, 0}),
                                         test::translated(open_tetrahedron, {9, 0, 0})});
  const int tetrahedron_start = int(test::unit_square_grid(3).V.rows());  // its vertices follow the disc's
  const Eigen::MatrixXi three = drop_extra_closed_components(all.F, 3, 8);
  EXPECT_EQ(three.rows(), all.F.rows() - 4);
  EXPECT_EQ(mesh_topology(three, all.V.rows()).components, 3);
  for (Eigen::Index f = 0; f < three.rows(); ++f)
    EXPECT_FALSE(three(f, 0) >= tetrahedron_start && three(f, 0) < tetrahedron_start + 4) << f;
  EXPECT_EQ(drop_extra_closed_components(all.F, 2, 8).rows(), all.F.rows() - 4);  // the icosahedron has 12
  EXPECT_EQ(drop_extra_closed_components(all.F, 2, 12).rows(), all.F.rows() - 4 - 20);
  EXPECT_EQ(drop_extra_closed_components(all.F, 4, 8).rows(), all.F.rows());
}

TEST(Topology, Annulus) {
  const Topology t = topology_of(test::annulus(16, 3));
  EXPECT_EQ(t.boundary_edges, 32);
  EXPECT_EQ(t.boundary_loops, 2);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, LoopsTouchingAtAVertex) {
  const Topology t = topology_of(test::bowtie());
  EXPECT_EQ(t.boundary_edges, 6);
  EXPECT_EQ(t.boundary_loops, 2);
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.nonmanifold_vertices, 1);
  EXPECT_EQ(t.components, 1);
  EXPECT_FALSE(t.genus.has_value());
}

TEST(Topology, AnnulusPinchedAtAVertex) {
  // Two rings glued at one vertex: a walk that followed vertices alone would merge their outer loops.
  const Mesh ring = test::annulus(12, 1);
  Mesh pinched = test::disjoint_union({ring, test::translated(ring, {4, 0, 0})});
  // Vertex 12 + 0 of the first ring's outer boundary is at (2, 0, 0); glue the second ring's (2, 0, 0),
  // its outer vertex at angle π, onto it.
  const int second = int(ring.V.rows());
  const int first_outer = 12, second_outer = second + 12 + 6;
  ASSERT_TRUE(pinched.V.row(first_outer).isApprox(pinched.V.row(second_outer)));
  for (Eigen::Index f = 0; f < pinched.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (pinched.F(f, k) == second_outer) pinched.F(f, k) = first_outer;
  const Topology t = topology_of(pinched);
  EXPECT_EQ(t.boundary_loops, 4);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.nonmanifold_vertices, 1);
  EXPECT_EQ(t.unreferenced_vertices, 1);
  EXPECT_FALSE(t.genus.has_value());
  size_t total = 0;
  for (const auto& loop : boundary_loops(pinched.F)) total += loop.size();
  EXPECT_EQ(total, size_t(t.boundary_edges));
}

TEST(Topology, NonManifoldEdge) {
  const Topology t = topology_of(test::three_page_book());
  EXPECT_EQ(t.edges, 7);
  EXPECT_EQ(t.nonmanifold_edges, 1);
  EXPECT_EQ(t.boundary_edges, 6);
  EXPECT_EQ(t.components, 1);
  EXPECT_FALSE(t.genus.has_value());
}

TEST(Topology, SeveralComponents) {
  const Mesh m = test::disjoint_union({test::tetrahedron(), test::translated(test::icosphere(1), {5, 0, 0}),
                                       test::translated(test::unit_square_grid(3), {0, 5, 0}),
                                       test::translated(test::torus(8, 6), {0, 0, 9})});
  const Topology t = topology_of(m);
  EXPECT_EQ(t.components, 4);
  EXPECT_EQ(t.boundary_loops, 1);
  EXPECT_EQ(t.genus, 1);  // the genus sums over components: 0 + 0 + 0 + 1
  const Topology two_tori = topology_of(test::disjoint_union({test::torus(8, 6), test::torus(9, 5)}));
  EXPECT_EQ(two_tori.components, 2);
  EXPECT_EQ(two_tori.genus, 2);
}

TEST(Topology, UnreferencedVerticesAndDegenerateFaces) {
  Mesh m = test::tetrahedron();
  m.V.conservativeResize(6, 3);
  m.V.bottomRows(2).setZero();
  m.F.conservativeResize(5, 3);
  m.F.row(4) << 0, 0, 1;  // uses a vertex twice: has no edges of its own
  const Topology t = topology_of(m);
  EXPECT_EQ(t.unreferenced_vertices, 2);
  EXPECT_EQ(t.edges, 6);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, EmptyFaces) {
  const Topology t = mesh_topology(Eigen::MatrixXi(0, 3), 4);
  EXPECT_EQ(t.edges, 0);
  EXPECT_EQ(t.components, 0);
  EXPECT_EQ(t.unreferenced_vertices, 4);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, RejectsIndicesOutOfRange) {
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 3;
  test::expect_input_error([&] { mesh_topology(F, 3); }, "face 0 references vertex 3");
  F << 0, -1, 2;
  test::expect_input_error([&] { mesh_topology(F, 3); }, "face 0 references vertex -1");
}

TEST(Topology, BoundaryLoopFollowsTheFaces) {
  // The square's faces are counterclockwise seen from +z, so its loop is too: positive signed area.
  const Mesh m = test::unit_square_grid(4);
  const auto loops = boundary_loops(m.F);
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 16u);
  double twice_area = 0;
  for (size_t i = 0; i < loops[0].size(); ++i) {
    const auto p = m.V.row(loops[0][i]), q = m.V.row(loops[0][(i + 1) % loops[0].size()]);
    twice_area += p.x() * q.y() - q.x() * p.y();
  }
  EXPECT_NEAR(twice_area, 2.0, 1e-12);
}

TEST(Topology, CamelHeadHasOneBoundaryLoop) {
  TESSA_SHARED_MESH_OR_SKIP(path, "camelhead.off");
  const Mesh m = read_mesh(path);
  const Topology t = topology_of(m);
  EXPECT_EQ(t.boundary_loops, 1);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.genus, 0);
  const auto loops = boundary_loops(m.F);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), size_t(t.boundary_edges));
}

TEST(Topology, StanfordBunny) {
  // Counted independently by following each directed boundary edge to the one leaving its end:
  // 223 boundary edges in loops of 22, 39, 40, 42 and 80, and 1,113 vertices no face uses.
  TESSA_SHARED_MESH_OR_SKIP(path, "stanford-bunny.obj");
  const Mesh m = read_mesh(path);
  ASSERT_EQ(m.V.rows(), 35947);
  ASSERT_EQ(m.F.rows(), 69451);
  const Topology t = topology_of(m);
  EXPECT_EQ(t.boundary_edges, 223);
  EXPECT_EQ(t.boundary_loops, 5);
  EXPECT_EQ(t.unreferenced_vertices, 1113);
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.genus, 0);
  std::vector<size_t> lengths;
  for (const auto& loop : boundary_loops(m.F)) lengths.push_back(loop.size());
  std::sort(lengths.begin(), lengths.end());
  EXPECT_EQ(lengths, (std::vector<size_t>{22, 39, 40, 42, 80}));
}

}  // namespace
}  // namespace tessa
