#include "tessa/sample_elimination.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tessa/parallel.h"

namespace tessa {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// n uniform random points of the unit square at height z.
Points random_square(int n, double z, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Points P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << uniform(random), uniform(random), z;
  return P;
}

double smallest_distance(const Points& P, const std::vector<int>& subset) {
  double least = HUGE_VAL;
  for (size_t a = 0; a < subset.size(); ++a)
    for (size_t b = a + 1; b < subset.size(); ++b)
      least = std::min(least, (P.row(subset[a]) - P.row(subset[b])).norm());
  return least;
}

// 400 points kept of 1,600 in the unit square, at the hexagonal spacing of 400 points there
// (0.0537). 400 random points come as close as 0.0008 in this set; those kept are blue noise, no
// two nearer than about half the spacing.
TEST(SampleElimination, KeepsPointsApartAtTheSpacing) {
  const int n = 1600, count = 400;
  const double spacing = std::sqrt(2.0 / (std::sqrt(3.0) * count));
  const Points P = random_square(n, 0, 1);
  const Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(n, 3);
  const std::vector<int> kept = eliminate_samples(P, normals, Eigen::VectorXd::Constant(n, spacing), 0, count);
  ASSERT_EQ(kept.size(), size_t(count));
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  std::vector<int> random_subset(count);
  for (int i = 0; i < count; ++i) random_subset[size_t(i)] = i;
  EXPECT_LT(smallest_distance(P, random_subset), 0.2 * spacing);
  EXPECT_GT(smallest_distance(P, kept), 0.5 * spacing);
}

// The fixed points stay, and no free point near them does: a fixed point on a line at x = 0.5
// every half spacing crowds out the points beside it.
TEST(SampleElimination, FixedPointsStayAndCrowdTheOthers) {
  const int free = 1600, count = 400;
  const double spacing = std::sqrt(2.0 / (std::sqrt(3.0) * count));
  const int line = int(std::ceil(1.0 / (0.5 * spacing)));
  Points P(line + free, 3);
  for (int i = 0; i < line; ++i) P.row(i) << 0.5, (i + 0.5) / line, 0;
  P.bottomRows(free) = random_square(free, 0, 2);
  const Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(P.rows(), 3);
  const std::vector<int> kept =
      eliminate_samples(P, normals, Eigen::VectorXd::Constant(P.rows(), spacing), line, line + count);
  ASSERT_EQ(kept.size(), size_t(line + count));
  for (int i = 0; i < line; ++i) EXPECT_EQ(kept[size_t(i)], i);
  for (size_t k = size_t(line); k < kept.size(); ++k)
    EXPECT_GT(std::abs(P(kept[k], 0) - 0.5), 0.25 * spacing) << "point " << kept[k];
}

// Two sheets 0.001 apart, facing away from each other, with the same points: they do not crowd
// each other, and each keeps half of the count, as evenly spread as a sheet alone.
TEST(SampleElimination, SheetsFacingAwayDoNotCrowdEachOther) {
  const int per_sheet = 1200, count = 600;
  const double spacing = std::sqrt(2.0 / (std::sqrt(3.0) * (count / 2)));
  Points P(2 * per_sheet, 3);
  P.topRows(per_sheet) = random_square(per_sheet, 0, 3);
  P.bottomRows(per_sheet) = P.topRows(per_sheet);
  P.bottomRows(per_sheet).col(2).setConstant(0.001);
  Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(P.rows(), 3);
  normals.topRows(per_sheet).col(2).setConstant(-1);
  normals.bottomRows(per_sheet).col(2).setConstant(1);
  const std::vector<int> kept = eliminate_samples(P, normals, Eigen::VectorXd::Constant(P.rows(), spacing), 0, count);
  std::vector<int> lower, upper;
  for (int i : kept) (i < per_sheet ? lower : upper).push_back(i);
  EXPECT_NEAR(double(lower.size()), count / 2.0, 0.05 * count);
  EXPECT_GT(smallest_distance(P, lower), 0.5 * spacing);
  EXPECT_GT(smallest_distance(P, upper), 0.5 * spacing);
}

TEST(SampleElimination, SameResultOnAnyThreadCount) {
  const int n = 20000;
  const Points P = random_square(n, 0, 4);
  Eigen::VectorXd spacing(n);
  for (int i = 0; i < n; ++i) spacing[i] = 0.01 * (1 + P(i, 0));  // graded: denser to the left
  const Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(n, 3);
  auto kept = [&](int threads) {
    std::vector<int> result;
    with_threads(threads, [&] { result = eliminate_samples(P, normals, spacing, 0, n / 4); });
    return result;
  };
  const std::vector<int> one = kept(1);
  EXPECT_EQ(one.size(), size_t(n / 4));
  EXPECT_EQ(one, kept(2));
}

TEST(SampleElimination, KeepsAllWhenAskedForMore) {
  const Points P = random_square(10, 0, 5);
  const std::vector<int> kept = eliminate_samples(P, Eigen::MatrixXd::Zero(10, 3), Eigen::VectorXd::Constant(10, 0.5), 0, 20);
  EXPECT_EQ(kept.size(), 10u);
}

}  // namespace
}  // namespace tessa
