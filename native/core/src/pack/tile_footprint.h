// A tile's footprint: the outline of its triangles projected on its local XY plane (their union,
// by Clipper), and the star-shaped envelope of that outline around its centroid, which the surface
// packing fits into regions, and a star-shaped polygon holding it, which it grows among its neighbours.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "tessa/mesh.h"

namespace tessa::pack {

struct TileFootprint {
  Eigen::Vector2d centroid;               // of the outline, in the tile's XY coordinates
  std::vector<Eigen::Vector2d> outline;   // outer boundary minus the centroid, counter-clockwise
  double area = 0;                        // enclosed by the outline
  double radius = 0;                      // largest distance of the outline from the centroid
  // The outline when it is star-shaped about the centroid, else its convex hull (star_fit.h).
  std::vector<Eigen::Vector2d> star;
  double bound = 0;                       // largest distance of a tile vertex from the centroid at z = 0
  double low = 0, high = 0;               // range of the tile's Z coordinates
  bool convex = false;                    // the outline is convex
  // envelope[k]: the largest distance from the centroid of an outline point whose direction lies in
  // [k, k + 1)·2π/size, so that the tile lies within r ≤ envelope(direction).
  std::vector<double> envelope;

  double envelope_at(double angle) const;
  // `count` points evenly spaced along the outline.
  std::vector<Eigen::Vector2d> outline_samples(int count) const;
};

// InputError naming `what` when the footprint has no area.
TileFootprint tile_footprint(const Mesh& tile, const char* what);

}  // namespace tessa::pack
