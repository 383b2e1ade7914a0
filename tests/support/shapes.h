// Meshes the native tests and the benchmarks build themselves, with known counts and topology.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "tessa/mesh.h"

namespace tessa::test {

Mesh mesh_of(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& faces);

// The union of the meshes, as separate components.
Mesh disjoint_union(const std::vector<Mesh>& parts);

// A copy of `mesh` moved by `offset`.
Mesh translated(const Mesh& mesh, const Eigen::Vector3d& offset);

// The regular tetrahedron on alternate corners of the cube [-1, 1]³.
Mesh tetrahedron();

// The surface of the unit cube [0, 1]³, two triangles a side, facing outwards.
Mesh unit_cube();

// Each triangle split into four at its edges' midpoints, `times` times over; `place` puts the new
// vertex of an edge from the sum of its two ends (at its midpoint unless told).
Mesh subdivided(const Mesh& mesh, int times,
                const std::function<Eigen::Vector3d(const Eigen::Vector3d& sum)>& place = nullptr);

// The icosahedron on the unit sphere, each triangle split into 4 `subdivisions` times.
Mesh icosphere(int subdivisions);

}  // namespace tessa::test
