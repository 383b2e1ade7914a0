// Combinatorial structure of a triangle mesh: edges, boundary loops, components, genus.
//
// Works on any index array, manifold or not, oriented or not, so that the quality report can
// describe broken input instead of rejecting it. Edges are unordered vertex pairs; an edge is a
// boundary edge when one face uses it and non-manifold when more than two do. Components are the
// connected components of the faces (through shared vertices).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace tessa {

struct Topology {
  long long edges = 0;
  long long boundary_edges = 0;
  long long nonmanifold_edges = 0;    // edges with more than two faces
  long long nonmanifold_vertices = 0; // vertices whose faces form more than one fan
  long long unreferenced_vertices = 0;
  long long boundary_loops = 0;
  long long components = 0;
  long long misoriented_edges = 0;    // manifold edges whose two faces use them in the same direction
  // Whether the faces can be oriented consistently across every manifold edge (a Möbius strip or a
  // Klein bottle cannot; faces that are merely flipped can).
  bool orientable = true;
  // Sum over components of (2 − χ − b) / 2; empty when it is undefined (non-manifold edges or
  // vertices, a non-orientable surface, or a component whose Euler characteristic gives no integer
  // genus).
  std::optional<long long> genus;
};

// Throws InputError when F is not m×3 or an index is outside [0, num_vertices).
Topology mesh_topology(const Eigen::MatrixXi& F, long long num_vertices);

// The faces around each of the num_vertices vertices, in increasing order.
std::vector<std::vector<int>> vertex_faces(const Eigen::MatrixXi& F, long long num_vertices);

// The boundary loops as vertex index sequences, each loop in the order of its edges (the first vertex
// is not repeated at the end). Orientation follows the faces when they are consistently oriented.
std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixXi& F);

}  // namespace tessa
