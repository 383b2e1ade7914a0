#include "tessa/surface_fitting.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tessa/closest_point.h"
#include "tessa/parallel.h"
#include "tessa/quality.h"
#include "test_support.h"

namespace tessa {
namespace {

using Projection = std::function<Eigen::Vector3d(int, const Eigen::Vector3d&)>;

Projection projection_onto(const ClosestPoint& surface) {
  return [&surface](int, const Eigen::Vector3d& p) { return surface(p).point; };
}

const auto no_creases = [](int, int) { return false; };

double smallest_angle(const Mesh& mesh) { return face_angle_extremes(mesh.V, mesh.F).col(0).minCoeff(); }

// A coarse icosphere fitted to a fine one: its vertices start on the sphere and its faces inside.
// The fit moves the vertices out until the mesh lies on both sides, nearer to the surface both ways,
// with no angle below 30° that was not (the guard's target).
TEST(SurfaceFitting, CoarseSphereComesNearerFromBothSides) {
  const Mesh surface = test::icosphere(5);
  Mesh mesh = test::icosphere(2);
  const ClosestPoint closest(surface.V, surface.F);
  const double before = *test::quality_of(mesh, &surface).hausdorff_pct_diag;
  const double angle_before = smallest_angle(mesh);
  Progress progress;
  fit_to_surface(mesh.V, mesh.F, surface.V, surface.F, no_creases, projection_onto(closest), SurfaceFitOptions(),
                 progress);
  const double after = *test::quality_of(mesh, &surface).hausdorff_pct_diag;
  EXPECT_LT(after, 0.65 * before) << before << "% → " << after << "%";
  double mean_radius = 0;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) mean_radius += mesh.V.row(v).norm() / double(mesh.V.rows());
  EXPECT_GT(mean_radius, 1.0);  // out of the sphere, as its faces were inside it
  EXPECT_GE(smallest_angle(mesh), std::min(angle_before, 30.0 * 3.14159265358979 / 180) - 1e-9);
}

// A flat mesh is its own best fit: nothing moves, boundary vertices included.
TEST(SurfaceFitting, PlaneStaysPut) {
  const Mesh surface = test::unit_square_grid(40);
  Mesh mesh = test::unit_square_grid(9);
  const Eigen::MatrixXd start = mesh.V;
  const ClosestPoint closest(surface.V, surface.F);
  Progress progress;
  fit_to_surface(mesh.V, mesh.F, surface.V, surface.F, no_creases, projection_onto(closest), SurfaceFitOptions(),
                 progress);
  EXPECT_LT((mesh.V - start).cwiseAbs().maxCoeff(), 1e-12);
}

// A square whose edge x = 1 bulges out to x = 1 + 0.1·sin(πy), against a coarse square with straight
// sides: the vertices on that side move out across it (not along it), the mesh coming nearer to
// the bulge.
TEST(SurfaceFitting, BoundaryFollowsTheSurfacesRim) {
  const Mesh surface = test::grid(80, 80, false, false, [](double u, double v) {
    return Eigen::Vector3d(u * (1 + 0.1 * std::sin(3.14159265358979 * v)), v, 0);
  });
  Mesh mesh = test::unit_square_grid(8);
  const ClosestPoint closest(surface.V, surface.F);
  const double before = *test::quality_of(mesh, &surface).hausdorff_pct_diag;
  Progress progress;
  fit_to_surface(mesh.V, mesh.F, surface.V, surface.F, no_creases, projection_onto(closest), SurfaceFitOptions(),
                 progress);
  EXPECT_LT(*test::quality_of(mesh, &surface).hausdorff_pct_diag, 0.7 * before);
  const Mesh square = test::unit_square_grid(8);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    EXPECT_NEAR(mesh.V(v, 2), 0.0, 1e-12);
    const double x = square.V(v, 0), y = square.V(v, 1);
    const bool corner = (x == 0 || x == 1) && (y == 0 || y == 1);
    if (corner) continue;
    // Across the side, not along it (but as the side itself turns when its vertices move).
    EXPECT_NEAR(mesh.V(v, 1), y, 0.1 / 8) << "vertex " << v << " slid along the side";
    if (x == 1) EXPECT_GT(mesh.V(v, 0), 1.0) << "vertex " << v << " stayed inside the bulge";
  }
}

// A cone 0.08 high and 0.24 wide on a plane, its tip at (0.53, 0.53): off the vertex (0.5, 0.5) of
// a grid with edges of 0.125, the cone narrower than two of them. Moving along its normal only, the
// vertex rises beside the tip (it ended at x = y = 0.498, the mesh 1.80% of the diagonal from the
// cone); nearest to the farthest samples, it slides towards the tip as it rises.
TEST(SurfaceFitting, VertexSlidesTowardsAPeakBetweenVertices) {
  const double height = 0.08, radius = 0.12, tip = 0.53;
  const Mesh surface = test::grid(240, 240, false, false, [&](double u, double v) {
    return Eigen::Vector3d(u, v, height * std::max(0.0, 1 - std::hypot(u - tip, v - tip) / radius));
  });
  Mesh mesh = test::unit_square_grid(8);
  Eigen::Index centre = 0;
  (mesh.V.rowwise() - Eigen::RowVector3d(0.5, 0.5, 0)).rowwise().squaredNorm().minCoeff(&centre);
  const ClosestPoint closest(surface.V, surface.F);
  Progress progress;
  fit_to_surface(mesh.V, mesh.F, surface.V, surface.F, no_creases, projection_onto(closest), SurfaceFitOptions(),
                 progress);
  EXPECT_GT(mesh.V(centre, 0), 0.504);
  EXPECT_GT(mesh.V(centre, 1), 0.504);
  EXPECT_GT(mesh.V(centre, 2), 0.5 * height);
  EXPECT_LT(*test::quality_of(mesh, &surface).hausdorff_pct_diag, 1.7);
}

TEST(SurfaceFitting, SameResultOnAnyThreadCount) {
  const Mesh surface = test::torus(120, 60);
  const Mesh start = test::torus(30, 15);
  const ClosestPoint closest(surface.V, surface.F);
  auto fitted = [&](int threads) {
    Mesh mesh = start;
    Progress progress;
    with_threads(threads, [&] {
      fit_to_surface(mesh.V, mesh.F, surface.V, surface.F, no_creases, projection_onto(closest), SurfaceFitOptions(),
                     progress);
    });
    return mesh.V;
  };
  const Eigen::MatrixXd one = fitted(1);
  EXPECT_GT((one - start.V).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ((one - fitted(2)).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace tessa
