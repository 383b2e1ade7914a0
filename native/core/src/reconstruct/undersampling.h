// The sampling scale, and the candidate triangles that bridge gaps in the sampling.
//
// The sampling scale at a point is its mean distance to its nearest neighbours along the candidate
// triangles (its ring on the surface, not neighbours across the volume). Over a hole of the scan
// (or any region sampled much more sparsely than around it), the Cocone and Crust tests still
// accept the Delaunay triangles that span it when the hole is flat: locally, the points cannot tell
// a gap from a coarse patch of surface. A triangle bridges a gap when its longest edge exceeds
// `ratio` times the largest scale at its corners, leaving out isolated samples (every triangle at
// them too long for the scales of its other corners: a stray point inside an opening). (Dey &
// Giesen, "Detecting undersampling in surface reconstruction", SoCG 2001, test the Voronoi cells'
// shape to the same end; CGAL's Advancing Front bounds a radius ratio.) Removed triangles leave
// holes that the extraction closes or leaves open by their size.
#pragma once

#include "facet_set.h"

namespace tessa::reconstruction {

// Mean distance of each point to its 3 nearest neighbours through candidate triangles (0 for points
// on none).
std::vector<double> sampling_scales(const Tetrahedralization& t, const FacetSet& candidates, Progress& progress);

// Removes the bridging triangles from `candidates`; returns how many were removed.
long long remove_gap_triangles(const Tetrahedralization& t, const std::vector<double>& scale, FacetSet& candidates,
                               double ratio);

}  // namespace tessa::reconstruction
