#include "tessa/lp_cvt.h"

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "tessa/cvt.h"
#include "test_support.h"

namespace tessa {
namespace {

using Points3 = RestrictedVoronoiDiagram<3>::Points;

Points3 point(double x, double y, double z) {
  Points3 P(1, 3);
  P << x, y, z;
  return P;
}

double energy_of_one_seed(const Mesh& mesh, const Points3& seed, const Eigen::Matrix3d& M, int p) {
  RestrictedVoronoiDiagram<3> rvd(mesh.V, mesh.F);
  rvd.set_seeds(seed);
  Progress progress;
  return lp_energy(rvd, FacetMetrics(size_t(mesh.F.rows()), M), p, progress).energy;
}

TEST(LpCvt, OneSeedOnTheUnitSquareIntegratesPowersExactly) {
  const Mesh square = test::unit_square_grid(3);
  // ∫∫ x^p + y^p + h^p over [0, 1]² for the seed (0, 0, h).
  for (int p : {2, 4, 6, 8})
    EXPECT_NEAR(energy_of_one_seed(square, point(0, 0, 0.5), Eigen::Matrix3d::Identity(), p),
                2.0 / (p + 1) + std::pow(0.5, p), 1e-13)
        << "p = " << p;
  // Rows at 45°: ((x + y)^4 + (y − x)^4) / 4 = (x^4 + 6x²y² + y^4) / 2, whose integral is 8/15.
  Eigen::Matrix3d rotated;
  rotated << M_SQRT1_2, M_SQRT1_2, 0, -M_SQRT1_2, M_SQRT1_2, 0, 0, 0, 1;
  EXPECT_NEAR(energy_of_one_seed(square, point(0, 0, 0), rotated, 4), 8.0 / 15.0, 1e-13);
  // The L2 energy does not see the rotation.
  EXPECT_NEAR(energy_of_one_seed(square, point(0, 0, 0), rotated, 2), 2.0 / 3.0, 1e-13);
  // Scaled rows: ∫∫ (2x)^4 + y^4 = 16/5 + 1/5.
  EXPECT_NEAR(energy_of_one_seed(square, point(0, 0, 0), Eigen::Vector3d(2, 1, 1).asDiagonal(), 4), 17.0 / 5.0, 1e-13);
}

// Seeds near the unit sphere, and per facet a random rotation with unequal scales.
struct CurvedCase {
  Mesh sphere = test::icosphere(2);
  Points3 seeds;
  FacetMetrics metrics;
  explicit CurvedCase(int count) {
    std::mt19937 random(7);
    std::normal_distribution<double> normal;
    seeds.resize(count, 3);
    for (int i = 0; i < count; ++i)
      seeds.row(i) = 1.05 * Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized().transpose();
    for (Eigen::Index f = 0; f < sphere.F.rows(); ++f) {
      const Eigen::Quaterniond q = Eigen::Quaterniond(normal(random), normal(random), normal(random), normal(random)).normalized();
      metrics.push_back(Eigen::Vector3d(1.6, 0.7, 1.1).asDiagonal() * q.toRotationMatrix());
    }
  }
};

TEST(LpCvt, GradientMatchesFiniteDifferences) {
  CurvedCase c(14);
  RestrictedVoronoiDiagram<3> rvd(c.sphere.V, c.sphere.F);
  Progress progress;
  // Each cell spans several facets of the 320, so the vertices on facet edges and inside facets
  // that move with the seeds are all there.
  rvd.set_seeds(c.seeds);
  std::vector<int> facets_touched(size_t(c.seeds.rows()), 0);
  int inner_vertices = 0;
  rvd.for_each_polygon(
      [&](int, int, int i, const RestrictedPolygon& polygon) {
        ++facets_touched[size_t(i)];
        for (int t = 0; t < polygon.size; ++t)
          inner_vertices += polygon.vertices[t].edge >= 0 && polygon.vertices[(t + polygon.size - 1) % polygon.size].edge >= 0;
      },
      progress);
  EXPECT_GT(*std::min_element(facets_touched.begin(), facets_touched.end()), 5);
  EXPECT_GT(inner_vertices, 20);
  for (int p : {2, 4, 6}) {
    rvd.set_seeds(c.seeds);
    const LpEnergy exact = lp_energy(rvd, c.metrics, p, progress);
    double worst = 0;
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < c.seeds.rows(); ++i)
      for (int k = 0; k < 3; ++k) {
        Points3 moved = c.seeds;
        moved(i, k) += h;
        rvd.set_seeds(moved);
        const double plus = lp_energy(rvd, c.metrics, p, progress).energy;
        moved(i, k) -= 2 * h;
        rvd.set_seeds(moved);
        const double minus = lp_energy(rvd, c.metrics, p, progress).energy;
        worst = std::max(worst, std::abs((plus - minus) / (2 * h) - exact.gradient(i, k)));
      }
    EXPECT_LT(worst, 1e-5 * exact.gradient.cwiseAbs().maxCoeff()) << "p = " << p;
  }
}

TEST(LpCvt, WithTheIdentityAndPEqualTwoItIsTheCvtEnergy) {
  CurvedCase c(30);
  RestrictedVoronoiDiagram<3> rvd(c.sphere.V, c.sphere.F);
  rvd.set_seeds(c.seeds);
  Progress progress;
  const LpEnergy lp = lp_energy(rvd, FacetMetrics(c.metrics.size(), Eigen::Matrix3d::Identity()), 2, progress);
  Points3 gradient;
  const double cvt = cvt_energy(rvd, gradient, progress);
  EXPECT_NEAR(lp.energy, cvt, 1e-12 * cvt);
  EXPECT_LT((lp.gradient - gradient).cwiseAbs().maxCoeff(), 1e-10 * gradient.cwiseAbs().maxCoeff());
}

TEST(LpCvt, LbfgsDecreasesTheEnergy) {
  CurvedCase c(40);
  RestrictedVoronoiDiagram<3> rvd(c.sphere.V, c.sphere.F);
  Progress progress;
  const int p = 6;
  const SeedEnergy<3> energy = [&](const RestrictedVoronoiDiagram<3>& diagram, Points3& gradient, Progress& pr) {
    LpEnergy e = lp_energy(diagram, c.metrics, p, pr);
    gradient = std::move(e.gradient);
    return e.energy;
  };
  rvd.set_seeds(c.seeds);
  const double before = lp_energy(rvd, c.metrics, p, progress).energy;
  CvtOptions options;
  options.lloyd_iterations = 0;
  options.lbfgs_iterations = 30;
  const CvtResult<3> result = minimise_seed_energy<3>(rvd, c.seeds, {}, options, energy, {}, progress);
  EXPECT_GT(result.lbfgs_iterations, 5);
  EXPECT_LT(result.energy, 0.5 * before);
  rvd.set_seeds(result.seeds);
  EXPECT_EQ(lp_energy(rvd, c.metrics, p, progress).energy, result.energy);
}

TEST(LpCvt, ResultsDoNotDependOnTheThreadCount) {
  CurvedCase c(200);
  c.sphere = test::icosphere(4);  // 5120 facets: 20 blocks
  c.metrics.assign(size_t(c.sphere.F.rows()), Eigen::Vector3d(1.4, 0.8, 1).asDiagonal());
  RestrictedVoronoiDiagram<3> rvd(c.sphere.V, c.sphere.F);
  rvd.set_seeds(c.seeds);
  Progress progress;
  const LpEnergy one = tbb::task_arena(1).execute([&] { return lp_energy(rvd, c.metrics, 6, progress); });
  const LpEnergy two = tbb::task_arena(2).execute([&] { return lp_energy(rvd, c.metrics, 6, progress); });
  EXPECT_EQ(one.energy, two.energy);
  EXPECT_TRUE(one.gradient == two.gradient);
}

TEST(LpCvt, RejectsExponentsThatAreNotEvenFromTwoToEight) {
  for (int p : {0, 1, 3, 7, 10}) test::expect_input_error([&] { require_lp_exponent(p); }, "the Lp exponent");
  const Mesh square = test::unit_square_grid(2);
  RestrictedVoronoiDiagram<3> rvd(square.V, square.F);
  rvd.set_seeds(point(0, 0, 0));
  Progress progress;
  test::expect_input_error([&] { lp_energy(rvd, FacetMetrics(1), 4, progress); }, "one metric per facet");
}

TEST(LpCvt, CancelStopsTheComputation) {
  CurvedCase c(20);
  RestrictedVoronoiDiagram<3> rvd(c.sphere.V, c.sphere.F);
  rvd.set_seeds(c.seeds);
  Progress progress;
  progress.cancel();
  EXPECT_THROW(lp_energy(rvd, c.metrics, 4, progress), Cancelled);
}

}  // namespace
}  // namespace tessa
