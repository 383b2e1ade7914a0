// Hard-particle Monte Carlo compression of a packing on the objects' own shapes.
//
// Starting from a layout without overlap, objects are moved one at a time by small random
// translations and rotations, each kept only when the object stays inside the container and conflicts
// with no other (SolidShape's exact test), and after every sweep the common scale grows when the
// layout allows it, objects pushed off the walls and conflicting pairs pushed apart; half the moves
// go to the objects that blocked the last growth, and a stalled layout is shaken loose by shrinking
// it by 1%. Move sizes follow the acceptance rate (the compression runs of hard-particle
// Monte Carlo: Anderson, Irrgang, Glotzer, "Scalable Metropolis Monte Carlo for simulation of hard
// shapes", CPC 2016; de Graaf, van Roij, Dijkstra, "Dense regular packings of irregular nonconvex
// particles", PRL 2011).
// Unlike the partition phase, which packs every object as its convex hull in a convex cell, this
// lets non-convex objects nest into each other's hollows and interlock.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "convex_fit.h"
#include "solid_shape.h"
#include "tessa/progress.h"

namespace tessa::pack {

struct CompressionOptions {
  double gap = 0;  // smallest distance between objects and to the walls
  double target_scale = std::numeric_limits<double>::infinity();  // the scale stops growing here
  int sweeps = 8000;  // at most; fewer when the scale stops growing
  bool rotate = true;
  unsigned seed = 1;
};

// An object of the packing: its shape's index and placement (its scale is the common one).
struct PlacedObject {
  int source = 0;
  Placement at;
};

// Compresses `objects` (which must not conflict at `scale`) inside the container given by `walls`
// (its convex hull) and, when it is not convex, by its own surface `container` (nullptr for a
// convex one), with shapes[source] for the tests and hulls[source] for the walls. Returns the grown
// common scale; the objects are moved in place. `show` is called now and then with the layout.
double compress_packing(std::vector<PlacedObject>& objects, double scale, const std::vector<SolidShape>& shapes,
                        const std::vector<ConvexShape>& hulls, const std::vector<Halfspace>& walls,
                        const SolidShape* container, const CompressionOptions& options, Progress& progress,
                        const std::function<void(const std::vector<PlacedObject>&, double)>& show);

}  // namespace tessa::pack
