#include "solid_shape.h"

#include <tbb/parallel_for.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/squared_distance_3.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "tessa/topology.h"

namespace tessa::pack {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using Side = CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel, CGAL::Default, Tree>;
using Triangle = std::array<Eigen::Vector3d, 3>;

// The margin around the shape's bounding box that its distance grid covers, as a fraction of its
// longest side.
constexpr double kGridMargin = 0.1;
// Triangles in a leaf of the sphere tree.
constexpr int kLeafTriangles = 4;
// The shares of a shape's build that end with its mesh, its search tree and its distance grid (the
// sphere tree takes the rest), measured on a container of 1.5 million faces: 1.5, 1.1, 34 and 1.2 s.
constexpr double kMeshShare = 0.04, kTreeShare = 0.07, kGridShare = 0.97;

Kernel::Point_3 point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Kernel::Triangle_3 triangle(const Triangle& t) { return {point(t[0]), point(t[1]), point(t[2])}; }

// A node of the bounding-sphere tree over the shape's triangles: a leaf lists triangles
// order[first, first + count), an inner node has two children.
struct SphereNode {
  Eigen::Vector3d centre;
  double radius = 0;
  int first = 0, count = 0;
  int children[2] = {-1, -1};
};

}  // namespace

struct SolidShape::Data {
  SurfaceMesh mesh;
  std::vector<Triangle> triangles;  // in the shape's coordinates, by face index
  std::unique_ptr<Tree> tree;
  std::unique_ptr<Side> side;
  Eigen::Vector3d origin;  // the grid's first node
  double spacing = 0;
  Eigen::Vector3i nodes;
  std::vector<double> distance;  // signed (negative inside), x fastest
  std::vector<SphereNode> spheres;  // the root first
  std::vector<int> order;

  double node_distance(const Eigen::Vector3i& i) const {
    return distance[size_t(i.x() + nodes.x() * (i.y() + nodes.y() * i.z()))];
  }

  // The first node of the grid cell nearest to p.
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d cell = (p - origin) / spacing;
    Eigen::Vector3i low;
    for (int k = 0; k < 3; ++k) low[k] = std::clamp(int(std::floor(cell[k])), 0, nodes[k] - 2);
    return low;
  }

  // Bounds [low, high] on the signed distance at p from the eight nodes of the grid cell nearest
  // to it, each of which bounds it by its own distance ± |p − node|.
  std::pair<double, double> bounds(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i low = cell_of(p);
    double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3i i = low + Eigen::Vector3i(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
      const double f = node_distance(i), d = (origin + spacing * i.cast<double>() - p).norm();
      lower = std::max(lower, f - d);
      upper = std::min(upper, f + d);
    }
    return {lower, upper};
  }

  // Whether the point p, known to lie off the surface, is inside.
  bool inside(const Eigen::Vector3d& p) const {
    const auto [lower, upper] = bounds(p);
    if (lower > 0) return false;
    if (upper < 0) return true;
    return (*side)(point(p)) == CGAL::ON_BOUNDED_SIDE;
  }

  // Whether the triangle t meets the surface or comes closer to it than `gap`.
  bool near_surface(const Triangle& t, double gap) const {
    const Kernel::Triangle_3 query = triangle(t);
    if (gap == 0) return tree->do_intersect(query);
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : t) box.extend(p);
    const CGAL::Bbox_3 grown(box.min().x() - gap, box.min().y() - gap, box.min().z() - gap, box.max().x() + gap,
                             box.max().y() + gap, box.max().z() + gap);
    std::vector<Primitive::Id> near;
    tree->all_intersected_primitives(grown, std::back_inserter(near));
    for (const Primitive::Id face : near)
      if (CGAL::squared_distance(query, triangle(triangles[face.idx()])) < gap * gap) return true;
    return false;
  }

  // Whether any part of this shape, placed by q ↦ scale·R·q + t, is hit. Its sphere tree is walked
  // from the root: visit(centre, radius) of each placed sphere says to skip it, to stop (a hit) or
  // to descend, and at a leaf hit(triangle, middle, spread) tests each placed triangle, `spread`
  // bounding its corners' distance from `middle`.
  enum class Visit { Skip, Hit, Descend };
  template <class SphereVisit, class TriangleHit>
  bool any_placed(const Eigen::Matrix3d& R, double scale, const Eigen::Vector3d& t, SphereVisit visit,
                  TriangleHit hit) const {
    const Eigen::Matrix3d M = scale * R;
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const SphereNode& node = spheres[size_t(stack.back())];
      stack.pop_back();
      const Visit v = visit(Eigen::Vector3d(M * node.centre + t), scale * node.radius);
      if (v == Visit::Skip) continue;
      if (v == Visit::Hit) return true;
      if (node.children[0] >= 0) {
        stack.push_back(node.children[1]);
        stack.push_back(node.children[0]);
        continue;
      }
      for (int n = node.first; n < node.first + node.count; ++n) {
        const Triangle& q = triangles[size_t(order[size_t(n)])];
        const Triangle placed{M * q[0] + t, M * q[1] + t, M * q[2] + t};
        const Eigen::Vector3d middle = (placed[0] + placed[1] + placed[2]) / 3;
        const double spread =
            std::max({(placed[0] - middle).norm(), (placed[1] - middle).norm(), (placed[2] - middle).norm()});
        if (hit(placed, middle, spread)) return true;
      }
    }
    return false;
  }

  int build_spheres(int first, int count) {
    Eigen::AlignedBox3d box, centroids;
    for (int k = first; k < first + count; ++k) {
      const Triangle& t = triangles[size_t(order[size_t(k)])];
      for (const Eigen::Vector3d& p : t) box.extend(p);
      centroids.extend((t[0] + t[1] + t[2]) / 3);
    }
    SphereNode node;
    node.centre = box.center();
    for (int k = first; k < first + count; ++k)
      for (const Eigen::Vector3d& p : triangles[size_t(order[size_t(k)])])
        node.radius = std::max(node.radius, (p - node.centre).norm());
    node.first = first;
    node.count = count;
    const int index = int(spheres.size());
    spheres.push_back(node);
    if (count <= kLeafTriangles) return index;
    int axis;
    centroids.sizes().maxCoeff(&axis);
    auto key = [&](int t) {
      const Triangle& tri = triangles[size_t(t)];
      return std::make_pair(tri[0][axis] + tri[1][axis] + tri[2][axis], t);
    };
    const auto begin = order.begin() + first, middle = begin + count / 2;
    std::nth_element(begin, middle, begin + count, [&](int a, int b) { return key(a) < key(b); });
    const int left = build_spheres(first, count / 2);
    const int right = build_spheres(first + count / 2, count - count / 2);
    spheres[size_t(index)].children[0] = left;
    spheres[size_t(index)].children[1] = right;
    return index;
  }
};

SolidShape::SolidShape(const Mesh& object, const Eigen::Vector3d& reference, Progress& progress, int grid_nodes)
    : data_(std::make_unique<Data>()) {
  Data& d = *data_;
  std::vector<SurfaceMesh::Vertex_index> vertices;
  for (Eigen::Index i = 0; i < object.V.rows(); ++i)
    vertices.push_back(d.mesh.add_vertex(point(object.V.row(i).transpose() - reference)));
  Eigen::AlignedBox3d box;
  for (Eigen::Index f = 0; f < object.F.rows(); ++f) {
    Triangle t;
    for (int k = 0; k < 3; ++k) t[size_t(k)] = object.V.row(object.F(f, k)).transpose() - reference;
    for (const Eigen::Vector3d& p : t) box.extend(p);
    d.mesh.add_face(vertices[size_t(object.F(f, 0))], vertices[size_t(object.F(f, 1))],
                    vertices[size_t(object.F(f, 2))]);
    d.triangles.push_back(t);
  }
  // On a container of a million faces each step before the grid takes a second or two: each
  // reports, and so checks for cancellation.
  progress.report(kMeshShare);
  d.tree = std::make_unique<Tree>(faces(d.mesh).first, faces(d.mesh).second, d.mesh);
  d.tree->build();
  d.side = std::make_unique<Side>(*d.tree);
  progress.report(kTreeShare);

  const double side = box.sizes().maxCoeff();
  d.spacing = side * (1 + 2 * kGridMargin) / (grid_nodes - 1);
  d.origin = box.min() - Eigen::Vector3d::Constant(kGridMargin * side);
  for (int k = 0; k < 3; ++k) d.nodes[k] = int(std::ceil((box.sizes()[k] + 2 * kGridMargin * side) / d.spacing)) + 1;
  d.distance.resize(size_t(d.nodes.prod()));
  // Each node's closest-point query starts from its neighbour's closest point, at most a spacing
  // farther than its own: a tight first bound for the tree's walk (a container of 1.5 million
  // faces has a million nodes). A slice of nodes at a time, reporting (and so checking for
  // cancellation) after each.
  std::vector<Kernel::Point_3> row_hints(size_t(d.nodes.y()), point(d.triangles.front()[0]));
  for (int z = 0; z < d.nodes.z(); ++z) {
    tbb::parallel_for(0, d.nodes.y(), [&](int y) {
      Kernel::Point_3 hint = row_hints[size_t(y)];
      for (int x = 0; x < d.nodes.x(); ++x) {
        const Kernel::Point_3 p = point(d.origin + d.spacing * Eigen::Vector3d(x, y, z));
        hint = d.tree->closest_point(p, hint);
        if (x == 0) row_hints[size_t(y)] = hint;
        const double unsigned_distance = std::sqrt(CGAL::squared_distance(p, hint));
        d.distance[size_t(x + d.nodes.x() * (y + d.nodes.y() * z))] =
            (*d.side)(p) == CGAL::ON_BOUNDED_SIDE ? -unsigned_distance : unsigned_distance;
      }
    });
    progress.report(kTreeShare + (kGridShare - kTreeShare) * (z + 1) / d.nodes.z());
  }
  d.order.resize(d.triangles.size());
  std::iota(d.order.begin(), d.order.end(), 0);
  d.build_spheres(0, int(d.triangles.size()));
  progress.report(1);
}

SolidShape::~SolidShape() = default;
SolidShape::SolidShape(SolidShape&&) noexcept = default;

bool SolidShape::conflicts(const Placement& a, const SolidShape& other, const Placement& b, double gap) const {
  const Data& self = *data_;
  const Data& them = *other.data_;
  using Visit = Data::Visit;
  // The other shape's coordinates in this one's: p = k·R·q + t.
  const double k = b.scale / a.scale, local_gap = gap / a.scale;
  const Eigen::Matrix3d R = a.rotation.transpose() * b.rotation;
  const Eigen::Vector3d t = a.rotation.transpose() * (b.centre - a.centre) / a.scale;
  const double reach = self.spheres.front().radius + self.spheres.front().centre.norm();
  const bool meet = them.any_placed(
      R, k, t,
      [&](const Eigen::Vector3d& centre, double radius) {
        if (centre.norm() - radius > reach + local_gap) return Visit::Skip;
        const auto [lower, upper] = self.bounds(centre);
        if (lower - radius > local_gap) return Visit::Skip;
        return upper + radius < 0 ? Visit::Hit : Visit::Descend;
      },
      [&](const Triangle& placed, const Eigen::Vector3d& middle, double spread) {
        const auto [low, high] = self.bounds(middle);
        if (low - spread > local_gap) return false;
        return high + spread < 0 || self.near_surface(placed, local_gap) || self.inside(placed[0]);
      });
  if (meet) return true;
  // No triangle of the other shape comes near this one: either apart, or this one inside it.
  const Eigen::Vector3d corner = self.triangles.front()[0];
  const Eigen::Vector3d there = b.rotation.transpose() * (a.centre + a.scale * a.rotation * corner - b.centre) / b.scale;
  return them.inside(there);
}

bool SolidShape::escapes(const SolidShape& other, const Placement& b, double gap) const {
  const Data& self = *data_;
  using Visit = Data::Visit;
  return other.data_->any_placed(
      b.rotation, b.scale, b.centre,
      [&](const Eigen::Vector3d& centre, double radius) {
        const auto [lower, upper] = self.bounds(centre);
        if (upper + radius < -gap) return Visit::Skip;
        return lower - radius > 0 ? Visit::Hit : Visit::Descend;
      },
      [&](const Triangle& placed, const Eigen::Vector3d& middle, double spread) {
        const auto [low, high] = self.bounds(middle);
        if (high + spread < -gap) return false;
        return low - spread > 0 || self.near_surface(placed, gap) || !self.inside(placed[0]);
      });
}

Eigen::Vector3d SolidShape::inward(const Eigen::Vector3d& p) const {
  const Data& d = *data_;
  // The gradient of the trilinear interpolation of the grid's cell nearest to p, negated.
  const Eigen::Vector3i low = d.cell_of(p);
  const Eigen::Vector3d t = ((p - d.origin) / d.spacing - low.cast<double>()).cwiseMax(0.0).cwiseMin(1.0);
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3i offset(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
    const double f = d.node_distance(low + offset);
    for (int k = 0; k < 3; ++k) {
      double weight = offset[k] ? 1.0 : -1.0;
      for (int other = 0; other < 3; ++other)
        if (other != k) weight *= offset[other] ? t[other] : 1 - t[other];
      gradient[k] += weight * f;
    }
  }
  const double length = gradient.norm();
  return length > 0 ? Eigen::Vector3d(-gradient / length) : Eigen::Vector3d::Zero();
}

bool all_closed(const std::vector<Mesh>& objects) {
  for (const Mesh& m : objects) {
    const Topology topology = mesh_topology(m.F, m.V.rows());
    if (topology.boundary_edges > 0 || topology.nonmanifold_edges > 0) return false;
  }
  return true;
}

}  // namespace tessa::pack
