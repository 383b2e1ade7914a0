// Isotropic surface remeshing by restricted centroidal Voronoi tessellation.
//
// Seeds sampled on the input are optimised into a CVT restricted to the surface (Lloyd, then
// L-BFGS), and the restricted Delaunay triangulation of the result is the new mesh (Yan, Lévy, Liu,
// Sun, Wang, "Isotropic remeshing with fast and exact computation of restricted Voronoi diagram",
// SGP 2009). Boundaries and creases first get their own 1D CVT of seeds, which stay fixed, so that
// the output keeps them exactly; corners stay where they are. A few iterations of constrained
// centroidal Delaunay mesh optimisation (Chen, Cao, Wang, "Isotropic surface remeshing using
// constrained centroidal Delaunay mesh", CGF 2012) then remove the last obtuse triangles left at the
// junctions of the Voronoi pattern, and local flips, collapses, moves and splits (small_angle_repair.h)
// the last triangles with an angle below 30° or a quality below 0.5, where the creases leave room.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tessa/mesh.h"
#include "tessa/progress.h"
#include "tessa/quad_dominant.h"

namespace tessa {

// What the isotropic and the anisotropic remesher share: the target, the optimisation, features.
struct RemeshOptions {
  long long vertices = 0;      // target vertex count; 0: derived from edge_length
  double edge_length = 0;      // target edge length in the mesh's units, used when vertices is 0
  int lloyd = 5;               // Lloyd iterations
  int lbfgs = 30;              // L-BFGS iterations
  double adaptivity = 0;       // 0: uniform; up to 1: smaller triangles where curvature is high
  double feature_angle = 45;   // degrees; edges whose faces bend more are creases (>= 180: none)
  Eigen::MatrixX2i sharp_edges;  // further crease edges (vertex pairs), e.g. edges marked sharp
  bool preserve_boundary = true;
  bool project = true;         // put the output vertices on the input surface
  // Then fit the input in least squares (surface_fitting.h): the vertices leave the surface by up to
  // about half the chordal error, so that the mesh lies on both sides of it, not inside its convex
  // parts; false keeps them on it.
  bool fit = true;
  unsigned seed = 1;           // random seed of the initial sampling
  int threads = 0;             // 0: all cores
};

struct IsotropicOptions : RemeshOptions {
  // Constrained centroidal Delaunay iterations after extraction (ccdm.h), then the quality
  // smoothing (quality_smoothing.h); 0: neither.
  int smoothing = 10;
};

struct RemeshResult {
  Mesh mesh;
  long long feature_vertices = 0;     // vertices on boundaries and creases
  int lloyd_iterations = 0, lbfgs_iterations = 0, rvd_evaluations = 0;
  std::vector<std::pair<std::string, double>> seconds;  // wall time per phase
  // Times the vertex count was doubled because the result had not the input's topology (too few
  // vertices for a thin part or a handle), and whether it has it in the end.
  int refinements = 0;
  bool topology_kept = true;
  // Quad-dominant output only: the faces of `mesh` paired into quads, over the same vertices.
  QuadDominantFaces polygons;
};

struct AnisotropicOptions : RemeshOptions {
  // s: the surface is remeshed as embedded in 6D, (x, s·D·n(x)) with D the bounding-box diagonal
  // and n the normal; larger s stretches triangles more along the directions of least curvature and
  // packs more of them where the surface bends. 0 leaves the embedding flat (isotropic cells); at
  // most 1. Typical values: 0.02 to 0.1.
  double anisotropy = 0.04;
  // Radius of the curvature fit that gives the normals; 0: the target edge length.
  double curvature_radius = 0;
  // Edge flips after extraction that bring the mesh closer to the surface (fitting_flips.h); not
  // with quads, whose pairing needs the dual's own triangles.
  bool fitting_flips = true;
  // 0: the normal embedding above. An even p from 2 to 8: Lp-CVT in 3D instead (Lévy & Liu 2010),
  // with the metric of each facet from a smooth cross field of the principal directions, scaled
  // along them as the normal embedding of strength `anisotropy` would; for larger p the cells tend
  // to squares aligned with the field. Typical for quad-dominant output: 6 with anisotropy 0 (square
  // cells; stretched ones pair into fewer quads).
  int lp = 0;
  // With lp: empty, or one direction per input face (m×3; zero rows: no preference) that the cells
  // and quads follow instead of the principal directions, e.g. a user's painted flow.
  Eigen::MatrixXd field;
  // Quad-dominant output: triangles paired into quads aligned with the principal directions.
  bool quads = false;
  QuadDominantOptions quad_options;
};

// Requires a triangle mesh without non-manifold edges; degenerate faces, duplicate vertices and
// unreferenced vertices are cleaned up first. Per-vertex weights, when given, are a density: the
// output's edge length scales with weight^(-1/4).
RemeshResult remesh_isotropic(const Mesh& input, const IsotropicOptions& options, Progress& progress);

// The same restricted CVT run in the 6D normal embedding (Lévy & Bonneel, "Variational anisotropic
// surface meshing with Voronoi parallel linear enumeration", IMR 2012): with the same requirements,
// guarantees on topology, boundaries and creases, and the same target count, the vertices follow
// the curvature. Normals come from the smoothed curvature field (curvature.h), so scan noise does
// not scatter the cells. No isotropic smoothing follows, as it would undo the anisotropy. With `lp`,
// the seeds minimise the Lp-CVT energy on the surface in 3D instead (lp_cvt.h).
RemeshResult remesh_anisotropic(const Mesh& input, const AnisotropicOptions& options, Progress& progress);

}  // namespace tessa
