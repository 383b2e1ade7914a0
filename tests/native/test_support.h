// What the native tests share: meshes they build themselves (with known counts, topology and
// quality; the simplest in shapes.h, which the benchmarks share), access to the shared public test
// meshes (absent in a fresh clone: tests that need them skip), temporary files, and the check that
// an input is rejected with a message naming the problem.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "shapes.h"
#include "tessa/mesh.h"
#include "tessa/quality.h"

namespace tessa::test {

// A grid of nu × nv quads, each split in two, over (u, v) in [0, 1]²; `wrap_u` / `wrap_v` identify
// the opposite sides of the parameter square, so that the grid closes into a tube or a torus.
Mesh grid(int nu, int nv, bool wrap_u, bool wrap_v,
          const std::function<Eigen::Vector3d(double u, double v)>& position);

Mesh unit_square_grid(int n);             // the flat square [0, 1]², a disc
Mesh annulus(int n_around, int n_across);  // a flat ring: two boundary loops
Mesh torus(int n_around, int n_tube);     // genus 1

// The grid of `grid` closed into a Klein bottle (v's sides glued with a flip) and a Möbius strip
// (u's sides glued with a flip): non-orientable, by their faces alone (the positions are the grid's).
Mesh klein_bottle(int nu, int nv);
Mesh moebius_strip(int nu, int nv);

// The surface of a slab of (2·holes + 1) × 3 unit cubes with `holes` square holes through it:
// a closed surface of genus `holes`.
Mesh slab_with_holes(int holes);

// Two triangles sharing one vertex: two boundary loops touching there.
Mesh bowtie();

// Three triangles sharing one edge.
Mesh three_page_book();

// Path of a mesh from the shared public test meshes, or "" when the folder is absent.
// The quality report of `mesh`, with the Hausdorff distance to `reference` when one is given.
QualityReport quality_of(const Mesh& mesh, const Mesh* reference = nullptr);

std::string shared_mesh_path(const std::string& name);

// A fresh path in the test's temporary directory, ending in `name`.
std::string temp_path(const std::string& name);

// Expects `work` to throw InputError whose message contains `fragment`.
void expect_input_error(const std::function<void()>& work, const std::string& fragment);

}  // namespace tessa::test

// Skips the current test, saying why, when the shared mesh `name` is absent; else sets `path`.
#define TESSA_SHARED_MESH_OR_SKIP(path, name)                                                          \
  const std::string path = ::tessa::test::shared_mesh_path(name);                                      \
  if (path.empty())                                                                                    \
  GTEST_SKIP() << "needs the shared test mesh " << name << " from " TESSA_SHARED_MESHES                \
               << ", which is absent (a fresh clone has no ../shared)"
