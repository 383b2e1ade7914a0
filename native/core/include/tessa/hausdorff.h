// Two-sided Hausdorff distance between triangle surfaces, to a certified tolerance.
//
// Branch and bound over the triangles of each surface (Tang, Lee, Kim, "Interactive Hausdorff
// distance computation for general polygonal models", SIGGRAPH 2009): the largest distance to the
// other surface evaluated at any point is a lower bound L; a triangle whose upper bound is at most
// L + tolerance cannot hold a farther point and is done, the others are split into four and their
// new corners evaluated, until none is left. The true one-sided distance is then in
// [L, L + tolerance]. Each evaluation is exact, from a CGAL AABB tree; no randomness is involved,
// and the result does not depend on the thread count.
#pragma once

#include "tessa/mesh.h"
#include "tessa/progress.h"

namespace tessa {

struct HausdorffDistance {
  double a_to_b = 0;  // sup over A of the distance to B, from below, within the tolerance
  double b_to_a = 0;
  double two_sided() const { return a_to_b > b_to_a ? a_to_b : b_to_a; }
};

// Requires both meshes to have non-degenerate faces and `tolerance` > 0, in the meshes' units
// (infinity evaluates the vertices only). Each side is at most `tolerance` below the true value;
// tolerances under 1e-12 of a target's bounding-box diagonal are raised to it, where rounding of
// the corners takes over.
HausdorffDistance hausdorff_distance(const Mesh& a, const Mesh& b, double tolerance, Progress& progress);

}  // namespace tessa
