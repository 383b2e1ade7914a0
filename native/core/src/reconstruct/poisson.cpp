#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/make_surface_mesh.h>

#include "cgal_methods.h"
#include "tessa/errors.h"

namespace tessa::reconstruction {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using PointWithNormal = std::pair<Point, Vector>;
using Function = CGAL::Poisson_reconstruction_function<Kernel>;
using Solver = CGAL::Eigen_solver_traits<Eigen::ConjugateGradient<CGAL::Eigen_sparse_symmetric_matrix<double>::EigenType>>;

constexpr int kMaxVerticesPerPoint = 10;
constexpr double kMaxVerticesFloor = 10000;

// Called before each batch of Delaunay refinement points: the long loop of the implicit function.
struct CancellableVisitor {
  Progress* progress;
  void before_insertion() const { progress->check(); }
};

}  // namespace

Mesh poisson(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
             Progress& progress) {
  std::vector<PointWithNormal> input(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    input[i] = {Point(points[i].x(), points[i].y(), points[i].z()), Vector(normals[i].x(), normals[i].y(), normals[i].z())};
  const auto point_map = CGAL::First_of_pair_property_map<PointWithNormal>();
  const auto normal_map = CGAL::Second_of_pair_property_map<PointWithNormal>();
  const double spacing = CGAL::compute_average_spacing<CGAL::Parallel_if_available_tag>(
      input, 6, CGAL::parameters::point_map(point_map));
  progress.report(0.05);

  // The steps of CGAL::poisson_surface_reconstruction_delaunay, with cancellation points.
  Function function(input.begin(), input.end(), point_map, normal_map, CancellableVisitor{&progress});
  if (!function.compute_implicit_function(Solver(), CancellableVisitor{&progress}))
    throw InputError("Poisson reconstruction failed: the linear solver did not converge (are the normals oriented?)");
  progress.report(0.5);
  using Triangulation = CGAL::Surface_mesh_default_triangulation_3;
  using Complex = CGAL::Surface_mesh_complex_2_in_triangulation_3<Triangulation>;
  const Point inner = function.get_inner_point();
  const double radius = std::sqrt(function.bounding_sphere().squared_radius());
  const double sphere_radius = 5.0 * radius;
  const double dichotomy_error = 0.375 * spacing / 1000.0;
  Triangulation triangulation;
  Complex complex(triangulation);
  // Default criteria give fewer vertices than points (0.1-0.4 a point on scans and meshes). Where the
  // normals are not consistent the implicit function has no closed level set around the points, and
  // the mesher refines spurious sheets for minutes and gigabytes: past a bound, it is stopped.
  const double max_vertices = kMaxVerticesPerPoint * double(points.size()) + kMaxVerticesFloor;
  long long calls = 0;
  std::function<double(Point)> value = [&](Point p) {
    if (++calls % 16384 == 0) {
      progress.check();
      if (double(triangulation.number_of_vertices()) > max_vertices)
        throw InputError("Poisson reconstruction stopped: its surface grew past " + std::to_string(kMaxVerticesPerPoint) +
                         " vertices a point (are the normals consistent?)");
    }
    return function(p);
  };
  CGAL::Implicit_surface_3<Kernel, std::function<double(Point)>> surface(
      value, Kernel::Sphere_3(inner, sphere_radius * sphere_radius), dichotomy_error / sphere_radius);
  CGAL::Surface_mesh_default_criteria_3<Triangulation> criteria(20.0, 30.0 * spacing, 0.375 * spacing);
  // The mesher's initial points come from CGAL's default random generator, seeded with the time;
  // seeded here, they are the same on every run. The mesher's refinement order still follows the
  // memory addresses of its cells (sets of facets keyed by handle), so the mesh can differ between
  // runs: CGAL's Poisson is the one method whose result is not repeatable.
  CGAL::get_default_random() = CGAL::Random(0);
  try {
    CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_with_boundary_tag());
  } catch (const CGAL::Failure_exception&) {
    // Its refinement asserts on some near-degenerate inputs (a refinement point already inserted).
    throw InputError("CGAL's Poisson surface mesher failed on these points (a degenerate configuration, such as "
                     "points on two nearby planes); Cocone or Advancing Front may reconstruct them");
  }
  // facets_in_complex_2_to_triangle_mesh needs at least one facet (it reads the topmost one).
  if (complex.number_of_facets() == 0)
    throw InputError("Poisson reconstruction produced no surface (are the normals oriented outwards?)");
  CGAL::Surface_mesh<Point> output;
  CGAL::facets_in_complex_2_to_triangle_mesh(complex, output);

  Mesh mesh;
  mesh.V.resize(Eigen::Index(output.number_of_vertices()), 3);
  std::vector<int> index(output.num_vertices(), -1);
  int next = 0;
  for (auto v : output.vertices()) {
    const Point& p = output.point(v);
    index[v.idx()] = next;
    mesh.V.row(next++) << p.x(), p.y(), p.z();
  }
  mesh.F.resize(Eigen::Index(output.number_of_faces()), 3);
  int f = 0;
  for (auto face : output.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(output.halfedge(face), output)) mesh.F(f, k++) = index[v.idx()];
    ++f;
  }
  progress.report(1.0);
  return mesh;
}

}  // namespace tessa::reconstruction
