// The stages of restricted-CVT remeshing, shared by the isotropic and the anisotropic remesher.
//
// Both remesh a surface embedded in R^D (D = 3: the surface itself; D = 6: positions and scaled
// normals, Lévy & Bonneel 2012): the embedding changes which seeds are near each other, and so the
// shape of the cells, while everything that keeps the output faithful — cleaning, the unit frame,
// sizing against the local feature size, seeds on boundaries and creases, projection onto the
// input, multinerve extraction and hole filling — happens on the 3D surface the same way for both.
// The embedding is given at the corners of the cleaned mesh's facets, its first three coordinates
// the positions, and interpolated linearly over them.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "tessa/cvt.h"
#include "tessa/errors.h"
#include "tessa/features.h"
#include "tessa/mesh.h"
#include "tessa/mesh_cleaning.h"
#include "tessa/progress.h"
#include "tessa/remesh.h"
#include "tessa/restricted_voronoi.h"
#include "tessa/surface_projection.h"
#include "tessa/topology.h"

namespace tessa::remesh_stages {

using Points3 = RestrictedVoronoiDiagram<3>::Points;

// Wall time of consecutive phases, appended to `seconds` as (name, seconds) when each ends.
class PhaseTimer {
 public:
  explicit PhaseTimer(std::vector<std::pair<std::string, double>>& seconds) : seconds_(seconds) {}
  void end(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    seconds_.emplace_back(name, std::chrono::duration<double>(now - start_).count());
    start_ = now;
  }

 private:
  std::vector<std::pair<std::string, double>>& seconds_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The input, validated and cleaned, in a frame centred on its bounding box and scaled to a unit
// diagonal, so that tolerances and optimiser scales mean the same on every input.
class Surface {
 public:
  // Throws InputError on what no remesher can work with (see remesh_isotropic).
  Surface(const Mesh& input, const RemeshOptions& options);
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;

  const Mesh& input;
  const CleanedMesh cleaned;
  const Eigen::RowVector3d center;
  const double scale;
  Mesh mesh;  // the cleaned mesh in the unit frame
  const Topology topology;
  const SurfaceProjection projection;

  // A mesh in the unit frame moved back to the input's.
  Mesh to_input_frame(Mesh m) const;
};

// A surface embedded in R^D: points whose first three coordinates are a vertex's position, and per
// facet of the cleaned mesh the points at its corners. A vertex has one point per side of a crease
// when what is embedded jumps there (normals); the seeds placed on it are then lifted to each.
struct Embedding {
  Eigen::MatrixXd points;
  Eigen::MatrixXi F;
  std::vector<int> vertex;  // per point, its vertex of the cleaned mesh
};

// Whether a remeshed surface has the cleaned input's components, boundary loops and genus.
bool same_topology(const Topology& input, const Mesh& remeshed);

// What require_faces throws: the seeds' restricted Delaunay triangulation has no face at all.
struct TooFewVertices : InputError {
  TooFewVertices(long long seeds);
  long long seeds;
};

// Seeds too sparse for a thin part or a handle break the surface apart or close the handle: the
// restricted Delaunay triangulation has the input's topology only when the cells are dense enough
// (the closed ball property, Edelsbrunner & Shah, "Triangulating topological spaces", 1997). Runs
// remesh(options) and, while the result's topology differs from the input's (remesh sets
// topology_kept, comparing with the cleaned input) or there is no result for too few vertices,
// again with twice the vertices: at most kMaxRefinements times, and no further than twice the
// input's vertex count, where more seeds no longer resolve anything the input has. Counts the
// doublings in the result.
constexpr int kMaxRefinements = 3;
template <class Options, class Remesh>
RemeshResult keeping_topology(const Mesh& input, Options options, Remesh&& remesh) {
  for (int refinement = 0;; ++refinement) {
    long long vertices = options.vertices;
    const bool last = refinement == kMaxRefinements;
    try {
      RemeshResult result = remesh(options);
      result.refinements = refinement;
      vertices = std::max<long long>(vertices, result.mesh.V.rows());
      if (result.topology_kept || last || vertices > input.V.rows()) return result;
    } catch (const TooFewVertices& e) {
      vertices = std::max(vertices, e.seeds);
      if (last || vertices > input.V.rows()) throw;
    }
    options.vertices = 2 * vertices;
  }
}

// The surface itself (D = 3).
Embedding positions(const Surface& surface);

// The boundaries and creases of the surface (the caller's sharp edges included), with corners
// found at `resolution`.
FeatureCurves surface_features(const Surface& surface, const RemeshOptions& options, double resolution);

// Per point of the embedding, the density of its vertex.
Eigen::VectorXd embedded_density(const Embedding& embedding, const Eigen::VectorXd& density);

// Edge lengths, density and the fixed seeds on boundaries and creases.
struct Sizing {
  Eigen::VectorXd density;     // per vertex of the cleaned mesh
  Eigen::VectorXd facet_area;  // per facet, its area in the embedding
  long long target = 0;        // seeds in all
  double edge_length = 0;      // at density 1, in the embedding
  FeatureSeeds features;
};

// Uniform edge length from the target count over the embedded area, the density (feature size,
// curvature adaptivity, the caller's weights), the count when an edge length is asked for instead,
// and the feature seeds (`whole_creases`: see feature_seeds).
Sizing plan_sizing(const Surface& surface, const Embedding& embedding, const RemeshOptions& options,
                   bool whole_creases);

// Seeds on the surface: the feature seeds first (fixed), then free ones sampled with density.
struct Seeds {
  Points3 points;
  std::vector<int> facet;    // facet of the cleaned mesh each seed was last projected to (-1: none)
  std::vector<char> fixed;
  Eigen::Index fixed_count = 0;
  // Further lifts of fixed seeds that the embedding splits (one per further side of a crease): seeds
  // of the diagram after the others, each standing for seed lifted_from[k].
  std::vector<int> lifted_from;
};
// `spread`: thinned out of 4 times as many random points by sample elimination
// (sample_elimination.h), at the spacing of the density, measured on the surface (so for an
// embedding that is the surface itself).
Seeds initial_seeds(const Surface& surface, const Sizing& sizing, unsigned seed, bool spread);

// Lloyd, then L-BFGS on `energy` (empty: the CVT energy) in the embedding, the free seeds projected
// back onto the surface after each Lloyd step (and at the end, when `project`); then the free seeds
// that landed on a feature curve are dropped and `rvd` holds the final seeds (and the further lifts
// after them).
template <int D>
void optimise_seeds(RestrictedVoronoiDiagram<D>& rvd, const Surface& surface, const Embedding& embedding,
                    const Sizing& sizing, const RemeshOptions& options, Seeds& seeds, RemeshResult& result,
                    Progress& progress, const SeedEnergy<D>& energy = {});

// The extracted mesh (unit frame) and what later stages need to know about its vertices.
struct Extracted {
  Mesh mesh;
  std::vector<int> vertex_facet;   // per vertex, a facet hint for projections (-1: none)
  std::vector<int> vertex_of_seed; // per seed, its main vertex (-1: none)
  std::vector<std::pair<int, int>> feature_edges;
  std::unordered_set<uint64_t> locked;  // edge keys of feature edges
  // Free boundaries only: per vertex, whether it lies on a loop that stands for the input's boundary.
  std::vector<char> free_boundary;
  bool is_locked(int a, int b) const;
};

// Throws InputError when the seeds made no face at all (too few for the surface).
void require_faces(const Eigen::MatrixXi& F, Eigen::Index seeds);

// Per vertex of the extracted mesh, whether it stands for a fixed seed (a corner or a feature seed)
// or lies on a free boundary.
std::vector<char> fixed_vertices(const Extracted& extracted, const Seeds& seeds);

// Projection of a new position of vertex v onto the surface, near where v last was (its facet hint
// is updated).
std::function<Eigen::Vector3d(int, const Eigen::Vector3d&)> vertex_projection(const Surface& surface, Extracted& extracted);

// The restricted Delaunay triangulation of the seeds in `rvd`, the further lifts of a seed merged
// into its vertex, made manifold, its boundary gaps closed and its feature edges recovered. A free
// seed whose cell crosses a crease (in pieces, within half an edge of it) is first moved off it, in
// `seeds` and `rvd`.
template <int D>
Extracted extract_mesh(RestrictedVoronoiDiagram<D>& rvd, const Surface& surface, const Embedding& embedding,
                       const Sizing& sizing, Seeds& seeds, const RemeshOptions& options, Progress& progress);

// The stages every remesher runs in its embedding, each timed: sizing ("setup"), initial seeds and
// the restricted Voronoi diagram ("sampling"), Lloyd and L-BFGS on energy_of(sizing) (empty: the
// CVT energy; "cvt") and the restricted Delaunay extraction ("extraction"). Fills `sizing` and
// `seeds`. The anisotropic remeshers keep every crease whole (`whole_creases`, see feature_seeds):
// the 6D lift is split along the creases (the camel head's lift lost its topology without), and
// Lp-CVT has been measured with whole creases only.
template <int D>
Extracted optimised_dual(const Surface& surface, const Embedding& embedding, const RemeshOptions& options,
                         bool whole_creases, const std::function<SeedEnergy<D>(const Sizing&)>& energy_of,
                         Sizing& sizing, Seeds& seeds, RemeshResult& result, PhaseTimer& timer, Progress& progress);

extern template void optimise_seeds<3>(RestrictedVoronoiDiagram<3>&, const Surface&, const Embedding&,
                                       const Sizing&, const RemeshOptions&, Seeds&, RemeshResult&, Progress&,
                                       const SeedEnergy<3>&);
extern template void optimise_seeds<6>(RestrictedVoronoiDiagram<6>&, const Surface&, const Embedding&,
                                       const Sizing&, const RemeshOptions&, Seeds&, RemeshResult&, Progress&,
                                       const SeedEnergy<6>&);
extern template Extracted extract_mesh<3>(RestrictedVoronoiDiagram<3>&, const Surface&, const Embedding&,
                                          const Sizing&, Seeds&, const RemeshOptions&, Progress&);
extern template Extracted extract_mesh<6>(RestrictedVoronoiDiagram<6>&, const Surface&, const Embedding&,
                                          const Sizing&, Seeds&, const RemeshOptions&, Progress&);
extern template Extracted optimised_dual<3>(const Surface&, const Embedding&, const RemeshOptions&, bool,
                                            const std::function<SeedEnergy<3>(const Sizing&)>&, Sizing&, Seeds&,
                                            RemeshResult&, PhaseTimer&, Progress&);
extern template Extracted optimised_dual<6>(const Surface&, const Embedding&, const RemeshOptions&, bool,
                                            const std::function<SeedEnergy<6>(const Sizing&)>&, Sizing&, Seeds&,
                                            RemeshResult&, PhaseTimer&, Progress&);

}  // namespace tessa::remesh_stages
