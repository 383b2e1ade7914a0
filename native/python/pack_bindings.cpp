// Bindings of the packing area: tile mosaics on a surface and objects in a container.
#include <pybind11/stl.h>

#include <string>

#include "bindings.h"
#include "bridge.h"
#include "tessa/errors.h"
#include "tessa/pack.h"

namespace tessa::python {
namespace {

std::vector<Mesh> meshes_from(py::handle sequence, const char* what) {
  if (!py::isinstance<py::sequence>(sequence) || py::isinstance<py::str>(sequence))
    throw InputError(std::string(what) + " must be a sequence of (V, F) pairs");
  std::vector<Mesh> meshes;
  for (py::handle item : py::reinterpret_borrow<py::sequence>(sequence)) {
    if (!py::isinstance<py::sequence>(item) || py::len(item) != 2)
      throw InputError(std::string(what) + " must be a sequence of (V, F) pairs");
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(item);
    const std::string name = std::string(what) + "[" + std::to_string(meshes.size()) + "]";
    meshes.push_back(Mesh{to_matrix(pair[0], (name + " V").c_str(), 3), to_index_matrix(pair[1], (name + " F").c_str(), 3), {}});
  }
  return meshes;
}

// sources (n,) int32, matrices (n, 4, 4) float64 and the statistics; `measure` names coverage or density.
py::dict result_dict(const PackResult& result, const char* measure) {
  const py::ssize_t n = py::ssize_t(result.instances.size());
  py::array_t<int32_t> sources(n);
  py::array_t<double> matrices({n, py::ssize_t(4), py::ssize_t(4)});
  auto s = sources.mutable_unchecked<1>();
  auto m = matrices.mutable_unchecked<3>();
  for (py::ssize_t k = 0; k < n; ++k) {
    s(k) = result.instances[size_t(k)].source;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(k, r, c) = result.instances[size_t(k)].matrix(r, c);
  }
  py::dict out;
  out["sources"] = sources;
  out["matrices"] = matrices;
  out["scale"] = result.scale;
  out[measure] = result.coverage;
  out["iterations"] = result.iterations;
  out["seconds"] = result.seconds;
  return out;
}

// The core's layout callback for a Python `preview(layout)`, called with the GIL held and the layout
// as result_dict gives it; an exception in `preview` ends the packing with that exception. Holds a
// reference, so that copies of the callback never copy the Python object without the GIL.
LayoutCallback layout_callback(const py::object& preview, const char* measure) {
  if (preview.is_none()) return {};
  return [&preview, measure](const PackResult& layout) {
    py::gil_scoped_acquire gil;
    preview(result_dict(layout, measure));
  };
}

}  // namespace

void bind_pack(py::module_& m) {
  m.def(
      "pack_on_surface",
      [](py::handle V, py::handle F, py::handle tiles, int count, double gap, std::pair<double, double> scale_range,
         int iterations, py::object directions, bool align_to_curvature, unsigned seed, int threads,
         py::object preview, py::object progress) {
        const Mesh base = to_mesh(V, F);
        const std::vector<Mesh> meshes = meshes_from(tiles, "tiles");
        SurfacePackingOptions options;
        options.count = count;
        options.gap = gap;
        std::tie(options.min_scale, options.max_scale) = scale_range;
        options.iterations = iterations;
        if (!directions.is_none()) options.directions = to_matrix(directions, "directions", 3);
        options.align_to_curvature = align_to_curvature;
        options.on_layout = layout_callback(preview, "coverage");
        options.seed = seed;
        options.threads = threads;
        const PackResult result = run_released(std::move(progress), [&](Progress& p) {
          return pack_on_surface(base, meshes, options, p);
        });
        return result_dict(result, "coverage");
      },
      py::arg("V"), py::arg("F"), py::arg("tiles"), py::kw_only(), py::arg("count") = 0, py::arg("gap") = 0.0,
      py::arg("scale_range") = std::make_pair(0.8, 1.2), py::arg("iterations") = 40, py::arg("directions") = py::none(),
      py::arg("align_to_curvature") = false, py::arg("seed") = 1, py::arg("threads") = 0, py::arg("preview") = py::none(),
      py::arg("progress") = py::none(),
      R"doc(
Tile mosaic on the surface (V, F): tiles are (V, F) pairs whose footprint is their outline in their
local XY plane. Without ``count``, as many tiles as fit, each at a scale within ``scale_range``;
with it, exactly ``count`` tiles (tile k is ``tiles[k % len(tiles)]``) at the largest common scale
times each one's factor within the range. ``directions`` (one 3D vector per base vertex) turns the
tiles' X axes along a field; without it, ``align_to_curvature`` turns them along the direction of
least curvature wherever the surface bends more one way than the other. ``preview``, a callable, is
called with the current layout (a dict as below; iterations and seconds 0) after each
iteration, on the packing's thread.

Returns a dict: sources (n,) int32 tile indices, matrices (n, 4, 4) float64 object-to-world
matrices, scale (the common scale; 1 without a count), coverage (tile area / surface area),
iterations, seconds.)doc");

  m.def(
      "pack_in_container",
      [](py::handle V, py::handle F, py::handle objects, int count, double gap, int iterations, bool rotate,
         unsigned seed, int threads, py::object preview, py::object progress) {
        const Mesh container = to_mesh(V, F);
        const std::vector<Mesh> meshes = meshes_from(objects, "objects");
        ContainerPackingOptions options;
        options.count = count;
        options.gap = gap;
        options.iterations = iterations;
        options.rotate = rotate;
        options.on_layout = layout_callback(preview, "density");
        options.seed = seed;
        options.threads = threads;
        const PackResult result = run_released(std::move(progress), [&](Progress& p) {
          return pack_in_container(container, meshes, options, p);
        });
        return result_dict(result, "density");
      },
      py::arg("V"), py::arg("F"), py::arg("objects"), py::kw_only(), py::arg("count") = 0, py::arg("gap") = 0.0,
      py::arg("iterations") = 150, py::arg("rotate") = true, py::arg("seed") = 1, py::arg("threads") = 0,
      py::arg("preview") = py::none(), py::arg("progress") = py::none(),
      R"doc(
Dense packing of objects ((V, F) pairs) in the closed container (V, F). Without ``count``, as many
as fit at full size; with it, exactly ``count`` (object k is ``objects[k % len(objects)]``) at the
largest common scale. ``rotate=False`` keeps the objects' orientation. ``preview`` as for
pack_on_surface.

Returns a dict: sources (n,) int32, matrices (n, 4, 4) float64 object-to-world matrices, scale,
density (object volume / container volume), iterations, seconds.)doc");
}

}  // namespace tessa::python
