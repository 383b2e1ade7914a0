// Isotropic remeshing benchmark: Tessa against CGAL's isotropic_remeshing at the same vertex count,
// on the public test meshes. Prints a table (quality report of each output against its input,
// wall time and Tessa's time per phase) and, with --json FILE, the same rows for bench/remesh.sh.
//
//   bench_remesh [--meshes DIR] [--threads T] [--json FILE] [--only NAME] [--anisotropy S [--lp P]]
//
// With --anisotropy S it compares instead, at 2,000 and 5,000 vertices on fandisk, Spot and the
// bunny, the isotropic remesher with the anisotropic one of strength S (with --lp P, its Lp-CVT mode;
// S may then be 0) and its quad-dominant output:
// Hausdorff distance (and its ratio to the isotropic one), time, the quads' share of the area, and
// how well edges follow the principal directions where the curvature is clearly anisotropic.
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tessa/closest_point.h"
#include "tessa/curvature.h"
#include "tessa/io.h"
#include "tessa/nearest_neighbors.h"
#include "tessa/quality.h"
#include "tessa/remesh.h"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

struct Case {
  std::string file;
  long long vertices;
};

struct Row {
  std::string mesh, method;
  double seconds = 0;
  tessa::QualityReport report;
  std::string phases;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double area(const tessa::Mesh& m) {
  double a = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d p = m.V.row(m.F(f, 0)), q = m.V.row(m.F(f, 1)), r = m.V.row(m.F(f, 2));
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

// CGAL with its documented setup: 5 iterations, boundaries relaxed along themselves, the target
// edge length of an equilateral mesh with the wanted vertex count, corrected by the count the
// previous run gave until it is within 3%. `seconds` is the time of the last run.
tessa::Mesh cgal_remesh_once(const tessa::Mesh& input, double edge);

tessa::Mesh cgal_remesh(const tessa::Mesh& input, long long vertices, double& seconds) {
  double edge = std::sqrt(2.0 * area(input) / (std::sqrt(3.0) * double(vertices)));
  tessa::Mesh out;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const auto start = std::chrono::steady_clock::now();
    out = cgal_remesh_once(input, edge);
    seconds = seconds_since(start);
    const double ratio = double(out.V.rows()) / double(vertices);
    if (std::abs(ratio - 1) <= 0.03) break;
    edge *= std::sqrt(ratio);
  }
  return out;
}

tessa::Mesh cgal_remesh_once(const tessa::Mesh& input, double edge) {
  SurfaceMesh mesh;
  std::vector<SurfaceMesh::Vertex_index> handles;
  for (Eigen::Index v = 0; v < input.V.rows(); ++v)
    handles.push_back(mesh.add_vertex(Kernel::Point_3(input.V(v, 0), input.V(v, 1), input.V(v, 2))));
  for (Eigen::Index f = 0; f < input.F.rows(); ++f)
    mesh.add_face(handles[input.F(f, 0)], handles[input.F(f, 1)], handles[input.F(f, 2)]);
  CGAL::Polygon_mesh_processing::isotropic_remeshing(
      faces(mesh), edge, mesh, CGAL::parameters::number_of_iterations(5).protect_constraints(false).relax_constraints(true));
  mesh.collect_garbage();
  tessa::Mesh out;
  out.V.resize(mesh.number_of_vertices(), 3);
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out.V.row(v.idx()) << p.x(), p.y(), p.z();
  }
  out.F.resize(mesh.number_of_faces(), 3);
  for (auto f : mesh.faces()) {
    int k = 0;
    for (auto v : vertices_around_face(mesh.halfedge(f), mesh)) out.F(f.idx(), k++) = int(v.idx());
  }
  return out;
}

void print_row(const Row& r) {
  const auto& q = r.report;
  std::printf("| %-18s | %-6s | %6lld | %6.1f | %5.1f | %5.2f | %5.3f | %5.2f | %5.3f | %s | %3lld/%lld/%lld/%s | %6.2f |\n",
              r.mesh.c_str(), r.method.c_str(), q.vertices, q.min_angle_deg, q.mean_min_angle_deg, q.pct_angles_below_30,
              q.q_mean, q.q_min, q.hausdorff_pct_diag.value_or(-1), q.nonmanifold_edges ? "no " : "yes", q.components,
              q.boundary_loops, q.nonmanifold_edges, q.genus ? std::to_string(*q.genus).c_str() : "-", r.seconds);
}

// Mean angle (degrees) between each edge of `mesh` and the nearer principal direction of the input
// at the input vertex nearest to the edge's midpoint, over the edges where |k1| > 3·|k2| there.
// Mean angle between the edges (a, b) of a mesh over V and the nearer principal direction of the
// input, where its curvature is clearly anisotropic (|k1| > 3 |k2|).
double edge_field_angle(const Eigen::MatrixXd& V, const std::vector<std::pair<int, int>>& edges,
                        const tessa::Mesh& input, const tessa::CurvatureField& field) {
  const tessa::PointIndex<3>::Points points = input.V;  // the index refers to it
  const tessa::PointIndex<3> index(points);
  double sum = 0;
  long long count = 0;
  for (const auto& [a, b] : edges) {
    const Eigen::Vector3d p = V.row(a), q = V.row(b), mid = 0.5 * (p + q);
    const int v = index.nearest(mid.data());
    if (!(std::abs(field.k1[v]) > 3 * std::abs(field.k2[v]))) continue;
    const Eigen::Vector3d n = field.normal.row(v), e = ((q - p) - (q - p).dot(n) * n).normalized();
    const double c = std::max(std::abs(e.dot(field.direction1.row(v))), std::abs(e.dot(field.direction2.row(v))));
    sum += std::acos(std::min(1.0, c)) * 180 / M_PI;
    ++count;
  }
  return count ? sum / double(count) : 0;
}

// Each edge of the triangles once (a < b; boundary edges once or not at all).
std::vector<std::pair<int, int>> triangle_edges(const Eigen::MatrixXi& F) {
  std::vector<std::pair<int, int>> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < F(f, (k + 1) % 3)) edges.emplace_back(F(f, k), F(f, (k + 1) % 3));
  return edges;
}

// Each edge of the quad-dominant polygons once: the diagonals of the merged pairs are gone.
std::vector<std::pair<int, int>> polygon_edges(const tessa::QuadDominantFaces& faces) {
  std::vector<std::pair<int, int>> edges;
  int corner = 0;
  for (Eigen::Index p = 0; p < faces.polygon_sizes.size(); ++p) {
    const int size = faces.polygon_sizes[p];
    for (int k = 0; k < size; ++k) {
      const int a = faces.corner_vertices[corner + k], b = faces.corner_vertices[corner + (k + 1) % size];
      if (a < b) edges.emplace_back(a, b);
    }
    corner += size;
  }
  return edges;
}

// Mean distance from `samples` area-uniform points of a (fixed seed) to b, and from b's to a, averaged:
// the typical error, where the Hausdorff distance gives the worst.
double mean_distance(const tessa::Mesh& a, const tessa::Mesh& b, int samples) {
  auto one_way = [samples](const tessa::Mesh& from, const tessa::Mesh& to) {
    const tessa::ClosestPoint closest(to.V, to.F);
    std::vector<double> cumulative;
    double total = 0;
    for (Eigen::Index f = 0; f < from.F.rows(); ++f) {
      const Eigen::Vector3d p = from.V.row(from.F(f, 0)), q = from.V.row(from.F(f, 1)), r = from.V.row(from.F(f, 2));
      cumulative.push_back(total += 0.5 * (q - p).cross(r - p).norm());
    }
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    double sum = 0;
    for (int i = 0; i < samples; ++i) {
      const auto f = std::min<size_t>(cumulative.size() - 1, std::upper_bound(cumulative.begin(), cumulative.end(),
                                                                              uniform(random) * total) - cumulative.begin());
      double u = uniform(random), v = uniform(random);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const Eigen::Vector3d p = from.V.row(from.F(f, 0)), q = from.V.row(from.F(f, 1)), r = from.V.row(from.F(f, 2));
      sum += std::sqrt(closest(p + u * (q - p) + v * (r - p)).squared_distance);
    }
    return sum / samples;
  };
  return 0.5 * (one_way(a, b) + one_way(b, a));
}

int anisotropic_comparison(const std::string& directory, double anisotropy, int lp, int threads, const std::string& only) {
  std::printf("| mesh | method | verts | min ∠ | mean min ∠ | %% < 30° | Q mean | Q min | Hausdorff %% | manifold | comp/loops/nm/genus | s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> notes;
  for (const std::string file : {"fandisk.off", "spot.obj", "stanford-bunny.obj"}) {
    if (!only.empty() && file != only) continue;
    const tessa::Mesh input = tessa::read_mesh(directory + "/" + file);
    tessa::Progress progress;
    for (const long long vertices : {2000LL, 5000LL}) {
      tessa::CurvatureOptions curvature;
      curvature.radius = std::sqrt(2.0 * area(input) / (std::sqrt(3.0) * double(vertices)));
      const tessa::CurvatureField field = tessa::curvature_field(input.V, input.F, curvature);
      tessa::IsotropicOptions iso;
      iso.vertices = vertices;
      iso.threads = threads;
      auto start = std::chrono::steady_clock::now();
      const tessa::RemeshResult isotropic = tessa::remesh_isotropic(input, iso, progress);
      Row iso_row{file, "iso", seconds_since(start)};
      iso_row.report = tessa::quality_report(isotropic.mesh, &input, {}, progress);
      print_row(iso_row);
      tessa::AnisotropicOptions options;
      static_cast<tessa::RemeshOptions&>(options) = iso;
      options.anisotropy = anisotropy;
      options.lp = lp;
      start = std::chrono::steady_clock::now();
      const tessa::RemeshResult anisotropic = tessa::remesh_anisotropic(input, options, progress);
      Row row{file, "aniso", seconds_since(start)};
      row.report = tessa::quality_report(anisotropic.mesh, &input, {}, progress);
      print_row(row);
      options.quads = true;
      start = std::chrono::steady_clock::now();
      const tessa::RemeshResult quads = tessa::remesh_anisotropic(input, options, progress);
      Row quad_row{file, "quads", seconds_since(start)};
      quad_row.report = tessa::quality_report(quads.mesh, &input, {}, progress);  // of their triangles
      print_row(quad_row);
      char note[640];
      std::snprintf(note, sizeof note,
                    "%s at %lld: Hausdorff aniso/iso %.2f, mean distance aniso/iso %.2f, time aniso/iso %.2f, "
                    "edge-to-field angle iso %.1f° aniso %.1f° quad-dominant %.1f°, "
                    "quads %lld + triangles %lld, quad area %.1f%%, quad angles within 90° ± %.1f°",
                    file.c_str(), vertices, row.report.hausdorff_pct_diag.value_or(-1) / iso_row.report.hausdorff_pct_diag.value_or(-1),
                    mean_distance(anisotropic.mesh, input, 100000) / mean_distance(isotropic.mesh, input, 100000),
                    row.seconds / iso_row.seconds,
                    edge_field_angle(isotropic.mesh.V, triangle_edges(isotropic.mesh.F), input, field),
                    edge_field_angle(anisotropic.mesh.V, triangle_edges(anisotropic.mesh.F), input, field),
                    edge_field_angle(quads.mesh.V, polygon_edges(quads.polygons), input, field),
                    quads.polygons.quads, quads.polygons.triangles,
                    100 * quads.polygons.quad_area_fraction, quads.polygons.max_angle_deviation);
      notes.push_back(note);
      std::fflush(stdout);
    }
  }
  std::printf("\n");
  for (const std::string& note : notes) std::printf("- %s\n", note.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string directory = std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "shared/data/meshes";
  std::string json_path, only;
  int threads = 0;
  double anisotropy = 0;
  int lp = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--meshes") directory = argv[i + 1];
    else if (flag == "--threads") threads = std::atoi(argv[i + 1]);
    else if (flag == "--json") json_path = argv[i + 1];
    else if (flag == "--only") only = argv[i + 1];
    else if (flag == "--anisotropy") anisotropy = std::atof(argv[i + 1]);
    else if (flag == "--lp") lp = std::atoi(argv[i + 1]);
  }
  if (!std::filesystem::exists(directory)) {
    std::fprintf(stderr, "bench_remesh: the test meshes are not in %s (give --meshes DIR)\n", directory.c_str());
    return 2;
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  if (anisotropy > 0 || lp > 0) return anisotropic_comparison(directory, anisotropy, lp, threads, only);
  const std::vector<Case> cases = {{"stanford-bunny.obj", 10000}, {"fandisk.off", 5000}, {"spot.obj", 5000},
                                   {"3holes.off", 5000},          {"camelhead.off", 5000}};
  std::printf("| mesh | method | verts | min ∠ | mean min ∠ | %% < 30° | Q mean | Q min | Hausdorff %% | manifold | comp/loops/nm/genus | s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<Row> rows;
  for (const Case& c : cases) {
    if (!only.empty() && c.file != only) continue;
    const tessa::Mesh input = tessa::read_mesh(directory + "/" + c.file);
    tessa::Progress progress;
    tessa::QualityReport input_report = tessa::quality_report(input, nullptr, {}, progress);
    {
      Row row{c.file, "input"};
      row.report = input_report;
      print_row(row);
    }
    {
      tessa::IsotropicOptions options;
      options.vertices = c.vertices;
      options.threads = threads;
      const auto start = std::chrono::steady_clock::now();
      const tessa::RemeshResult result = tessa::remesh_isotropic(input, options, progress);
      Row row{c.file, "Tessa", seconds_since(start)};
      for (const auto& [phase, s] : result.seconds) row.phases += phase + " " + std::to_string(s).substr(0, 5) + "  ";
      row.report = tessa::quality_report(result.mesh, &input, {}, progress);
      print_row(row);
      std::printf("|   phases: %s(%d RVDs) |\n", row.phases.c_str(), result.rvd_evaluations);
      rows.push_back(row);
    }
    {
      double seconds = 0;
      const tessa::Mesh out = cgal_remesh(input, c.vertices, seconds);
      Row row{c.file, "CGAL", seconds};
      row.report = tessa::quality_report(out, &input, {}, progress);
      print_row(row);
      rows.push_back(row);
    }
    std::fflush(stdout);
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "[\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto& q = rows[i].report;
      out << "  {\"mesh\": \"" << rows[i].mesh << "\", \"method\": \"" << rows[i].method << "\", \"seconds\": " << rows[i].seconds
          << ", \"vertices\": " << q.vertices << ", \"min_angle_deg\": " << q.min_angle_deg
          << ", \"mean_min_angle_deg\": " << q.mean_min_angle_deg << ", \"pct_angles_below_30\": " << q.pct_angles_below_30
          << ", \"q_mean\": " << q.q_mean << ", \"q_min\": " << q.q_min << ", \"hausdorff_pct_diag\": " << q.hausdorff_pct_diag.value_or(-1)
          << ", \"nonmanifold_edges\": " << q.nonmanifold_edges << ", \"boundary_loops\": " << q.boundary_loops
          << ", \"components\": " << q.components << ", \"genus\": " << (q.genus ? std::to_string(*q.genus) : "null") << "}"
          << (i + 1 < rows.size() ? ",\n" : "\n");
    }
    out << "]\n";
  }
}
