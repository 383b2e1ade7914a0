// Surface reconstruction from point clouds: a manifold, consistently oriented triangle mesh through
// the samples.
//
// Methods:
// - cocone (default): Amenta, Choi, Dey, Leekha, "A simple algorithm for homeomorphic surface
//   reconstruction", IJCGA 2002. Delaunay triangulation of the samples, poles and pole vectors, the
//   triangles whose dual Voronoi edges cross the cocones (half-angle θ) of their three vertices,
//   pruning at sharp ridges, and manifold extraction; holes are closed with Delaunay triangles, so
//   that a closed object gives a watertight mesh, as Tight Cocone does (Dey & Goswami 2003).
// - crust: Amenta, Bern, Kamvysselis, "A new Voronoi-based surface reconstruction algorithm",
//   SIGGRAPH 1998. The triangles of three samples in the Delaunay triangulation of the samples and
//   their poles, made manifold by the same extraction.
// - advancing-front: CGAL's Advancing Front reconstruction (Cohen-Steiner & Da, 2004).
// - poisson: CGAL's Poisson reconstruction (Kazhdan, Bolitho, Hoppe 2006), approximating, needs
//   oriented normals (estimated when the points have none).
// Each run can first preprocess the points (see point_set_processing.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tessa/mesh.h"
#include "tessa/point_set_processing.h"
#include "tessa/progress.h"
#include "tessa/quality.h"

namespace tessa {

enum class ReconstructMethod { cocone, crust, advancing_front, poisson };

// "cocone", "crust", "advancing-front", "poisson".
const char* method_name(ReconstructMethod method);
// The method of that name; InputError listing the names otherwise.
ReconstructMethod method_from_name(const std::string& name);

struct ReconstructOptions {
  ReconstructMethod method = ReconstructMethod::cocone;
  // Preprocess the points first (false: reconstruct them exactly as given).
  bool preprocess = true;
  PreprocessOptions preprocessing;
  // Cocone half-angle θ in degrees (the paper's π/8).
  double cocone_angle_deg = 22.5;
  // Remove candidate triangles at sharp ridges before extraction (cocone and crust).
  bool prune_ridges = true;
  // Candidate triangles whose longest edge exceeds gap_ratio × the sampling scale at their corners
  // (mean distance to the nearest neighbours) bridge a gap in the sampling and are removed, so that
  // holes of the scan are seen as holes (0: keep them). The scale of a stray sample, all of whose
  // triangles are that long for their other corners, does not count: its fan is removed.
  double gap_ratio = 2.5;
  // Close holes of the candidate surface with Delaunay triangles (cocone and crust); a hole wider
  // than max_hole_size sampling spacings (mean distances between neighbouring points) stays open
  // (0: close every hole, for a watertight mesh).
  bool close_holes = true;
  double max_hole_size = 12;
  // Components with fewer faces than this fraction of the largest one are dropped (cocone and crust).
  double min_component_fraction = 0.01;
  // Memory the run may use, in bytes; 0: what the system reports available. A run that would need
  // more is refused up front with an InputError.
  double max_memory_bytes = 0;
  int threads = 0;  // 0: all cores
};

struct ReconstructResult {
  Mesh mesh;
  PointSet points;  // the points that were reconstructed (after preprocessing)
  ReconstructMethod method = ReconstructMethod::cocone;
  PreprocessReport preprocessing;
  QualityReport quality;            // of `mesh`, without Hausdorff distance
  long long samples_used = -1;      // points that are mesh vertices; -1 for poisson (approximating)
  long long holes_closed = 0;       // cocone and crust
  long long candidate_triangles = 0;
  std::vector<std::pair<std::string, double>> seconds;  // wall time per phase, in order
};

// Requires a valid point set with at least 4 points not all coplanar. Throws InputError for
// unusable input and when the run would exceed the memory limit.
ReconstructResult reconstruct(const PointSet& points, const ReconstructOptions& options, Progress& progress);

// The fields of a run besides the quality report, as (key, value) pairs for the CLI's JSON and the
// Python dict: input_points, points (after preprocessing), duplicates_removed, outliers_removed,
// noise, smoothed_with, samples_used and pct_samples_used (null for poisson), holes_closed and
// candidate_triangles.
std::vector<std::pair<std::string, ReportValue>> reconstruct_fields(const ReconstructResult& result);

// Wall time per phase for reports: the preprocessing steps, the reconstruction phases, then "total".
std::vector<std::pair<std::string, double>> reconstruct_seconds(const ReconstructResult& result);

// Bytes a run of `method` over n points needs at its peak (an estimate from measured runs).
double reconstruct_memory_bytes(long long n, ReconstructMethod method);

}  // namespace tessa
