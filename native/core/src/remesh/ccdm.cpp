#include "tessa/ccdm.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "tessa/triangle_connectivity.h"
#include "vertex_moves.h"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d point(const Eigen::MatrixXd& V, int v) { return V.row(v).transpose(); }

double angle_at(const Eigen::Vector3d& apex, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a - apex, w = b - apex;
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

Eigen::Vector3d normal(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (b - a).cross(c - a);
}

int delaunay_flips(const Eigen::MatrixXd& V, TriangleConnectivity& mesh, const std::function<bool(int, int)>& locked,
                   double cos_max_dihedral) {
  int total = 0;
  for (int pass = 0; pass < 20; ++pass) {
    int flips = 0;
    for (int h = 0; h < 3 * mesh.faces(); ++h) {
      const int g = mesh.opposite(h);
      if (g < h) continue;  // each interior edge once
      const int a = mesh.vertex(h), b = mesh.target(h);
      if (locked(a, b)) continue;
      const int c = mesh.vertex(TriangleConnectivity::prev(h)), d = mesh.vertex(TriangleConnectivity::prev(g));
      const double opposite_angles = angle_at(point(V, c), point(V, a), point(V, b)) +
                                     angle_at(point(V, d), point(V, a), point(V, b));
      if (opposite_angles <= kPi * (1 + 1e-9)) continue;
      if (!mesh.can_flip(h) || !flip_keeps_surface(V, mesh, h, cos_max_dihedral)) continue;
      mesh.flip(h);
      ++flips;
    }
    total += flips;
    if (flips == 0) break;
  }
  return total;
}

}  // namespace

bool flip_keeps_surface(const Eigen::MatrixXd& V, const TriangleConnectivity& mesh, int h, double cos_max_dihedral) {
  const int g = mesh.opposite(h);
  const Eigen::Vector3d a = point(V, mesh.vertex(h)), b = point(V, mesh.target(h));
  const Eigen::Vector3d c = point(V, mesh.vertex(TriangleConnectivity::prev(h)));
  const Eigen::Vector3d d = point(V, mesh.vertex(TriangleConnectivity::prev(g)));
  const Eigen::Vector3d old_normal = normal(a, b, c).normalized() + normal(b, a, d).normalized();
  const Eigen::Vector3d n1 = normal(c, a, d), n2 = normal(d, b, c);
  if (n1.norm() == 0 || n2.norm() == 0) return false;
  return n1.dot(old_normal) > 0 && n2.dot(old_normal) > 0 && n1.normalized().dot(n2.normalized()) >= cos_max_dihedral;
}

int recover_edges(const Eigen::MatrixXd& V, Eigen::MatrixXi& F, const std::vector<std::pair<int, int>>& edges) {
  TriangleConnectivity mesh(F);
  auto key = [](int a, int b) {
    if (a > b) std::swap(a, b);
    return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
  };
  std::unordered_set<uint64_t> wanted;
  for (const auto& [a, b] : edges)
    if (!mesh.has_edge(a, b)) wanted.insert(key(a, b));
  for (int pass = 0; pass < 3 && !wanted.empty(); ++pass)
    for (int h = 0; h < 3 * mesh.faces(); ++h) {
      const int g = mesh.opposite(h);
      if (g < 0) continue;
      const int c = mesh.vertex(TriangleConnectivity::prev(h)), d = mesh.vertex(TriangleConnectivity::prev(g));
      if (!wanted.count(key(c, d)) || !mesh.can_flip(h) || !flip_keeps_surface(V, mesh, h, -1.0)) continue;
      mesh.flip(h);
      wanted.erase(key(c, d));
    }
  F = mesh.F();
  return int(wanted.size());
}

void centroidal_delaunay_smoothing(Eigen::MatrixXd& V, Eigen::MatrixXi& F, const std::vector<char>& fixed,
                                   const std::function<bool(int a, int b)>& locked,
                                   const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project,
                                   const Eigen::VectorXd& density, const CcdmOptions& options, Progress& progress) {
  const double cos_max_dihedral = std::cos(options.max_flip_dihedral_deg * kPi / 180.0);
  const Eigen::Index n = V.rows();
  TriangleConnectivity mesh(F);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    delaunay_flips(V, mesh, locked, cos_max_dihedral);
    F = mesh.F();
    // Centroid of each one-ring: Σ ρ_t A_t c_t / Σ ρ_t A_t over the faces around the vertex. Only
    // its tangential part is used: the normal part would flatten tips and ridges.
    Eigen::MatrixXd moment = Eigen::MatrixXd::Zero(n, 3), normals = Eigen::MatrixXd::Zero(n, 3);
    Eigen::VectorXd mass = Eigen::VectorXd::Zero(n);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d a = point(V, F(f, 0)), b = point(V, F(f, 1)), c = point(V, F(f, 2));
      const Eigen::Vector3d area_normal = 0.5 * normal(a, b, c);
      double weight = area_normal.norm();
      if (density.size()) weight *= (density[F(f, 0)] + density[F(f, 1)] + density[F(f, 2)]) / 3.0;
      const Eigen::Vector3d centroid = (a + b + c) / 3.0;
      for (int k = 0; k < 3; ++k) {
        moment.row(F(f, k)) += weight * centroid.transpose();
        mass[F(f, k)] += weight;
        normals.row(F(f, k)) += area_normal.transpose();
      }
    }
    Eigen::MatrixXd moved = V;
    tbb::parallel_for(Eigen::Index(0), n, [&](Eigen::Index v) {
      if (fixed[v] || mass[v] <= 0 || normals.row(v).squaredNorm() == 0) return;
      const Eigen::Vector3d p = point(V, int(v)), nv = normals.row(v).normalized().transpose();
      Eigen::Vector3d step = moment.row(v).transpose() / mass[v] - p;
      step -= step.dot(nv) * nv;
      moved.row(v) = project(int(v), p + step).transpose();
    });
    // A move that would tilt a face by more than 30° (or turn it over) is undone.
    std::vector<char> undo(size_t(n), 0);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d before = normal(point(V, F(f, 0)), point(V, F(f, 1)), point(V, F(f, 2)));
      const Eigen::Vector3d after = normal(point(moved, F(f, 0)), point(moved, F(f, 1)), point(moved, F(f, 2)));
      if (!within_tilt_limit(before, after))
        for (int k = 0; k < 3; ++k) undo[F(f, k)] = 1;
    }
    for (Eigen::Index v = 0; v < n; ++v)
      if (!undo[v]) V.row(v) = moved.row(v);
    progress.report(double(iteration + 1) / options.iterations);
  }
  delaunay_flips(V, mesh, locked, cos_max_dihedral);
  F = mesh.F();
}

}  // namespace tessa
