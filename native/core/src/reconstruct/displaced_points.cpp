#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

#include "point_cloud.h"
#include "tessa/errors.h"
#include "tessa/nearest_neighbors.h"
#include "tessa/point_set_processing.h"

namespace tessa {
namespace {

// Gaussian noise along the normal exceeds three standard deviations at 0.3% of the points.
constexpr double kNoiseLevels = 3.0;
// Where the quadrics misfit the surface (creases, corners, thin parts, coarse samples of curved
// parts), the nearest points move with the point; a stray point moves alone. Few neighbours, so that
// those along a crease outvote the flat sides at a corner.
constexpr double kNeighbourMoves = 2.0;
constexpr int kComparedNeighbors = 8;

}  // namespace

std::vector<int> without_displaced_points(const Eigen::MatrixXd& before, const Eigen::MatrixXd& after, int neighbors,
                                          double max_percent, Progress& progress) {
  if (before.rows() != after.rows() || before.cols() != 3 || after.cols() != 3)
    throw InputError("the points before and after smoothing must both be n×3 for the same n");
  const int n = int(before.rows());
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  const int k = std::min(kComparedNeighbors, n - 1);
  if (k < 3 || neighbors < 3 || max_percent <= 0) return all;

  const double noise = estimate_noise(before, neighbors).absolute;
  std::vector<double> moved(n);
  for (int i = 0; i < n; ++i) moved[i] = (after.row(i) - before.row(i)).norm();
  const reconstruction::RowPoints rows = before;
  const PointIndex<3> index(rows);
  std::vector<double> score(n);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1024), [&](const tbb::blocked_range<int>& range) {
    progress.check();
    std::vector<uint32_t> found(k + 1);
    std::vector<double> squared(k + 1), around;
    for (int i = range.begin(); i < range.end(); ++i) {
      const int count = index.nearest(rows.row(i).data(), k + 1, found.data(), squared.data());
      around.clear();
      for (int j = 0; j < count; ++j)
        if (int(found[j]) != i) around.push_back(moved[found[j]]);
      const double bar = std::max(kNoiseLevels * noise, kNeighbourMoves * reconstruction::median(around));
      score[i] = bar > 0 ? moved[i] / bar : 0.0;  // exact points: nothing to measure against
    }
  });
  progress.report(1.0);
  return reconstruction::rows_scoring_at_most_one(score, max_percent);
}

}  // namespace tessa
