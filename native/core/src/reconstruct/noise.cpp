#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "local_quadric.h"
#include "tessa/nearest_neighbors.h"
#include "tessa/point_set_processing.h"

namespace tessa {

NoiseEstimate estimate_noise(const Eigen::MatrixXd& P, int neighbors) {
  const int n = int(P.rows());
  const int k = std::min(neighbors, n - 1);
  if (k < 3) return {};
  const reconstruction::RowPoints rows = P;
  const PointIndex<3> index(rows);
  // A few thousand evenly spread points give the median to a few percent.
  constexpr int kProbes = 4000;
  const int stride = std::max(1, n / kProbes);
  const int probes = (n + stride - 1) / stride;
  std::vector<double> relative(probes), absolute(probes);
  tbb::parallel_for(0, probes, [&](int probe) {
    const int i = probe * stride;
    std::vector<uint32_t> found(k + 1);
    std::vector<double> squared(k + 1);
    const int count = index.nearest(rows.row(i).data(), k + 1, found.data(), squared.data());
    const reconstruction::LocalQuadric quadric = reconstruction::fit_local_quadric(rows, found.data(), count);
    relative[probe] = quadric.spacing > 0 ? quadric.rms / quadric.spacing : 0.0;
    absolute[probe] = quadric.rms;
  });
  return {reconstruction::median(std::move(relative)), reconstruction::median(std::move(absolute))};
}

}  // namespace tessa
