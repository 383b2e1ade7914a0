// Surface reconstruction benchmark: Cocone (the default), Crust, CGAL's Advancing Front and CGAL's
// Poisson on the vertices of the shared test meshes, clean and noisy, plus the speed of the default
// method on the Stanford bunny and a scale run on dense samples of a mesh. Prints markdown tables.
//
//   bench_reconstruct [--meshes DIR] [--runs N] [--case NAME]...
//                                                      quality tables (of the named meshes) and the bunny timing
//   bench_reconstruct --scale N [--mesh NAME]          N points sampled on a mesh: time and peak memory
//   bench_reconstruct --noise-seeds N [--case NAME]... cocone on noisy samples drawn with seeds 1..N
//   bench_reconstruct --scale N --busy K               the same while K other processes spin, as other
//                                                      programs holding the cores would
//
// Noisy inputs: every vertex moved by Gaussian noise of σ = 0.2% of the bounding-box diagonal, and 5%
// more points uniform in the bounding box; reconstructed with the default preprocessing. Hausdorff
// distances are two-sided, to the original mesh, in % of its diagonal.
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "busy_processes.h"
#include "tessa/errors.h"
#include "tessa/io.h"
#include "tessa/quality.h"
#include "tessa/reconstruct.h"

namespace {

using namespace tessa;

const ReconstructMethod kMethods[] = {ReconstructMethod::cocone, ReconstructMethod::crust,
                                      ReconstructMethod::advancing_front, ReconstructMethod::poisson};
const char* const kMeshes[] = {"stanford-bunny.obj", "spot.obj", "3holes.off", "bunny.off", "fandisk.off", "camelhead.off"};

// Peak resident memory since the last reset, in bytes (Linux: VmHWM, reset through clear_refs).
double peak_memory_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0;
  return 0;
}
void reset_peak_memory() { std::ofstream("/proc/self/clear_refs") << "5"; }

std::string busy_text(int busy) {
  return busy > 0 ? ", " + std::to_string(busy) + " other processes spinning meanwhile" : "";
}

PointSet noisy(const Mesh& mesh, unsigned seed) {
  const double diagonal = bounding_box_diagonal(mesh.V);
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, 0.002 * diagonal);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::RowVector3d lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
  const Eigen::Index n = mesh.V.rows(), outliers = n / 20;
  PointSet points;
  points.P.resize(n + outliers, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) points.P(i, k) = mesh.V(i, k) + noise(random);
  for (Eigen::Index i = n; i < n + outliers; ++i)
    for (int k = 0; k < 3; ++k) points.P(i, k) = lo[k] + unit(random) * (hi[k] - lo[k]);
  return points;
}

// n points uniformly distributed over the surface (by area).
PointSet surface_samples(const Mesh& mesh, long long n, unsigned seed) {
  std::vector<double> cumulative(size_t(mesh.F.rows()));
  double total = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative[size_t(f)] = total;
  }
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PointSet points;
  points.P.resize(n, 3);
  for (long long i = 0; i < n; ++i) {
    const auto f = Eigen::Index(std::upper_bound(cumulative.begin(), cumulative.end(), unit(random) * total) -
                                cumulative.begin());
    const Eigen::Index face = std::min<Eigen::Index>(f, mesh.F.rows() - 1);
    double u = unit(random), v = unit(random);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Eigen::Vector3d a = mesh.V.row(mesh.F(face, 0)), b = mesh.V.row(mesh.F(face, 1)), c = mesh.V.row(mesh.F(face, 2));
    points.P.row(Eigen::Index(i)) = (a + u * (b - a) + v * (c - a)).transpose();
  }
  return points;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string phases_of(const ReconstructResult& r) {
  std::string text;
  char item[64];
  for (const auto& [phase, s] : reconstruct_seconds(r)) {
    if (phase == "total" || s < 0.005) continue;
    std::snprintf(item, sizeof item, "%s%s %.2f", text.empty() ? "" : ", ", phase.c_str(), s);
    text += item;
  }
  return text;
}

std::string optional_text(const std::optional<long long>& value) { return value ? std::to_string(*value) : "-"; }

void quality_table(const std::string& folder, const std::vector<std::string>& meshes, bool noisy_input) {
  std::printf("\n### %s\n\n", noisy_input ? "Noisy samples (σ 0.2% of the diagonal, +5% outliers), default preprocessing"
                                          : "Clean samples (the mesh vertices), no preprocessing");
  std::printf("| mesh | method | points | seconds | V | F | Hausdorff %% | non-manifold edges | boundary loops | "
              "components | genus (original) | samples used %% | Q mean | min angle |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& mesh_name : meshes) {
    const char* name = mesh_name.c_str();
    const std::string path = folder + "/" + mesh_name;
    if (!std::filesystem::exists(path)) continue;
    const Mesh original = read_mesh(path);
    Progress progress;
    const QualityReport reference = quality_report(original, nullptr, {}, progress);
    PointSet points;
    points.P = original.V;
    if (noisy_input) points = noisy(original, 7);
    for (ReconstructMethod method : kMethods) {
      ReconstructOptions options;
      options.method = method;
      options.preprocess = noisy_input;
      try {
        const auto start = std::chrono::steady_clock::now();
        const ReconstructResult r = reconstruct(points, options, progress);
        const double seconds = seconds_since(start);
        const QualityReport q = quality_report(r.mesh, &original, {}, progress);
        char used[32] = "-";
        if (r.samples_used >= 0) std::snprintf(used, sizeof used, "%.2f", 100.0 * r.samples_used / double(r.points.P.rows()));
        std::printf("| %s | %s | %lld | %.2f | %lld | %lld | %.3f | %lld | %lld | %lld | %s (%s) | %s | %.3f | %.1f |\n", name,
                    method_name(method), (long long)points.P.rows(), seconds, q.vertices, q.faces, *q.hausdorff_pct_diag,
                    q.nonmanifold_edges, q.boundary_loops, q.components, optional_text(q.genus).c_str(),
                    optional_text(reference.genus).c_str(), used, q.q_mean, q.min_angle_deg);
      } catch (const InputError& e) {
        std::printf("| %s | %s | %lld | failed: %s |||||||||||\n", name, method_name(method), (long long)points.P.rows(), e.what());
      }
      std::fflush(stdout);
    }
  }
}

// The noisy inputs' figures depend on where the noise and the outliers fall: the default method on
// the same mesh with noise drawn from seeds 1..seeds, and the spread of its Hausdorff distance.
void noise_seed_table(const std::string& folder, const std::vector<std::string>& meshes, int seeds) {
  std::printf("\n### Noisy samples over noise seeds 1-%d (σ 0.2%% of the diagonal, +5%% outliers), cocone, default "
              "preprocessing\n\n",
              seeds);
  std::printf("| mesh | Hausdorff %% per seed | min | mean | max | seeds over 1%% | most boundary loops | genus kept |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const std::string& mesh_name : meshes) {
    const std::string path = folder + "/" + mesh_name;
    if (!std::filesystem::exists(path)) continue;
    const Mesh original = read_mesh(path);
    Progress progress;
    const QualityReport reference = quality_report(original, nullptr, {}, progress);
    std::vector<double> distances;
    std::string per_seed;
    long long most_loops = 0;
    int genus_kept = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const ReconstructResult r = reconstruct(noisy(original, unsigned(seed)), ReconstructOptions(), progress);
      const QualityReport q = quality_report(r.mesh, &original, {}, progress);
      distances.push_back(*q.hausdorff_pct_diag);
      char text[16];
      std::snprintf(text, sizeof text, "%s%.3f", per_seed.empty() ? "" : " ", distances.back());
      per_seed += text;
      most_loops = std::max(most_loops, q.boundary_loops);
      genus_kept += q.genus == reference.genus;
    }
    double sum = 0;
    for (double d : distances) sum += d;
    std::printf("| %s | %s | %.3f | %.3f | %.3f | %d | %lld | %d of %d |\n", mesh_name.c_str(), per_seed.c_str(),
                *std::min_element(distances.begin(), distances.end()), sum / double(seeds),
                *std::max_element(distances.begin(), distances.end()),
                int(std::count_if(distances.begin(), distances.end(), [](double d) { return d > 1.0; })), most_loops,
                genus_kept, seeds);
    std::fflush(stdout);
  }
}

void bunny_timing(const std::string& folder, int runs) {
  const std::string path = folder + "/stanford-bunny.obj";
  if (!std::filesystem::exists(path)) return;
  PointSet points;
  points.P = read_mesh(path).V;
  std::printf("\n### Speed: stanford-bunny.obj vertices (%lld points), cocone, no preprocessing, best of %d\n\n",
              (long long)points.P.rows(), runs);
  std::printf("| threads | best (s) | median (s) | phases of the best run (s) |\n|---|---|---|---|\n");
  for (int threads : {0, 1}) {
    ReconstructOptions options;
    options.preprocess = false;
    options.threads = threads;
    std::vector<double> times;
    ReconstructResult best;
    for (int run = 0; run < runs; ++run) {
      Progress progress;
      const auto start = std::chrono::steady_clock::now();
      ReconstructResult r = reconstruct(points, options, progress);
      times.push_back(seconds_since(start));
      if (times.back() <= *std::min_element(times.begin(), times.end())) best = std::move(r);
    }
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    std::printf("| %s | %.3f | %.3f | %s |\n", threads == 0 ? "all" : "1", sorted.front(), sorted[sorted.size() / 2],
                phases_of(best).c_str());
  }
}

int scale_run(const std::string& folder, const std::string& mesh_name, long long n, const std::string& method,
              int busy) {
  const Mesh mesh = read_mesh(folder + "/" + mesh_name);
  const PointSet points = surface_samples(mesh, n, 11);
  std::printf("\n### Scale: %lld points sampled uniformly on %s, %s, no preprocessing%s\n\n", n, mesh_name.c_str(),
              method.c_str(), busy_text(busy).c_str());
  ReconstructOptions options;
  options.method = method_from_name(method);
  options.preprocess = false;
  reset_peak_memory();
  const double before = peak_memory_bytes();
  Progress progress;
  const test::BusyProcesses load(busy);
  const auto start = std::chrono::steady_clock::now();
  try {
    const ReconstructResult r = reconstruct(points, options, progress);
    const double seconds = seconds_since(start);
    const double peak = peak_memory_bytes();
    const QualityReport& q = r.quality;
    std::printf("| points | seconds | peak memory (GB) | input memory (GB) | V | F | non-manifold edges | boundary loops | "
                "components | genus | samples used %% |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::printf("| %lld | %.1f | %.2f | %.2f | %lld | %lld | %lld | %lld | %lld | %s | %.2f |\n\n", n, seconds, peak / 1e9,
                before / 1e9, q.vertices, q.faces, q.nonmanifold_edges, q.boundary_loops, q.components,
                optional_text(q.genus).c_str(), 100.0 * r.samples_used / double(n));
    std::printf("Phases (s): %s\n", phases_of(r).c_str());
  } catch (const InputError& e) {
    std::printf("Refused: %s (after %.1f s; peak memory %.2f GB)\n", e.what(), seconds_since(start),
                peak_memory_bytes() / 1e9);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string folder = TESSA_SHARED_MESHES, mesh = "stanford-bunny.obj", method = "cocone";
  long long scale = 0;
  int runs = 5, noise_seeds = 0, busy = 0;
  std::vector<std::string> cases;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--meshes") folder = value();
    else if (arg == "--runs") runs = std::stoi(value());
    else if (arg == "--scale") scale = std::stoll(value());
    else if (arg == "--mesh") mesh = value();
    else if (arg == "--method") method = value();
    else if (arg == "--case") cases.push_back(value());
    else if (arg == "--noise-seeds") noise_seeds = std::stoi(value());
    else if (arg == "--busy") busy = std::stoi(value());
    else {
      std::fprintf(stderr,
                   "usage: %s [--meshes DIR] [--runs N] [--case NAME]... | --scale N [--mesh NAME] [--method M] [--busy K] | "
                   "--noise-seeds N [--case NAME]...\n",
                   argv[0]);
      return 2;
    }
  }
  if (!std::filesystem::is_directory(folder)) {
    std::fprintf(stderr, "no test meshes at %s (pass --meshes DIR)\n", folder.c_str());
    return 1;
  }
  if (scale > 0) return scale_run(folder, mesh, scale, method, busy);
  if (cases.empty()) cases.assign(std::begin(kMeshes), std::end(kMeshes));
  if (noise_seeds > 0) {
    noise_seed_table(folder, cases, noise_seeds);
    return 0;
  }
  bunny_timing(folder, runs);
  quality_table(folder, cases, false);
  quality_table(folder, cases, true);
  return 0;
}
