#include "tessa/quality_smoothing.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "vertex_moves.h"
#include "tessa/quality.h"
#include "tessa/topology.h"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The compass search: first step (times the mean edge length around the vertex), steps.
constexpr double kFirstStep = 0.1;
constexpr int kSearchSteps = 3;

// Vertices of F in colour classes: no two vertices of a class share an edge. Greedy, in index order.
std::vector<std::vector<int>> independent_sets(const std::vector<std::vector<int>>& around, const Eigen::MatrixXi& F) {
  const size_t n = around.size();
  std::vector<int> colour(n, -1);
  std::vector<std::vector<int>> sets;
  std::vector<char> taken;
  for (size_t v = 0; v < n; ++v) {
    if (around[v].empty()) continue;
    taken.assign(sets.size() + 1, 0);
    for (const int f : around[v])
      for (int k = 0; k < 3; ++k)
        if (colour[size_t(F(f, k))] >= 0) taken[size_t(colour[size_t(F(f, k))])] = 1;
    size_t c = 0;
    while (taken[c]) ++c;
    if (c == sets.size()) sets.emplace_back();
    sets[c].push_back(int(v));
    colour[v] = int(c);
  }
  return sets;
}

}  // namespace

void quality_smoothing(Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<char>& fixed,
                       const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project,
                       const QualitySmoothingOptions& options, Progress& progress) {
  const std::vector<std::vector<int>> around = vertex_faces(F, V.rows());
  const std::vector<std::vector<int>> sets = independent_sets(around, F);
  const double min_angle = options.min_angle_deg * kPi / 180.0;
  const double cos_max_bend = std::cos(options.max_bend_deg * kPi / 180.0);

  auto move = [&](int v) {
    const std::vector<int>& ring = around[size_t(v)];
    const Eigen::Vector3d start = V.row(v).transpose();
    auto corner = [&](int f, int k, const Eigen::Vector3d& x) -> Eigen::Vector3d {
      return F(f, k) == v ? x : Eigen::Vector3d(V.row(F(f, k)).transpose());
    };
    std::vector<Eigen::Vector3d> normals(ring.size());
    Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();
    double edge_sum = 0;
    for (size_t i = 0; i < ring.size(); ++i) {
      const int f = ring[i];
      normals[i] = (corner(f, 1, start) - corner(f, 0, start)).cross(corner(f, 2, start) - corner(f, 0, start));
      normal_sum += normals[i];
      for (int k = 0; k < 3; ++k) edge_sum += (corner(f, k, start) - start).norm();
    }
    if (!(normal_sum.norm() > 0) || !(edge_sum > 0)) return false;
    const Eigen::Vector3d n = normal_sum.normalized();
    for (const Eigen::Vector3d& face_normal : normals)
      if (!(face_normal.dot(n) > cos_max_bend * face_normal.norm())) return false;
    // The summed and the smallest Q of the ring with v at x; a sum of -1 when a face would tilt too far.
    auto ring_quality = [&](const Eigen::Vector3d& x, double& least) {
      double sum = 0;
      least = 1;
      for (size_t i = 0; i < ring.size(); ++i) {
        const int f = ring[i];
        const Eigen::Vector3d a = corner(f, 0, x), b = corner(f, 1, x), c = corner(f, 2, x);
        const Eigen::Vector3d moved_normal = (b - a).cross(c - a);
        if (!within_tilt_limit(normals[i], moved_normal)) return -1.0;
        const double q = triangle_quality(a, b, c);
        sum += q;
        least = std::min(least, q);
      }
      return sum;
    };
    auto ring_smallest_angle = [&](const Eigen::Vector3d& x) {
      double least = kPi;
      for (const int f : ring) least = std::min(least, smallest_angle(corner(f, 0, x), corner(f, 1, x), corner(f, 2, x)));
      return least;
    };
    double least_quality;
    double best = ring_quality(start, least_quality);
    const double quality_bound = std::min(least_quality, options.min_quality);
    const double angle_bound = std::min(ring_smallest_angle(start), min_angle);
    Eigen::Vector3d best_place = start;
    auto consider = [&](const Eigen::Vector3d& x) {
      Eigen::Vector3d step = x - start;
      step -= step.dot(n) * n;
      const Eigen::Vector3d place = project(v, start + step);
      double least;
      const double quality = ring_quality(place, least);
      if (quality > best && least >= quality_bound && ring_smallest_angle(place) >= angle_bound)
        best = quality, best_place = place;
    };
    // Each edge at v is counted by both of its faces.
    tangent_compass_search(n, kFirstStep * edge_sum / (2.0 * double(ring.size())), kSearchSteps, best_place, consider);
    if (best_place == start) return false;
    project(v, best_place);  // leaves the vertex's facet hint where it ends up
    V.row(v) = best_place.transpose();
    return true;
  };

  // A vertex whose search found no better place, and none of whose neighbours has moved since, would
  // find none again, so each pass searches only around the moves of the one before (on the bunny,
  // 76% of the vertices moved in the first pass and 10% in the fifth). That holds but for rounding:
  // a search also moves the vertex's projection hint, so the meshes differ from searching every
  // vertex in the last digits (bunny Q mean 0.947116 with three such passes, 0.947120 searching all).
  std::vector<char> active(size_t(V.rows()), 1), moved(size_t(V.rows()), 0);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    for (const std::vector<int>& set : sets) {
      progress.check();
      tbb::parallel_for(size_t(0), set.size(), [&](size_t i) {
        const int v = set[i];
        if (!fixed[size_t(v)] && active[size_t(v)]) moved[size_t(v)] = move(v);
      });
    }
    tbb::parallel_for(Eigen::Index(0), V.rows(), [&](Eigen::Index v) {
      char near_a_move = moved[size_t(v)];
      for (const int f : around[size_t(v)])
        for (int k = 0; k < 3; ++k) near_a_move |= moved[size_t(F(f, k))];
      active[size_t(v)] = near_a_move;
    });
    std::fill(moved.begin(), moved.end(), 0);
    progress.report(double(iteration + 1) / options.iterations);
  }
}

}  // namespace tessa
