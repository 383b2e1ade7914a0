#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "remesh_stages.h"
#include "tessa/cross_field.h"
#include "tessa/curvature.h"
#include "tessa/errors.h"
#include "tessa/fitting_flips.h"
#include "tessa/lp_cvt.h"
#include "tessa/mesh_cleaning.h"
#include "tessa/parallel.h"
#include "tessa/remesh.h"
#include "tessa/small_angle_repair.h"
#include "tessa/surface_fitting.h"

namespace tessa {
namespace {

// Triangles with a smaller angle count as flat.
constexpr double kFlatAngle = 5.0;
// Pieces of fewer faces are cut off by the dual, not parts of the surface: a triangle or two beside
// two close sheets, or a strip of cells between a boundary and a crease closer than the spacing
// (Suzanne's eye sockets). A part of the input this small needs more vertices anyway, which the
// topology check then asks for.
constexpr int kSmallestPiece = 16;
// The relaxation of square cells' quads: rounds of a pairing within 90° ± this many degrees (with no
// regard for the field, which the final pairing weighs), each followed by smoothing iterations of
// the vertices where the surface bends by less than kRelaxationBend degrees.
constexpr double kRelaxationPairing = 45, kRelaxationBend = 25;
constexpr int kRelaxationRounds = 4, kRelaxationIterations = 5;

// At each point of P (on the surface), the direction of the cross field (n×3, its length the
// confidence) at the input vertex nearest to its closest point.
Eigen::MatrixXd cross_field(const remesh_stages::Surface& surface, const Eigen::MatrixXd& vertex_directions,
                            const Eigen::MatrixXd& P) {
  Eigen::MatrixXd directions(P.rows(), 3);
  tbb::parallel_for(Eigen::Index(0), P.rows(), [&](Eigen::Index i) {
    const ClosestPoint::Hit hit = surface.projection(P.row(i).transpose(), -1);
    Eigen::Index corner;
    hit.barycentric.maxCoeff(&corner);
    directions.row(i) = vertex_directions.row(surface.mesh.F(hit.facet, corner));
  });
  return directions;
}

// Per facet, Lp-CVT's metric: rows the cross field's two directions in the facet's plane (its corners'
// averaged up to quarter turns) and the facet's normal. Each direction t is stretched by
// √(1 + s²κ(t)²), κ(t) the normal curvature along it, as the normal embedding of strength s stretches
// lengths along t; the whole by ρ^((p+2)/(4p)), under which cells of F_p shrink as ρ^(−1/4), as a
// CVT's under the density ρ.
FacetMetrics lp_metrics(const Mesh& mesh, const CurvatureField& field, const Eigen::MatrixXd& cross,
                        const Eigen::VectorXd& density, double strength, int p) {
  FacetMetrics metrics(size_t(mesh.F.rows()), Eigen::Matrix3d::Identity());
  tbb::parallel_for(Eigen::Index(0), mesh.F.rows(), [&](Eigen::Index f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);
    if (!(area_normal.norm() > 0) || !((b - a).norm() > 0)) return;
    const Eigen::Vector3d n = area_normal.normalized(), b1 = (b - a).normalized(), b2 = n.cross(b1);
    std::complex<double> sum = 0;
    double first = 0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = cross.row(mesh.F(f, k)).transpose();
      const double angle = std::atan2(d.dot(b2), d.dot(b1));
      if (k == 0) first = angle;
      sum += std::polar(1.0, 4 * angle);
    }
    const double theta = std::abs(sum) > 1e-9 ? std::arg(sum) / 4 : first;
    const Eigen::Vector3d t1 = std::cos(theta) * b1 + std::sin(theta) * b2, t2 = n.cross(t1);
    auto stretch = [&](const Eigen::Vector3d& t) {
      double kappa = 0;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.F(f, k);
        const double c1 = t.dot(field.direction1.row(v).transpose()), c2 = t.dot(field.direction2.row(v).transpose());
        kappa += (field.k1[v] * c1 * c1 + field.k2[v] * c2 * c2) / 3;
      }
      return std::sqrt(1 + strength * strength * kappa * kappa);
    };
    const double rho = (density[mesh.F(f, 0)] + density[mesh.F(f, 1)] + density[mesh.F(f, 2)]) / 3;
    const double scale = std::pow(rho, double(p + 2) / (4.0 * p));
    Eigen::Matrix3d& M = metrics[size_t(f)];
    M.row(0) = scale * stretch(t1) * t1.transpose();
    M.row(1) = scale * stretch(t2) * t2.transpose();
    M.row(2) = scale * n.transpose();
  });
  return metrics;
}

// The surface lifted to (x, s·n(x)), with one point per side where a crease splits a vertex's
// faces: each side takes the mean normal of its own faces, so that the lift does not sweep through
// the normals in between, which would make the faces beside a crease look vast and draw seeds to it.
// Faces of the connected pieces (through shared vertices) with fewer than `min_faces` faces: where
// the lift sets two close sheets of a thin part apart, the dual can leave a triangle or two on its
// own beside the surface they belong to, which the input has no piece for.
Eigen::MatrixXi without_small_pieces(const Eigen::MatrixXi& F, Eigen::Index vertices, int min_faces) {
  std::vector<int> parent(static_cast<size_t>(vertices));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    return x;
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 1; k < 3; ++k) {
      const int a = find(F(f, 0)), b = find(F(f, k));
      if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> faces(size_t(vertices), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) ++faces[size_t(find(F(f, 0)))];
  Eigen::MatrixXi kept(F.rows(), 3);
  Eigen::Index count = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (faces[size_t(find(F(f, 0)))] >= min_faces) kept.row(count++) = F.row(f);
  kept.conservativeResize(count, 3);
  return kept;
}

remesh_stages::Embedding normal_embedding(const remesh_stages::Surface& surface, const CurvatureField& field,
                                          const FeatureCurves& curves, double strength) {
  const Mesh& mesh = surface.mesh;
  const Eigen::Index m = mesh.F.rows();
  auto key = [](int a, int b) { return (uint64_t(uint32_t(std::min(a, b))) << 32) | uint32_t(std::max(a, b)); };
  std::unordered_set<uint64_t> crease;
  for (size_t c = 0; c < curves.chains.size(); ++c) {
    const std::vector<int>& chain = curves.chains[c];
    if (curves.boundary[c]) continue;
    for (size_t k = 0; k + 1 < chain.size(); ++k) crease.insert(key(chain[k], chain[k + 1]));
    if (curves.closed[c] && chain.size() > 2) crease.insert(key(chain.back(), chain.front()));
  }
  // Corners 3f + k of faces meeting across an edge that is no crease are on the same side.
  std::vector<int> side(size_t(3 * m));
  std::iota(side.begin(), side.end(), 0);
  auto find = [&](int x) {
    while (side[size_t(x)] != x) x = side[size_t(x)] = side[size_t(side[size_t(x)])];
    return x;
  };
  std::unordered_map<uint64_t, int> first_half;  // edge → half-edge 3f + k of its first face
  for (Eigen::Index f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      const auto [it, inserted] = first_half.emplace(key(a, b), int(3 * f + k));
      if (inserted || crease.count(key(a, b))) continue;
      const int g = it->second / 3;
      for (const int vertex : {a, b}) {
        int here = -1, there = -1;
        for (int j = 0; j < 3; ++j) {
          if (mesh.F(f, j) == vertex) here = int(3 * f + j);
          if (mesh.F(g, j) == vertex) there = 3 * g + j;
        }
        const int x = find(here), y = find(there);
        if (x != y) side[size_t(std::max(x, y))] = std::min(x, y);
      }
    }
  remesh_stages::Embedding embedding;
  embedding.F.resize(m, 3);
  std::unordered_map<int, int> point_of_side;
  std::vector<Eigen::Vector3d> side_normal;
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) {
      const auto [it, inserted] = point_of_side.emplace(find(int(3 * f + k)), int(embedding.vertex.size()));
      if (inserted) {
        embedding.vertex.push_back(mesh.F(f, k));
        side_normal.emplace_back(Eigen::Vector3d::Zero());
      }
      embedding.F(f, k) = it->second;
      side_normal[size_t(it->second)] += area_normal;
    }
  }
  std::vector<int> sides(size_t(mesh.V.rows()), 0);
  for (int v : embedding.vertex) ++sides[size_t(v)];
  embedding.points.resize(Eigen::Index(embedding.vertex.size()), 6);
  for (size_t p = 0; p < embedding.vertex.size(); ++p) {
    const int v = embedding.vertex[p];
    Eigen::Vector3d n = field.normal.row(v).transpose();
    if (sides[size_t(v)] > 1 && side_normal[p].norm() > 0) n = side_normal[p].normalized();
    embedding.points.row(Eigen::Index(p)) << mesh.V.row(v), strength * n.transpose();
  }
  return embedding;
}

RemeshResult remesh_anisotropic_once(const Mesh& input, const AnisotropicOptions& options, Progress& progress) {
  using namespace remesh_stages;
  return with_threads(options.threads, [&] {
    RemeshResult result;
    PhaseTimer timer(result.seconds);
    const Surface surface(input, options);
    const Mesh& mesh = surface.mesh;

    // Normals fitted at about the output's resolution: finer detail cannot show in it anyway.
    const double area = surface_area(mesh);
    CurvatureOptions curvature;
    curvature.feature_angle = options.feature_angle;
    curvature.radius = options.curvature_radius > 0 ? options.curvature_radius / surface.scale
                       : options.vertices > 0     ? std::sqrt(2.0 * area / (std::sqrt(3.0) * double(options.vertices)))
                                                  : options.edge_length / surface.scale;
    const CurvatureField field = curvature_field(mesh.V, mesh.F, curvature);
    Sizing sizing;
    Seeds seeds;
    Extracted extracted;
    Eigen::MatrixXd directions;  // per vertex, the field the quads follow, its length the confidence
    if (options.lp) {
      if (options.field.rows() > 0) {
        Eigen::MatrixXd face_directions(mesh.F.rows(), 3);
        for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
          face_directions.row(f) = options.field.row(surface.cleaned.input_face[size_t(f)]);
        directions = cross_field_of_faces(mesh.V, mesh.F, field, face_directions);
      } else {
        directions = smooth_cross_field(mesh.V, mesh.F, field);
      }
      timer.end("curvature");
      const auto energy_of = [&](const Sizing& planned) -> SeedEnergy<3> {
        return [metrics = lp_metrics(mesh, field, directions, planned.density, options.anisotropy, options.lp),
                p = options.lp](const RestrictedVoronoiDiagram<3>& rvd, Points3& gradient, Progress& pr) {
          LpEnergy e = lp_energy(rvd, metrics, p, pr);
          gradient = std::move(e.gradient);
          return e.energy;
        };
      };
      extracted =
          optimised_dual<3>(surface, positions(surface), options, true, energy_of, sizing, seeds, result, timer, progress);
    } else {
      directions = field.direction1.array().colwise() * field.anisotropy.array();
      // The unit frame's diagonal is 1: the strength is the lift's scale.
      const Embedding embedding =
          normal_embedding(surface, field, surface_features(surface, options, curvature.radius), options.anisotropy);
      timer.end("curvature");
      extracted = optimised_dual<6>(surface, embedding, options, true, {}, sizing, seeds, result, timer, progress);
    }
    extracted.mesh.F = without_small_pieces(extracted.mesh.F, extracted.mesh.V.rows(), kSmallestPiece);
    require_faces(extracted.mesh.F, seeds.points.rows());
    // The isotropic remesher's smoothing would undo the anisotropy; flips that follow the surface
    // keep it and turn the edges along the flatter direction. Quads are paired from the dual's own
    // triangles, which the flips would make less square.
    if (options.fitting_flips && !options.quads) {
      const std::vector<int>& hint = extracted.vertex_facet;
      flip_towards_surface(
          extracted.mesh.V, extracted.mesh.F,
          [&](const Eigen::Vector3d& p, int a, int) {
            return std::sqrt(surface.projection(p, size_t(a) < hint.size() ? hint[size_t(a)] : -1).squared_distance);
          },
          [&](int a, int b) { return extracted.is_locked(a, b); });
      timer.end("flips");
    }
    // Stretched triangles are the aim, flat ones are not: the few the dual leaves nearly flat are
    // mended by the isotropic remesher's local operations, which leave every other one alone.
    std::vector<char> fixed = fixed_vertices(extracted, seeds);
    SmallAngleOptions repair;
    repair.min_angle_deg = kFlatAngle;
    repair.min_quality = 0;
    repair.rounds = 3;
    // A bound from the edge length would stop most flips of long flat triangles.
    repair.max_distance = std::numeric_limits<double>::infinity();
    repair_small_angles(extracted.mesh.V, extracted.mesh.F, fixed, [&](int a, int b) { return extracted.is_locked(a, b); },
                        vertex_projection(surface, extracted), repair, progress);
    // Square cells (Lp-CVT without stretching) give near-squares, which a relaxation over the quads
    // of a looser pairing makes squarer, so that more of them pass the pairing's bound.
    if (options.quads && options.lp != 0 && options.anisotropy == 0) {
      QuadDominantOptions loose = options.quad_options;
      loose.max_angle_deviation = std::max(loose.max_angle_deviation, kRelaxationPairing);
      loose.alignment_weight = 0;
      const auto project = vertex_projection(surface, extracted);
      for (int round = 0; round < kRelaxationRounds; ++round) {
        const QuadDominantFaces guide = pair_triangles(extracted.mesh.V, extracted.mesh.F, {}, loose);
        smooth_polygons(extracted.mesh.V, guide, fixed, project, kRelaxationIterations, kRelaxationBend);
      }
      timer.end("quad relaxation");
    }
    if (options.fit) {
      SurfaceFitOptions fit;  // with the repair's bounds: stretched triangles are the aim
      fit.min_angle_deg = repair.min_angle_deg;
      fit.min_quality = repair.min_quality;
      fit_to_surface(extracted.mesh.V, extracted.mesh.F, mesh.V, mesh.F,
                     [&](int a, int b) { return extracted.is_locked(a, b); }, vertex_projection(surface, extracted),
                     fit, progress);
      timer.end("fitting");
    }
    Mesh out = clean_mesh(extracted.mesh).mesh;
    if (options.quads) {
      result.polygons = pair_triangles(out.V, out.F, cross_field(surface, directions, out.V), options.quad_options);
      timer.end("quads");
    }
    result.mesh = surface.to_input_frame(std::move(out));
    result.topology_kept = same_topology(surface.topology, result.mesh);
    progress.report(1.0);
    return result;
  });
}

}  // namespace

RemeshResult remesh_anisotropic(const Mesh& input, const AnisotropicOptions& options, Progress& progress) {
  // Beyond 1 the normals outweigh the positions: cells on distant parts facing the same way merge.
  if (!(options.anisotropy >= 0 && options.anisotropy <= 1)) throw InputError("anisotropy must be between 0 and 1");
  if (!(options.curvature_radius >= 0) || !std::isfinite(options.curvature_radius))
    throw InputError("curvature_radius must be >= 0");
  if (options.lp != 0) require_lp_exponent(options.lp);
  if (options.field.size() != 0) {
    if (options.lp == 0) throw InputError("a field needs Lp-CVT (lp): the 6D lift follows the curvature");
    if (options.field.rows() != input.F.rows() || options.field.cols() != 3 || !options.field.allFinite())
      throw InputError("the field must be finite, one 3D direction per face (" + std::to_string(input.F.rows()) +
                       "×3), got " + std::to_string(options.field.rows()) + "×" + std::to_string(options.field.cols()));
  }
  return remesh_stages::keeping_topology(input, options, [&](const AnisotropicOptions& attempt) {
    return remesh_anisotropic_once(input, attempt, progress);
  });
}

}  // namespace tessa
