#include "tessa/attribute_transfer.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "tessa/errors.h"
#include "tessa/closest_point.h"
#include "tessa/surface_projection.h"

namespace tessa {
namespace {

// Per facet, its neighbour across each edge (corner k to k + 1) when both shared corners carry the same
// values, so that no seam separates the two; else -1.
std::vector<std::array<int, 3>> seamless_neighbors(const Eigen::MatrixXi& F, const Eigen::MatrixXd& corner_values) {
  auto same = [&](int c0, int c1) {
    return (corner_values.row(c0) - corner_values.row(c1)).cwiseAbs().maxCoeff() <= 1e-9;
  };
  std::unordered_map<uint64_t, int> half_edge;
  half_edge.reserve(size_t(F.rows()) * 3);
  auto key = [](int a, int b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) half_edge[key(F(f, k), F(f, (k + 1) % 3))] = int(3 * f + k);
  std::vector<std::array<int, 3>> neighbors(size_t(F.rows()), {-1, -1, -1});
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto it = half_edge.find(key(F(f, (k + 1) % 3), F(f, k)));
      if (it == half_edge.end()) continue;
      const int g = it->second / 3, kg = it->second % 3;  // g's corner kg is our k+1, kg+1 is our k
      if (same(int(3 * f + k), 3 * g + (kg + 1) % 3) && same(int(3 * f + (k + 1) % 3), 3 * g + kg))
        neighbors[size_t(f)][size_t(k)] = g;
    }
  return neighbors;
}

// The part of a chart around one new face: the source facets reachable from `home` across seamless
// edges without leaving the ball (center, radius), marked with mark[g] == stamp. A chart can meet
// itself across a seam (a UV sphere's meridian, the fans around its poles), so the chart as a whole
// does not tell whether two facets are on the same side of a seam; its part around the face does.
struct LocalChart {
  std::vector<int> mark, stack, facets;

  void grow(int home, const Eigen::Vector3d& center, double radius, int stamp,
            const std::vector<std::array<int, 3>>& neighbors, const Eigen::MatrixXd& facet_center,
            const Eigen::VectorXd& facet_radius) {
    if (mark.empty()) mark.assign(neighbors.size(), -1);
    stack.assign(1, home);
    facets.assign(1, home);
    mark[size_t(home)] = stamp;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (const int g : neighbors[size_t(f)]) {
        if (g < 0 || mark[size_t(g)] == stamp) continue;
        if ((facet_center.row(g).transpose() - center).norm() - facet_radius[g] > radius) continue;
        mark[size_t(g)] = stamp;
        stack.push_back(g);
        facets.push_back(g);
      }
    }
  }
  bool contains(int facet, int stamp) const { return mark[size_t(facet)] == stamp; }
};

// Barycentric coordinates of p's projection on the plane of triangle (a, b, c), not clamped.
Eigen::Vector3d plane_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, d = p - a;
  const double g11 = e1.dot(e1), g12 = e1.dot(e2), g22 = e2.dot(e2);
  const double det = g11 * g22 - g12 * g12;
  if (det <= 0) return {1, 0, 0};
  const double u = (g22 * e1.dot(d) - g12 * e2.dot(d)) / det, v = (g11 * e2.dot(d) - g12 * e1.dot(d)) / det;
  return {1 - u - v, u, v};
}

}  // namespace

TransferredAttributes transfer_attributes(const Mesh& source, const Eigen::MatrixXd& vertex_values,
                                          const Eigen::MatrixXd& corner_values, const Mesh& target, Progress& progress) {
  validate_mesh(source);
  validate_mesh(target);
  if (vertex_values.size() && vertex_values.rows() != source.V.rows())
    throw InputError("vertex values must have one row per source vertex");
  if (corner_values.size() && corner_values.rows() != 3 * source.F.rows())
    throw InputError("corner values must have one row per source face corner (3 per face)");
  if (!vertex_values.allFinite() || !corner_values.allFinite()) throw InputError("attribute values must be finite");
  const ClosestPoint surface(source.V, source.F);
  auto corner = [&](const Mesh& m, int f, int k) { return Eigen::Vector3d(m.V.row(m.F(f, k)).transpose()); };

  TransferredAttributes out;
  if (vertex_values.size()) {
    out.vertex_values.resize(target.V.rows(), vertex_values.cols());
    tbb::parallel_for(Eigen::Index(0), target.V.rows(), [&](Eigen::Index v) {
      const ClosestPoint::Hit hit = surface(target.V.row(v).transpose());
      out.vertex_values.row(v).setZero();
      for (int k = 0; k < 3; ++k) out.vertex_values.row(v) += hit.barycentric[k] * vertex_values.row(source.F(hit.facet, k));
    });
  }
  progress.report(0.5);
  if (corner_values.size()) {
    const std::vector<std::array<int, 3>> neighbors = seamless_neighbors(source.F, corner_values);
    Eigen::MatrixXd facet_center(source.F.rows(), 3);
    Eigen::VectorXd facet_radius(source.F.rows());
    for (Eigen::Index g = 0; g < source.F.rows(); ++g) {
      facet_center.row(g) = (source.V.row(source.F(g, 0)) + source.V.row(source.F(g, 1)) + source.V.row(source.F(g, 2))) / 3;
      facet_radius[g] = 0;
      for (int k = 0; k < 3; ++k)
        facet_radius[g] = std::max(facet_radius[g], (source.V.row(source.F(g, k)) - facet_center.row(g)).norm());
    }
    tbb::enumerable_thread_specific<LocalChart> local_charts;
    out.corner_values.resize(3 * target.F.rows(), corner_values.cols());
    tbb::parallel_for(Eigen::Index(0), target.F.rows(), [&](Eigen::Index f) {
      const Eigen::Vector3d centroid = (corner(target, int(f), 0) + corner(target, int(f), 1) + corner(target, int(f), 2)) / 3;
      const ClosestPoint::Hit home = surface(centroid);
      double reach = 0;
      for (int k = 0; k < 3; ++k) reach = std::max(reach, (corner(target, int(f), k) - centroid).norm());
      // Twice the face's own radius: room for the surface to curve between its corners.
      LocalChart& chart = local_charts.local();
      chart.grow(home.facet, centroid, 2 * reach, int(f), neighbors, facet_center, facet_radius);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = corner(target, int(f), k);
        ClosestPoint::Hit hit = surface(p);
        Eigen::Vector3d w = hit.barycentric;
        if (!chart.contains(hit.facet, int(f))) {
          // Extend the chart from its facet nearest to the corner: the values go on across the chart's
          // border there, as far as the corner lies beyond it, and no farther.
          double nearest = HUGE_VAL;
          for (const int g : chart.facets) {
            Eigen::Vector3d clamped;
            const double d = (closest_point_on_triangle(p, corner(source, g, 0), corner(source, g, 1), corner(source, g, 2), clamped) - p).squaredNorm();
            if (d < nearest) nearest = d, hit.facet = g;
          }
          w = plane_barycentric(p, corner(source, hit.facet, 0), corner(source, hit.facet, 1), corner(source, hit.facet, 2));
        }
        out.corner_values.row(3 * f + k).setZero();
        for (int j = 0; j < 3; ++j) out.corner_values.row(3 * f + k) += w[j] * corner_values.row(3 * hit.facet + j);
      }
    });
  }
  progress.report(1.0);
  return out;
}

}  // namespace tessa
