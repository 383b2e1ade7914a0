// An object's own (non-convex) closed surface, with an exact test of whether two placed copies
// overlap or come closer than a gap.
//
// The test culls with bounds that cannot be wrong and decides the rest exactly. Each shape keeps a
// grid of its exact signed distance (CGAL's AABB tree for the distance, a ray-parity side test for
// the sign) and a bounding-sphere tree of its triangles. Since a distance field is 1-Lipschitz, a
// grid node at signed distance f from the surface and at distance δ from a point p proves that p
// lies between f − δ and f + δ from it; a sphere of the other shape's tree that this bound puts
// beyond the gap is skipped whole, one that it puts inside is an overlap, and only the triangles
// it cannot decide meet CGAL's exact triangle test (or triangle–triangle distance, with a gap).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "convex_fit.h"
#include "tessa/mesh.h"
#include "tessa/progress.h"

namespace tessa::pack {

class SolidShape {
 public:
  // `object` must be a closed triangle mesh; its coordinates are taken relative to `reference`
  // (the point a Placement puts at its centre). Its distance grid has `grid_nodes` nodes along its
  // longest side; building it reports to `progress`.
  SolidShape(const Mesh& object, const Eigen::Vector3d& reference, Progress& progress, int grid_nodes = 64);
  ~SolidShape();
  SolidShape(SolidShape&&) noexcept;

  // Whether `other` placed at `b` overlaps this shape placed at `a` or comes closer to it than
  // `gap` (touching counts as overlapping).
  bool conflicts(const Placement& a, const SolidShape& other, const Placement& b, double gap) const;

  // Taking this shape as a container, as it stands in its own coordinates: whether `other` placed
  // at `b` leaves it, by crossing its surface, coming closer to it than `gap`, or lying outside.
  bool escapes(const SolidShape& other, const Placement& b, double gap) const;

  // The unit direction in which the signed distance to this shape's surface falls fastest at p
  // (from its distance grid): away from the surface, for a point inside it.
  Eigen::Vector3d inward(const Eigen::Vector3d& p) const;

 private:
  struct Data;
  std::unique_ptr<Data> data_;
};

// Whether every mesh in `objects` is closed (no boundary or non-manifold edges).
bool all_closed(const std::vector<Mesh>& objects);

}  // namespace tessa::pack
