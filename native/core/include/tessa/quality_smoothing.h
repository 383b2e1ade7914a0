// Smoothing of a surface mesh that raises the quality of its triangles directly.
//
// Centroidal smoothing spaces the vertices evenly, but the triangles around vertices of valence
// other than six stay skewed, and they are about half of a remeshed surface's triangles.
// Optimisation-based smoothing (Freitag, Jones, Plassmann, "An efficient parallel algorithm for mesh
// smoothing", IMR 1995) moves each vertex where a measure of the triangles around it is best; here
// the measure is their summed Q (quality.h), so that the mean Q of the mesh rises, and the search is a
// compass search in the tangent plane, each trial projected onto the surface. As in Freitag et al.,
// the vertices move by independent sets (colours of the vertex graph), in parallel within a set, so
// the result does not depend on the thread count. Vertices where the surface bends within their
// one-ring stay: there the mesh's distance to the surface depends on where they are.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "tessa/progress.h"

namespace tessa {

struct QualitySmoothingOptions {
  int iterations = 5;
  // A move may not take a triangle around the vertex below this angle, or this Q, where none was
  // below it.
  double min_angle_deg = 30;
  double min_quality = 0.7;
  // Vertices whose faces turn from their normal by more than this stay where they are.
  double max_bend_deg = 20;
};

// V, F: an edge-manifold, consistently oriented mesh; V is moved in place. `fixed` per vertex;
// `project(v, p)` maps a new position p of vertex v onto the surface (and is called from several
// threads, for different vertices).
void quality_smoothing(Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<char>& fixed,
                       const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project,
                       const QualitySmoothingOptions& options, Progress& progress);

}  // namespace tessa
