// Bindings of the mesh area: quality report, topology, files.
#include <algorithm>

#include <pybind11/stl.h>

#include "bindings.h"
#include "bridge.h"
#include "tessa/errors.h"
#include "tessa/io.h"
#include "tessa/polygon_edges.h"
#include "tessa/quality.h"
#include "tessa/topology.h"

namespace tessa::python {
namespace {

MeshRequirements no_faces_required() {
  MeshRequirements required;
  required.faces = false;
  return required;
}

py::dict quality_report_binding(py::handle V, py::handle F, py::object reference, py::object progress, int threads,
                                double hausdorff_tolerance) {
  const Mesh mesh = to_mesh(V, F);
  std::optional<Mesh> ref;
  if (!reference.is_none()) {
    if (!py::isinstance<py::sequence>(reference) || py::len(reference) != 2)
      throw InputError("reference must be None or a (V, F) pair");
    const py::sequence pair = reference;
    ref = Mesh{to_matrix(pair[0], "reference V", 3), to_index_matrix(pair[1], "reference F", 3), {}};
  }
  QualityOptions options;
  options.threads = threads;
  options.hausdorff_tolerance = hausdorff_tolerance;
  const QualityReport report = run_released(std::move(progress), [&](Progress& p) {
    return quality_report(mesh, ref ? &*ref : nullptr, options, p);
  });
  return report_dict(report);
}

}  // namespace

void bind_mesh(py::module_& m) {
  m.def("quality_report", &quality_report_binding, py::arg("V"), py::arg("F"), py::arg("reference") = py::none(),
        py::kw_only(), py::arg("progress") = py::none(), py::arg("threads") = 0, py::arg("hausdorff_tolerance") = 1e-4,
        R"doc(
Quality report of the triangle mesh (V, F) as a dict.

Keys: vertices, faces, min_angle_deg, mean_min_angle_deg, pct_angles_below_30 (% of triangles with
an angle below 30°), max_angle_deg, q_mean, q_min (Q = 6·S/(√3·p·h)), hausdorff_pct_diag (two-sided
Hausdorff distance to ``reference=(V_ref, F_ref)`` in % of its bounding-box diagonal, else None),
nonmanifold_edges, boundary_loops, components, genus (None when undefined).)doc");

  m.def("face_quality", [](py::handle V, py::handle F) {
        const Mesh mesh = to_mesh(V, F);
        validate_mesh(mesh);
        Eigen::VectorXd Q;
        {
          py::gil_scoped_release release;
          Q = face_quality(mesh.V, mesh.F);
        }
        return to_numpy(Q);
      }, py::arg("V"), py::arg("F"), "Q = 6·S/(√3·p·h) per face, as a float64 array of length m.");

  m.def("face_angle_extremes", [](py::handle V, py::handle F) {
        const Mesh mesh = to_mesh(V, F);
        validate_mesh(mesh);
        Eigen::MatrixXd A;
        {
          py::gil_scoped_release release;
          A = face_angle_extremes(mesh.V, mesh.F) * (180.0 / 3.14159265358979323846);
        }
        return to_numpy(A);
      }, py::arg("V"), py::arg("F"), "Smallest and largest angle of each face in degrees, as an m×2 array.");

  m.def("mesh_topology", [](py::handle F, long long num_vertices) {
        const Eigen::MatrixXi faces = to_index_matrix(F, "F", 3);
        if (num_vertices < 0) throw InputError("num_vertices must be >= 0");
        Topology t;
        {
          py::gil_scoped_release release;
          t = mesh_topology(faces, num_vertices);
        }
        py::dict d;
        d["edges"] = t.edges;
        d["boundary_edges"] = t.boundary_edges;
        d["nonmanifold_edges"] = t.nonmanifold_edges;
        d["nonmanifold_vertices"] = t.nonmanifold_vertices;
        d["unreferenced_vertices"] = t.unreferenced_vertices;
        d["boundary_loops"] = t.boundary_loops;
        d["components"] = t.components;
        d["orientable"] = t.orientable;
        d["genus"] = t.genus ? py::object(py::int_(*t.genus)) : py::object(py::none());
        return d;
      }, py::arg("F"), py::arg("num_vertices"), "Edge, boundary, component and genus counts of the faces F.");

  m.def("polygon_edges", [](py::handle corner_vertices, py::handle polygon_sizes, long long num_vertices) {
        // 32-bit indices (what Blender stores) are read in place; other integer types are converted.
        using Int32Array = py::array_t<int32_t, py::array::c_style | py::array::forcecast>;
        auto int32_array = [](py::handle values, const char* name) -> Int32Array {
          const py::array array = py::array::ensure(values);
          if (!array || array.ndim() != 1) throw InputError(std::string(name) + " must be a one-dimensional array");
          if ((array.dtype().kind() == 'i' || array.dtype().kind() == 'u') && array.itemsize() == 4)
            return Int32Array::ensure(array);
          const Eigen::MatrixXi copy = to_index_matrix(array.attr("reshape")(-1, 1), name, 1);
          Int32Array converted(copy.rows());
          std::copy(copy.data(), copy.data() + copy.size(), converted.mutable_data());
          return converted;
        };
        const Int32Array corners = int32_array(corner_vertices, "corner_vertices");
        const Int32Array sizes = int32_array(polygon_sizes, "polygon_sizes");
        PolygonEdges edges;
        {
          py::gil_scoped_release release;
          edges = polygon_edges(Eigen::Map<const Eigen::VectorXi>(corners.data(), corners.size()),
                                Eigen::Map<const Eigen::VectorXi>(sizes.data(), sizes.size()), num_vertices);
        }
        // The corner → edge map (a big array, one entry per corner) goes to numpy without a copy.
        auto* corner_edge = new Eigen::VectorXi(std::move(edges.corner_edge));
        const py::capsule owner(corner_edge, [](void* v) { delete static_cast<Eigen::VectorXi*>(v); });
        const py::array_t<int32_t> corner_edges(corner_edge->size(), corner_edge->data(), owner);
        return py::make_tuple(to_numpy(edges.E), corner_edges);
      }, py::arg("corner_vertices"), py::arg("polygon_sizes"), py::arg("num_vertices"), R"doc(
Edges of the polygons given by their corners' vertices, one polygon after the other, and the corner
count of each. Returns (edges, corner_edges): an (E, 2) int32 array of vertex pairs (smaller first,
sorted) and, per corner, the row of the edge to the next corner of its polygon, as Blender's mesh
edges and MeshLoop.edge_index want them.)doc");

  m.def("read_mesh", [](const std::string& path) {
        Mesh mesh;
        {
          py::gil_scoped_release release;
          mesh = read_mesh(path);
        }
        return py::make_tuple(to_numpy(mesh.V), to_numpy(mesh.F));
      }, py::arg("path"), "Read an OBJ, OFF or PLY file as (V, F), polygons triangulated.");

  m.def("write_mesh", [](const std::string& path, py::handle V, py::handle F, bool ascii) {
        const Mesh mesh = to_mesh(V, F);
        validate_mesh(mesh, no_faces_required());
        py::gil_scoped_release release;
        write_mesh(path, mesh, ascii);
      }, py::arg("path"), py::arg("V"), py::arg("F"), py::arg("ascii") = false,
      "Write (V, F) as OBJ, OFF or PLY (binary unless ascii=True), by the path's extension.");
}

}  // namespace tessa::python
