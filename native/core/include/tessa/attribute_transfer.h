// Carrying a mesh's attributes over to a new mesh of the same surface (after remeshing).
//
// Per-vertex values (vertex groups, point colors) are interpolated at each new vertex's closest
// point on the source. Per-corner values (UV maps, corner colors) may jump across seams, so each new
// face takes all of its corners from one chart: the source faces around its centroid's closest
// point, grown across the edges whose shared corners carry the same values, as far as twice the
// face's radius (a chart can meet itself across a seam, as a UV sphere's does). A corner whose
// closest point lies in that chart is interpolated there; one that falls outside it extends, linearly,
// the chart's facet nearest to it, so that no new face straddles a seam and the values run on across
// the chart's border where the corner crosses it.
#pragma once

#include <Eigen/Core>

#include "tessa/mesh.h"
#include "tessa/progress.h"

namespace tessa {

struct TransferredAttributes {
  Eigen::MatrixXd vertex_values;  // target vertices × columns of the source's vertex values
  Eigen::MatrixXd corner_values;  // 3 × target faces (corner 3f + k) × columns of the corner values
};

// `vertex_values`: source vertices × k (or empty); `corner_values`: 3 × source faces × l (or empty).
TransferredAttributes transfer_attributes(const Mesh& source, const Eigen::MatrixXd& vertex_values,
                                          const Eigen::MatrixXd& corner_values, const Mesh& target, Progress& progress);

}  // namespace tessa
