#include <optional>

#include "phase_timer.h"
#include "point_cloud.h"
#include "tessa/errors.h"
#include "tessa/parallel.h"
#include "tessa/point_set_processing.h"

namespace tessa {
namespace {

// Few neighbours tell noise from curvature on coarse samples: the quadric fits their small patch.
constexpr int kNoiseNeighbors = 8;
// Jet smoothing moves a point at most this many noise levels (over kNoiseNeighbors, which do not
// count curvature as noise): a longer move is the quadric's misfit where the surface bends within
// the neighbourhood (rims, creases, thin parts), which rounds the shape off, not noise. On noisy
// samples of 3holes.off (seeds 1-8), 2 levels keep every result within 0.89% of the original, where
// unbounded moves cut its rounded rims by up to 1.37%.
constexpr double kLargestSmoothingMove = 2.0;

// `after` with each row's move from `before` shortened to at most `limit`.
Eigen::MatrixXd bounded_moves(const Eigen::MatrixXd& before, Eigen::MatrixXd after, double limit) {
  for (Eigen::Index i = 0; i < after.rows(); ++i) {
    const Eigen::RowVector3d move = after.row(i) - before.row(i);
    const double length = move.norm();
    if (length > limit) after.row(i) = before.row(i) + move * (limit / length);
  }
  return after;
}

}  // namespace

PreprocessResult preprocess_points(const PointSet& input, const PreprocessOptions& options, Progress& progress) {
  validate_points(input);
  if (options.outlier_percent < 0 || options.outlier_percent > 100)
    throw InputError("outlier_percent must be in [0, 100], got " + std::to_string(options.outlier_percent));
  if (options.smooth_neighbors < -1) throw InputError("smooth_neighbors must be -1 (automatic), 0 (off) or > 0");
  if (options.grid_cell < 0) throw InputError("grid_cell must be >= 0");
  if (options.resample_count < 0) throw InputError("resample_count must be >= 0");
  return with_threads(options.threads, [&] {
    PreprocessResult result;
    PreprocessReport& report = result.report;
    PointSet& points = result.points;
    points = input;
    report.input_points = input.P.rows();
    auto keep = [&](const std::vector<int>& subset) { points = reconstruction::select_rows(points, subset); };

    if (options.remove_duplicates) {
      auto phase = progress.phase(0.0, 0.05);
      reconstruction::ScopedTimer timer(report.seconds, "duplicates");
      const std::vector<int> subset = without_duplicates(points.P, options.duplicate_tolerance);
      report.duplicates_removed = points.P.rows() - Eigen::Index(subset.size());
      keep(subset);
    }
    if (options.outlier_percent > 0) {
      auto phase = progress.phase(0.05, 0.25);
      reconstruction::ScopedTimer timer(report.seconds, "outliers");
      const std::vector<int> subset = without_outliers(points.P, options.outlier_neighbors, options.outlier_ratio,
                                                       options.outlier_percent, progress);
      report.outliers_removed = points.P.rows() - Eigen::Index(subset.size());
      keep(subset);
    }
    int smooth = options.smooth_neighbors;
    std::optional<NoiseEstimate> noise;
    if (smooth < 0) {
      reconstruction::ScopedTimer timer(report.seconds, "noise");
      noise = estimate_noise(points.P, kNoiseNeighbors);
      report.noise = noise->relative;
      smooth = report.noise > options.noise_threshold ? options.automatic_smooth_neighbors : 0;
    }
    Eigen::MatrixXd unsmoothed, smoothed;
    if (smooth > 0 && points.P.rows() > smooth) {
      auto phase = progress.phase(0.25, 0.6);
      reconstruction::ScopedTimer timer(report.seconds, "smoothing");
      unsmoothed = points.P;
      smoothed = jet_smooth(points.P, smooth, progress);
      if (!noise) noise = estimate_noise(unsmoothed, kNoiseNeighbors);
      points.P = bounded_moves(unsmoothed, smoothed, kLargestSmoothingMove * noise->absolute);
      report.smoothed_with = smooth;
    }
    if (report.smoothed_with > 0 && options.outlier_percent > 0) {
      // Stray points near the surface betray themselves by how far smoothing pulls them (before the
      // moves are bounded); then the smoothed surface points hug their neighbours' quadrics, and
      // stray points left stand out.
      auto phase = progress.phase(0.6, 0.65);
      reconstruction::ScopedTimer timer(report.seconds, "outliers_after_smoothing");
      const Eigen::Index before = points.P.rows();
      keep(without_displaced_points(unsmoothed, smoothed, smooth, options.outlier_percent, progress));
      keep(without_outliers(points.P, options.outlier_neighbors, options.outlier_ratio, options.outlier_percent,
                            progress));
      report.outliers_removed += before - points.P.rows();
    }
    if (options.grid_cell > 0) {
      reconstruction::ScopedTimer timer(report.seconds, "simplification");
      keep(grid_simplify(points.P, options.grid_cell * bounding_box_diagonal(points.P)));
    }
    if (options.resample_count > 0) {
      auto phase = progress.phase(0.65, options.compute_normals ? 0.8 : 1.0);
      reconstruction::ScopedTimer timer(report.seconds, "resampling");
      points = resample_cvt(points, options.resample_count, options.resample_adaptivity,
                            options.resample_iterations, progress);
    }
    if (options.compute_normals && points.N.size() == 0 && points.P.rows() > options.normal_neighbors) {
      auto phase = progress.phase(options.resample_count > 0 ? 0.8 : 0.65, 1.0);
      reconstruction::ScopedTimer timer(report.seconds, "normals");
      points.N = estimate_normals(points.P, options.normal_neighbors, true, progress);
      report.normals_estimated = true;
    }
    report.output_points = points.P.rows();
    progress.report(1.0);
    return result;
  });
}

}  // namespace tessa
