// The packing's linear programs, on programs whose optimum is known by hand.
#include "pack/linear_program.h"

#include <gtest/gtest.h>

#include <limits>

namespace tessa::pack {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

LinearProgram program(Eigen::VectorXd objective, Eigen::MatrixXd A, Eigen::VectorXd b, Eigen::VectorXd lower,
                      Eigen::VectorXd upper) {
  return {std::move(objective), std::move(A), std::move(b), std::move(lower), std::move(upper)};
}

TEST(LinearProgram, FindsTheOptimalVertex) {
  // max x + y with x + 2y ≤ 4, 3x + y ≤ 6, x, y ≥ 0: where the two rows meet, (8/5, 6/5).
  Eigen::MatrixXd A(2, 2);
  A << 1, 2, 3, 1;
  const auto x = maximise(program(Eigen::Vector2d(1, 1), A, Eigen::Vector2d(4, 6), Eigen::Vector2d(0, 0),
                                  Eigen::Vector2d(kInfinity, kInfinity)));
  ASSERT_TRUE(x);
  EXPECT_NEAR((*x)[0], 1.6, 1e-9);
  EXPECT_NEAR((*x)[1], 1.2, 1e-9);
}

TEST(LinearProgram, BoundsAloneAndFixedVariables) {
  // max 2x − y over x in [−1, 3], y in [1, 5], no rows: (3, 1).
  const auto corner = maximise(program(Eigen::Vector2d(2, -1), Eigen::MatrixXd(0, 2), Eigen::VectorXd(0),
                                       Eigen::Vector2d(-1, 1), Eigen::Vector2d(3, 5)));
  ASSERT_TRUE(corner);
  EXPECT_NEAR((*corner)[0], 3, 1e-9);
  EXPECT_NEAR((*corner)[1], 1, 1e-9);
  // max x + y with x fixed at 0.5 and x + y ≤ 2, y free: y = 1.5.
  const auto fixed = maximise(program(Eigen::Vector2d(1, 1), Eigen::RowVector2d(1, 1), Eigen::VectorXd::Constant(1, 2),
                                      Eigen::Vector2d(0.5, -kInfinity), Eigen::Vector2d(0.5, kInfinity)));
  ASSERT_TRUE(fixed);
  EXPECT_NEAR((*fixed)[0], 0.5, 1e-9);
  EXPECT_NEAR((*fixed)[1], 1.5, 1e-9);
}

TEST(LinearProgram, TheLargestBallInACube) {
  // A fit's program: centre c free and scale s ≥ 0 of a ball of radius 1 (support 1 in every
  // direction) inside [0, 2]³, n·c + s ≤ d for each wall: s = 1 at the cube's centre.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 4);
  Eigen::VectorXd b(6);
  for (int axis = 0; axis < 3; ++axis) {
    A(2 * axis, axis) = 1, A(2 * axis, 3) = 1, b[2 * axis] = 2;
    A(2 * axis + 1, axis) = -1, A(2 * axis + 1, 3) = 1, b[2 * axis + 1] = 0;
  }
  const auto x = maximise(program(Eigen::Vector4d(0, 0, 0, 1), A, b, Eigen::Vector4d(-kInfinity, -kInfinity, -kInfinity, 0),
                                  Eigen::Vector4d(kInfinity, kInfinity, kInfinity, 10)));
  ASSERT_TRUE(x);
  EXPECT_NEAR((*x)[3], 1, 1e-9);
  EXPECT_NEAR((x->head<3>() - Eigen::Vector3d::Ones()).norm(), 0, 1e-9);
}

TEST(LinearProgram, InfeasibleOrUnboundedGivesNothing) {
  // x ≤ −1 with x ≥ 0.
  EXPECT_FALSE(maximise(program(Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, -1),
                                Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, kInfinity))));
  // max x with x ≥ 0 alone.
  EXPECT_FALSE(maximise(program(Eigen::VectorXd::Ones(1), Eigen::MatrixXd(0, 1), Eigen::VectorXd(0),
                                Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, kInfinity))));
}

}  // namespace
}  // namespace tessa::pack
