#include "tessa/pack.h"

#include <gtest/gtest.h>

#include <cmath>

#include "placed_meshes.h"
#include "test_support.h"

namespace tessa {
namespace {

Mesh scaled(Mesh mesh, double factor) {
  mesh.V *= factor;
  return mesh;
}

// A closed prism of the given height over a polygon, its corners counter-clockwise, that a fan
// from its first corner triangulates (a convex polygon, or one star-shaped about that corner).
Mesh extruded(const std::vector<Eigen::Vector2d>& polygon, double height) {
  const int corners = int(polygon.size());
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
  for (int level = 0; level < 2; ++level)
    for (const Eigen::Vector2d& p : polygon) V.emplace_back(p.x(), p.y(), level * height);
  for (int k = 1; k + 1 < corners; ++k) {
    F.push_back({0, k + 1, k});
    F.push_back({corners, corners + k, corners + k + 1});
  }
  for (int k = 0; k < corners; ++k) {
    const int j = (k + 1) % corners;
    F.push_back({k, j, corners + j});
    F.push_back({k, corners + j, corners + k});
  }
  return test::mesh_of(V, F);
}

// A flat regular polygon (`corners` corners, circumradius r) extruded to a thin prism.
Mesh prism(int corners, double r, double height) {
  std::vector<Eigen::Vector2d> polygon;
  for (int k = 0; k < corners; ++k) polygon.emplace_back(r * std::cos(2 * M_PI * k / corners), r * std::sin(2 * M_PI * k / corners));
  return extruded(polygon, height);
}

// The tetrahedron on the origin and the three axis points at `size`.
Mesh corner_tetrahedron(double size) {
  return test::mesh_of({{0, 0, 0}, {size, 0, 0}, {0, size, 0}, {0, 0, size}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

// A flat polygon without thickness (a triangle fan from its first corner), corners given
// counter-clockwise by their angles in degrees at the radii given.
Mesh flat_polygon(const std::vector<double>& degrees, const std::vector<double>& radii) {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
  for (size_t k = 0; k < degrees.size(); ++k)
    V.emplace_back(radii[k] * std::cos(degrees[k] * M_PI / 180), radii[k] * std::sin(degrees[k] * M_PI / 180), 0);
  V.emplace_back(0, 0, 0);
  const int centre = int(degrees.size());
  for (int k = 0; k < centre; ++k) F.push_back({centre, k, (k + 1) % centre});
  return test::mesh_of(V, F);
}

// Whether every vertex of the placed mesh lies in the unit cube.
bool inside_unit_cube(const Mesh& mesh, const PackInstance& instance) {
  const Eigen::MatrixXd V = (instance.matrix.topLeftCorner<3, 3>() * mesh.V.transpose()).colwise() +
                            instance.matrix.topRightCorner<3, 1>();
  return V.minCoeff() >= -1e-9 && V.maxCoeff() <= 1 + 1e-9;
}

double instance_scale(const PackInstance& instance) { return instance.matrix.topLeftCorner<3, 3>().col(0).norm(); }

TEST(PackInContainer, CountedSpheresDoNotOverlapAndStayInside) {
  const std::vector<Mesh> objects{test::icosphere(1)};
  ContainerPackingOptions options;
  options.count = 8;
  options.iterations = 60;
  Progress progress;
  const PackResult result = pack_in_container(test::unit_cube(), objects, options, progress);
  ASSERT_EQ(result.instances.size(), 8u);
  EXPECT_EQ(test::overlapping_pairs(objects, result.instances, 0.01, true), 0);
  for (const PackInstance& instance : result.instances) {
    EXPECT_EQ(instance.source, 0);
    EXPECT_NEAR(instance_scale(instance), result.scale, 1e-9);
    EXPECT_TRUE(inside_unit_cube(objects[0], instance));
  }
  // Eight equal spheres fill at most a 2×2×2 grid, so the icospheres' inscribed spheres (radius
  // 0.934 of the circumscribed one) have radius at most 1/4, and the icospheres (3.659 of volume
  // at circumradius 1) fill at most 8 · 3.659 · (0.25 / 0.934)³ = 56.1% of the cube. A good packing
  // gets close to the grid of their circumscribed spheres (45.7%), and beyond it once compressed on
  // their own faces.
  EXPECT_GT(result.coverage, 0.35);
  EXPECT_LT(result.coverage, 0.561);
}

TEST(PackInContainer, DrawsEvenlyAndKeepsTheGap) {
  const std::vector<Mesh> objects{test::icosphere(1), scaled(test::tetrahedron(), 0.7)};
  ContainerPackingOptions options;
  options.count = 9;
  options.gap = 0.02;
  options.iterations = 40;
  options.compression_sweeps = 300;  // the gap must hold through the compression too; a short one shows it
  Progress progress;
  const PackResult result = pack_in_container(test::unit_cube(), objects, options, progress);
  ASSERT_EQ(result.instances.size(), 9u);
  int first = 0;
  for (const PackInstance& instance : result.instances) first += instance.source == 0;
  EXPECT_EQ(first, 5);
  // Grown about their centres by at most half the gap less 1% of their size, they still do not
  // touch: every point moves by at most that.
  PackResult inflated = result;
  for (PackInstance& instance : inflated.instances) {
    const double radius = instance_scale(instance) * objects[size_t(instance.source)].V.rowwise().norm().maxCoeff();
    instance.matrix.topLeftCorner<3, 3>() *= 1 + (0.01 - 0.01 * 2 * radius) / radius;
  }
  EXPECT_EQ(test::overlapping_pairs(objects, inflated.instances, 0.01, true), 0);
}

TEST(PackInContainer, AsManyAsFitAtFullSize) {
  // Spheres of radius 0.24 in a unit cube: a 2×2×2 grid holds 8, and no 9 fit (9 need r ≤ 0.232).
  const std::vector<Mesh> objects{scaled(test::icosphere(2), 0.24)};
  ContainerPackingOptions options;
  options.iterations = 60;
  options.compression_sweeps = 200;  // run for every count tried: kept short
  Progress progress;
  const PackResult result = pack_in_container(test::unit_cube(), objects, options, progress);
  EXPECT_GE(result.instances.size(), 6u);
  EXPECT_LE(result.instances.size(), 8u);
  EXPECT_EQ(result.scale, 1);
  for (const PackInstance& instance : result.instances) EXPECT_NEAR(instance_scale(instance), 1, 1e-12);
  EXPECT_EQ(test::overlapping_pairs(objects, result.instances, 0.01, true), 0);
}

TEST(PackInContainer, CompressionInterlocksRings) {
  // Thin rings (tube radius a quarter of the ring's): their convex hulls are discs five times their
  // volume, so the partition phase alone, which packs hulls, leaves them loose; compressed on their
  // own shapes they thread through each other's holes.
  const std::vector<Mesh> objects{test::torus(24, 8)};
  ContainerPackingOptions options;
  options.count = 6;
  options.iterations = 30;
  Progress progress;
  options.compression_sweeps = 0;
  const PackResult hulls = pack_in_container(test::unit_cube(), objects, options, progress);
  options.compression_sweeps = 1000;
  const PackResult result = pack_in_container(test::unit_cube(), objects, options, progress);
  ASSERT_EQ(result.instances.size(), 6u);
  EXPECT_EQ(test::overlapping_pairs(objects, result.instances, 0.0, true), 0);
  for (const PackInstance& instance : result.instances) EXPECT_TRUE(inside_unit_cube(objects[0], instance));
  EXPECT_GT(result.coverage, 0.112);
  EXPECT_LT(hulls.coverage, 0.112);
}

// Runs `pack` twice, with blocks kept alive in between so that the second run's allocations land
// elsewhere (a result depending on heap addresses, as CGAL's hull order does, would show), and
// expects the same layout.
template <class Pack>
void expect_repeatable(const Pack& pack) {
  const PackResult a = pack();
  std::vector<std::vector<char>> held;
  for (size_t size = 16; size < 100000; size = size * 3 + 8) held.emplace_back(size);
  const PackResult b = pack();
  ASSERT_EQ(a.instances.size(), b.instances.size());
  for (size_t k = 0; k < a.instances.size(); ++k) {
    EXPECT_EQ(a.instances[k].source, b.instances[k].source);
    EXPECT_EQ(a.instances[k].matrix, b.instances[k].matrix);
  }
}

// An L-shaped container: its convex hull holds the notch, whose walls only the container's own
// surface bounds.
Mesh l_shaped_prism() { return extruded({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 1); }

std::vector<Mesh> spheres_and_corner_tetrahedra() { return {test::icosphere(1), corner_tetrahedron(1)}; }

// 24 of spheres_and_corner_tetrahedra in l_shaped_prism, with `compression_sweeps`.
PackResult pack_in_l_shaped_prism(int compression_sweeps) {
  ContainerPackingOptions options;
  options.count = 24;
  options.iterations = 30;
  options.compression_sweeps = compression_sweeps;
  Progress progress;
  return pack_in_container(l_shaped_prism(), spheres_and_corner_tetrahedra(), options, progress);
}

// The partition phase alone keeps every object's hull inside, clear of the surface by all but a
// fraction of its size: the surface's edges can reach into a hull between its samples.
TEST(PackInContainer, KeepsInsideANonConvexContainer) {
  const PackResult result = pack_in_l_shaped_prism(0);
  ASSERT_EQ(result.instances.size(), 24u);
  EXPECT_EQ(test::overlapping_pairs(spheres_and_corner_tetrahedra(), result.instances, 0.01, true), 0);
  EXPECT_EQ(test::objects_outside(l_shaped_prism(), spheres_and_corner_tetrahedra(), result.instances, 0.01), 0);
  EXPECT_GT(result.coverage, 0.2);
}

// The compression tests each object against the container's own surface exactly: the objects
// end denser than the partition left them, and inside as they are.
TEST(PackInContainer, CompressesInANonConvexContainer) {
  const PackResult result = pack_in_l_shaped_prism(1000);
  ASSERT_EQ(result.instances.size(), 24u);
  EXPECT_EQ(test::overlapping_pairs(spheres_and_corner_tetrahedra(), result.instances, 0.0, true), 0);
  EXPECT_EQ(test::objects_outside(l_shaped_prism(), spheres_and_corner_tetrahedra(), result.instances, 0.0), 0);
  EXPECT_GT(result.coverage, 1.1 * pack_in_l_shaped_prism(0).coverage);
}

TEST(PackInContainer, IsDeterministic) {
  const std::vector<Mesh> objects{test::icosphere(1), scaled(test::tetrahedron(), 0.5)};
  ContainerPackingOptions options;
  options.count = 12;
  options.iterations = 20;
  options.seed = 7;
  options.compression_sweeps = 300;  // enough to cover the compression's random moves, short for the sanitizers
  expect_repeatable([&] {
    Progress progress;
    return pack_in_container(test::unit_cube(), objects, options, progress);
  });
}

TEST(PackInContainer, ShowsEachLayoutAndStopsWhenThePreviewThrows) {
  ContainerPackingOptions options;
  options.count = 6;
  options.iterations = 10;
  std::vector<PackResult> layouts;
  options.compression_sweeps = 100;
  options.on_layout = [&](const PackResult& layout) { layouts.push_back(layout); };
  Progress progress;
  const std::vector<Mesh> objects{test::icosphere(1)};
  const PackResult result = pack_in_container(test::unit_cube(), objects, options, progress);
  ASSERT_GE(layouts.size(), size_t(options.iterations / 2));
  for (const PackResult& layout : layouts) {
    ASSERT_EQ(layout.instances.size(), 6u);
    EXPECT_EQ(test::overlapping_pairs(objects, layout.instances, 0.01, true), 0);
  }
  // The best layout shown is the result.
  double best = 0;
  for (const PackResult& layout : layouts) best = std::max(best, layout.scale);
  EXPECT_EQ(result.scale, best);
  options.on_layout = [](const PackResult&) { throw std::runtime_error("preview closed"); };
  EXPECT_THROW(pack_in_container(test::unit_cube(), objects, options, progress), std::runtime_error);
}

TEST(PackInContainer, RejectsBadInput) {
  Progress progress;
  ContainerPackingOptions options;
  options.count = 4;
  test::expect_input_error([&] { pack_in_container(test::unit_cube(), {}, options, progress); }, "no objects");
  Mesh open = test::unit_cube();
  open.F.conservativeResize(open.F.rows() - 1, 3);
  test::expect_input_error([&] { pack_in_container(open, {test::icosphere(1)}, options, progress); }, "not closed");
  // Half of its faces flipped (as meshes from modelling often are): the packing searched for minutes.
  Mesh flipped = scaled(test::icosphere(2), 4.0);
  for (Eigen::Index f = 0; f < flipped.F.rows() / 2; ++f) std::swap(flipped.F(f, 1), flipped.F(f, 2));
  test::expect_input_error([&] { pack_in_container(flipped, {test::icosphere(1)}, options, progress); },
                           "not consistently oriented");
  Mesh inward = scaled(test::icosphere(2), 4.0);
  for (Eigen::Index f = 0; f < inward.F.rows(); ++f) std::swap(inward.F(f, 1), inward.F(f, 2));
  ContainerPackingOptions quick = options;
  quick.iterations = 5;
  EXPECT_EQ(pack_in_container(inward, {test::icosphere(1)}, quick, progress).instances.size(), 4u);
  test::expect_input_error([&] { pack_in_container(test::unit_cube(), {test::unit_square_grid(3)}, options, progress); },
                           "flat");
  options.count = 0;
  test::expect_input_error(
      [&] { pack_in_container(test::unit_cube(), {scaled(test::icosphere(1), 2.0)}, options, progress); }, "cannot fit");
  options.gap = -1;
  test::expect_input_error([&] { pack_in_container(test::unit_cube(), {test::icosphere(1)}, options, progress); }, "gap");
}

TEST(PackOnSurface, TilesCoverTheSphereWithoutOverlap) {
  const Mesh sphere = test::icosphere(3);
  const std::vector<Mesh> tiles{prism(5, 0.15, 0.01), prism(6, 0.15, 0.01)};
  SurfacePackingOptions options;
  options.iterations = 25;
  Progress progress;
  const PackResult result = pack_on_surface(sphere, tiles, options, progress);
  ASSERT_GT(result.instances.size(), 20u);
  EXPECT_EQ(test::overlapping_pairs(tiles, result.instances, 0.01, false), 0);
  for (const PackInstance& instance : result.instances) {
    const double s = instance_scale(instance);
    EXPECT_GE(s, options.min_scale - 1e-12);
    EXPECT_LE(s, options.max_scale + 1e-12);
    // The footprint's centre lies on the unit sphere (up to its facets) and its Z axis is the normal.
    const Eigen::Vector3d centre = instance.matrix.topRightCorner<3, 1>();
    EXPECT_NEAR(centre.norm(), 1, 0.01);
    const Eigen::Vector3d z = instance.matrix.topLeftCorner<3, 3>().col(2).normalized();
    EXPECT_GT(z.dot(centre.normalized()), 0.99);
  }
  EXPECT_GT(result.coverage, 0.6);
}

// The last phase grows every tile against its neighbours' placed outlines: irregular convex tiles
// cover 84% of the sphere where their Voronoi regions alone let them cover 74%, concave stars 65%
// where their regions let them cover 57%, and no two tiles meet, even shrunk by a millionth of their
// size.
TEST(PackOnSurface, GrowsTilesAgainstTheirNeighbours) {
  const std::vector<Mesh> convex{flat_polygon({0, 80, 150, 230, 300}, {0.15, 0.15, 0.15, 0.15, 0.15}),
                                 flat_polygon({10, 120, 200, 280}, {0.15, 0.15, 0.15, 0.15})};
  std::vector<double> star_angles, star_radii;
  for (int k = 0; k < 10; ++k) star_angles.push_back(36.0 * k), star_radii.push_back(k % 2 ? 0.09 : 0.16);
  const std::vector<Mesh> stars{flat_polygon(star_angles, star_radii)};
  SurfacePackingOptions options;
  options.iterations = 20;
  Progress progress;
  for (const auto& [tiles, least] : {std::pair{convex, 0.8}, std::pair{stars, 0.6}}) {
    const PackResult result = pack_on_surface(test::icosphere(3), tiles, options, progress);
    EXPECT_GT(result.coverage, least);
    EXPECT_EQ(test::overlapping_pairs(tiles, result.instances, 1e-6, false), 0);
    for (const PackInstance& instance : result.instances) {
      EXPECT_GE(instance_scale(instance), options.min_scale - 1e-12);
      EXPECT_LE(instance_scale(instance), options.max_scale + 1e-12);
    }
  }
}

// At a fixed scale no tile grows into the room between the tiles: only the tiles that the
// compaction phase inserts into the holes (at the places no tile covers, each kind at several
// turns) fill it. Irregular quadrilaterals of circumradius 0.12 then number more than 263 on the
// sphere (261 when the insertion tries the places farthest from every outline, mostly tile
// centres), and no two meet even shrunk by a millionth of their size.
TEST(PackOnSurface, InsertsTilesIntoTheHoles) {
  const std::vector<Mesh> tiles{flat_polygon({0, 70, 170, 260}, {0.12, 0.12, 0.12, 0.12})};
  SurfacePackingOptions options;
  options.iterations = 12;
  options.min_scale = options.max_scale = 1;
  Progress progress;
  const PackResult result = pack_on_surface(test::icosphere(3), tiles, options, progress);
  EXPECT_GT(result.instances.size(), 263u);
  EXPECT_EQ(test::overlapping_pairs(tiles, result.instances, 1e-6, false), 0);
  for (const PackInstance& instance : result.instances) EXPECT_NEAR(instance_scale(instance), 1, 1e-12);
}

TEST(PackOnSurface, CountedTilesShareOneScaleRange) {
  const std::vector<Mesh> tiles{prism(4, 1.0, 0.05), prism(6, 0.8, 0.05)};
  SurfacePackingOptions options;
  options.count = 30;
  options.iterations = 20;
  Progress progress;
  const PackResult result = pack_on_surface(test::icosphere(3), tiles, options, progress);
  ASSERT_EQ(result.instances.size(), 30u);
  // Drawn evenly: the count fixes every kind's number.
  int squares = 0;
  for (const PackInstance& instance : result.instances) squares += instance.source == 0;
  EXPECT_EQ(squares, 15);
  for (const PackInstance& instance : result.instances) {
    EXPECT_GE(instance_scale(instance), 0.8 * result.scale - 1e-12);
    EXPECT_LE(instance_scale(instance), 1.2 * result.scale + 1e-12);
  }
  EXPECT_EQ(test::overlapping_pairs(tiles, result.instances, 0.01, false), 0);
}

// Twenty tetrahedra standing on a corner of their footprint, as tall as they are wide, lean over
// each other on a sphere of about their size: they shrink together to where none meets another.
// One after another, the first to shrink gave way to its neighbours at full size, down to nothing
// under a neighbour's apex, and the common scale with it ("no tile fits on the surface").
TEST(PackOnSurface, TallCountedTilesShrinkTogether) {
  const std::vector<Mesh> tiles{corner_tetrahedron(0.1)};
  SurfacePackingOptions options;
  options.count = 20;
  Progress progress;
  for (const unsigned seed : {1u, 2u, 3u}) {
    options.seed = seed;
    const PackResult result = pack_on_surface(test::icosphere(2), tiles, options, progress);
    ASSERT_EQ(result.instances.size(), 20u);
    EXPECT_GT(result.coverage, 0.3);
    EXPECT_EQ(test::overlapping_pairs(tiles, result.instances, 0.01, false), 0);
  }
}

TEST(PackOnSurface, AlignsTilesWithTheLeastCurvature) {
  // On a cylinder around the Z axis the direction of least curvature is the axis itself.
  const Mesh cylinder = test::grid(48, 24, true, false, [](double u, double v) {
    return Eigen::Vector3d(std::cos(2 * M_PI * u), std::sin(2 * M_PI * u), 3 * v);
  });
  const std::vector<Mesh> tiles{prism(5, 0.2, 0.01)};
  SurfacePackingOptions options;
  options.iterations = 10;
  options.align_to_curvature = true;
  Progress progress;
  const PackResult result = pack_on_surface(cylinder, tiles, options, progress);
  ASSERT_GT(result.instances.size(), 20u);
  for (const PackInstance& instance : result.instances)
    EXPECT_GT(std::abs(instance.matrix.topLeftCorner<3, 3>().col(0).normalized().z()), 0.99);
  EXPECT_EQ(test::overlapping_pairs(tiles, result.instances, 0.01, false), 0);
}

TEST(PackOnSurface, ShowsALayoutAfterEachIteration) {
  SurfacePackingOptions options;
  options.iterations = 6;
  int shown = 0;
  options.on_layout = [&](const PackResult& layout) {
    ++shown;
    EXPECT_FALSE(layout.instances.empty());
    EXPECT_GT(layout.coverage, 0);
    EXPECT_LT(layout.coverage, 1);
  };
  Progress progress;
  pack_on_surface(test::icosphere(3), {prism(6, 0.2, 0.01)}, options, progress);
  EXPECT_EQ(shown, options.iterations);
}

TEST(PackOnSurface, IsDeterministic) {
  const std::vector<Mesh> tiles{prism(5, 0.15, 0.01), prism(3, 0.2, 0.01)};
  SurfacePackingOptions options;
  options.iterations = 12;
  options.seed = 3;
  expect_repeatable([&] {
    Progress progress;
    return pack_on_surface(test::icosphere(3), tiles, options, progress);
  });
}

TEST(PackOnSurface, RejectsBadInput) {
  Progress progress;
  SurfacePackingOptions options;
  test::expect_input_error([&] { pack_on_surface(test::icosphere(2), {}, options, progress); }, "no tiles");
  test::expect_input_error([&] { pack_on_surface(test::icosphere(2), {prism(5, 10, 0.1)}, options, progress); },
                           "larger than the surface");
  options.min_scale = 2;
  test::expect_input_error([&] { pack_on_surface(test::icosphere(2), {prism(5, 0.2, 0.1)}, options, progress); },
                           "scale range");
}

}  // namespace
}  // namespace tessa
