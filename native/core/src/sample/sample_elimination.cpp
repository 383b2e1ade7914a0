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

struct Crowding {
  int other;
  double weight;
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
  // Who crowds whom, by blocks of points so that the lists come out in the points' order.
  const Eigen::Index blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<Crowding>> block_crowding(static_cast<size_t>(blocks));
  std::vector<std::vector<size_t>> block_begin(static_cast<size_t>(blocks));
  tbb::parallel_for(Eigen::Index(0), blocks, [&](Eigen::Index b) {
    std::vector<std::pair<uint32_t, double>> near;
    std::vector<Crowding>& crowding = block_crowding[size_t(b)];
    for (Eigen::Index i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      block_begin[size_t(b)].push_back(crowding.size());
      const double reach = 0.5 * (spacing[i] + widest);
      if (!(reach > 0)) continue;
      index.within(points.row(i).data(), reach * reach, near);
      for (const auto& [j, squared] : near) {
        if (j == uint32_t(i)) continue;
        const double r = 0.5 * (spacing[i] + spacing[j]);
        if (!(squared < r * r) || normals.row(i).dot(normals.row(j)) < kCosCrowding * normals.row(i).norm() * normals.row(j).norm())
          continue;
        double w = 1 - std::sqrt(squared) / r;
        w *= w;
        w *= w;
        crowding.push_back({int(j), w * w});
      }
    }
  });
  std::vector<size_t> begin(size_t(n) + 1);
  size_t total = 0;
  for (const auto& block : block_crowding) total += block.size();
  std::vector<Crowding> crowding;
  crowding.reserve(total);
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const std::vector<size_t>& starts = block_begin[size_t(b)];
    for (size_t k = 0; k < starts.size(); ++k) begin[size_t(b * kBlock) + k] = crowding.size() + starts[k];
    crowding.insert(crowding.end(), block_crowding[size_t(b)].begin(), block_crowding[size_t(b)].end());
    block_crowding[size_t(b)] = {};
  }
  begin[size_t(n)] = crowding.size();

  // A binary max-heap of the free points by weight (ties to the larger index), with each point's
  // place in it, so that a weight that drops moves its point down in place.
  std::vector<double> weight(size_t(n), 0.0);
  for (Eigen::Index i = 0; i < n; ++i)
    for (size_t k = begin[size_t(i)]; k < begin[size_t(i) + 1]; ++k) weight[size_t(i)] += crowding[k].weight;
  std::vector<int> heap;
  std::vector<int> place(size_t(n), -1);
  for (Eigen::Index i = fixed; i < n; ++i) heap.push_back(int(i));
  auto above = [&](int a, int b) { return weight[size_t(a)] > weight[size_t(b)] || (weight[size_t(a)] == weight[size_t(b)] && a > b); };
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
    for (size_t k = begin[size_t(i)]; k < begin[size_t(i) + 1]; ++k) {
      const int j = crowding[k].other;
      if (removed[size_t(j)] || j < fixed) continue;
      weight[size_t(j)] -= crowding[k].weight;
      sift_down(size_t(place[size_t(j)]));
    }
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (!removed[size_t(i)]) kept.push_back(int(i));
  return kept;
}

}  // namespace tessa
