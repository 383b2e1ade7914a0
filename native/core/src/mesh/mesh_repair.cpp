#include "tessa/mesh_repair.h"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <numeric>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "tessa/polygon_edges.h"
#include "tessa/quality.h"
#include "tessa/topology.h"
#include "tessa/union_find.h"

namespace tessa {
namespace {

uint64_t undirected(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

}  // namespace

Eigen::MatrixXi remove_nonmanifold_faces(const Eigen::MatrixXi& F) {
  const PolygonEdges edges = triangle_edges(F, F.size() ? F.maxCoeff() + 1 : 0);
  const EdgeCorners on = edge_corners(edges);
  std::vector<char> kept(size_t(F.rows()), 1), bad(size_t(edges.E.rows()));
  for (bool changed = true; changed;) {
    changed = false;
    // An edge is bad with more than two kept faces on it, or two that run the same way.
    for (Eigen::Index e = 0; e < edges.E.rows(); ++e) {
      int faces = 0, forward = 0;
      for (int i = 0; i < on.count(e); ++i) {
        const int c = on.corner(e, i);
        if (!kept[size_t(c / 3)]) continue;
        ++faces;
        forward += F(c / 3, c % 3) == edges.E(e, 0);
      }
      bad[size_t(e)] = faces > 2 || forward > 1 || faces - forward > 1;
    }
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      if (!kept[f]) continue;
      for (int k = 0; k < 3 && kept[f]; ++k)
        if (bad[size_t(edges.corner_edge[3 * f + k])]) kept[f] = 0, changed = true;
    }
  }
  Eigen::MatrixXi out(std::count(kept.begin(), kept.end(), 1), 3);
  Eigen::Index row = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (kept[f]) out.row(row++) = F.row(f);
  return out;
}

Eigen::MatrixXi drop_extra_closed_components(const Eigen::MatrixXi& F, long long components, long long max_vertices) {
  const int n = F.size() ? F.maxCoeff() + 1 : 0;
  UnionFind sets{size_t(n)};
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) sets.unite(F(f, k), F(f, (k + 1) % 3));
  const PolygonEdges edges = triangle_edges(F, n);
  const EdgeCorners on = edge_corners(edges);
  struct Component {
    long long vertices = 0;
    bool closed = true;
    Eigen::Index last_face = -1;
  };
  std::unordered_map<int, Component> parts;
  std::vector<char> used(size_t(n), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      Component& c = parts[sets.find(F(f, k))];
      if (!used[size_t(F(f, k))]) used[size_t(F(f, k))] = 1, ++c.vertices;
      c.closed = c.closed && on.count(edges.corner_edge[3 * f + k]) == 2;
      c.last_face = f;
    }
  std::vector<std::pair<int, Component>> bubbles;
  for (const auto& [root, c] : parts)
    if (c.closed && c.vertices <= max_vertices) bubbles.emplace_back(root, c);
  std::sort(bubbles.begin(), bubbles.end(), [](const auto& a, const auto& b) {
    return a.second.vertices != b.second.vertices ? a.second.vertices < b.second.vertices
                                                  : a.second.last_face > b.second.last_face;
  });
  std::unordered_set<int> dropped;
  for (size_t i = 0; i < bubbles.size() && (long long)(parts.size() - dropped.size()) > components; ++i)
    dropped.insert(bubbles[i].first);
  if (dropped.empty()) return F;
  Eigen::MatrixXi kept(F.rows(), 3);
  Eigen::Index rows = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!dropped.count(sets.find(F(f, 0)))) kept.row(rows++) = F.row(f);
  kept.conservativeResize(rows, 3);
  return kept;
}

namespace {

// Copies closer than this fraction of their edges along the loop are one point.
constexpr double kCopiesMeet = 0.25;

// Splits boundary loops (`loops`, of original vertex ids) where they pass two copies of one vertex:
// see fill_boundary_gaps. Renames the merged copies in F and in `renamed`.
std::vector<std::vector<int>> join_copies_on_loops(const Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                                                   std::vector<std::vector<int>> loops,
                                                   const std::vector<int>& origin, std::vector<int>& renamed,
                                                   const std::function<bool(int a, int b)>& keep) {
  std::vector<std::vector<int>> faces_of = vertex_faces(F, (long long)renamed.size());
  auto neighbours = [&](int v) {
    std::vector<int> around;
    for (int f : faces_of[size_t(v)])
      for (int k = 0; k < 3; ++k)
        if (F(f, k) != v) around.push_back(F(f, k));
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    return around;
  };
  std::vector<std::vector<int>> done;
  while (!loops.empty()) {
    std::vector<int> loop = std::move(loops.back());
    loops.pop_back();
    const size_t n = loop.size();
    // Where a loop keeps some of its edges, the copies are on the boundary, and a merge would pull
    // it straight.
    bool split = false, kept_edges = false;
    for (size_t k = 0; k < n; ++k) kept_edges = kept_edges || keep(loop[k], loop[(k + 1) % n]);
    for (size_t i = 0; i < n && !split && !kept_edges; ++i) {
      const int p = renamed[size_t(loop[i])];
      if (origin[size_t(p)] < 0) continue;
      for (size_t j = i + 1; j < n && !split; ++j) {
        const int q = renamed[size_t(loop[j])];
        if (q == p || origin[size_t(q)] != origin[size_t(p)]) continue;
        // Pieces of one cell may lie apart (on either side of a fold): only copies that meet join.
        const double reach = kCopiesMeet * std::min({(V.row(p) - V.row(renamed[size_t(loop[i + 1])])).norm(),
                                                     (V.row(q) - V.row(renamed[size_t(loop[j - 1])])).norm()});
        if ((V.row(p) - V.row(q)).norm() > reach) continue;
        // Joined, p and q may share only the middle of a side that runs out and straight back.
        std::vector<int> shared, allowed;
        if (j == i + 2) allowed.push_back(renamed[size_t(loop[i + 1])]);
        if (n - j + i == 2) allowed.push_back(renamed[size_t(loop[(j + 1) % n])]);
        const std::vector<int> around_p = neighbours(p), around_q = neighbours(q);
        std::set_intersection(around_p.begin(), around_p.end(), around_q.begin(), around_q.end(),
                              std::back_inserter(shared));
        std::sort(allowed.begin(), allowed.end());
        if (!std::includes(allowed.begin(), allowed.end(), shared.begin(), shared.end())) continue;
        const int kept = origin[size_t(q)] == q ? q : p, merged = kept == p ? q : p;
        for (int f : faces_of[size_t(merged)])
          for (int k = 0; k < 3; ++k)
            if (F(f, k) == merged) F(f, k) = kept;
        faces_of[size_t(kept)].insert(faces_of[size_t(kept)].end(), faces_of[size_t(merged)].begin(),
                                      faces_of[size_t(merged)].end());
        faces_of[size_t(merged)].clear();
        for (int& r : renamed)
          if (r == merged) r = kept;
        // The two sides, each closed at the joined vertex; a side that runs out and back is closed.
        std::vector<int> first(loop.begin() + long(i), loop.begin() + long(j)), second(loop.begin() + long(j), loop.end());
        second.insert(second.end(), loop.begin(), loop.begin() + long(i));
        for (std::vector<int>* side : {&first, &second})
          if (side->size() >= 3) loops.push_back(std::move(*side));
        split = true;
      }
    }
    if (!split) done.push_back(std::move(loop));
  }
  return done;
}

}  // namespace

Eigen::MatrixXi fill_boundary_gaps(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                   const std::function<bool(int a, int b)>& keep,
                                   const std::function<bool(int v)>& anchor, const std::vector<int>& origin) {
  Eigen::MatrixXi joined = F;
  std::vector<int> renamed(size_t(V.rows()));
  std::iota(renamed.begin(), renamed.end(), 0);
  const std::vector<std::vector<int>> loops =
      origin.empty() ? boundary_loops(F) : join_copies_on_loops(V, joined, boundary_loops(F), origin, renamed, keep);
  std::unordered_set<uint64_t> edges;
  for (Eigen::Index f = 0; f < joined.rows(); ++f)
    for (int k = 0; k < 3; ++k) edges.insert(undirected(joined(f, k), joined(f, (k + 1) % 3)));
  std::vector<Eigen::Vector3i> added;
  auto quality = [&](int a, int b, int c) {
    return triangle_quality(V.row(a).transpose(), V.row(b).transpose(), V.row(c).transpose());
  };
  // Closes the open polygon path[0] → ... → path.back() (boundary half-edges of existing faces)
  // together with the chord back from its last vertex to its first.
  auto fill = [&](std::vector<int> ring) {
    for (int& v : ring) v = renamed[size_t(v)];
    while (ring.size() >= 3) {
      int best = -1;
      double best_quality = -1;
      for (size_t i = 0; i < ring.size(); ++i) {
        const int a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i], c = ring[(i + 1) % ring.size()];
        if (ring.size() > 3 && edges.count(undirected(a, c))) continue;
        const double q = quality(a, b, c);
        if (q > best_quality) best_quality = q, best = int(i);
      }
      if (best < 0) return;
      const size_t i = size_t(best);
      const int a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i], c = ring[(i + 1) % ring.size()];
      added.emplace_back(c, b, a);  // runs against the loop, like the faces across it
      edges.insert(undirected(a, c));
      ring.erase(ring.begin() + long(i));
    }
  };
  for (const std::vector<int>& loop : loops) {
    const size_t n = loop.size();
    std::vector<size_t> anchors;
    for (size_t k = 0; k < n; ++k)
      if (anchor(loop[k])) anchors.push_back(k);
    // A kept edge joins two anchors, so a loop with fewer has none to keep.
    if (anchors.size() < 2) {
      fill(loop);
      continue;
    }
    // Between consecutive anchors, the path is either one kept edge or a gap to close.
    for (size_t a = 0; a < anchors.size(); ++a) {
      const size_t from = anchors[a], to = anchors[(a + 1) % anchors.size()];
      std::vector<int> path{loop[from]};
      bool all_kept = true;
      for (size_t k = from; path.size() == 1 || k != to;) {
        all_kept = all_kept && keep(loop[k], loop[(k + 1) % n]);
        k = (k + 1) % n;
        path.push_back(loop[k]);
        if (k == to) break;
      }
      if (!all_kept && path.size() >= 3) fill(path);
    }
  }
  Eigen::MatrixXi out(joined.rows() + Eigen::Index(added.size()), 3);
  out.topRows(joined.rows()) = joined;
  for (size_t t = 0; t < added.size(); ++t) out.row(joined.rows() + Eigen::Index(t)) = added[t].transpose();
  return out;
}

std::vector<int> split_nonmanifold_vertices(Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  // Corners around a vertex are in one fan when joined across the edges their faces share.
  std::vector<int> parent(size_t(F.rows()) * 3);
  for (size_t c = 0; c < parent.size(); ++c) parent[c] = int(c);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto unite = [&](int x, int y) { parent[find(x)] = find(y); };
  const std::vector<int> partner = edge_partners(triangle_edges(F, V.rows()));
  auto next = [](int c) { return c - c % 3 + (c + 1) % 3; };
  for (int c = 0; c < int(partner.size()); ++c) {
    const int d = partner[size_t(c)];  // c runs from a to b; d from b to a when the two agree
    if (d < c || F(c / 3, c % 3) != F(next(d) / 3, next(d) % 3)) continue;
    unite(c, next(d));  // the corners at a
    unite(next(c), d);  // the corners at b
  }
  std::vector<int> source(size_t(V.rows()));
  for (size_t v = 0; v < source.size(); ++v) source[v] = int(v);
  std::vector<int> fan_of_vertex(size_t(V.rows()), -1);  // the first fan root seen at each vertex
  std::unordered_map<int, int> copy_of_fan;
  std::vector<Eigen::RowVector3d> added;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k), root = find(int(3 * f + k));
      if (fan_of_vertex[v] < 0) fan_of_vertex[v] = root;
      if (fan_of_vertex[v] == root) continue;
      auto it = copy_of_fan.find(root);
      if (it == copy_of_fan.end()) {
        it = copy_of_fan.emplace(root, int(V.rows() + Eigen::Index(added.size()))).first;
        added.push_back(V.row(v));
        source.push_back(v);
      }
      F(f, k) = it->second;
    }
  if (added.empty()) return source;
  const Eigen::Index n = V.rows();
  V.conservativeResize(n + Eigen::Index(added.size()), 3);
  for (size_t k = 0; k < added.size(); ++k) V.row(n + Eigen::Index(k)) = added[k];
  std::vector<char> split(size_t(V.rows()), 0);
  for (size_t v = size_t(n); v < source.size(); ++v) split[v] = split[source[v]] = 1;
  Eigen::MatrixXd centre = Eigen::MatrixXd::Zero(V.rows(), 3);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (split[F(f, k)]) {
        centre.row(F(f, k)) += (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
        count[F(f, k)] += 1;
      }
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (split[v] && count[v] > 0) V.row(v) += 0.01 * (centre.row(v) / count[v] - V.row(v));
  return source;
}

}  // namespace tessa
