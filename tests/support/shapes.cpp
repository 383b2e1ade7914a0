#include "shapes.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace tessa::test {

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

Mesh unit_cube() {
  return mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}},
                 {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}});
}

Mesh subdivided(const Mesh& mesh, int times, const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& place) {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) V.push_back(mesh.V.row(i).transpose());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) F.push_back({mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)});
  for (int s = 0; s < times; ++s) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&](int a, int b) {
      const auto [it, inserted] = midpoints.try_emplace(std::minmax(a, b), int(V.size()));
      if (inserted) {
        const Eigen::Vector3d sum = V[size_t(a)] + V[size_t(b)];
        V.push_back(place ? place(sum) : Eigen::Vector3d(0.5 * sum));
      }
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

Mesh icosphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : V) v.normalize();
  const Mesh icosahedron = mesh_of(V, {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}});
  return subdivided(icosahedron, subdivisions, [](const Eigen::Vector3d& sum) { return sum.normalized(); });
}

}  // namespace tessa::test
