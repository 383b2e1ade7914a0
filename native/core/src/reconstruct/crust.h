// The Crust triangles (Amenta, Bern, Kamvysselis, "A new Voronoi-based surface reconstruction
// algorithm", SIGGRAPH 1998).
//
// The poles approximate the medial axis; in the Delaunay triangulation of the samples and their
// poles, a triangle of three samples has an empty circumsphere that no medial ball crosses, so it
// lies along the surface. These triangles are Delaunay triangles of the samples alone, returned as a
// facet set of the samples' triangulation. Poles at infinity (of hull samples) are left out, and so
// are the poles within 5% of their polar ball's radius of a pole with a larger ball: near the medial
// axis of a tube or a round shape, thousands of poles crowd a curve or a point, and in the
// triangulation each of them links to a whole ring of samples (a million cells for 20,000 random
// samples of a torus, 156,000 with the crowd spaced), while the crowd's medial balls are all but
// the same.
#pragma once

#include "facet_set.h"
#include "poles.h"

namespace tessa::reconstruction {

FacetSet crust_triangles(const Tetrahedralization& t, const Poles& poles, Progress& progress,
                         const BatchCheck& after_batch = {});

}  // namespace tessa::reconstruction
