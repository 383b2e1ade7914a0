#include "tessa/mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <vector>

#include "tessa/errors.h"
#include "tessa/topology.h"

namespace tessa {
namespace {

// Beyond this, squared distances overflow long before any algorithm gets to work.
constexpr double kMaxCoordinate = 1e30;

template <class... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  std::ostringstream message;
  (message << ... << parts);
  throw InputError(message.str());
}

void check_finite_rows(const Eigen::MatrixXd& A, const char* what) {
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index k = 0; k < A.cols(); ++k) {
      const double x = A(i, k);
      if (!std::isfinite(x)) fail(what, " ", i, " has a non-finite coordinate (", x, ")");
      if (std::abs(x) > kMaxCoordinate)
        fail(what, " ", i, " has a coordinate of magnitude ", std::abs(x), ", beyond ", kMaxCoordinate);
    }
}

void check_duplicate_vertices(const Eigen::MatrixXd& V) {
  std::vector<int> order(V.rows());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (V(a, k) != V(b, k)) return V(a, k) < V(b, k);
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  for (size_t i = 1; i < order.size(); ++i)
    if (V.row(order[i]) == V.row(order[i - 1]))
      fail("vertices ", order[i - 1], " and ", order[i], " are at the same position (duplicate vertices)");
}

}  // namespace

double bounding_box_diagonal(const Eigen::MatrixXd& V) {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).stableNorm();  // no underflow for tiny meshes
}

void validate_faces(const Eigen::MatrixXi& F, long long num_vertices) {
  if (num_vertices > std::numeric_limits<int>::max()) fail("the mesh has more than 2^31 - 1 vertices");
  if (F.rows() > 0 && F.cols() != 3) fail("F must have 3 columns (triangles), it has ", F.cols());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= num_vertices)
        fail("face ", f, " references vertex ", F(f, k), ", out of range for ", num_vertices, " vertices");
}

void validate_mesh(const Mesh& mesh, const MeshRequirements& required) {
  const auto& V = mesh.V;
  const auto& F = mesh.F;
  if (V.rows() == 0) fail("the mesh has no vertices");
  if (V.cols() != 3) fail("V must have 3 columns (x, y, z), it has ", V.cols());
  if (required.faces && F.rows() == 0) fail("the mesh has no faces");
  check_finite_rows(V, "vertex");
  if (mesh.weights.size() != 0) {
    if (mesh.weights.size() != V.rows())
      fail("weights has ", mesh.weights.size(), " entries for ", V.rows(), " vertices");
    for (Eigen::Index i = 0; i < mesh.weights.size(); ++i)
      if (!std::isfinite(mesh.weights[i]) || mesh.weights[i] < 0)
        fail("weight of vertex ", i, " is ", mesh.weights[i], "; weights must be finite and >= 0");
  }
  const long long n = V.rows();
  validate_faces(F, n);

  if (required.no_degenerate_faces) {
    const double diagonal = bounding_box_diagonal(V);
    if (diagonal == 0) fail("all vertices are at the same position");
    // Zero area up to rounding, relative to the scale of the whole mesh (in units of its diagonal,
    // so that the products neither underflow nor overflow).
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
      if (a == b || b == c || c == a) fail("face ", f, " uses the same vertex twice (", a, ", ", b, ", ", c, ")");
      const Eigen::Vector3d e1 = (V.row(b) - V.row(a)) / diagonal, e2 = (V.row(c) - V.row(a)) / diagonal;
      if (e1.cross(e2).norm() <= 1e-14) fail("face ", f, " has zero area (degenerate triangle)");
    }
  }
  if (required.no_duplicate_vertices) check_duplicate_vertices(V);
  if (required.no_unreferenced_vertices) {
    std::vector<char> used(n, 0);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) used[F(f, k)] = 1;
    for (long long i = 0; i < n; ++i)
      if (!used[i]) fail("vertex ", i, " is not used by any face");
  }
  if (required.edge_manifold) {
    const Topology topology = mesh_topology(F, n);
    if (topology.nonmanifold_edges > 0)
      fail("the mesh has ", topology.nonmanifold_edges, " non-manifold edges (shared by more than two faces)");
  }
}

void validate_points(const PointSet& points) {
  if (points.P.rows() == 0) fail("the point set is empty");
  if (points.P.cols() != 3) fail("points must have 3 columns (x, y, z), they have ", points.P.cols());
  check_finite_rows(points.P, "point");
  if (points.N.size() != 0) {
    if (points.N.rows() != points.P.rows() || points.N.cols() != 3)
      fail("normals must be ", points.P.rows(), "×3, they are ", points.N.rows(), "×", points.N.cols());
    check_finite_rows(points.N, "normal");
  }
}

double surface_area(const Mesh& mesh) {
  double area = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

}  // namespace tessa
