#include "tessa/remesh.h"

#include <tbb/parallel_for.h>

#include <functional>
#include <vector>

#include "remesh_stages.h"
#include "tessa/ccdm.h"
#include "tessa/mesh_cleaning.h"
#include "tessa/parallel.h"
#include "tessa/quality_smoothing.h"
#include "tessa/small_angle_repair.h"
#include "tessa/surface_fitting.h"

namespace tessa {
namespace {

// The repair of the last small angles may move the surface by this fraction of an edge.
constexpr double kRepairDistance = 0.05;

// The fixed vertices on a feature edge of F. The others stand for seeds of curves the extraction
// could not keep (pieces shorter than an edge): they hold nothing in place.
std::vector<char> pinned_to_features(const Eigen::MatrixXi& F, const std::vector<char>& fixed,
                                     const std::function<bool(int, int)>& locked) {
  std::vector<char> pinned(fixed.size(), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (fixed[a] && fixed[b] && locked(a, b)) pinned[a] = pinned[b] = 1;
    }
  return pinned;
}

RemeshResult remesh_isotropic_once(const Mesh& input, const IsotropicOptions& options, Progress& progress) {
  using namespace remesh_stages;
  return with_threads(options.threads, [&] {
    RemeshResult result;
    PhaseTimer timer(result.seconds);
    const Surface surface(input, options);
    const Mesh& mesh = surface.mesh;
    Sizing sizing;
    Seeds seeds;
    Extracted extracted =
        optimised_dual<3>(surface, positions(surface), options, false, {}, sizing, seeds, result, timer, progress);

    Mesh& out = extracted.mesh;
    std::vector<int>& vertex_facet = extracted.vertex_facet;
    if (options.smoothing > 0) {
      std::vector<char> fixed_vertex = fixed_vertices(extracted, seeds);
      Eigen::VectorXd vertex_density(out.V.rows());
      tbb::parallel_for(Eigen::Index(0), out.V.rows(), [&](Eigen::Index v) {
        const ClosestPoint::Hit hit = surface.projection(out.V.row(v).transpose(), vertex_facet[size_t(v)]);
        vertex_facet[size_t(v)] = hit.facet;
        vertex_density[v] = 0;
        for (int k = 0; k < 3; ++k) vertex_density[v] += hit.barycentric[k] * sizing.density[mesh.F(hit.facet, k)];
      });
      const auto project_vertex = vertex_projection(surface, extracted);
      auto locked = [&](int a, int b) { return extracted.is_locked(a, b); };
      CcdmOptions ccdm;
      ccdm.iterations = options.smoothing;
      {
        auto phase = progress.phase(0.95, 0.97);
        centroidal_delaunay_smoothing(out.V, out.F, fixed_vertex, locked, project_vertex, vertex_density, ccdm, progress);
      }
      timer.end("smoothing");
      {
        auto phase = progress.phase(0.97, 0.99);
        quality_smoothing(out.V, out.F, fixed_vertex, project_vertex, QualitySmoothingOptions(), progress);
      }
      timer.end("quality");
      SmallAngleOptions repair;
      repair.max_distance = kRepairDistance * sizing.edge_length;
      std::vector<char> pinned = pinned_to_features(out.F, fixed_vertex, locked);
      {
        auto phase = progress.phase(0.99, 1.0);
        repair_small_angles(out.V, out.F, pinned, locked, project_vertex, repair, progress);
      }
      timer.end("repair");
    }
    if (options.fit) {
      fit_to_surface(out.V, out.F, mesh.V, mesh.F, [&](int a, int b) { return extracted.is_locked(a, b); },
                     vertex_projection(surface, extracted), SurfaceFitOptions(), progress);
      timer.end("fitting");
    }
    result.mesh = surface.to_input_frame(clean_mesh(out).mesh);
    result.topology_kept = same_topology(surface.topology, result.mesh);
    timer.end("cleaning");
    progress.report(1.0);
    return result;
  });
}

}  // namespace

RemeshResult remesh_isotropic(const Mesh& input, const IsotropicOptions& options, Progress& progress) {
  return remesh_stages::keeping_topology(
      input, options, [&](const IsotropicOptions& attempt) { return remesh_isotropic_once(input, attempt, progress); });
}

}  // namespace tessa
