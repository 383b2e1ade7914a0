// The largest scale of a star-shaped polygon among obstacle outlines in the plane, exactly: the
// compaction step of surface packing, where each tile grows against its neighbours' placed
// outlines rather than against its Voronoi region (the "growth" of Hu, Chen, Pan, Yu, Grinspun,
// Wang, "Surface mosaic synthesis with irregular tiles", TVCG 2016, done on the tiles themselves).
//
// A polygon star-shaped about a point c grows monotonically when scaled about c, so the first
// scale at which it meets a polyline that does not enclose c is the smallest of two kinds of
// contact: one of its corners reaching an edge of the polyline along the corner's ray from c, or a
// vertex of the polyline reached by the polygon's boundary along the ray from c to that vertex.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace tessa::pack {

// A polyline obstacle: closed (an outline, whose inside is forbidden too) or open.
struct Obstacle {
  std::vector<Eigen::Vector2d> points;
  bool closed = true;
};

// The largest s such that the polygon centre + s·R(turn)·star meets no obstacle, where `star`
// (counter-clockwise) is star-shaped about the origin; 0 when the centre lies on or inside a
// closed obstacle, infinity when nothing bounds it.
double star_scale(const std::vector<Eigen::Vector2d>& star, const Eigen::Vector2d& centre, double turn,
                  const std::vector<Obstacle>& obstacles);

// A placement of a polygon: centre + scale·R(turn)·p.
struct PolygonPlacement {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double turn = 0;
  double scale = 0;
};

// For a convex polygon among convex obstacles: the placement of largest scale (up to max_scale),
// moved by at most `max_shift` and turned by at most `max_turn`, that keeps it behind one
// separating line per obstacle, the line of largest gap between the obstacle and the polygon at
// `from` (Ma, Chen, Hu, Wang, "Packing irregular objects in 3D space via hybrid optimization",
// CGF 2018: a linear program in the centre, scale and linearised turn). Its turn is linearised, so
// the exact scale at the result is star_scale's; nothing when an obstacle is not convex or the
// program fails.
std::optional<PolygonPlacement> separated_growth(const std::vector<Eigen::Vector2d>& polygon,
                                                 const PolygonPlacement& from, const std::vector<Obstacle>& obstacles,
                                                 double max_scale, double max_shift, double max_turn);

// The obstacles grown by `clearance` > 0 (Clipper's offset with square joins, whose outline
// contains every point within `clearance` of the obstacle), all closed.
std::vector<Obstacle> grown(const std::vector<Obstacle>& obstacles, double clearance);

// Whether p lies inside the closed polygon (either orientation; crossing-number test).
bool inside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

// Whether the closed polygon (either orientation) is convex.
bool is_convex(const std::vector<Eigen::Vector2d>& polygon);

// The convex hull of the points, counter-clockwise.
std::vector<Eigen::Vector2d> convex_hull(const std::vector<Eigen::Vector2d>& points);

// The outline itself when it is star-shaped about the origin (every edge turns counter-clockwise
// about it), else its convex hull: a star-shaped polygon holding the outline.
std::vector<Eigen::Vector2d> star_polygon(const std::vector<Eigen::Vector2d>& outline);

}  // namespace tessa::pack
