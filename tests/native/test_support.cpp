#include "test_support.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "tessa/errors.h"

namespace tessa::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string temp_directory() { return ::testing::TempDir() + "tessa_tests_" + std::to_string(getpid()); }

// Removes the files the tests wrote once all have run.
struct TempDirectoryCleanup : ::testing::Environment {
  void TearDown() override { std::filesystem::remove_all(temp_directory()); }
};
[[maybe_unused]] auto* const cleanup = ::testing::AddGlobalTestEnvironment(new TempDirectoryCleanup);

}  // namespace

Mesh mesh_of(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& faces) {
  Mesh m;
  m.V.resize(Eigen::Index(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) m.V.row(Eigen::Index(i)) = vertices[i].transpose();
  m.F.resize(Eigen::Index(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.F.row(Eigen::Index(f)) << faces[f][0], faces[f][1], faces[f][2];
  return m;
}

Mesh disjoint_union(const std::vector<Mesh>& parts) {
  Mesh m;
  Eigen::Index vertices = 0, faces = 0;
  for (const Mesh& part : parts) {
    vertices += part.V.rows();
    faces += part.F.rows();
  }
  m.V.resize(vertices, 3);
  m.F.resize(faces, 3);
  vertices = faces = 0;
  for (const Mesh& part : parts) {
    m.V.middleRows(vertices, part.V.rows()) = part.V;
    m.F.middleRows(faces, part.F.rows()) = part.F.array() + int(vertices);
    vertices += part.V.rows();
    faces += part.F.rows();
  }
  return m;
}

Mesh translated(const Mesh& mesh, const Eigen::Vector3d& offset) {
  Mesh m = mesh;
  m.V.rowwise() += offset.transpose();
  return m;
}

Mesh tetrahedron() {
  return mesh_of({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}

Mesh icosphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = midpoints.try_emplace(key, int(V.size()));
      if (inserted) V.push_back((V[a] + V[b]).normalized());
      return it->second;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& [a, b, c] : F) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      finer.insert(finer.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    F = std::move(finer);
  }
  return mesh_of(V, F);
}

namespace {

// nu × nv quads split in two over (u, v) in [0, 1]²; `index` names grid point (i, j), so that the
// points of glued sides share one vertex, placed where the first of them is.
Mesh glued_grid(int nu, int nv, int vertices, const std::function<int(int i, int j)>& index,
                const std::function<Eigen::Vector3d(double u, double v)>& position) {
  std::vector<Eigen::Vector3d> V(static_cast<size_t>(vertices));
  std::vector<char> placed(static_cast<size_t>(vertices), 0);
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
      if (!placed[size_t(index(i, j))]) {
        placed[size_t(index(i, j))] = 1;
        V[size_t(index(i, j))] = position(double(i) / nu, double(j) / nv);
      }
  std::vector<std::array<int, 3>> F;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      F.push_back({a, b, c});
      F.push_back({a, c, d});
    }
  return mesh_of(V, F);
}

Eigen::Vector3d flat(double u, double v) { return {u, v, 0}; }

}  // namespace

Mesh grid(int nu, int nv, bool wrap_u, bool wrap_v, const std::function<Eigen::Vector3d(double, double)>& position) {
  const int columns = wrap_u ? nu : nu + 1, rows = wrap_v ? nv : nv + 1;
  return glued_grid(nu, nv, columns * rows, [=](int i, int j) { return (i % columns) + (j % rows) * columns; },
                    position);
}

Mesh klein_bottle(int nu, int nv) {
  auto index = [=](int i, int j) {
    i %= nu;
    if (j == nv) i = (nu - i) % nu, j = 0;
    return i + nu * j;
  };
  return glued_grid(nu, nv, nu * nv, index, flat);
}

Mesh moebius_strip(int nu, int nv) {
  auto index = [=](int i, int j) {
    if (i == nu) i = 0, j = nv - j;
    return i + nu * j;
  };
  return glued_grid(nu, nv, nu * (nv + 1), index, flat);
}

Mesh unit_square_grid(int n) {
  return grid(n, n, false, false, [](double u, double v) { return Eigen::Vector3d(u, v, 0); });
}

Mesh annulus(int n_around, int n_across) {
  return grid(n_around, n_across, true, false, [](double u, double v) {
    return Eigen::Vector3d((1 + v) * std::cos(2 * kPi * u), (1 + v) * std::sin(2 * kPi * u), 0);
  });
}

Mesh torus(int n_around, int n_tube) {
  return grid(n_around, n_tube, true, true, [](double u, double v) {
    const double ring = 2 + 0.5 * std::cos(2 * kPi * v);
    return Eigen::Vector3d(ring * std::cos(2 * kPi * u), ring * std::sin(2 * kPi * u), 0.5 * std::sin(2 * kPi * v));
  });
}

Mesh slab_with_holes(int holes) {
  const int nx = 2 * holes + 1, ny = 3;
  auto filled = [&](int x, int y, int z) {
    return x >= 0 && x < nx && y >= 0 && y < ny && z == 0 && !(y == 1 && x % 2 == 1);
  };
  auto vertex = [&](const Eigen::Vector3i& p) { return p.x() + (nx + 1) * (p.y() + (ny + 1) * p.z()); };
  std::vector<Eigen::Vector3d> V;
  for (int z = 0; z <= 1; ++z)
    for (int y = 0; y <= ny; ++y)
      for (int x = 0; x <= nx; ++x) V.emplace_back(x, y, z);
  std::vector<std::array<int, 3>> F;
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y) {
      if (!filled(x, y, 0)) continue;
      for (int axis = 0; axis < 3; ++axis)
        for (int side : {-1, 1}) {
          Eigen::Vector3i neighbour(x, y, 0);
          neighbour[axis] += side;
          if (filled(neighbour.x(), neighbour.y(), neighbour.z())) continue;
          // The cube face's corners, counterclockwise seen from outside.
          const int b = (axis + 1) % 3, c = (axis + 2) % 3;
          Eigen::Vector3i origin(x, y, 0);
          if (side > 0) origin[axis] += 1;
          std::array<int, 4> quad;
          const int steps[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
          for (int k = 0; k < 4; ++k) {
            Eigen::Vector3i p = origin;
            p[b] += steps[k][0];
            p[c] += steps[k][1];
            quad[k] = vertex(p);
          }
          if (side < 0) std::swap(quad[1], quad[3]);
          F.push_back({quad[0], quad[1], quad[2]});
          F.push_back({quad[0], quad[2], quad[3]});
        }
    }
  return mesh_of(V, F);
}

Mesh bowtie() { return mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}); }

Mesh three_page_book() {
  return mesh_of({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {-1, 1, 0}, {-1, -1, 0}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
}

QualityReport quality_of(const Mesh& mesh, const Mesh* reference) {
  Progress progress;
  QualityOptions options;
  return quality_report(mesh, reference, options, progress);
}

std::string shared_mesh_path(const std::string& name) {
  const std::string path = std::string(TESSA_SHARED_MESHES) + "/" + name;
  return std::filesystem::exists(path) ? path : "";
}

std::string temp_path(const std::string& name) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string directory = temp_directory();
  std::filesystem::create_directories(directory);
  std::string file = std::string(test->test_suite_name()) + "." + test->name() + "." + name;
  std::replace(file.begin(), file.end(), '/', '_');  // parameterized tests are named Prefix/Suite.Test/Name
  return directory + "/" + file;
}

void expect_input_error(const std::function<void()>& work, const std::string& fragment) {
  try {
    work();
    ADD_FAILURE() << "expected an InputError naming '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "the message '" << e.what() << "' does not name '" << fragment << "'";
  }
}

}  // namespace tessa::test
