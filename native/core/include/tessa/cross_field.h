// A smooth cross field on a triangle surface from the principal directions where they are reliable.
//
// The principal directions mean something where the surface is clearly anisotropic and nothing on
// flat or umbilic parts; quads and Lp-CVT cells follow a cross field (a direction up to quarter
// turns), so each vertex's direction is stored as the unit complex number e^{4iθ} in its tangent
// frame, and a few Jacobi passes average it with its neighbours' (carried over by projection onto
// the tangent plane), each vertex keeping its own direction with a weight growing with its
// anisotropy. Directions spread from the anisotropic parts into the flat ones and quarter turns
// cancel out (Hertzmann & Zorin, "Illustrating smooth surfaces", SIGGRAPH 2000; the cross fields of
// Lévy & Liu, "Lp centroidal Voronoi tessellation and its applications", SIGGRAPH 2010).
#pragma once

#include <Eigen/Core>

#include "tessa/curvature.h"

namespace tessa {

struct CrossFieldOptions {
  int iterations = 100;      // Jacobi passes: directions spread about this many edges
  double anchor = 4;         // weight of a vertex's own direction at anisotropy 1, against each neighbour's 1
};

// Per vertex of (V, F) a unit tangent direction (either of the four of its cross), from the field's
// direction1 weighted by its anisotropy. Where no vertex of a component is anisotropic, the field's
// own (arbitrary but deterministic) frame is kept. Never NaN.
Eigen::MatrixXd smooth_cross_field(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const CurvatureField& field,
                                   const CrossFieldOptions& options = {});

// The same from per-face directions (m×3, e.g. painted by a user; zero rows: no preference) instead
// of the principal directions: each vertex starts from the cross mean of its faces' directions in
// its tangent plane (the field's normal), and the vertices whose faces give none take theirs from
// the smoothing. Never NaN.
Eigen::MatrixXd cross_field_of_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const CurvatureField& field,
                                     const Eigen::MatrixXd& face_directions, const CrossFieldOptions& options = {});

}  // namespace tessa
