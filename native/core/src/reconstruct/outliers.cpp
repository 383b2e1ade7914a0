#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "local_quadric.h"
#include "tessa/nearest_neighbors.h"
#include "tessa/point_set_processing.h"

namespace tessa {
namespace {

// A point farther from the quadric fitted to its neighbours than this many of their residuals is off
// the surface, when it is also farther than this fraction of their spacing (clean samples fit their
// quadric almost exactly).
constexpr double kResidualSpreads = 4.0;
constexpr double kResidualSpacings = 0.2;
// The sparseness of a point is judged against its 64 nearest points, not against all points: a
// part of the surface sampled a few times more coarsely than the rest (the camel head's neck, 3-4
// times) is no outlier, while a point off the surface has denser surface points among its 64.
constexpr int kBroadNeighbors = 64;
// A cluster of more than half of kBroadNeighbors points is its own neighbourhood: it is an outlier
// when it is this many times (× ratio) sparser than the median point.
constexpr double kFarClusterRatio = 5.0;

}  // namespace
std::vector<int> without_outliers(const Eigen::MatrixXd& P, int neighbors, double ratio, double max_percent,
                                  Progress& progress) {
  const int n = int(P.rows());
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  const int k = std::min(neighbors, n - 1);
  if (k < 1 || max_percent <= 0) return all;

  const reconstruction::RowPoints rows = P;
  const PointIndex<3> index(rows);
  std::vector<uint32_t> near(size_t(n) * k);
  std::vector<double> mean_distance(n);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1024), [&](const tbb::blocked_range<int>& range) {
    progress.check();
    std::vector<uint32_t> found(k + 1);
    std::vector<double> squared(k + 1);
    for (int i = range.begin(); i < range.end(); ++i) {
      const int count = index.nearest(rows.row(i).data(), k + 1, found.data(), squared.data());
      double sum = 0;
      int kept = 0;
      for (int j = 0; j < count && kept < k; ++j) {
        if (int(found[j]) == i) continue;
        near[size_t(i) * k + kept++] = found[j];
        sum += std::sqrt(squared[j]);
      }
      for (int j = kept; j < k; ++j) near[size_t(i) * k + j] = uint32_t(i);
      mean_distance[i] = kept ? sum / kept : 0;
    }
  });
  progress.report(0.7);

  // Scores above 1 mark outliers: isolated from a denser neighbourhood, sparser than the points
  // around it, in a sparse far cluster, or off the surface its neighbours describe.
  const double global = reconstruction::median(mean_distance);
  const int broad = std::min(kBroadNeighbors, n - 1);
  std::vector<double> score(n);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1024), [&](const tbb::blocked_range<int>& range) {
    progress.check();
    std::vector<double> around(k), around_broadly;
    std::vector<uint32_t> found(broad + 1);
    std::vector<double> squared(broad + 1);
    for (int i = range.begin(); i < range.end(); ++i) {
      const uint32_t* neighbours = near.data() + size_t(i) * k;
      for (int j = 0; j < k; ++j) around[j] = mean_distance[neighbours[j]];
      const int count = index.nearest(rows.row(i).data(), broad + 1, found.data(), squared.data());
      around_broadly.clear();
      for (int j = 0; j < count; ++j)
        if (int(found[j]) != i) around_broadly.push_back(mean_distance[found[j]]);
      const reconstruction::LocalQuadric surface = reconstruction::fit_local_quadric(rows, neighbours, k);
      const double height = std::abs(surface.residual(rows.row(i).transpose()));
      const double local = reconstruction::median(around);
      const double d = mean_distance[i];
      using reconstruction::ratio_of;
      score[i] = std::max({ratio_of(d, ratio * local), ratio_of(d, 1.5 * ratio * reconstruction::median(around_broadly)),
                           ratio_of(d, kFarClusterRatio * ratio * global),
                           ratio_of(height, std::max(kResidualSpreads * surface.rms, kResidualSpacings * local))});
    }
  });
  progress.report(1.0);
  return reconstruction::rows_scoring_at_most_one(score, max_percent);
}

}  // namespace tessa
