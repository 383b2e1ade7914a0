// Local repairs of a triangle mesh produced by a dual construction (the restricted Delaunay
// triangulation), where rounding and undersampled spots leave a few faces too many or too few.
// Every face has three distinct vertices.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace tessa {

// Drops every face on an edge that has more than two faces or two faces running the same way, until
// none is left. The result is edge-manifold and consistently oriented along each edge; it may have
// new holes.
Eigen::MatrixXi remove_nonmanifold_faces(const Eigen::MatrixXi& F);

// Fills the gaps in the boundary: along each boundary loop, every run of edges for which
// `keep(a, b)` is false, between two vertices for which `anchor(v)` holds (vertices that belong on
// the boundary), is closed by ear clipping (each ear the one with the best triangle), so that only
// the edges the caller wants as boundary stay open. A loop with fewer than two anchors is filled
// entirely. No edge is created twice.
//
// With `origin` (per vertex, the vertex it copies, itself for an original, -1 for none), a loop of
// gaps only that passes two copies of one vertex where they meet (closer than a quarter of their
// edges along the loop) first comes apart there into two loops, the copies merged into one vertex
// (the original, if it is one of them) unless that would join them by a second edge. That is what
// a dual leaves where seeds have faces on neither side of a row of them: each seed comes apart
// into a copy per side (split_nonmanifold_vertices), and ear clipping alone would close the gap
// with flat triangles between the copies. Merged copies stay in V, unreferenced.
Eigen::MatrixXi fill_boundary_gaps(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                   const std::function<bool(int a, int b)>& keep,
                                   const std::function<bool(int v)>& anchor, const std::vector<int>& origin = {});

// Removes closed components of at most `max_vertices` vertices, smallest first (ties: the later
// faces first), while there are more than `components` components. A dual construction closes a
// sheet that came apart at a single vertex into such a bubble, where the surface it stands for is
// already covered by its neighbours.
Eigen::MatrixXi drop_extra_closed_components(const Eigen::MatrixXi& F, long long components, long long max_vertices);

// Gives each fan of faces around a vertex its own copy of the vertex, so that surfaces touching at a
// point come apart; every copy then moves 1% of the way to its fan's centre, so that no two
// vertices share a position. Returns the vertex each vertex copies (the first V.rows() themselves).
std::vector<int> split_nonmanifold_vertices(Eigen::MatrixXd& V, Eigen::MatrixXi& F);

}  // namespace tessa
