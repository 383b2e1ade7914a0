// Blue-noise subsets of a point set by weighted sample elimination.
//
// Yuksel, "Sample Elimination for Generating Poisson Disk Sample Sets" (Computer Graphics Forum,
// Eurographics 2015): from a dense random set, remove one point at a time, the one most crowded by
// the others, until as many remain as asked. A point j crowds i by (1 − d_ij / r_ij)^8 when their
// distance d_ij is under r_ij = (spacing_i + spacing_j) / 2, the spacing the result should have
// around each. The points left are spread as evenly as the spacing asks, without the clusters and
// gaps of a random set, and with its density where the spacing varies slowly.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace tessa {

// points: N × 3; normals: N × 3, unit or zero: points whose normals are more than 45° apart do not
// crowd each other (the sheets of a thin part, the sides of a crease), and a zero normal crowds
// every point near it. spacing: N, >= 0. The first `fixed` points stay and crowd the others.
// Returns the indices of the `count` points kept (all of them if count >= N, the fixed ones if
// count <= fixed), in increasing order. Deterministic for any thread count.
std::vector<int> eliminate_samples(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& points,
                                   const Eigen::MatrixXd& normals, const Eigen::VectorXd& spacing, Eigen::Index fixed,
                                   Eigen::Index count);

}  // namespace tessa
