#include <fstream>

#include "cli.h"
#include "tessa/errors.h"
#include "tessa/pack.h"

namespace tessa::cli {
namespace {

struct PackArguments {
  std::string base, output;
  std::vector<std::string> objects;
  int count = 0, iterations = 0;
  double gap = 0;
  unsigned seed = 1;
};

// The arguments both commands share: the base or container, the objects, -o and the options.
void add_arguments(CLI::App* command, PackArguments& arguments, const char* base_name, const char* base_help) {
  command->add_option(base_name, arguments.base, base_help)->required();
  command->add_option("OBJECTS", arguments.objects, "Object meshes (.obj, .off, .ply)")->required();
  command->add_option("-o,--output", arguments.output, "Output JSON: instances (source index, 4×4 matrix)")->required();
  command->add_option("--count", arguments.count, "Exactly this many instances at the largest common scale "
                                                  "(default: as many as fit at full size)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--gap", arguments.gap, "Space between objects")->check(CLI::NonNegativeNumber);
  command->add_option("--seed", arguments.seed, "Random seed");
}

std::vector<Mesh> read_objects(const std::vector<std::string>& paths) {
  std::vector<Mesh> meshes;
  for (const std::string& path : paths) meshes.push_back(read_input_mesh(path));
  return meshes;
}

// OUT.json: {"instances": [{"source": i, "matrix": [[4×4 row-major]]}, ...], measure: x, "seconds": t}.
void write_result(const std::string& path, const PackResult& result, const char* measure) {
  nlohmann::ordered_json json;
  json["instances"] = nlohmann::ordered_json::array();
  for (const PackInstance& instance : result.instances) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int r = 0; r < 4; ++r)
      rows.push_back({instance.matrix(r, 0), instance.matrix(r, 1), instance.matrix(r, 2), instance.matrix(r, 3)});
    json["instances"].push_back({{"source", instance.source}, {"matrix", rows}});
  }
  json[measure] = result.coverage;
  json["seconds"] = result.seconds;
  std::ofstream out(path);
  if (!out) throw InputError("cannot write '" + path + "'");
  out << json.dump(2) << std::endl;
  if (!out) throw InputError("cannot write '" + path + "'");
  nlohmann::ordered_json summary;
  summary["instances"] = result.instances.size();
  summary["scale"] = result.scale;
  summary[measure] = result.coverage;
  summary["iterations"] = result.iterations;
  summary["seconds"] = result.seconds;
  print_json(summary);
}

}  // namespace

void add_pack_commands(CLI::App& app, Context& context) {
  auto surface = std::make_shared<PackArguments>();
  auto scale_range = std::make_shared<std::vector<double>>(std::vector<double>{0.8, 1.2});
  surface->iterations = SurfacePackingOptions{}.iterations;
  auto* pack_surface = app.add_subcommand("pack-surface", "Tile mosaic: pack tiles (outlines in their XY plane) on a surface");
  add_arguments(pack_surface, *surface, "BASE", "Base surface mesh");
  pack_surface->add_option("--scale-range", *scale_range, "Range of each tile's own scale factor")->expected(2);
  pack_surface->add_option("--iterations", surface->iterations, "Partition-and-fit iterations")->check(CLI::PositiveNumber);
  auto align = std::make_shared<bool>(false);
  pack_surface->add_flag("--align-to-curvature", *align,
                         "Turn the tiles' X axes along the direction of least curvature of the surface");
  pack_surface->callback([&context, surface, scale_range, align] {
    const Mesh base = read_input_mesh(surface->base);
    const std::vector<Mesh> tiles = read_objects(surface->objects);
    SurfacePackingOptions options;
    options.count = surface->count;
    options.gap = surface->gap;
    options.min_scale = (*scale_range)[0];
    options.max_scale = (*scale_range)[1];
    options.iterations = surface->iterations;
    options.align_to_curvature = *align;
    options.seed = surface->seed;
    options.threads = context.threads;
    write_result(surface->output, pack_on_surface(base, tiles, options, context.progress), "coverage");
  });

  auto volume = std::make_shared<PackArguments>();
  volume->iterations = ContainerPackingOptions{}.iterations;
  auto* pack_volume = app.add_subcommand("pack-volume", "Pack objects densely inside a closed container");
  add_arguments(pack_volume, *volume, "CONTAINER", "Closed container mesh");
  pack_volume->add_option("--iterations", volume->iterations, "Partition-and-fit iterations")->check(CLI::PositiveNumber);
  auto fixed_orientation = std::make_shared<bool>(false);
  pack_volume->add_flag("--no-rotate", *fixed_orientation, "Keep the objects' orientation (no 3D rotation)");
  pack_volume->callback([&context, volume, fixed_orientation] {
    const Mesh container = read_input_mesh(volume->base);
    const std::vector<Mesh> objects = read_objects(volume->objects);
    ContainerPackingOptions options;
    options.count = volume->count;
    options.gap = volume->gap;
    options.iterations = volume->iterations;
    options.rotate = !*fixed_orientation;
    options.seed = volume->seed;
    options.threads = context.threads;
    write_result(volume->output, pack_in_container(container, objects, options, context.progress), "density");
  });
}

}  // namespace tessa::cli
