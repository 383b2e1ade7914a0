#include "tessa/hausdorff.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "tessa/errors.h"

namespace tessa {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Eigen::Vector3d row(const Mesh& m, int v) { return m.V.row(v).transpose(); }
Point point(const Eigen::Vector3d& p) { return Point(p.x(), p.y(), p.z()); }

// Beyond this many diagonals of the target surface, squared distances lose all precision.
constexpr double kFarthest = 1e30;
// The finest tolerance, in target diagonals: pieces this small are at the rounding of their corners.
constexpr double kFinestTolerance = 1e-12;
// Faces bounded between two progress reports, and pieces split in one parallel round.
constexpr Eigen::Index kFacesPerReport = 1024;
constexpr size_t kPiecesPerRound = size_t(1) << 15;

// The bounding box of a mesh's faces: distances are computed where the target surface spans a unit
// diagonal, so that CGAL's constructions (products of coordinates) neither underflow on tiny meshes
// nor overflow on huge ones.
struct Frame {
  Eigen::RowVector3d origin;
  double unit = 0;

  explicit Frame(const Mesh& m) {
    Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        lo = lo.cwiseMin(m.V.row(m.F(f, k)));
        hi = hi.cwiseMax(m.V.row(m.F(f, k)));
      }
    origin = lo;
    unit = (hi - lo).stableNorm();
    if (!(unit > 0 && unit < std::numeric_limits<double>::infinity()))
      throw InputError("every face of the mesh is degenerate (all its corners are at one position)");
  }
  Mesh local(const Mesh& m) const { return Mesh{(m.V.rowwise() - origin) / unit, m.F, {}}; }
};

// The distance from a point to the target surface and the target triangle where it is reached.
struct Closest {
  double distance = 0;
  int triangle = 0;
};

// Distances to a surface given in its own frame: its non-degenerate triangles in an AABB tree with
// the kd-tree hint built up front, so that concurrent queries only read.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const Mesh& m) {
    triangles_.reserve(m.F.rows());
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      const Eigen::Vector3d a = row(m, m.F(f, 0)), b = row(m, m.F(f, 1)), c = row(m, m.F(f, 2));
      if (!((b - a).cross(c - a).norm() > 1e-14)) continue;  // zero area, as validate_mesh says
      triangles_.emplace_back(point(a), point(b), point(c));
    }
    if (triangles_.empty()) throw InputError("every face of the mesh is degenerate (zero area)");
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();
    tree_.accelerate_distance_queries();
  }
  Closest operator()(const Eigen::Vector3d& p) const {
    const Point q = point(p);
    const auto [closest, triangle] = tree_.closest_point_and_primitive(q);
    return {std::sqrt(CGAL::squared_distance(q, closest)), int(triangle - triangles_.begin())};
  }
  double to_triangle(const Eigen::Vector3d& p, int triangle) const {
    return std::sqrt(CGAL::squared_distance(point(p), triangles_[size_t(triangle)]));
  }
  // Whether triangles s and t share an edge and together form a convex planar quadrilateral (its
  // diagonals, the shared edge and the segment between the other corners, meet), by exact
  // predicates: the distance to their union is then convex.
  bool convex_pair(int s, int t) const {
    const Triangle &a = triangles_[size_t(s)], &b = triangles_[size_t(t)];
    int shared = 0, own = -1, other = -1;
    for (int i = 0; i < 3; ++i) {
      bool found = false;
      for (int j = 0; j < 3; ++j) found = found || a[i] == b[j];
      if (found) ++shared; else own = i;
    }
    if (shared != 2) return false;
    for (int j = 0; j < 3; ++j)
      if (b[j] != a[0] && b[j] != a[1] && b[j] != a[2]) other = j;
    const Point &u = a[own], &w = b[other], &e0 = a[(own + 1) % 3], &e1 = a[(own + 2) % 3];
    return CGAL::coplanar(u, e0, e1, w) && CGAL::do_intersect(Kernel::Segment_3(u, w), Kernel::Segment_3(e0, e1));
  }

 private:
  std::vector<Triangle> triangles_;
  Tree tree_;
};

// A face of the source surface, or a part of one, with what is known of its corners and the upper
// bound of the distance over it.
struct Piece {
  std::array<Eigen::Vector3d, 3> corner;
  std::array<Closest, 3> closest;
  double bound = 0;
};

// An upper bound of the distance to the target over the piece, from two facts: the distance is
// 1-Lipschitz, so it is at most a corner's distance plus the farthest corner from it; and the
// distance to one target triangle is convex, so over the piece it is largest at a corner, and the
// target triangles closest to the corners each bound the distance by that largest value.
double upper_bound(const Piece& piece, const SurfaceDistance& distance) {
  double bound = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    double reach = 0;
    for (int j = 0; j < 3; ++j) reach = std::max(reach, (piece.corner[j] - piece.corner[k]).norm());
    bound = std::min(bound, piece.closest[k].distance + reach);
  }
  // The largest over the corners of the distance to target triangle s, or to the pair s, t
  // (t < 0: s alone), stopping once it reaches the bound already known.
  const auto farthest_corner = [&](int s, int t) {
    double farthest = 0;
    for (int j = 0; j < 3 && farthest < bound; ++j) {
      const int nearest = piece.closest[j].triangle;
      const Eigen::Vector3d& c = piece.corner[j];
      farthest = std::max(farthest, nearest == s || nearest == t ? piece.closest[j].distance
                                    : t < 0 ? distance.to_triangle(c, s)
                                            : std::min(distance.to_triangle(c, s), distance.to_triangle(c, t)));
    }
    return farthest;
  };
  for (int k = 0; k < 3; ++k) {
    const int triangle = piece.closest[k].triangle;
    if ((k > 0 && piece.closest[0].triangle == triangle) || (k > 1 && piece.closest[1].triangle == triangle)) continue;
    bound = std::min(bound, farthest_corner(triangle, -1));
  }
  // Corners nearest to two triangles that make a convex planar quadrilateral (a flat region
  // triangulated across the piece): the distance to the pair is convex, so its largest value over
  // the piece is at a corner. Without this, pieces on flat surfaces at distance near zero would be
  // split down to the tolerance along every edge they cross.
  for (int k = 0; k < 3; ++k)
    for (int l = k + 1; l < 3; ++l) {
      const int s = piece.closest[k].triangle, t = piece.closest[l].triangle;
      if (s != t && distance.convex_pair(s, t)) bound = std::min(bound, farthest_corner(s, t));
    }
  return bound;
}

// The four halves-of-edges triangles of a piece, given its edge midpoints (the k-th opposite corner
// k) and their distances.
std::array<Piece, 4> split(const Piece& p, const std::array<Eigen::Vector3d, 3>& mid,
                           const std::array<Closest, 3>& at_mid) {
  return {Piece{{p.corner[0], mid[2], mid[1]}, {p.closest[0], at_mid[2], at_mid[1]}},
          Piece{{mid[2], p.corner[1], mid[0]}, {at_mid[2], p.closest[1], at_mid[0]}},
          Piece{{mid[1], mid[0], p.corner[2]}, {at_mid[1], at_mid[0], p.closest[2]}},
          Piece{{mid[0], mid[1], mid[2]}, {at_mid[0], at_mid[1], at_mid[2]}}};
}

// Splits the pieces of `open` whose bound exceeds `lower` + `slack` until none is left, raising
// `lower` to the largest distance evaluated. Rounds take the newest pieces first, so that the list
// stays a few rounds long whatever the depth.
void refine(std::vector<Piece>& open, double& lower, double slack, const SurfaceDistance& distance,
            const Progress& progress) {
  std::vector<Piece> round;
  std::vector<std::array<Eigen::Vector3d, 3>> mid;
  std::vector<std::array<Closest, 3>> at_mid;
  std::vector<std::array<Piece, 4>> children;
  while (!open.empty()) {
    const size_t begin = open.size() - std::min(open.size(), kPiecesPerRound);
    round.assign(open.begin() + std::ptrdiff_t(begin), open.end());
    open.resize(begin);
    round.erase(std::remove_if(round.begin(), round.end(), [&](const Piece& p) { return p.bound <= lower + slack; }),
                round.end());
    mid.resize(round.size());
    at_mid.resize(round.size());
    tbb::parallel_for(size_t(0), round.size(), [&](size_t i) {
      progress.check();
      const auto& c = round[i].corner;
      mid[i] = {0.5 * (c[1] + c[2]), 0.5 * (c[2] + c[0]), 0.5 * (c[0] + c[1])};
      for (int k = 0; k < 3; ++k) at_mid[i][size_t(k)] = distance(mid[i][size_t(k)]);
    });
    for (const auto& m : at_mid)
      for (const Closest& c : m) lower = std::max(lower, c.distance);
    children.resize(round.size());
    tbb::parallel_for(size_t(0), round.size(), [&](size_t i) {
      progress.check();
      children[i] = split(round[i], mid[i], at_mid[i]);
      for (Piece& child : children[i]) child.bound = upper_bound(child, distance);
    });
    for (const auto& four : children)
      for (const Piece& child : four)
        if (child.bound > lower + slack) open.push_back(child);
  }
}

// sup over `from` of the distance to `to`, from below within `tolerance`, in the units of the meshes.
double one_sided(const Mesh& from, const Mesh& to, double tolerance, Progress& progress) {
  const Frame target(to);
  const SurfaceDistance distance(target.local(to));
  const double slack = std::max(tolerance / target.unit, kFinestTolerance);
  const Mesh source = target.local(from);

  std::vector<char> used(size_t(source.V.rows()), 0);
  for (Eigen::Index f = 0; f < source.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[size_t(source.F(f, k))] = 1;
  for (Eigen::Index v = 0; v < source.V.rows(); ++v)
    if (used[size_t(v)] && !(source.V.row(v).cwiseAbs().maxCoeff() <= kFarthest))
      throw InputError("the meshes are too far apart for their sizes: a point of one is more than 1e30 "
                       "bounding-box diagonals away from the other");

  std::vector<Closest> at_vertex(size_t(source.V.rows()));
  tbb::parallel_for(Eigen::Index(0), source.V.rows(), [&](Eigen::Index v) {
    progress.check();
    if (used[size_t(v)]) at_vertex[size_t(v)] = distance(row(source, int(v)));
  });
  double lower = 0;
  for (const Closest& c : at_vertex) lower = std::max(lower, c.distance);

  std::vector<Piece> faces, open;
  for (Eigen::Index begin = 0; begin < source.F.rows(); begin += kFacesPerReport) {
    const Eigen::Index end = std::min(source.F.rows(), begin + kFacesPerReport);
    faces.resize(size_t(end - begin));
    tbb::parallel_for(begin, end, [&](Eigen::Index f) {
      Piece& p = faces[size_t(f - begin)];
      for (int k = 0; k < 3; ++k) {
        p.corner[size_t(k)] = row(source, source.F(f, k));
        p.closest[size_t(k)] = at_vertex[size_t(source.F(f, k))];
      }
      p.bound = upper_bound(p, distance);
    });
    for (const Piece& p : faces)
      if (p.bound > lower + slack) open.push_back(p);
    refine(open, lower, slack, distance, progress);
    progress.report(double(end) / double(source.F.rows()));
  }
  return target.unit * lower;
}

}  // namespace

HausdorffDistance hausdorff_distance(const Mesh& a, const Mesh& b, double tolerance, Progress& progress) {
  if (!(tolerance > 0)) throw InputError("the Hausdorff tolerance must be positive");
  HausdorffDistance h;
  {
    auto phase = progress.phase(0.0, 0.5);
    h.a_to_b = one_sided(a, b, tolerance, progress);
  }
  {
    auto phase = progress.phase(0.5, 1.0);
    h.b_to_a = one_sided(b, a, tolerance, progress);
  }
  return h;
}

}  // namespace tessa
