// The compass search of vertex moves in mesh improvement (a pattern search: Torczon, "On the
// convergence of pattern search algorithms", SIAM J. Optim. 1997), in the tangent plane of a surface.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

namespace tessa {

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
