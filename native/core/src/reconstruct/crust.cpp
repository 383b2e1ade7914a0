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

// The centres of the cells in `cells` (poles), without those within kPoleSpacing of their own
// radius of a centre of a larger cell already kept: largest first, each kept pole leaves out the
// smaller ones that close to it.
constexpr double kPoleSpacing = 0.05;

std::vector<Eigen::Vector3d> spaced_poles(const Tetrahedralization& t, const std::vector<int>& cells) {
  if (cells.empty()) return {};
  const int m = int(cells.size());
  PointIndex<3>::Points centres(m, 3);
  std::vector<double> radius(cells.size());
  for (int i = 0; i < m; ++i) {
    const int c = cells[size_t(i)];
    centres.row(i) = t.centers[size_t(c)].transpose();
    radius[size_t(i)] = (t.centers[size_t(c)] - t.points[size_t(t.cells[size_t(c)][0])]).norm();
  }
  std::vector<int> order(cells.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return radius[size_t(a)] > radius[size_t(b)]; });
  const PointIndex<3> index(centres);
  std::vector<char> left_out(cells.size(), 0);
  std::vector<std::pair<uint32_t, double>> near;
  std::vector<Eigen::Vector3d> kept;
  for (const int i : order) {
    if (left_out[size_t(i)]) continue;
    kept.push_back(centres.row(i).transpose());
    const double reach = kPoleSpacing * radius[size_t(i)];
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
