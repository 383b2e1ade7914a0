#include "tessa/features.h"

#include "tessa/nearest_neighbors.h"
#include "tessa/polygon_edges.h"
#include "tessa/union_find.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_set>

namespace tessa {
namespace {

using Points = PointIndex<3>::Points;

constexpr double kPi = 3.14159265358979323846;
// Creases are real when they are long at the target resolution: shorter dangling branches
// (noise, tessellation of a smooth bend) and short isolated pieces are dropped, in edge lengths:
// a piece shorter than five edges would come out as a few seeds pinning thin triangles.
constexpr double kMinSpurEdges = 2;
constexpr double kMinCreaseEdges = 5;
// Crease networks this many edges long are a part's designed edges, to be kept crisp (feature_seeds).
constexpr double kMinCrispNetworkEdges = 50;
// Fixed seeds keep at least this fraction of the local edge length between them.
constexpr double kMinSeedSpacing = 0.7;
// ... and crease seeds at least this fraction of it from the edges of other curves.
constexpr double kMinCurveClearance = 0.5;

uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

// The edges of F with the faces on each (edge_corners / 3), and per vertex where its edges start
// (polygon_edges sorts the edges by their smaller vertex), to find the edge between two vertices.
struct EdgeFaces {
  PolygonEdges edges;
  EdgeCorners corners;
  std::vector<int> first_edge;  // edges of smaller vertex v: first_edge[v] .. first_edge[v + 1]

  int faces(Eigen::Index e) const { return corners.count(e); }
  int face(Eigen::Index e, int i) const { return corners.corner(e, i) / 3; }
  // The edge joining a and b, or -1.
  Eigen::Index find(int a, int b) const {
    if (a > b) std::swap(a, b);
    for (int e = first_edge[size_t(a)]; e < first_edge[size_t(a) + 1]; ++e)
      if (edges.E(e, 1) == b) return e;
    return -1;
  }
};

EdgeFaces edge_faces(const Eigen::MatrixXi& F, Eigen::Index vertices) {
  EdgeFaces out;
  out.edges = triangle_edges(F, vertices);
  out.corners = edge_corners(out.edges);
  const Eigen::Index edges = out.edges.E.rows();
  out.first_edge.assign(size_t(vertices) + 1, int(edges));
  for (Eigen::Index e = edges - 1; e >= 0; --e) out.first_edge[size_t(out.edges.E(e, 0))] = int(e);
  for (Eigen::Index v = vertices - 1; v >= 0; --v)
    out.first_edge[size_t(v)] = std::min(out.first_edge[size_t(v)], out.first_edge[size_t(v) + 1]);
  return out;
}

// The feature edges as an adjacency list.
struct FeatureGraph {
  std::vector<std::vector<int>> neighbours;
  std::vector<char> boundary;  // per vertex: on a boundary feature edge
  std::unordered_set<uint64_t> boundary_edges;
};

FeatureGraph feature_graph(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const EdgeFaces& edges,
                           const Eigen::MatrixX2i& sharp_edges, const FeatureOptions& options) {
  std::unordered_set<uint64_t> marked;
  for (Eigen::Index e = 0; e < sharp_edges.rows(); ++e) marked.insert(edge_key(sharp_edges(e, 0), sharp_edges(e, 1)));
  auto normal = [&](int f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    return Eigen::Vector3d((b - a).cross(c - a).normalized());
  };
  const double cos_limit = std::cos(std::min(options.feature_angle_deg, 180.0) * kPi / 180.0);
  FeatureGraph graph;
  graph.neighbours.resize(size_t(V.rows()));
  graph.boundary.assign(size_t(V.rows()), 0);
  for (Eigen::Index e = 0; e < edges.edges.E.rows(); ++e) {
    const int a = edges.edges.E(e, 0), b = edges.edges.E(e, 1), faces = edges.faces(e);
    const uint64_t key = edge_key(a, b);
    bool feature = marked.count(key) > 0;
    if (faces == 1 && options.boundaries) {
      feature = true;
      graph.boundary[a] = graph.boundary[b] = 1;
      graph.boundary_edges.insert(key);
    }
    if (faces == 2 && options.feature_angle_deg < 180 &&
        normal(edges.face(e, 0)).dot(normal(edges.face(e, 1))) < cos_limit)
      feature = true;
    if (faces > 2) feature = true;
    if (!feature) continue;
    graph.neighbours[a].push_back(b);
    graph.neighbours[b].push_back(a);
  }
  for (auto& n : graph.neighbours) std::sort(n.begin(), n.end());
  return graph;
}

void remove_feature_edge(FeatureGraph& g, int a, int b) {
  auto& na = g.neighbours[a];
  na.erase(std::remove(na.begin(), na.end(), b), na.end());
  auto& nb = g.neighbours[b];
  nb.erase(std::remove(nb.begin(), nb.end(), a), nb.end());
}

// Repeatedly removes crease branches that run from a dangling end to a junction over less than
// `min_length`. Branches touching a boundary stay.
void prune_crease_spurs(const Eigen::MatrixXd& V, FeatureGraph& g, double min_length) {
  std::vector<int> ends;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (g.neighbours[v].size() == 1 && !g.boundary[v]) ends.push_back(int(v));
  while (!ends.empty()) {
    const int end = ends.back();
    ends.pop_back();
    if (g.neighbours[end].size() != 1) continue;
    std::vector<int> path{end};
    double length = 0;
    bool boundary = false;
    int previous = -1, current = end;
    for (;;) {
      const auto& nb = g.neighbours[current];
      int next = -1;
      for (int w : nb)
        if (w != previous) next = w;
      if (next < 0) break;
      length += (V.row(current) - V.row(next)).norm();
      path.push_back(next);
      boundary = boundary || g.boundary[next];
      previous = current;
      current = next;
      if (g.neighbours[current].size() != 2 || g.boundary[current] || length >= min_length || current == end) break;
    }
    if (boundary || length >= min_length) continue;
    for (size_t k = 0; k + 1 < path.size(); ++k) remove_feature_edge(g, path[k], path[k + 1]);
    const int junction = path.back();
    if (g.neighbours[junction].size() == 1 && !g.boundary[junction]) ends.push_back(junction);
  }
}

// Removes connected crease networks (without boundary) shorter than `min_length` in all.
void drop_short_crease_components(const Eigen::MatrixXd& V, FeatureGraph& g, double min_length) {
  const Eigen::Index n = V.rows();
  std::vector<char> seen(size_t(n), 0);
  for (Eigen::Index start = 0; start < n; ++start) {
    if (seen[start] || g.neighbours[start].empty()) continue;
    std::vector<int> stack{int(start)}, members;
    seen[start] = 1;
    double length = 0;
    bool boundary = false;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      members.push_back(v);
      boundary = boundary || g.boundary[v];
      for (int w : g.neighbours[v]) {
        if (v < w) length += (V.row(v) - V.row(w)).norm();
        if (!seen[w]) seen[w] = 1, stack.push_back(w);
      }
    }
    if (!boundary && length < min_length)
      for (int v : members) g.neighbours[v].clear();
  }
}

// The point at arc length `distance` from v along the feature curve, leaving v towards `next`,
// stopping early at a vertex that is not a plain curve vertex.
Eigen::Vector3d walk(const Eigen::MatrixXd& V, const FeatureGraph& g, int v, int next, double distance) {
  int previous = v, current = next;
  double travelled = 0;
  for (size_t steps = 0; steps < size_t(V.rows()); ++steps) {
    const Eigen::Vector3d a = V.row(previous), b = V.row(current);
    const double length = (b - a).norm();
    if (travelled + length >= distance && length > 0) return a + (b - a) * ((distance - travelled) / length);
    travelled += length;
    if (g.neighbours[current].size() != 2 || current == v) return b;
    const int after = g.neighbours[current][0] == previous ? g.neighbours[current][1] : g.neighbours[current][0];
    previous = current;
    current = after;
  }
  return V.row(current);
}

// Per face, its sheet: the faces joined across edges that have two faces.
std::vector<int> face_sheets(const EdgeFaces& edges, Eigen::Index faces) {
  UnionFind joined(static_cast<size_t>(faces));
  for (Eigen::Index e = 0; e < edges.edges.E.rows(); ++e)
    if (edges.faces(e) == 2) joined.unite(edges.face(e, 0), edges.face(e, 1));
  std::vector<int> sheet(static_cast<size_t>(faces));
  for (Eigen::Index f = 0; f < faces; ++f) sheet[size_t(f)] = joined.find(int(f));
  return sheet;
}

}  // namespace

FeatureCurves detect_features(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixX2i& sharp_edges,
                              const FeatureOptions& options) {
  const EdgeFaces edges = edge_faces(F, V.rows());
  FeatureGraph g = feature_graph(V, F, edges, sharp_edges, options);
  const Eigen::Index n = V.rows();

  if (options.resolution > 0) {
    prune_crease_spurs(V, g, kMinSpurEdges * options.resolution);
    drop_short_crease_components(V, g, kMinCreaseEdges * options.resolution);
  }

  FeatureCurves curves;
  std::vector<char> corner(size_t(n), 0);
  const double cos_limit = std::cos(std::min(options.feature_angle_deg, 180.0) * kPi / 180.0);
  std::vector<std::pair<double, int>> candidates;  // (turn cosine, vertex) for curve vertices that turn
  for (Eigen::Index v = 0; v < n; ++v) {
    const auto& nb = g.neighbours[v];
    if (nb.empty()) continue;
    if (nb.size() != 2) {
      corner[v] = 1;
      continue;
    }
    // A corner turns at every scale; a smooth bend turns less over shorter arcs. Measure the turn
    // over arcs of h/2, h/4 and h/8 on each side: a corner turns by more than the angle on all three.
    const Eigen::Vector3d p = V.row(v);
    double turn = 1;  // the largest cosine of the three: the gentlest turn
    for (const double fraction : {0.5, 0.25, 0.125}) {
      const double r = fraction * options.resolution;
      const Eigen::Vector3d back = r > 0 ? walk(V, g, int(v), nb[0], r) : Eigen::Vector3d(V.row(nb[0]));
      const Eigen::Vector3d ahead = r > 0 ? walk(V, g, int(v), nb[1], r) : Eigen::Vector3d(V.row(nb[1]));
      const double c = (p - back).normalized().dot((ahead - p).normalized());
      turn = fraction == 0.5 ? c : std::max(turn, c);
      if (options.resolution <= 0) break;
    }
    if (turn < cos_limit) candidates.push_back({turn, int(v)});
  }
  // Of several turning vertices within 3/4 of an edge of each other (or of an end or junction), the
  // sharpest is the corner.
  std::sort(candidates.begin(), candidates.end());
  std::vector<int> accepted;
  for (Eigen::Index v = 0; v < n; ++v)
    if (corner[v]) accepted.push_back(int(v));
  const double r2 = 0.5625 * options.resolution * options.resolution;  // (3h/4)²
  for (const auto& [c, v] : candidates) {
    bool near = false;
    for (int w : accepted) near = near || (V.row(v) - V.row(w)).squaredNorm() < r2;
    if (!near) accepted.push_back(v), corner[v] = 1;
  }

  // Chains from corner to corner, then the loops without corners.
  const std::vector<int> sheet_of_face = face_sheets(edges, F.rows());
  std::unordered_set<uint64_t> visited;
  auto follow = [&](int start, int next) {
    std::vector<int> chain{start};
    int previous = start, current = next;
    visited.insert(edge_key(previous, current));
    while (!corner[current] && current != start) {
      chain.push_back(current);
      const auto& nb = g.neighbours[current];
      const int after = nb[0] == previous ? nb[1] : nb[0];
      previous = current;
      current = after;
      visited.insert(edge_key(previous, current));
    }
    const bool closed = current == start && !corner[start];
    if (!closed) chain.push_back(current);
    curves.boundary.push_back(g.boundary_edges.count(edge_key(chain[0], chain.size() > 1 ? chain[1] : current)) > 0);
    const Eigen::Index edge = edges.find(chain[0], chain.size() > 1 ? chain[1] : current);
    curves.sheet.push_back(edge >= 0 ? sheet_of_face[size_t(edges.face(edge, 0))] : -1);
    curves.chains.push_back(std::move(chain));
    curves.closed.push_back(closed);
  };
  for (Eigen::Index v = 0; v < n; ++v) {
    if (!corner[v]) continue;
    curves.corners.push_back(int(v));
    for (int w : g.neighbours[v])
      if (!visited.count(edge_key(int(v), w))) follow(int(v), w);
  }
  for (Eigen::Index v = 0; v < n; ++v)
    if (g.neighbours[v].size() == 2 && !corner[v] && !visited.count(edge_key(int(v), g.neighbours[v][0])))
      follow(int(v), g.neighbours[v][0]);
  return curves;
}

namespace {

// A polyline with arc lengths and a density per vertex, linear on each segment.
struct Curve {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> arc;      // arc length at each point
  std::vector<double> density;  // 1D density at each point

  double length() const { return arc.back(); }
  Eigen::Vector3d at(double s) const {
    const size_t first_after = size_t(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    const size_t k = std::clamp<size_t>(first_after, 1, points.size() - 1) - 1;
    const double span = arc[k + 1] - arc[k];
    const double t = span > 0 ? std::clamp((s - arc[k]) / span, 0.0, 1.0) : 0.0;
    return points[k] + t * (points[k + 1] - points[k]);
  }
  // ∫ρ and ∫ρ·s over [a, b] (a <= b, within the curve).
  std::pair<double, double> moments(double a, double b) const {
    double mass = 0, moment = 0;
    for (size_t k = 0; k + 1 < points.size(); ++k) {
      const double lo = std::max(a, arc[k]), hi = std::min(b, arc[k + 1]);
      if (hi <= lo) continue;
      const double span = arc[k + 1] - arc[k];
      auto rho = [&](double s) { return density[k] + (density[k + 1] - density[k]) * (s - arc[k]) / span; };
      const double r0 = rho(lo), r1 = rho(hi), w = hi - lo;
      mass += 0.5 * (r0 + r1) * w;
      moment += w * (r0 * (2 * lo + hi) + r1 * (lo + 2 * hi)) / 6.0;
    }
    return {mass, moment};
  }
  // The same over [a, b] on a closed curve, a and b within one length of [0, L].
  std::pair<double, double> periodic_moments(double a, double b) const {
    const double L = length();
    if (a < 0) {
      const auto [m0, s0] = moments(a + L, L);
      const auto [m1, s1] = moments(0, b);
      return {m0 + m1, s0 - L * m0 + s1};
    }
    if (b > L) {
      const auto [m0, s0] = moments(a, L);
      const auto [m1, s1] = moments(0, b - L);
      return {m0 + m1, s0 + s1 + L * m1};
    }
    return moments(a, b);
  }
};

// The density at vertex v (empty: uniform), clamped away from zero.
double density_at(const Eigen::VectorXd& density, int v) { return density.size() ? std::max(density[v], 1e-12) : 1.0; }

// The spacing of seeds at vertex v: edge_length · ρ^(-1/4).
double spacing_at(const Eigen::VectorXd& density, int v, double edge_length) {
  return edge_length / std::pow(density_at(density, v), 0.25);
}

// Seeds on sheets `a` and `b` (-1: any sheet) can crowd each other.
bool same_sheet(int a, int b) { return a < 0 || b < 0 || a == b; }

// The sheet of each corner: that of the open chains ending there, -1 where they differ.
std::map<int, int> corner_sheets(const FeatureCurves& curves) {
  std::map<int, int> sheet;
  for (size_t c = 0; c < curves.chains.size(); ++c) {
    if (curves.closed[c]) continue;
    const int chain_sheet = c < curves.sheet.size() ? curves.sheet[c] : -1;
    for (const int v : {curves.chains[c].front(), curves.chains[c].back()}) {
      const auto [it, first] = sheet.emplace(v, chain_sheet);
      if (!first && it->second != chain_sheet) it->second = -1;
    }
  }
  return sheet;
}

// Corners of boundaries closer than kMinSeedSpacing of their spacing (a scan's creases ending on its
// rim side by side) cannot both keep their seeds, and feature_seeds drops the later one. Cut there,
// the rim lost the seeds of the shorter chain's end with it, and the output's boundary edge skipped
// them: a chord across the turn. Where such a corner joins two boundary chains, they become one
// chain through it, seeded along the whole of it. The corners that give way are those feature_seeds
// would drop: boundary corners go first, in order, each against those kept before it.
FeatureCurves boundaries_joined_at_crowded_corners(const Eigen::MatrixXd& V, const FeatureCurves& curves,
                                                   const Eigen::VectorXd& density, double edge_length) {
  std::map<int, std::vector<size_t>> boundary_ends;  // per corner, the boundary chains ending there
  for (size_t c = 0; c < curves.chains.size(); ++c)
    if (curves.boundary[c] && !curves.closed[c])
      for (const int v : {curves.chains[c].front(), curves.chains[c].back()}) boundary_ends[v].push_back(c);
  const std::map<int, int> sheet = corner_sheets(curves);
  std::vector<int> kept, crowded;
  for (const int v : curves.corners) {
    if (!boundary_ends.count(v)) continue;
    const double limit = kMinSeedSpacing * spacing_at(density, v, edge_length);
    const bool near = std::any_of(kept.begin(), kept.end(), [&](int u) {
      return (V.row(v) - V.row(u)).norm() < limit && same_sheet(sheet.at(v), sheet.at(u));
    });
    (near ? crowded : kept).push_back(v);
  }
  FeatureCurves out = curves;
  std::vector<char> alive(curves.chains.size(), 1);
  bool joined = false;
  for (const int v : crowded) {
    std::vector<size_t>& ends = boundary_ends[v];
    if (ends.size() != 2) continue;
    const size_t a = ends[0], b = ends[1];
    std::vector<int>& chain = out.chains[a];
    if (a == b) {  // a loop whose only corner gives way
      chain.pop_back();
      out.closed[a] = 1;
    } else {
      std::vector<int> next = out.chains[b];
      if (chain.back() != v) std::reverse(chain.begin(), chain.end());
      if (next.front() != v) std::reverse(next.begin(), next.end());
      chain.insert(chain.end(), next.begin() + 1, next.end());
      alive[b] = 0;
      if (chain.front() == chain.back()) {
        chain.pop_back();
        out.closed[a] = 1;
      }
      for (size_t& c : boundary_ends[next.back()]) c = c == b ? a : c;
    }
    ends.clear();
    joined = true;
  }
  if (!joined) return curves;
  FeatureCurves compact;
  for (size_t c = 0; c < out.chains.size(); ++c) {
    if (!alive[c]) continue;
    compact.chains.push_back(std::move(out.chains[c]));
    compact.closed.push_back(out.closed[c]);
    compact.boundary.push_back(out.boundary[c]);
    if (c < out.sheet.size()) compact.sheet.push_back(out.sheet[c]);
  }
  // A corner joined through stays one where other chains still end.
  std::unordered_set<int> ends;
  for (size_t c = 0; c < compact.chains.size(); ++c)
    if (!compact.closed[c]) ends.insert(compact.chains[c].front()), ends.insert(compact.chains[c].back());
  for (const int v : curves.corners)
    if (ends.count(v) || !boundary_ends.count(v) || !boundary_ends.at(v).empty()) compact.corners.push_back(v);
  return compact;
}

}  // namespace

FeatureSeeds feature_seeds(const Eigen::MatrixXd& V, const FeatureCurves& detected, const Eigen::VectorXd& density,
                           double edge_length, bool whole_creases) {
  const FeatureCurves curves = boundaries_joined_at_crowded_corners(V, detected, density, edge_length);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> spacing;                // target spacing at each seed
  std::vector<std::vector<int>> chain_seeds;  // per chain, its seeds in order
  std::vector<int> sheet;                     // per seed, its chain's sheet (-1: any sheet)
  std::vector<double> chain_edges_count;      // per chain, its length in local edge lengths
  std::map<int, int> seed_of_corner;
  FeatureSeeds out;
  out.points.resize(0, 3);
  auto corner_seed = [&](int v) {
    const auto it = seed_of_corner.find(v);
    if (it != seed_of_corner.end()) return it->second;
    points.push_back(V.row(v));
    spacing.resize(points.size(), edge_length);
    return seed_of_corner[v] = int(points.size()) - 1;
  };
  for (int v : curves.corners) corner_seed(v);

  for (size_t c = 0; c < curves.chains.size(); ++c) {
    const std::vector<int>& chain = curves.chains[c];
    const bool closed = curves.closed[c];
    Curve curve;
    std::vector<double> size_density;  // ρ^(1/4): seeds per unit length ∝ this
    for (size_t k = 0; k <= chain.size() - (closed ? 0 : 1); ++k) {
      const int v = chain[k % chain.size()];
      curve.points.push_back(V.row(v));
      const double rho = density_at(density, v);
      size_density.push_back(std::pow(rho, 0.25));
      curve.density.push_back(std::pow(rho, 0.75));  // 1D CVT spacing ∝ ρ1D^(-1/3) = ρ^(-1/4)
      curve.arc.push_back(k == 0 ? 0.0 : curve.arc.back() + (curve.points[k] - curve.points[k - 1]).norm());
    }
    // Seeds per chain from ∫ρ^(1/4) ds / h, and their initial arc positions at equal increments of it.
    std::vector<double> count_integral{0.0};
    for (size_t k = 1; k < curve.points.size(); ++k)
      count_integral.push_back(count_integral.back() + 0.5 * (size_density[k] + size_density[k - 1]) *
                                                           (curve.arc[k] - curve.arc[k - 1]));
    const double total = count_integral.back() / edge_length;
    chain_edges_count.push_back(total);
    const int segments = std::max(closed ? 3 : 1, int(std::lround(total)));
    const int interior = closed ? segments : segments - 1;
    std::vector<double> s(static_cast<size_t>(interior));
    for (int q = 0; q < interior; ++q) {
      const double target = count_integral.back() * (closed ? double(q) : double(q + 1)) / segments;
      const size_t k = std::min(curve.points.size() - 1,
                                size_t(std::lower_bound(count_integral.begin(), count_integral.end(), target) - count_integral.begin()));
      const size_t j = k == 0 ? 0 : k - 1;
      const double span = count_integral[j + 1] - count_integral[j];
      const double t = span > 0 ? (target - count_integral[j]) / span : 0.0;
      s[size_t(q)] = curve.arc[j] + t * (curve.arc[j + 1] - curve.arc[j]);
    }
    // 1D Lloyd: each seed to the centroid of its interval; the ends of an open chain stay fixed.
    const double L = curve.length();
    for (int iteration = 0; iteration < 20 && interior > 0 && L > 0; ++iteration) {
      std::vector<double> next(s);
      for (int q = 0; q < interior; ++q) {
        const double before = q > 0 ? s[q - 1] : (closed ? s[interior - 1] - L : 0.0);
        const double after = q + 1 < interior ? s[q + 1] : (closed ? s[0] + L : L);
        const auto [mass, moment] = curve.periodic_moments(0.5 * (before + s[q]), 0.5 * (s[q] + after));
        if (mass > 0) next[q] = closed ? std::fmod(moment / mass + L, L) : moment / mass;
      }
      s.swap(next);
      if (closed) std::sort(s.begin(), s.end());
    }
    std::vector<int> ids;
    if (!closed) ids.push_back(corner_seed(chain.front()));
    for (double arc : s) {
      points.push_back(curve.at(arc));
      const size_t k = std::min(curve.points.size() - 1, size_t(std::lower_bound(curve.arc.begin(), curve.arc.end(), arc) -
                                                                 curve.arc.begin()));
      spacing.resize(points.size(), edge_length);
      spacing.back() = edge_length / size_density[k];
      sheet.resize(points.size(), -1);
      sheet.back() = c < curves.sheet.size() ? curves.sheet[c] : -1;
      ids.push_back(int(points.size()) - 1);
    }
    if (!closed) ids.push_back(corner_seed(chain.back()));
    chain_seeds.push_back(std::move(ids));
  }
  spacing.resize(points.size(), edge_length);
  sheet.resize(points.size(), -1);
  // A corner is on the sheet of its chains (on any, where they differ).
  const std::map<int, int> sheet_of_corner = corner_sheets(curves);
  for (const auto& [v, seed] : seed_of_corner) {
    const auto it = sheet_of_corner.find(v);
    sheet[size_t(seed)] = it == sheet_of_corner.end() ? -1 : it->second;
  }
  auto same_sheet_seeds = [&](size_t a, size_t b) { return same_sheet(sheet[a], sheet[b]); };
  for (const auto& [v, seed] : seed_of_corner)
    spacing[seed] = spacing_at(density, v, edge_length);

  // Creases joined at their corners make networks: a CAD part's edges run for hundreds of edge
  // lengths, a scan's folds or an animal's nostrils for a few dozen at most.
  const size_t chains = chain_seeds.size();
  UnionFind network(chains);
  std::map<int, size_t> chain_at_corner;
  for (size_t c = 0; c < chains; ++c) {
    if (curves.boundary[c] || curves.closed[c]) continue;
    for (const int v : {curves.chains[c].front(), curves.chains[c].back()}) {
      const auto [it, first] = chain_at_corner.emplace(v, c);
      if (!first) network.unite(int(c), int(it->second));
    }
  }
  std::vector<double> network_edges_count(chains, 0.0);
  for (size_t c = 0; c < chains; ++c) network_edges_count[size_t(network.find(int(c)))] += chain_edges_count[c];
  auto crisp = [&](size_t c) { return network_edges_count[size_t(network.find(int(c)))] >= kMinCrispNetworkEdges; };
  // The edges of chain c between the seeds that `kept` keeps: consecutive ones, across dropped ones
  // on a boundary (it must stay whole) and on a crease, unless the crease is short and its network
  // small: there an edge twice as long as its neighbours would pin thin triangles, and the free
  // seeds follow the crease as well.
  auto chain_edges = [&](size_t c, const auto& kept) {
    std::vector<std::pair<int, int>> edges;
    const bool whole = whole_creases || curves.boundary[c] || chain_edges_count[c] >= kMinCreaseEdges || crisp(c);
    int first = -1, previous = -1, count = 0;
    bool gap = false, gap_before_first = false;
    for (const int id : chain_seeds[c]) {
      if (!kept(id)) {
        gap = true;
        continue;
      }
      if (id == previous) continue;
      if (previous < 0) first = id, gap_before_first = gap;
      else if (whole || !gap) edges.emplace_back(previous, id);
      previous = id;
      gap = false;
      ++count;
    }
    if (curves.closed[c] && count > 2 && (whole || !(gap || gap_before_first))) edges.emplace_back(previous, first);
    return edges;
  };

  // Fixed seeds much closer than an edge length (parallel creases, a corner next to a curve)
  // would pin thin triangles: of such pairs, keep the corners of boundaries first, then boundary
  // seeds (the boundary must stay whole: the end of a crease beside it gives way, else the
  // boundary edge would skip a seed and cut across the rim), then other corners, then crease seeds.
  Points all(Eigen::Index(points.size()), 3);
  for (size_t k = 0; k < points.size(); ++k) all.row(Eigen::Index(k)) = points[k].transpose();
  std::vector<int> new_index(points.size(), -1);
  if (!points.empty()) {
    const PointIndex<3> index(all);
    std::vector<uint32_t> near(32);
    std::vector<double> near_d2(32);
    std::vector<int> rank(points.size(), 3);  // in that order, from 0
    std::vector<char> on_boundary(points.size(), 0);
    for (size_t c = 0; c < chain_seeds.size(); ++c)
      if (curves.boundary[c])
        for (int id : chain_seeds[c]) rank[id] = 1, on_boundary[id] = 1;
    for (const auto& [v, seed] : seed_of_corner) rank[seed] = on_boundary[seed] ? 0 : 2;
    std::vector<int> order(points.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank[a] < rank[b]; });
    std::vector<char> accepted(points.size(), 0);
    for (const int k : order) {
      const double limit = kMinSeedSpacing * spacing[k];
      const int found = index.nearest(all.row(Eigen::Index(k)).data(), 32, near.data(), near_d2.data());
      bool crowded = false;
      for (int q = 0; q < found && !crowded; ++q)
        crowded = int(near[q]) != k && accepted[near[q]] && near_d2[q] < limit * limit && same_sheet_seeds(size_t(k), near[q]);
      accepted[k] = !crowded;
    }
    // A seed off the boundary next to another curve's edge (a noisy crease running into a
    // boundary) would make a flat triangle with that edge's ends.
    std::vector<std::pair<int, int>> segments;
    for (size_t c = 0; c < chain_seeds.size(); ++c) {
      const auto edges = chain_edges(c, [&](int id) { return accepted[size_t(id)] != 0; });
      segments.insert(segments.end(), edges.begin(), edges.end());
    }
    for (size_t k = 0; k < points.size(); ++k) {
      if (!accepted[k] || on_boundary[k]) continue;
      for (const auto& [a, b] : segments) {
        if (a == int(k) || b == int(k) || !same_sheet_seeds(k, size_t(a))) continue;
        const Eigen::Vector3d pa = points[a], pb = points[b], p = points[k];
        const double span2 = (pb - pa).squaredNorm();
        if (span2 == 0) continue;
        const double t = std::clamp((p - pa).dot(pb - pa) / span2, 0.0, 1.0);
        if ((pa + t * (pb - pa) - p).norm() < kMinCurveClearance * spacing[k]) {
          accepted[k] = 0;
          break;
        }
      }
    }
    int kept = 0;
    for (size_t k = 0; k < points.size(); ++k)
      if (accepted[k]) new_index[k] = kept++;
    out.points.resize(kept, 3);
    for (size_t k = 0; k < points.size(); ++k)
      if (new_index[k] >= 0) out.points.row(new_index[k]) = all.row(Eigen::Index(k));
  }
  for (size_t c = 0; c < chain_seeds.size(); ++c) {
    for (const auto& [a, b] : chain_edges(c, [&](int id) { return new_index[size_t(id)] >= 0; }))
      out.edges.emplace_back(new_index[size_t(a)], new_index[size_t(b)]);
    out.boundary_edge.resize(out.edges.size(), curves.boundary[c]);
  }
  return out;
}

}  // namespace tessa
