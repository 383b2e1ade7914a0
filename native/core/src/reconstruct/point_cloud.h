// Conversions between the plain arrays of the API and what the point-set steps work on.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tessa/mesh.h"

namespace tessa::reconstruction {

using RowPoints = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

inline std::vector<Eigen::Vector3d> to_vectors(const Eigen::MatrixXd& P) {
  std::vector<Eigen::Vector3d> points(size_t(P.rows()));
  for (Eigen::Index i = 0; i < P.rows(); ++i) points[size_t(i)] = P.row(i).transpose();
  return points;
}

// The rows `subset` of a point set (positions and normals, when present).
inline PointSet select_rows(const PointSet& points, const std::vector<int>& subset) {
  PointSet out;
  out.P.resize(Eigen::Index(subset.size()), 3);
  for (size_t i = 0; i < subset.size(); ++i) out.P.row(Eigen::Index(i)) = points.P.row(subset[i]);
  if (points.N.rows() == points.P.rows() && points.N.size() > 0) {
    out.N.resize(Eigen::Index(subset.size()), 3);
    for (size_t i = 0; i < subset.size(); ++i) out.N.row(Eigen::Index(i)) = points.N.row(subset[i]);
  }
  return out;
}

// a / b, for outlier scores: infinite when only b is 0, 0 when both are.
inline double ratio_of(double a, double b) { return b > 0 ? a / b : (a > 0 ? HUGE_VAL : 0.0); }

// The rows whose score is at most 1, ascending, once at most max_percent % of all rows are removed,
// the highest scores first: the verdict of an outlier test.
inline std::vector<int> rows_scoring_at_most_one(const std::vector<double>& score, double max_percent) {
  const size_t n = score.size();
  std::vector<int> outliers;
  for (size_t i = 0; i < n; ++i)
    if (score[i] > 1) outliers.push_back(int(i));
  std::stable_sort(outliers.begin(), outliers.end(), [&](int a, int b) { return score[a] > score[b]; });
  outliers.resize(std::min(outliers.size(), size_t(std::floor(max_percent / 100.0 * double(n)))));
  std::vector<uint8_t> removed(n, 0);
  for (int i : outliers) removed[i] = 1;
  std::vector<int> subset;
  subset.reserve(n - outliers.size());
  for (size_t i = 0; i < n; ++i)
    if (!removed[i]) subset.push_back(int(i));
  return subset;
}

inline double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto middle = values.begin() + long(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace tessa::reconstruction
