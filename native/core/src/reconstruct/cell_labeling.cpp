#include "cell_labeling.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "tessa/parallel.h"

namespace tessa::reconstruction {
namespace {

// How much being a candidate triangle shifts the evidence of its two cells towards opposite labels,
// on the scale of the cosine of the angle between their circumspheres.
constexpr double kCandidateBias = 0.5;

// The steps of the walk waiting to be taken, most confident first: confidences in [0, 2] fall into
// kLevels buckets (finer than any difference that matters), each a stack, so that push and pop take
// constant time. The order within a bucket depends only on the order of the pushes: deterministic.
class StepQueue {
 public:
  static constexpr int kLevels = 4096;
  struct Step {
    int cell;
    bool inside;
  };
  void push(float confidence, int cell, bool inside) {
    const int level = std::clamp(int(confidence * (kLevels - 1) / 2.0f), 0, kLevels - 1);
    buckets_[level].push_back({cell, inside});
    top_ = std::max(top_, level);
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  Step pop() {
    while (buckets_[top_].empty()) --top_;
    const Step step = buckets_[top_].back();
    buckets_[top_].pop_back();
    --size_;
    return step;
  }

 private:
  std::vector<std::vector<Step>> buckets_ = std::vector<std::vector<Step>>(kLevels);
  int top_ = 0;
  size_t size_ = 0;
};

// Evidence that cells c and d across facet k of c are on the same side (> 0) or on opposite sides
// (< 0): the cosine of the angle at which their circumspheres meet, (R_c² + R_d² - |z_c - z_d|²) /
// (2 R_c R_d); against an infinite cell, the sphere is the half-space beyond the hull facet.
double sphere_cosine(const Tetrahedralization& t, const std::vector<double>& radius, int c, int k) {
  const int d = t.neighbors[c][k];
  const bool c_infinite = t.infinite(c), d_infinite = t.infinite(d);
  if (c_infinite && d_infinite) return 1.0;
  if (c_infinite || d_infinite) {
    const int finite = c_infinite ? d : c;
    const int facet = c_infinite ? t.mirror(c, k) : k;
    const Eigen::Vector3d& on_facet = t.points[t.cells[finite][kFacetVertex[facet][0]]];
    return std::clamp(t.facet_normal(finite, facet).dot(t.centers[finite] - on_facet) / radius[finite], -1.0, 1.0);
  }
  const double rc = radius[c], rd = radius[d];
  return std::clamp((rc * rc + rd * rd - (t.centers[c] - t.centers[d]).squaredNorm()) / (2 * rc * rd), -1.0, 1.0);
}

}  // namespace

std::vector<uint8_t> label_cells(const Tetrahedralization& t, const Poles& poles, const FacetSet& candidates,
                                 Progress& progress) {
  const int n = t.num_cells();
  std::vector<double> radius(n, 0.0);
  tbb::parallel_for(0, n, [&](int c) {
    if (!t.infinite(c)) radius[c] = (t.centers[c] - t.points[t.cells[c][0]]).norm();
  });
  // Per facet side: the signed evidence (positive: same side), computed once a facet, in parallel, by
  // the thread of its lower cell, which alone writes both of its sides.
  std::vector<float> evidence(4 * size_t(n));
  parallel_for_reporting(n, progress, 0.0, 0.25, [&](int c) {
    for (int k = 0; k < 4; ++k) {
      const int d = t.neighbors[c][k];
      if (d < c) continue;
      double x = sphere_cosine(t, radius, c, k);
      if (candidates.contains(c, k)) x -= kCandidateBias;
      evidence[4 * size_t(c) + k] = evidence[4 * size_t(d) + t.mirror(c, k)] = float(x);
    }
  });

  // The two poles of a sample, as links between cells: partner[partner_begin[c] ..].
  std::vector<int> partner_begin(n + 1, 0);
  std::vector<std::pair<int, float>> partner;
  {
    std::vector<std::array<int, 2>> links;
    std::vector<float> link_confidence;
    for (size_t v = 0; v < poles.axis.size(); ++v) {
      const int plus = poles.positive[v], minus = poles.negative[v];
      if (plus == kNoPole || minus == kNoPole) continue;
      const Eigen::Vector3d to_minus = (t.centers[minus] - t.points[v]).normalized();
      // Opposite poles (angle near π) are confident; the negative pole is at least π/2 away.
      links.push_back({plus, minus});
      link_confidence.push_back(float(-poles.axis[v].dot(to_minus)));
    }
    for (const auto& link : links) ++partner_begin[link[0] + 1], ++partner_begin[link[1] + 1];
    for (int c = 0; c < n; ++c) partner_begin[c + 1] += partner_begin[c];
    partner.resize(partner_begin[n]);
    std::vector<int> fill(partner_begin.begin(), partner_begin.end() - 1);
    for (size_t i = 0; i < links.size(); ++i) {
      partner[fill[links[i][0]]++] = {links[i][1], link_confidence[i]};
      partner[fill[links[i][1]]++] = {links[i][0], link_confidence[i]};
    }
  }
  progress.report(0.3);

  enum : uint8_t { kUnknown = 0, kOutside = 1, kInside = 2 };
  std::vector<uint8_t> label(n, kUnknown);
  StepQueue steps;
  for (int c = 0; c < n; ++c)
    if (t.infinite(c)) steps.push(2.0f, c, false);
  int labeled = 0;
  while (!steps.empty()) {
    const StepQueue::Step step = steps.pop();
    const int c = step.cell;
    if (label[c] != kUnknown) continue;
    const bool inside = step.inside;
    label[c] = inside ? kInside : kOutside;
    if (++labeled % 65536 == 0) progress.report(0.3 + 0.7 * double(labeled) / n);
    for (int k = 0; k < 4; ++k) {
      const int d = t.neighbors[c][k];
      if (label[d] != kUnknown) continue;
      const float x = evidence[4 * size_t(c) + k];
      steps.push(std::min(1.0f, std::abs(x)), d, x >= 0 ? inside : !inside);
    }
    for (int i = partner_begin[c]; i < partner_begin[c + 1]; ++i)
      if (label[partner[i].first] == kUnknown) steps.push(partner[i].second, partner[i].first, !inside);
  }
  std::vector<uint8_t> result(n);
  for (int c = 0; c < n; ++c) result[c] = label[c] == kInside;
  return result;
}

}  // namespace tessa::reconstruction
