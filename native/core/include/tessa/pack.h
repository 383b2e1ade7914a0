// Irregular packing: tile mosaics on a surface and dense packings of objects in a container.
//
// Both follow one variational loop: partition the free space into one region per placed object,
// fit each object into its region (position, rotation and scale), and improve the assignment
// combinatorially (swap, relocate, insert). On a surface the regions are the restricted Voronoi
// diagram of sites sampled on the tiles' outlines, so that a region follows its tile's shape (Hu,
// Chen, Pan, Yu, Grinspun, Wang, "Surface mosaic synthesis with irregular tiles", TVCG 2016). In a
// container they are the cells of the power diagram of the objects, weighted by their sizes, and an
// object's fit is a linear program over its translation, linearised rotation and scale (Ma, Chen,
// Hu, Wang, "Packing irregular objects in 3D space via hybrid optimization", CGF/SGP 2018). Since
// every object lies inside its own region and the regions are disjoint, no two objects overlap.
//
// Without a count, as many objects as fit are placed at full size (tiles at a scale within the
// scale range); with a count, exactly that many, drawn evenly from the given objects (instance k is
// object k mod the number of objects), at the largest common scale (tiles: times each one's own
// factor within the scale range).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "tessa/mesh.h"
#include "tessa/progress.h"

namespace tessa {

// One placed copy: the index of its object (as given) and the matrix mapping the object's
// coordinates to world coordinates (rotation times uniform scale, then translation).
struct PackInstance {
  int source = 0;
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
};

struct PackResult {
  std::vector<PackInstance> instances;
  double scale = 1;     // the common scale of the objects (1 without a count)
  double coverage = 0;  // surface: tile area / surface area; container: object volume / container volume
  int iterations = 0;   // partition-and-fit iterations run
  double seconds = 0;
};

// Called on the packing's own thread with the current layout (instances, scale, coverage) after
// each partition-and-fit iteration, for a live preview; may throw to stop the packing.
using LayoutCallback = std::function<void(const PackResult& layout)>;

struct SurfacePackingOptions {
  int count = 0;          // 0: as many tiles as fit at full size
  double gap = 0;         // space between tiles, in the surface's units
  double min_scale = 0.8, max_scale = 1.2;  // range of each tile's own scale factor
  int iterations = 40;    // partition-and-fit iterations
  // Empty, or one direction per base vertex (n×3): tiles turn their local X axis along it.
  Eigen::MatrixXd directions;
  // Without `directions`: tiles turn their local X axis along the direction of least curvature
  // (curvature.h), where the surface is clearly more curved one way than the other.
  bool align_to_curvature = false;
  unsigned seed = 1;
  int threads = 0;        // 0: all cores
  LayoutCallback on_layout;  // empty: none
};

// Tiles are meshes whose footprint is their outline in their local XY plane (relief in Z is
// allowed), placed with local Z along the surface normal and the centroid of their footprint
// (at z = 0) on the surface.
// Requires a base surface of positive area and tiles with a footprint of positive area.
PackResult pack_on_surface(const Mesh& base, const std::vector<Mesh>& tiles, const SurfacePackingOptions& options,
                           Progress& progress);

struct ContainerPackingOptions {
  int count = 0;          // 0: as many objects as fit at full size
  double gap = 0;         // space between objects and to the container's walls
  int iterations = 150;   // partition-and-fit iterations
  bool rotate = true;     // free 3D rotation; false keeps the objects' orientation
  // Hard-particle Monte Carlo sweeps on the objects' own shapes after the partition phase, at most
  // (0: none): lets non-convex objects interlock. Runs when every object is closed; in a
  // non-convex container it tests each object against the container's own surface too.
  int compression_sweeps = 8000;
  unsigned seed = 1;
  int threads = 0;        // 0: all cores
  LayoutCallback on_layout;  // empty: none
};

// Requires a closed container (no boundary or non-manifold edges) enclosing a positive volume, and
// objects with a positive volume (their convex hull's, when they are not closed).
PackResult pack_in_container(const Mesh& container, const std::vector<Mesh>& objects,
                             const ContainerPackingOptions& options, Progress& progress);

}  // namespace tessa
