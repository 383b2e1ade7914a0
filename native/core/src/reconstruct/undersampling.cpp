#include "undersampling.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace tessa::reconstruction {
namespace {

// Neighbours averaged for the sampling scale: the nearest half of a ring, so that the long edges of
// triangles bridging a hole at a border point do not count.
constexpr int kScaleNeighbors = 3;

double sampling_scale(const Tetrahedralization& t, const FacetSet& candidates, int v, std::vector<std::pair<double, int>>& ring) {
  ring.clear();
  const Eigen::Vector3d& p = t.points[v];
  for (int i = t.incident_begin[v]; i < t.incident_begin[v + 1]; ++i) {
    const int c = t.incident[i];
    for (int k = 0; k < 4; ++k) {
      if (t.cells[c][k] == v || !candidates.contains(c, k)) continue;  // facet k contains v
      for (int j = 0; j < 4; ++j) {
        const int w = t.cells[c][j];
        if (j == k || w == v) continue;
        bool seen = false;
        for (const auto& r : ring) seen = seen || r.second == w;
        if (!seen) ring.emplace_back((t.points[w] - p).norm(), w);
      }
    }
  }
  const size_t k = std::min<size_t>(kScaleNeighbors, ring.size());
  std::partial_sort(ring.begin(), ring.begin() + long(k), ring.end());
  double sum = 0;
  for (size_t i = 0; i < k; ++i) sum += ring[i].first;
  return k ? sum / double(k) : 0.0;
}

}  // namespace

std::vector<double> sampling_scales(const Tetrahedralization& t, const FacetSet& candidates, Progress& progress) {
  const int n = int(t.points.size());
  std::vector<double> scale(n, 0.0);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1024), [&](const tbb::blocked_range<int>& range) {
    progress.check();
    std::vector<std::pair<double, int>> ring;
    for (int v = range.begin(); v < range.end(); ++v) scale[v] = sampling_scale(t, candidates, v, ring);
  });
  return scale;
}

long long remove_gap_triangles(const Tetrahedralization& t, const std::vector<double>& scale, FacetSet& candidates,
                               double ratio) {
  // A candidate triangle's corners and its longest edge.
  auto triangle = [&](int c, int k, int corner[3]) {
    double longest = 0;
    for (int i = 0; i < 3; ++i) corner[i] = t.cells[c][kFacetVertex[k][i]];
    for (int i = 0; i < 3; ++i)
      longest = std::max(longest, (t.points[corner[i]] - t.points[corner[(i + 1) % 3]]).norm());
    return longest;
  };
  // A sample is isolated when every candidate triangle at it is too long for the scales of its two
  // other corners: a stray point inside an opening, whose own scale is the opening's size, would
  // otherwise keep the fan of triangles that joins it to the rim.
  const size_t n = t.points.size();
  std::vector<int> triangles(n, 0), unsupported(n, 0);
  for (int c = 0; c < t.num_cells(); ++c)
    for_each_finite_facet(t, c, [&](int k) {
      if (!candidates.contains(c, k)) return;
      int corner[3];
      const double longest = triangle(c, k, corner);
      for (int i = 0; i < 3; ++i) {
        ++triangles[size_t(corner[i])];
        const double others = std::max(scale[corner[(i + 1) % 3]], scale[corner[(i + 2) % 3]]);
        unsupported[size_t(corner[i])] += longest > ratio * others;
      }
    });
  auto isolated = [&](int v) { return triangles[size_t(v)] > 0 && unsupported[size_t(v)] == triangles[size_t(v)]; };

  std::vector<std::pair<int, int>> gaps;
  for (int c = 0; c < t.num_cells(); ++c)
    for_each_finite_facet(t, c, [&](int k) {
      if (!candidates.contains(c, k)) return;
      int corner[3];
      const double longest = triangle(c, k, corner);
      double local = 0;
      for (int v : corner)
        if (!isolated(v)) local = std::max(local, scale[v]);
      if (longest > ratio * local) gaps.emplace_back(c, k);
    });
  for (const auto& [c, k] : gaps) candidates.set(t, c, k, false);
  return (long long)gaps.size();
}

}  // namespace tessa::reconstruction
