// The restricted Delaunay triangulation: the dual of a restricted Voronoi diagram, as a mesh.
//
// A triangle (i, j, k) joins three seeds whose restricted cells meet at a Voronoi vertex on the
// surface. A seed whose restricted cell falls apart into several pieces (a thin part, a cell that
// wraps around a fold) gives one output vertex per piece, as in geogram's "multinerve" RDT, so that
// the output follows the surface's topology instead of pinching it (Edelsbrunner & Shah 1997: the
// RDT is homeomorphic to the surface when every restricted cell is a disc). Triangles are oriented
// like the facets they lie on.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "tessa/restricted_voronoi.h"

namespace tessa {

struct RestrictedDelaunay {
  Eigen::MatrixXi F;          // triangles over the output vertices
  std::vector<int> seed;      // per output vertex, the seed it stands for
  Eigen::MatrixXd centroid;   // per output vertex, the centroid of its piece of the restricted cell
  Eigen::VectorXd area;       // per output vertex, the area of that piece
  // Per seed, the output vertex that stands for the seed itself: its piece on its facet (see
  // seed_facets), else its first piece; -1 for a seed without a vertex.
  std::vector<int> vertex_of_seed;
};

struct RestrictedDelaunayOptions {
  // Pieces of a cell meet only across facet edges that bend less than this: a cell that spans a
  // thin slit or a fold splits into one vertex per side instead of bridging it.
  double fold_angle_deg = 150;
  // Seeds that always give a single vertex (seeds placed on creases); empty: none.
  std::vector<char> whole;
  // How the facets join, when the diagram's own triangles do not say it: an embedding that gives a
  // vertex one point per side of a crease splits its triangles there. Empty: the diagram's.
  Eigen::MatrixXi facet_triangles;
  // Per seed, the facet it lies on (-1 or past the end: unknown). A cell in pieces on two sheets (a
  // seed on the rim of a part set into another, like an eye in its socket) is then stood for by the
  // piece around the seed rather than by a piece on the other sheet.
  std::vector<int> seed_facets;
};

// For D > 3 (an embedded surface), the first three coordinates are the positions: folds, centroids
// and areas are measured on them.
template <int D>
RestrictedDelaunay restricted_delaunay_triangulation(const RestrictedVoronoiDiagram<D>& rvd,
                                                     const RestrictedDelaunayOptions& options, Progress& progress);

extern template RestrictedDelaunay restricted_delaunay_triangulation(const RestrictedVoronoiDiagram<3>&,
                                                                     const RestrictedDelaunayOptions&, Progress&);
extern template RestrictedDelaunay restricted_delaunay_triangulation(const RestrictedVoronoiDiagram<6>&,
                                                                     const RestrictedDelaunayOptions&, Progress&);

}  // namespace tessa
