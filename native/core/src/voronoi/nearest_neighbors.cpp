#include "tessa/nearest_neighbors.h"

#include <algorithm>
#include <nanoflann.hpp>

namespace tessa {
namespace {

template <int D>
struct RowsAdaptor {
  const typename PointIndex<D>::Points& points;
  size_t kdtree_get_point_count() const { return size_t(points.rows()); }
  double kdtree_get_pt(size_t i, size_t k) const { return points(Eigen::Index(i), Eigen::Index(k)); }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// The k nearest within a radius: the search skips every point and branch beyond worstDist().
struct BoundedNearest : nanoflann::KNNResultSet<double, uint32_t> {
  BoundedNearest(uint32_t k, double squared_radius) : KNNResultSet(k), squared_radius(squared_radius) {}
  double worstDist() const { return std::min(KNNResultSet::worstDist(), squared_radius); }
  double squared_radius;
};

}  // namespace

template <int D>
struct PointIndex<D>::Tree {
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, RowsAdaptor<D>>,
                                                    RowsAdaptor<D>, D, uint32_t>;
  RowsAdaptor<D> adaptor;
  Index index;
  explicit Tree(const Points& points) : adaptor{points}, index(D, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

template <int D>
PointIndex<D>::PointIndex(const Points& points) : points_(points), tree_(std::make_unique<Tree>(points)) {}

template <int D>
PointIndex<D>::~PointIndex() = default;

template <int D>
int PointIndex<D>::nearest(const double* query) const {
  uint32_t index = 0;
  double squared_distance = 0;
  nearest(query, 1, &index, &squared_distance);
  return int(index);
}

template <int D>
int PointIndex<D>::nearest(const double* query, int k, uint32_t* indices, double* squared_distances) const {
  return int(tree_->index.knnSearch(query, size_t(k), indices, squared_distances));
}

template <int D>
int PointIndex<D>::nearest(const double* query, int k, double squared_radius, uint32_t* indices,
                           double* squared_distances) const {
  if (k <= 0) return 0;
  BoundedNearest result(uint32_t(k), squared_radius);
  result.init(indices, squared_distances);
  tree_->index.findNeighbors(result, query, nanoflann::SearchParams());
  return int(result.size());
}

template <int D>
void PointIndex<D>::within(const double* query, double squared_radius, std::vector<std::pair<uint32_t, double>>& found) const {
  found.clear();
  nanoflann::SearchParams params;
  params.sorted = true;
  tree_->index.radiusSearch(query, squared_radius, found, params);
}

template class PointIndex<3>;
template class PointIndex<6>;

}  // namespace tessa
