#include "tessa/small_angle_repair.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_set>

#include "vertex_moves.h"
#include "tessa/ccdm.h"
#include "tessa/quality.h"
#include "tessa/surface_projection.h"
#include "tessa/topology.h"
#include "tessa/triangle_connectivity.h"

namespace tessa {
namespace {

using Triangle = std::array<Eigen::Vector3d, 3>;

constexpr double kPi = 3.14159265358979323846;
// Flips may bend the surface by this much, and by more for the worst pairs (below half the target).
const double kCosFlatFlip = std::cos(25.0 * kPi / 180.0), kCosBentFlip = std::cos(60.0 * kPi / 180.0);
// The pattern search of a move: first step (times the mean edge length around the vertex), steps.
constexpr double kFirstStep = 0.3;
constexpr int kSearchSteps = 12;
// A change must raise the score by this much (0.03° of a 30° target): none for rounding alone, nor
// rounds of moves that gain next to nothing.
constexpr double kGain = 1e-3;

Eigen::Vector3d point(const Eigen::MatrixXd& V, int v) { return V.row(v).transpose(); }

uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

Eigen::Vector3d normal(const Triangle& t) { return (t[1] - t[0]).cross(t[2] - t[0]); }

// How far triangles are from the targets: their smallest angle and their smallest Q, each over its
// target (below 1: under it).
struct Score {
  double angle = std::numeric_limits<double>::infinity();
  double quality = std::numeric_limits<double>::infinity();
  double worst() const { return std::min(angle, quality); }
  bool bad() const { return worst() < 1; }
  void add(const Score& s) { angle = std::min(angle, s.angle), quality = std::min(quality, s.quality); }
  // The worse measure higher, and neither lower where it is under its target.
  bool improves(const Score& before) const {
    return worst() > before.worst() + kGain && angle >= std::min(before.angle, 1.0) &&
           quality >= std::min(before.quality, 1.0);
  }
};
constexpr Score kFolded{-1, -1};

// The triangles around the vertices the operations touch, and what the repair asks of them.
class Repair {
 public:
  Repair(Eigen::MatrixXd& V, Eigen::MatrixXi& F, std::vector<char>& fixed, const std::function<bool(int, int)>& locked,
         const std::function<Eigen::Vector3d(int, const Eigen::Vector3d&)>& project, const SmallAngleOptions& options)
      : V_(V), F_(F), fixed_(fixed), locked_(locked), project_(project), options_(options),
        limit_(options.min_angle_deg * kPi / 180.0) {
    const TriangleConnectivity mesh(F);
    boundary_.assign(size_t(V.rows()), 0);
    for (int h = 0; h < 3 * mesh.faces(); ++h)
      if (mesh.opposite(h) < 0) boundary_[mesh.vertex(h)] = boundary_[mesh.target(h)] = 1;
  }

  Score score(const Triangle& t) const {
    Score s;
    if (limit_ > 0) s.angle = smallest_angle(t[0], t[1], t[2]) / limit_;
    if (options_.min_quality > 0) s.quality = triangle_quality(t[0], t[1], t[2]) / options_.min_quality;
    return s;
  }
  Score score(const std::vector<Triangle>& triangles) const {
    Score s;
    for (const Triangle& t : triangles) s.add(score(t));
    return s;
  }
  Triangle triangle(int f) const { return {point(V_, F_(f, 0)), point(V_, F_(f, 1)), point(V_, F_(f, 2))}; }
  std::vector<int> bad_faces() const {
    std::vector<int> bad;
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
      if (score(triangle(int(f))).bad()) bad.push_back(int(f));
    return bad;
  }

  // Each works on `bad`, the faces under the targets (as bad_faces, for flips and collapses
  // before the other changes of the round).
  int flips(const std::vector<int>& bad);
  int collapses(const std::vector<int>& bad, Progress& progress);
  int moves(const std::vector<int>& bad, Progress& progress);
  int splits(const std::vector<int>& bad, Progress& progress);

 private:
  bool pinned(int v) const { return fixed_[v] || boundary_[v]; }
  double distance(int near, const Eigen::Vector3d& p) const { return (project_(near, p) - p).norm(); }
  // The largest distance to the surface of the triangles' centroids and edge midpoints.
  double farthest(const std::vector<Triangle>& triangles, int near) const {
    double d = 0;
    for (const Triangle& t : triangles) {
      d = std::max(d, distance(near, (t[0] + t[1] + t[2]) / 3.0));
      for (int k = 0; k < 3; ++k) d = std::max(d, distance(near, 0.5 * (t[k] + t[(k + 1) % 3])));
    }
    return d;
  }
  // The distance from p to the nearest of the triangles.
  static double distance_to(const std::vector<Triangle>& triangles, const Eigen::Vector3d& p) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles) {
      Eigen::Vector3d barycentric;
      nearest = std::min(nearest, (closest_point_on_triangle(p, t[0], t[1], t[2], barycentric) - p).norm());
    }
    return nearest;
  }
  // Whether new triangles stay as near to the surface as the old ones, or within max_distance.
  bool near_surface(const std::vector<Triangle>& before, const std::vector<Triangle>& after, int near) const {
    return farthest(after, near) <= std::max(options_.max_distance, farthest(before, near));
  }
  // The faces around each vertex, from F_.
  void index_faces() { around_ = vertex_faces(F_, V_.rows()); }
  // The triangles around v with v at x.
  std::vector<Triangle> triangles_around(int v, const Eigen::Vector3d& x) const {
    std::vector<Triangle> triangles;
    for (int g : around_[v]) {
      Triangle t = triangle(g);
      for (int k = 0; k < 3; ++k)
        if (F_(g, k) == v) t[k] = x;
      triangles.push_back(t);
    }
    return triangles;
  }
  bool collapse_shortest_edge(int f, std::vector<char>& alive);
  bool trim_ear(int f, std::vector<char>& alive);
  // Moves v when that improves the score of its one-ring; returns that score.
  Score move_to_best_ring(int v);

  Eigen::MatrixXd& V_;
  Eigen::MatrixXi& F_;
  std::vector<char>& fixed_;
  const std::function<bool(int, int)>& locked_;
  const std::function<Eigen::Vector3d(int, const Eigen::Vector3d&)>& project_;
  const SmallAngleOptions& options_;
  const double limit_;
  std::vector<char> boundary_;
  std::vector<std::vector<int>> around_;
  std::unordered_set<uint64_t> tried_splits_;  // edges, as key(a, b)
};

// Flips of the edges of pairs under the targets that raise the pair's score.
int Repair::flips(const std::vector<int>& bad) {
  TriangleConnectivity mesh(F_);
  int flipped = 0;
  for (const int f : bad)
    for (int h = 3 * f; h < 3 * f + 3; ++h) {
      const int g = mesh.opposite(h);
      if (g < 0) continue;
      const int a = mesh.vertex(h), b = mesh.target(h);
      if (locked_(a, b)) continue;
      const int c = mesh.vertex(TriangleConnectivity::prev(h)), d = mesh.vertex(TriangleConnectivity::prev(g));
      const std::vector<Triangle> before{{point(V_, a), point(V_, b), point(V_, c)}, {point(V_, b), point(V_, a), point(V_, d)}};
      const std::vector<Triangle> after{{point(V_, c), point(V_, a), point(V_, d)}, {point(V_, d), point(V_, b), point(V_, c)}};
      const Score old_score = score(before);
      if (!old_score.bad() || !score(after).improves(old_score) || !mesh.can_flip(h)) continue;
      if (!flip_keeps_surface(V_, mesh, h, old_score.worst() < 0.5 ? kCosBentFlip : kCosFlatFlip)) continue;
      if (!near_surface(before, after, a)) continue;
      // The input under the old edge must stay near the new triangles.
      const Eigen::Vector3d under = project_(a, 0.5 * (point(V_, a) + point(V_, b)));
      if (distance_to(after, under) > std::max(options_.max_distance, distance_to(before, under))) continue;
      mesh.flip(h);
      ++flipped;
    }
  F_ = mesh.F();
  return flipped;
}

// Collapses the edge of face f opposite its smallest angle, keeping its pinned end where it is (both
// pinned: none), or putting the merged vertex at the best of the two ends and the midpoint.
bool Repair::collapse_shortest_edge(int f, std::vector<char>& alive) {
  const Triangle t = triangle(f);
  int apex = 0;
  double smallest = kPi;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = t[(k + 1) % 3] - t[k], w = t[(k + 2) % 3] - t[k];
    const double angle = std::atan2(u.cross(w).norm(), u.dot(w));
    if (angle < smallest) smallest = angle, apex = k;
  }
  int p = F_(f, (apex + 1) % 3), q = F_(f, (apex + 2) % 3);
  if (locked_(p, q) || (pinned(p) && pinned(q))) return false;
  if (pinned(q)) std::swap(p, q);  // q goes, p stays
  auto live = [&](int v) {
    std::vector<int> faces;
    for (int g : around_[v])
      if (alive[g]) faces.push_back(g);
    return faces;
  };
  const std::vector<int> faces_p = live(p), faces_q = live(q);
  auto third = [&](int g) {
    for (int k = 0; k < 3; ++k)
      if (F_(g, k) != p && F_(g, k) != q) return F_(g, k);
    return -1;
  };
  std::vector<int> shared, opposite;
  for (int g : faces_q)
    if (F_(g, 0) == p || F_(g, 1) == p || F_(g, 2) == p) shared.push_back(g), opposite.push_back(third(g));
  if (shared.size() != 2) return false;
  // The link condition: p and q have no common neighbour but the two opposite corners, and these
  // keep faces enough to stay manifold.
  auto neighbours = [&](const std::vector<int>& faces, int v) {
    std::vector<int> ring;
    for (int g : faces)
      for (int k = 0; k < 3; ++k)
        if (F_(g, k) != v) ring.push_back(F_(g, k));
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    return ring;
  };
  const std::vector<int> ring_p = neighbours(faces_p, p), ring_q = neighbours(faces_q, q);
  std::vector<int> common;
  std::set_intersection(ring_p.begin(), ring_p.end(), ring_q.begin(), ring_q.end(), std::back_inserter(common));
  std::sort(opposite.begin(), opposite.end());
  if (common != opposite) return false;
  for (int c : opposite)
    if (live(c).size() < (boundary_[c] ? 2u : 4u)) return false;

  std::vector<int> kept;  // faces that stay, q replaced by p
  std::vector<Triangle> before;
  for (const std::vector<int>* faces : {&faces_p, &faces_q})
    for (int g : *faces) {
      if (faces == &faces_q && std::find(faces_p.begin(), faces_p.end(), g) != faces_p.end()) continue;
      before.push_back(triangle(g));
      if (std::find(shared.begin(), shared.end(), g) == shared.end()) kept.push_back(g);
    }
  std::vector<Eigen::Vector3d> places{point(V_, p)};
  if (!pinned(p)) places.insert(places.end(), {point(V_, q), project_(p, 0.5 * (point(V_, p) + point(V_, q)))});
  Score best = score(before);
  int chosen = -1;
  std::vector<Triangle> chosen_triangles;
  for (size_t i = 0; i < places.size(); ++i) {
    std::vector<Triangle> after;
    bool valid = true;
    for (int g : kept) {
      Triangle moved;
      for (int k = 0; k < 3; ++k) moved[k] = F_(g, k) == p || F_(g, k) == q ? places[i] : point(V_, F_(g, k));
      const Eigen::Vector3d old_normal = normal(triangle(g)), new_normal = normal(moved);
      valid = valid && within_tilt_limit(old_normal, new_normal);
      after.push_back(moved);
    }
    if (!valid) continue;
    const Score new_score = score(after);
    if (new_score.improves(best)) best = new_score, chosen = int(i), chosen_triangles = after;
  }
  if (chosen < 0 || !near_surface(before, chosen_triangles, p)) return false;
  // The input where the corners were must stay near the new triangles.
  const double gone = std::max(distance_to(chosen_triangles, point(V_, p)), distance_to(chosen_triangles, point(V_, q)));
  if (gone > options_.max_distance) return false;

  for (int g : shared) alive[g] = 0;
  for (int g : faces_q)
    if (alive[g]) {
      for (int k = 0; k < 3; ++k)
        if (F_(g, k) == q) F_(g, k) = p;
      around_[p].push_back(g);
    }
  around_[q].clear();
  V_.row(p) = places[chosen].transpose();
  if (chosen > 0) project_(p, places[chosen]);  // its facet hint where it now is
  return true;
}

// A boundary vertex whose only face is f, lying within max_distance of the edge its two neighbours
// share with another face: f is a sliver along the boundary (an angle near 180° there) that no flip,
// move or split can mend. Collapsing the vertex into that edge removes f and moves the boundary by
// no more than the vertex's distance to the edge.
bool Repair::trim_ear(int f, std::vector<char>& alive) {
  for (int k = 0; k < 3; ++k) {
    const int m = F_(f, k), a = F_(f, (k + 1) % 3), b = F_(f, (k + 2) % 3);
    int faces_of_m = 0, faces_of_ab = 0;
    for (int g : around_[m]) faces_of_m += alive[g];
    for (int g : around_[a])
      if (alive[g] && (F_(g, 0) == b || F_(g, 1) == b || F_(g, 2) == b)) ++faces_of_ab;
    if (faces_of_m != 1 || faces_of_ab != 2) continue;
    const Eigen::Vector3d p = point(V_, m), from = point(V_, a), along = point(V_, b) - from;
    const double t = std::clamp((p - from).dot(along) / std::max(along.squaredNorm(), 1e-300), 0.0, 1.0);
    if ((from + t * along - p).norm() > options_.max_distance) continue;
    alive[f] = 0;
    around_[m].clear();
    return true;
  }
  return false;
}

int Repair::collapses(const std::vector<int>& bad, Progress& progress) {
  index_faces();
  std::vector<char> alive(size_t(F_.rows()), 1);
  int collapsed = 0;
  for (int f : bad) {
    progress.check();
    if (alive[f] && score(triangle(f)).bad() && (trim_ear(f, alive) || collapse_shortest_edge(f, alive))) ++collapsed;
  }
  if (collapsed == 0) return 0;
  Eigen::MatrixXi kept(std::count(alive.begin(), alive.end(), 1), 3);
  Eigen::Index row = 0;
  for (Eigen::Index f = 0; f < F_.rows(); ++f)
    if (alive[f]) kept.row(row++) = F_.row(f);
  F_ = kept;
  return collapsed;
}

// Moves free vertex v where the smallest score around it is largest: candidates towards the apexes
// of the equilateral triangles over the opposite edges and the one-ring's centre, then a pattern
// search in the tangent plane from the best; each trial projected onto the surface, none tilting a
// face beyond within_tilt_limit.
Score Repair::move_to_best_ring(int v) {
  const std::vector<int>& ring = around_[v];
  const Eigen::Vector3d start = point(V_, v);
  Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero(), apexes = Eigen::Vector3d::Zero(), centre = Eigen::Vector3d::Zero();
  double edge_sum = 0;
  for (int g : ring) {
    int j = 0;
    while (F_(g, j) != v) ++j;
    const Eigen::Vector3d a = point(V_, F_(g, (j + 1) % 3)), b = point(V_, F_(g, (j + 2) % 3));
    const Eigen::Vector3d mid = 0.5 * (a + b), along = (b - a).normalized();
    Eigen::Vector3d up = start - mid;
    up -= up.dot(along) * along;
    if (up.norm() > 0) up.normalize();
    apexes += mid + 0.5 * std::sqrt(3.0) * (b - a).norm() * up;
    centre += mid;
    normal_sum += normal(triangle(g));
    edge_sum += (a - start).norm();
  }
  if (ring.empty() || normal_sum.norm() == 0) return kFolded;
  const double count = double(ring.size());
  const Eigen::Vector3d n = normal_sum.normalized();
  const std::vector<Triangle> before = triangles_around(v, start);
  auto ring_score = [&](const Eigen::Vector3d& x) {
    const std::vector<Triangle> moved = triangles_around(v, x);
    for (size_t i = 0; i < moved.size(); ++i) {
      const Eigen::Vector3d old_normal = normal(before[i]), new_normal = normal(moved[i]);
      if (!within_tilt_limit(old_normal, new_normal)) return kFolded;
    }
    return score(moved);
  };
  const Score current = score(before);
  Score best = current;
  Eigen::Vector3d best_place = start;
  auto consider = [&](const Eigen::Vector3d& target) {
    Eigen::Vector3d step = target - start;
    step -= step.dot(n) * n;
    const Eigen::Vector3d x = project_(v, start + step);
    const Score s = ring_score(x);
    if (s.improves(best)) best = s, best_place = x;
  };
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(apexes / count), Eigen::Vector3d(centre / count)})
    for (const double fraction : {1.0, 0.5, 0.25}) consider(start + fraction * (target - start));
  tangent_compass_search(n, kFirstStep * edge_sum / count, kSearchSteps, best_place, consider);
  project_(v, best_place);  // leaves the vertex's facet hint where it ends up
  V_.row(v) = best_place.transpose();
  return best;
}

int Repair::moves(const std::vector<int>& bad, Progress& progress) {
  index_faces();
  std::vector<char> tried(size_t(V_.rows()), 0);
  int moved = 0;
  for (int f : bad) {
    progress.check();
    for (int k = 0; k < 3; ++k) {
      const int v = F_(f, k);
      if (fixed_[v] || tried[v]) continue;  // free boundary vertices move too, as in the smoothing
      tried[v] = 1;
      const Eigen::Vector3d before = point(V_, v);
      move_to_best_ring(v);
      moved += point(V_, v) != before;
    }
  }
  return moved;
}

// Splits the longest free edge of faces under the targets whose corners are all pinned, at a new
// free vertex moved to its best place; kept when its one-ring scores better than the two faces did
// and has fewer faces under the targets.
int Repair::splits(const std::vector<int>& bad, Progress& progress) {
  int split = 0;
  std::optional<TriangleConnectivity> mesh;  // built when there is an edge to split
  for (int f : bad) {
    progress.check();
    const Triangle t = triangle(f);
    if (!score(t).bad() || !(pinned(F_(f, 0)) && pinned(F_(f, 1)) && pinned(F_(f, 2)))) continue;
    int longest = 0;
    for (int k = 1; k < 3; ++k)
      if ((t[(k + 1) % 3] - t[k]).squaredNorm() > (t[(longest + 1) % 3] - t[longest]).squaredNorm()) longest = k;
    const int a = F_(f, longest), b = F_(f, (longest + 1) % 3);
    if (locked_(a, b) || !tried_splits_.insert(edge_key(a, b)).second) continue;
    if (!mesh) mesh.emplace(F_);
    const int h = int(3 * f + longest), g = mesh->opposite(h);
    if (g < 0) continue;
    const std::vector<Triangle> pair{t, triangle(g / 3)};
    const Score pair_score = score(pair);
    const Eigen::MatrixXi saved = F_;
    const int m = int(V_.rows());
    V_.conservativeResize(m + 1, 3);
    V_.row(m) = project_(a, 0.5 * (point(V_, a) + point(V_, b))).transpose();
    fixed_.push_back(0);
    boundary_.push_back(0);
    mesh->split(h, m);
    F_ = mesh->F();
    index_faces();
    auto count_bad = [&](const std::vector<Triangle>& triangles) {
      return std::count_if(triangles.begin(), triangles.end(), [&](const Triangle& x) { return score(x).bad(); });
    };
    if (move_to_best_ring(m).improves(pair_score) &&
        count_bad(triangles_around(m, point(V_, m))) < count_bad(pair)) {
      ++split;
      continue;
    }
    F_ = saved;
    mesh.reset();
    V_.conservativeResize(m, 3);
    fixed_.pop_back();
    boundary_.pop_back();
  }
  return split;
}

}  // namespace

SmallAngleResult repair_small_angles(Eigen::MatrixXd& V, Eigen::MatrixXi& F, std::vector<char>& fixed,
                                     const std::function<bool(int a, int b)>& locked,
                                     const std::function<Eigen::Vector3d(int vertex, const Eigen::Vector3d& point)>& project,
                                     const SmallAngleOptions& options, Progress& progress) {
  Repair repair(V, F, fixed, locked, project, options);
  SmallAngleResult result;
  std::vector<int> bad = repair.bad_faces();
  for (int round = 0; round < options.rounds && !bad.empty(); ++round) {
    const int flips = repair.flips(bad);
    const int collapses = options.collapses ? repair.collapses(bad, progress) : 0;
    bad = repair.bad_faces();
    const int moves = repair.moves(bad, progress);
    const int splits = repair.splits(bad, progress);
    bad = repair.bad_faces();
    result.flips += flips, result.collapses += collapses, result.moves += moves, result.splits += splits;
    if (flips + collapses + moves + splits == 0) break;
  }
  result.remaining = int(bad.size());
  return result;
}

}  // namespace tessa
