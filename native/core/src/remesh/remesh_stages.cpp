#include "remesh_stages.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <unordered_map>

#include "tessa/ccdm.h"
#include "tessa/cvt.h"
#include "tessa/errors.h"
#include "tessa/mesh_repair.h"
#include "tessa/nearest_neighbors.h"
#include "tessa/restricted_delaunay.h"
#include "tessa/sample_elimination.h"
#include "tessa/sizing.h"
#include "tessa/topology.h"

namespace tessa::remesh_stages {
namespace {

// Free seeds nearer to a feature curve than this fraction of its local spacing are dropped.
constexpr double kCurveClearance = 0.4;
// Within half the spacing of two consecutive feature seeds a and b, a free seed sees them at an
// obtuse angle and its cell covers the curve between them. Where that cell comes in pieces (a
// sharp crease: a piece on either sheet), the edge (a, b) gets a face on neither side, and the
// seed is moved out to a little more than half the spacing.
constexpr double kCrossingClearance = 0.5;
constexpr double kClearedDistance = 0.55;
// Closed components beyond the input's count of at most this many vertices, or this fraction of
// the count, are bubbles of the dual (a sheet split off at a vertex and closed), not parts of the
// surface: the region a sheet splits at (Suzanne's pupils in the 6D lift) holds more vertices as
// the count grows.
constexpr long long kBubbleVertices = 8;
constexpr double kBubbleFraction = 0.005;
// The initial seeds are thinned out of this many times as many random points (Yuksel 2015 finds 3–5
// enough for blue noise; over seeds 1–8 on the camel head, 3 gave Q mean 0.9285 and 4 0.929), and
// out of no more than kLargestPool points (about 15 crowding pairs of 8 bytes each: 240 MB): fewer
// than 4 per seed above 500,000 seeds, and random seeds from 2,000,000.
constexpr Eigen::Index kOversampling = 4;
constexpr Eigen::Index kLargestPool = 2'000'000;

uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

}  // namespace

namespace {

// Per facet, its area in the embedding.
Eigen::VectorXd embedded_facet_areas(const Embedding& embedded) {
  const Eigen::MatrixXd& embedding = embedded.points;
  const Eigen::MatrixXi& F = embedded.F;
  Eigen::VectorXd area(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (embedding.cols() == 3) {
      const Eigen::Vector3d a = embedding.row(F(f, 0)), b = embedding.row(F(f, 1)), c = embedding.row(F(f, 2));
      area[f] = 0.5 * (b - a).cross(c - a).norm();
      continue;
    }
    const Eigen::VectorXd e1 = (embedding.row(F(f, 1)) - embedding.row(F(f, 0))).transpose();
    const Eigen::VectorXd e2 = (embedding.row(F(f, 2)) - embedding.row(F(f, 0))).transpose();
    area[f] = 0.5 * std::sqrt(std::max(0.0, e1.squaredNorm() * e2.squaredNorm() - e1.dot(e2) * e1.dot(e2)));
  }
  return area;
}

// `count` points on the surface, with probability proportional to area × face weight, and the
// facet of each.
Points3 sample_surface(const Mesh& m, const Eigen::VectorXd& facet_area, const Eigen::VectorXd& face_weight, long long count,
                       unsigned seed, std::vector<int>& facets) {
  facets.resize(size_t(count));
  std::vector<double> cumulative(size_t(m.F.rows()));
  double total = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    total += facet_area[f] * face_weight[f];
    cumulative[f] = total;
  }
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Points3 P(count, 3);
  for (long long i = 0; i < count; ++i) {
    const auto f = std::min<Eigen::Index>(
        m.F.rows() - 1, std::upper_bound(cumulative.begin(), cumulative.end(), uniform(random) * total) - cumulative.begin());
    double u = uniform(random), v = uniform(random);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    P.row(i) = (a + u * (b - a) + v * (c - a)).transpose();
    facets[size_t(i)] = int(f);
  }
  return P;
}

// Edge lengths per vertex relative to the uniform one (<= 1): capped by the local feature size so
// that thin parts and narrow gaps keep their topology, shrunk with the curvature radius by
// `adaptivity`, graded, and turned into the CVT density ρ = size^-4 (2D cells scale as ρ^(-1/4)),
// times the caller's weights.
Eigen::VectorXd remeshing_density(const Mesh& mesh, double uniform_edge, double adaptivity) {
  constexpr double kFlatRadius = 4;    // curvature radii beyond this many edges count as flat
  constexpr double kGradation = 0.5;  // size may grow by half an edge per edge
  // Sheets that touch have no feature size at all; refining without bound would only starve the
  // rest of the surface. Edges shrink to this fraction at most.
  constexpr double kSmallestSize = 0.4;
  const Eigen::VectorXd radius = feature_size(mesh.V, mesh.F, uniform_edge, uniform_edge / 16);
  Eigen::VectorXd curvature;
  if (adaptivity > 0) curvature = bend_curvature(mesh.V, mesh.F, uniform_edge);
  Eigen::VectorXd size(mesh.V.rows());
  for (Eigen::Index v = 0; v < size.size(); ++v) {
    double relative = std::min(1.0, radius[v] / uniform_edge);
    if (adaptivity > 0) {
      const double bend_radius = curvature[v] > 0 ? 1.0 / curvature[v] : std::numeric_limits<double>::infinity();
      relative = std::min(relative, std::pow(std::min(1.0, bend_radius / (kFlatRadius * uniform_edge)), adaptivity));
    }
    size[v] = uniform_edge * std::max(kSmallestSize, relative);
  }
  limit_gradation(mesh.V, mesh.F, size, kGradation);
  Eigen::VectorXd density(size.size());
  for (Eigen::Index v = 0; v < size.size(); ++v) {
    const double relative = size[v] / uniform_edge;
    density[v] = 1.0 / (relative * relative * relative * relative);
    if (mesh.weights.size()) density[v] *= mesh.weights[v];
  }
  return density;
}

// ∫ρ^(1/2) dA: with it, n seeds of a 2D CVT of density ρ have edge length h·ρ^(-1/4) where
// h = √(2·∫ρ^(1/2) dA / (√3·n)).
double density_weighted_area(const Mesh& mesh, const Eigen::VectorXd& facet_area, const Eigen::VectorXd& density) {
  double total = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    double root = 0;
    for (int k = 0; k < 3; ++k) root += std::sqrt(density[mesh.F(f, k)]) / 3.0;
    total += facet_area[f] * root;
  }
  return total;
}

// Per seed, the nearest point on the segments between consecutive feature seeds near it (free
// seeds only).
struct NearestSegment {
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();
  double length = 0;                    // of the segment
  double relative_distance = HUGE_VAL;  // from the seed to the foot, over the length
};
std::vector<NearestSegment> nearest_feature_segments(const Points3& seeds, Eigen::Index fixed_count,
                                                     const FeatureSeeds& features) {
  std::vector<NearestSegment> nearest_segment(size_t(seeds.rows()));
  if (fixed_count == 0 || features.edges.empty()) return nearest_segment;
  std::vector<std::vector<int>> incident(static_cast<size_t>(fixed_count));
  for (size_t e = 0; e < features.edges.size(); ++e) {
    incident[features.edges[e].first].push_back(int(e));
    incident[features.edges[e].second].push_back(int(e));
  }
  const Points3 curve_seeds = seeds.topRows(fixed_count);
  const PointIndex<3> index(curve_seeds);
  tbb::parallel_for(fixed_count, seeds.rows(), [&](Eigen::Index i) {
    const Eigen::Vector3d p = seeds.row(i).transpose();
    uint32_t nearest[4];
    double squared[4];
    const int found = index.nearest(p.data(), 4, nearest, squared);
    NearestSegment& best = nearest_segment[size_t(i)];
    for (int q = 0; q < found; ++q)
      for (int e : incident[nearest[q]]) {
        const Eigen::Vector3d a = seeds.row(features.edges[e].first).transpose(), b = seeds.row(features.edges[e].second).transpose();
        const double length = (b - a).norm();
        const double t = std::clamp((p - a).dot(b - a) / std::max(length * length, 1e-300), 0.0, 1.0);
        const Eigen::Vector3d foot = a + t * (b - a);
        const double relative = (foot - p).norm() / std::max(length, 1e-300);
        if (relative < best.relative_distance) best = {foot, length, relative};
      }
  });
  return nearest_segment;
}

// The point of the embedding over a point of facet f with barycentric coordinates b.
template <int D>
Eigen::Matrix<double, 1, D> lift(const Embedding& embedding, int f, const Eigen::Vector3d& b) {
  Eigen::Matrix<double, 1, D> x = Eigen::Matrix<double, 1, D>::Zero();
  for (int k = 0; k < 3; ++k) x += b[k] * embedding.points.row(embedding.F(f, k));
  return x;
}

// The point of the embedding over a projection onto the surface, placed exactly at the projected
// position (the interpolation of the facet's corners may round it).
template <int D>
Eigen::Matrix<double, 1, D> lift(const Embedding& embedding, const ClosestPoint::Hit& hit) {
  Eigen::Matrix<double, 1, D> x = lift<D>(embedding, hit.facet, hit.barycentric);
  x.template head<3>() = hit.point.transpose();
  return x;
}

// Moves the free seeds whose cells cross a crease (see kCrossingClearance) out to kClearedDistance
// of the crease's spacing, in `seeds` and `rvd`; `rdt` is their dual. Returns whether any moved.
template <int D>
bool move_seeds_off_creases(const RestrictedDelaunay& rdt, const Surface& surface, const Embedding& embedding,
                            const FeatureSeeds& features, Seeds& seeds, RestrictedVoronoiDiagram<D>& rvd) {
  const Eigen::Index count = seeds.points.rows();
  std::vector<int> pieces(size_t(count), 0);
  for (int s : rdt.seed)
    if (s < count) ++pieces[size_t(s)];
  const std::vector<NearestSegment> nearest_segment = nearest_feature_segments(seeds.points, seeds.fixed_count, features);
  typename RestrictedVoronoiDiagram<D>::Points lifted = rvd.seeds();
  bool moved = false;
  for (Eigen::Index i = seeds.fixed_count; i < count; ++i) {
    const NearestSegment& segment = nearest_segment[size_t(i)];
    if (pieces[size_t(i)] < 2 || !(segment.relative_distance < kCrossingClearance)) continue;
    const Eigen::Vector3d away = (seeds.points.row(i).transpose() - segment.foot).normalized();
    const ClosestPoint::Hit hit =
        surface.projection(segment.foot + kClearedDistance * segment.length * away, seeds.facet[size_t(i)]);
    seeds.facet[size_t(i)] = hit.facet;
    seeds.points.row(i) = hit.point.transpose();
    lifted.row(i) = lift<D>(embedding, hit);
    moved = true;
  }
  if (moved) rvd.set_seeds(lifted);
  return moved;
}

// The lifts of the point p of the surface through each facet around the facet it lies on (that
// touches p), the one through `facet` first, without repeats: one per side of a split crease.
template <int D>
std::vector<Eigen::Matrix<double, 1, D>> lifts_around(const Surface& surface, const Embedding& embedding,
                                                      const std::vector<std::vector<int>>& vertex_facets,
                                                      const Eigen::Vector3d& p, const ClosestPoint::Hit& hit) {
  constexpr double kOnFacet = 1e-9;  // unit frame
  std::vector<Eigen::Matrix<double, 1, D>> lifts{lift<D>(embedding, hit.facet, hit.barycentric)};
  const Eigen::MatrixXi& F = surface.mesh.F;
  for (int k = 0; k < 3; ++k)
    for (int g : vertex_facets[size_t(F(hit.facet, k))]) {
      Eigen::Vector3d b;
      const Eigen::Vector3d q = closest_point_on_triangle(p, surface.mesh.V.row(F(g, 0)), surface.mesh.V.row(F(g, 1)),
                                                          surface.mesh.V.row(F(g, 2)), b);
      if ((q - p).norm() > kOnFacet) continue;
      const Eigen::Matrix<double, 1, D> x = lift<D>(embedding, g, b);
      if (std::none_of(lifts.begin(), lifts.end(), [&](const auto& y) { return (x - y).norm() <= kOnFacet; }))
        lifts.push_back(x);
    }
  return lifts;
}

// The seeds in the embedding, followed by the further lifts of the fixed seeds (whose origins go to
// seeds.lifted_from).
template <int D>
typename RestrictedVoronoiDiagram<D>::Points lift_seeds(const Surface& surface, const Embedding& embedding, Seeds& seeds) {
  using Points = typename RestrictedVoronoiDiagram<D>::Points;
  Points P(seeds.points.rows(), D);
  seeds.lifted_from.clear();
  if constexpr (D == 3) {
    P = seeds.points;
    return P;
  }
  const std::vector<std::vector<int>> vertex_facets = vertex_faces(surface.mesh.F, surface.mesh.V.rows());
  std::vector<std::vector<Eigen::Matrix<double, 1, D>>> further(size_t(seeds.fixed_count));
  tbb::parallel_for(Eigen::Index(0), P.rows(), [&](Eigen::Index i) {
    const Eigen::Vector3d p = seeds.points.row(i).transpose();
    const ClosestPoint::Hit hit = surface.projection(p, seeds.facet[size_t(i)]);
    if (i >= seeds.fixed_count) {
      P.row(i) = lift<D>(embedding, hit.facet, hit.barycentric);
    } else {
      auto lifts = lifts_around<D>(surface, embedding, vertex_facets, p, hit);
      P.row(i) = lifts.front();
      further[size_t(i)].assign(lifts.begin() + 1, lifts.end());
    }
    P.row(i).template head<3>() = p.transpose();
  });
  for (size_t i = 0; i < further.size(); ++i)
    for (const auto& x : further[i]) {
      P.conservativeResize(P.rows() + 1, D);
      P.row(P.rows() - 1) = x;
      P.row(P.rows() - 1).template head<3>() = seeds.points.row(Eigen::Index(i));
      seeds.lifted_from.push_back(int(i));
    }
  return P;
}

// The topology a remeshed surface can have: sheets that touch at single vertices come apart, as
// the restricted Delaunay triangulation separates them. Non-manifold edges stay, for the caller to
// refuse.
Topology separated_topology(const Mesh& mesh) {
  const Topology joined = mesh_topology(mesh.F, mesh.V.rows());
  if (joined.nonmanifold_vertices == 0 || joined.nonmanifold_edges > 0) return joined;
  Eigen::MatrixXd V = mesh.V;
  Eigen::MatrixXi F = mesh.F;
  split_nonmanifold_vertices(V, F);
  return mesh_topology(F, V.rows());
}

}  // namespace

Surface::Surface(const Mesh& input_mesh, const RemeshOptions& options)
    : input(input_mesh), cleaned([&] {
        validate_mesh(input_mesh);
        if (options.lloyd < 0 || options.lbfgs < 0) throw InputError("iteration counts must be >= 0");
        if (!(options.adaptivity >= 0 && options.adaptivity <= 1)) throw InputError("adaptivity must be between 0 and 1");
        if (!(options.edge_length >= 0) || !std::isfinite(options.edge_length)) throw InputError("edge_length must be >= 0");
        if (options.vertices < 0) throw InputError("the vertex count must be >= 0");
        if (options.vertices == 0 && options.edge_length == 0) throw InputError("give a target vertex count or edge length");
        CleanedMesh c = clean_mesh(input_mesh);
        if (c.mesh.F.rows() == 0) throw InputError("every face of the mesh is degenerate (zero area)");
        return c;
      }()),
      center(0.5 * (cleaned.mesh.V.colwise().minCoeff() + cleaned.mesh.V.colwise().maxCoeff())),
      scale(bounding_box_diagonal(cleaned.mesh.V)),
      mesh{(cleaned.mesh.V.rowwise() - center) / scale, cleaned.mesh.F, cleaned.mesh.weights},
      topology(separated_topology(mesh)),
      projection(mesh.V, mesh.F) {
  if (topology.nonmanifold_edges > 0)
    throw InputError("the mesh has " + std::to_string(topology.nonmanifold_edges) +
                     " non-manifold edges (shared by more than two faces); split or remove them first");
  if (mesh.weights.size() && !(mesh.weights.maxCoeff() > 0)) throw InputError("the density weights are all zero");
  if (mesh.weights.size()) mesh.weights = mesh.weights.cwiseMax(1e-6 * mesh.weights.maxCoeff());
}

Mesh Surface::to_input_frame(Mesh m) const {
  m.V = (m.V * scale).rowwise() + center;
  return m;
}

bool Extracted::is_locked(int a, int b) const { return locked.count(edge_key(a, b)) > 0; }

Embedding positions(const Surface& surface) {
  Embedding embedding{surface.mesh.V, surface.mesh.F, std::vector<int>(size_t(surface.mesh.V.rows()))};
  std::iota(embedding.vertex.begin(), embedding.vertex.end(), 0);
  return embedding;
}

Eigen::VectorXd embedded_density(const Embedding& embedding, const Eigen::VectorXd& density) {
  Eigen::VectorXd out(embedding.points.rows());
  for (Eigen::Index i = 0; i < out.size(); ++i) out[i] = density[embedding.vertex[size_t(i)]];
  return out;
}

FeatureCurves surface_features(const Surface& surface, const RemeshOptions& options, double resolution) {
  Eigen::MatrixX2i sharp(0, 2);
  for (Eigen::Index e = 0; e < options.sharp_edges.rows(); ++e) {
    const int a = options.sharp_edges(e, 0), b = options.sharp_edges(e, 1);
    if (a < 0 || b < 0 || a >= surface.input.V.rows() || b >= surface.input.V.rows())
      throw InputError("sharp edge " + std::to_string(e) + " references a vertex out of range");
    const int ca = surface.cleaned.vertex_of_input[a], cb = surface.cleaned.vertex_of_input[b];
    if (ca < 0 || cb < 0 || ca == cb) continue;
    sharp.conservativeResize(sharp.rows() + 1, 2);
    sharp.row(sharp.rows() - 1) << ca, cb;
  }
  FeatureOptions feature_options;
  feature_options.feature_angle_deg = options.feature_angle;
  feature_options.boundaries = options.preserve_boundary;
  feature_options.resolution = resolution;
  return detect_features(surface.mesh.V, surface.mesh.F, sharp, feature_options);
}

Sizing plan_sizing(const Surface& surface, const Embedding& embedding, const RemeshOptions& options,
                   bool whole_creases) {
  const Mesh& mesh = surface.mesh;
  Sizing sizing;
  sizing.facet_area = embedded_facet_areas(embedding);
  // The count fixes the uniform edge length; the density then redistributes the same count.
  long long target = options.vertices;
  // Summed in order, so that results do not depend on how the reduction is vectorised.
  const double area = std::accumulate(sizing.facet_area.begin(), sizing.facet_area.end(), 0.0);
  const double uniform_edge = target > 0 ? std::sqrt(2.0 * area / (std::sqrt(3.0) * double(target)))
                                         : options.edge_length / surface.scale;
  if (!(uniform_edge > 1e-5)) throw InputError("the target is too fine for this mesh (more than 10^10 vertices)");
  sizing.density = remeshing_density(mesh, uniform_edge, options.adaptivity);
  const double weighted_area = density_weighted_area(mesh, sizing.facet_area, sizing.density);
  if (target == 0) {
    const double estimate = 2.0 * weighted_area / (std::sqrt(3.0) * uniform_edge * uniform_edge);
    if (!(estimate < 1e9)) throw InputError("the edge length is too small for this mesh (over 10^9 vertices)");
    target = std::llround(estimate);
  }
  if (target < 4) throw InputError("the target vertex count must be at least 4, got " + std::to_string(target));
  if (target > 200'000'000)
    throw InputError("the target vertex count " + std::to_string(target) + " needs more memory than is reasonable (limit 2·10^8)");
  sizing.target = target;
  sizing.edge_length = std::sqrt(2.0 * weighted_area / (std::sqrt(3.0) * double(target)));

  // Boundaries and creases get their seeds first; they stay fixed while the others move.
  const FeatureCurves curves = surface_features(surface, options, sizing.edge_length);
  // Those seeds are spaced along the surface, the others by the embedding's area. A lift stretches
  // the surface, and spaced by the embedded edge length the curves' seeds came out sparser than the
  // seeds beside them (the bunny's rims at 2,000 vertices: edges 1.25 times the median, cutting
  // across its ragged holes). Scaled by the square root of the area ratio, to the surface's own mean
  // edge length, they are about as dense.
  const double along = embedding.points.cols() == 3 ? 1.0 : std::sqrt(surface_area(mesh) / area);
  sizing.features = feature_seeds(mesh.V, curves, sizing.density, along * sizing.edge_length, whole_creases);
  const Eigen::Index fixed_count = sizing.features.points.rows();
  if (fixed_count >= target)
    throw InputError("the boundaries and creases alone need " + std::to_string(fixed_count) +
                     " vertices at this resolution; ask for more vertices than " + std::to_string(target));
  return sizing;
}

Seeds initial_seeds(const Surface& surface, const Sizing& sizing, unsigned seed, bool spread) {
  const Mesh& mesh = surface.mesh;
  Eigen::VectorXd face_weight(mesh.F.rows());  // seeds of a 2D CVT gather as ρ^(1/2)
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    face_weight[f] = (std::sqrt(sizing.density[mesh.F(f, 0)]) + std::sqrt(sizing.density[mesh.F(f, 1)]) +
                      std::sqrt(sizing.density[mesh.F(f, 2)])) / 3;
  Seeds seeds;
  const Eigen::Index fixed_count = sizing.features.points.rows();
  seeds.fixed_count = fixed_count;
  const Eigen::Index target = Eigen::Index(sizing.target), free_count = target - fixed_count;
  seeds.points.resize(target, 3);
  seeds.points.topRows(fixed_count) = sizing.features.points;
  seeds.facet.assign(size_t(target), -1);
  // A seed on a feature lies on its own facet, not on a sheet that passes close by.
  tbb::parallel_for(Eigen::Index(0), fixed_count, [&](Eigen::Index i) {
    seeds.facet[size_t(i)] = surface.projection(seeds.points.row(i).transpose(), -1).facet;
  });
  const Eigen::Index pool = spread ? std::max(free_count, std::min(kOversampling * free_count, kLargestPool)) : free_count;
  std::vector<int> sampled_facets;
  const Points3 sampled = sample_surface(mesh, sizing.facet_area, face_weight, pool, seed, sampled_facets);
  if (pool == free_count) {
    seeds.points.bottomRows(free_count) = sampled;
    std::copy(sampled_facets.begin(), sampled_facets.end(), seeds.facet.begin() + fixed_count);
  } else {
    // Random seeds cluster and leave gaps, which the CVT's iterations spread out only slowly (where
    // the cells are small above all: the camel head's Q mean was 0.923 at 5 Lloyd and 30 L-BFGS
    // iterations, 0.930 with 35 more Lloyd iterations first); a blue-noise start is 0.929 at once.
    Points3 candidates(fixed_count + pool, 3);
    candidates.topRows(fixed_count) = sizing.features.points;
    candidates.bottomRows(pool) = sampled;
    Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(candidates.rows(), 3);  // a feature seed crowds both sides
    Eigen::VectorXd spacing(candidates.rows());
    tbb::parallel_for(Eigen::Index(0), candidates.rows(), [&](Eigen::Index i) {
      const int f = i < fixed_count ? seeds.facet[size_t(i)] : sampled_facets[size_t(i - fixed_count)];
      const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
      if (i >= fixed_count) normals.row(i) = (b - a).cross(c - a).normalized().transpose();
      const double density =
          (sizing.density[mesh.F(f, 0)] + sizing.density[mesh.F(f, 1)] + sizing.density[mesh.F(f, 2)]) / 3;
      spacing[i] = sizing.edge_length / std::sqrt(std::sqrt(density));
    });
    const std::vector<int> kept = eliminate_samples(candidates, normals, spacing, fixed_count, target);
    for (Eigen::Index k = fixed_count; k < target; ++k) {
      const int i = kept[size_t(k)];
      seeds.points.row(k) = candidates.row(i);
      seeds.facet[size_t(k)] = sampled_facets[size_t(i - fixed_count)];
    }
  }
  seeds.fixed.assign(size_t(target), 0);
  std::fill(seeds.fixed.begin(), seeds.fixed.begin() + fixed_count, 1);
  return seeds;
}

template <int D>
void optimise_seeds(RestrictedVoronoiDiagram<D>& rvd, const Surface& surface, const Embedding& embedding,
                    const Sizing& sizing, const RemeshOptions& options, Seeds& seeds, RemeshResult& result,
                    Progress& progress, const SeedEnergy<D>& energy) {
  using Points = typename RestrictedVoronoiDiagram<D>::Points;
  const Eigen::Index fixed_count = seeds.fixed_count, count = seeds.points.rows();
  auto project = [&](Points& P) {
    tbb::parallel_for(fixed_count, count, [&](Eigen::Index i) {
      const ClosestPoint::Hit hit = surface.projection(P.row(i).template head<3>().transpose(), seeds.facet[size_t(i)]);
      seeds.facet[size_t(i)] = hit.facet;
      P.row(i) = lift<D>(embedding, hit);
    });
  };
  CvtOptions cvt;
  cvt.lloyd_iterations = options.lloyd;
  cvt.lbfgs_iterations = options.lbfgs;
  CvtResult<D> optimised;
  {
    auto phase = progress.phase(0.0, 0.9);  // the optimisation is most of the work
    Points lifted = lift_seeds<D>(surface, embedding, seeds);
    std::vector<char> fixed = seeds.fixed;
    fixed.resize(size_t(lifted.rows()), 1);
    optimised = minimise_seed_energy<D>(rvd, std::move(lifted), fixed, cvt, energy ? energy : SeedEnergy<D>(cvt_energy<D>),
                                        project, progress);
  }
  result.lloyd_iterations = optimised.lloyd_iterations;
  result.lbfgs_iterations = optimised.lbfgs_iterations;
  result.rvd_evaluations = optimised.evaluations;
  Points lifted = std::move(optimised.seeds);
  if (options.project) project(lifted);
  seeds.points = lifted.topRows(count).template leftCols<3>();
  // Free seeds that the projection put onto a feature curve (a convex crease attracts the
  // projections of the points inside its wedge) only duplicate the curve's own seeds: they would
  // make flat triangles along it.
  const std::vector<NearestSegment> nearest_segment = nearest_feature_segments(seeds.points, fixed_count, sizing.features);
  Eigen::Index kept = 0;
  for (Eigen::Index i = 0; i < count; ++i) {
    if (nearest_segment[size_t(i)].relative_distance < kCurveClearance) continue;
    lifted.row(kept) = lifted.row(i);
    seeds.facet[size_t(kept)] = seeds.facet[size_t(i)];
    seeds.fixed[size_t(kept)] = seeds.fixed[size_t(i)];
    ++kept;
  }
  // The further lifts follow; the seeds they stand for are fixed, so kept where they were.
  const Eigen::Index further = lifted.rows() - count;
  lifted.middleRows(kept, further) = lifted.bottomRows(further).eval();
  lifted.conservativeResize(kept + further, D);
  seeds.points = lifted.topRows(kept).template leftCols<3>();
  seeds.facet.resize(size_t(kept));
  seeds.fixed.resize(size_t(kept));
  rvd.set_seeds(lifted);
}

std::vector<char> fixed_vertices(const Extracted& extracted, const Seeds& seeds) {
  std::vector<char> fixed(size_t(extracted.mesh.V.rows()), 0);
  for (Eigen::Index s = 0; s < seeds.fixed_count; ++s)
    if (extracted.vertex_of_seed[s] >= 0) fixed[extracted.vertex_of_seed[s]] = 1;
  for (size_t v = 0; v < extracted.free_boundary.size(); ++v)
    if (extracted.free_boundary[v]) fixed[v] = 1;
  return fixed;
}

std::function<Eigen::Vector3d(int, const Eigen::Vector3d&)> vertex_projection(const Surface& surface, Extracted& extracted) {
  return [&surface, &hints = extracted.vertex_facet](int v, const Eigen::Vector3d& p) {
    const int hint = size_t(v) < hints.size() ? hints[size_t(v)] : -1;
    const ClosestPoint::Hit hit = surface.projection(p, hint);
    if (size_t(v) < hints.size()) hints[size_t(v)] = hit.facet;
    return hit.point;
  };
}

namespace {

// A feature seed whose cell has no triangle in the dual (a corner of a ragged rim whose lift sits
// apart from the normals around it) leaves its neighbours along the curve joined by a chord. The
// seed goes back on that edge, splitting the faces on it (one such edge per face), where it lies
// beside the chord: over its middle half, and nearer to it than half its length. (Elsewhere the
// chord is no gap of one seed: Suzanne's tangled creases keep seeds far apart along a curve.)
void reinsert_lost_feature_seeds(const Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                                const std::vector<std::pair<int, int>>& feature_edges) {
  const Eigen::Index vertices = V.rows();
  auto beside = [&](int v, int a, int b) {
    const Eigen::Vector3d ab = (V.row(b) - V.row(a)).transpose(), av = (V.row(v) - V.row(a)).transpose();
    const double t = av.dot(ab) / ab.squaredNorm();
    return t > 0.25 && t < 0.75 && (av - t * ab).norm() < 0.5 * ab.norm();
  };
  std::vector<char> used(size_t(vertices), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[size_t(F(f, k))] = 1;
  std::unordered_map<int, std::vector<int>> curve_neighbours;
  for (const auto& [a, b] : feature_edges)
    if (!used[size_t(a)] || !used[size_t(b)]) curve_neighbours[a].push_back(b), curve_neighbours[b].push_back(a);
  std::unordered_map<uint64_t, int> split_at;  // edge to split, the seed that goes on it
  for (const auto& [v, neighbours] : curve_neighbours)
    if (!used[size_t(v)] && neighbours.size() == 2 && used[size_t(neighbours[0])] && used[size_t(neighbours[1])] &&
        beside(v, neighbours[0], neighbours[1]))
      split_at.emplace(edge_key(neighbours[0], neighbours[1]), v);
  if (split_at.empty()) return;
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    int k = 0;
    while (k < 3 && !split_at.count(edge_key(F(f, k), F(f, (k + 1) % 3)))) ++k;
    if (k == 3) {
      faces.emplace_back(F.row(f));
      continue;
    }
    const int a = F(f, k), b = F(f, (k + 1) % 3), c = F(f, (k + 2) % 3), v = split_at.at(edge_key(a, b));
    faces.emplace_back(a, v, c);
    faces.emplace_back(v, b, c);
  }
  F.resize(Eigen::Index(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) F.row(Eigen::Index(f)) = faces[f];
}

}  // namespace

template <int D>
Extracted extract_mesh(RestrictedVoronoiDiagram<D>& rvd, const Surface& surface, const Embedding& embedding,
                       const Sizing& sizing, Seeds& seeds, const RemeshOptions& options, Progress& progress) {
  const Eigen::Index count = seeds.points.rows();
  auto dual = [&] {
    RestrictedDelaunayOptions rdt_options;
    rdt_options.whole = seeds.fixed;
    rdt_options.whole.resize(size_t(rvd.seeds().rows()), 1);
    rdt_options.facet_triangles = surface.mesh.F;  // the embedding may split vertices
    // Feature seeds stay where the curves put them, where a nearby sheet can take most of their cell.
    rdt_options.seed_facets.assign(seeds.facet.begin(), seeds.facet.begin() + seeds.fixed_count);
    return restricted_delaunay_triangulation<D>(rvd, rdt_options, progress);
  };
  RestrictedDelaunay rdt = dual();
  if (move_seeds_off_creases<D>(rdt, surface, embedding, sizing.features, seeds, rvd)) rdt = dual();
  Extracted extracted;
  Mesh& out = extracted.mesh;
  extracted.vertex_of_seed.assign(size_t(count), -1);
  std::vector<int>& vertex_of_seed = extracted.vertex_of_seed;
  std::vector<int>& vertex_facet = extracted.vertex_facet;
  std::vector<Eigen::RowVector3d> points;
  std::vector<int> vertex_of_rdt(rdt.seed.size(), -1);
  for (size_t v = 0; v < rdt.seed.size(); ++v) {
    const int s = rdt.seed[v];
    if (s >= count) continue;
    // A seed's extra pieces (multinerve) get vertices at their own centroids.
    const bool first = rdt.vertex_of_seed[size_t(s)] == int(v);
    vertex_of_rdt[v] = int(points.size());
    points.push_back(first ? Eigen::RowVector3d(seeds.points.row(s))
                           : Eigen::RowVector3d(
                                 surface.projection(rdt.centroid.row(Eigen::Index(v)).transpose(), -1).point.transpose()));
    vertex_facet.push_back(first ? seeds.facet[size_t(s)] : -1);
    if (first) vertex_of_seed[s] = vertex_of_rdt[v];
  }
  // The further lifts of a seed join its vertex: the two sides of a crease meet there.
  for (size_t v = 0; v < rdt.seed.size(); ++v) {
    if (rdt.seed[v] < count) continue;
    const int s = seeds.lifted_from[size_t(rdt.seed[v] - count)];
    if (vertex_of_seed[s] < 0) {
      vertex_of_seed[s] = int(points.size());
      points.emplace_back(seeds.points.row(s));
      vertex_facet.push_back(seeds.facet[size_t(s)]);
    }
    vertex_of_rdt[v] = vertex_of_seed[s];
  }
  out.V.resize(Eigen::Index(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) out.V.row(Eigen::Index(v)) = points[v];
  Eigen::MatrixXi F(rdt.F.rows(), 3);
  Eigen::Index faces = 0;
  for (Eigen::Index f = 0; f < rdt.F.rows(); ++f) {
    const int a = vertex_of_rdt[rdt.F(f, 0)], b = vertex_of_rdt[rdt.F(f, 1)], c = vertex_of_rdt[rdt.F(f, 2)];
    if (a != b && b != c && c != a) F.row(faces++) << a, b, c;
  }
  F.conservativeResize(faces, 3);
  std::unordered_set<uint64_t> boundary;
  std::vector<char> on_boundary(size_t(out.V.rows()), 0);
  const FeatureSeeds& features = sizing.features;
  for (size_t e = 0; e < features.edges.size(); ++e) {
    const int a = vertex_of_seed[features.edges[e].first], b = vertex_of_seed[features.edges[e].second];
    if (a < 0 || b < 0 || a == b) continue;
    extracted.feature_edges.emplace_back(a, b);
    extracted.locked.insert(edge_key(a, b));
    if (features.boundary_edge[e]) boundary.insert(edge_key(a, b)), on_boundary[a] = on_boundary[b] = 1;
  }
  out.F = remove_nonmanifold_faces(F);
  // The pieces of a seed's cell are copies of its vertex.
  std::vector<int> origin(size_t(out.V.rows()), -1);
  for (size_t v = 0; v < rdt.seed.size(); ++v)
    if (rdt.seed[v] < count) origin[size_t(vertex_of_rdt[v])] = vertex_of_seed[size_t(rdt.seed[v])];
  // Sheets that the dual joins at single vertices come apart before the holes are closed.
  const std::vector<int> copied_from = split_nonmanifold_vertices(out.V, out.F);
  for (size_t v = vertex_facet.size(); v < copied_from.size(); ++v) {
    vertex_facet.push_back(vertex_facet[size_t(copied_from[v])]);
    on_boundary.push_back(on_boundary[size_t(copied_from[v])]);
    origin.push_back(origin[size_t(copied_from[v])]);
  }
  // Free boundaries have no seeds of their own, and the dual leaves gaps along them: the longest
  // loops, as many as the input has, stand for its boundary, and the others are gaps. The vertices
  // of those loops stay where the dual put them, as smoothing would pull them inward.
  if (!options.preserve_boundary && surface.topology.boundary_loops > 0) {
    const std::vector<std::vector<int>> loops = boundary_loops(out.F);
    std::vector<double> length(loops.size(), 0);
    for (size_t l = 0; l < loops.size(); ++l)
      for (size_t k = 0; k < loops[l].size(); ++k)
        length[l] += (out.V.row(loops[l][k]) - out.V.row(loops[l][(k + 1) % loops[l].size()])).norm();
    std::vector<size_t> order(loops.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return length[x] != length[y] ? length[x] > length[y] : x < y; });
    order.resize(std::min(order.size(), size_t(surface.topology.boundary_loops)));
    extracted.free_boundary.assign(size_t(out.V.rows()), 0);
    for (size_t l : order)
      for (size_t k = 0; k < loops[l].size(); ++k) {
        boundary.insert(edge_key(loops[l][k], loops[l][(k + 1) % loops[l].size()]));
        on_boundary[size_t(loops[l][k])] = 1;
        extracted.free_boundary[size_t(loops[l][k])] = 1;
      }
  }
  out.F = fill_boundary_gaps(
      out.V, out.F, [&](int a, int b) { return boundary.count(edge_key(a, b)) > 0; },
      [&](int v) { return on_boundary[v] != 0; }, origin);
  const long long bubble = std::max(kBubbleVertices, std::llround(kBubbleFraction * double(out.V.rows())));
  out.F = drop_extra_closed_components(remove_nonmanifold_faces(out.F), surface.topology.components, bubble);
  reinsert_lost_feature_seeds(out.V, out.F, extracted.feature_edges);
  recover_edges(out.V, out.F, extracted.feature_edges);
  require_faces(out.F, count);
  return extracted;
}

template <int D>
Extracted optimised_dual(const Surface& surface, const Embedding& embedding, const RemeshOptions& options,
                         bool whole_creases, const std::function<SeedEnergy<D>(const Sizing&)>& energy_of,
                         Sizing& sizing, Seeds& seeds, RemeshResult& result, PhaseTimer& timer, Progress& progress) {
  sizing = plan_sizing(surface, embedding, options, whole_creases);
  result.feature_vertices = sizing.features.points.rows();
  timer.end("setup");
  seeds = initial_seeds(surface, sizing, options.seed, D == 3);
  RestrictedVoronoiDiagram<D> rvd(typename RestrictedVoronoiDiagram<D>::Points(embedding.points), embedding.F,
                                  embedded_density(embedding, sizing.density));
  timer.end("sampling");
  optimise_seeds<D>(rvd, surface, embedding, sizing, options, seeds, result, progress,
                    energy_of ? energy_of(sizing) : SeedEnergy<D>());
  timer.end("cvt");
  Extracted extracted = extract_mesh<D>(rvd, surface, embedding, sizing, seeds, options, progress);
  timer.end("extraction");
  return extracted;
}

bool same_topology(const Topology& input, const Mesh& remeshed) {
  const Topology out = mesh_topology(remeshed.F, remeshed.V.rows());
  return out.components == input.components && out.boundary_loops == input.boundary_loops &&
         out.genus == input.genus && out.nonmanifold_edges == 0;
}

TooFewVertices::TooFewVertices(long long count)
    : InputError(std::to_string(count) + " vertices are too few to mesh this surface; ask for more"), seeds(count) {}

void require_faces(const Eigen::MatrixXi& F, Eigen::Index seeds) {
  if (F.rows() == 0) throw TooFewVertices(seeds);
}

template void optimise_seeds<3>(RestrictedVoronoiDiagram<3>&, const Surface&, const Embedding&, const Sizing&,
                                const RemeshOptions&, Seeds&, RemeshResult&, Progress&, const SeedEnergy<3>&);
template void optimise_seeds<6>(RestrictedVoronoiDiagram<6>&, const Surface&, const Embedding&, const Sizing&,
                                const RemeshOptions&, Seeds&, RemeshResult&, Progress&, const SeedEnergy<6>&);
template Extracted extract_mesh<3>(RestrictedVoronoiDiagram<3>&, const Surface&, const Embedding&, const Sizing&,
                                   Seeds&, const RemeshOptions&, Progress&);
template Extracted extract_mesh<6>(RestrictedVoronoiDiagram<6>&, const Surface&, const Embedding&, const Sizing&,
                                   Seeds&, const RemeshOptions&, Progress&);

template Extracted optimised_dual<3>(const Surface&, const Embedding&, const RemeshOptions&, bool,
                                     const std::function<SeedEnergy<3>(const Sizing&)>&, Sizing&, Seeds&, RemeshResult&,
                                     PhaseTimer&, Progress&);
template Extracted optimised_dual<6>(const Surface&, const Embedding&, const RemeshOptions&, bool,
                                     const std::function<SeedEnergy<6>(const Sizing&)>&, Sizing&, Seeds&, RemeshResult&,
                                     PhaseTimer&, Progress&);

}  // namespace tessa::remesh_stages
