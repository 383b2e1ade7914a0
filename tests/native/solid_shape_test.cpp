// SolidShape's exact tests on spheres, where the answers follow from the radii: unit icospheres,
// whose faces lie between their inradius (0.93 for 1 subdivision, 0.98 for 2, 0.995 for 3) and 1.

#include "pack/solid_shape.h"

#include <gtest/gtest.h>

#include "tessa/errors.h"
#include "test_support.h"

namespace tessa::pack {
namespace {

Placement at(double x, double y, double z, double scale) {
  Placement p;
  p.centre = Eigen::Vector3d(x, y, z);
  p.scale = scale;
  return p;
}

TEST(SolidShape, SpheresConflictWhenCloserThanTheirRadiiOrTheGap) {
  Progress progress;
  const SolidShape sphere(test::icosphere(2), Eigen::Vector3d::Zero(), progress);
  EXPECT_FALSE(sphere.conflicts(at(0, 0, 0, 1), sphere, at(2.1, 0, 0, 1), 0));
  EXPECT_TRUE(sphere.conflicts(at(0, 0, 0, 1), sphere, at(1.9, 0, 0, 1), 0));
  // Their surfaces are at most 2.1 − 2 · 0.98 = 0.14 apart.
  EXPECT_TRUE(sphere.conflicts(at(0, 0, 0, 1), sphere, at(2.1, 0, 0, 1), 0.2));
  // One inside the other, their surfaces apart: nested.
  EXPECT_TRUE(sphere.conflicts(at(0, 0, 0, 1), sphere, at(0.1, 0, 0, 0.3), 0));
  EXPECT_TRUE(sphere.conflicts(at(0.1, 0, 0, 0.3), sphere, at(0, 0, 0, 1), 0));
}

TEST(SolidShape, AnObjectEscapesAContainerWhenItCrossesComesCloseOrLiesOutside) {
  Progress progress;
  const SolidShape container(test::icosphere(3), Eigen::Vector3d::Zero(), progress);
  const SolidShape ball(test::icosphere(1), Eigen::Vector3d::Zero(), progress);
  EXPECT_FALSE(container.escapes(ball, at(0, 0, 0, 0.1), 0));
  EXPECT_TRUE(container.escapes(ball, at(0.95, 0, 0, 0.1), 0));  // reaches 1.05
  EXPECT_TRUE(container.escapes(ball, at(0, 3, 0, 0.1), 0));     // wholly outside
  // The ball at 0.8 reaches between 0.893 and 0.9, the container's surface lies between 0.995 and 1.
  EXPECT_FALSE(container.escapes(ball, at(0.8, 0, 0, 0.1), 0.05));
  EXPECT_TRUE(container.escapes(ball, at(0.8, 0, 0, 0.1), 0.15));
}

TEST(SolidShape, InwardPointsAwayFromTheNearestSurface) {
  Progress progress;
  const SolidShape container(test::icosphere(3), Eigen::Vector3d::Zero(), progress);
  EXPECT_LT((container.inward(Eigen::Vector3d(0.6, 0, 0)) - Eigen::Vector3d(-1, 0, 0)).norm(), 0.05);
  EXPECT_LT((container.inward(Eigen::Vector3d(0, -0.6, 0.0)) - Eigen::Vector3d(0, 1, 0)).norm(), 0.05);
}

TEST(SolidShape, BuildingStopsWhenCancelled) {
  Progress progress;
  progress.cancel();
  EXPECT_THROW(SolidShape(test::icosphere(2), Eigen::Vector3d::Zero(), progress), Cancelled);
}

}  // namespace
}  // namespace tessa::pack
