#include "tessa/quad_dominant.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tessa/polygon_edges.h"

namespace tessa {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

struct Candidate {
  double score;
  int f, g;                   // the two triangles, f < g
  std::array<int, 4> corners; // the quad, counter-clockwise
  double deviation;           // degrees
};

double angle_between(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// How far (0 to 45°) the direction `side` at the edge a-b turns from the nearest direction of the
// cross field there, times the field's confidence; 0 where there is no field.
double misalignment(const Eigen::MatrixXd& directions, const Eigen::Vector3d& normal, int a, int b, const Eigen::Vector3d& side) {
  if (directions.rows() == 0) return 0;
  const Eigen::Vector3d da = directions.row(a).transpose(), db0 = directions.row(b).transpose();
  const double confidence = 0.5 * (da.norm() + db0.norm());
  if (!(confidence > 0)) return 0;
  // Of the four directions b's cross stands for, the one nearest to a's, so that the two add up.
  const Eigen::Vector3d db1 = normal.cross(db0);
  Eigen::Vector3d db = std::abs(da.dot(db0)) >= std::abs(da.dot(db1)) ? db0 : db1;
  if (da.dot(db) < 0) db = -db;
  Eigen::Vector3d d = da + db;
  d -= d.dot(normal) * normal;
  if (!(d.norm() > 0)) return 0;
  d.normalize();
  const Eigen::Vector3d e = (side - side.dot(normal) * normal).normalized();
  const double cosine = std::max(std::abs(e.dot(d)), std::abs(e.dot(normal.cross(d))));
  return std::min(1.0, confidence) * std::acos(std::min(1.0, cosine)) / kDegree;
}

}  // namespace

QuadDominantFaces pair_triangles(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd& directions,
                                 const QuadDominantOptions& options) {
  const Eigen::Index m = F.rows();
  auto vertex = [&](int v) { return Eigen::Vector3d(V.row(v).transpose()); };
  std::vector<Eigen::Vector3d> normal(static_cast<size_t>(m));
  std::vector<double> area(static_cast<size_t>(m));
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d n = (vertex(F(f, 1)) - vertex(F(f, 0))).cross(vertex(F(f, 2)) - vertex(F(f, 0)));
    area[size_t(f)] = 0.5 * n.norm();
    normal[size_t(f)] = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  }

  // Half-edges sorted by their undirected edge: an interior edge is two consecutive entries.
  struct HalfEdge {
    uint64_t key;
    int face, corner;
    bool operator<(const HalfEdge& o) const { return key != o.key ? key < o.key : face < o.face; }
  };
  std::vector<HalfEdge> halves;
  halves.reserve(size_t(m) * 3);
  for (Eigen::Index f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = std::min(F(f, k), F(f, (k + 1) % 3)), b = std::max(F(f, k), F(f, (k + 1) % 3));
      halves.push_back({(uint64_t(uint32_t(a)) << 32) | uint32_t(b), int(f), k});
    }
  std::sort(halves.begin(), halves.end());

  const double cos_bend = std::cos(options.max_bend * kDegree);
  std::vector<Candidate> candidates;
  for (size_t i = 0; i + 1 < halves.size(); ++i) {
    if (halves[i].key != halves[i + 1].key || (i + 2 < halves.size() && halves[i + 2].key == halves[i].key)) continue;
    const int f = halves[i].face, g = halves[i + 1].face, k = halves[i].corner, kg = halves[i + 1].corner;
    const int a = F(f, k), b = F(f, (k + 1) % 3), c = F(f, (k + 2) % 3);
    if (F(g, kg) != b || F(g, (kg + 1) % 3) != a) continue;  // not oriented alike
    const int d = F(g, (kg + 2) % 3);
    if (c == d || normal[size_t(f)].dot(normal[size_t(g)]) < cos_bend) continue;
    // Convex: the quad splits along the other diagonal into triangles facing the same way.
    const Eigen::Vector3d n = (normal[size_t(f)] + normal[size_t(g)]).normalized();
    const Eigen::Vector3d pa = vertex(a), pb = vertex(b), pc = vertex(c), pd = vertex(d);
    if ((pd - pa).cross(pc - pa).dot(n) <= 0 || (pb - pd).cross(pc - pd).dot(n) <= 0) continue;
    const std::array<int, 4> quad{a, d, b, c};
    double deviation = 0, turn = 0;
    for (int q = 0; q < 4; ++q) {
      const int previous = quad[(q + 3) % 4], here = quad[q], next = quad[(q + 1) % 4];
      const double angle = angle_between(vertex(previous) - vertex(here), vertex(next) - vertex(here)) / kDegree;
      deviation = std::max(deviation, std::abs(angle - 90));
      turn += misalignment(directions, n, here, next, vertex(next) - vertex(here)) / 4;
    }
    if (deviation > options.max_angle_deviation) continue;
    const double score = deviation / std::max(options.max_angle_deviation, 1e-9) + options.alignment_weight * turn / 45;
    candidates.push_back({score, std::min(f, g), std::max(f, g), quad, deviation});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.score != y.score ? x.score < y.score : x.f != y.f ? x.f < y.f : x.g < y.g;
  });

  std::vector<int> partner(size_t(m), -1), quad_of(size_t(m), -1);
  QuadDominantFaces out;
  for (size_t q = 0; q < candidates.size(); ++q) {
    const Candidate& c = candidates[q];
    if (partner[size_t(c.f)] >= 0 || partner[size_t(c.g)] >= 0) continue;
    partner[size_t(c.f)] = c.g, partner[size_t(c.g)] = c.f;
    quad_of[size_t(c.f)] = int(q);
    out.max_angle_deviation = std::max(out.max_angle_deviation, c.deviation);
  }
  std::vector<int> corners, sizes;
  corners.reserve(size_t(m) * 3);
  double quad_area = 0, total_area = 0;
  for (Eigen::Index f = 0; f < m; ++f) {
    total_area += area[size_t(f)];
    if (partner[size_t(f)] < 0) {
      for (int k = 0; k < 3; ++k) corners.push_back(F(f, k));
      sizes.push_back(3);
      ++out.triangles;
    } else if (quad_of[size_t(f)] >= 0) {
      const Candidate& c = candidates[size_t(quad_of[size_t(f)])];
      corners.insert(corners.end(), c.corners.begin(), c.corners.end());
      sizes.push_back(4);
      ++out.quads;
      quad_area += area[size_t(c.f)] + area[size_t(c.g)];
    }
  }
  out.corner_vertices = Eigen::Map<const Eigen::VectorXi>(corners.data(), Eigen::Index(corners.size()));
  out.polygon_sizes = Eigen::Map<const Eigen::VectorXi>(sizes.data(), Eigen::Index(sizes.size()));
  out.quad_area_fraction = total_area > 0 ? quad_area / total_area : 0;
  return out;
}

void smooth_polygons(Eigen::MatrixXd& V, const QuadDominantFaces& polygons, const std::vector<char>& fixed,
                     const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project, int iterations,
                     double max_bend) {
  const double cos_max_bend = std::cos(max_bend * kDegree);
  std::vector<int> start(size_t(polygons.polygon_sizes.size()) + 1, 0);
  for (Eigen::Index p = 0; p < polygons.polygon_sizes.size(); ++p) start[size_t(p) + 1] = start[size_t(p)] + polygons.polygon_sizes[p];
  auto next = [&](size_t p, int c) { return c + 1 < start[p + 1] ? c + 1 : start[p]; };
  // Vertices on the border (an edge of one polygon) stay too: the mean of their polygons lies
  // inside, and would erode it.
  std::vector<char> stays = fixed;
  const PolygonEdges edges = polygon_edges(polygons.corner_vertices, polygons.polygon_sizes, V.rows());
  std::vector<int> uses(size_t(edges.E.rows()), 0);
  for (Eigen::Index c = 0; c < edges.corner_edge.size(); ++c) ++uses[size_t(edges.corner_edge[c])];
  for (Eigen::Index e = 0; e < edges.E.rows(); ++e)
    if (uses[size_t(e)] == 1) stays[size_t(edges.E(e, 0))] = stays[size_t(edges.E(e, 1))] = 1;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(V.rows(), 3), normal = Eigen::MatrixXd::Zero(V.rows(), 3);
    Eigen::VectorXd weight = Eigen::VectorXd::Zero(V.rows());
    std::vector<Eigen::Vector3d> polygon_normal(start.size() - 1);
    for (size_t p = 0; p + 1 < start.size(); ++p) {
      Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
      for (int c = start[p]; c < start[p + 1]; ++c) centroid += V.row(polygons.corner_vertices[c]);
      centroid /= double(start[p + 1] - start[p]);
      Eigen::Vector3d area_vector = Eigen::Vector3d::Zero();  // from the fan around the centroid
      for (int c = start[p]; c < start[p + 1]; ++c) {
        const Eigen::Vector3d u = (V.row(polygons.corner_vertices[c]) - centroid).transpose();
        const Eigen::Vector3d w = (V.row(polygons.corner_vertices[next(p, c)]) - centroid).transpose();
        area_vector += 0.5 * u.cross(w);
      }
      const double area = area_vector.norm();
      polygon_normal[p] = area > 0 ? Eigen::Vector3d(area_vector / area) : Eigen::Vector3d::Zero();
      for (int c = start[p]; c < start[p + 1]; ++c) {
        sum.row(polygons.corner_vertices[c]) += area * centroid;
        normal.row(polygons.corner_vertices[c]) += area_vector.transpose();
        weight[polygons.corner_vertices[c]] += area;
      }
    }
    // Per vertex, the smallest cosine between its normal and those of its polygons.
    Eigen::VectorXd flatness = Eigen::VectorXd::Ones(V.rows());
    for (size_t p = 0; p + 1 < start.size(); ++p)
      for (int c = start[p]; c < start[p + 1]; ++c) {
        const int v = polygons.corner_vertices[c];
        const Eigen::Vector3d n = normal.row(v).transpose();
        if (n.norm() > 0) flatness[v] = std::min(flatness[v], polygon_normal[p].dot(n.normalized()));
      }
    tbb::parallel_for(Eigen::Index(0), V.rows(), [&](Eigen::Index v) {
      if (stays[size_t(v)] || !(weight[v] > 0) || flatness[v] < cos_max_bend) return;
      Eigen::Vector3d move = (sum.row(v) / weight[v] - V.row(v)).transpose();
      const Eigen::Vector3d n = normal.row(v).transpose();
      if (n.norm() > 0) move -= move.dot(n) / n.squaredNorm() * n;
      V.row(v) = project(int(v), V.row(v).transpose() + move).transpose();
    });
  }
}

}  // namespace tessa
