// Packing objects in a container by power-diagram partition and per-cell fitting, with swaps,
// relocations and insertions (Ma, Chen, Hu, Wang, "Packing irregular objects in 3D space via hybrid
// optimization", CGF/SGP 2018).
//
// Each iteration partitions the container by the power diagram of the objects' reference points,
// weighted by the squares of their inscribed radii at the current common scale (so that a face of
// the diagram lies between two objects rather than between their centres), and fits every object
// into its cell with fit_rigid: the object moves, turns and grows to the largest scale its cell
// allows. The cells are disjoint and every object lies in its own, so objects never overlap, and
// shrinking an object about its reference point keeps it in its cell: every object can take the
// smallest fitted scale at once, which is the common scale. Combinatorial moves then raise the
// common scale: the tightest object trades places with a neighbour of another kind when both fit
// better so, or moves to the largest empty space left in the container. Without a count, the
// largest count whose common scale reaches full size is searched for.
#include <tbb/parallel_for.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>

#include "convex_fit.h"
#include "hard_particle_compression.h"
#include "linear_program.h"
#include "lloyd.h"
#include "random.h"
#include "solid_shape.h"
#include "tessa/closest_point.h"
#include "tessa/errors.h"
#include "tessa/nearest_neighbors.h"
#include "tessa/pack.h"
#include "tessa/parallel.h"
#include "tessa/topology.h"

namespace tessa {
namespace {

using namespace pack;
using Points = PointIndex<3>::Points;

// Neighbours whose bisectors bound a cell at first; more are added when the fitted object reaches
// beyond what they guarantee.
constexpr int kNeighbours = 24;
// Largest turn of an object per iteration, in radians.
constexpr double kMaxTurn = 0.2;
// The partition phase's layout shrinks by this fraction before the compression, so that no two
// objects touch: each hull then lies strictly inside its convex cell.
constexpr double kCompressionShrink = 1e-3;
// A non-convex container's fit adds the surface points an object holds to its obstacles for at most
// this many rounds, ignoring crossings shallower than the tolerance (times the object's size).
constexpr int kSurfaceRounds = 32;
constexpr double kSurfaceTolerance = 1e-3;
constexpr double kMaxWallSamples = 4e6;
// The distance grid of a non-convex container's surface for the compression: twice as fine as an
// object's, as the objects are smaller than the container (60 icospheres in spot.obj: 91 s with 64
// nodes along its longest side, 58 s with 128).
constexpr int kContainerGridNodes = 128;
// The shares of the progress that end with the container's setup (its hull, samples and search
// trees) and with the solids' distance grids: a second or less for most inputs; on a container of
// 1.5 million faces, 6 s and then most of a minute.
constexpr double kContainerShare = 0.01, kSolidsShare = 0.05;

// The container as the fitting sees it: the half-spaces of its convex hull and, when it is not
// convex, points on its surface that the objects keep clear of, and an inside test.
struct Container {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

  std::vector<Halfspace> walls;
  double volume = 0;
  bool convex = true;
  Eigen::AlignedBox3d box;
  Points surface;  // samples on a non-convex container's surface
  std::unique_ptr<PointIndex<3>> surface_index;
  SurfaceMesh mesh;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>> side;
  std::unique_ptr<ClosestPoint> closest;  // on a non-convex container's surface
  std::unique_ptr<SolidShape> solid;      // a non-convex container's surface, for the compression

  bool inside(const Eigen::Vector3d& p) const {
    for (const Halfspace& h : walls)
      if (h.normal.dot(p) > h.offset) return false;
    return convex || (*side)(Kernel::Point_3(p.x(), p.y(), p.z())) == CGAL::ON_BOUNDED_SIDE;
  }
  // Distance from an inside point p to the container's boundary (to its samples when not convex).
  double clearance(const Eigen::Vector3d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Halfspace& h : walls) d = std::min(d, h.offset - h.normal.dot(p));
    if (!convex) {
      uint32_t index;
      double squared;
      surface_index->nearest(p.data(), 1, &index, &squared);
      d = std::min(d, std::sqrt(squared));
    }
    return d;
  }
  // The surface samples within `radius` of p.
  Obstacles obstacles_near(const Eigen::Vector3d& p, double radius) const {
    Obstacles near;
    if (convex) return near;
    std::vector<std::pair<uint32_t, double>> found;
    surface_index->within(p.data(), radius * radius, found);
    for (const auto& [index, squared] : found) near.push_back(surface.row(index).transpose());
    return near;
  }
};

// The half-spaces of a shape's hull faces in world coordinates.
std::vector<Halfspace> hull_planes(const ConvexShape& hull) {
  std::vector<Halfspace> planes;
  for (Eigen::Index f = 0; f < hull.normals.cols(); ++f)
    planes.push_back({hull.normals.col(f), hull.offsets[f] + hull.normals.col(f).dot(hull.reference)});
  return planes;
}

// The container of a packing with `count` objects (0: as many as fit at full size) of which the
// smallest has radius `smallest_radius`: the surface of a non-convex one is sampled every quarter of
// that object's radius at the scale a count of hulls of `mean_hull_volume` would take at a density of
// 30% (at scale 1 without a count), with at most kMaxWallSamples samples. Each step can take a
// second or two on a million faces, and reports (so checks for cancellation) when done.
Container make_container(const Mesh& mesh, int count, double smallest_radius, double mean_hull_volume,
                         Progress& progress) {
  validate_mesh(mesh);
  const Topology topology = mesh_topology(mesh.F, mesh.V.rows());
  progress.report(0.15);
  if (topology.boundary_edges > 0 || topology.nonmanifold_edges > 0)
    throw InputError("the container is not closed: it has " + std::to_string(topology.boundary_edges) +
                     " boundary edges and " + std::to_string(topology.nonmanifold_edges) +
                     " non-manifold edges (fill its holes first)");
  // Its volume and its inside come from the faces' orientation: with some faces flipped, both are
  // wrong, and the packing searched for minutes.
  if (topology.misoriented_edges > 0)
    throw InputError("the container's faces are not consistently oriented: " +
                     std::to_string(topology.misoriented_edges) +
                     " edges join faces that face opposite ways (recalculate its normals first)");
  const ConvexShape hull = convex_shape(mesh, "the container");
  progress.report(0.35);
  Container container;
  container.volume = hull.volume;
  container.walls = hull_planes(hull);
  container.box = Eigen::AlignedBox3d(mesh.V.colwise().minCoeff().transpose(), mesh.V.colwise().maxCoeff().transpose());
  container.convex = hull.volume >= (1 - 1e-6) * hull.hull_volume;
  if (container.convex) return container;
  const double scale = count > 0 ? std::cbrt(0.3 * container.volume / (count * mean_hull_volume)) : 1.0;
  const double spacing = std::max(0.25 * smallest_radius * scale, std::sqrt(surface_area(mesh) / kMaxWallSamples));
  std::vector<Eigen::Vector3d> samples;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) samples.push_back(mesh.V.row(i).transpose());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    // A triangular grid on the face with steps no longer than the spacing.
    const int steps = int(std::ceil(std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / spacing));
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; i + j <= steps; ++j)
        if (steps > 1 && (i + j) > 0 && i < steps && j < steps)
          samples.push_back(a + (b - a) * (double(i) / steps) + (c - a) * (double(j) / steps));
  }
  container.surface.resize(Eigen::Index(samples.size()), 3);
  for (size_t k = 0; k < samples.size(); ++k) container.surface.row(Eigen::Index(k)) = samples[k].transpose();
  container.surface_index = std::make_unique<PointIndex<3>>(container.surface);
  progress.report(0.45);
  std::vector<Container::SurfaceMesh::Vertex_index> vertices;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    vertices.push_back(container.mesh.add_vertex({mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2)}));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    container.mesh.add_face(vertices[size_t(mesh.F(f, 0))], vertices[size_t(mesh.F(f, 1))], vertices[size_t(mesh.F(f, 2))]);
  container.side = std::make_unique<CGAL::Side_of_triangle_mesh<Container::SurfaceMesh, Container::Kernel>>(container.mesh);
  // The inside test builds its search tree at its first call: here, not in the first iteration.
  const Eigen::Vector3d centre = container.box.center();
  (*container.side)(Container::Kernel::Point_3(centre.x(), centre.y(), centre.z()));
  progress.report(0.7);
  container.closest = std::make_unique<ClosestPoint>(mesh.V, mesh.F);
  progress.report(1);
  return container;
}

// An object's cell: the power bisectors with its neighbours, and the container's walls near it.
struct Cell {
  std::vector<Halfspace> planes;
  std::vector<char> has_wall;  // per wall of the container
};

// One object of the packing: which shape, where, and the largest scale its cell allowed.
struct Instance {
  int source = 0;
  Placement at;
};

struct Layout {
  std::vector<Instance> instances;
  double scale = 0;  // the common scale: the smallest fitted scale, at most the target
};

class ContainerPacker {
 public:
  ContainerPacker(const Container& container, const std::vector<ConvexShape>& shapes,
                  const ContainerPackingOptions& options, Progress& progress)
      : container_(container), shapes_(shapes), options_(options), progress_(progress), random_(options.seed) {
    for (const ConvexShape& s : shapes_) {
      inradius_.push_back(s.offsets.minCoeff());
      equivalent_radius_.push_back(std::cbrt(3 * s.hull_volume / (4 * M_PI)));
    }
    for (const ConvexShape& s : shapes_) {
      max_radius_ = std::max(max_radius_, s.radius);
      mean_radius_ += s.radius / double(shapes_.size());
    }
  }

  // `count` objects drawn evenly from the shapes, spread over the container by Lloyd iterations
  // on a grid of points inside it, turned at random.
  Layout initial_layout(int count) {
    sample_interior(std::max(64 * count, 4000));
    Points sites(count, 3);
    for (int k = 0; k < count; ++k) sites.row(k) = grid_.row(random_.below(int(grid_.rows())));
    sites = lloyd_sites(grid_, std::move(sites), 10, progress_);
    Layout layout;
    for (int k = 0; k < count; ++k) {
      Instance instance;
      instance.source = k % int(shapes_.size());
      instance.at.centre = sites.row(k).transpose();
      if (options_.rotate) instance.at.rotation = random_.rotation();
      layout.instances.push_back(instance);
    }
    return layout;
  }

  // `count` objects on the points of a face-centred cubic lattice inside the container, spaced as
  // widely as lets `count` points keep half the spacing from the walls: the densest packing of
  // equal spheres, a good start for roundish objects.
  Layout lattice_layout(int count) {
    Layout layout = initial_layout(count);
    const Eigen::Vector3d low = container_.box.min(), size = container_.box.sizes();
    auto lattice = [&](double spacing) {
      std::vector<std::pair<double, Eigen::Vector3d>> points;  // (-clearance, point)
      const double cube = spacing * std::sqrt(2.0);
      const Eigen::Vector3i steps = (size / cube).array().ceil().cast<int>() + 1;
      const Eigen::Vector3d basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
      for (int i = 0; i < steps.x(); ++i)
        for (int j = 0; j < steps.y(); ++j)
          for (int k = 0; k < steps.z(); ++k)
            for (const Eigen::Vector3d& b : basis) {
              const Eigen::Vector3d p = low + Eigen::Vector3d::Constant(0.5 * spacing) + cube * (Eigen::Vector3d(i, j, k) + b);
              if (!container_.inside(p)) continue;
              const double clearance = container_.clearance(p);
              if (clearance >= 0.5 * spacing) points.emplace_back(-clearance, p);
            }
      std::stable_sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      return points;
    };
    double low_spacing = 0, high_spacing = size.maxCoeff();
    for (int bisection = 0; bisection < 40; ++bisection) {
      const double mid = 0.5 * (low_spacing + high_spacing);
      (int(lattice(mid).size()) >= count ? low_spacing : high_spacing) = mid;
    }
    const auto points = lattice(low_spacing);
    if (int(points.size()) < count) return layout;
    for (int k = 0; k < count; ++k) layout.instances[size_t(k)].at.centre = points[size_t(k)].second;
    return layout;
  }

  // One partition-and-fit iteration towards the target scale, then the combinatorial moves.
  void iterate(Layout& layout, double target) {
    const int n = int(layout.instances.size());
    Points centres(n, 3);
    Eigen::VectorXd weights(n);
    for (int i = 0; i < n; ++i) {
      const Instance& instance = layout.instances[size_t(i)];
      centres.row(i) = instance.at.centre.transpose();
      weights[i] = std::pow(layout.scale * inradius_[size_t(instance.source)], 2);
    }
    const PointIndex<3> index(centres);
    const double max_weight = weights.maxCoeff();
    std::vector<Instance> fitted(layout.instances);
    cells_.assign(size_t(n), {});
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 4), [&](const tbb::blocked_range<int>& range) {
      for (int i = range.begin(); i < range.end(); ++i) {
        progress_.check();
        fitted[size_t(i)].at = fit_in_cell(layout.instances[size_t(i)], i, centres, weights, max_weight, index,
                                           cells_[size_t(i)]);
      }
    });
    layout.instances = std::move(fitted);
    layout.scale = common_scale(layout, target);
    swap_tightest(layout, target, index);
    if (++iterations_ % 5 == 0) relocate_tightest(layout, target);
  }

  // One step of joint compaction: keeping each neighbouring pair apart along the line of their
  // reference points (the normal of their power bisector) and each object inside the walls, moves
  // all objects at once by at most `step` to the largest common scale — a linear program over all
  // positions and the scale. Returns whether the scale grew.
  bool compact(Layout& layout, double step) {
    const int n = int(layout.instances.size());
    const double grown = layout.scale * 1.05;
    Points centres(n, 3);
    for (int i = 0; i < n; ++i) centres.row(i) = layout.instances[size_t(i)].at.centre.transpose();
    const PointIndex<3> index(centres);
    std::vector<Eigen::VectorXd> rows;
    std::vector<double> bounds;
    const Eigen::Index columns = 3 * n + 1;
    std::vector<uint32_t> indices;
    std::vector<double> squared;
    for (int i = 0; i < n; ++i) {
      progress_.check();
      const Instance& a = layout.instances[size_t(i)];
      const ConvexShape& shape_a = shapes_[size_t(a.source)];
      for (const Halfspace& wall : container_.walls) {
        const double h = support(shape_a, a.at.rotation, wall.normal);
        if (wall.offset - wall.normal.dot(a.at.centre) > grown * h + 2 * step + options_.gap) continue;
        Eigen::VectorXd row = Eigen::VectorXd::Zero(columns);
        row.segment<3>(3 * i) = wall.normal;
        row[3 * n] = h;
        rows.push_back(row);
        bounds.push_back(wall.offset - options_.gap);
      }
      // Pairs that could touch within the step: all within reach, found by growing the query.
      const double reach = grown * (shape_a.radius + max_radius_) + 4 * step + options_.gap;
      for (int k = std::min(kNeighbours, n);; k = std::min(2 * k, n)) {
        indices.resize(size_t(k)), squared.resize(size_t(k));
        const int found = index.nearest(centres.row(i).data(), k, indices.data(), squared.data());
        if (found < n && squared[size_t(found - 1)] <= reach * reach) continue;
        for (int q = 0; q < found && squared[size_t(q)] <= reach * reach; ++q) {
          const int j = int(indices[size_t(q)]);
          if (j <= i) continue;
          const Instance& b = layout.instances[size_t(j)];
          const Eigen::Vector3d d = b.at.centre - a.at.centre;
          if (d.norm() == 0) continue;
          const Eigen::Vector3d normal = d.normalized();
          const double h = support(shape_a, a.at.rotation, normal) +
                           support(shapes_[size_t(b.source)], b.at.rotation, -normal);
          if (d.norm() > grown * h + 4 * step + options_.gap) continue;
          Eigen::VectorXd row = Eigen::VectorXd::Zero(columns);
          row.segment<3>(3 * i) = normal;
          row.segment<3>(3 * j) = -normal;
          row[3 * n] = h;
          rows.push_back(row);
          bounds.push_back(-options_.gap);
        }
        break;
      }
    }
    LinearProgram lp;
    lp.A.resize(Eigen::Index(rows.size()), columns);
    lp.b.resize(Eigen::Index(rows.size()));
    for (size_t r = 0; r < rows.size(); ++r) lp.A.row(Eigen::Index(r)) = rows[r], lp.b[Eigen::Index(r)] = bounds[r];
    lp.objective = Eigen::VectorXd::Zero(columns);
    lp.objective[3 * n] = 1;
    lp.lower.resize(columns), lp.upper.resize(columns);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        lp.lower[3 * i + c] = centres(i, c) - step;
        lp.upper[3 * i + c] = centres(i, c) + step;
      }
    lp.lower[3 * n] = 0;
    lp.upper[3 * n] = grown;
    const auto x = maximise(lp);
    ++iterations_;
    if (!x || (*x)[3 * n] <= layout.scale) return false;
    layout.scale = (*x)[3 * n];
    for (int i = 0; i < n; ++i) {
      layout.instances[size_t(i)].at.centre = x->segment<3>(3 * i);
      layout.instances[size_t(i)].at.scale = layout.scale;
    }
    return true;
  }

  int iterations() const { return iterations_; }

  // The empty spaces: grid points whose distance to every object's bounding sphere and to the
  // container's boundary is largest, greedily, each at least `radius` away from the last ones.
  std::vector<Eigen::Vector3d> empty_spaces(const Layout& layout, double radius, int skip, int wanted) const {
    std::vector<Eigen::Vector3d> found;
    const int n = int(layout.instances.size());
    Points centres(std::max(n, 1), 3);
    centres.setConstant(std::numeric_limits<double>::infinity());
    for (int i = 0; i < n; ++i) centres.row(i) = layout.instances[size_t(i)].at.centre.transpose();
    const PointIndex<3> index(centres);
    std::vector<double> clearance(size_t(grid_.rows()));
    for (Eigen::Index g = 0; g < grid_.rows(); ++g) {
      const Eigen::Vector3d p = grid_.row(g).transpose();
      double c = container_.clearance(p) - options_.gap;
      uint32_t indices[9];
      double squared[9];
      const int k = n > 0 ? index.nearest(p.data(), std::min(9, n), indices, squared) : 0;
      for (int q = 0; q < k; ++q) {
        if (int(indices[q]) == skip) continue;
        const Instance& other = layout.instances[indices[q]];
        c = std::min(c, std::sqrt(squared[q]) - layout.scale * shapes_[size_t(other.source)].radius - options_.gap);
      }
      clearance[size_t(g)] = c;
    }
    while (int(found.size()) < wanted) {
      const auto best = std::max_element(clearance.begin(), clearance.end());
      if (best == clearance.end() || *best < radius) break;
      const Eigen::Vector3d p = grid_.row(best - clearance.begin()).transpose();
      found.push_back(p);
      for (Eigen::Index g = 0; g < grid_.rows(); ++g)
        clearance[size_t(g)] = std::min(clearance[size_t(g)], (grid_.row(g).transpose() - p).norm() - radius);
    }
    return found;
  }

  double mean_radius() const { return mean_radius_; }

 private:
  void sample_interior(int wanted) {
    const Eigen::Vector3d size = container_.box.sizes();
    const double spacing = std::cbrt(container_.volume / wanted);
    const Eigen::Vector3i steps = (size / spacing).array().ceil().cast<int>().max(1);
    std::vector<Eigen::Vector3d> inside;
    for (int i = 0; i < steps.x(); ++i)
      for (int j = 0; j < steps.y(); ++j)
        for (int k = 0; k < steps.z(); ++k) {
          const Eigen::Vector3d p = container_.box.min() + ((Eigen::Vector3d(i, j, k).array() + 0.5) *
                                                            size.array() / steps.cast<double>().array()).matrix();
          if (container_.inside(p)) inside.push_back(p);
        }
    if (inside.empty()) inside.push_back(container_.box.center());
    grid_.resize(Eigen::Index(inside.size()), 3);
    for (size_t g = 0; g < inside.size(); ++g) grid_.row(Eigen::Index(g)) = inside[g].transpose();
  }

  // Fits instance i into its power cell, adding bisectors of farther objects until those it lists
  // guarantee that no other object's bisector can reach the fitted object.
  Placement fit_in_cell(const Instance& instance, int i, const Points& centres, const Eigen::VectorXd& weights,
                        double max_weight, const PointIndex<3>& index, Cell& cell) const {
    const ConvexShape& shape = shapes_[size_t(instance.source)];
    const int n = int(centres.rows());
    const double max_scale = container_.box.sizes().norm() / shape.radius;
    const double max_turn = options_.rotate ? kMaxTurn : 0.0;
    std::vector<uint32_t> indices;
    std::vector<double> squared;
    Obstacles obstacles;
    for (int k = std::min(kNeighbours, n - 1);; k = std::min(2 * k, n - 1)) {
      indices.resize(size_t(k + 1)), squared.resize(size_t(k + 1));
      const int found = index.nearest(centres.row(i).data(), k + 1, indices.data(), squared.data());
      cell.planes.clear();
      cell.has_wall.assign(container_.walls.size(), 0);
      double reach = std::numeric_limits<double>::infinity(), nearest = reach;
      for (int q = 0; q < found; ++q) {
        const int j = int(indices[size_t(q)]);
        if (j == i) continue;
        const Eigen::Vector3d d = (centres.row(j) - centres.row(i)).transpose();
        const double length = d.norm();
        if (length == 0) continue;  // coincident: one of the two moves away through the others
        // Power bisector |x − c_i|² − w_i = |x − c_j|² − w_j, each side keeping half the gap.
        const double offset = (centres.row(j).squaredNorm() - centres.row(i).squaredNorm() - weights[j] + weights[i]) /
                              (2 * length);
        cell.planes.push_back({d / length, offset - 0.5 * options_.gap});
        reach = std::sqrt(squared[size_t(q)]);
        nearest = std::min(nearest, length);
      }
      // The walls an object of its last scale, grown by half, or as wide as the distance to its
      // nearest neighbour, would reach; fit_within_walls adds those it then crosses.
      const double near = std::max(1.5 * instance.at.scale * shape.radius, std::isfinite(nearest) ? nearest : 0.0);
      for (size_t w = 0; w < container_.walls.size(); ++w) {
        const Halfspace& wall = container_.walls[w];
        if (wall.offset - wall.normal.dot(instance.at.centre) <= near + options_.gap) add_wall(cell, w);
      }
      const Placement fit = fit_within_walls(shape, instance.at, cell, obstacles, max_scale, max_turn);
      // A bisector with an unlisted object j (|c_j − c_i| ≥ reach) lies at least
      // (reach² + w_i − w_max) / (2·reach) from c_i.
      const double guaranteed = found == n ? std::numeric_limits<double>::infinity()
                                           : (reach * reach + weights[i] - max_weight) / (2 * reach);
      const double extent = (fit.centre - centres.row(i).transpose()).norm() + fit.scale * shape.radius;
      if (k >= n - 1 || extent + options_.gap <= guaranteed) return fit;
    }
  }

  void add_wall(Cell& cell, size_t w) const {
    const Halfspace& wall = container_.walls[w];
    cell.planes.push_back({wall.normal, wall.offset - options_.gap});
    cell.has_wall[w] = 1;
  }

  // fit_rigid (with the surface kept clear when the container is not convex) in the cell's planes,
  // refitted with every wall of the container the fit crosses added to them until it crosses none.
  // A wall far from an object cannot bound it, and a container's hull has hundreds of walls (596 for
  // spot.obj), where every plane is a row of each linear program and fit_rigid's turn takes up to
  // four rows a plane.
  Placement fit_within_walls(const ConvexShape& shape, const Placement& start, Cell& cell, Obstacles& obstacles,
                             double max_scale, double max_turn) const {
    const double tolerance = 1e-9 * container_.box.sizes().norm();
    for (;;) {
      Placement fit = fit_rigid(shape, start, cell.planes, obstacles, options_.gap, max_scale, max_turn);
      if (!container_.convex) fit = clear_of_surface(shape, start, cell.planes, obstacles, fit, max_scale, max_turn);
      bool crossed = false;
      for (size_t w = 0; w < container_.walls.size(); ++w) {
        const Halfspace& wall = container_.walls[w];
        if (cell.has_wall[w] || fit.scale * support(shape, fit.rotation, wall.normal) + wall.normal.dot(fit.centre) <=
                                    wall.offset - options_.gap + tolerance)
          continue;
        add_wall(cell, w);
        crossed = true;
      }
      if (!crossed) return fit;
    }
  }

  // A fit in a non-convex container, refitted with the surface points it holds added to its
  // obstacles until it holds none: its program then has the few dozen rows that bound it, where
  // the samples within its reach number thousands. When the rounds run out first (a corner creeping
  // along the surface between the samples), or a round finds only points already listed, it shrinks
  // about its centre to the largest scale at which it holds none (a bisection).
  Placement clear_of_surface(const ConvexShape& shape, const Placement& start, const std::vector<Halfspace>& cell,
                             Obstacles& obstacles, Placement fit, double max_scale, double max_turn) const {
    std::set<std::array<double, 3>> listed;
    for (const Eigen::Vector3d& q : obstacles) listed.insert({q.x(), q.y(), q.z()});
    for (int round = 0;; ++round) {
      const Obstacles held = held_surface(shape, fit);
      if (held.empty()) return fit;
      if (round == kSurfaceRounds) break;
      const size_t listed_before = obstacles.size();
      for (const Eigen::Vector3d& q : held)
        if (listed.insert({q.x(), q.y(), q.z()}).second) obstacles.push_back(q);
      if (obstacles.size() == listed_before) break;  // the program keeps them out only up to its tolerance
      fit = fit_rigid(shape, start, cell, obstacles, options_.gap, max_scale, max_turn);
    }
    double clear = 0, held = fit.scale;
    for (int step = 0; step < 30; ++step) {
      Placement trial = fit;
      trial.scale = 0.5 * (clear + held);
      (held_surface(shape, trial).empty() ? clear : held) = trial.scale;
    }
    fit.scale = clear;
    return fit;
  }

  // The points of a non-convex container's surface that the placed shape, grown by the gap, holds:
  // its samples, and for each corner of the shape outside, where the segment from the centre
  // crosses the surface (a bisection, on the inside: a point of the shape) with the samples around
  // it, or for a corner nearer to the surface than the gap, the nearest surface point. Between the
  // samples a corner can cross the surface; one crossing at a time, it would creep along it. All
  // the samples near the shape, and the surface point nearest to its centre, when its centre has
  // left the container.
  Obstacles held_surface(const ConvexShape& shape, const Placement& at) const {
    const double reach = at.scale * shape.radius + options_.gap;
    // The program's solution meets its rows up to its tolerance, and a corner may cross the surface
    // by less than this between the samples: each round would push it out by a fraction more.
    const double tolerance = kSurfaceTolerance * reach;
    Obstacles near = container_.obstacles_near(at.centre, reach);
    if (!container_.inside(at.centre)) {
      near.push_back((*container_.closest)(at.centre).point);
      return near;
    }
    Obstacles held;
    for (const Eigen::Vector3d& q : near) {
      const Eigen::Vector3d local = at.rotation.transpose() * (q - at.centre);
      if ((shape.normals.transpose() * local - at.scale * shape.offsets).maxCoeff() < options_.gap - tolerance)
        held.push_back(q);
    }
    // The ball about the centre that reaches no surface holds the corners within it.
    const double clear = std::sqrt(container_.closest->squared_distance(at.centre)) - options_.gap;
    for (Eigen::Index j = 0; j < shape.points.cols(); ++j) {
      if (at.scale * shape.points.col(j).norm() < clear) continue;
      const Eigen::Vector3d corner = at.centre + at.scale * (at.rotation * shape.points.col(j));
      const bool outside = !container_.inside(corner);
      if (!outside && !(options_.gap > tolerance)) continue;
      const ClosestPoint::Hit hit = (*container_.closest)(corner);
      if (outside && hit.squared_distance > tolerance * tolerance) {
        double in = 0, out = 1;
        for (int step = 0; step < 20; ++step) {
          const double mid = 0.5 * (in + out);
          (container_.inside(at.centre + mid * (corner - at.centre)) ? in : out) = mid;
        }
        const Eigen::Vector3d crossing = at.centre + in * (corner - at.centre);
        held.push_back(crossing);
        for (const Eigen::Vector3d& q : container_.obstacles_near(crossing, 0.25 * at.scale * shape.radius))
          held.push_back(q);
      } else if (!outside && hit.squared_distance < std::pow(options_.gap - tolerance, 2)) {
        held.push_back(hit.point);
      }
    }
    return held;
  }

  double common_scale(const Layout& layout, double target) const {
    double scale = target;
    for (const Instance& instance : layout.instances) scale = std::min(scale, instance.at.scale);
    return scale;
  }

  // The instance with the smallest fitted scale.
  int tightest(const Layout& layout) const {
    int worst = 0;
    for (int i = 1; i < int(layout.instances.size()); ++i)
      if (layout.instances[size_t(i)].at.scale < layout.instances[size_t(worst)].at.scale) worst = i;
    return worst;
  }

  // Swaps the kind of the tightest object with a neighbour's when both then fit larger in the
  // other's cell.
  void swap_tightest(Layout& layout, double target, const PointIndex<3>& index) {
    // Cells alone do not keep a non-convex container's surface out.
    if (shapes_.size() < 2 || layout.instances.size() < 2 || !container_.convex) return;
    const int worst = tightest(layout);
    Instance& a = layout.instances[size_t(worst)];
    uint32_t indices[9];
    double squared[9];
    const int found = index.nearest(a.at.centre.data(), std::min(9, int(layout.instances.size())), indices, squared);
    for (int q = 0; q < found; ++q) {
      Instance& b = layout.instances[indices[q]];
      if (b.source == a.source) continue;
      Obstacles none;
      Cell there = cells_[indices[q]], here = cells_[size_t(worst)];
      const Placement a_there = fit_within_walls(shapes_[size_t(a.source)], b.at, there, none, a.at.scale * 4, 0);
      const Placement b_here = fit_within_walls(shapes_[size_t(b.source)], a.at, here, none, b.at.scale * 4, 0);
      if (std::min(a_there.scale, b_here.scale) > std::min(a.at.scale, b.at.scale) * (1 + 1e-6)) {
        std::swap(a.source, b.source);
        a.at = b_here;
        b.at = a_there;
        layout.scale = common_scale(layout, target);
        return;
      }
    }
  }

  // Moves the tightest object into the largest empty space when that is roomier than its cell.
  void relocate_tightest(Layout& layout, double target) {
    if (layout.instances.size() < 2) return;
    const int worst = tightest(layout);
    Instance& instance = layout.instances[size_t(worst)];
    const double radius = instance.at.scale * equivalent_radius_[size_t(instance.source)];
    const auto spaces = empty_spaces(layout, radius * 1.05, worst, 1);
    if (spaces.empty()) return;
    instance.at.centre = spaces.front();
    instance.at.scale = 0;
    layout.scale = common_scale(layout, target);
  }

  const Container& container_;
  const std::vector<ConvexShape>& shapes_;
  const ContainerPackingOptions& options_;
  Progress& progress_;
  Random random_;
  std::vector<double> inradius_, equivalent_radius_;
  double max_radius_ = 0, mean_radius_ = 0;
  Points grid_;
  std::vector<Cell> cells_;
  int iterations_ = 0;
};

PackResult packing_result(const Layout& layout, const std::vector<ConvexShape>& shapes, double container_volume) {
  PackResult result;
  double volume = 0;
  for (const Instance& instance : layout.instances) {
    const ConvexShape& shape = shapes[size_t(instance.source)];
    PackInstance out;
    out.source = instance.source;
    const Eigen::Matrix3d linear = layout.scale * instance.at.rotation;
    out.matrix.topLeftCorner<3, 3>() = linear;
    out.matrix.topRightCorner<3, 1>() = instance.at.centre - linear * shape.reference;
    result.instances.push_back(out);
    volume += std::pow(layout.scale, 3) * shape.volume;
  }
  result.scale = layout.scale;
  result.coverage = volume / container_volume;
  return result;
}

Layout layout_of(const std::vector<PlacedObject>& objects, double scale) {
  Layout layout;
  for (const PlacedObject& object : objects) {
    layout.instances.push_back({object.source, object.at});
    layout.instances.back().at.scale = scale;
  }
  layout.scale = scale;
  return layout;
}

// The layout after hard-particle compression on the objects' own shapes (`solids`), up to the
// target scale; the given one when the compression does not grow it.
Layout compressed(const Layout& layout, const Container& container, const std::vector<ConvexShape>& shapes,
                  const std::vector<SolidShape>& solids, const ContainerPackingOptions& options, double target,
                  Progress& progress) {
  if (!(layout.scale < target)) return layout;
  std::vector<PlacedObject> objects;
  for (const Instance& instance : layout.instances) objects.push_back({instance.source, instance.at});
  CompressionOptions compression;
  compression.gap = options.gap;
  compression.target_scale = target;
  compression.sweeps = options.compression_sweeps;
  compression.rotate = options.rotate;
  compression.seed = options.seed;
  auto show = [&](const std::vector<PlacedObject>& shown, double scale) {
    if (options.on_layout) options.on_layout(packing_result(layout_of(shown, scale), shapes, container.volume));
  };
  const double scale = compress_packing(objects, layout.scale * (1 - kCompressionShrink), solids, shapes,
                                        container.walls, container.solid.get(), compression, progress, show);
  if (!(scale > layout.scale)) return layout;
  show(objects, scale);
  return layout_of(objects, scale);
}

// `count` objects at the largest common scale: two starts, a Lloyd-spread one and a lattice one,
// each fitted cell by cell and then compacted jointly; the better one wins, and is compressed on
// the objects' own shapes when `solids` holds them (up to `target`). Adds the iterations run to
// `iterations`.
Layout pack_counted(const Container& container, const std::vector<ConvexShape>& shapes,
                    const std::vector<SolidShape>& solids, const ContainerPackingOptions& options, int count,
                    double target, Progress& progress, int& iterations) {
  ContainerPacker packer(container, shapes, options, progress);
  Layout best;
  const double partition_share = solids.empty() ? 1.0 : 0.6;
  for (int start = 0; start < 2; ++start) {
    const auto phase = progress.phase(0.5 * partition_share * start, 0.5 * partition_share * (start + 1));
    Layout layout = start == 0 ? packer.initial_layout(count) : packer.lattice_layout(count);
    Layout start_best;
    const int first = packer.iterations();
    const int fits = start == 0 ? options.iterations / 2 : 1;
    auto show = [&](const Layout& shown) {
      if (options.on_layout) options.on_layout(packing_result(shown, shapes, container.volume));
    };
    for (int it = 0; it < fits; ++it) {
      progress.report(double(it) / options.iterations);
      packer.iterate(layout, std::numeric_limits<double>::infinity());
      if (layout.scale > start_best.scale) start_best = layout;
      show(layout);
    }
    if (container.convex && start_best.scale > 0) {
      layout = start_best;
      double step = 0.1 * start_best.scale * packer.mean_radius();
      while (packer.iterations() - first < options.iterations && step > 1e-4 * start_best.scale * packer.mean_radius()) {
        progress.report(double(packer.iterations() - first) / options.iterations);
        const double before = layout.scale;
        if (!packer.compact(layout, step) || layout.scale < before * (1 + 1e-4)) step *= 0.5;
        show(layout);
      }
      if (layout.scale > start_best.scale) start_best = layout;
    }
    if (start_best.scale > best.scale) best = start_best;
  }
  iterations += packer.iterations();
  if (solids.empty() || !(best.scale > 0)) return best;
  const auto phase = progress.phase(partition_share, 1);
  return compressed(best, container, shapes, solids, options, target, progress);
}

}  // namespace

PackResult pack_in_container(const Mesh& container_mesh, const std::vector<Mesh>& objects,
                             const ContainerPackingOptions& options, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (objects.empty()) throw InputError("no objects to pack");
  if (options.count < 0) throw InputError("count must be >= 0, got " + std::to_string(options.count));
  if (!(options.gap >= 0) || !std::isfinite(options.gap))
    throw InputError("gap must be a finite number >= 0, got " + std::to_string(options.gap));
  if (options.iterations < 1) throw InputError("iterations must be >= 1, got " + std::to_string(options.iterations));
  if (options.compression_sweeps < 0)
    throw InputError("compression_sweeps must be >= 0, got " + std::to_string(options.compression_sweeps));
  std::vector<ConvexShape> shapes;
  for (size_t k = 0; k < objects.size(); ++k) {
    const std::string name = "object " + std::to_string(k);
    try {
      validate_mesh(objects[k]);
    } catch (const InputError& e) {
      throw InputError(name + ": " + e.what());
    }
    shapes.push_back(convex_shape(objects[k], name.c_str()));
  }
  double smallest = std::numeric_limits<double>::infinity(), mean_hull_volume = 0;
  for (const ConvexShape& s : shapes) {
    smallest = std::min(smallest, s.radius);
    mean_hull_volume += s.hull_volume / double(shapes.size());
  }
  Container container = [&] {
    const auto setup = progress.phase(0, kContainerShare);
    return make_container(container_mesh, options.count, smallest, mean_hull_volume, progress);
  }();

  return with_threads(options.threads, [&] {
    std::vector<SolidShape> solids;
    const bool compress = options.compression_sweeps > 0 && all_closed(objects);
    if (compress) {
      const auto setup = progress.phase(kContainerShare, kSolidsShare);
      const double n = double(objects.size() + (container.convex ? 0 : 1));
      for (size_t k = 0; k < objects.size(); ++k) {
        const auto one = progress.phase(double(k) / n, double(k + 1) / n);
        solids.emplace_back(objects[k], shapes[k].reference, progress);
      }
      if (!container.convex) {
        const auto one = progress.phase((n - 1) / n, 1);
        container.solid = std::make_unique<SolidShape>(container_mesh, Eigen::Vector3d::Zero(), progress, kContainerGridNodes);
      }
    }
    const auto packing = progress.phase(compress ? kSolidsShare : kContainerShare, 1);
    Layout best;
    int iterations = 0;
    if (options.count > 0) {
      best = pack_counted(container, shapes, solids, options, options.count, std::numeric_limits<double>::infinity(),
                          progress, iterations);
      if (!(best.scale > 0))
        throw InputError("the objects cannot fit in the container" +
                         std::string(options.gap > 0 ? " with a gap of " + std::to_string(options.gap) : ""));
    } else {
      // Full size: the largest count whose packing reaches a common scale of 1, searched from the
      // count a 35% density of the hulls would give, growing by a quarter until a count fails. A
      // count n that reaches only a scale s < 1 suggests n·s³ at full size (the same density), which
      // the next trial takes when it lies between the largest count that fits and the smallest that
      // does not; otherwise the search bisects. Each trial compresses, so saving trials saves minutes.
      int fits = 0, fails = std::numeric_limits<int>::max();
      int count = std::max(1, int(0.35 * container.volume / mean_hull_volume));
      for (int run = 0; fails - fits > std::max(1, fits / 50); ++run) {
        const auto phase = progress.phase(1 - std::pow(0.5, run), 1 - std::pow(0.5, run + 1));
        Layout layout = pack_counted(container, shapes, solids, options, count, 1.0, progress, iterations);
        const double reached = layout.scale;
        if (reached >= 1) {
          fits = count;
          best = std::move(layout);
        } else {
          fails = count;
        }
        if (fits == 0 && count == 1) break;
        const int same_density = reached < 1 ? int(count * std::pow(std::max(reached, 0.0), 3)) : 0;
        if (fails == std::numeric_limits<int>::max())
          count += std::max(1, count / 4);
        else if (same_density > fits && same_density < fails)
          count = same_density;
        else
          count = fits == 0 ? std::max(1, count - std::max(1, count / 4)) : fits + (fails - fits) / 2;
      }
      if (fits == 0)
        throw InputError("the objects cannot fit in the container at full size" +
                         std::string(options.gap > 0 ? " with a gap of " + std::to_string(options.gap) : ""));
      // Shrinking each object about its reference point keeps it inside its cell.
      best.scale = 1;
    }
    progress.report(1.0);
    PackResult result = packing_result(best, shapes, container.volume);
    result.iterations = iterations;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  });
}

}  // namespace tessa
