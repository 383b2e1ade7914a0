// Vertex moves in mesh improvement (the centroidal smoothing, the quality smoothing, the small-angle
// repair): the compass search that finds them (a pattern search: Torczon, "On the convergence of
// pattern search algorithms", SIAM J. Optim. 1997) in the tangent plane of a surface, and how far
// a move may turn the faces it changes.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

namespace tessa {

// Whether a face whose normal (any length) was `before` and is `after` turned by less than 30°: a
// move that turns one further, or over, is refused.
inline bool within_tilt_limit(const Eigen::Vector3d& before, const Eigen::Vector3d& after) {
  static const double cos_max_tilt = std::cos(30.0 * 3.14159265358979323846 / 180.0);
  return after.dot(before) > cos_max_tilt * before.norm() * after.norm();
}

// `steps` times: tries the eight points at distance `step` around `best` in the plane orthogonal to
// the unit vector `normal`, and halves the step when none of them became the new `best`.
// `consider(x)` tries x, and sets `best` (a reference it shares with the caller) to what it keeps.
template <class Consider>
void tangent_compass_search(const Eigen::Vector3d& normal, double step, int steps, const Eigen::Vector3d& best,
                            Consider&& consider) {
  constexpr double kEighthTurn = 0.78539816339744830962;  // π/4
  const Eigen::Vector3d t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector3d from = best;
    for (int k = 0; k < 8; ++k) {
      const double angle = kEighthTurn * k;
      consider(Eigen::Vector3d(from + step * (std::cos(angle) * t1 + std::sin(angle) * t2)));
    }
    if (best == from) step *= 0.5;
  }
}

}  // namespace tessa
