// Hausdorff distances between surfaces whose distance is known exactly: the result must be within
// the tolerance below the true value, and never above it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tessa/errors.h"
#include "tessa/hausdorff.h"
#include "tessa/parallel.h"
#include "tessa/quality.h"
#include "test_support.h"

namespace tessa {
namespace {

// Expects `value` in [exact - tolerance, exact], give or take rounding.
void expect_within(double value, double exact, double tolerance) {
  EXPECT_LE(value, exact + 1e-12 * std::max(1.0, exact));
  EXPECT_GE(value, exact - tolerance - 1e-12 * std::max(1.0, exact));
}

// An equilateral triangle with circumradius 1 about the origin, and the three corner triangles of
// it scaled by `fraction` about each corner. The farthest point of the triangle from the corners
// is its centre, (1 - 1.5·fraction) from each corner triangle's inner edge.
Mesh equilateral_triangle() {
  const double s = std::sqrt(3.0) / 2;
  return test::mesh_of({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}}, {{0, 1, 2}});
}
Mesh corner_triangles(const Mesh& triangle, double fraction) {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d corner = triangle.V.row(k), next = triangle.V.row((k + 1) % 3),
                          previous = triangle.V.row((k + 2) % 3);
    V.insert(V.end(), {corner, corner + fraction * (next - corner), corner + fraction * (previous - corner)});
    F.push_back({3 * k, 3 * k + 1, 3 * k + 2});
  }
  return test::mesh_of(V, F);
}

TEST(Hausdorff, ParallelSquares) {
  const Mesh lower = test::unit_square_grid(4);
  for (double d : {0.25, 0.1, 3.0}) {
    const Mesh upper = test::translated(lower, {0, 0, d});
    Progress progress;
    const HausdorffDistance h = hausdorff_distance(lower, upper, 1e-6, progress);
    EXPECT_NEAR(h.a_to_b, d, 1e-12 * d);
    EXPECT_NEAR(h.b_to_a, d, 1e-12 * d);
    // In the report: % of the reference's bounding-box diagonal, √2 for the flat unit square.
    const QualityReport r = quality_report(lower, &upper, {}, progress);
    ASSERT_TRUE(r.hausdorff_pct_diag.has_value());
    EXPECT_NEAR(*r.hausdorff_pct_diag, 100 * d / std::sqrt(2.0), 1e-10);
  }
}

TEST(Hausdorff, ParallelPlanesTriangulatedDifferently) {
  // No triangle of one lies over a single triangle of the other: the bound from one target triangle
  // is loose along the other's edges, and the split has to stop there within the tolerance.
  const double h = 0.3, tolerance = 1e-5;
  const Mesh lower = test::unit_square_grid(7);
  const Mesh upper = test::translated(test::unit_square_grid(5), {0, 0, h});
  Progress progress;
  const HausdorffDistance d = hausdorff_distance(lower, upper, tolerance, progress);
  expect_within(d.a_to_b, h, tolerance);
  expect_within(d.b_to_a, h, tolerance);
}

TEST(Hausdorff, FarthestPointInsideATriangle) {
  // Sampling finds points near the centre, never at it: its estimate is short by about the spacing
  // of the samples; the bound closes in on the centre to any tolerance.
  const Mesh triangle = equilateral_triangle();
  const Mesh corners = corner_triangles(triangle, 0.1);
  for (double tolerance : {1e-2, 1e-4, 1e-7}) {
    Progress progress;
    const HausdorffDistance h = hausdorff_distance(triangle, corners, tolerance, progress);
    expect_within(h.a_to_b, 0.85, tolerance);
    EXPECT_LT(h.b_to_a, 1e-12);
  }
}

TEST(Hausdorff, SquareWithItsMiddleRaised) {
  // A tent of four triangles with its apex `h` above the middle of a flat square: from the tent, the
  // farthest point is the apex; from the square, it is the middle, h/√(1 + 4h²) from the tent's faces.
  const double h = 0.25, tolerance = 1e-7;
  const Mesh tent = test::mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, h}},
                                  {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  const Mesh square = test::unit_square_grid(3);
  Progress progress;
  const HausdorffDistance d = hausdorff_distance(tent, square, tolerance, progress);
  expect_within(d.a_to_b, h, tolerance);
  expect_within(d.b_to_a, h / std::sqrt(1 + 4 * h * h), tolerance);
}

TEST(Hausdorff, MeshAgainstItself) {
  const Mesh sphere = test::icosphere(3);
  Progress progress;
  const QualityReport r = quality_report(sphere, &sphere, {}, progress);
  ASSERT_TRUE(r.hausdorff_pct_diag.has_value());
  EXPECT_LT(*r.hausdorff_pct_diag, 1e-12);
  EXPECT_GE(*r.hausdorff_pct_diag, 0.0);
}

TEST(Hausdorff, OneVertexPushedOut) {
  // The radial direction is in the normal cone of the convex original at that vertex: the distance
  // is exactly the displacement, in both directions at most that.
  const Mesh sphere = test::icosphere(2);
  Mesh bumped = sphere;
  const double push = 0.05;
  bumped.V.row(17) *= 1 + push;
  Progress progress;
  const HausdorffDistance h = hausdorff_distance(bumped, sphere, 1e-6, progress);
  EXPECT_NEAR(h.a_to_b, push, 1e-12);
  EXPECT_LE(h.b_to_a, push + 1e-12);
  EXPECT_GT(h.b_to_a, 0.0);
}

TEST(Hausdorff, SameResultOnOneAndTwoThreads) {
  const Mesh sphere = test::icosphere(3);
  const Mesh torus = test::torus(30, 12);
  auto on = [&](int threads) {
    return with_threads(threads, [&] {
      Progress progress;
      return hausdorff_distance(sphere, torus, 1e-5, progress);
    });
  };
  const HausdorffDistance one = on(1), two = on(2), again = on(2);
  EXPECT_EQ(one.a_to_b, two.a_to_b);
  EXPECT_EQ(one.b_to_a, two.b_to_a);
  EXPECT_EQ(two.a_to_b, again.a_to_b);
  EXPECT_EQ(two.b_to_a, again.b_to_a);
  EXPECT_EQ(one.two_sided(), std::max(one.a_to_b, one.b_to_a));
}

TEST(Hausdorff, InfiniteToleranceMeansVerticesOnly) {
  // The corners of the triangle are in the corner triangles: at the vertices, the distance is 0.
  const Mesh triangle = equilateral_triangle();
  Progress progress;
  const HausdorffDistance h =
      hausdorff_distance(triangle, corner_triangles(triangle, 0.1), std::numeric_limits<double>::infinity(), progress);
  EXPECT_EQ(h.a_to_b, 0.0);
}

TEST(Hausdorff, ToleranceMustBePositive) {
  const Mesh lower = test::unit_square_grid(2);
  const Mesh upper = test::translated(lower, {0, 0, 0.5});
  Progress progress;
  for (double tolerance : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    test::expect_input_error([&] { hausdorff_distance(lower, upper, tolerance, progress); },
                             "tolerance must be positive");
    QualityOptions options;
    options.hausdorff_tolerance = tolerance;
    test::expect_input_error([&] { quality_report(lower, &upper, options, progress); },
                             "hausdorff_tolerance must be positive");
  }
}

TEST(Hausdorff, Cancellation) {
  const Mesh sphere = test::icosphere(4);
  const Mesh torus = test::torus(60, 30);
  Progress cancelled;
  cancelled.cancel();
  EXPECT_THROW(hausdorff_distance(sphere, torus, 1e-5, cancelled), Cancelled);
  double last = 0;
  Progress stop_at_first_report([&](double fraction) {
    last = fraction;
    return false;
  });
  EXPECT_THROW(hausdorff_distance(sphere, torus, 1e-5, stop_at_first_report), Cancelled);
  EXPECT_LT(last, 0.5);
}

TEST(Hausdorff, ScaleFree) {
  // The same two squares, from subnormal-adjacent to huge: the same percentage.
  const Mesh lower = test::unit_square_grid(3);
  const Mesh upper = test::translated(lower, {0, 0, 0.5});
  for (double scale : {1e-150, 1e-30, 1.0, 1e25}) {
    Mesh a = lower, b = upper;
    a.V *= scale;
    b.V *= scale;
    Progress progress;
    const QualityReport r = quality_report(a, &b, {}, progress);
    EXPECT_NEAR(*r.hausdorff_pct_diag, 50 / std::sqrt(2.0), 1e-10) << "scale " << scale;
  }
}

TEST(Hausdorff, ScalesTooFarApart) {
  Mesh tiny = test::tetrahedron();
  tiny.V *= 1e-200;
  Progress progress;
  test::expect_input_error([&] { quality_report(test::tetrahedron(), &tiny, {}, progress); },
                           "more than 1e30 bounding-box diagonals away");
  // Of moderate sizes, but 1e35 diagonals of the smaller one apart.
  Mesh small = test::tetrahedron();
  small.V *= 1e-20;
  const Mesh far = test::translated(test::tetrahedron(), {1e15, 0, 0});
  test::expect_input_error([&] { quality_report(far, &small, {}, progress); },
                           "more than 1e30 bounding-box diagonals away");
}

TEST(Hausdorff, ReferenceOfOnlyDegenerateFaces) {
  const Mesh mesh = test::tetrahedron();
  const Mesh flat = test::mesh_of({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}});
  Progress progress;
  test::expect_input_error([&] { quality_report(mesh, &flat, {}, progress); }, "degenerate");
}

}  // namespace
}  // namespace tessa
