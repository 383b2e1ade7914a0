#include "tessa/nearest_neighbors.h"

#include <gtest/gtest.h>

#include <random>

namespace tessa {
namespace {

// Ten points at x = 0, 1, ..., 9: the answers are known by hand.
PointIndex<3>::Points points_on_a_line() {
  PointIndex<3>::Points P = PointIndex<3>::Points::Zero(10, 3);
  for (int i = 0; i < 10; ++i) P(i, 0) = i;
  return P;
}

TEST(PointIndex, NearestWithinARadiusStopsAtTheRadius) {
  const PointIndex<3>::Points P = points_on_a_line();
  const PointIndex<3> index(P);
  const double query[3] = {2.2, 0, 0};
  uint32_t found[4];
  double squared[4];
  // Within 1: x = 2 and 3 (0.2 and 0.8 away); x = 1 is 1.2 away.
  ASSERT_EQ(index.nearest(query, 4, 1.0, found, squared), 2);
  EXPECT_EQ(found[0], 2u);
  EXPECT_EQ(found[1], 3u);
  EXPECT_NEAR(squared[0], 0.04, 1e-12);
  EXPECT_NEAR(squared[1], 0.64, 1e-12);
  // More points in the radius than asked for: the k nearest of them.
  ASSERT_EQ(index.nearest(query, 3, 100.0, found, squared), 3);
  EXPECT_EQ(found[0], 2u);
  EXPECT_EQ(found[1], 3u);
  EXPECT_EQ(found[2], 1u);
  // None in the radius.
  const double far[3] = {4.5, 3, 0};
  EXPECT_EQ(index.nearest(far, 4, 4.0, found, squared), 0);
}

// The search within a radius gives the plain k nearest, cut at the radius.
TEST(PointIndex, NearestWithinARadiusAgreesWithThePlainSearch) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PointIndex<3>::Points P(2000, 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) << unit(random), unit(random), unit(random);
  const PointIndex<3> index(P);
  for (int trial = 0; trial < 200; ++trial) {
    const double query[3] = {1.4 * unit(random) - 0.2, 1.4 * unit(random) - 0.2, 1.4 * unit(random) - 0.2};
    const double squared_radius = 0.01 * unit(random);
    uint32_t plain[8], bounded[8];
    double plain_squared[8], bounded_squared[8];
    const int all = index.nearest(query, 8, plain, plain_squared);
    int within = 0;
    while (within < all && plain_squared[within] < squared_radius) ++within;
    ASSERT_EQ(index.nearest(query, 8, squared_radius, bounded, bounded_squared), within) << trial;
    for (int k = 0; k < within; ++k) {
      EXPECT_EQ(bounded[k], plain[k]) << trial;
      EXPECT_EQ(bounded_squared[k], plain_squared[k]) << trial;
    }
  }
}

}  // namespace
}  // namespace tessa
