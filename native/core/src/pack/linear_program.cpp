#include "linear_program.h"

#include <glpk.h>

#include <cmath>
#include <memory>
#include <vector>

namespace tessa::pack {

std::optional<Eigen::VectorXd> maximise(const LinearProgram& program) {
  const int rows = int(program.A.rows()), cols = int(program.A.cols());
  glp_term_out(GLP_OFF);  // GLPK's terminal output is per thread, on by default
  // GLPK solves the dual program: minimise b'·y over y ≥ 0 with A'ᵀ·y = objective, where A'·x ≤ b'
  // is A·x ≤ b with the finite bounds as rows; x is then the duals of its rows. Its basis has one
  // row per variable of x (4 or 7 for a fit), where the program's own has one per row (hundreds).
  // GLPK's sparse arrays are 1-based, with an unused entry 0.
  std::vector<int> ia(1), ja(1);
  std::vector<double> ar(1), cost;
  ia.reserve(size_t(rows) * cols + 2 * cols + 1), ja.reserve(ia.capacity()), ar.reserve(ia.capacity());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j)
      if (program.A(i, j) != 0) ia.push_back(j + 1), ja.push_back(int(cost.size()) + 1), ar.push_back(program.A(i, j));
    cost.push_back(program.b[i]);
  }
  auto bound = [&](int j, double sign, double value) {
    ia.push_back(j + 1), ja.push_back(int(cost.size()) + 1), ar.push_back(sign), cost.push_back(sign * value);
  };
  for (int j = 0; j < cols; ++j) {
    if (std::isfinite(program.upper[j])) bound(j, 1, program.upper[j]);
    if (std::isfinite(program.lower[j])) bound(j, -1, program.lower[j]);
  }
  std::unique_ptr<glp_prob, decltype(&glp_delete_prob)> lp(glp_create_prob(), &glp_delete_prob);
  glp_set_obj_dir(lp.get(), GLP_MIN);
  glp_add_rows(lp.get(), cols);
  for (int j = 0; j < cols; ++j) glp_set_row_bnds(lp.get(), j + 1, GLP_FX, program.objective[j], program.objective[j]);
  if (!cost.empty()) glp_add_cols(lp.get(), int(cost.size()));
  for (size_t k = 0; k < cost.size(); ++k) {
    glp_set_col_bnds(lp.get(), int(k) + 1, GLP_LO, 0.0, 0.0);
    glp_set_obj_coef(lp.get(), int(k) + 1, cost[k]);
  }
  glp_load_matrix(lp.get(), int(ar.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parameters;
  glp_init_smcp(&parameters);
  parameters.msg_lev = GLP_MSG_OFF;
  // Packing programs are highly degenerate (many supports touch at once), where the simplex can
  // stall: bound its pivots, and on failure try the dual simplex from a fresh basis.
  parameters.it_lim = 50 * (int(cost.size()) + cols) + 100;
  glp_scale_prob(lp.get(), GLP_SF_AUTO);
  bool solved = glp_simplex(lp.get(), &parameters) == 0 && glp_get_status(lp.get()) == GLP_OPT;
  if (!solved) {
    glp_adv_basis(lp.get(), 0);
    parameters.meth = GLP_DUALP;
    solved = glp_simplex(lp.get(), &parameters) == 0 && glp_get_status(lp.get()) == GLP_OPT;
  }
  if (!solved) return std::nullopt;
  Eigen::VectorXd x(cols);
  for (int j = 0; j < cols; ++j) x[j] = glp_get_row_dual(lp.get(), j + 1);
  return x;
}

}  // namespace tessa::pack
