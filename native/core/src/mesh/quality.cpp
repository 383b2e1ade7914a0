#include "tessa/quality.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "tessa/errors.h"
#include "tessa/hausdorff.h"
#include "tessa/parallel.h"
#include "tessa/topology.h"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The corners moved to the origin and divided by their largest coordinate difference, so that
// squares and cross products neither underflow on tiny triangles nor overflow on huge ones; angles
// and Q do not change under similarity.
std::array<Eigen::Vector3d, 3> normalized_corners(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d u = b - a, v = c - a;
  const double scale = std::max(u.cwiseAbs().maxCoeff(), v.cwiseAbs().maxCoeff());
  if (!(scale > 0)) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  return {Eigen::Vector3d::Zero(), u / scale, v / scale};
}

// Angles from atan2(|u×v|, u·v): accurate for needles and caps, where acos of a cosine is not.
Eigen::Vector2d angle_extremes(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const auto p = normalized_corners(a, b, c);
  double lo = kPi, hi = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
    if (u.squaredNorm() == 0 || v.squaredNorm() == 0) return {0.0, kPi};  // two corners coincide
    const double angle = std::atan2(u.cross(v).norm(), u.dot(v));
    lo = std::min(lo, angle);
    hi = std::max(hi, angle);
  }
  return {lo, hi};
}

Eigen::Vector3d corner(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index f, int k) {
  return V.row(F(f, k)).transpose();
}

}  // namespace

double triangle_quality(const Eigen::Vector3d& a_, const Eigen::Vector3d& b_, const Eigen::Vector3d& c_) {
  const auto [a, b, c] = normalized_corners(a_, b_, c_);
  const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
  const double area = 0.5 * (b - a).cross(c - a).norm();
  const double half_perimeter = 0.5 * (ab + bc + ca);
  const double longest = std::max({ab, bc, ca});
  if (half_perimeter * longest == 0) return 0.0;
  return std::min(1.0, 6.0 * area / (std::sqrt(3.0) * half_perimeter * longest));
}

double smallest_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return angle_extremes(a, b, c)[0];
}

Eigen::VectorXd face_quality(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::VectorXd Q(F.rows());
  tbb::parallel_for(Eigen::Index(0), F.rows(), [&](Eigen::Index f) {
    Q[f] = triangle_quality(corner(V, F, f, 0), corner(V, F, f, 1), corner(V, F, f, 2));
  });
  return Q;
}

Eigen::MatrixX2d face_angle_extremes(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixX2d A(F.rows(), 2);
  tbb::parallel_for(Eigen::Index(0), F.rows(), [&](Eigen::Index f) {
    A.row(f) = angle_extremes(corner(V, F, f, 0), corner(V, F, f, 1), corner(V, F, f, 2)).transpose();
  });
  return A;
}

std::vector<std::pair<std::string, ReportValue>> report_fields(const QualityReport& r) {
  auto optional = [](const auto& value) -> ReportValue {
    if (value) return *value;
    return nullptr;
  };
  return {{"vertices", r.vertices},
          {"faces", r.faces},
          {"min_angle_deg", r.min_angle_deg},
          {"mean_min_angle_deg", r.mean_min_angle_deg},
          {"pct_angles_below_30", r.pct_angles_below_30},
          {"max_angle_deg", r.max_angle_deg},
          {"q_mean", r.q_mean},
          {"q_min", r.q_min},
          {"hausdorff_pct_diag", optional(r.hausdorff_pct_diag)},
          {"nonmanifold_edges", r.nonmanifold_edges},
          {"boundary_loops", r.boundary_loops},
          {"components", r.components},
          {"genus", optional(r.genus)}};
}

QualityReport quality_report(const Mesh& mesh, const Mesh* reference, const QualityOptions& options,
                             Progress& progress) {
  validate_mesh(mesh);
  if (reference) {
    try {
      validate_mesh(*reference);
    } catch (const InputError& e) {
      throw InputError(std::string("reference mesh: ") + e.what());
    }
  }
  if (reference && !(options.hausdorff_tolerance > 0))
    throw InputError("hausdorff_tolerance must be positive, it is " + std::to_string(options.hausdorff_tolerance));
  return with_threads(options.threads, [&] {
    QualityReport r;
    r.vertices = mesh.V.rows();
    r.faces = mesh.F.rows();
    {
      auto phase = progress.phase(0.0, 0.1);
      const Eigen::VectorXd Q = face_quality(mesh.V, mesh.F);
      const Eigen::MatrixX2d angles = face_angle_extremes(mesh.V, mesh.F);
      const double to_degrees = 180.0 / kPi;
      r.q_mean = Q.mean();
      r.q_min = Q.minCoeff();
      r.min_angle_deg = angles.col(0).minCoeff() * to_degrees;
      r.max_angle_deg = angles.col(1).maxCoeff() * to_degrees;
      r.mean_min_angle_deg = angles.col(0).mean() * to_degrees;
      const double below = (angles.col(0).array() < 30.0 / to_degrees).count();
      r.pct_angles_below_30 = 100.0 * below / double(mesh.F.rows());
      progress.report(1.0);
    }
    {
      auto phase = progress.phase(0.1, 0.2);
      const Topology topology = mesh_topology(mesh.F, mesh.V.rows());
      r.nonmanifold_edges = topology.nonmanifold_edges;
      r.boundary_loops = topology.boundary_loops;
      r.components = topology.components;
      r.genus = topology.genus;
      progress.report(1.0);
    }
    if (reference) {
      auto phase = progress.phase(0.2, 1.0);
      const double diagonal = bounding_box_diagonal(reference->V);
      const HausdorffDistance h = hausdorff_distance(mesh, *reference, options.hausdorff_tolerance * diagonal, progress);
      r.hausdorff_pct_diag = diagonal > 0 ? 100.0 * (h.two_sided() / diagonal) : 0.0;
    }
    progress.report(1.0);
    return r;
  });
}

}  // namespace tessa
