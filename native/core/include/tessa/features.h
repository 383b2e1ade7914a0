// Sharp features of a surface at a given resolution: creases, boundaries and corners, and the seeds
// a remesher puts on them.
//
// Crease edges are those whose faces bend by more than the feature angle, plus edges the caller
// marks; boundary edges join them when boundaries are kept. Corners are the vertices where feature
// curves end, meet, or turn by more than the feature angle measured at the target resolution (over
// arcs of half an edge length on each side), so that a jagged scanned boundary does not sprout a
// corner at every vertex. Feature curves then receive a 1D centroidal Voronoi tessellation of seeds
// (Du, Faber, Gunzburger 1999 in one dimension) between fixed corners, with a spacing that follows
// the 2D density like the surface seeds do.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace tessa {

struct FeatureCurves {
  std::vector<std::vector<int>> chains;  // vertex sequences between corners (or closed loops)
  std::vector<char> closed;              // chain k is a loop (first vertex not repeated)
  std::vector<char> boundary;            // chain k runs along a boundary of the surface
  std::vector<int> corners;              // vertices that stay fixed
  // Chain k's sheet: its faces' class when faces sharing a manifold edge are joined. Curves on
  // different sheets (a part nested in a socket of another) keep their seeds however close they run.
  std::vector<int> sheet;
};

struct FeatureOptions {
  double feature_angle_deg = 45;  // >= 180: no creases
  bool boundaries = true;
  double resolution = 0;          // target edge length; 0: corners from single edges
};

// `sharp_edges` (k×2 vertex pairs) are further creases; pairs that are not edges of F are ignored.
// F's faces have three distinct vertices (a cleaned mesh, mesh_cleaning.h).
FeatureCurves detect_features(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixX2i& sharp_edges,
                              const FeatureOptions& options);

struct FeatureSeeds {
  Eigen::MatrixXd points;               // seeds on the feature curves, corners included
  std::vector<std::pair<int, int>> edges;  // consecutive seeds along a curve: edges the output must have
  std::vector<char> boundary_edge;         // per edge: it runs along a boundary
};

// Seeds along every chain, spaced by `edge_length` · density^(-1/4) (density per vertex; empty:
// uniform), the corners among them once each. Of seeds on one sheet closer than 0.7 of their
// spacing, one stays: a corner of a boundary, else a boundary seed, else another corner (on the
// sheet of its chains), else a crease seed. Two boundary chains that meet at a corner giving way
// are seeded as one chain through it. The edges join consecutive seeds of a chain, across
// dropped ones too, except on a crease shorter than five edges whose network (the creases joined
// at their corners) is shorter than fifty, unless `whole_creases`: there a dropped seed leaves a
// gap, since an edge across it, twice as long as its neighbours, would pin thin triangles (and
// free seeds follow such a crease as well). A remesher whose embedding is split along the creases
// needs them whole.
FeatureSeeds feature_seeds(const Eigen::MatrixXd& V, const FeatureCurves& curves, const Eigen::VectorXd& density,
                           double edge_length, bool whole_creases = true);

}  // namespace tessa
