#include "tessa/reconstruct.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "cell_labeling.h"
#include "cgal_methods.h"
#include "cocone.h"
#include "crust.h"
#include "phase_timer.h"
#include "point_cloud.h"
#include "ridge_pruning.h"
#include "label_repair.h"
#include "surface_extraction.h"
#include "tetrahedralization.h"
#include "undersampling.h"
#include "tessa/errors.h"
#include "tessa/parallel.h"

namespace tessa {
namespace {

using reconstruction::ScopedTimer;

// The points moved into a frame centred on their bounding box, with a unit diagonal: CGAL's Advancing
// Front has absolute tolerances, and found no surface in a sphere of radius 1e-12.
std::vector<Eigen::Vector3d> in_unit_frame(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d center = 0.5 * (lo + hi);
  const double diagonal = (hi - lo).norm();
  std::vector<Eigen::Vector3d> moved;
  moved.reserve(points.size());
  for (const auto& p : points) moved.push_back((p - center) / diagonal);
  return moved;
}

constexpr double kPi = 3.14159265358979323846;

// What the system can give this process: MemAvailable, bounded by the cgroup's limit (containers).
double available_memory_bytes() {
  double available = HUGE_VAL;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kilobytes = 0;
  std::string unit;
  while (meminfo >> key >> kilobytes >> unit)
    if (key == "MemAvailable:") available = kilobytes * 1024.0;
  std::ifstream limit("/sys/fs/cgroup/memory.max"), current("/sys/fs/cgroup/memory.current");
  std::string max_text;
  double used = 0;
  if (limit >> max_text && max_text != "max" && current >> used)
    available = std::min(available, std::stod(max_text) - used);
  return available;
}

std::string gigabytes(double bytes) {
  std::ostringstream text;
  text.precision(bytes < 1e10 ? 2 : 3);
  text << bytes / 1e9 << " GB";
  return text.str();
}

// `why`, when given, says in parentheses what made the need grow.
void require_memory(double needed, double limit, long long n, const std::string& what, const std::string& why = "") {
  if (limit <= 0) limit = available_memory_bytes();
  if (needed > limit)
    throw InputError(what + " of " + std::to_string(n) + " points needs about " + gigabytes(needed) + " of memory" +
                     (why.empty() ? "" : " (" + why + ")") + ", but only " + gigabytes(limit) +
                     " are available; reduce the points first (grid simplification or resampling)");
}

// Per point at the peak of a run, measured on scans and dense mesh samples (bench_reconstruct),
// whose Delaunay triangulations make about kEvenCellsPerPoint cells a point (the bunny's vertices
// and dense samples of it: 6.8; a sphere's: 5.0). Tube-like surfaces make more: even samples of a
// torus 12.8 cells a point, random ones 21.7, and a million of those took Cocone 2.94 GB against
// 1.52 GB for the bunny's: 95 bytes a point for each cell a point beyond, kBytesPerCell with the
// margin of the figure for the bunny (2200 bytes a point against 1520 measured). Crust's
// triangulation of the samples and their poles made 5.9 cells a point on the bunny (17.6 million
// for a million samples; 3.95 GB in all), and on a torus, whose poles crowd the tube's axis, 91,
// until the crowd was spaced (crust.h): now 12.2 million cells for the million bunny samples and
// their poles, and 6.5 cells a point on the torus.
constexpr double kCoconeBytesPerPoint = 2200, kEvenCellsPerPoint = 7, kBytesPerCell = 150;

// The memory Cocone, and Crust before its second triangulation, needs at its peak on n points whose
// Delaunay triangulation makes `cells_per_point` cells a point.
double delaunay_peak_bytes(long long n, double cells_per_point) {
  return double(n) * (kCoconeBytesPerPoint + kBytesPerCell * std::max(0.0, cells_per_point - kEvenCellsPerPoint));
}

std::string reconstruction_name(ReconstructMethod method) {
  return std::string("reconstruction (") + method_name(method) + ")";
}

// require_memory for a need that grew with the cells of the Delaunay triangulation of `what`.
void require_memory_for_cells(double needed, double limit, long long n, ReconstructMethod method, const char* what,
                              double cells_per_point) {
  std::ostringstream why;
  why.precision(3);
  why << "the Delaunay triangulation of " << what << " makes " << cells_per_point << " cells a point, against about "
      << kEvenCellsPerPoint << " for samples of a surface such as the Stanford bunny";
  require_memory(needed, limit, n, reconstruction_name(method), why.str());
}

long long referenced_vertices(const Mesh& mesh) {
  std::vector<uint8_t> used(size_t(mesh.V.rows()), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[size_t(mesh.F(f, k))] = 1;
  return std::count(used.begin(), used.end(), 1);
}

// Cocone and Crust: candidate triangles in the Delaunay triangulation, then the inside/outside
// labels and the manifold surface between them.
void delaunay_reconstruction(const std::vector<Eigen::Vector3d>& points, const ReconstructOptions& options,
                             ReconstructResult& result, Progress& progress) {
  using namespace reconstruction;
  const long long n = (long long)points.size();
  const double limit = options.max_memory_bytes > 0 ? options.max_memory_bytes : available_memory_bytes();
  Tetrahedralization t;
  {
    auto phase = progress.phase(0.0, 0.3);
    ScopedTimer timer(result.seconds, "delaunay");
    // The memory needed up front assumed kEvenCellsPerPoint; samples of a tube-like surface make up
    // to three times the cells, and are checked again as their triangulation grows.
    t = delaunay_tetrahedralization(points, progress, [&](long long inserted, long long, long long cells) {
      const double per_point = double(cells) / double(inserted);
      if (per_point > kEvenCellsPerPoint)
        require_memory_for_cells(delaunay_peak_bytes(n, per_point), limit, n, options.method, "the points", per_point);
    });
  }
  // Each step of a million points takes a second or more: each reports when done.
  Poles poles;
  {
    ScopedTimer timer(result.seconds, "poles");
    poles = compute_poles(t, progress);
    progress.report(0.35);
  }
  FacetSet candidates(t);
  if (options.method == ReconstructMethod::crust) {
    auto phase = progress.phase(0.35, 0.6);
    ScopedTimer timer(result.seconds, "crust");
    const double first = delaunay_peak_bytes(n, double(t.num_cells()) / double(n));
    candidates = crust_triangles(t, poles, progress, [&](long long inserted, long long total, long long cells) {
      const double per_point = double(cells) / double(inserted);
      require_memory_for_cells(first + kBytesPerCell * per_point * double(total), limit, n, options.method,
                               "the points and their poles", per_point);
    });
  } else {
    ScopedTimer timer(result.seconds, "cocone");
    candidates = cocone_triangles(t, poles, options.cocone_angle_deg * kPi / 180.0, progress);
  }
  progress.report(0.6);
  std::vector<double> scale;
  {
    ScopedTimer timer(result.seconds, "spacing");
    scale = sampling_scales(t, candidates, progress);
    progress.report(0.64);
  }
  if (options.gap_ratio > 0) {
    ScopedTimer timer(result.seconds, "gaps");
    remove_gap_triangles(t, scale, candidates, options.gap_ratio);
    progress.report(0.67);
  }
  if (options.prune_ridges) {
    ScopedTimer timer(result.seconds, "pruning");
    prune_sharp_ridges(t, candidates, progress);
    progress.report(0.7);
  }
  result.candidate_triangles = candidates.count();
  std::vector<uint8_t> inside;
  {
    auto phase = progress.phase(0.7, 0.9);
    ScopedTimer timer(result.seconds, "labeling");
    inside = label_cells(t, poles, candidates, progress);
  }
  ExtractedSurface surface;
  {
    auto phase = progress.phase(0.9, 1.0);
    ScopedTimer timer(result.seconds, "extraction");
    const ExtractionOptions extraction{options.close_holes, options.max_hole_size, options.min_component_fraction,
                                       options.gap_ratio};
    surface = extract_surface(t, inside, candidates, scale, extraction, progress);
    // Where inside regions touch, relabel and extract again: fewer samples on several sheets.
    if (!surface.pinched_samples.empty() && repair_labels(t, inside, surface.pinched_samples, progress) > 0)
      surface = extract_surface(t, inside, candidates, scale, extraction, progress);
  }
  result.mesh = std::move(surface.mesh);
  result.holes_closed = surface.holes_closed;
  std::vector<int> samples = surface.vertex_sample;
  std::sort(samples.begin(), samples.end());
  result.samples_used = std::unique(samples.begin(), samples.end()) - samples.begin();
}

}  // namespace

const char* method_name(ReconstructMethod method) {
  switch (method) {
    case ReconstructMethod::cocone: return "cocone";
    case ReconstructMethod::crust: return "crust";
    case ReconstructMethod::advancing_front: return "advancing-front";
    case ReconstructMethod::poisson: return "poisson";
  }
  return "?";
}

ReconstructMethod method_from_name(const std::string& name) {
  for (ReconstructMethod m : {ReconstructMethod::cocone, ReconstructMethod::crust, ReconstructMethod::advancing_front,
                              ReconstructMethod::poisson})
    if (name == method_name(m)) return m;
  throw InputError("unknown reconstruction method '" + name + "' (use cocone, crust, advancing-front or poisson)");
}

double reconstruct_memory_bytes(long long n, ReconstructMethod method) {
  switch (method) {
    case ReconstructMethod::cocone: return double(n) * kCoconeBytesPerPoint;
    // Its peak: 2.60 GB on a million samples of the bunny, 3.17 GB on a million random ones of a torus.
    case ReconstructMethod::crust: return double(n) * 4000.0;
    case ReconstructMethod::advancing_front: return double(n) * 1500.0;
    case ReconstructMethod::poisson: return double(n) * 4000.0;
  }
  return 0;
}

ReconstructResult reconstruct(const PointSet& input, const ReconstructOptions& options, Progress& progress) {
  validate_points(input);
  if (input.P.rows() < 4)
    throw InputError("a surface needs at least 4 points, got " + std::to_string(input.P.rows()));
  if (!(options.cocone_angle_deg > 0 && options.cocone_angle_deg < 90))
    throw InputError("the cocone angle must be in (0, 90) degrees, got " + std::to_string(options.cocone_angle_deg));
  if (options.max_hole_size < 0) throw InputError("max_hole_size must be >= 0");
  if (options.gap_ratio < 0) throw InputError("gap_ratio must be >= 0");
  if (!(options.min_component_fraction >= 0 && options.min_component_fraction <= 1))
    throw InputError("min_component_fraction must be in [0, 1]");
  // Preprocessing holds a few arrays and a kd-tree per point; reconstruction is checked on what remains.
  require_memory(double(input.P.rows()) * 400.0, options.max_memory_bytes, input.P.rows(), "preprocessing");

  return with_threads(options.threads, [&] {
    ReconstructResult result;
    result.method = options.method;
    PreprocessOptions preprocessing = options.preprocessing;
    {
      auto phase = progress.phase(0.0, 0.25);
      ScopedTimer timer(result.seconds, "preprocessing");
      if (!options.preprocess) {
        // The triangulations merge exact duplicates anyway; removing them keeps vertex indices plain.
        preprocessing = PreprocessOptions();
        preprocessing.duplicate_tolerance = 0;
        preprocessing.outlier_percent = 0;
        preprocessing.smooth_neighbors = 0;
      }
      preprocessing.threads = options.threads;
      if (options.method == ReconstructMethod::poisson) preprocessing.compute_normals = true;
      PreprocessResult prepared = preprocess_points(input, preprocessing, progress);
      result.points = std::move(prepared.points);
      result.preprocessing = std::move(prepared.report);
    }
    const long long n = result.points.P.rows();
    if (n < 4)
      throw InputError("a surface needs at least 4 distinct points; " + std::to_string(n) + " remain after preprocessing");
    require_memory(reconstruct_memory_bytes(n, options.method), options.max_memory_bytes, n,
                   reconstruction_name(options.method));

    const std::vector<Eigen::Vector3d> points = reconstruction::to_vectors(result.points.P);
    {
      auto phase = progress.phase(0.25, 0.95);
      switch (options.method) {
        case ReconstructMethod::cocone:
        case ReconstructMethod::crust:
          delaunay_reconstruction(points, options, result, progress);
          break;
        case ReconstructMethod::advancing_front: {
          ScopedTimer timer(result.seconds, "advancing_front");
          result.mesh = reconstruction::advancing_front(in_unit_frame(points), progress);
          result.mesh.V = result.points.P;  // vertex i is point i
          result.samples_used = referenced_vertices(result.mesh);
          break;
        }
        case ReconstructMethod::poisson: {
          if (result.points.N.rows() != n)
            throw InputError("Poisson reconstruction needs a normal per point: give normals, or more than " +
                             std::to_string(preprocessing.normal_neighbors) + " points to estimate them from (" +
                             std::to_string(n) + " remain)");
          reconstruction::require_three_dimensions(points);
          ScopedTimer timer(result.seconds, "poisson");
          result.mesh = reconstruction::poisson(points, reconstruction::to_vectors(result.points.N), progress);
          break;
        }
      }
    }
    if (result.mesh.F.rows() == 0)
      throw InputError(std::string("no surface could be reconstructed from these points with ") +
                       method_name(options.method) + " (too few points on a surface?)");
    {
      auto phase = progress.phase(0.95, 1.0);
      ScopedTimer timer(result.seconds, "report");
      QualityOptions quality;
      quality.threads = options.threads;
      result.quality = quality_report(result.mesh, nullptr, quality, progress);
    }
    progress.report(1.0);
    return result;
  });
}

std::vector<std::pair<std::string, ReportValue>> reconstruct_fields(const ReconstructResult& r) {
  const auto& p = r.preprocessing;
  std::vector<std::pair<std::string, ReportValue>> fields = {
      {"input_points", p.input_points},
      {"points", (long long)r.points.P.rows()},
      {"duplicates_removed", p.duplicates_removed},
      {"outliers_removed", p.outliers_removed},
      {"noise", p.noise},
      {"smoothed_with", (long long)p.smoothed_with},
  };
  if (r.samples_used >= 0) {
    fields.emplace_back("samples_used", r.samples_used);
    fields.emplace_back("pct_samples_used", r.points.P.rows() ? 100.0 * double(r.samples_used) / double(r.points.P.rows()) : 0.0);
  } else {
    fields.emplace_back("samples_used", nullptr);
    fields.emplace_back("pct_samples_used", nullptr);
  }
  fields.emplace_back("holes_closed", r.holes_closed);
  fields.emplace_back("candidate_triangles", r.candidate_triangles);
  return fields;
}

std::vector<std::pair<std::string, double>> reconstruct_seconds(const ReconstructResult& r) {
  std::vector<std::pair<std::string, double>> seconds = r.preprocessing.seconds;
  double total = 0;
  for (const auto& [name, s] : r.seconds) {
    total += s;
    if (name != "preprocessing") seconds.emplace_back(name, s);
  }
  seconds.emplace_back("total", total);
  return seconds;
}

}  // namespace tessa
