#include "tetrahedralization.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numeric>

#include "tessa/errors.h"
#include "tessa/parallel.h"

namespace tessa::reconstruction {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

template <class ConcurrencyTag>
using Delaunay = CGAL::Delaunay_triangulation_3<
    Kernel, CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>,
                                                 CGAL::Triangulation_cell_base_with_info_3<int, Kernel>,
                                                 ConcurrencyTag>>;

// Points are inserted in batches, each followed by a report (so a check for cancellation) and by
// the caller's check of the cells made. Batches of a sixteenth of the points took up to 3.7 s each
// on a million random samples of a torus, so they are of fixed size, cut from one spatial sort of
// all the points (CGAL's Hilbert sort by scales, as its own insertion of a range does): consecutive
// points then lie close together, and each point's location walk stays short. In batches of 50,000
// sorted alone, Crust on a million samples of the bunny took 121 s (81 s in sixteenths), and 55 s
// with the one sort.
constexpr size_t kBatch = 50'000;

// CGAL's parallel insertion locks the region it changes, and a thread that finds it locked gives up
// and tries again. Two things make that slower than one thread:
// - Other programs holding the cores: the system can put a holder aside in the middle of an
//   insertion while the other thread retries. With two other processes spinning on the two cores, a
//   first batch of 50,000 random torus samples took 10.2 s on two threads, which got 0.58 of a core
//   between them. So each batch on several threads measures the CPU time it got per second: one that
//   got less than kFairShare of its threads' time makes the next batches run on as many threads as it
//   got (one: sequentially, as fast as ever).
// - Vertices with very many neighbours, which every insertion nearby changes: Crust's poles of a
//   tube-like or round shape, near its medial axis. The threads then contend for the same locks
//   while the CPU stays busy: Crust's triangulation of 20,000 random samples of a sphere and their
//   pole (the one at the centre, crust.h) took 0.27 s on one thread and 6.7 s on two.
// So every kProbeEvery batches, a short batch of kProbeBatch points on every thread measures the CPU
// time the threads get, a short one on one thread the points it inserts per second, and the next, a
// full batch on as many threads as got their share, its points per second beside it. When the one
// thread was faster, the batches up to the next probes run on one thread. (A short batch on several
// threads is no measure of their speed: its points lie close together, and the threads contend for
// them. Full batches vary too: 48,000–268,000 points a second on two threads through a million
// samples of the bunny, against 117,000–173,000 on one.)
constexpr double kFairShare = 0.7;
constexpr int kProbeEvery = 10;
constexpr size_t kProbeBatch = 5'000;

double process_cpu_seconds() {
  timespec time;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &time);
  return double(time.tv_sec) + 1e-9 * double(time.tv_nsec);
}

template <class Triangulation>
void insert_in_batches(Triangulation& dt, std::vector<std::pair<Point, int>>& input, Progress& progress,
                       const BatchCheck& after_batch) {
  if (input.size() > kBatch) {
    using Traits = CGAL::Spatial_sort_traits_adapter_3<Kernel, CGAL::First_of_pair_property_map<std::pair<Point, int>>>;
    CGAL::spatial_sort<CGAL::Parallel_if_available_tag>(input.begin(), input.end(), Traits());
  }
  auto* const locks = dt.get_lock_data_structure();
  struct RestoreLocks {
    Triangulation& triangulation;
    decltype(locks) saved;
    ~RestoreLocks() { triangulation.set_lock_data_structure(saved); }
  } restore{dt, locks};  // also when a check throws
  const int most = locks ? tbb::this_task_arena::max_concurrency() : 1;
  int threads = most;
  double sequential_rate = 0;  // points a second in the last short batch on one thread
  for (size_t begin = 0, batch = 0; begin < input.size(); ++batch) {
    const int step = most > 1 ? int(batch % kProbeEvery) : -1;  // 0, 1, 2: the probes
    const int used = step == 0 ? most : step == 1 ? 1 : threads;
    const size_t end = std::min(input.size(), begin + (step == 0 || step == 1 ? kProbeBatch : kBatch));
    const auto start = std::chrono::steady_clock::now();
    const double cpu = process_cpu_seconds();
    dt.set_lock_data_structure(used > 1 ? locks : nullptr);
    tbb::task_arena(used).execute([&] { dt.insert(input.begin() + long(begin), input.begin() + long(end)); });
    const double seconds = std::max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1e-6);
    const double rate = double(end - begin) / seconds;
    if (step == 1) sequential_rate = rate;
    if (used > 1) {
      const double cores = (process_cpu_seconds() - cpu) / seconds;
      threads = cores >= kFairShare * used ? used : std::max(1, int(std::lround(cores)));
      if (step == 2 && rate < sequential_rate) threads = 1;
    }
    begin = end;
    progress.report(0.8 * double(end) / double(input.size()));
    if (after_batch) after_batch((long long)end, (long long)input.size(), (long long)dt.tds().number_of_cells());
  }
}

// The permutation that sorts v ascending, and whether it is odd. A sorting network, each of whose
// swaps flips the parity: with std::sort, an inversion count and a sorted copy of every cell, this
// took 2.9 s for the 21.7 million cells of a million random samples of a torus.
std::pair<std::array<int, 4>, bool> sorting_permutation(const std::array<int, 4>& v) {
  std::array<int, 4> order{0, 1, 2, 3};
  bool odd = false;
  auto sort_pair = [&](int i, int j) {
    if (v[order[j]] < v[order[i]]) {
      std::swap(order[i], order[j]);
      odd = !odd;
    }
  };
  sort_pair(0, 1);
  sort_pair(2, 3);
  sort_pair(0, 2);
  sort_pair(1, 3);
  sort_pair(1, 2);
  return {order, odd};
}

// The canonical form of cell c: its vertices ascending, except that the last two are swapped when
// sorting took an odd permutation, so that the orientation is kept. Returns the permutation.
std::array<int, 4> canonical_order(const std::array<int, 4>& v) {
  auto [order, odd] = sorting_permutation(v);
  if (odd) std::swap(order[2], order[3]);
  return order;
}

// The cells in canonical order: sorted by their sorted vertex lists, so that the order no longer
// depends on insertion. Distinct cells have distinct vertex sets, so the order is total. A bucket sort
// by the smallest vertex, then a sort of each bucket's few cells (22 on average for random samples of
// a torus), with the rest of the key beside the cell: a comparison sort of the cell indices through
// their keys took 3 s for the 22 million cells of a million such points, mostly in cache misses.
std::vector<int> canonical_cell_order(const std::vector<std::array<int, 4>>& cells, int num_points,
                                      Progress& progress) {
  struct Entry {
    std::array<int, 3> rest;
    int cell;
  };
  const int n = int(cells.size());
  // Bucket v + 1 holds the cells whose smallest vertex is v (bucket 0: those with the infinite one).
  std::vector<int> begin(size_t(num_points) + 2, 0);
  for (const auto& cell : cells) ++begin[size_t(*std::min_element(cell.begin(), cell.end()) + 2)];
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  std::vector<Entry> entries(n);
  {
    std::vector<int> fill(begin.begin(), begin.end() - 1);
    for (int c = 0; c < n; ++c) {
      if (c % (1 << 20) == 0) progress.check();
      const std::array<int, 4> k = sorting_permutation(cells[c]).first;
      entries[fill[size_t(cells[c][k[0]] + 1)]++] = {{cells[c][k[1]], cells[c][k[2]], cells[c][k[3]]}, c};
    }
  }
  progress.report(0.86);
  tbb::parallel_for(tbb::blocked_range<int>(0, num_points + 1, 8192), [&](const tbb::blocked_range<int>& range) {
    progress.check();
    for (int b = range.begin(); b < range.end(); ++b)
      std::sort(entries.begin() + begin[b], entries.begin() + begin[b + 1],
                [](const Entry& x, const Entry& y) { return x.rest < y.rest; });
  });
  std::vector<int> order(n);
  tbb::parallel_for(0, n, [&](int i) { order[i] = entries[i].cell; });
  return order;
}

template <class Triangulation>
void flatten(Triangulation& dt, Tetrahedralization& t, Progress& progress) {
  auto& tds = dt.tds();
  const int n = int(tds.number_of_cells());
  std::vector<typename Triangulation::Cell_handle> handles;
  handles.reserve(n);
  int id = 0;
  for (auto c = tds.cells_begin(); c != tds.cells_end(); ++c) {
    c->info() = id++;
    handles.push_back(c);
  }
  // Reading the neighbours' and vertices' ids is a cache miss each: in parallel.
  std::vector<std::array<int, 4>> cells(n), neighbors(n);
  parallel_for_reporting(n, progress, 0.8, 0.84, [&](int c) {
    for (int k = 0; k < 4; ++k) {
      const auto v = handles[c]->vertex(k);
      cells[c][k] = dt.is_infinite(v) ? kInfinite : v->info();
      neighbors[c][k] = handles[c]->neighbor(k)->info();
    }
  });
  handles = {};
  dt.clear();

  const std::vector<int> order = canonical_cell_order(cells, int(t.points.size()), progress);
  progress.report(0.9);
  std::vector<int> position(n);
  tbb::parallel_for(0, n, [&](int i) { position[order[i]] = i; });
  t.cells.resize(n);
  t.neighbors.resize(n);
  parallel_for_reporting(n, progress, 0.9, 0.92, [&](int i) {
    const int c = order[i];
    const std::array<int, 4> k = canonical_order(cells[c]);
    for (int j = 0; j < 4; ++j) {
      t.cells[i][j] = cells[c][k[j]];
      t.neighbors[i][j] = position[neighbors[c][k[j]]];
    }
  });
}

void build_incidence(Tetrahedralization& t) {
  const int n = int(t.points.size());
  t.incident_begin.assign(n + 1, 0);
  for (const auto& cell : t.cells)
    for (int v : cell)
      if (v != kInfinite) ++t.incident_begin[v + 1];
  std::partial_sum(t.incident_begin.begin(), t.incident_begin.end(), t.incident_begin.begin());
  t.incident.resize(t.incident_begin[n]);
  std::vector<int> fill(t.incident_begin.begin(), t.incident_begin.end() - 1);
  for (int c = 0; c < t.num_cells(); ++c)
    for (int v : t.cells[c])
      if (v != kInfinite) t.incident[fill[v]++] = c;
}

// `dimension`: that of the points' affine hull, below 3.
[[noreturn]] void throw_flat(int dimension) {
  static const char* const shapes[] = {"all at one position", "collinear", "coplanar"};
  throw InputError(std::string("the points are ") + shapes[std::clamp(dimension, 0, 2)] +
                   ": a surface needs points spanning three dimensions (at least 4 not in one plane)");
}

}  // namespace

void require_three_dimensions(const std::vector<Eigen::Vector3d>& points) {
  auto point = [&](size_t i) { return Point(points[i].x(), points[i].y(), points[i].z()); };
  // The first point, the first other one, the first off their line: any point off their plane spans.
  size_t second = 0, third = 0;
  for (size_t i = 1; i < points.size() && !second; ++i)
    if (point(i) != point(0)) second = i;
  if (!second) throw_flat(0);
  for (size_t i = second + 1; i < points.size() && !third; ++i)
    if (!CGAL::collinear(point(0), point(second), point(i))) third = i;
  if (!third) throw_flat(1);
  for (size_t i = third + 1; i < points.size(); ++i)
    if (!CGAL::coplanar(point(0), point(second), point(third), point(i))) return;
  throw_flat(2);
}

Eigen::Vector3d Tetrahedralization::facet_normal(int c, int k) const {
  const Eigen::Vector3d& a = points[cells[c][kFacetVertex[k][0]]];
  const Eigen::Vector3d& b = points[cells[c][kFacetVertex[k][1]]];
  const Eigen::Vector3d& d = points[cells[c][kFacetVertex[k][2]]];
  return (b - a).cross(d - a).normalized();
}

Eigen::Vector3d circumcenter(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                             const Eigen::Vector3d& d, double max_radius) {
  const Eigen::Vector3d u = b - a, v = c - a, w = d - a;
  const double denominator = 2.0 * u.dot(v.cross(w));
  Eigen::Vector3d offset;
  // Below this relative volume the double formula loses all its digits: compute the center exactly.
  if (std::abs(denominator) > 1e-9 * u.norm() * v.norm() * w.norm()) {
    offset = (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v)) /
             denominator;
  } else {
    using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
    auto exact = [](const Eigen::Vector3d& p) { return Exact::Point_3(p.x(), p.y(), p.z()); };
    if (CGAL::coplanar(exact(a), exact(b), exact(c), exact(d))) {
      offset = u.cross(v);
      if (offset.squaredNorm() == 0) offset = u.cross(w);
      if (offset.squaredNorm() == 0) offset = v.cross(w);
      offset = offset.squaredNorm() > 0 ? Eigen::Vector3d(offset.normalized() * max_radius) : Eigen::Vector3d::Zero();
    } else {
      const Exact::Point_3 center = CGAL::circumcenter(exact(a), exact(b), exact(c), exact(d));
      offset = Eigen::Vector3d(CGAL::to_double(center.x()), CGAL::to_double(center.y()), CGAL::to_double(center.z())) - a;
    }
  }
  const double radius = offset.norm();
  if (radius > max_radius) offset *= max_radius / radius;
  return a + offset;
}

Tetrahedralization delaunay_tetrahedralization(const std::vector<Eigen::Vector3d>& points, Progress& progress,
                                               const BatchCheck& after_batch) {
  Tetrahedralization t;
  t.points = points;
  std::vector<std::pair<Point, int>> input(points.size());
  for (size_t i = 0; i < points.size(); ++i) input[i] = {Point(points[i].x(), points[i].y(), points[i].z()), int(i)};

  int dimension = 0;
  if (tbb::this_task_arena::max_concurrency() > 1) {
    using Triangulation = Delaunay<CGAL::Parallel_tag>;
    CGAL::Bbox_3 box;
    for (const auto& p : input) box += p.first.bbox();
    typename Triangulation::Lock_data_structure locks(box, 50);
    Triangulation dt(&locks);
    insert_in_batches(dt, input, progress, after_batch);
    dimension = dt.dimension();
    if (dimension == 3) flatten(dt, t, progress);
  } else {
    Delaunay<CGAL::Sequential_tag> dt;
    insert_in_batches(dt, input, progress, after_batch);
    dimension = dt.dimension();
    if (dimension == 3) flatten(dt, t, progress);
  }
  if (dimension < 3) throw_flat(dimension);

  // Circumcenters stay within 1000 diagonals: farther ones only say "far along this direction".
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double max_radius = 1000.0 * (hi - lo).norm();
  t.centers.resize(t.cells.size());
  parallel_for_reporting(t.num_cells(), progress, 0.92, 0.96, [&](int c) {
    if (t.infinite(c)) return;
    const auto& v = t.cells[c];
    t.centers[c] = circumcenter(t.points[v[0]], t.points[v[1]], t.points[v[2]], t.points[v[3]], max_radius);
  });
  build_incidence(t);
  progress.report(1.0);
  return t;
}

}  // namespace tessa::reconstruction
