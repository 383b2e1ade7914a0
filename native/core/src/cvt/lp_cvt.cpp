#include "tessa/lp_cvt.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <string>

#include "tessa/errors.h"

namespace tessa {
namespace {

using Vector3 = Eigen::Vector3d;

// h_p(a, b, c) = Σ_{α+β+γ=p} a^α b^β c^γ and its partial derivatives: ∫_T L^p = 2|T|·h_p(L(A), L(B),
// L(C)) / ((p+1)(p+2)) for a linear L on the triangle ABC.
struct CompleteSymmetric {
  double value = 0, da = 0, db = 0, dc = 0;
};
CompleteSymmetric complete_symmetric(double a, double b, double c, int p) {
  double pa[9], pb[9], pc[9];
  pa[0] = pb[0] = pc[0] = 1;
  for (int k = 1; k <= p; ++k) pa[k] = pa[k - 1] * a, pb[k] = pb[k - 1] * b, pc[k] = pc[k - 1] * c;
  CompleteSymmetric h;
  for (int alpha = 0; alpha <= p; ++alpha)
    for (int beta = 0; alpha + beta <= p; ++beta) {
      const int gamma = p - alpha - beta;
      h.value += pa[alpha] * pb[beta] * pc[gamma];
      if (alpha > 0) h.da += alpha * pa[alpha - 1] * pb[beta] * pc[gamma];
      if (beta > 0) h.db += beta * pa[alpha] * pb[beta - 1] * pc[gamma];
      if (gamma > 0) h.dc += gamma * pa[alpha] * pb[beta] * pc[gamma - 1];
    }
  return h;
}

struct Contribution {
  int seed;
  Vector3 gradient;
};

// Per polygon vertex: its position C, U = M(C − x_i), and ∂E/∂U, ∂E/∂C (kept between polygons).
struct PolygonScratch {
  std::vector<Vector3> C, U, dU, dC;
};

// The energy of seed i's polygon in facet f, and its gradient with respect to x_i and to the seeds
// whose bisectors make the polygon's vertices (appended to `out`).
double polygon_energy(const RestrictedVoronoiDiagram<3>& rvd, int f, int i, const RestrictedPolygon& polygon,
                      const Eigen::Matrix3d& M, int p, PolygonScratch& scratch, std::vector<Contribution>& out) {
  const auto& facet = rvd.facet(f);
  const auto& seeds = rvd.seeds();
  const Vector3 xi = seeds.row(i).transpose();
  const Vector3 normal = facet.e1.cross(facet.e2) / facet.jacobian;
  const int n = polygon.size;
  const auto count = static_cast<size_t>(n);
  std::vector<Vector3>& C = scratch.C;
  std::vector<Vector3>& U = scratch.U;
  std::vector<Vector3>& dU = scratch.dU;
  std::vector<Vector3>& dC = scratch.dC;
  C.resize(count);
  U.resize(count);
  dU.assign(count, Vector3::Zero());
  dC.assign(count, Vector3::Zero());
  for (int t = 0; t < n; ++t) {
    C[t] = rvd.point(f, polygon.vertices[t].u, polygon.vertices[t].v);
    U[t] = M * (C[t] - xi);
  }
  const double coefficient = 1.0 / double((p + 1) * (p + 2));
  double energy = 0;
  for (int t = 1; t + 1 < n; ++t) {
    const int corner[3] = {0, t, t + 1};
    const double twice_area = normal.dot((C[t] - C[0]).cross(C[t + 1] - C[0]));
    double sum = 0;
    for (int r = 0; r < 3; ++r) {
      const CompleteSymmetric h = complete_symmetric(U[0][r], U[t][r], U[t + 1][r], p);
      sum += h.value;
      dU[0][r] += coefficient * twice_area * h.da;
      dU[t][r] += coefficient * twice_area * h.db;
      dU[t + 1][r] += coefficient * twice_area * h.dc;
    }
    energy += coefficient * twice_area * sum;
    // ∂(2|T|)/∂A = n × (C − B), cyclically: the vertices stay in the facet's plane.
    for (int k = 0; k < 3; ++k)
      dC[corner[k]] += coefficient * sum * normal.cross(C[corner[(k + 2) % 3]] - C[corner[(k + 1) % 3]]);
  }

  Vector3 own = Vector3::Zero();
  for (int t = 0; t < n; ++t) {
    own -= M.transpose() * dU[t];
    dC[t] += M.transpose() * dU[t];
  }
  const Vector3 facet_corner[3] = {facet.origin, facet.origin + facet.e1, facet.origin + facet.e2};
  for (int t = 0; t < n; ++t) {
    // Vertex t lies on the lines of the edges before and after it. A bisector (i, j) is
    // (x_j − x_i)·C = (|x_j|² − |x_i|²)/2, so δ[(x_j − x_i)·C] = (x_j − C)·δx_j + (C − x_i)·δx_i; a
    // facet edge and the facet's plane do not move. With A's rows the lines' normals and the
    // plane's, δC = A⁻¹·(that change, per line), and the polygon's energy changes by w·(…) with
    // Aᵀw = ∂E/∂C.
    const int lines[2] = {polygon.vertices[(t + n - 1) % n].edge, polygon.vertices[t].edge};
    if (lines[0] < 0 && lines[1] < 0) continue;  // a corner of the facet
    if (lines[0] == lines[1]) continue;          // a degenerate vertex: no edge of length > 0 makes it
    Eigen::Matrix3d A;
    for (int l = 0; l < 2; ++l) {
      if (lines[l] >= 0) {
        A.row(l) = seeds.row(lines[l]) - seeds.row(i);
      } else {
        const int k = -1 - lines[l];
        A.row(l) = normal.cross(facet_corner[(k + 1) % 3] - facet_corner[k]).transpose();
      }
    }
    A.row(2) = normal.transpose();
    Eigen::Matrix3d inverse;
    bool invertible = false;
    A.transpose().computeInverseWithCheck(inverse, invertible, 1e-300);
    if (!invertible) continue;
    const Vector3 w = inverse * dC[t];
    for (int l = 0; l < 2; ++l) {
      if (lines[l] < 0) continue;
      const Vector3 xj = seeds.row(lines[l]).transpose();
      out.push_back({lines[l], w[l] * (xj - C[t])});
      own += w[l] * (C[t] - xi);
    }
  }
  out.push_back({i, own});
  return energy;
}

}  // namespace

void require_lp_exponent(int p) {
  if (p < 2 || p > 8 || p % 2 != 0)
    throw InputError("lp, the Lp exponent, must be an even integer from 2 to 8, got " + std::to_string(p));
}

LpEnergy lp_energy(const RestrictedVoronoiDiagram<3>& rvd, const FacetMetrics& metrics, int p, Progress& progress) {
  require_lp_exponent(p);
  if (metrics.size() != size_t(rvd.facets()))
    throw InputError("the Lp energy needs one metric per facet: " + std::to_string(metrics.size()) + " for " +
                     std::to_string(rvd.facets()) + " facets");
  struct Block {
    double energy = 0;
    std::vector<Contribution> contributions;
    PolygonScratch scratch;
  };
  std::vector<Block> per_block(size_t(rvd.blocks()));
  rvd.for_each_polygon(
      [&](int block, int f, int i, const RestrictedPolygon& polygon) {
        Block& b = per_block[size_t(block)];
        b.energy += polygon_energy(rvd, f, i, polygon, metrics[size_t(f)], p, b.scratch, b.contributions);
      },
      progress);
  LpEnergy result;
  result.gradient = RestrictedVoronoiDiagram<3>::Points::Zero(rvd.seeds().rows(), 3);
  for (const Block& b : per_block) {
    result.energy += b.energy;
    for (const Contribution& c : b.contributions) result.gradient.row(c.seed) += c.gradient.transpose();
  }
  return result;
}

}  // namespace tessa
