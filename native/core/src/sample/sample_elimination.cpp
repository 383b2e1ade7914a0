#include "tessa/sample_elimination.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "tessa/nearest_neighbors.h"

namespace tessa {
namespace {

const double kCosCrowding = std::cos(45.0 * 3.14159265358979323846 / 180.0);
constexpr Eigen::Index kBlock = 1024;
// The nearest points looked at around each. About 15 lie within the spacing in a set 4 times as
// dense as the result, and the farthest of them weigh (1 − d/r)^8, next to nothing: where more than
// this many crowd a point, the farthest are left out (so they do not count for it, though it counts
// for them).
constexpr int kNearest = 32;

struct Crowding {
  int other;
  float weight;
};

}  // namespace

std::vector<int> eliminate_samples(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& points,
                                   const Eigen::MatrixXd& normals, const Eigen::VectorXd& spacing, Eigen::Index fixed,
                                   Eigen::Index count) {
  const Eigen::Index n = points.rows();
  fixed = std::clamp<Eigen::Index>(fixed, 0, n);
  std::vector<int> kept;
  if (count >= n || n == 0) {
    kept.resize(size_t(n));
    for (Eigen::Index i = 0; i < n; ++i) kept[size_t(i)] = int(i);
    return kept;
  }
  const double widest = spacing.maxCoeff();
  const PointIndex<3> index(points);
  // Who crowds whom, and how much each point is crowded, by blocks of points in their order.
  const Eigen::Index blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<Crowding>> crowding(static_cast<size_t>(blocks));
  std::vector<uint32_t> begin(size_t(n), 0);  // within the point's block
  std::vector<double> weight(size_t(n), 0.0);
  tbb::parallel_for(Eigen::Index(0), blocks, [&](Eigen::Index b) {
    uint32_t near[kNearest];
    double squared[kNearest];
    std::vector<Crowding>& list = crowding[size_t(b)];
    for (Eigen::Index i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      begin[size_t(i)] = uint32_t(list.size());
      const double reach = 0.5 * (spacing[i] + widest);
      if (!(reach > 0)) continue;
      const int found = index.nearest(points.row(i).data(), kNearest, reach * reach, near, squared);
      const Eigen::RowVector3d normal = normals.row(i);
      const double normal_length = normal.norm();
      for (int k = 0; k < found; ++k) {
        const uint32_t j = near[k];
        if (j == uint32_t(i)) continue;
        const double r = 0.5 * (spacing[i] + spacing[j]);
        if (!(squared[k] < r * r) || normal.dot(normals.row(j)) < kCosCrowding * normal_length * normals.row(j).norm())
          continue;
        double w = 1 - std::sqrt(squared[k]) / r;
        w *= w;
        w *= w;
        const float crowds = float(w * w);
        list.push_back({int(j), crowds});
        weight[size_t(i)] += crowds;
      }
    }
  });
  auto crowded_by = [&](int i) {
    const std::vector<Crowding>& list = crowding[size_t(i / kBlock)];
    const bool last = (i + 1) % kBlock == 0 || i + 1 == n;
    return std::make_pair(list.begin() + begin[size_t(i)], last ? list.end() : list.begin() + begin[size_t(i) + 1]);
  };

  // A binary max-heap of the free points by weight (ties to the larger index), with each point's
  // place in it, so that a weight that drops moves its point down in place.
  std::vector<int> heap;
  std::vector<int> place(size_t(n), -1);
  for (Eigen::Index i = fixed; i < n; ++i) heap.push_back(int(i));
  auto above = [&](int a, int b) {
    return weight[size_t(a)] > weight[size_t(b)] || (weight[size_t(a)] == weight[size_t(b)] && a > b);
  };
  auto put = [&](size_t at, int i) {
    heap[at] = i;
    place[size_t(i)] = int(at);
  };
  auto sift_down = [&](size_t at) {
    const int i = heap[at];
    for (;;) {
      size_t child = 2 * at + 1;
      if (child >= heap.size()) break;
      if (child + 1 < heap.size() && above(heap[child + 1], heap[child])) ++child;
      if (!above(heap[child], i)) break;
      put(at, heap[child]);
      at = child;
    }
    put(at, i);
  };
  for (size_t k = heap.size(); k-- > 0;) sift_down(k);
  std::vector<char> removed(size_t(n), 0);
  for (Eigen::Index remaining = n; remaining > std::max(count, fixed);) {
    const int i = heap.front();
    removed[size_t(i)] = 1;
    --remaining;
    put(0, heap.back());
    heap.pop_back();
    if (!heap.empty()) sift_down(0);
    const auto [first, last] = crowded_by(i);
    for (auto c = first; c != last; ++c) {
      if (removed[size_t(c->other)] || c->other < fixed) continue;
      weight[size_t(c->other)] -= c->weight;
      sift_down(size_t(place[size_t(c->other)]));
    }
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (!removed[size_t(i)]) kept.push_back(int(i));
  return kept;
}

}  // namespace tessa
