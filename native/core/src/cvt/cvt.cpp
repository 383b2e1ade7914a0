#include "tessa/cvt.h"

#include <LBFGS.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tessa/errors.h"

namespace tessa {
namespace {

// F and ∇F in the scaled variables z of the free seeds: x_i = z_i · scale_i.
template <int D>
class ScaledEnergy {
 public:
  using Points = typename RestrictedVoronoiDiagram<D>::Points;

  ScaledEnergy(RestrictedVoronoiDiagram<D>& rvd, const SeedEnergy<D>& energy, Points& seeds, const std::vector<int>& free,
               const Eigen::VectorXd& scale, Progress& progress, int& evaluations)
      : rvd_(rvd), energy_(energy), seeds_(seeds), free_(free), scale_(scale), progress_(progress), evaluations_(evaluations) {}

  double operator()(const Eigen::VectorXd& z, Eigen::VectorXd& gradient) {
    for (size_t k = 0; k < free_.size(); ++k) seeds_.row(free_[k]) = z.template segment<D>(D * k).transpose() * scale_[k];
    rvd_.set_seeds(seeds_);
    const double value = energy_(rvd_, seed_gradient_, progress_);
    ++evaluations_;
    gradient.resize(z.size());
    for (size_t k = 0; k < free_.size(); ++k)
      gradient.template segment<D>(D * k) = seed_gradient_.row(free_[k]).transpose() * scale_[k];
    if (value < best_energy_) {
      best_energy_ = value;
      best_ = seeds_;
    }
    return value;
  }
  double best_energy() const { return best_energy_; }
  const Points& best() const { return best_; }

 private:
  RestrictedVoronoiDiagram<D>& rvd_;
  const SeedEnergy<D>& energy_;
  Points& seeds_;
  const std::vector<int>& free_;
  const Eigen::VectorXd& scale_;
  Progress& progress_;
  int& evaluations_;
  Points seed_gradient_;
  double best_energy_ = std::numeric_limits<double>::infinity();
  Points best_;
};

}  // namespace

template <int D>
double cvt_energy(const RestrictedVoronoiDiagram<D>& rvd, typename RestrictedVoronoiDiagram<D>::Points& gradient,
                  Progress& progress) {
  const CellMoments<D> m = cell_moments(rvd, progress);
  gradient.resize(rvd.seeds().rows(), D);
  for (Eigen::Index i = 0; i < gradient.rows(); ++i) gradient.row(i) = 2.0 * (m.mass[i] * rvd.seeds().row(i) - m.moment.row(i));
  return m.energy;
}

template <int D>
CvtResult<D> minimise_seed_energy(RestrictedVoronoiDiagram<D>& rvd, typename RestrictedVoronoiDiagram<D>::Points seeds,
                                  const std::vector<char>& fixed, const CvtOptions& options, const SeedEnergy<D>& seed_energy,
                                  const std::function<void(typename RestrictedVoronoiDiagram<D>::Points&)>& project,
                                  Progress& progress) {
  using Points = typename RestrictedVoronoiDiagram<D>::Points;
  CvtResult<D> result;
  std::vector<int> free;
  for (Eigen::Index i = 0; i < seeds.rows(); ++i)
    if (fixed.empty() || !fixed[i]) free.push_back(int(i));
  const double total = std::max(1, options.lloyd_iterations + options.lbfgs_iterations);

  CellMoments<D> moments;
  for (int iteration = 0; iteration < options.lloyd_iterations && !free.empty(); ++iteration) {
    rvd.set_seeds(seeds);
    moments = cell_moments(rvd, progress);
    ++result.evaluations;
    for (int i : free)
      if (moments.mass[i] > 0) seeds.row(i) = moments.moment.row(i) / moments.mass[i];
    if (project) project(seeds);
    ++result.lloyd_iterations;
    progress.report(result.lloyd_iterations / total);
  }

  if (options.lbfgs_iterations > 0 && !free.empty()) {
    rvd.set_seeds(seeds);
    moments = cell_moments(rvd, progress);
    ++result.evaluations;
    // Scale so that the Hessian is near the identity and the first step has the length of a Lloyd step.
    Eigen::VectorXd scale(free.size());
    double lloyd_step2 = 0;
    const double mean_mass = std::max(moments.mass.sum() / double(seeds.rows()), std::numeric_limits<double>::min());
    for (size_t k = 0; k < free.size(); ++k) {
      const int i = free[k];
      const double mass = std::max(moments.mass[i], 1e-3 * mean_mass);
      scale[k] = 1.0 / std::sqrt(2 * mass);
      lloyd_step2 += (seeds.row(i) - moments.moment.row(i) / mass).squaredNorm() * 2 * mass;
    }
    const double lloyd_step = std::sqrt(lloyd_step2);
    if (lloyd_step > 0) scale *= lloyd_step;

    Eigen::VectorXd z(D * free.size());
    for (size_t k = 0; k < free.size(); ++k) z.template segment<D>(D * k) = seeds.row(free[k]).transpose() / scale[k];

    LBFGSpp::LBFGSParam<double> param;
    param.m = options.lbfgs_history;
    param.epsilon = 0;
    param.epsilon_rel = 0;
    param.past = 0;
    param.max_iterations = options.lbfgs_iterations;
    param.max_linesearch = options.max_line_search;
    param.min_step = 1e-12;
    LBFGSpp::LBFGSSolver<double> solver(param);
    int evaluations = 0;
    ScaledEnergy<D> energy(rvd, seed_energy, seeds, free, scale, progress, evaluations);
    // Progress by evaluations: about one per iteration.
    Progress::Phase phase = progress.phase(options.lloyd_iterations / total, 1.0);
    ScaledEnergy<D>* energy_ptr = &energy;
    auto reporting = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
      const double value = (*energy_ptr)(x, g);
      progress.report(std::min(1.0, double(evaluations) / double(options.lbfgs_iterations + 1)));
      return value;
    };
    double fx = 0;
    try {
      result.lbfgs_iterations = solver.minimize(reporting, z, fx);
    } catch (const std::runtime_error&) {
      // The line search found no decrease: converged to rounding. The best point is kept below.
      // (Cancelled derives from runtime_error and must go on.)
      if (progress.cancelled()) throw;
      result.lbfgs_iterations = options.lbfgs_iterations;
    } catch (const InputError&) {
      throw;
    } catch (const std::logic_error&) {
      // The search direction does not descend: F is only piecewise C² where cells appear or vanish,
      // which few seeds on a small surface meet. The best point so far is kept below.
      result.lbfgs_iterations = options.lbfgs_iterations;
    }
    result.evaluations += evaluations;
    if (energy.best().rows() == seeds.rows()) seeds = energy.best();
    result.energy = energy.best_energy();
  } else {
    rvd.set_seeds(seeds);
    Points gradient;
    result.energy = seed_energy(rvd, gradient, progress);
    ++result.evaluations;
  }
  result.seeds = std::move(seeds);
  return result;
}

template double cvt_energy(const RestrictedVoronoiDiagram<3>&, RestrictedVoronoiDiagram<3>::Points&, Progress&);
template double cvt_energy(const RestrictedVoronoiDiagram<6>&, RestrictedVoronoiDiagram<6>::Points&, Progress&);
template CvtResult<3> minimise_seed_energy(RestrictedVoronoiDiagram<3>&, RestrictedVoronoiDiagram<3>::Points,
    const std::vector<char>&, const CvtOptions&, const SeedEnergy<3>&,
    const std::function<void(RestrictedVoronoiDiagram<3>::Points&)>&, Progress&);
template CvtResult<6> minimise_seed_energy(RestrictedVoronoiDiagram<6>&, RestrictedVoronoiDiagram<6>::Points,
    const std::vector<char>&, const CvtOptions&, const SeedEnergy<6>&,
    const std::function<void(RestrictedVoronoiDiagram<6>::Points&)>&, Progress&);

}  // namespace tessa
