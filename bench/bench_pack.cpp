// Packing benchmark: tile coverage on surfaces, object density in a cube, against random
// sequential placement with rejection on the same inputs (the same count at its largest scale, and
// as many as fit at Tessa's scale), every layout checked for overlap by CGAL's exact
// triangle-triangle test of the placed meshes (tiles shrunk by 1% of their size; solids as they
// are, and tested for nesting too). Blender's rigid-body drop and settle
// is the other baseline, in bench_pack_blender.py. Non-convex containers (a torus, spot.obj, two
// spheres) are checked for objects crossing their surface.
//
// With a gap, every pair's separation (the exact distance between their triangles) is measured.
// On a container of 1.5 million faces, the longest wait between two progress reports.
//
//   bench_pack [MESH_DIR [CASE]]   MESH_DIR holds spot.obj and bunny.off (default: ../shared/data/meshes);
//                                  CASE runs only the cases whose name contains it
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/squared_distance_3.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "placed_meshes.h"
#include "shapes.h"
#include "tessa/io.h"
#include "tessa/pack.h"

using namespace tessa;
using Kernel = test::ExactKernel;

namespace {

// A closed prism of height h over a polygon given counter-clockwise around the origin.
Mesh prism(const std::vector<Eigen::Vector2d>& polygon, double h) {
  const int n = int(polygon.size());
  std::vector<Eigen::Vector3d> V;
  for (int level = 0; level < 2; ++level)
    for (const auto& p : polygon) V.emplace_back(p.x(), p.y(), level * h);
  V.emplace_back(0, 0, 0);
  V.emplace_back(0, 0, h);
  std::vector<std::array<int, 3>> F;
  for (int k = 0; k < n; ++k) {
    const int j = (k + 1) % n;
    F.push_back({2 * n, j, k});
    F.push_back({2 * n + 1, n + k, n + j});
    F.push_back({k, j, n + j});
    F.push_back({k, n + j, n + k});
  }
  return test::mesh_of(V, F);
}

// Random convex polygons of circumradius r: corners at jittered even angles on the circle.
std::vector<Mesh> convex_tiles(int count, double r, std::mt19937& random) {
  std::vector<Mesh> tiles;
  std::uniform_real_distribution<double> jitter(0.0, 0.7);
  for (int t = 0; t < count; ++t) {
    const int corners = 4 + t % 4;
    std::vector<Eigen::Vector2d> polygon;
    for (int k = 0; k < corners; ++k) {
      const double a = 2 * M_PI * (k + jitter(random)) / corners;
      polygon.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    tiles.push_back(prism(polygon, 0.02 * r));
  }
  return tiles;
}

// Concave tiles: a five-pointed star and a leaf with a notch.
std::vector<Mesh> concave_tiles(double r) {
  std::vector<Eigen::Vector2d> star, leaf;
  for (int k = 0; k < 10; ++k) {
    const double a = M_PI * k / 5, radius = k % 2 ? 0.55 * r : r;
    star.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  for (int k = 0; k < 24; ++k) {
    const double a = 2 * M_PI * k / 24;
    const double radius = r * (0.55 + 0.45 * std::abs(std::cos(a))) * (k == 12 ? 0.5 : 1.0);
    leaf.emplace_back(radius * std::cos(a), 0.6 * radius * std::sin(a));
  }
  return {prism(star, 0.02 * r), prism(leaf, 0.02 * r)};
}

Mesh torus(double R, double r) {
  const int nu = 32, nv = 12;
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      V.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
      F.push_back({a, b, c});
      F.push_back({a, c, d});
    }
  return test::mesh_of(V, F);
}

// Two unit icospheres side by side, 0.4 apart: one container of two parts.
Mesh two_spheres() {
  const Mesh one = test::icosphere(2);
  return test::disjoint_union({test::translated(one, {-1.2, 0, 0}), test::translated(one, {1.2, 0, 0})});
}

Mesh normalised(Mesh m, double size) {
  const Eigen::RowVector3d low = m.V.colwise().minCoeff(), high = m.V.colwise().maxCoeff();
  m.V = ((m.V.rowwise() - 0.5 * (low + high)) * (size / (high - low).maxCoeff())).eval();
  return m;
}

struct PlacedTriangles {
  std::vector<Kernel::Triangle_3> triangles;
  std::vector<Eigen::AlignedBox3d> boxes;
  Eigen::AlignedBox3d box;
};

PlacedTriangles placed_triangles(const Mesh& mesh, const Eigen::Matrix4d& matrix) {
  const Eigen::MatrixXd V = (matrix.topLeftCorner<3, 3>() * mesh.V.transpose()).colwise() + matrix.topRightCorner<3, 1>();
  PlacedTriangles out;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    Eigen::AlignedBox3d box;
    Kernel::Point_3 p[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d q = V.col(mesh.F(f, k));
      p[k] = Kernel::Point_3(q.x(), q.y(), q.z());
      box.extend(q);
    }
    out.triangles.emplace_back(p[0], p[1], p[2]);
    out.boxes.push_back(box);
    out.box.extend(box);
  }
  return out;
}

// The distance between two placed meshes (0 when they meet), computed exactly between the
// triangles that come within `reach` of each other; `reach` when none does.
double separation(const PlacedTriangles& a, const PlacedTriangles& b, double reach) {
  auto near = [&](const PlacedTriangles& m, const Eigen::AlignedBox3d& other) {
    std::vector<size_t> kept;
    const Eigen::AlignedBox3d grown(other.min().array() - reach, other.max().array() + reach);
    for (size_t t = 0; t < m.triangles.size(); ++t)
      if (grown.intersects(m.boxes[t])) kept.push_back(t);
    return kept;
  };
  double closest = reach * reach;
  for (const size_t s : near(a, b.box))
    for (const size_t t : near(b, a.box)) {
      const Eigen::Vector3d gap = (a.boxes[s].min() - b.boxes[t].max()).cwiseMax(b.boxes[t].min() - a.boxes[s].max());
      if (gap.cwiseMax(0.0).squaredNorm() >= closest) continue;
      closest = std::min(closest, CGAL::to_double(CGAL::squared_distance(a.triangles[s], b.triangles[t])));
    }
  return std::sqrt(closest);
}

// The smallest separation among the placed pairs, and the number of pairs closer than the gap
// less 1% of the smaller object's size (its bounding-box diagonal).
std::pair<double, int> separations(const std::vector<Mesh>& objects, const std::vector<PackInstance>& instances,
                                   double gap) {
  std::vector<PlacedTriangles> placed;
  for (const PackInstance& i : instances) placed.push_back(placed_triangles(objects[size_t(i.source)], i.matrix));
  double smallest = std::numeric_limits<double>::infinity();
  int short_pairs = 0;
  for (size_t a = 0; a < placed.size(); ++a)
    for (size_t b = a + 1; b < placed.size(); ++b) {
      const double size = std::min(placed[a].box.diagonal().norm(), placed[b].box.diagonal().norm());
      const double d = separation(placed[a], placed[b], 2 * gap);
      smallest = std::min(smallest, d);
      short_pairs += d < gap - 0.01 * size;
    }
  return {smallest, short_pairs};
}

// Instances with a vertex outside the unit cube.
int outside_cube(const std::vector<Mesh>& objects, const std::vector<PackInstance>& instances) {
  int count = 0;
  for (const PackInstance& i : instances) {
    const Eigen::MatrixXd V = (i.matrix.topLeftCorner<3, 3>() * objects[size_t(i.source)].V.transpose()).colwise() +
                              i.matrix.topRightCorner<3, 1>();
    count += V.minCoeff() < -1e-9 || V.maxCoeff() > 1 + 1e-9;
  }
  return count;
}

double enclosed_volume(const Mesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    v += Eigen::Vector3d(m.V.row(m.F(f, 0))).dot(Eigen::Vector3d(m.V.row(m.F(f, 1))).cross(Eigen::Vector3d(m.V.row(m.F(f, 2))))) / 6;
  return std::abs(v);
}

// Random sequential placement in the unit cube: objects placed one after another, each tried at
// random positions and rotations and kept when its mesh meets no placed one (exact test).
class RandomSequential {
 public:
  RandomSequential(const std::vector<Mesh>& objects, double scale) : objects_(objects), scale_(scale), random_(1) {
    for (const Mesh& m : objects) radius_.push_back(scale * m.V.rowwise().norm().maxCoeff());
  }

  // Places one copy of `source` within `attempts` tries; returns whether it found room.
  bool place(int source, int attempts) {
    std::uniform_real_distribution<double> uniform(0, 1);
    for (int attempt = 0; attempt < attempts; ++attempt) {
      const Eigen::Quaterniond q(uniform(random_) - 0.5, uniform(random_) - 0.5, uniform(random_) - 0.5,
                                 uniform(random_) - 0.5);
      PackInstance instance;
      instance.source = source;
      instance.matrix.topLeftCorner<3, 3>() = scale_ * q.normalized().toRotationMatrix();
      const Eigen::Vector3d c(uniform(random_), uniform(random_), uniform(random_));
      instance.matrix.topRightCorner<3, 1>() = c;
      if (outside_cube(objects_, {instance})) continue;
      const test::SurfaceMesh mesh = test::placed(objects_[size_t(source)], instance.matrix, 0);
      bool free = true;
      for (size_t j = 0; j < meshes_.size() && free; ++j)
        if ((centres_[j] - c).norm() < radius_[size_t(source)] + radius_[size_t(instances_[j].source)])
          free = !CGAL::Polygon_mesh_processing::do_intersect(mesh, meshes_[j]);
      if (!free) continue;
      instances_.push_back(instance);
      meshes_.push_back(mesh);
      centres_.push_back(c);
      return true;
    }
    return false;
  }

  // Volume of the placed objects (the unit cube's fraction).
  double density() const {
    double volume = 0;
    for (const PackInstance& i : instances_) volume += std::pow(scale_, 3) * enclosed_volume(objects_[size_t(i.source)]);
    return volume;
  }
  int placed_count() const { return int(instances_.size()); }

 private:
  const std::vector<Mesh>& objects_;
  double scale_;
  std::mt19937 random_;
  std::vector<double> radius_;
  std::vector<PackInstance> instances_;
  std::vector<test::SurfaceMesh> meshes_;
  std::vector<Eigen::Vector3d> centres_;
};

constexpr int kAttempts = 2000, kSaturationAttempts = 20000;

// `count` objects drawn evenly, each within kAttempts tries, at the largest scale (by bisection)
// at which all are placed: the density.
double random_sequential_counted(const std::vector<Mesh>& objects, int count) {
  double low = 0, high = 1, best = 0;
  for (int step = 0; step < 10; ++step) {
    const double scale = 0.5 * (low + high);
    RandomSequential placement(objects, scale);
    bool all = true;
    for (int k = 0; k < count && all; ++k) all = placement.place(k % int(objects.size()), kAttempts);
    if (all) low = scale, best = placement.density(); else high = scale;
  }
  return best;
}

// As many objects as fit at `scale`, drawn evenly, until one finds no room within kSaturationAttempts tries
// (random sequential adsorption near its saturation): the number placed and the density.
std::pair<int, double> random_sequential_saturated(const std::vector<Mesh>& objects, double scale) {
  RandomSequential placement(objects, scale);
  while (placement.place(placement.placed_count() % int(objects.size()), kSaturationAttempts)) {}
  return {placement.placed_count(), placement.density()};
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string only;  // run only the cases whose name contains this

void surface_case(const char* name, const Mesh& base, const std::vector<Mesh>& tiles) {
  if (std::string(name).find(only) == std::string::npos) return;
  Progress progress;
  SurfacePackingOptions options;
  const PackResult result = pack_on_surface(base, tiles, options, progress);
  std::printf("| %-38s | %5zu | %6.1f%% | %7.1f | %4d |\n", name, result.instances.size(), 100 * result.coverage,
              result.seconds, test::overlapping_pairs(tiles, result.instances, 0.01, false));
  std::fflush(stdout);
}

void container_case(const char* name, const std::vector<Mesh>& objects, int count) {
  if (std::string(name).find(only) == std::string::npos) return;
  Progress progress;
  ContainerPackingOptions options;
  options.count = count;
  const PackResult result = pack_in_container(test::unit_cube(), objects, options, progress);
  auto start = std::chrono::steady_clock::now();
  const double counted = random_sequential_counted(objects, count);
  const double counted_seconds = seconds_since(start);
  start = std::chrono::steady_clock::now();
  const auto [saturated_count, saturated] = random_sequential_saturated(objects, result.scale);
  const double saturated_seconds = seconds_since(start);
  const double better = std::max(counted, saturated);
  std::printf("| %-36s | %4d | %6.1f%% | %6.1f | %4d | %4d | %6.1f%% | %6.1f | %4d | %6.1f%% | %6.1f | %5.2f× |\n", name,
              count, 100 * result.coverage, result.seconds, test::overlapping_pairs(objects, result.instances, 0, true),
              outside_cube(objects, result.instances), 100 * counted, counted_seconds, saturated_count,
              100 * saturated, saturated_seconds, better > 0 ? result.coverage / better : 0.0);
  std::fflush(stdout);
}

void non_convex_case(const char* name, const Mesh& container, const std::vector<Mesh>& objects, int count) {
  if (std::string(name).find(only) == std::string::npos) return;
  Progress progress;
  ContainerPackingOptions options;
  options.count = count;
  const PackResult result = pack_in_container(container, objects, options, progress);
  std::printf("| %-36s | %4d | %6.1f%% | %6.1f | %4d | %4d |\n", name, count, 100 * result.coverage, result.seconds,
              test::overlapping_pairs(objects, result.instances, 0, true), test::objects_outside(container, objects, result.instances, 0));
  std::fflush(stdout);
}

// A packing with a gap: the smallest separation found among the pairs, and the pairs closer than
// the gap less 1% of their size.
void gap_case(const char* name, const PackResult& result, const std::vector<Mesh>& objects, double gap) {
  const auto [smallest, short_pairs] = separations(objects, result.instances, gap);
  std::printf("| %-36s | %4zu | %6.1f%% | %6.3f | %8.4f | %5d | %6.1f |\n", name, result.instances.size(),
              100 * result.coverage, gap, smallest, short_pairs, result.seconds);
  std::fflush(stdout);
}

void gap_cases(const Mesh& sphere, const std::vector<Mesh>& tiles, double gap) {
  std::printf("\nWith a gap: the smallest exact distance between two placed objects, and the pairs closer than "
              "the gap less 1%% of their size\n\n");
  std::printf("| %-36s | n    | cover   | gap    | smallest | short | s      |\n|---|---|---|---|---|---|---|\n", "case");
  Progress progress;
  if (std::string("convex tiles on a sphere, gap").find(only) != std::string::npos) {
    SurfacePackingOptions options;
    options.gap = gap;
    gap_case("convex tiles on a sphere, gap", pack_on_surface(sphere, tiles, options, progress), tiles, gap);
  }
  if (std::string("icospheres, gap").find(only) != std::string::npos) {
    ContainerPackingOptions options;
    options.count = 100;
    options.gap = gap;
    const std::vector<Mesh> balls{test::icosphere(2)};
    gap_case("icospheres, gap", pack_in_container(test::unit_cube(), balls, options, progress), balls, gap);
  }
}

// How long a user waits for each progress report (and for Esc to take effect) when packing a few
// objects in spot.obj subdivided to 1.5 million faces, two iterations: the container's setup and
// distance grid dominate.
void large_container_case(const Mesh& spot) {
  const char* name = "10 icospheres in spot.obj of 1.5M faces";
  if (std::string(name).find(only) == std::string::npos) return;
  const Mesh container = test::subdivided(spot, 4);
  std::vector<double> reports;
  const auto start = std::chrono::steady_clock::now();
  Progress progress([&](double) {
    reports.push_back(seconds_since(start));
    return true;
  });
  ContainerPackingOptions options;
  options.count = 10;
  options.iterations = 2;
  Mesh ball = test::icosphere(2);
  ball.V *= 0.03 * (container.V.colwise().maxCoeff() - container.V.colwise().minCoeff()).norm();
  const PackResult result = pack_in_container(container, {ball}, options, progress);
  double longest = 0, previous = 0;
  for (const double t : reports) longest = std::max(longest, t - previous), previous = t;
  longest = std::max(longest, seconds_since(start) - previous);
  std::printf("| %-40s | %9td | %6.1f | %7zu | %6.2f | %7.2f |\n", name, container.F.rows(), result.seconds,
              reports.size(), reports.empty() ? 0.0 : reports.front(), longest);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path meshes = argc > 1 ? argv[1] : "../shared/data/meshes";
  const bool shared = std::filesystem::exists(meshes / "spot.obj");
  if (argc > 2) only = argv[2];
  std::mt19937 random(5);
  double load_before[3] = {0, 0, 0}, load_after[3] = {0, 0, 0};
  getloadavg(load_before, 3);

  std::printf("Tile mosaics (as many as fit, scale range 0.8–1.2, gap 0); overlaps: pairs meeting after a 1%% shrink\n\n");
  std::printf("| %-38s | tiles | cover   | seconds | over |\n|---|---|---|---|---|\n", "case");
  const Mesh sphere = test::icosphere(4);
  const std::vector<Mesh> convex = convex_tiles(6, 0.12, random);
  surface_case("convex tiles on a sphere", sphere, convex);
  const Mesh spot = shared ? normalised(read_mesh((meshes / "spot.obj").string()), 2.0) : Mesh{};
  if (shared) surface_case("convex tiles on spot.obj", spot, convex_tiles(6, 0.08, random));
  surface_case("concave tiles (star, leaf) on a sphere", sphere, concave_tiles(0.15));
  if (shared) surface_case("concave tiles (star, leaf) on spot.obj", spot, concave_tiles(0.1));

  std::printf("\nContainer packing in the unit cube, against random sequential placement (RSP) of the same count "
              "at its largest scale, and of as many as fit at Tessa's scale; ratio: Tessa / the better RSP\n\n");
  std::printf("| %-36s | n    | density | s      | over | out  | RSP     | s      | RSP max: n, density | s      | ratio  |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|\n", "case");
  container_case("icospheres", {test::icosphere(2)}, 100);
  std::vector<Mesh> mixed{torus(1.0, 0.4), normalised(test::icosphere(2), 2.0)};
  mixed[1].V.col(0) *= 1.4;
  mixed[1].V.col(2) *= 0.7;
  if (shared) {
    mixed.push_back(spot);
    mixed.push_back(normalised(read_mesh((meshes / "bunny.off").string()), 1.6));
  }
  container_case(shared ? "mixed: torus, ellipsoid, spot, bunny" : "mixed: torus, ellipsoid", mixed, 60);
  std::printf("\nContainer packing in non-convex containers; out: objects that cross the container's surface or lie "
              "outside it, as they are\n\n");
  std::printf("| %-36s | n    | density | s      | over | out  |\n|---|---|---|---|---|---|\n", "case");
  non_convex_case("icospheres in a torus", torus(1.0, 0.5), {test::icosphere(2)}, 40);
  if (shared) non_convex_case("icospheres in spot.obj", spot, {test::icosphere(2)}, 60);
  non_convex_case("tetrahedra in two spheres", two_spheres(), {test::mesh_of({{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}},
                                                                    {{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}})}, 20);
  gap_cases(sphere, convex, 0.01);
  if (shared) {
    std::printf("\nProgress on a large container: reports received, seconds until the first, longest wait between two\n\n");
    std::printf("| %-40s | faces     | s      | reports | first  | longest |\n|---|---|---|---|---|---|\n", "case");
    large_container_case(spot);
  }
  getloadavg(load_after, 3);
  std::printf("\nload average (1, 5, 15 min) before: %.1f %.1f %.1f, after: %.1f %.1f %.1f\n", load_before[0],
              load_before[1], load_before[2], load_after[0], load_after[1], load_after[2]);
  return 0;
}
