// The two data types every operation works on, and their validation.
//
// A Mesh is a triangle surface as libigl spells it: V (n×3 positions), F (m×3 vertex indices,
// zero-based), and optional per-vertex weights (a density, a vertex group). A PointSet is positions
// with optional normals. validate_mesh / validate_points turn every malformed input into an
// InputError that names the problem; operations call them first and state what they require.
#pragma once

#include <Eigen/Core>

namespace tessa {

struct Mesh {
  Eigen::MatrixXd V;        // n×3 vertex positions
  Eigen::MatrixXi F;        // m×3 vertex indices per triangle
  Eigen::VectorXd weights;  // empty, or n non-negative per-vertex weights
};

struct PointSet {
  Eigen::MatrixXd P;  // n×3 positions
  Eigen::MatrixXd N;  // empty, or n×3 normals
};

// What an operation needs from its input mesh beyond well-formed arrays.
struct MeshRequirements {
  bool faces = true;                     // at least one face
  bool no_degenerate_faces = false;      // no face of zero area (repeated index or collinear corners)
  bool no_duplicate_vertices = false;    // no two vertices at exactly the same position
  bool edge_manifold = false;            // no edge shared by more than two faces
  bool no_unreferenced_vertices = false; // every vertex used by a face
};

// Checks shapes (V n×3, F m×3, weights n), that V is not empty, coordinates are finite and not
// absurdly large, indices are in range, weights are finite and non-negative, and then `required`.
// Throws InputError naming the first problem found.
void validate_mesh(const Mesh& mesh, const MeshRequirements& required = {});

// Checks that F is m×3 (or has no rows) and that its indices are in [0, num_vertices). Throws
// InputError naming the first bad face.
void validate_faces(const Eigen::MatrixXi& F, long long num_vertices);

// Checks shapes (P n×3, N empty or n×3), that P is not empty, and that all values are finite.
void validate_points(const PointSet& points);

// Length of the diagonal of the axis-aligned bounding box of the rows of V (0 for no rows).
double bounding_box_diagonal(const Eigen::MatrixXd& V);

// The area of the surface, summed in face order.
double surface_area(const Mesh& mesh);

}  // namespace tessa
