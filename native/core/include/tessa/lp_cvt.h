// Lp centroidal Voronoi tessellation: the energy F_p = Σ_i ∫_{Vor(i)∩S} ‖M(x)(x − x_i)‖_p^p dx over
// the restricted Voronoi diagram of seeds on a triangle surface, with one 3×3 matrix M_f per facet,
// and its exact gradient (Lévy & Liu, "Lp centroidal Voronoi tessellation and its applications",
// ACM TOG / SIGGRAPH 2010).
//
// For even p, ‖y‖_p^p = Σ_k y_k^p, and each term is a polynomial of degree p in x over each
// triangle of a restricted polygon's fan, integrated exactly. The restricted Voronoi vertices move
// with the seeds (a bisector meeting a facet edge with two seeds, two bisectors meeting inside a
// facet with three); unlike the L2 energy with M = I, their terms do not cancel, and the gradient
// includes them. M's rows are the directions the cells' sides align with: for large p, cells tend
// to squares (cubes) in the metric M, aligned with its rows.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "tessa/progress.h"
#include "tessa/restricted_voronoi.h"

namespace tessa {

// Per facet, its matrix M_f (rows: the directions, their lengths the metric's scale along them).
using FacetMetrics = std::vector<Eigen::Matrix3d>;

struct LpEnergy {
  double energy = 0;
  RestrictedVoronoiDiagram<3>::Points gradient;  // n×3, with respect to each seed
};

// F_p and ∇F_p for the seeds of `rvd`, which must be an ordinary diagram (set without power
// weights). `metrics` has one matrix per facet; `p` is even, 2 to 8. The facets' density is not
// used: scale M_f to refine. Parallel over the diagram's blocks, deterministic.
LpEnergy lp_energy(const RestrictedVoronoiDiagram<3>& rvd, const FacetMetrics& metrics, int p, Progress& progress);

// Throws InputError unless p is an even integer from 2 to 8.
void require_lp_exponent(int p);

}  // namespace tessa
