// Fuzz: thousands of random and malformed meshes and files, from fixed seeds. Every input must give
// an InputError or a result whose fields are sane; nothing may crash, hang or throw anything else.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "tessa/errors.h"
#include "tessa/io.h"
#include "tessa/quality.h"
#include "tessa/topology.h"
#include "test_support.h"

namespace tessa {
namespace {

// Draws the meshes: random soups at every scale, structured meshes broken in place, and the
// malformed cases validation must catch.
class MeshGenerator {
 public:
  explicit MeshGenerator(uint64_t seed) : random_(seed) {}

  Mesh next() {
    Mesh m = chance(0.3) ? broken_structured() : soup();
    if (chance(0.04)) m.V.conservativeResize(m.V.rows(), pick({0, 1, 2, 4}));
    if (chance(0.04)) m.F.conservativeResize(m.F.rows(), pick({0, 1, 2, 4}));
    if (chance(0.05)) m.F.resize(0, 3);
    if (chance(0.1)) {
      m.weights.resize(chance(0.8) ? m.V.rows() : integer(0, 5));
      for (Eigen::Index i = 0; i < m.weights.size(); ++i) m.weights[i] = std::uniform_real_distribution<double>(0, 2)(random_);
      if (chance(0.3) && m.weights.size() > 0) m.weights[integer(0, int(m.weights.size()) - 1)] = special();
    }
    return m;
  }

  MeshRequirements requirements() {
    MeshRequirements r;
    r.faces = chance(0.8);
    r.no_degenerate_faces = chance(0.5);
    r.no_duplicate_vertices = chance(0.5);
    r.edge_manifold = chance(0.5);
    r.no_unreferenced_vertices = chance(0.3);
    return r;
  }

  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(random_) < p; }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random_); }

 private:
  int pick(std::initializer_list<int> values) { return values.begin()[integer(0, int(values.size()) - 1)]; }

  double special() {
    const double values[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), 1e300, -1e31, -1.0,
                             std::numeric_limits<double>::denorm_min()};
    return values[integer(0, 6)];
  }

  int bad_index(int n) {
    const int values[] = {-1, n, n + 1, std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
    return values[integer(0, 4)];
  }

  Mesh soup() {
    const int n = chance(0.05) ? 0 : integer(1, 60);
    // Scales from subnormal to beyond what validation accepts.
    const double scale = std::vector<double>{1, 1e-8, 1e-150, 1e-310, 1e8, 1e29, 1e31, 1e300}[integer(0, 7)];
    const bool on_grid = chance(0.4);  // small integer lattice: duplicates and collinear triples
    Mesh m;
    m.V.resize(n, 3);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const double x = std::uniform_real_distribution<double>(-1, 1)(random_);
        m.V(i, k) = scale * (on_grid ? std::round(2 * x) : x);
      }
    if (n > 0 && chance(0.2))
      for (int d = integer(1, 5); d > 0; --d) m.V.row(integer(0, n - 1)) = m.V.row(integer(0, n - 1)).eval();
    if (n > 0 && chance(0.05)) m.V(integer(0, n - 1), integer(0, 2)) = special();

    std::vector<std::array<int, 3>> faces;
    const int count = integer(0, 100);
    const double bad = chance(0.1) ? 0.05 : 0.0;
    for (int f = 0; f < count && n > 0; ++f) {
      std::array<int, 3> face;
      for (int& index : face) index = chance(bad) ? bad_index(n) : integer(0, n - 1);
      faces.push_back(face);
    }
    if (n >= 3 && chance(0.3)) {  // a fan of many faces around one edge
      const int a = integer(0, n - 1), b = integer(0, n - 1);
      for (int k = integer(3, 8); k > 0; --k) faces.push_back({a, b, integer(0, n - 1)});
    }
    m.F.resize(Eigen::Index(faces.size()), 3);
    for (size_t f = 0; f < faces.size(); ++f) m.F.row(Eigen::Index(f)) << faces[f][0], faces[f][1], faces[f][2];
    return m;
  }

  // A good mesh with faces removed, vertices merged, indices swapped or corrupted.
  Mesh broken_structured() {
    Mesh m;
    switch (integer(0, 3)) {
      case 0: m = test::icosphere(integer(0, 2)); break;
      case 1: m = test::torus(integer(3, 12), integer(3, 8)); break;
      case 2: m = test::annulus(integer(3, 12), integer(1, 4)); break;
      default: m = test::slab_with_holes(integer(0, 2)); break;
    }
    const int n = int(m.V.rows());
    for (int k = integer(0, 6); k > 0; --k) {
      const Eigen::Index f = integer(0, int(m.F.rows()) - 1);
      switch (integer(0, 4)) {
        case 0:  // remove a face
          m.F.row(f) = m.F.row(m.F.rows() - 1).eval();
          m.F.conservativeResize(m.F.rows() - 1, 3);
          break;
        case 1: {  // merge two vertices: pinches and non-manifold edges
          const int from = integer(0, n - 1), to = integer(0, n - 1);
          m.F = m.F.unaryExpr([&](int v) { return v == from ? to : v; }).eval();
          break;
        }
        case 2: std::swap(m.F(f, 0), m.F(f, 1)); break;  // flip
        case 3: m.F(f, integer(0, 2)) = chance(0.2) ? bad_index(n) : integer(0, n - 1); break;
        default: m.V.row(integer(0, n - 1)) = m.V.row(integer(0, n - 1)).eval(); break;  // collapse
      }
      if (m.F.rows() == 0) break;
    }
    return m;
  }

  std::mt19937_64 random_;
};

void expect_sane(const Topology& t, const Eigen::MatrixXi& F, long long vertices) {
  EXPECT_GE(t.edges, 0);
  EXPECT_LE(t.edges, 3 * F.rows());
  EXPECT_GE(t.boundary_edges, 0);
  EXPECT_LE(t.boundary_edges + t.nonmanifold_edges, t.edges);
  EXPECT_GE(t.nonmanifold_vertices, 0);
  EXPECT_LE(t.nonmanifold_vertices, vertices);
  EXPECT_GE(t.unreferenced_vertices, 0);
  EXPECT_LE(t.unreferenced_vertices, vertices);
  EXPECT_GE(t.components, 0);
  EXPECT_LE(t.components, std::min<long long>(F.rows(), vertices - t.unreferenced_vertices));
  // Every boundary edge is in exactly one loop; where no edge is non-manifold, a loop has at least
  // three (a walk that meets a non-manifold edge ends there).
  const auto loops = boundary_loops(F);
  EXPECT_EQ(t.boundary_loops, (long long)loops.size());
  size_t total = 0;
  for (const auto& loop : loops) total += loop.size();
  EXPECT_EQ(total, size_t(t.boundary_edges));
  if (t.nonmanifold_edges == 0) EXPECT_LE(3 * t.boundary_loops, t.boundary_edges);
  if (t.genus) {
    EXPECT_GE(*t.genus, 0);
    EXPECT_TRUE(t.orientable);
    EXPECT_EQ(t.nonmanifold_edges, 0);
    EXPECT_EQ(t.nonmanifold_vertices, 0);
  }
}

void expect_sane(const QualityReport& r, const Mesh& m, bool with_reference) {
  constexpr double eps = 1e-9;
  EXPECT_EQ(r.vertices, m.V.rows());
  EXPECT_EQ(r.faces, m.F.rows());
  for (double value : {r.min_angle_deg, r.mean_min_angle_deg, r.pct_angles_below_30, r.max_angle_deg, r.q_mean, r.q_min})
    ASSERT_TRUE(std::isfinite(value));
  EXPECT_GE(r.q_min, 0.0);
  EXPECT_LE(r.q_min, r.q_mean + eps);
  EXPECT_LE(r.q_mean, 1.0 + eps);
  EXPECT_GE(r.min_angle_deg, 0.0);
  EXPECT_LE(r.min_angle_deg, r.mean_min_angle_deg + eps);
  EXPECT_LE(r.mean_min_angle_deg, 60.0 + eps);
  EXPECT_GE(r.max_angle_deg, 60.0 - eps);
  EXPECT_LE(r.max_angle_deg, 180.0 + eps);
  EXPECT_GE(r.pct_angles_below_30, 0.0);
  EXPECT_LE(r.pct_angles_below_30, 100.0);
  EXPECT_EQ(r.hausdorff_pct_diag.has_value(), with_reference);
  if (r.hausdorff_pct_diag) {
    EXPECT_TRUE(std::isfinite(*r.hausdorff_pct_diag));
    EXPECT_GE(*r.hausdorff_pct_diag, 0.0);
  }
  EXPECT_GE(r.nonmanifold_edges, 0);
  EXPECT_GE(r.boundary_loops, 0);
  EXPECT_GE(r.components, 0);
  EXPECT_LE(r.components, r.faces);
  if (r.genus) EXPECT_GE(*r.genus, 0);
}

TEST(Fuzz, ValidationTopologyAndReport) {
  for (uint64_t seed = 0; seed < 4000; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    MeshGenerator generate(seed);
    const Mesh mesh = generate.next();
    try {
      validate_mesh(mesh, generate.requirements());
    } catch (const InputError&) {
    }
    try {
      expect_sane(mesh_topology(mesh.F, mesh.V.rows()), mesh.F, mesh.V.rows());
    } catch (const InputError&) {
    }
    const bool with_reference = generate.chance(0.3);
    const Mesh reference = with_reference ? (generate.chance(0.3) ? mesh : generate.next()) : Mesh{};
    QualityOptions options;
    options.hausdorff_tolerance = std::pow(10.0, -generate.integer(1, 4));
    options.threads = generate.integer(0, 2);
    Progress progress;
    try {
      expect_sane(quality_report(mesh, with_reference ? &reference : nullptr, options, progress), mesh,
                  with_reference);
    } catch (const InputError&) {
    }
    if (HasFailure()) return;  // the first failing seed says enough
  }
}

// Valid files of each format, mutated byte-wise: flips, insertions, deletions, cuts and repeats.
class FileMutator {
 public:
  explicit FileMutator(uint64_t seed) : random_(seed) {}

  std::string mutate(std::string bytes) {
    for (int k = integer(1, 4); k > 0 && !bytes.empty(); --k) {
      const size_t at = size_t(integer(0, int(bytes.size()) - 1));
      switch (integer(0, 5)) {
        case 0: bytes[at] = char(integer(0, 255)); break;
        case 1: bytes[at] = "0123456789-+.e \n"[integer(0, 15)]; break;
        case 2: bytes.insert(at, 1, "0123456789-. \n"[integer(0, 13)]); break;
        case 3: bytes.erase(at, size_t(integer(1, 8))); break;
        case 4: bytes.resize(at); break;
        default: bytes.insert(at, bytes.substr(at, size_t(integer(1, 16)))); break;
      }
    }
    return bytes;
  }

 private:
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random_); }
  std::mt19937_64 random_;
};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

TEST(Fuzz, ReadMesh) {
  const Mesh source = test::slab_with_holes(1);
  struct Sample {
    std::string extension;
    std::string bytes;
  };
  std::vector<Sample> samples;
  for (const auto& [extension, ascii] : std::vector<std::pair<std::string, bool>>{
           {"obj", true}, {"off", true}, {"ply", true}, {"ply", false}}) {
    const std::string path = test::temp_path("source." + extension);
    write_mesh(path, source, ascii);
    samples.push_back({extension, file_bytes(path)});
  }
  for (uint64_t seed = 0; seed < 2000; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    FileMutator mutator(seed);
    const Sample& sample = samples[seed % samples.size()];
    const std::string path = test::temp_path("mutated." + sample.extension);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << mutator.mutate(sample.bytes);
    try {
      const Mesh mesh = read_mesh(path);
      ASSERT_GT(mesh.V.rows(), 0);
      ASSERT_EQ(mesh.V.cols(), 3);
      ASSERT_EQ(mesh.F.cols(), 3);
      if (mesh.F.rows() > 0) {
        Progress progress;
        expect_sane(quality_report(mesh, nullptr, {}, progress), mesh, false);
      }
    } catch (const InputError&) {
    }
    if (HasFailure()) return;
  }
}

}  // namespace
}  // namespace tessa
