// Fitting a mesh's vertices to the surface it approximates.
//
// A mesh whose vertices lie on a curved surface lies inside it where it is convex and outside where
// it is concave: its distance to the surface is all on one side, up to the chordal error between the
// vertices. Moving the vertices to minimise the distance energy of Hoppe, DeRose, Duchamp, McDonald,
// Stuetzle ("Mesh optimization", SIGGRAPH 1993), with the connectivity fixed, puts the mesh on both
// sides and evens the distances out. Here the energy is Σ |r|^p over samples of the surface, r a
// sample's offset from its nearest point on the mesh, minimised by iteratively reweighted least
// squares: p = 2 is Hoppe's, a larger p weighs the largest distances, those the Hausdorff distance
// measures. Each iteration moves every vertex by a fraction of the mean of the residuals of the
// samples around it, weighted by their barycentric coordinates: interior vertices and corners along
// their normal, so that the triangles keep their shape; vertices on boundaries and creases across
// the curve but not along it, so that a rim follows the notches of the surface's own boundary and a
// crease bulges out as the surface does. The interior vertices nearest to the farthest samples
// (within 0.7 of the largest distance) move freely, sideways too: a groove narrower than an edge is
// followed only by a vertex that slides into it. A move is kept only when it leaves the triangles
// around the vertex unfolded and no worse than the targets of the small-angle repair, and the
// vertex no farther from the surface than the samples around it are from the mesh; a free move
// that is not kept is tried again along the normal.
#pragma once

#include <Eigen/Core>
#include <functional>

#include "tessa/progress.h"

namespace tessa {

struct SurfaceFitOptions {
  int iterations = 8;
  // Samples of the surface per mean face area of the mesh (each surface facet has at least one).
  // Fewer leave the farthest points of large surface facets, which the energy is after, between
  // samples.
  double samples_per_face = 8;
  // Even p of the energy Σ |r|^p over the samples' distances r to the mesh, minimised by reweighted
  // least squares: 2 is Hoppe's; larger p evens out the largest distances, which the Hausdorff
  // distance measures.
  int exponent = 6;
  // A move may not take the triangles around the vertex below these (where they were not already;
  // min_quality 0: no bound on Q).
  double min_angle_deg = 30;
  double min_quality = 0.5;
};

// V, F: the mesh, moved in place (F's faces have three distinct vertices). SV, SF: the surface,
// with at least one facet of positive area. `locked(a, b)` for the mesh's crease edges;
// `project(v, p)` maps a position p of vertex v to the nearest point of the surface. Deterministic
// for any thread count.
void fit_to_surface(Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd& SV, const Eigen::MatrixXi& SF,
                    const std::function<bool(int a, int b)>& locked,
                    const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project,
                    const SurfaceFitOptions& options, Progress& progress);

}  // namespace tessa
