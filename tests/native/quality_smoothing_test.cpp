#include "tessa/quality_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tessa/parallel.h"
#include "tessa/quality.h"
#include "test_support.h"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;

double min_angle_deg(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  return face_angle_extremes(V, F).col(0).minCoeff() * 180 / kPi;
}

// Moves each vertex not on the square's boundary by up to `amount` in x and y.
Eigen::MatrixXd jittered_square(const Mesh& grid, double amount, std::vector<char>& boundary) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-amount, amount);
  Eigen::MatrixXd V = grid.V;
  boundary.assign(size_t(V.rows()), 0);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const double x = V(v, 0), y = V(v, 1);
    boundary[size_t(v)] = x < 1e-12 || y < 1e-12 || x > 1 - 1e-12 || y > 1 - 1e-12;
    if (!boundary[size_t(v)]) V(v, 0) += jitter(random), V(v, 1) += jitter(random);
  }
  return V;
}

auto onto_plane = [](int, const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), p.y(), 0); };

// The grid's right triangles (Q 0.717) become better shaped, the moved vertices stay on the plane,
// the fixed boundary stays, and no new angle falls under 30° nor Q under 0.7.
TEST(QualitySmoothing, JitteredGridGetsBetterShapedOnItsPlane) {
  const Mesh grid = test::unit_square_grid(12);
  std::vector<char> boundary;
  Eigen::MatrixXd V = jittered_square(grid, 0.02, boundary);
  const Eigen::MatrixXd before = V;
  const Eigen::VectorXd q_before = face_quality(V, grid.F);
  const double angle_before = min_angle_deg(V, grid.F);
  Progress progress;
  quality_smoothing(V, grid.F, boundary, onto_plane, {}, progress);
  const Eigen::VectorXd q_after = face_quality(V, grid.F);
  EXPECT_GT(q_after.mean(), q_before.mean() + 0.02);
  EXPECT_GE(q_after.minCoeff(), std::min(q_before.minCoeff(), 0.7) - 1e-12);
  EXPECT_GE(min_angle_deg(V, grid.F), std::min(angle_before, 30.0) - 1e-9);
  EXPECT_TRUE(V.col(2).isZero());
  int moved = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    if (boundary[size_t(v)]) EXPECT_EQ(V.row(v), before.row(v)) << "fixed vertex " << v << " moved";
    moved += V.row(v) != before.row(v);
  }
  EXPECT_GT(moved, 50);
}

TEST(QualitySmoothing, SameResultOnAnyThreadCount) {
  const Mesh grid = test::unit_square_grid(30);
  std::vector<char> boundary;
  const Eigen::MatrixXd start = jittered_square(grid, 0.008, boundary);
  auto smoothed = [&](int threads) {
    Eigen::MatrixXd V = start;
    with_threads(threads, [&] {
      Progress progress;
      quality_smoothing(V, grid.F, boundary, onto_plane, {}, progress);
    });
    return V;
  };
  const Eigen::MatrixXd one = smoothed(1);
  EXPECT_NE(one, start);
  EXPECT_EQ(one, smoothed(2));
}

// On a unit sphere the vertices move along it and the triangles get better; on a roof (two planes
// meeting at a right angle), the vertices of the ridge stay, since their faces bend away from their
// normal, and the others move in their own plane.
TEST(QualitySmoothing, SphereVerticesMoveOnItAndRidgeVerticesStay) {
  const Mesh sphere = test::icosphere(3);
  std::mt19937 random(3);
  std::normal_distribution<double> jitter(0, 0.01);
  Eigen::MatrixXd V = sphere.V;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    V.row(v) += Eigen::RowVector3d(jitter(random), jitter(random), jitter(random));
    V.row(v).normalize();
  }
  const double q_before = face_quality(V, sphere.F).mean();
  const std::vector<char> none(size_t(V.rows()), 0);
  Progress progress;
  quality_smoothing(V, sphere.F, none, [](int, const Eigen::Vector3d& p) { return Eigen::Vector3d(p.normalized()); }, {},
                    progress);
  EXPECT_GT(face_quality(V, sphere.F).mean(), q_before + 0.01);
  for (Eigen::Index v = 0; v < V.rows(); ++v) EXPECT_NEAR(V.row(v).norm(), 1.0, 1e-12);

  // The roof: the square grid folded along x = 0.5, each half rising at 45°.
  const Mesh grid = test::unit_square_grid(12);
  std::vector<char> boundary;
  Eigen::MatrixXd roof = jittered_square(grid, 0.02, boundary);
  for (Eigen::Index v = 0; v < roof.rows(); ++v) {
    if (std::abs(grid.V(v, 0) - 0.5) < 1e-12) roof(v, 0) = 0.5;  // the ridge stays straight
    roof(v, 2) = 0.5 - std::abs(roof(v, 0) - 0.5);
  }
  auto onto_roof = [](int, const Eigen::Vector3d& p) {
    // Onto the half-plane of p's side: z = 0.5 − |x − 0.5|.
    const double side = p.x() < 0.5 ? 1 : -1;
    const Eigen::Vector3d n = Eigen::Vector3d(-side, 0, 1).normalized();
    const Eigen::Vector3d on = Eigen::Vector3d(0.5, 0, 0.5);
    return Eigen::Vector3d(p - (p - on).dot(n) * n);
  };
  const Eigen::MatrixXd before = roof;
  quality_smoothing(roof, grid.F, boundary, onto_roof, {}, progress);
  int moved = 0;
  for (Eigen::Index v = 0; v < roof.rows(); ++v) {
    if (std::abs(grid.V(v, 0) - 0.5) < 1e-12)
      EXPECT_EQ(roof.row(v), before.row(v)) << "ridge vertex " << v << " moved";
    else
      EXPECT_NEAR(roof(v, 2), 0.5 - std::abs(roof(v, 0) - 0.5), 1e-12);
    moved += roof.row(v) != before.row(v);
  }
  EXPECT_GT(moved, 30);
}

}  // namespace
}  // namespace tessa
