#include "star_fit.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <clipper.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "linear_program.h"

namespace tessa::pack {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Where the ray from the origin along d leaves the star-shaped polygon, in units of |d|.
double ray_exit(const std::vector<Eigen::Vector2d>& star, const Eigen::Vector2d& d) {
  double reach = 0;
  for (size_t k = 0; k < star.size(); ++k) {
    const Eigen::Vector2d& a = star[k];
    const Eigen::Vector2d e = star[(k + 1) % star.size()] - a;
    const double denominator = cross(d, e);
    if (denominator == 0) continue;
    const double t = cross(a, e) / denominator, w = cross(a, d) / denominator;
    if (w >= 0 && w <= 1) reach = std::max(reach, t);
  }
  return reach;
}

// Distance from p to the segment ab.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double length = e.squaredNorm();
  const double t = length > 0 ? std::clamp((p - a).dot(e) / length, 0.0, 1.0) : 0.0;
  return (a + t * e - p).norm();
}

// Whether the closed polyline or segment is convex.
bool convex(const Obstacle& obstacle) {
  return obstacle.points.size() < 3 || (obstacle.closed && is_convex(obstacle.points));
}

// The unit normal n, among the edge normals of both point sets, that maximises
// min n·obstacle − max n·polygon, and that gap.
std::pair<Eigen::Vector2d, double> separating_line(const std::vector<Eigen::Vector2d>& polygon,
                                                   const std::vector<Eigen::Vector2d>& obstacle) {
  Eigen::Vector2d best(1, 0);
  double best_gap = -std::numeric_limits<double>::infinity();
  const auto consider = [&](const std::vector<Eigen::Vector2d>& points) {
    for (size_t k = 0; k < points.size(); ++k) {
      const Eigen::Vector2d e = points[(k + 1) % points.size()] - points[k];
      if (e.squaredNorm() == 0) continue;
      for (const double sign : {1.0, -1.0}) {
        const Eigen::Vector2d n = sign * Eigen::Vector2d(e.y(), -e.x()).normalized();
        double low = std::numeric_limits<double>::infinity(), high = -low;
        for (const Eigen::Vector2d& q : obstacle) low = std::min(low, n.dot(q));
        for (const Eigen::Vector2d& p : polygon) high = std::max(high, n.dot(p));
        if (low - high > best_gap) best_gap = low - high, best = n;
      }
    }
  };
  consider(polygon);
  consider(obstacle);
  return {best, best_gap};
}

}  // namespace

std::optional<PolygonPlacement> separated_growth(const std::vector<Eigen::Vector2d>& polygon,
                                                 const PolygonPlacement& from, const std::vector<Obstacle>& obstacles,
                                                 double max_scale, double max_shift, double max_turn) {
  if (!is_convex(polygon)) return std::nullopt;
  const double c = std::cos(from.turn), s = std::sin(from.turn);
  std::vector<Eigen::Vector2d> turned, placed;
  for (const Eigen::Vector2d& v : polygon) {
    turned.emplace_back(c * v.x() - s * v.y(), s * v.x() + c * v.y());
    placed.push_back(from.centre + from.scale * turned.back());
  }
  // No corner moves farther than this, so lines farther away cannot bind.
  double radius = 0;
  for (const Eigen::Vector2d& v : polygon) radius = std::max(radius, v.norm());
  const double travel = max_shift + (max_scale - from.scale) * radius + max_turn * max_scale * radius;
  std::vector<std::pair<Eigen::Vector2d, double>> lines;
  for (const Obstacle& o : obstacles) {
    if (o.points.empty()) continue;
    if (!convex(o)) return std::nullopt;
    const auto [n, gap] = separating_line(placed, o.points);
    if (gap > travel) continue;
    double low = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& q : o.points) low = std::min(low, n.dot(q));
    lines.emplace_back(n, low);
  }
  // x = (centre, scale, u): a corner v goes to centre + scale·R·v + u·J·R·v, J the quarter turn,
  // so that u / scale is the further turn.
  LinearProgram lp;
  const Eigen::Index rows = Eigen::Index(lines.size() * turned.size() + 2);
  lp.A.setZero(rows, 4);
  lp.b.setZero(rows);
  Eigen::Index r = 0;
  for (const auto& [n, d] : lines)
    for (const Eigen::Vector2d& v : turned) {
      lp.A.row(r) << n.x(), n.y(), n.dot(v), n.dot(Eigen::Vector2d(-v.y(), v.x()));
      lp.b[r++] = d;
    }
  lp.A.row(r++) << 0, 0, -max_turn, 1;
  lp.A.row(r++) << 0, 0, -max_turn, -1;
  lp.objective = Eigen::Vector4d(0, 0, 1, 0);
  lp.lower = Eigen::Vector4d(from.centre.x() - max_shift, from.centre.y() - max_shift, 0, -max_turn * max_scale);
  lp.upper = Eigen::Vector4d(from.centre.x() + max_shift, from.centre.y() + max_shift, max_scale, max_turn * max_scale);
  const auto x = maximise(lp);
  if (!x || !((*x)[2] > 0)) return std::nullopt;
  PolygonPlacement out;
  out.centre = x->head<2>();
  out.scale = (*x)[2];
  out.turn = from.turn + (*x)[3] / (*x)[2];
  return out;
}

double star_scale(const std::vector<Eigen::Vector2d>& star, const Eigen::Vector2d& centre, double turn,
                  const std::vector<Obstacle>& obstacles) {
  const double c = std::cos(turn), s = std::sin(turn);
  std::vector<Eigen::Vector2d> corners;
  double radius = 0;
  for (const Eigen::Vector2d& v : star) {
    corners.emplace_back(c * v.x() - s * v.y(), s * v.x() + c * v.y());
    radius = std::max(radius, v.norm());
  }
  double best = std::numeric_limits<double>::infinity();
  for (const Obstacle& obstacle : obstacles) {
    const std::vector<Eigen::Vector2d>& points = obstacle.points;
    if (points.empty()) continue;
    if (obstacle.closed && points.size() > 2 && inside(points, centre)) return 0;
    for (const Eigen::Vector2d& q : points) {
      const Eigen::Vector2d d = q - centre;
      const double distance = d.norm();
      if (distance >= best * radius) continue;  // the polygon reaches no farther than its radius
      const double exit = ray_exit(star, Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y()));
      if (exit > 0) best = std::min(best, 1 / exit);
    }
    const size_t edges = obstacle.closed ? points.size() : points.size() - 1;
    for (size_t k = 0; k < edges; ++k) {
      const Eigen::Vector2d& a = points[k];
      const Eigen::Vector2d& b = points[(k + 1) % points.size()];
      if (segment_distance(centre, a, b) >= best * radius) continue;
      const Eigen::Vector2d e = b - a, from = a - centre;
      for (const Eigen::Vector2d& u : corners) {
        const double denominator = cross(u, e);
        if (denominator == 0) continue;
        const double t = cross(from, e) / denominator, w = cross(from, u) / denominator;
        if (t >= 0 && w >= 0 && w <= 1) best = std::min(best, t);
      }
    }
  }
  return best;
}

std::vector<Obstacle> grown(const std::vector<Obstacle>& obstacles, double clearance) {
  double extent = clearance;
  for (const Obstacle& o : obstacles)
    for (const Eigen::Vector2d& p : o.points) extent = std::max(extent, p.cwiseAbs().maxCoeff() + clearance);
  // Clipper works on integers: map the extent to ±2^40.
  const double to_int = double(1LL << 40) / extent;
  std::vector<Obstacle> out;
  for (const Obstacle& o : obstacles) {
    ClipperLib::Path path;
    for (const Eigen::Vector2d& p : o.points)
      path.emplace_back(ClipperLib::cInt(std::llround(p.x() * to_int)), ClipperLib::cInt(std::llround(p.y() * to_int)));
    if (o.closed && !ClipperLib::Orientation(path)) ClipperLib::ReversePath(path);
    ClipperLib::ClipperOffset offset;
    offset.AddPath(path, ClipperLib::jtSquare, o.closed ? ClipperLib::etClosedPolygon : ClipperLib::etOpenSquare);
    ClipperLib::Paths result;
    // One integer unit more, for the rounding of the coordinates.
    offset.Execute(result, clearance * to_int + 1);
    for (const ClipperLib::Path& r : result) {
      Obstacle g;
      for (const ClipperLib::IntPoint& p : r) g.points.emplace_back(double(p.X) / to_int, double(p.Y) / to_int);
      out.push_back(std::move(g));
    }
  }
  return out;
}

bool inside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t k = 0, j = polygon.size() - 1; k < polygon.size(); j = k++) {
    const Eigen::Vector2d &a = polygon[k], &b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      in = !in;
  }
  return in;
}

bool is_convex(const std::vector<Eigen::Vector2d>& p) {
  int sign = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const double turn = cross(p[(k + 1) % p.size()] - p[k], p[(k + 2) % p.size()] - p[(k + 1) % p.size()]);
    if (turn == 0) continue;
    if (sign == 0) sign = turn > 0 ? 1 : -1;
    if ((turn > 0 ? 1 : -1) != sign) return false;
  }
  return true;
}

std::vector<Eigen::Vector2d> convex_hull(const std::vector<Eigen::Vector2d>& points) {
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_2;
  std::vector<Point> in, hull;
  for (const Eigen::Vector2d& p : points) in.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
  std::vector<Eigen::Vector2d> out;
  for (const Point& p : hull) out.emplace_back(p.x(), p.y());
  return out;
}

std::vector<Eigen::Vector2d> star_polygon(const std::vector<Eigen::Vector2d>& outline) {
  bool star = true;
  for (size_t k = 0; k < outline.size() && star; ++k) star = cross(outline[k], outline[(k + 1) % outline.size()]) > 0;
  return star ? outline : convex_hull(outline);
}

}  // namespace tessa::pack
