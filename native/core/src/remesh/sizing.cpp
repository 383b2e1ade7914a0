#include "tessa/sizing.h"

#include "tessa/nearest_neighbors.h"
#include "tessa/polygon_edges.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <vector>

namespace tessa {
namespace {

// Cosine below which a surface facing the probe counts as another sheet (about 110°).
constexpr double kOpposing = -0.35;

}  // namespace

Eigen::MatrixXd vertex_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const double length = N.row(v).norm();
    if (length > 0) N.row(v) /= length;
  }
  return N;
}

Eigen::VectorXd feature_size(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double max_size, double resolution) {
  int steps = 0;
  while (max_size / double(1 << steps) > resolution && steps < 20) ++steps;
  const Eigen::MatrixXd N = vertex_normals(V, F);
  // Samples: the vertices with their normals, and the facet centroids with the facets' normals.
  PointIndex<3>::Points samples(V.rows() + F.rows(), 3);
  Eigen::MatrixXd sample_normals(samples.rows(), 3);
  samples.topRows(V.rows()) = V;
  sample_normals.topRows(V.rows()) = N;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    samples.row(V.rows() + f) = ((a + b + c) / 3).transpose();
    sample_normals.row(V.rows() + f) = (b - a).cross(c - a).normalized().transpose();
  }
  const PointIndex<3> index(samples);
  Eigen::VectorXd size = Eigen::VectorXd::Constant(V.rows(), max_size);
  tbb::parallel_for(Eigen::Index(0), V.rows(), [&](Eigen::Index v) {
    const Eigen::Vector3d p = V.row(v).transpose(), n = N.row(v).transpose();
    if (n.squaredNorm() == 0) return;
    // The ball of radius r centred at p ± r·n is empty when no sample of a sheet facing back is
    // nearer to its centre than r (up to a margin for the surface's own curvature at p). The faces
    // across a crease are near too but do not face back: they are no thin part.
    auto empty = [&](double r, double side) {
      const Eigen::Vector3d centre = p + side * r * n;
      uint32_t nearest[8];
      double squared[8];
      const int found = index.nearest(centre.data(), 8, 0.81 * r * r, nearest, squared);
      for (int q = 0; q < found; ++q)
        if (sample_normals.row(nearest[q]).dot(n) < kOpposing) return false;
      return true;
    };
    double smallest = max_size;
    for (const double side : {1.0, -1.0}) {
      if (empty(max_size, side)) continue;
      double lo = 0, hi = max_size;
      for (int step = 0; step < steps; ++step) {
        const double mid = 0.5 * (lo + hi);
        (empty(mid, side) ? lo : hi) = mid;
      }
      smallest = std::min(smallest, std::max(lo, resolution));
    }
    size[v] = smallest;
  });
  return size;
}

Eigen::VectorXd bend_curvature(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double radius) {
  const double cos_crease = std::cos(50.0 * 3.14159265358979323846 / 180.0);
  Eigen::MatrixXd N = vertex_normals(V, F);
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::MatrixXd sum = N;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = F(f, k), b = F(f, (k + 1) % 3);
        if (N.row(a).dot(N.row(b)) < cos_crease) continue;
        sum.row(a) += N.row(b);
      }
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      const double length = sum.row(v).norm();
      N.row(v) = length > 0 ? Eigen::RowVector3d(sum.row(v) / length) : Eigen::RowVector3d::Zero();
    }
  }
  const PointIndex<3>::Points points = V;
  const PointIndex<3> index(points);
  Eigen::VectorXd curvature = Eigen::VectorXd::Zero(V.rows());
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, V.rows(), 256), [&](const tbb::blocked_range<Eigen::Index>& range) {
    std::vector<std::pair<uint32_t, double>> near;
    for (Eigen::Index v = range.begin(); v < range.end(); ++v) {
      index.within(points.row(v).data(), radius * radius, near);
      double sum = 0;
      int count = 0;
      for (const auto& [w, d2] : near) {
        if (d2 < 0.25 * radius * radius) continue;
        const double c = N.row(v).dot(N.row(w));
        if (c < cos_crease) continue;
        sum += std::acos(std::min(1.0, c)) / std::sqrt(d2);
        ++count;
      }
      curvature[v] = count ? sum / count : 0.0;
    }
  });
  return curvature;
}

void limit_gradation(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::VectorXd& size, double slope) {
  // The neighbours of each vertex, once each (CSR over the edges).
  const PolygonEdges edges = triangle_edges(F, V.rows());
  std::vector<int> begin(size_t(V.rows()) + 1, 0), neighbour(2 * size_t(edges.E.rows()));
  for (Eigen::Index e = 0; e < edges.E.rows(); ++e) {
    ++begin[size_t(edges.E(e, 0)) + 1];
    ++begin[size_t(edges.E(e, 1)) + 1];
  }
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  std::vector<int> next(begin.begin(), begin.end() - 1);
  for (Eigen::Index e = 0; e < edges.E.rows(); ++e) {
    const int a = edges.E(e, 0), b = edges.E(e, 1);
    neighbour[size_t(next[size_t(a)]++)] = b;
    neighbour[size_t(next[size_t(b)]++)] = a;
  }
  // Dijkstra from every vertex at once: the smallest sizes propagate first.
  using Entry = std::pair<double, int>;
  std::vector<Entry> heap(size_t(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) heap[size_t(v)] = {size[v], int(v)};
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue(std::greater<Entry>(), std::move(heap));
  while (!queue.empty()) {
    const auto [s, v] = queue.top();
    queue.pop();
    if (s > size[v]) continue;
    for (int i = begin[size_t(v)]; i < begin[size_t(v) + 1]; ++i) {
      const int w = neighbour[size_t(i)];
      const double limit = s + slope * (V.row(v) - V.row(w)).norm();
      if (limit < size[w]) {
        size[w] = limit;
        queue.push({limit, w});
      }
    }
  }
}

}  // namespace tessa
