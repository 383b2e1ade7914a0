// Centroidal Voronoi tessellation of seeds restricted to a surface: Lloyd relaxation, then L-BFGS
// on the CVT energy F = Σ_i ∫_{Vor(i)∩S} ρ(x)‖x − x_i‖² dx (or on another energy of the seeds, such
// as Lp-CVT's, lp_cvt.h).
//
// Lloyd moves each seed to its cell's centroid (Lloyd 1982; Du, Faber, Gunzburger, SIAM Review
// 1999), which decreases F but converges linearly. F is C² (Liu, Wang, Lévy, Sun, Yan, Lu, Yang,
// ACM TOG 2009), so quasi-Newton iterations then converge much faster. L-BFGS runs on variables
// scaled by √(2 m_i) — the diagonal of F's Hessian — so that its first step is a Lloyd step and
// cells of different mass are equally well conditioned.
#pragma once

#include <functional>
#include <vector>

#include "tessa/restricted_voronoi.h"

namespace tessa {

struct CvtOptions {
  int lloyd_iterations = 5;
  int lbfgs_iterations = 30;
  int lbfgs_history = 7;     // corrections kept by L-BFGS
  int max_line_search = 10;  // energy evaluations per L-BFGS iteration at most
};

template <int D>
struct CvtResult {
  typename RestrictedVoronoiDiagram<D>::Points seeds;
  double energy = 0;
  int lloyd_iterations = 0;
  int lbfgs_iterations = 0;
  int evaluations = 0;  // restricted Voronoi diagrams computed
};

// The energy of the seeds of `rvd` and its gradient with respect to each of them (n×D).
template <int D>
using SeedEnergy = std::function<double(const RestrictedVoronoiDiagram<D>& rvd,
                                        typename RestrictedVoronoiDiagram<D>::Points& gradient, Progress& progress)>;

// The CVT energy F and its gradient 2·(m_i·x_i − ∫ρx) (cell_moments).
template <int D>
double cvt_energy(const RestrictedVoronoiDiagram<D>& rvd, typename RestrictedVoronoiDiagram<D>::Points& gradient,
                  Progress& progress);

// Optimises the seeds whose `fixed` flag is 0 (empty `fixed`: all): Lloyd steps, then L-BFGS on
// `energy`. `project`, when given, maps the seeds back onto the surface after each Lloyd step
// (constrained CVT); L-BFGS runs in the ambient space and the caller projects its result. The
// Lloyd steps and the scaling of L-BFGS's variables come from the CVT energy whatever `energy` is:
// for an energy whose minimisers are near the CVT's (Lp-CVT), its first step then has the length of a
// Lloyd step. Reports progress over Lloyd and L-BFGS; result.energy is `energy`'s.
template <int D>
CvtResult<D> minimise_seed_energy(
    RestrictedVoronoiDiagram<D>& rvd, typename RestrictedVoronoiDiagram<D>::Points seeds, const std::vector<char>& fixed,
    const CvtOptions& options, const SeedEnergy<D>& energy,
    const std::function<void(typename RestrictedVoronoiDiagram<D>::Points&)>& project, Progress& progress);

extern template double cvt_energy(const RestrictedVoronoiDiagram<3>&, RestrictedVoronoiDiagram<3>::Points&, Progress&);
extern template double cvt_energy(const RestrictedVoronoiDiagram<6>&, RestrictedVoronoiDiagram<6>::Points&, Progress&);
extern template CvtResult<3> minimise_seed_energy(RestrictedVoronoiDiagram<3>&, RestrictedVoronoiDiagram<3>::Points,
    const std::vector<char>&, const CvtOptions&, const SeedEnergy<3>&,
    const std::function<void(RestrictedVoronoiDiagram<3>::Points&)>&, Progress&);
extern template CvtResult<6> minimise_seed_energy(RestrictedVoronoiDiagram<6>&, RestrictedVoronoiDiagram<6>::Points,
    const std::vector<char>&, const CvtOptions&, const SeedEnergy<6>&,
    const std::function<void(RestrictedVoronoiDiagram<6>::Points&)>&, Progress&);

}  // namespace tessa
