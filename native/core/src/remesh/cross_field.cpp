#include "tessa/cross_field.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace tessa {

Eigen::MatrixXd smooth_cross_field(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const CurvatureField& field,
                                   const CrossFieldOptions& options) {
  const Eigen::Index n = V.rows();
  const auto count = static_cast<size_t>(n);
  std::vector<std::vector<int>> neighbours(count);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      neighbours[size_t(a)].push_back(b);
      neighbours[size_t(b)].push_back(a);
    }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  // Each vertex's frame: its field direction1 is angle 0, so its own direction is e^{4i·0} = 1.
  auto direction = [&](Eigen::Index v, std::complex<double> c) {
    const double theta = std::arg(c) / 4;
    return Eigen::Vector3d(std::cos(theta) * field.direction1.row(v).transpose() +
                           std::sin(theta) * field.direction2.row(v).transpose());
  };
  std::vector<std::complex<double>> cross(count, 0.0), next(count);
  for (Eigen::Index v = 0; v < n; ++v) cross[size_t(v)] = field.anisotropy[v];
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> current(n, 3);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    tbb::parallel_for(Eigen::Index(0), n, [&](Eigen::Index v) { current.row(v) = direction(v, cross[size_t(v)]).transpose(); });
    tbb::parallel_for(Eigen::Index(0), n, [&](Eigen::Index v) {
      std::complex<double> sum = options.anchor * field.anisotropy[v];
      const Eigen::Vector3d b1 = field.direction1.row(v).transpose(), b2 = field.direction2.row(v).transpose();
      for (int u : neighbours[size_t(v)]) {
        if (cross[size_t(u)] == 0.0) continue;
        // The neighbour's direction in this vertex's frame, as e^{iφ}; its cross is e^{4iφ}.
        const std::complex<double> z(current.row(u).dot(b1), current.row(u).dot(b2));
        const double length = std::abs(z);
        if (!(length > 0)) continue;
        const std::complex<double> square = (z / length) * (z / length);
        sum += square * square;
      }
      next[size_t(v)] = std::abs(sum) > 1e-12 ? sum / std::abs(sum) : 0.0;
    });
    cross.swap(next);
  }
  Eigen::MatrixXd directions(n, 3);
  for (Eigen::Index v = 0; v < n; ++v)
    directions.row(v) = direction(v, cross[size_t(v)] == 0.0 ? 1.0 : cross[size_t(v)]).transpose();
  return directions;
}

Eigen::MatrixXd cross_field_of_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const CurvatureField& field,
                                     const Eigen::MatrixXd& face_directions, const CrossFieldOptions& options) {
  std::vector<std::complex<double>> sum(static_cast<size_t>(V.rows()), 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      const std::complex<double> z(face_directions.row(f).dot(field.direction1.row(v)),
                                   face_directions.row(f).dot(field.direction2.row(v)));
      const double length = std::abs(z);
      if (length > 0) sum[size_t(v)] += std::pow(z / length, 4);
    }
  CurvatureField anchored = field;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const std::complex<double> c = sum[size_t(v)];
    anchored.anisotropy[v] = std::abs(c) > 1e-9 ? 1.0 : 0.0;
    if (anchored.anisotropy[v] == 0) continue;
    const double theta = std::arg(c) / 4;
    const Eigen::RowVector3d d1 = std::cos(theta) * field.direction1.row(v) + std::sin(theta) * field.direction2.row(v);
    anchored.direction1.row(v) = d1;
    anchored.direction2.row(v) = Eigen::Vector3d(field.normal.row(v)).cross(Eigen::Vector3d(d1)).transpose();
  }
  return smooth_cross_field(V, F, anchored, options);
}

}  // namespace tessa
