// Restricted Voronoi diagram benchmark: the time of one RVD with its cell moments (what each CVT
// iteration computes) on a shared mesh, with 1 and with all threads, and whether the moments are
// bitwise the same whatever the thread count. Prints a markdown table.
//
//   bench_rvd [--meshes DIR] [--mesh NAME] [--seeds N] [--runs R]
//
// Seeds are N input vertices taken at even index steps. Each run moves them by a tiny amount, as a
// late optimiser step does: the first run builds the neighbour lists, the others reuse them.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "tessa/io.h"
#include "tessa/restricted_voronoi.h"

using namespace tessa;

namespace {

struct Timing {
  double best = 1e300, median = 0;
  CellMoments<3> moments;
};

Timing time_rvd(const Mesh& mesh, const RestrictedVoronoiDiagram<3>::Points& seeds, int threads, int runs) {
  Timing timing;
  std::vector<double> seconds;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    RestrictedVoronoiDiagram<3> rvd(RestrictedVoronoiDiagram<3>::Points(mesh.V), mesh.F);
    Progress progress;
    for (int run = 0; run < runs; ++run) {
      RestrictedVoronoiDiagram<3>::Points moved = seeds;
      moved.col(0).array() += 1e-9 * run;
      const auto start = std::chrono::steady_clock::now();
      rvd.set_seeds(moved);
      timing.moments = cell_moments(rvd, progress);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  });
  std::sort(seconds.begin(), seconds.end());
  timing.best = seconds.front();
  timing.median = seconds[seconds.size() / 2];
  return timing;
}

}  // namespace

int main(int argc, char** argv) {
  std::string directory = "../shared/data/meshes", name = "stanford-bunny.obj";
  long long count = 10000;
  int runs = 7;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--meshes") directory = argv[i + 1];
    else if (flag == "--mesh") name = argv[i + 1];
    else if (flag == "--seeds") count = std::atoll(argv[i + 1]);
    else if (flag == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::filesystem::path path = std::filesystem::path(directory) / name;
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "bench_rvd: %s not found (give --meshes DIR)\n", path.c_str());
    return 2;
  }
  const Mesh mesh = read_mesh(path.string());
  count = std::min<long long>(count, mesh.V.rows());
  RestrictedVoronoiDiagram<3>::Points seeds(count, 3);
  for (long long k = 0; k < count; ++k) seeds.row(k) = mesh.V.row(Eigen::Index(k * mesh.V.rows() / count));

  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  const int cores = int(std::thread::hardware_concurrency());
  std::printf("%s: %lld facets, %lld seeds, best and median of %d runs; load average %.1f\n\n", name.c_str(),
              (long long)mesh.F.rows(), count, runs, load[0]);
  std::printf("| threads | best (ms) | median (ms) | speed-up (best) | moments as with 1 thread |\n|---|---|---|---|---|\n");
  const Timing one = time_rvd(mesh, seeds, 1, runs);
  std::printf("| 1 | %.1f | %.1f | 1.00× | – |\n", 1e3 * one.best, 1e3 * one.median);
  for (int threads = 2; threads <= cores; threads *= 2) {
    const Timing many = time_rvd(mesh, seeds, threads, runs);
    const bool same = many.moments.mass == one.moments.mass && many.moments.moment == one.moments.moment &&
                      many.moments.energy == one.moments.energy;
    std::printf("| %d | %.1f | %.1f | %.2f× | %s |\n", threads, 1e3 * many.best, 1e3 * many.median, one.best / many.best,
                same ? "bitwise" : "DIFFERENT");
  }
  return 0;
}
