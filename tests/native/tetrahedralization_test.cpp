// The flat Delaunay tetrahedralization that Cocone and Crust read: cells positively oriented and in
// canonical order, neighbours linked both ways across the facets they share, the Euler relation of
// the 3-sphere, and the same arrays whatever the thread count or the CPU time other programs leave
// it, on points in general position and on a lattice, where every cube's eight corners are
// cospherical.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <random>
#include <set>
#include <thread>

#include "busy_processes.h"
#include "reconstruct/tetrahedralization.h"
#include "tessa/progress.h"

namespace tessa::reconstruction {
namespace {

std::vector<Eigen::Vector3d> random_points(int n) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> points(n);
  for (auto& p : points) p = {u(random), u(random), u(random)};
  return points;
}

std::vector<Eigen::Vector3d> lattice_points(int side) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) points.emplace_back(i, j, k);
  return points;
}

Tetrahedralization on_threads(const std::vector<Eigen::Vector3d>& points, int threads) {
  tbb::task_arena arena(threads);
  return arena.execute([&] {
    Progress progress;
    return delaunay_tetrahedralization(points, progress);
  });
}

void expect_canonical(const Tetrahedralization& t) {
  const int n = t.num_cells();
  std::set<std::array<int, 2>> edges;
  std::array<int, 4> previous{};
  for (int c = 0; c < n; ++c) {
    const auto& v = t.cells[c];
    // Ascending, except that the last two may be swapped to keep the orientation.
    EXPECT_LT(v[0], v[1]);
    EXPECT_LT(v[1], std::min(v[2], v[3]));
    std::array<int, 4> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    if (c > 0) EXPECT_LT(previous, sorted) << "cell " << c;
    previous = sorted;
    if (!t.infinite(c)) {
      const Eigen::Vector3d a = t.points[v[0]];
      const double volume = (t.points[v[1]] - a).dot((t.points[v[2]] - a).cross(t.points[v[3]] - a));
      EXPECT_GT(volume, 0) << "cell " << c;
    }
    for (int k = 0; k < 4; ++k) {
      const int d = t.neighbors[c][k];
      const int j = t.mirror(c, k);
      ASSERT_GE(j, 0) << "cell " << c << " is not a neighbour of its neighbour " << d;
      for (int i = 0; i < 4; ++i)
        if (i != k) EXPECT_GE(t.index_in(d, v[i]), 0) << "cells " << c << " and " << d << " share no facet";
      EXPECT_EQ(t.index_in(d, v[k]), -1);
      for (int i = k + 1; i < 4; ++i) edges.insert({std::min(v[i], v[k]), std::max(v[i], v[k])});
    }
  }
  // The triangulation with its infinite vertex is one of the 3-sphere: V - E + F - C = 0, F = 2C.
  int vertices = 1;
  for (int p = 0; p < int(t.points.size()); ++p) vertices += t.incident_count(p) > 0;
  EXPECT_EQ(vertices - int(edges.size()) + 2 * n - n, 0);
}

// More points than one insertion batch holds.
TEST(Tetrahedralization, RandomPointsGiveCanonicalCellsWhateverTheThreadCount) {
  const auto points = random_points(60'000);
  const Tetrahedralization one = on_threads(points, 1), two = on_threads(points, 2);
  expect_canonical(two);
  EXPECT_EQ(one.cells, two.cells);
  EXPECT_EQ(one.neighbors, two.neighbors);
  for (int p = 0; p < int(points.size()); ++p) EXPECT_GT(two.incident_count(p), 0);
}

TEST(Tetrahedralization, CosphericalLatticeGivesCanonicalCellsWhateverTheThreadCount) {
  const auto points = lattice_points(12);
  const Tetrahedralization one = on_threads(points, 1), two = on_threads(points, 2);
  expect_canonical(two);
  EXPECT_EQ(one.cells, two.cells);
  EXPECT_EQ(one.neighbors, two.neighbors);
  // The hull is the cube: its 6 faces of 11 × 11 squares make 2 · 6 · 121 infinite cells.
  int infinite = 0;
  for (int c = 0; c < two.num_cells(); ++c) infinite += two.infinite(c);
  EXPECT_EQ(infinite, 2 * 6 * 121);
}

// With other processes spinning on every core, the insertion gets less CPU time than its threads
// ask for and goes on with fewer threads (one here, sequentially, in the parallel triangulation):
// the same cells.
TEST(Tetrahedralization, SameCellsWhenOtherProgramsHoldTheCores) {
  const auto points = random_points(120'000);
  const Tetrahedralization free = on_threads(points, 2);
  const Tetrahedralization loaded = [&] {
    const test::BusyProcesses load(int(std::max(2u, std::thread::hardware_concurrency())));
    return on_threads(points, 2);
  }();
  EXPECT_EQ(free.cells, loaded.cells);
  EXPECT_EQ(free.neighbors, loaded.neighbors);
}

}  // namespace
}  // namespace tessa::reconstruction
