// Quad-dominant meshes from triangle meshes: pairs of triangles sharing an edge merged into quads.
//
// Each interior edge whose two triangles make a convex, nearly flat quad close to a square is a
// candidate, scored by the largest deviation of the quad's corner angles from 90° and by how far
// its sides turn away from the nearest direction of a cross field (the principal directions, which
// the edges of a good quad mesh follow; Lévy & Liu, "Lp centroidal Voronoi tessellation and its
// applications", SIGGRAPH 2010). Candidates are taken greedily, best first, each triangle joining
// one quad at most: a maximum-weight matching within a factor of two of the optimum that
// Remacle et al.'s Blossom-Quad (2012) computes exactly.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace tessa {

struct QuadDominantOptions {
  double max_angle_deviation = 30;  // degrees: a quad's corner angles stay within 90° ± this
  double max_bend = 30;             // degrees between the two triangles' normals (creases stay edges)
  double alignment_weight = 0.5;    // weight of the cross-field term against the angle term
};

struct QuadDominantFaces {
  Eigen::VectorXi corner_vertices;  // the polygons one after the other, each counter-clockwise
  Eigen::VectorXi polygon_sizes;    // 4 for quads, 3 for the triangles left
  long long quads = 0, triangles = 0;
  double quad_area_fraction = 0;    // area of the quads over the whole area
  double max_angle_deviation = 0;   // degrees, over the quads' corners
};

// V n×3, F m×3 an oriented triangle mesh. `directions` n×3: per vertex a tangent direction of the
// cross field (either of the two it stands for), its length the confidence in [0, 1]; empty: no
// preferred direction. Quads are listed where their first triangle was, triangles likewise.
QuadDominantFaces pair_triangles(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd& directions,
                                 const QuadDominantOptions& options = {});

// Moves each vertex that is not `fixed` toward the area-weighted mean of the centroids of the
// polygons around it, within its tangent plane, then `project`s it back onto the surface,
// `iterations` times: the relaxation of quad-mesh generators (Jakob et al., "Instant field-aligned
// meshes", 2015), which turns a pairing's near-squares into squares as the polygon edges pull
// evenly. Vertices on the border stay, and so does a vertex where the polygons around it bend away
// from its normal by more than `max_bend` degrees (the tip of a horn), as the mean would pull the
// mesh off the tip. Each iteration moves every vertex at once from the previous positions.
void smooth_polygons(Eigen::MatrixXd& V, const QuadDominantFaces& polygons, const std::vector<char>& fixed,
                     const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project, int iterations,
                     double max_bend);

}  // namespace tessa
