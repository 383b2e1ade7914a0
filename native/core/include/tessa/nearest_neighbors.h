// Nearest-neighbour queries over points in R^D (kd-tree from nanoflann).
//
// The points are referenced, not copied: they must outlive the index and not move while it is used.
// Queries are const and safe to run from many threads at once.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace tessa {

template <int D>
class PointIndex {
 public:
  using Points = Eigen::Matrix<double, Eigen::Dynamic, D, Eigen::RowMajor>;

  explicit PointIndex(const Points& points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // Index of the point nearest to `query` (D doubles). Requires a non-empty point set.
  int nearest(const double* query) const;
  // The k nearest points, closest first: writes min(k, size) indices and squared distances and
  // returns their number.
  int nearest(const double* query, int k, uint32_t* indices, double* squared_distances) const;
  // The same among the points nearer than sqrt(squared_radius) only: far faster than the above
  // when few points are that near, as the search never looks farther.
  int nearest(const double* query, int k, double squared_radius, uint32_t* indices, double* squared_distances) const;
  // All points within sqrt(squared_radius) of `query`, closest first, as (index, squared distance).
  void within(const double* query, double squared_radius, std::vector<std::pair<uint32_t, double>>& found) const;
  Eigen::Index size() const { return points_.rows(); }

 private:
  struct Tree;
  const Points& points_;
  std::unique_ptr<Tree> tree_;
};

extern template class PointIndex<3>;
extern template class PointIndex<6>;

}  // namespace tessa
