// Projection of points onto a triangle surface near a known facet, by walking over the surface.
//
// From a starting facet, the walk moves to the neighbouring facet across the edge or around the
// vertex where the current closest point lies, as long as that brings it closer. It finds the
// nearest point of the sheet the point is near (a local minimum of the distance), which is what
// smoothing and optimisation need — a global query could jump to another sheet across a thin gap —
// at a fraction of the cost of a tree query. Without a starting facet it falls back to the global
// closest point.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "tessa/closest_point.h"

namespace tessa {

class SurfaceProjection {
 public:
  // F's faces have three distinct vertices (a cleaned mesh).
  SurfaceProjection(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

  // The nearest point to `query` on the sheet around `facet` (< 0: anywhere on the surface).
  ClosestPoint::Hit operator()(const Eigen::Vector3d& query, int facet) const;
  const ClosestPoint& global() const { return global_; }
  // The facets around vertex v, as the range [first, second).
  std::pair<const int*, const int*> facets_around(int v) const {
    return {vertex_facets_.data() + vertex_offsets_[size_t(v)], vertex_facets_.data() + vertex_offsets_[size_t(v) + 1]};
  }

 private:
  const Eigen::MatrixXd& V_;
  const Eigen::MatrixXi& F_;
  ClosestPoint global_;
  std::vector<int> across_;          // per facet edge (3f + k), the facet on the other side or -1
  std::vector<int> vertex_facets_;   // CSR: facets around each vertex
  std::vector<int> vertex_offsets_;
};

// The closest point of triangle (a, b, c) to p, with its barycentric coordinates.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c, Eigen::Vector3d& barycentric);

}  // namespace tessa
