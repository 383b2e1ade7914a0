#include "tessa/surface_fitting.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "tessa/closest_point.h"
#include "tessa/polygon_edges.h"
#include "tessa/quality.h"
#include "tessa/surface_projection.h"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;
// A vertex moves at most this fraction of the mean length of its edges in one iteration.
constexpr double kLargestMove = 0.25;
// A vertex whose farthest sample is at least this fraction of the farthest of all moves along the
// surface too, not only along its normal. A groove narrower than an edge (the camel head's eyelids)
// or a slit's end (its nostrils) is nearest when a vertex slides into it; elsewhere the sideways
// part of the moves only skews triangles: with every vertex free, Q mean fell from 0.923 to 0.917 on
// the camel head, with those above 0.7 it is 0.923, and the Hausdorff distance went from 0.339% to
// 0.308% (seeds 1–8) either way.
constexpr double kFarthestMovingFreely = 0.7;
// A move may turn no triangle around the vertex by more than this (a fold in the making).
const double kCosLargestTurn = std::cos(60.0 * kPi / 180.0);
constexpr size_t kSampleBlock = 4096;
// A vertex moves by this fraction of the weighted mean residual around it: the residuals that move
// it move its neighbours too, and the largest of them, which the weights favour, would be overshot.
constexpr double kDamping = 0.4;

struct Sample {
  Eigen::Vector3d point;
  double weight;  // the area it stands for
  bool query;     // the first of its facet
};

// Per facet of (SV, SF), the centroids of its n² congruent sub-triangles, n as small as keeps each
// within `area`.
std::vector<Sample> surface_samples(const Eigen::MatrixXd& SV, const Eigen::MatrixXi& SF, double area) {
  std::vector<int> subdivisions(size_t(SF.rows()), 0);
  std::vector<double> facet_area(size_t(SF.rows()));
  size_t count = 0;
  for (Eigen::Index f = 0; f < SF.rows(); ++f) {
    const Eigen::Vector3d a = SV.row(SF(f, 0)), b = SV.row(SF(f, 1)), c = SV.row(SF(f, 2));
    facet_area[size_t(f)] = 0.5 * (b - a).cross(c - a).norm();
    if (!(facet_area[size_t(f)] > 0)) continue;
    const int n = int(std::clamp(std::ceil(std::sqrt(facet_area[size_t(f)] / area)), 1.0, 1024.0));
    subdivisions[size_t(f)] = n;
    count += size_t(n) * size_t(n);
  }
  std::vector<Sample> samples;
  samples.reserve(count);
  for (Eigen::Index f = 0; f < SF.rows(); ++f) {
    const int n = subdivisions[size_t(f)];
    if (n == 0) continue;
    const Eigen::Vector3d a = SV.row(SF(f, 0)), b = SV.row(SF(f, 1)), c = SV.row(SF(f, 2));
    const double weight = facet_area[size_t(f)] / double(n * n);
    bool query = true;
    auto add = [&](double u, double v) {
      samples.push_back({a + u / n * (b - a) + v / n * (c - a), weight, query});
      query = false;
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        add(i + 1.0 / 3, j + 1.0 / 3);
        if (i + j + 1 < n) add(i + 2.0 / 3, j + 2.0 / 3);
      }
  }
  return samples;
}

// The worse of a triangle's smallest angle and Q, each over its target.
double shape(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const SurfaceFitOptions& options) {
  const double angle = smallest_angle(a, b, c) * 180.0 / kPi / options.min_angle_deg;
  return options.min_quality > 0 ? std::min(angle, triangle_quality(a, b, c) / options.min_quality) : angle;
}

}  // namespace

void fit_to_surface(Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd& SV, const Eigen::MatrixXi& SF,
                    const std::function<bool(int a, int b)>& locked,
                    const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project,
                    const SurfaceFitOptions& options, Progress& progress) {
  const Eigen::Index n = V.rows(), m = F.rows();
  if (m == 0 || options.iterations <= 0) return;
  double mesh_area = 0;
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    mesh_area += 0.5 * (b - a).cross(c - a).norm();
  }
  if (!(mesh_area > 0)) return;
  // Its walks follow V as it moves; its tree, for the first queries, holds the mesh as it was.
  const SurfaceProjection mesh(V, F);
  // The neighbours of each vertex along the boundaries (edges with one face) and creases: a vertex on
  // such a curve moves across it; one at a corner (more or fewer than two neighbours) along its
  // normal, as an interior vertex does.
  const PolygonEdges edges = triangle_edges(F, n);
  const EdgeCorners corners = edge_corners(edges);
  std::vector<std::vector<int>> along(static_cast<size_t>(n));
  for (Eigen::Index e = 0; e < edges.E.rows(); ++e) {
    const int a = edges.E(e, 0), b = edges.E(e, 1);
    if (corners.count(e) == 1 || locked(a, b)) along[size_t(a)].push_back(b), along[size_t(b)].push_back(a);
  }

  const std::vector<Sample> samples = surface_samples(SV, SF, mesh_area / double(m) / options.samples_per_face);

  auto face_normal = [&](int f) -> Eigen::Vector3d {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    return (b - a).cross(c - a);
  };
  // The nearest point of the mesh to each sample: at first by a tree query for the first sample of
  // each facet and by a walk over the mesh from there for the others (walks from a neighbouring
  // facet's samples stop on the wrong side of a crease), then by a walk from the sample's own last.
  std::vector<ClosestPoint::Hit> hits(samples.size());
  std::vector<double> sample_weight(samples.size());
  std::vector<Eigen::Vector3d> before;  // per face around a vertex, its unit normal before a move
  std::vector<double> after;            // ... and its shape after
  const int half_power = std::max(0, options.exponent / 2 - 1);  // |r|^(p-2) = (|r|²)^(p/2-1)
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    tbb::parallel_for(size_t(0), samples.size(), kSampleBlock, [&](size_t begin) {
      progress.check();
      size_t s = begin;
      while (iteration == 0 && !samples[s].query) --s;  // from its facet's first
      const size_t end = std::min(samples.size(), begin + kSampleBlock);
      int previous = -1;
      for (; s < end; ++s) {
        const int hint = iteration > 0 ? hits[s].facet : samples[s].query ? -1 : previous;
        const ClosestPoint::Hit hit = mesh(samples[s].point, hint);
        previous = hit.facet;
        if (s < begin) continue;
        hits[s] = hit;
        double w = samples[s].weight;
        for (int k = 0; k < half_power; ++k) w *= hit.squared_distance;
        sample_weight[s] = w;
      }
    }, tbb::simple_partitioner());
    // Summed in sample order, so that the moves do not depend on the threads.
    Eigen::MatrixXd residual = Eigen::MatrixXd::Zero(n, 3);
    Eigen::VectorXd weight = Eigen::VectorXd::Zero(n), farthest = Eigen::VectorXd::Zero(n);  // squared
    for (size_t s = 0; s < samples.size(); ++s) {
      const Eigen::RowVector3d r = (samples[s].point - hits[s].point).transpose();
      for (int k = 0; k < 3; ++k) {
        if (!(hits[s].barycentric[k] > 0)) continue;
        const int v = F(hits[s].facet, k);
        const double w = sample_weight[s] * hits[s].barycentric[k];
        residual.row(v) += w * r;
        weight[v] += w;
        farthest[v] = std::max(farthest[v], hits[s].squared_distance);
      }
    }
    const double freely = kFarthestMovingFreely * kFarthestMovingFreely * farthest.maxCoeff();
    std::vector<double> shape_of_face(static_cast<size_t>(m));
    tbb::parallel_for(Eigen::Index(0), m, [&](Eigen::Index f) {
      shape_of_face[size_t(f)] = shape(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)), options);
    });
    // One vertex after the other, each move checked against the positions its neighbours have now.
    for (Eigen::Index v = 0; v < n; ++v) {
      const std::vector<int>& curve = along[size_t(v)];
      if (!(weight[v] > 0)) continue;
      const auto [ring, ring_end] = mesh.facets_around(int(v));
      const int ring_size = int(ring_end - ring);
      const Eigen::Vector3d free_move = kDamping * residual.row(v).transpose() / weight[v];
      Eigen::Vector3d constrained_move = free_move;
      if (curve.size() == 2) {
        // Across the curve, not along it, where its vertices are spaced as the remesher left them.
        const Eigen::Vector3d tangent = V.row(curve[1]) - V.row(curve[0]);
        if (!(tangent.norm() > 0)) continue;
        constrained_move -= free_move.dot(tangent.normalized()) * tangent.normalized();
      } else {
        Eigen::Vector3d normal = Eigen::Vector3d::Zero();
        for (int i = 0; i < ring_size; ++i) normal += face_normal(ring[i]);
        if (!(normal.norm() > 0)) continue;
        normal.normalize();
        constrained_move = normal.dot(free_move) * normal;
      }
      double edge_sum = 0, worst_before = HUGE_VAL;
      before.clear();
      for (int i = 0; i < ring_size; ++i) {
        const int f = ring[i];
        for (int k = 0; k < 3; ++k) edge_sum += F(f, k) == v ? (V.row(F(f, (k + 1) % 3)) - V.row(v)).norm() : 0.0;
        before.push_back(face_normal(f).normalized());
        worst_before = std::min(worst_before, shape_of_face[size_t(f)]);
      }
      const double largest = kLargestMove * edge_sum / ring_size;
      const Eigen::RowVector3d old = V.row(v);
      auto try_move = [&](Eigen::Vector3d move) {
        if (move.norm() > largest) move *= largest / move.norm();
        V.row(v) = old + move.transpose();
        const Eigen::Vector3d moved = V.row(v).transpose();
        // No farther from the surface than the farthest sample around it is from the mesh: past
        // that, the move trades a distance for a larger one (the lift's long triangles on a rim drew
        // one out of the surface).
        bool keep = (moved - project(int(v), moved)).norm() <= std::sqrt(farthest[v]);
        after.clear();
        for (int i = 0; i < ring_size && keep; ++i) {
          const int f = ring[i];
          const Eigen::Vector3d normal = face_normal(f);
          after.push_back(shape(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)), options));
          keep = normal.norm() > 0 && normal.normalized().dot(before[size_t(i)]) > kCosLargestTurn &&
                 after.back() >= std::min(worst_before, 1.0);
        }
        return keep;
      };
      const bool moves_freely = curve.empty() && farthest[v] >= freely;
      if (!(moves_freely && try_move(free_move)) && !try_move(constrained_move)) {
        V.row(v) = old;
        continue;
      }
      for (int i = 0; i < ring_size; ++i) shape_of_face[size_t(ring[i])] = after[size_t(i)];
    }
  }
}

}  // namespace tessa
