// Small dense linear programs, solved by GLPK's simplex on their dual: the fitting step of packing,
// where an object's translation, rotation and scale are chosen to maximise its scale inside a
// convex cell (a few variables, hundreds of rows).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace tessa::pack {

// maximise objective·x subject to A·x ≤ b and lower ≤ x ≤ upper (±infinity for no bound).
struct LinearProgram {
  Eigen::VectorXd objective;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::VectorXd lower, upper;
};

// The optimal x, or nothing when the program is infeasible or unbounded or the solver fails. Safe to call from
// many threads at once (GLPK keeps its state per thread).
std::optional<Eigen::VectorXd> maximise(const LinearProgram& program);

}  // namespace tessa::pack
