#include "crust.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

#include "tessa/nearest_neighbors.h"

namespace tessa::reconstruction {
namespace {

// Facet {a, b, c} of `t` as (cell, index), or {-1, -1} when the three points span no facet.
std::pair<int, int> find_facet(const Tetrahedralization& t, int a, int b, int c) {
  for (int i = t.incident_begin[a]; i < t.incident_begin[a + 1]; ++i) {
    const int cell = t.incident[i];
    const int jb = t.index_in(cell, b), jc = t.index_in(cell, c);
    if (jb < 0 || jc < 0) continue;
    const int ja = t.index_in(cell, a);
    return {cell, 6 - ja - jb - jc};
  }
  return {-1, -1};
}

// The centres of the cells in `cells` (poles), largest polar ball first, each kept one leaving out
// the smaller ones closer to it than kPoleSpacing of their own radius.
constexpr double kPoleSpacing = 0.05;

std::vector<Eigen::Vector3d> spaced_poles(const Tetrahedralization& t, const std::vector<int>& cells) {
  if (cells.empty()) return {};
  const size_t m = cells.size();
  PointIndex<3>::Points centres(Eigen::Index(m), 3);
  std::vector<double> radius(m);
  for (size_t i = 0; i < m; ++i) {
    const auto& cell = t.cells[size_t(cells[i])];
    centres.row(Eigen::Index(i)) = t.centers[size_t(cells[i])].transpose();
    radius[i] = (t.centers[size_t(cells[i])] - t.points[size_t(cell[0])]).norm();
  }
  std::vector<uint32_t> order(m);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return radius[a] > radius[b]; });
  const PointIndex<3> index(centres);
  std::vector<char> left_out(m, 0);
  std::vector<std::pair<uint32_t, double>> near;
  std::vector<Eigen::Vector3d> kept;
  for (const uint32_t i : order) {
    if (left_out[i]) continue;
    kept.push_back(centres.row(i).transpose());
    const double reach = kPoleSpacing * radius[i];
    index.within(centres.row(i).data(), reach * reach, near);
    for (const auto& [j, squared] : near)
      if (squared < kPoleSpacing * kPoleSpacing * radius[j] * radius[j]) left_out[j] = 1;
  }
  return kept;
}

}  // namespace

FacetSet crust_triangles(const Tetrahedralization& t, const Poles& poles, Progress& progress,
                         const BatchCheck& after_batch) {
  const int n = int(t.points.size());
  std::vector<int> pole_cells;
  for (int v = 0; v < n; ++v)
    for (int c : {poles.positive[v], poles.negative[v]})
      if (c != kNoPole && !t.infinite(c)) pole_cells.push_back(c);
  std::sort(pole_cells.begin(), pole_cells.end());
  pole_cells.erase(std::unique(pole_cells.begin(), pole_cells.end()), pole_cells.end());
  std::vector<Eigen::Vector3d> points = t.points;
  for (const Eigen::Vector3d& pole : spaced_poles(t, pole_cells)) points.push_back(pole);

  Tetrahedralization with_poles;
  {
    auto phase = progress.phase(0.0, 0.8);
    with_poles = delaunay_tetrahedralization(points, progress, after_batch);
  }
  FacetSet crust(t);
  tbb::parallel_for(tbb::blocked_range<int>(0, with_poles.num_cells(), 2048), [&](const tbb::blocked_range<int>& range) {
    progress.check();
    for (int c = range.begin(); c < range.end(); ++c)
      for_each_finite_facet(with_poles, c, [&](int k) {
        const int a = with_poles.cells[c][kFacetVertex[k][0]], b = with_poles.cells[c][kFacetVertex[k][1]],
                  d = with_poles.cells[c][kFacetVertex[k][2]];
        if (a >= n || b >= n || d >= n) return;
        const auto [cell, facet] = find_facet(t, a, b, d);
        if (cell >= 0) crust.set(t, cell, facet, true);
      });
  });
  progress.report(1.0);
  return crust;
}

}  // namespace tessa::reconstruction
