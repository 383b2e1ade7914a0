#include "hard_particle_compression.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "random.h"

namespace tessa::pack {
namespace {

// Acceptance rate the move sizes are steered to, and their bounds (translations in units of the
// mean bounding radius at the current scale, rotations in radians).
constexpr double kAcceptance = 0.3;
constexpr double kMinStep = 1e-4, kMaxStep = 0.5, kMinTurn = 1e-4, kMaxTurn = 0.5;
// A move's size is the step times a log-uniform factor in [1 / kStepRange, 1], so that objects in
// tight spots still get moves small enough to be accepted.
constexpr double kStepRange = 100;
// Passes over the walls that push a grown object back inside.
constexpr int kWallPasses = 3;
// Rounds of pushing conflicting pairs apart when the scale grows.
constexpr int kPushRounds = 4;
// Growth tried after every this many sweeps, as a fraction of the scale: bounds of its adaptive
// size. A growth test checks every close pair; the sweeps between let the layout relax, so that
// growing less often packs denser in less time (60 mixed objects: 41.1% in 180 s growing after
// every sweep, 42.9% in 100 s after every 8th).
constexpr int kSweepsPerGrowth = 8;
constexpr double kMinGrowth = 1e-5, kMaxGrowth = 0.02;
// The compression has stalled when the scale grew by less than this fraction over this many sweeps.
constexpr double kStallGrowth = 1e-3;
constexpr int kStallSweeps = 100;
// A stalled compression shrinks the layout by this fraction and goes on, this many times at most,
// until two shakes in a row leave the best scale as it was.
constexpr double kShake = 0.01;
constexpr int kShakes = 30;
// Sweeps between two layouts shown.
constexpr int kShowEvery = 25;

class Compressor {
 public:
  Compressor(std::vector<PlacedObject>& objects, const std::vector<SolidShape>& shapes,
             const std::vector<ConvexShape>& hulls, const std::vector<Halfspace>& walls, const SolidShape* container,
             const CompressionOptions& options)
      : objects_(objects), shapes_(shapes), hulls_(hulls), walls_(walls), container_(container), options_(options) {}

  // Whether object i placed at `at` stays inside the container and clear of every other object.
  bool fits(int i, const Placement& at) const {
    const PlacedObject& object = objects_[size_t(i)];
    if (!inside(object.source, at)) return false;
    for (int j = 0; j < int(objects_.size()); ++j)
      if (j != i && conflict(object.source, at, objects_[size_t(j)])) return false;
    return true;
  }

  // Grows every object to `scale`, pushing objects off the walls they would cross (and off a
  // non-convex container's surface, by the growth of their bounding radii) and the pairs that would
  // conflict apart along the line of their centres (each by the growth of their bounding radii),
  // for a few rounds; keeps the layout and returns whether all then fit.
  bool grow(double scale) {
    std::vector<PlacedObject> grown(objects_);
    const double growth = scale - objects_.front().at.scale;
    for (PlacedObject& object : grown) {
      object.at.scale = scale;
      push_inside(object, growth);
    }
    for (int round = 0; round < kPushRounds; ++round) {
      // Each object's conflicts with the later ones, found in parallel and listed in order.
      std::vector<std::vector<size_t>> later(grown.size());
      tbb::parallel_for(size_t(0), grown.size(), [&](size_t i) {
        for (size_t j = i + 1; j < grown.size(); ++j)
          if (conflict(grown[i].source, grown[i].at, grown[j])) later[i].push_back(j);
      });
      std::vector<std::pair<size_t, size_t>> pairs;
      for (size_t i = 0; i < grown.size(); ++i)
        for (const size_t j : later[i]) pairs.emplace_back(i, j);
      if (pairs.empty()) {
        for (const PlacedObject& object : grown)
          if (!inside(object.source, object.at)) return false;
        objects_ = std::move(grown);
        blocking_.clear();
        return true;
      }
      blocking_.clear();
      for (const auto& [i, j] : pairs) blocking_.push_back(int(i)), blocking_.push_back(int(j));
      for (const auto& [i, j] : pairs) {
        const Eigen::Vector3d d = (grown[j].at.centre - grown[i].at.centre).normalized();
        const double push = growth * (hulls_[size_t(grown[i].source)].radius + hulls_[size_t(grown[j].source)].radius);
        grown[i].at.centre -= push * d;
        grown[j].at.centre += push * d;
      }
      for (PlacedObject& object : grown) push_inside(object, growth);
    }
    return false;
  }

  // The objects in the pairs that kept the last growth from fitting.
  const std::vector<int>& blocking() const { return blocking_; }

  // Sets every object's scale to `scale` when they all fit so (shrinking a non-convex object about
  // its centre may still make it meet another); returns whether they did.
  bool resize(double scale) {
    const std::vector<PlacedObject> saved(objects_);
    for (PlacedObject& object : objects_) object.at.scale = scale;
    if (valid()) return true;
    objects_ = saved;
    return false;
  }

  // Whether the layout is free of conflicts as it is.
  bool valid() const {
    std::vector<char> fit(objects_.size());
    tbb::parallel_for(size_t(0), objects_.size(), [&](size_t i) { fit[i] = fits(int(i), objects_[i].at); });
    return std::all_of(fit.begin(), fit.end(), [](char f) { return f != 0; });
  }

 private:
  void push_inside(PlacedObject& object, double growth) const {
    const ConvexShape& hull = hulls_[size_t(object.source)];
    if (container_ && container_->escapes(shapes_[size_t(object.source)], object.at, options_.gap))
      object.at.centre += growth * hull.radius * container_->inward(object.at.centre);
    for (int pass = 0; pass < kWallPasses; ++pass)
      for (const Halfspace& wall : walls_) {
        const double excess = wall.normal.dot(object.at.centre) +
                              object.at.scale * support(hull, object.at.rotation, wall.normal) -
                              (wall.offset - options_.gap);
        if (excess > 0) object.at.centre -= excess * wall.normal;
      }
  }

  bool inside(int source, const Placement& at) const {
    for (const Halfspace& wall : walls_)
      if (wall.normal.dot(at.centre) + at.scale * support(hulls_[size_t(source)], at.rotation, wall.normal) >
          wall.offset - options_.gap)
        return false;
    return !container_ || !container_->escapes(shapes_[size_t(source)], at, options_.gap);
  }

  bool conflict(int source, const Placement& at, const PlacedObject& other) const {
    const double reach = at.scale * hulls_[size_t(source)].radius + other.at.scale * hulls_[size_t(other.source)].radius;
    if ((at.centre - other.at.centre).norm() > reach + options_.gap) return false;
    return shapes_[size_t(source)].conflicts(at, shapes_[size_t(other.source)], other.at, options_.gap);
  }

  std::vector<PlacedObject>& objects_;
  std::vector<int> blocking_;
  const std::vector<SolidShape>& shapes_;
  const std::vector<ConvexShape>& hulls_;
  const std::vector<Halfspace>& walls_;
  const SolidShape* container_;
  const CompressionOptions& options_;
};

// A rotation by a random angle of at most about `turn` about a random axis (symmetric, as the
// Metropolis moves need).
Eigen::Matrix3d small_rotation(Random& random, double turn) {
  const Eigen::Vector3d axis(random.uniform() - 0.5, random.uniform() - 0.5, random.uniform() - 0.5);
  return Eigen::Quaterniond(1, turn * axis.x(), turn * axis.y(), turn * axis.z()).normalized().toRotationMatrix();
}

}  // namespace

double compress_packing(std::vector<PlacedObject>& objects, double scale, const std::vector<SolidShape>& shapes,
                        const std::vector<ConvexShape>& hulls, const std::vector<Halfspace>& walls,
                        const SolidShape* container, const CompressionOptions& options, Progress& progress,
                        const std::function<void(const std::vector<PlacedObject>&, double)>& show) {
  const int n = int(objects.size());
  if (n == 0 || !(scale < options.target_scale)) return scale;
  const double given = scale;
  Compressor compressor(objects, shapes, hulls, walls, container, options);
  // In a non-convex container the layout may not be valid as given: the partition keeps the
  // samples of the container's surface out of the hulls, and an edge of the surface can reach into
  // a hull between them. It shrinks by kShake until it is valid, kShakes times at most.
  for (int shrinks = 0; !compressor.resize(scale); ++shrinks) {
    if (shrinks == kShakes) return given;
    scale *= 1 - kShake;
  }
  double mean_radius = 0;
  for (const PlacedObject& object : objects) mean_radius += hulls[size_t(object.source)].radius / n;
  Random random(options.seed);
  double step = 0.05, turn = options.rotate ? 0.1 : 0.0, growth = 1e-3;
  double stall_scale = scale, best_scale = scale;
  std::vector<PlacedObject> best = objects;
  int stall_sweep = 0, shakes = 0, fruitless = 0;
  for (int sweep = 0; sweep < options.sweeps && scale < options.target_scale; ++sweep) {
    progress.report(double(sweep) / options.sweeps);
    int moved = 0, turned = 0, moves = 0, turns = 0;
    for (int trial = 0; trial < n; ++trial) {
      progress.check();
      // Half the moves go to the objects that blocked the last growth, when there are any.
      const std::vector<int>& blocking = compressor.blocking();
      const int i = !blocking.empty() && random.uniform() < 0.5 ? blocking[size_t(random.below(int(blocking.size())))]
                                                               : random.below(n);
      Placement at = objects[size_t(i)].at;
      const bool rotation = options.rotate && random.uniform() < 0.5;
      if (rotation) {
        at.rotation = small_rotation(random, turn * std::pow(kStepRange, -random.uniform())) * at.rotation;
      } else {
        const double length = 2 * step * std::pow(kStepRange, -random.uniform()) * scale * mean_radius;
        at.centre += length * Eigen::Vector3d(random.uniform() - 0.5, random.uniform() - 0.5, random.uniform() - 0.5);
      }
      const bool accepted = compressor.fits(i, at);
      if (accepted) objects[size_t(i)].at = at;
      (rotation ? turns : moves) += 1;
      (rotation ? turned : moved) += accepted;
    }
    if (moves > 0) step = std::clamp(step * (moved > kAcceptance * moves ? 1.2 : 0.8), kMinStep, kMaxStep);
    if (turns > 0) turn = std::clamp(turn * (turned > kAcceptance * turns ? 1.2 : 0.8), kMinTurn, kMaxTurn);
    if (sweep % kSweepsPerGrowth == 0) {
      const double grown = std::min(options.target_scale, scale * (1 + growth));
      if (compressor.grow(grown)) {
        scale = grown;
        growth = std::min(growth * 1.5, kMaxGrowth);
      } else {
        growth = std::max(growth * 0.5, kMinGrowth);
      }
    }
    if (scale > stall_scale * (1 + kStallGrowth)) {
      stall_scale = scale;
      stall_sweep = sweep;
    } else if (sweep - stall_sweep >= kStallSweeps) {
      // Stalled: shake the layout loose by shrinking it a little, and compress again, as long as
      // the last shake led to a larger scale.
      fruitless = scale > best_scale * (1 + kStallGrowth) ? 0 : fruitless + 1;
      if (scale > best_scale) best_scale = scale, best = objects;
      if (fruitless == 2 || shakes == kShakes || !compressor.resize(scale * (1 - kShake))) break;
      ++shakes;
      scale *= 1 - kShake;
      stall_scale = scale;
      stall_sweep = sweep;
    }
    if (show && (sweep + 1) % kShowEvery == 0) show(objects, scale);
  }
  if (best_scale > scale) objects = best, scale = best_scale;
  return scale;
}

}  // namespace tessa::pack
