// Bindings of the remeshing area: isotropic and anisotropic remeshing, attribute transfer.
#include <functional>

#include "bindings.h"
#include "bridge.h"
#include "tessa/attribute_transfer.h"
#include "tessa/errors.h"
#include "tessa/remesh.h"

namespace tessa::python {
namespace {

RemeshOptions remesh_options(long long vertices, double edge_length, int lloyd, int lbfgs, double adaptivity,
                             double feature_angle, py::handle sharp_edges, bool preserve_boundary, bool project,
                             bool fit, unsigned seed, int threads) {
  RemeshOptions options;
  options.vertices = vertices;
  options.edge_length = edge_length;
  options.lloyd = lloyd;
  options.lbfgs = lbfgs;
  options.adaptivity = adaptivity;
  options.feature_angle = feature_angle;
  if (!sharp_edges.is_none()) options.sharp_edges = to_index_matrix(sharp_edges, "sharp_edges", 2);
  options.preserve_boundary = preserve_boundary;
  options.project = project;
  options.fit = fit;
  options.seed = seed;
  options.threads = threads;
  return options;
}

// Runs `remesh` with the GIL released, then the quality report against the input when asked. The
// faces are the result's triangles, or with `polygons` its quad-dominant faces as a
// (corner_vertices, polygon_sizes) pair.
py::tuple remesh_with_report(const Mesh& input, const std::function<RemeshResult(Progress&)>& remesh, int threads,
                             py::object progress, bool report, bool polygons = false) {
  QualityReport quality;
  const RemeshResult result = run_released(std::move(progress), [&](Progress& p) {
    RemeshResult r;
    {
      auto phase = p.phase(0.0, report ? 0.9 : 1.0);
      r = remesh(p);
    }
    if (report) {
      auto phase = p.phase(0.9, 1.0);
      QualityOptions quality_options;
      quality_options.threads = threads;
      quality = quality_report(r.mesh, &input, quality_options, p);
    }
    return r;
  });
  py::dict summary = report ? report_dict(quality) : py::dict();
  py::dict seconds;
  for (const auto& [phase, s] : result.seconds) seconds[phase.c_str()] = s;
  summary["seconds"] = seconds;
  summary["feature_vertices"] = result.feature_vertices;
  summary["rvd_evaluations"] = result.rvd_evaluations;
  summary["refinements"] = result.refinements;
  summary["topology_kept"] = result.topology_kept;
  if (!polygons) return py::make_tuple(to_numpy(result.mesh.V), to_numpy(result.mesh.F), summary);
  const QuadDominantFaces& faces = result.polygons;
  summary["quads"] = faces.quads;
  summary["quad_triangles"] = faces.triangles;
  summary["quad_area_pct"] = 100 * faces.quad_area_fraction;
  summary["quad_max_angle_deviation_deg"] = faces.max_angle_deviation;
  auto flat = [](const Eigen::VectorXi& v) { return py::array_t<int32_t>(v.size(), v.data()); };
  return py::make_tuple(to_numpy(result.mesh.V), py::make_tuple(flat(faces.corner_vertices), flat(faces.polygon_sizes)),
                        summary);
}

py::tuple remesh_isotropic_binding(py::handle V, py::handle F, long long vertices, double edge_length, int lloyd, int lbfgs,
                                   double adaptivity, double feature_angle, py::handle sharp_edges, bool preserve_boundary,
                                   bool project, bool fit, int smoothing, unsigned seed, int threads, py::handle weights,
                                   py::object progress, bool report) {
  const Mesh input = to_mesh(V, F, weights);
  IsotropicOptions options;
  static_cast<RemeshOptions&>(options) = remesh_options(vertices, edge_length, lloyd, lbfgs, adaptivity, feature_angle,
                                                        sharp_edges, preserve_boundary, project, fit, seed, threads);
  options.smoothing = smoothing;
  return remesh_with_report(
      input, [&](Progress& p) { return remesh_isotropic(input, options, p); }, threads, std::move(progress), report);
}

py::tuple remesh_anisotropic_binding(py::handle V, py::handle F, long long vertices, double edge_length, double anisotropy,
                                     double curvature_radius, int lp, py::handle field, bool quads, double quad_angle,
                                     int lloyd, int lbfgs,
                                     double adaptivity, double feature_angle,
                                     py::handle sharp_edges, bool preserve_boundary, bool project, bool fit, unsigned seed,
                                     int threads,
                                     py::handle weights, py::object progress, bool report) {
  const Mesh input = to_mesh(V, F, weights);
  AnisotropicOptions options;
  static_cast<RemeshOptions&>(options) = remesh_options(vertices, edge_length, lloyd, lbfgs, adaptivity, feature_angle,
                                                        sharp_edges, preserve_boundary, project, fit, seed, threads);
  options.anisotropy = anisotropy;
  options.curvature_radius = curvature_radius;
  options.lp = lp;
  if (!field.is_none()) options.field = to_matrix(field, "field", 3);
  options.quads = quads;
  options.quad_options.max_angle_deviation = quad_angle;
  return remesh_with_report(
      input, [&](Progress& p) { return remesh_anisotropic(input, options, p); }, threads, std::move(progress), report,
      quads);
}

py::tuple transfer_attributes_binding(py::handle V, py::handle F, py::handle V_new, py::handle F_new, py::handle vertex_values,
                                      py::handle corner_values, py::object progress) {
  const Mesh source = to_mesh(V, F), target = to_mesh(V_new, F_new);
  auto values = [](py::handle array, const char* name) -> Eigen::MatrixXd {
    if (array.is_none()) return {};
    const py::array a = py::array::ensure(array);
    if (!a || a.ndim() < 1 || a.ndim() > 2) throw InputError(std::string(name) + " must be a 1- or 2-dimensional array");
    const Eigen::Index columns = a.ndim() == 2 ? a.shape(1) : 1;
    if (a.ndim() == 1) return to_vector(array, name);
    return to_matrix(array, name, columns);
  };
  const Eigen::MatrixXd per_vertex = values(vertex_values, "vertex_values");
  const Eigen::MatrixXd per_corner = values(corner_values, "corner_values");
  const TransferredAttributes out = run_released(std::move(progress), [&](Progress& p) {
    return transfer_attributes(source, per_vertex, per_corner, target, p);
  });
  auto shaped = [](const Eigen::MatrixXd& M, py::handle like) -> py::object {
    if (like.is_none()) return py::none();
    py::array a = to_numpy(M);
    if (py::array::ensure(like).ndim() == 1) return a.attr("reshape")(-1);
    return std::move(a);
  };
  return py::make_tuple(shaped(out.vertex_values, vertex_values), shaped(out.corner_values, corner_values));
}

}  // namespace

void bind_remesh(py::module_& m) {
  m.def("remesh_isotropic", &remesh_isotropic_binding, py::arg("V"), py::arg("F"), py::kw_only(), py::arg("vertices") = 0,
        py::arg("edge_length") = 0.0, py::arg("lloyd") = 5, py::arg("lbfgs") = 30, py::arg("adaptivity") = 0.0,
        py::arg("feature_angle") = 45.0, py::arg("sharp_edges") = py::none(), py::arg("preserve_boundary") = true,
        py::arg("project") = true, py::arg("fit") = true, py::arg("smoothing") = 10, py::arg("seed") = 1,
        py::arg("threads") = 0,
        py::arg("weights") = py::none(), py::arg("progress") = py::none(), py::arg("report") = true,
        R"doc(
Remesh the triangle surface (V, F) into near-equilateral triangles by restricted centroidal Voronoi
tessellation. Returns (V, F, report).

vertices: target vertex count (or edge_length: target edge length, when vertices is 0).
lloyd, lbfgs: iterations of Lloyd relaxation, then of L-BFGS on the CVT energy.
adaptivity: 0 uniform; up to 1, smaller triangles where the surface bends.
feature_angle: edges whose faces bend more (degrees) are creases and are kept; 180 turns it off.
sharp_edges: k×2 vertex pairs kept as creases too (e.g. the edges marked sharp in Blender).
preserve_boundary: keep the boundary loops exactly. project: put vertices on the input surface.
fit: then move them off it to fit the surface (least squares weighted to the largest distances):
the mesh lies on both sides of the surface instead of inside its convex parts, and is nearer to it
(False: vertices stay on the input surface).
smoothing: iterations of constrained centroidal Delaunay smoothing after extraction, then moves of
the vertices that raise the Q of their triangles (0: neither).
weights: per-vertex density (edge length scales with weight^-1/4). seed: random seed. threads: 0 all.
report: the quality report of the result against the input (keys of quality_report) plus
"seconds" per phase, "feature_vertices", "rvd_evaluations", "refinements" (times the vertex count
was doubled because fewer vertices broke the input's topology) and "topology_kept".)doc");

  m.def("remesh_anisotropic", &remesh_anisotropic_binding, py::arg("V"), py::arg("F"), py::kw_only(),
        py::arg("vertices") = 0, py::arg("edge_length") = 0.0, py::arg("anisotropy") = 0.04,
        py::arg("curvature_radius") = 0.0, py::arg("lp") = 0, py::arg("field") = py::none(), py::arg("quads") = false, py::arg("quad_angle") = 30.0, py::arg("lloyd") = 5, py::arg("lbfgs") = 30, py::arg("adaptivity") = 0.0,
        py::arg("feature_angle") = 45.0, py::arg("sharp_edges") = py::none(), py::arg("preserve_boundary") = true,
        py::arg("project") = true, py::arg("fit") = true, py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("weights") = py::none(),
        py::arg("progress") = py::none(), py::arg("report") = true,
        R"doc(
Remesh the triangle surface (V, F) anisotropically: the restricted CVT of remesh_isotropic run on the
surface embedded in 6D as (x, anisotropy·D·n(x)), D the bounding-box diagonal, so that triangles
stretch along the directions of least curvature and gather where the surface bends.
Returns (V, F, report).

anisotropy: strength s of the embedding (typically 0.02 to 0.1; 0 gives isotropic cells).
curvature_radius: radius of the curvature fit giving the normals (0: the target edge length).
lp: 0 for the 6D embedding; an even p from 2 to 8 for Lp-CVT in 3D instead (Lévy & Liu 2010), the
metric per facet from a smooth cross field of the principal directions, stretched along them as the
embedding of strength `anisotropy` would: cells tend to squares along the field (6 for quads).
field: with lp, one 3D direction per face of F (m×3; zero rows: no preference) that the cells and
quads follow instead of the principal directions.
quads: quad-dominant output, triangles paired into quads along the principal directions; F is then
a (corner_vertices, polygon_sizes) pair (as meshio.new_mesh takes it) and the report gains
"quads", "quad_triangles", "quad_area_pct" and "quad_max_angle_deviation_deg"; the rest of the
report is that of the triangles. quad_angle: a quad's corner angles stay within 90° ± this.
The other arguments are those of remesh_isotropic (there is no isotropic smoothing here).)doc");

  m.def("transfer_attributes", &transfer_attributes_binding, py::arg("V"), py::arg("F"), py::arg("V_new"),
        py::arg("F_new"), py::kw_only(), py::arg("vertex_values") = py::none(), py::arg("corner_values") = py::none(),
        py::arg("progress") = py::none(),
        R"doc(
Carry attributes of the mesh (V, F) over to the mesh (V_new, F_new) of the same surface.
vertex_values: one row per vertex (vertex groups, point colors), interpolated at closest points.
corner_values: one row per face corner, 3 per face in order (UV maps, corner colors); each new
face takes its corners from one chart, so that no face straddles a seam.
Returns (new vertex values, new corner values), None where not given.)doc");
}

}  // namespace tessa::python
