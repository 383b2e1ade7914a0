#include "tile_footprint.h"

#include <clipper.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "star_fit.h"
#include "tessa/errors.h"

namespace tessa::pack {
namespace {

constexpr int kEnvelopeBins = 1024;

// The largest distance from the origin of the outline's crossings with the ray at `angle`.
double ray_reach(const std::vector<Eigen::Vector2d>& outline, double angle) {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  double reach = 0;
  for (size_t k = 0; k < outline.size(); ++k) {
    const Eigen::Vector2d& a = outline[k];
    const Eigen::Vector2d& b = outline[(k + 1) % outline.size()];
    const Eigen::Vector2d e = b - a;
    const double denominator = d.x() * e.y() - d.y() * e.x();
    if (denominator == 0) continue;
    // a + t·e = r·d
    const double t = (a.x() * d.y() - a.y() * d.x()) / denominator;
    const double r = (a.x() * e.y() - a.y() * e.x()) / denominator;
    if (t >= 0 && t <= 1 && r > reach) reach = r;
  }
  return reach;
}

}  // namespace

double TileFootprint::envelope_at(double angle) const {
  const double turns = angle / (2 * M_PI);
  const double fraction = turns - std::floor(turns);
  return envelope[std::min(size_t(fraction * double(envelope.size())), envelope.size() - 1)];
}

std::vector<Eigen::Vector2d> TileFootprint::outline_samples(int count) const {
  double perimeter = 0;
  for (size_t k = 0; k < outline.size(); ++k) perimeter += (outline[(k + 1) % outline.size()] - outline[k]).norm();
  std::vector<Eigen::Vector2d> samples;
  size_t edge = 0;
  double walked = 0;  // along the outline up to the start of `edge`
  for (int s = 0; s < count; ++s) {
    const double at = perimeter * s / count;
    double length = (outline[(edge + 1) % outline.size()] - outline[edge]).norm();
    while (walked + length < at && edge + 1 < outline.size()) {
      walked += length;
      ++edge;
      length = (outline[(edge + 1) % outline.size()] - outline[edge]).norm();
    }
    const double t = length > 0 ? std::clamp((at - walked) / length, 0.0, 1.0) : 0.0;
    samples.push_back(outline[edge] + t * (outline[(edge + 1) % outline.size()] - outline[edge]));
  }
  return samples;
}

TileFootprint tile_footprint(const Mesh& tile, const char* what) {
  // Clipper works on integers: map the XY extent to ±2^40.
  const Eigen::Vector2d low = tile.V.leftCols<2>().colwise().minCoeff(), high = tile.V.leftCols<2>().colwise().maxCoeff();
  const double extent = (high - low).maxCoeff();
  if (!(extent > 0)) throw InputError(std::string(what) + " has no extent in its XY plane");
  const double to_int = double(1LL << 40) / extent;
  const Eigen::Vector2d middle = 0.5 * (low + high);
  ClipperLib::Paths triangles;
  for (Eigen::Index f = 0; f < tile.F.rows(); ++f) {
    ClipperLib::Path path;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p = (tile.V.row(tile.F(f, k)).head<2>().transpose() - middle) * to_int;
      path.emplace_back(ClipperLib::cInt(std::llround(p.x())), ClipperLib::cInt(std::llround(p.y())));
    }
    if (ClipperLib::Area(path) == 0) continue;
    if (!ClipperLib::Orientation(path)) ClipperLib::ReversePath(path);
    triangles.push_back(path);
  }
  ClipperLib::Clipper clipper;
  clipper.AddPaths(triangles, ClipperLib::ptSubject, true);
  ClipperLib::Paths united;
  clipper.Execute(ClipperLib::ctUnion, united, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  const ClipperLib::Path* outer = nullptr;
  for (const ClipperLib::Path& path : united)
    if (ClipperLib::Area(path) > 0 && (!outer || ClipperLib::Area(path) > ClipperLib::Area(*outer))) outer = &path;
  if (!outer) throw InputError(std::string(what) + " has no footprint: its triangles have no area in its XY plane");

  TileFootprint footprint;
  std::vector<Eigen::Vector2d> points;
  for (const ClipperLib::IntPoint& p : *outer) points.push_back(Eigen::Vector2d(double(p.X), double(p.Y)) / to_int + middle);
  // Area and centroid of the polygon (shoelace).
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d& a = points[k];
    const Eigen::Vector2d& b = points[(k + 1) % points.size()];
    const double cross = a.x() * b.y() - a.y() * b.x();
    footprint.area += 0.5 * cross;
    moment += cross * (a + b) / 6.0;
  }
  if (!(footprint.area > 1e-12 * extent * extent)) throw InputError(std::string(what) + " has a footprint of no area");
  footprint.centroid = moment / footprint.area;
  for (const Eigen::Vector2d& p : points) {
    footprint.outline.push_back(p - footprint.centroid);
    footprint.radius = std::max(footprint.radius, footprint.outline.back().norm());
  }
  footprint.star = star_polygon(footprint.outline);
  footprint.convex = is_convex(footprint.outline);
  footprint.low = tile.V.col(2).minCoeff();
  footprint.high = tile.V.col(2).maxCoeff();
  const Eigen::RowVector3d base(footprint.centroid.x(), footprint.centroid.y(), 0);
  for (Eigen::Index v = 0; v < tile.V.rows(); ++v) footprint.bound = std::max(footprint.bound, (tile.V.row(v) - base).norm());
  // Over a bin's sector, the farthest outline points are vertices inside it or crossings of its
  // two bounding rays (the distance along an edge piece is convex).
  footprint.envelope.assign(kEnvelopeBins, 0.0);
  std::vector<double> at_ray(kEnvelopeBins + 1);
  for (int k = 0; k <= kEnvelopeBins; ++k) at_ray[size_t(k)] = ray_reach(footprint.outline, 2 * M_PI * k / kEnvelopeBins);
  for (int k = 0; k < kEnvelopeBins; ++k) footprint.envelope[size_t(k)] = std::max(at_ray[size_t(k)], at_ray[size_t(k + 1)]);
  for (const Eigen::Vector2d& p : footprint.outline) {
    const double turns = std::atan2(p.y(), p.x()) / (2 * M_PI);
    const size_t bin = std::min(size_t((turns - std::floor(turns)) * kEnvelopeBins), size_t(kEnvelopeBins - 1));
    footprint.envelope[bin] = std::max(footprint.envelope[bin], p.norm());
  }
  return footprint;
}

}  // namespace tessa::pack
