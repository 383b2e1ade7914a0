// The mesh quality report: one definition, used by the CLI, the Python module and the add-on.
//
// For a triangle with area S, half-perimeter p and longest edge h, Q = 6·S / (√3·p·h), which is 1
// for an equilateral triangle and 0 for a degenerate one (Frey & Borouchaki, "Surface mesh quality
// evaluation", IJNME 1999). The report adds angle statistics, the two-sided Hausdorff distance to a
// reference mesh in % of the reference's bounding-box diagonal, and the topology summary.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "tessa/mesh.h"
#include "tessa/progress.h"

namespace tessa {

struct QualityReport {
  long long vertices = 0;
  long long faces = 0;
  double min_angle_deg = 0;       // smallest angle of any triangle
  double mean_min_angle_deg = 0;  // mean over triangles of their smallest angle
  double pct_angles_below_30 = 0; // % of triangles with an angle below 30°
  double max_angle_deg = 0;       // largest angle of any triangle
  double q_mean = 0;
  double q_min = 0;
  std::optional<double> hausdorff_pct_diag;  // only with a reference mesh
  long long nonmanifold_edges = 0;
  long long boundary_loops = 0;
  long long components = 0;
  std::optional<long long> genus;  // empty when undefined (non-manifold input)
};

struct QualityOptions {
  // How far below the true two-sided Hausdorff distance the reported one may be, as a fraction of
  // the reference's bounding-box diagonal (1e-4: the figure in % is at most 0.01 below the truth).
  double hausdorff_tolerance = 1e-4;
  int threads = 0;  // 0: all cores
};

// The report as (key, value) pairs in its public order. These keys are the interface shared by the
// CLI's JSON, the Python dict and the add-on panel; an undefined value is null.
using ReportValue = std::variant<std::nullptr_t, long long, double>;
std::vector<std::pair<std::string, ReportValue>> report_fields(const QualityReport& report);

// Q of one triangle (0 when degenerate).
double triangle_quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// The smallest angle (radians) of one triangle (0 when two corners coincide).
double smallest_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Q per face of (V, F).
Eigen::VectorXd face_quality(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// The smallest and largest angle (radians) per face, as the two columns of an m×2 matrix.
Eigen::MatrixX2d face_angle_extremes(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// Requires a well-formed mesh with faces (see validate_mesh); non-manifold and degenerate input is
// described, not rejected. With `reference`, also the two-sided Hausdorff distance to it.
QualityReport quality_report(const Mesh& mesh, const Mesh* reference, const QualityOptions& options,
                             Progress& progress);

}  // namespace tessa
