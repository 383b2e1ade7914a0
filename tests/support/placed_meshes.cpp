#include "placed_meshes.h"

#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Side_of_triangle_mesh.h>

#include <Eigen/Geometry>

namespace tessa::test {

SurfaceMesh placed(const Mesh& mesh, const Eigen::Matrix4d& matrix, double shrink) {
  Eigen::MatrixXd V = (matrix.topLeftCorner<3, 3>() * mesh.V.transpose()).colwise() + matrix.topRightCorner<3, 1>();
  const Eigen::Vector3d centre = V.rowwise().mean();
  V = ((V.colwise() - centre) * (1 - shrink)).colwise() + centre;
  SurfaceMesh out;
  std::vector<SurfaceMesh::Vertex_index> vertices;
  for (Eigen::Index i = 0; i < V.cols(); ++i) vertices.push_back(out.add_vertex({V(0, i), V(1, i), V(2, i)}));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    out.add_face(vertices[size_t(mesh.F(f, 0))], vertices[size_t(mesh.F(f, 1))], vertices[size_t(mesh.F(f, 2))]);
  return out;
}

int overlapping_pairs(const std::vector<Mesh>& objects, const std::vector<PackInstance>& instances, double shrink,
                      bool nesting) {
  std::vector<SurfaceMesh> meshes;
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const PackInstance& instance : instances) {
    meshes.push_back(placed(objects[size_t(instance.source)], instance.matrix, shrink));
    Eigen::AlignedBox3d box;
    for (const auto v : meshes.back().vertices()) {
      const auto& p = meshes.back().point(v);
      box.extend(Eigen::Vector3d(p.x(), p.y(), p.z()));
    }
    boxes.push_back(box);
  }
  int pairs = 0;
  for (size_t a = 0; a < meshes.size(); ++a)
    for (size_t b = a + 1; b < meshes.size(); ++b)
      pairs += boxes[a].intersects(boxes[b]) &&
               CGAL::Polygon_mesh_processing::do_intersect(
                   meshes[a], meshes[b], CGAL::parameters::do_overlap_test_of_bounded_sides(nesting),
                   CGAL::parameters::default_values());
  return pairs;
}

int objects_outside(const Mesh& container, const std::vector<Mesh>& objects, const std::vector<PackInstance>& instances,
                    double shrink) {
  const SurfaceMesh walls = placed(container, Eigen::Matrix4d::Identity(), 0);
  const CGAL::Side_of_triangle_mesh<SurfaceMesh, ExactKernel> side(walls);
  int outside = 0;
  for (const PackInstance& instance : instances) {
    const SurfaceMesh object = placed(objects[size_t(instance.source)], instance.matrix, shrink);
    outside += CGAL::Polygon_mesh_processing::do_intersect(object, walls) ||
               side(object.point(*object.vertices().begin())) != CGAL::ON_BOUNDED_SIDE;
  }
  return outside;
}

}  // namespace tessa::test
