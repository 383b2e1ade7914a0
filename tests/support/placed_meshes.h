// Checks of a packing's result by CGAL's exact predicates, which the packing itself does not use:
// the placed objects' meshes meeting one another, or reaching out of their container.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "tessa/mesh.h"
#include "tessa/pack.h"

namespace tessa::test {

using ExactKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<ExactKernel::Point_3>;

// The mesh moved by `matrix` (object to world), shrunk by `shrink` (a fraction of its size) about
// its vertices' centroid, as a CGAL mesh.
SurfaceMesh placed(const Mesh& mesh, const Eigen::Matrix4d& matrix, double shrink);

// The pairs of placed objects whose meshes, each shrunk by `shrink`, meet. With `nesting` (closed
// objects only), an object inside another counts too: shrinking interlocked non-convex objects
// (a ring through a ring) about their centres can part their surfaces without parting them.
int overlapping_pairs(const std::vector<Mesh>& objects, const std::vector<PackInstance>& instances, double shrink,
                      bool nesting);

// The placed objects, each shrunk by `shrink`, that cross the surface of the closed `container`
// or lie outside it. An object whose mesh does not meet the surface lies wholly on one side of it,
// as its first vertex does.
int objects_outside(const Mesh& container, const std::vector<Mesh>& objects, const std::vector<PackInstance>& instances,
                    double shrink);

}  // namespace tessa::test
