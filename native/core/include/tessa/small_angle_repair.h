// Local repair of the last triangles with small angles in a surface mesh.
//
// A restricted Delaunay triangulation, even smoothed, keeps a few triangles with a small angle:
// around vertices that may not move (corners, vertices on creases and boundaries), at vertices of
// high valence, and at the junctions of its Voronoi pattern. The repair works on those triangles
// alone with the local operators of surface remeshing (Botsch & Kobbelt, "A remeshing approach to
// multiresolution modeling", SGP 2004), applied the way mesh improvement applies them (Klingner &
// Shewchuk, "Aggressive tetrahedral mesh improvement", IMR 2007): greedily, each operation kept only
// when it raises the smallest angle of the triangles it replaces, folds nothing, keeps the surface
// near the input, and keeps the topology. The operations are flips of their edges, collapses of
// their shortest edge under the link condition (Dey, Edelsbrunner, Guha, Nekhayev, "Topology
// preserving edge contraction", 1999), moves of their free corners to where the smallest angle of
// the one-ring is largest (a pattern search in the tangent plane, each trial projected onto the
// surface), and, for triangles whose corners may not move, a split of their longest unlocked
// interior edge at a new vertex moved likewise. An operation must raise the smaller of the two
// measures (smallest angle, Q, each over its target) and leave neither under its target where it
// was not.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "tessa/progress.h"

namespace tessa {

struct SmallAngleOptions {
  double min_angle_deg = 30;  // triangles with a smaller angle are worked on ...
  double min_quality = 0.5;   // ... and those with a smaller Q (quality.h; 0: none)
  int rounds = 10;
  // A flip or a collapse may leave the surface by at most this much (the mesh's units) where the
  // triangles it replaces were nearer, measured at the new triangles' centroids and edge midpoints;
  // and the surface where the old edge's midpoint or a collapsed vertex was stays this near to the
  // new triangles. (Moved and new vertices are projected onto the surface.)
  double max_distance = 0;
  bool collapses = true;  // off: flips, moves and splits only, the vertex count never drops
};

struct SmallAngleResult {
  int flips = 0, collapses = 0, moves = 0, splits = 0;
  int remaining = 0;  // triangles still below the targets
};

// V, F: an edge-manifold, consistently oriented mesh, improved in place. `fixed` per vertex (never
// moved; it grows with V for the vertices of splits, which are free); `locked(a, b)` for edges that
// must stay (creases); `project(v, p)` maps a new position p of vertex v onto the surface.
// Boundary edges stay, and boundary vertices are never collapsed (free ones may move, as in the
// smoothing), but for one whose only triangle is a sliver lying along the boundary, within
// max_distance of its opposite edge: that triangle is removed. Collapsed vertices are left in V,
// unreferenced.
SmallAngleResult repair_small_angles(Eigen::MatrixXd& V, Eigen::MatrixXi& F, std::vector<char>& fixed,
                                     const std::function<bool(int a, int b)>& locked,
                                     const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project,
                                     const SmallAngleOptions& options, Progress& progress);

}  // namespace tessa
