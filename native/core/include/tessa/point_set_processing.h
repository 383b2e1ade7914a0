// Point-set preprocessing for surface reconstruction: duplicates, outliers, smoothing, simplification,
// resampling and normals.
//
// Scans come with repeated points, stray points far from the surface and noise along the normal;
// each step below removes one of these, and preprocess_points chains them with defaults that suit a
// raw scan and leave clean samples as they are (outliers and noise are detected, not assumed). CGAL's
// Point Set Processing does the smoothing, simplification and normal estimation.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "tessa/mesh.h"
#include "tessa/progress.h"

namespace tessa {

struct PreprocessOptions {
  // Merge points closer than duplicate_tolerance × the bounding-box diagonal (exact duplicates
  // when 0), keeping the first.
  bool remove_duplicates = true;
  double duplicate_tolerance = 1e-9;
  // Statistical outlier removal: with d(p) the mean distance of p to its outlier_neighbors nearest
  // points, p is an outlier when d(p) exceeds outlier_ratio × the median of d over its neighbours
  // (isolated from a denser surface), 1.5·outlier_ratio × the median of d over its 64 nearest points
  // (sparser than the surface around it; a part of the surface sampled a few times more coarsely
  // than the rest is kept), or 5·outlier_ratio × the median of d over all points (in a sparse far
  // cluster), or when p lies off its neighbours' least-squares quadric by more than four of their
  // standard deviations and a fifth of their spacing (a stray point near the surface). At most
  // outlier_percent % of the points are removed, the most isolated first; 0 turns the step off.
  double outlier_percent = 10;
  int outlier_neighbors = 16;
  double outlier_ratio = 2.0;
  // Jet smoothing (Cazals & Pouget 2003, CGAL::jet_smooth_point_set): each point moves onto the
  // quadric fitted to its smooth_neighbors nearest points, by at most twice the noise (the absolute
  // estimate_noise over 8 neighbours), as a longer move is the quadric's misfit where the surface
  // bends within the neighbourhood, not noise. -1: only when the point set is noisy
  // (the relative estimate_noise over 8 neighbours above noise_threshold), with
  // automatic_smooth_neighbors; 0: off. When outliers are removed too, the points that smoothing
  // moved far more than the noise and than their neighbours (without_displaced_points), then those
  // that stand out of the smoothed points, are removed after it.
  int smooth_neighbors = -1;
  int automatic_smooth_neighbors = 16;
  double noise_threshold = 0.075;
  // Grid simplification (CGAL::grid_simplify_point_set): one point per cubic cell of this size, in
  // units of the bounding-box diagonal; 0: off.
  double grid_cell = 0;
  // CVT resampling to this many points (Chen et al. 2018); 0: off. resample_adaptivity in [0, 1]
  // makes the density grow with curvature (0: uniform).
  long long resample_count = 0;
  double resample_adaptivity = 0;
  int resample_iterations = 20;
  // Normals: keep the input's; otherwise estimate them (jet fitting) and orient them consistently
  // (minimum spanning tree, Hoppe et al. 1992) when compute_normals.
  bool compute_normals = false;
  int normal_neighbors = 18;
  int threads = 0;  // 0: all cores
};

struct PreprocessReport {
  long long input_points = 0;
  long long duplicates_removed = 0;
  long long outliers_removed = 0;
  double noise = 0;          // relative estimate_noise of the points after outlier removal (0 when not measured)
  int smoothed_with = 0;     // neighbours used by jet smoothing, 0 when not smoothed
  long long output_points = 0;
  bool normals_estimated = false;
  std::vector<std::pair<std::string, double>> seconds;  // time per step that ran
};

struct PreprocessResult {
  PointSet points;
  PreprocessReport report;
};

// Requires a valid point set (see validate_points). Returns the processed points, with normals when
// the input had them or compute_normals is set.
PreprocessResult preprocess_points(const PointSet& points, const PreprocessOptions& options, Progress& progress);

// The steps, over n×3 positions. Subsets are returned as ascending row indices.
std::vector<int> without_duplicates(const Eigen::MatrixXd& P, double tolerance);
std::vector<int> without_outliers(const Eigen::MatrixXd& P, int neighbors, double ratio, double max_percent,
                                  Progress& progress);
// The noise of a point set: over points, the median RMS distance of their `neighbors` nearest points
// to the quadric fitted to them, in absolute units and relative to their mean distance to these
// neighbours. With 8 neighbours, the relative noise is about 0.02 for clean samples of a smooth
// surface (up to 0.07 on coarse samples of curved parts), above 0.08 for visibly noisy scans.
struct NoiseEstimate {
  double relative = 0;
  double absolute = 0;
};
NoiseEstimate estimate_noise(const Eigen::MatrixXd& P, int neighbors);
Eigen::MatrixXd jet_smooth(const Eigen::MatrixXd& P, int neighbors, Progress& progress);
// The points that smoothing (`before` → `after`, row for row) moved more than three noise levels
// (estimate_noise(before, neighbors).absolute, with the smoothing's neighbours) and more than twice
// the median move of their 8 nearest points: stray points near the surface, which smoothing pulls
// towards the surface their neighbours describe, while noisy surface points move by about the noise,
// and points the quadrics fit poorly (a crease, a corner, a thin part) move together. The remaining
// rows, ascending; at most max_percent % of the points are removed, those moved farthest first.
std::vector<int> without_displaced_points(const Eigen::MatrixXd& before, const Eigen::MatrixXd& after, int neighbors,
                                          double max_percent, Progress& progress);
std::vector<int> grid_simplify(const Eigen::MatrixXd& P, double cell_size);
// CVT resampling (after Chen, Zhang, Cao, Zhang, Wang, "Point cloud resampling using centroidal
// Voronoi tessellation methods", CAD 2018): `count` points spread evenly over the sampled surface,
// or denser where it bends with adaptivity in (0, 1]. The seeds start as a Poisson-disk subset of the
// input (dart throwing), then Lloyd iterations move them to the centroids of the input points nearest
// to them, each weighted by the area it stands for, projected onto the local fitting planes. Normals, when the input has them, are
// those of the nearest input point. A point set of at most `count` points is returned unchanged.
PointSet resample_cvt(const PointSet& points, long long count, double adaptivity, int iterations, Progress& progress);
// Unit normals; consistently oriented when `orient` (points the spanning tree cannot reach keep the
// jet fit's arbitrary sign).
Eigen::MatrixXd estimate_normals(const Eigen::MatrixXd& P, int neighbors, bool orient, Progress& progress);

}  // namespace tessa
