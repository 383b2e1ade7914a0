// The 3D Delaunay triangulation of a point set as flat arrays, for the reconstruction passes.
//
// CGAL builds the triangulation (exact predicates, spatial sorting, parallel insertion); it is then
// copied into index arrays in a canonical order (cells sorted by their vertices), so that every later
// pass is deterministic whatever the thread count, and cache-friendly loops replace handle chasing.
// Vertex v is point v; duplicated points keep their first occurrence and have no cells. The infinite
// vertex is kInfinite. Cell vertices are positively oriented; neighbor k of a cell is across the
// facet opposite its vertex k.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

#include "tessa/progress.h"

namespace tessa::reconstruction {

constexpr int kInfinite = -1;

// Vertex order of facet k of a positively oriented cell such that the facet's normal (right-hand
// rule) points out of the cell.
constexpr int kFacetVertex[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct Tetrahedralization {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 4>> cells;
  std::vector<std::array<int, 4>> neighbors;
  // Cells incident to vertex v: incident[incident_begin[v] .. incident_begin[v + 1]).
  std::vector<int> incident_begin, incident;
  // Circumcenter of each finite cell (unused for infinite cells); centers of near-flat cells are
  // computed exactly and kept within a large distance of the point set, see circumcenter().
  std::vector<Eigen::Vector3d> centers;

  int num_cells() const { return int(cells.size()); }
  bool infinite(int c) const {
    const auto& v = cells[c];
    return v[0] == kInfinite || v[1] == kInfinite || v[2] == kInfinite || v[3] == kInfinite;
  }
  // Index k of vertex v in cell c, or -1.
  int index_in(int c, int v) const {
    for (int k = 0; k < 4; ++k)
      if (cells[c][k] == v) return k;
    return -1;
  }
  // Index of cell c in the neighbor list of its k-th neighbor.
  int mirror(int c, int k) const {
    const auto& n = neighbors[neighbors[c][k]];
    for (int j = 0; j < 4; ++j)
      if (n[j] == c) return j;
    return -1;
  }
  // Unit normal of facet k of cell c pointing out of c (the facet must be finite).
  Eigen::Vector3d facet_normal(int c, int k) const;
  int incident_count(int v) const { return incident_begin[v + 1] - incident_begin[v]; }
};

// Called after each batch of insertions with the points inserted so far, of `total`, and the cells
// they made, so that the caller can stop (by throwing) a triangulation that would outgrow its
// memory: random samples of a torus make 22 cells a point, the bunny's 7.
using BatchCheck = std::function<void(long long inserted, long long total, long long cells)>;

// Throws InputError when fewer than 4 distinct points are given or all of them are coplanar. Reports
// to `progress` after each insertion batch.
Tetrahedralization delaunay_tetrahedralization(const std::vector<Eigen::Vector3d>& points, Progress& progress,
                                               const BatchCheck& after_batch = {});

// Throws the InputError of delaunay_tetrahedralization when the points do not span three dimensions
// (exact predicates), for the methods that triangulate them elsewhere.
void require_three_dimensions(const std::vector<Eigen::Vector3d>& points);

// Circumcenter of the tetrahedron (a, b, c, d), exact for near-flat ones and clamped to `max_radius`
// from a (a flat cell's center is at infinity along the normal of its plane).
Eigen::Vector3d circumcenter(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                             const Eigen::Vector3d& d, double max_radius);

}  // namespace tessa::reconstruction
