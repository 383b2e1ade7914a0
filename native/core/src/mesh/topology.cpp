#include "tessa/topology.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "tessa/mesh.h"
#include "tessa/union_find.h"

namespace tessa {
namespace {

uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

// Faces that use a vertex twice have no well-defined edges; the combinatorics skip them.
bool is_proper(const Eigen::MatrixXi& F, Eigen::Index f) {
  return F(f, 0) != F(f, 1) && F(f, 1) != F(f, 2) && F(f, 2) != F(f, 0);
}

// Every edge of every proper face, grouped: the faces sharing an edge are consecutive.
struct EdgeTable {
  struct Entry {
    uint64_t key;
    int face;
    bool operator<(const Entry& o) const { return key != o.key ? key < o.key : face < o.face; }
  };
  std::vector<Entry> entries;
  std::vector<size_t> group_begin;  // start of each edge's group in entries, plus an end sentinel

  explicit EdgeTable(const Eigen::MatrixXi& F) {
    entries.reserve(size_t(F.rows()) * 3);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      if (!is_proper(F, f)) continue;
      for (int k = 0; k < 3; ++k) entries.push_back({edge_key(F(f, k), F(f, (k + 1) % 3)), int(f)});
    }
    tbb::parallel_sort(entries.begin(), entries.end());
    for (size_t i = 0; i < entries.size(); ++i)
      if (i == 0 || entries[i].key != entries[i - 1].key) group_begin.push_back(i);
    group_begin.push_back(entries.size());
  }
  size_t edges() const { return group_begin.size() - 1; }
  size_t group_size(size_t e) const { return group_begin[e + 1] - group_begin[e]; }
  uint64_t key(size_t e) const { return entries[group_begin[e]].key; }
  // The edge with this key, or npos.
  size_t find(uint64_t key) const {
    const auto it = std::lower_bound(entries.begin(), entries.end(), Entry{key, -1});
    if (it == entries.end() || it->key != key) return npos;
    return std::upper_bound(group_begin.begin(), group_begin.end(), size_t(it - entries.begin())) -
           group_begin.begin() - 1;
  }
  static constexpr size_t npos = size_t(-1);
};

int third_vertex(const Eigen::MatrixXi& F, int f, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (F(f, k) != a && F(f, k) != b) return F(f, k);
  return -1;
}

// Walks each boundary loop by rotating around its vertices through the faces, which stays correct
// where two loops touch at a vertex (an ordering by vertex alone would merge them).
std::vector<std::vector<int>> walk_boundary_loops(const Eigen::MatrixXi& F, const EdgeTable& table) {
  std::vector<char> visited(table.edges(), 0);
  std::vector<std::vector<int>> loops;
  const size_t max_rotation = size_t(F.rows()) + 1;
  for (size_t e0 = 0; e0 < table.edges(); ++e0) {
    if (table.group_size(e0) != 1 || visited[e0]) continue;
    const int f0 = table.entries[table.group_begin[e0]].face;
    // Start along the face's orientation, so the loop keeps the surface on its left.
    int a = -1, b = -1;
    for (int k = 0; k < 3; ++k)
      if (edge_key(F(f0, k), F(f0, (k + 1) % 3)) == table.key(e0)) {
        a = F(f0, k);
        b = F(f0, (k + 1) % 3);
      }
    std::vector<int> loop{a};
    visited[e0] = 1;
    int face = f0;
    for (;;) {
      // Rotate around b from edge {a, b} of `face` to the next boundary edge {b, c}.
      int from = a;
      size_t next = EdgeTable::npos;
      int c = -1;
      for (size_t step = 0; step < max_rotation; ++step) {
        c = third_vertex(F, face, from, b);
        const size_t e = table.find(edge_key(b, c));
        if (table.group_size(e) == 1) {
          next = e;
          break;
        }
        const size_t g = table.group_begin[e];
        const int other = table.entries[g].face != face ? table.entries[g].face : table.entries[g + 1].face;
        from = c;
        face = other;
      }
      if (next == EdgeTable::npos || visited[next]) break;
      visited[next] = 1;
      loop.push_back(b);
      a = b;
      b = c;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

// Whether the faces can be oriented so that each manifold edge is used in opposite directions by
// its two faces: a breadth-first walk that flips faces as it goes meets no contradiction. Counts
// the manifold edges whose two faces use them in the same direction into `misoriented`.
bool is_orientable(const Eigen::MatrixXi& F, const EdgeTable& table, long long& misoriented) {
  // For each face, the faces across its manifold edges (at most three) and whether the two use the
  // edge in the same direction, in flat arrays: a list per face costs more than the rest.
  std::vector<int> neighbour(3 * size_t(F.rows()));
  std::vector<char> same_direction(3 * size_t(F.rows()));
  std::vector<unsigned char> neighbours(size_t(F.rows()), 0);
  auto forward = [&](int f, uint64_t key) {
    for (int k = 0; k < 3; ++k)
      if (edge_key(F(f, k), F(f, (k + 1) % 3)) == key) return F(f, k) < F(f, (k + 1) % 3);
    return false;
  };
  for (size_t e = 0; e < table.edges(); ++e) {
    if (table.group_size(e) != 2) continue;
    const int f = table.entries[table.group_begin[e]].face, g = table.entries[table.group_begin[e] + 1].face;
    const bool same = forward(f, table.key(e)) == forward(g, table.key(e));
    misoriented += same;
    for (const auto& [from, to] : {std::pair{f, g}, std::pair{g, f}}) {
      const size_t slot = 3 * size_t(from) + neighbours[size_t(from)]++;
      neighbour[slot] = to;
      same_direction[slot] = same;
    }
  }
  std::vector<signed char> flipped(size_t(F.rows()), -1);
  std::vector<int> queue;
  for (Eigen::Index start = 0; start < F.rows(); ++start) {
    if (flipped[start] >= 0) continue;
    flipped[start] = 0;
    queue.assign(1, int(start));
    while (!queue.empty()) {
      const int f = queue.back();
      queue.pop_back();
      for (size_t slot = 3 * size_t(f); slot < 3 * size_t(f) + neighbours[size_t(f)]; ++slot) {
        const int g = neighbour[slot];
        const auto wanted = static_cast<signed char>(flipped[f] ^ int(same_direction[slot]));
        if (flipped[g] < 0) {
          flipped[g] = wanted;
          queue.push_back(g);
        } else if (flipped[g] != wanted) {
          return false;
        }
      }
    }
  }
  return true;
}

}  // namespace

std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixXi& F) {
  return walk_boundary_loops(F, EdgeTable(F));
}

Topology mesh_topology(const Eigen::MatrixXi& F, long long num_vertices) {
  validate_faces(F, num_vertices);
  Topology t;
  const EdgeTable table(F);
  t.edges = table.edges();

  // Fans: corners around a vertex joined across the manifold edges they share.
  UnionFind corners{size_t(F.rows()) * 3};
  auto corner_of = [&](int f, int v) {
    for (int k = 0; k < 3; ++k)
      if (F(f, k) == v) return 3 * f + k;
    return -1;
  };
  for (size_t e = 0; e < table.edges(); ++e) {
    const size_t size = table.group_size(e);
    if (size == 1) ++t.boundary_edges;
    if (size > 2) ++t.nonmanifold_edges;
    if (size != 2) continue;
    const int f = table.entries[table.group_begin[e]].face, g = table.entries[table.group_begin[e] + 1].face;
    const int a = int(table.key(e) >> 32), b = int(table.key(e) & 0xffffffffu);
    corners.unite(corner_of(f, a), corner_of(g, a));
    corners.unite(corner_of(f, b), corner_of(g, b));
  }
  std::vector<std::pair<int, int>> vertex_fans;
  vertex_fans.reserve(size_t(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (!is_proper(F, f)) continue;
    for (int k = 0; k < 3; ++k) vertex_fans.emplace_back(F(f, k), corners.find(int(3 * f + k)));
  }
  tbb::parallel_sort(vertex_fans.begin(), vertex_fans.end());
  vertex_fans.erase(std::unique(vertex_fans.begin(), vertex_fans.end()), vertex_fans.end());
  for (size_t i = 1; i < vertex_fans.size(); ++i)
    if (vertex_fans[i].first == vertex_fans[i - 1].first &&
        (i == 1 || vertex_fans[i - 2].first != vertex_fans[i].first))
      ++t.nonmanifold_vertices;

  // Components through shared vertices, and the Euler characteristic of each.
  UnionFind vertices{size_t(num_vertices)};
  std::vector<char> referenced(size_t(num_vertices), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (!is_proper(F, f)) continue;
    for (int k = 0; k < 3; ++k) referenced[F(f, k)] = 1;
    vertices.unite(F(f, 0), F(f, 1));
    vertices.unite(F(f, 0), F(f, 2));
  }
  std::vector<int> component(size_t(num_vertices), -1);
  for (long long v = 0; v < num_vertices; ++v) {
    if (!referenced[v]) {
      ++t.unreferenced_vertices;
      continue;
    }
    const int root = vertices.find(int(v));
    if (component[root] < 0) component[root] = int(t.components++);
    component[v] = component[root];
  }
  std::vector<long long> euler(size_t(t.components), 0), loops_in(size_t(t.components), 0);
  for (long long v = 0; v < num_vertices; ++v)
    if (referenced[v]) ++euler[component[v]];
  for (size_t e = 0; e < table.edges(); ++e) --euler[component[int(table.key(e) >> 32)]];
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (is_proper(F, f)) ++euler[component[F(f, 0)]];

  const auto loops = walk_boundary_loops(F, table);
  t.boundary_loops = loops.size();
  for (const auto& loop : loops) ++loops_in[component[loop.front()]];

  t.orientable = is_orientable(F, table, t.misoriented_edges);
  if (t.nonmanifold_edges == 0 && t.nonmanifold_vertices == 0 && t.orientable) {
    long long genus = 0;
    bool defined = true;
    for (long long c = 0; c < t.components; ++c) {
      const long long twice = 2 - euler[c] - loops_in[c];
      if (twice < 0 || twice % 2 != 0) defined = false;
      genus += twice / 2;
    }
    if (defined) t.genus = genus;
  }
  return t;
}

std::vector<std::vector<int>> vertex_faces(const Eigen::MatrixXi& F, long long num_vertices) {
  std::vector<std::vector<int>> faces(static_cast<size_t>(num_vertices));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces[size_t(F(f, k))].push_back(int(f));
  return faces;
}

}  // namespace tessa
