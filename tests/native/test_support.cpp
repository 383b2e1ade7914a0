#include "test_support.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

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
