// Constrained centroidal Delaunay mesh optimisation of a triangle surface mesh.
//
// Alternates the two steps of Chen, Cao, Wang, "Isotropic surface remeshing using constrained
// centroidal Delaunay mesh" (CGF 2012): make the mesh Delaunay by edge flips (an edge flips when the
// angles facing it sum to more than π), then move each free vertex to the density-weighted centroid
// of its one-ring and back onto the surface. It minimises Σ_i ∫_{Ω_i} ρ‖x − x_i‖² over the one-rings
// Ω_i, and removes the obtuse triangles a restricted Delaunay triangulation keeps where its Voronoi
// pattern has defects. Locked edges (creases, boundaries) never flip; fixed vertices never move.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "tessa/progress.h"
#include "tessa/triangle_connectivity.h"

namespace tessa {

struct CcdmOptions {
  int iterations = 10;
  // A flip must not bend the surface: the two new faces may differ in normal by at most this.
  double max_flip_dihedral_deg = 25;
};

// V, F: an edge-manifold, consistently oriented mesh, improved in place. `fixed` per vertex;
// `locked(a, b)` for edges that must stay; `project(v, p)` maps a new position p of vertex v onto
// the surface; `density` per vertex (empty: uniform).
void centroidal_delaunay_smoothing(Eigen::MatrixXd& V, Eigen::MatrixXi& F, const std::vector<char>& fixed,
                                   const std::function<bool(int a, int b)>& locked,
                                   const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project,
                                   const Eigen::VectorXd& density, const CcdmOptions& options, Progress& progress);

// Flips edges so that each (a, b) in `edges` that is missing becomes an edge, where a single flip of
// the edge crossing it does it. Returns how many are still missing.
int recover_edges(const Eigen::MatrixXd& V, Eigen::MatrixXi& F, const std::vector<std::pair<int, int>>& edges);

// Whether flipping half-edge h of `mesh` keeps the surface: both new faces non-degenerate, facing
// like the old ones, and bent against each other by at most the angle of `cos_max_dihedral`.
bool flip_keeps_surface(const Eigen::MatrixXd& V, const TriangleConnectivity& mesh, int h, double cos_max_dihedral);

}  // namespace tessa
