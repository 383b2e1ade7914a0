#include <cstdio>

#include "cli.h"
#include "tessa/io.h"
#include "tessa/remesh.h"

namespace tessa::cli {

void add_remesh_command(CLI::App& app, Context& context) {
  auto* command = app.add_subcommand(
      "remesh", "Remesh into near-equilateral (or, with --anisotropy, curvature-aligned) triangles; prints the quality report of OUT against IN");
  struct Arguments {
    std::string input, output;
    IsotropicOptions options;
    double anisotropy = 0;
    int lp = 0;
    bool quads = false;
    double quad_angle = 30;
    std::string field;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("IN", args->input, "Input mesh (.obj, .off, .ply)")->required()->check(CLI::ExistingFile);
  command->add_option("OUT", args->output, "Output mesh (.obj, .off, .ply)")->required();
  auto* vertices = command->add_option("--vertices", args->options.vertices, "Target vertex count")->check(CLI::PositiveNumber);
  auto* edge = command->add_option("--edge-length", args->options.edge_length, "Target edge length, instead of --vertices")
                   ->check(CLI::PositiveNumber);
  vertices->excludes(edge);
  command->add_option("--lloyd", args->options.lloyd, "Lloyd iterations")->default_val(5)->check(CLI::NonNegativeNumber);
  command->add_option("--lbfgs", args->options.lbfgs, "L-BFGS iterations")->default_val(30)->check(CLI::NonNegativeNumber);
  command->add_option("--adaptivity", args->options.adaptivity, "0: uniform; up to 1: finer where the surface bends")
      ->default_val(0.0)->check(CLI::Range(0.0, 1.0));
  command->add_option("--feature-angle", args->options.feature_angle, "Keep edges bending more than this (degrees) as creases")
      ->default_val(45.0)->check(CLI::Range(0.0, 180.0));
  auto* smoothing =
      command->add_option("--smoothing", args->options.smoothing, "Centroidal Delaunay smoothing iterations after extraction, then moves that raise triangle quality (0: neither)")
          ->default_val(10)->check(CLI::NonNegativeNumber);
  auto* anisotropy = command
      ->add_option("--anisotropy", args->anisotropy,
                   "Anisotropic remeshing in the 6D normal embedding with this strength (typically 0.02 to 0.1; 0: isotropic)")
      ->default_val(0.0)->check(CLI::Range(0.0, 1.0))->excludes(smoothing);
  auto* lp = command->add_option("--lp", args->lp,
                                 "Lp-CVT with this even exponent (2 to 8; 6 for quads) instead of the 6D embedding (with --anisotropy)")
                ->default_val(0)->needs(anisotropy);
  command->add_option("--field", args->field,
                      "Directions for Lp-CVT to follow instead of the curvature: a .xyz or .txt file, one line 'x y z' "
                      "per triangle of IN (0 0 0: no preference; with --lp)")
      ->check(CLI::ExistingFile)->needs(lp);
  auto* quads = command->add_flag("--quads", args->quads,
                                  "Quad-dominant output: pairs of triangles merged into quads along the curvature (with --anisotropy)")
                   ->needs(anisotropy);
  command->add_option("--quad-angle", args->quad_angle, "Largest deviation of a quad's corners from 90° (degrees; with --quads)")
      ->default_val(30.0)->check(CLI::Range(0.0, 90.0))->needs(quads);
  command->add_option("--seed", args->options.seed, "Random seed of the initial sampling")->default_val(1);
  command->add_flag("!--free-boundary", args->options.preserve_boundary, "Do not keep the boundary loops exactly");
  command->add_flag("!--no-fit", args->options.fit,
                    "Keep the vertices on the input surface, instead of fitting the mesh to it on both sides");
  command->add_option("--threads", context.threads, "Worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
  command->callback([&context, args] {
    if (args->options.vertices == 0 && args->options.edge_length == 0)
      throw CLI::RequiredError("--vertices or --edge-length");
    const Mesh input = read_input_mesh(args->input);
    args->options.threads = context.threads;
    RemeshResult result;
    {
      auto phase = context.progress.phase(0.0, 0.9);
      if (args->anisotropy > 0 || args->lp != 0 || args->quads) {
        AnisotropicOptions anisotropic;
        static_cast<RemeshOptions&>(anisotropic) = args->options;
        anisotropic.anisotropy = args->anisotropy;
        anisotropic.lp = args->lp;
        anisotropic.quads = args->quads;
        anisotropic.quad_options.max_angle_deviation = args->quad_angle;
        if (!args->field.empty()) anisotropic.field = read_points(args->field).P;
        result = remesh_anisotropic(input, anisotropic, context.progress);
      } else {
        result = remesh_isotropic(input, args->options, context.progress);
      }
    }
    if (result.refinements > 0)
      std::fprintf(stderr, "tessa remesh: %lld vertices (%d doubling%s of the count) to keep the input's topology\n",
                   (long long)result.mesh.V.rows(), result.refinements, result.refinements > 1 ? "s" : "");
    // The 6D lift stretches the cells most where the normals turn fast, as around small holes of a
    // coarse input: there a weaker lift keeps the topology at the same count.
    if (!result.topology_kept)
      std::fprintf(stderr, "tessa remesh: the result's topology differs from the input's; ask for more vertices%s\n",
                   args->anisotropy > 0 && args->lp == 0 ? " or a lower --anisotropy" : "");
    const QuadDominantFaces& polygons = result.polygons;
    if (args->quads)
      write_polygon_mesh(args->output, result.mesh.V, polygons.corner_vertices, polygons.polygon_sizes);
    else
      write_mesh(args->output, result.mesh);
    auto phase = context.progress.phase(0.9, 1.0);
    QualityOptions quality;
    quality.threads = context.threads;
    nlohmann::ordered_json report = report_json(quality_report(result.mesh, &input, quality, context.progress));
    if (args->quads) {
      report["quads"] = polygons.quads;
      report["quad_triangles"] = polygons.triangles;
      report["quad_area_pct"] = 100 * polygons.quad_area_fraction;
      report["quad_max_angle_deviation_deg"] = polygons.max_angle_deviation;
    }
    print_json(report);
  });
}

}  // namespace tessa::cli
