// Tile mosaics on a surface (Hu, Chen, Pan, Yu, Grinspun, Wang, "Surface mosaic synthesis with
// irregular tiles", TVCG 2016).
//
// Each iteration samples sites on the outline of every placed tile (and its centre), all sites of
// a tile sharing its label, and computes their restricted Voronoi diagram on the surface: the
// union of a tile's cells is its region, which follows the tile's shape. The region's boundary —
// the bisector edges between sites of different tiles, and the surface's own boundary — is
// sampled and projected on the tile's tangent plane, and the tile then moves, turns and grows
// there (a pattern search) to the largest scale at which its star-shaped envelope keeps clear of
// every boundary point by half the gap. Regions are disjoint, so tiles do not overlap. Tiles take
// the kind that covers most of their region; those that no longer reach the smallest scale are
// replaced by another kind or removed, and new tiles are inserted where the sites are farthest
// apart, as long as they fit at the smallest scale.
//
// The regions leave room between the tiles: a last compaction phase grows each tile, one after
// another, against its neighbours' actual outlines projected on its tangent plane (an exact
// star-polygon contact test, star_fit.h, and linear-programming steps for convex tiles), lets it
// take another kind where that covers more, and inserts tiles into the holes that remain.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "lloyd.h"
#include "random.h"
#include "tessa/closest_point.h"
#include "tessa/curvature.h"
#include "tessa/errors.h"
#include "tessa/pack.h"
#include "tessa/parallel.h"
#include "tessa/restricted_voronoi.h"
#include "star_fit.h"
#include "tile_footprint.h"

namespace tessa {
namespace {

using namespace pack;
using Points = RestrictedVoronoiDiagram<3>::Points;

constexpr int kOutlineSites = 32;      // sites on each tile's outline
constexpr int kSearchEvaluations = 60; // scale evaluations of one tile's pattern search
// Without a count, the start has as many tiles at the mean size as would cover this much of the
// surface: a dense start leaves fewer tiles at the largest scale, whose room no other tile takes.
constexpr double kStartCoverage = 0.85;
// Principal directions of a field this anisotropic or more align tiles (curvature.h's measure).
constexpr double kAligningAnisotropy = 0.2;
// Compaction: how far a tile may move in one growth step (times its largest size), the scale
// (times the largest) above which room counts as unbounded, and the holes tried for insertion.
constexpr double kCompactionReach = 0.5;
constexpr double kUnboundedScale = 4;
constexpr size_t kInsertionCandidates = 200;
constexpr int kInsertionTurns = 3;   // turns tried for each kind at an insertion candidate
constexpr int kCoveringTiles = 8;    // nearest tiles checked for covering a sample
constexpr int kCompactionSweeps = 8;
// Linear-programming steps after each pattern search, and their largest turn (radians).
constexpr int kSeparatedSteps = 3;
constexpr double kSeparatedTurn = 0.1;
// A step's largest growth factor, and its largest shift (times the tile's size).
constexpr double kSeparatedGrowth = 1.25;
constexpr double kSeparatedShift = 0.1;

// A placed tile: its anchor on the surface (where the footprint's centroid lies), the surface
// normal there, the direction of its local X axis, and its scale.
struct Tile {
  int source = 0;
  Eigen::Vector3d anchor, normal, axis;
  double scale = 0;
  double fitted = 0;  // largest scale its region allowed at the last fit
  bool aligned = false;  // its axis follows the direction field
};

// Where the tile moves in its tangent plane, how far it turns, and the scale it can take there.
struct Move {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  double turn = 0;
  double scale = 0;
};

class SurfacePacker {
 public:
  SurfacePacker(const Mesh& base, const std::vector<TileFootprint>& footprints, const SurfacePackingOptions& options,
                Progress& progress)
      : base_(base), footprints_(footprints), options_(options), progress_(progress), random_(options.seed),
        closest_(base.V, base.F), rvd_(base.V, base.F) {
    vertex_normals_ = Eigen::MatrixXd::Zero(base.V.rows(), 3);
    for (Eigen::Index f = 0; f < base.F.rows(); ++f) {
      const Eigen::Vector3d a = base.V.row(base.F(f, 0)), b = base.V.row(base.F(f, 1)), c = base.V.row(base.F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);  // area-weighted
      area_ += 0.5 * n.norm();
      for (int k = 0; k < 3; ++k) vertex_normals_.row(base.F(f, k)) += n.transpose();
    }
    // Surface boundary edges bound every region that reaches them.
    std::map<std::pair<int, int>, int> edge_faces;
    for (Eigen::Index f = 0; f < base.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) edge_faces[std::minmax(base.F(f, k), base.F(f, (k + 1) % 3))] += 1;
    for (const auto& [edge, faces] : edge_faces)
      if (faces == 1) boundary_edges_.push_back(edge);
    double radius = 0;
    for (const TileFootprint& t : footprints_) radius += t.radius / double(footprints_.size());
    // Region boundaries are sampled much more finely than the outline sites, so that no sharp tile
    // corner slips between two samples.
    spacing_ = radius * 2 * M_PI / (8.0 * kOutlineSites);
    if (options.directions.rows() > 0) {
      directions_ = options.directions;
    } else if (options.align_to_curvature) {
      // Weighted by the anisotropy, so that flat and umbilic regions, where the principal
      // directions mean nothing, leave the tiles free to turn.
      const CurvatureField field = curvature_field(base.V, base.F);
      directions_ = field.direction2.array().colwise() * (field.anisotropy.array() > kAligningAnisotropy).cast<double>();
      line_field_ = true;
    }
    sample_surface();
  }

  double area() const { return area_; }

  // `count` tiles drawn evenly from the footprints, spread by Lloyd iterations, at `scale`.
  std::vector<Tile> initial_tiles(int count, double scale) {
    Points sites(count, 3);
    for (int k = 0; k < count; ++k) sites.row(k) = samples_.row(random_.below(int(samples_.rows())));
    sites = lloyd_sites(samples_, std::move(sites), 10, progress_);
    std::vector<Tile> tiles;
    for (int k = 0; k < count; ++k) {
      Tile tile;
      tile.source = k % int(footprints_.size());
      place(tile, sites.row(k).transpose(), random_.uniform() * 2 * M_PI);
      tile.scale = scale;
      tiles.push_back(tile);
    }
    return tiles;
  }

  // Partitions the surface among the tiles and fits each into its region, up to max_scale.
  void fit(std::vector<Tile>& tiles, double max_scale) {
    const std::vector<std::vector<Eigen::Vector3d>> boundaries = region_boundaries(tiles);
    std::vector<Move> moves(tiles.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 4), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t t = range.begin(); t < range.end(); ++t) {
        progress_.check();
        moves[t] = best_move(tiles[t].source, tiles[t], chart(tiles[t], boundaries[t]));
      }
    });
    for (size_t t = 0; t < tiles.size(); ++t) {
      Tile& tile = tiles[t];
      place(tile, tile.anchor + moves[t].offset.x() * tile.axis + moves[t].offset.y() * tile.normal.cross(tile.axis),
            moves[t].turn, true);
      tile.fitted = moves[t].scale;
      tile.scale = std::min(moves[t].scale, max_scale);
    }
    boundaries_ = boundaries;
  }

  // Tiles fitted below min_scale take another kind that reaches it in their region; of those that
  // find none, the tightest `limit` go, so that their neighbours can grow into the space first.
  void replace_or_remove(std::vector<Tile>& tiles, double min_scale, double max_scale, size_t limit) {
    std::vector<std::pair<double, size_t>> tight;
    for (size_t t = 0; t < tiles.size(); ++t) {
      Tile& tile = tiles[t];
      if (tile.fitted >= min_scale) continue;
      const auto obstacles = chart(tile, boundaries_[t]);
      for (int other = 0; other < int(footprints_.size()) && tile.fitted < min_scale; ++other) {
        if (other == tile.source) continue;
        const Move move = best_move(other, tile, obstacles);
        if (move.scale < min_scale) continue;
        tile.source = other;
        tile.fitted = move.scale;
        tile.scale = std::min(move.scale, max_scale);
        place(tile, tile.anchor + move.offset.x() * tile.axis + move.offset.y() * tile.normal.cross(tile.axis),
              move.turn, true);
      }
      if (tile.fitted < min_scale) tight.emplace_back(tile.fitted, t);
    }
    std::sort(tight.begin(), tight.end());
    std::vector<char> removed(tiles.size(), 0);
    for (size_t k = 0; k < tight.size() && k < limit; ++k) removed[tight[k].second] = 1;
    std::vector<Tile> kept;
    for (size_t t = 0; t < tiles.size(); ++t)
      if (!removed[t]) kept.push_back(tiles[t]);
    tiles = std::move(kept);
  }

  // Gives every tile the kind that covers most of its region (its area at the scale it fits there,
  // within the scale range), when that is not its own: the combinatorial step that matches tile
  // shapes to the shapes of the gaps.
  void choose_kinds(std::vector<Tile>& tiles, double min_scale, double max_scale) {
    if (footprints_.size() < 2) return;
    std::vector<std::pair<int, Move>> chosen(tiles.size(), {-1, Move{}});
    tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 4), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t t = range.begin(); t < range.end(); ++t) {
        progress_.check();
        const Tile& tile = tiles[t];
        const auto covered = [&](int kind, double scale) {
          return std::pow(std::min(scale, max_scale), 2) * footprints_[size_t(kind)].area;
        };
        double best = covered(tile.source, tile.fitted) * (1 + 1e-3);
        const auto obstacles = chart(tile, boundaries_[t]);
        for (int other = 0; other < int(footprints_.size()); ++other) {
          if (other == tile.source) continue;
          const Move move = best_move(other, tile, obstacles);
          if (move.scale < min_scale || covered(other, move.scale) <= best) continue;
          best = covered(other, move.scale);
          chosen[t] = {other, move};
        }
      }
    });
    for (size_t t = 0; t < tiles.size(); ++t) {
      const auto& [kind, move] = chosen[t];
      if (kind < 0) continue;
      Tile& tile = tiles[t];
      tile.source = kind;
      tile.fitted = move.scale;
      tile.scale = std::min(move.scale, max_scale);
      place(tile, tile.anchor + move.offset.x() * tile.axis + move.offset.y() * tile.normal.cross(tile.axis),
            move.turn, true);
    }
  }

  // Inserts tiles (of `kind`, or of the kinds least used) at the surface samples farthest from
  // every site where one fits at min_scale among the placed tiles' outlines; returns how many.
  int insert(std::vector<Tile>& tiles, double min_scale, double max_scale, int wanted, int kind = -1) {
    if (tiles.empty()) return 0;
    Points sites = outline_sites(tiles);
    std::vector<int> counts(footprints_.size(), 0);
    for (const Tile& t : tiles) counts[size_t(t.source)] += 1;
    const std::vector<std::pair<double, Eigen::Index>> far = farthest_samples(sites);
    std::vector<Eigen::Vector3d> obstacles;
    for (Eigen::Index s = 0; s < sites.rows(); ++s) obstacles.push_back(sites.row(s).transpose());
    int inserted = 0;
    const double least = std::pow(min_scale * smallest_radius(), 2);
    for (size_t c = 0; c < far.size() && c < 200 && inserted < wanted; ++c) {
      progress_.check();
      if (-far[c].first < least) break;
      const int source = kind >= 0 ? kind : int(std::min_element(counts.begin(), counts.end()) - counts.begin());
      Tile tile;
      tile.source = source;
      place(tile, samples_.row(far[c].second).transpose(), random_.uniform() * 2 * M_PI);
      std::vector<Eigen::Vector3d> near;
      const double reach = 2.5 * max_scale * footprints_[size_t(source)].radius;
      for (const Eigen::Vector3d& q : obstacles)
        if ((q - tile.anchor).squaredNorm() < reach * reach) near.push_back(q);
      for (const Eigen::Vector3d& q : boundary_points_)
        if ((q - tile.anchor).squaredNorm() < reach * reach) near.push_back(q);
      const Move move = best_move(source, tile, chart(tile, near));
      if (move.scale < min_scale) continue;
      place(tile, tile.anchor + move.offset.x() * tile.axis + move.offset.y() * tile.normal.cross(tile.axis),
            move.turn, true);
      // Outline sites are sparse: start a little smaller, the next fits grow the tile into its region.
      tile.scale = 0.9 * std::min(move.scale, max_scale);
      tile.fitted = move.scale;
      tiles.push_back(tile);
      counts[size_t(source)] += 1;
      for (const Eigen::Vector3d& q : sites_of(tile)) obstacles.push_back(q);
      ++inserted;
    }
    return inserted;
  }

  // Moves the tile with the least room to the surface sample farthest from every site, when it
  // fits larger there.
  void relocate_tightest(std::vector<Tile>& tiles, double max_scale) {
    if (tiles.size() < 2) return;
    const size_t worst = size_t(std::min_element(tiles.begin(), tiles.end(), [](const Tile& a, const Tile& b) {
                                  return a.fitted < b.fitted;
                                }) - tiles.begin());
    std::vector<Tile> trial(tiles);
    trial.erase(trial.begin() + long(worst));
    if (insert(trial, tiles[worst].fitted * 1.01, max_scale, 1, tiles[worst].source) == 1) tiles = std::move(trial);
  }

  // Grows every tile against its neighbours' placed outlines, one after another (so that each sees
  // the others' latest placement): it moves, turns and grows, within max_scale, to where its exact
  // largest scale among them (star_fit.h) is largest. A tile's outline lies in its tangent plane,
  // so when it keeps clear of the projections of its neighbours' outlines on that plane it keeps
  // clear of them in space; each change is checked so at the tile's new place, hence every pair is
  // apart as seen by the one of the two that changed last. First, each tile shrinks to what its
  // neighbours leave it, then `sweeps` growth sweeps follow. With `as_many_as_fit` (no count), tiles
  // may take another kind, those below min_scale go, and new tiles are inserted into the holes.
  void compact(std::vector<Tile>& tiles, double min_scale, double max_scale, int sweeps, bool as_many_as_fit) {
    if (!as_many_as_fit) {
      const double factor = common_shrink(tiles);
      for (Tile& tile : tiles) tile.scale *= factor;
    }
    for (size_t t = 0; t < tiles.size(); ++t) {
      progress_.check();
      const double exact = exact_scale(tiles, t, tiles[t], tiles[t].source, tiles[t].scale, Move{});
      tiles[t].scale = std::min(tiles[t].scale, exact);
    }
    bool holes_take_tiles = true;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      for (size_t k = 0; k < tiles.size(); ++k) {
        progress_.check();
        // Forward and backward in turn, so that no side of a tile is always the first to grow.
        grow(tiles, sweep % 2 ? tiles.size() - 1 - k : k, min_scale, max_scale, as_many_as_fit);
      }
      // Tiles that have not grown back to min_scale leave their room to the others.
      if (as_many_as_fit && sweep > 0) {
        const size_t before = tiles.size();
        tiles.erase(std::remove_if(tiles.begin(), tiles.end(), [&](const Tile& x) { return x.scale < min_scale; }),
                    tiles.end());
        // Once the holes take no tile, growth rarely opens one: only a removed tile's room is new.
        if (holes_take_tiles || tiles.size() < before) holes_take_tiles = insert_exact(tiles, min_scale, max_scale) > 0;
      }
    }
  }

  // The largest factor, at most 1, by which all tiles can shrink together so that each keeps clear of
  // the others (a bisection). Tiles that share one unit shrink so: one after another, the first
  // would give way to its neighbours at their full size, down to nothing where a tall neighbour
  // leans over its centre on a curved surface, and take the common unit down with it.
  double common_shrink(const std::vector<Tile>& tiles) const {
    const auto clear_at = [&](double factor) {
      std::vector<Tile> shrunk(tiles);
      for (Tile& tile : shrunk) tile.scale *= factor;
      std::vector<char> clear(tiles.size(), 1);
      tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 4), [&](const tbb::blocked_range<size_t>& range) {
        for (size_t t = range.begin(); t < range.end(); ++t) {
          progress_.check();
          const Tile& tile = shrunk[t];
          clear[t] = exact_scale(shrunk, t, tile, tile.source, tile.scale, Move{}) >= tile.scale;
        }
      });
      return std::all_of(clear.begin(), clear.end(), [](char c) { return c != 0; });
    };
    if (clear_at(1)) return 1;
    double low = 0, high = 1;
    for (int step = 0; step < 30; ++step) {
      const double mid = 0.5 * (low + high);
      (clear_at(mid) ? low : high) = mid;
    }
    return low;
  }

  // Moves tile t where its exact scale among its neighbours is largest, when its checked scale
  // there is no smaller than its own; or, with `any_kind`, gives it the kind and place that cover
  // most, when that is another kind that covers more than it does, at min_scale at least.
  void grow(std::vector<Tile>& tiles, size_t t, double min_scale, double max_scale, bool any_kind) {
    Tile& tile = tiles[t];
    const auto covered = [&](int kind, double scale) {
      return std::pow(std::min(scale, max_scale), 2) * footprints_[size_t(kind)].area;
    };
    double here = 0;
    const Move own = compaction_move(tiles, t, tile, tile.source, max_scale, &here);
    int best_kind = -1;
    Move best;
    for (int kind = 0; kind < int(footprints_.size()) && any_kind; ++kind) {
      if (kind == tile.source) continue;
      const Move move = compaction_move(tiles, t, tile, kind, max_scale);
      if (move.scale >= min_scale && (best_kind < 0 || covered(kind, move.scale) > covered(best_kind, best.scale)))
        best_kind = kind, best = move;
    }
    const double current = covered(tile.source, tile.scale);
    if (best_kind >= 0 && covered(best_kind, best.scale) > std::max(current, covered(tile.source, own.scale)) * (1 + 1e-3)) {
      const Tile other = moved(tiles, t, tile, best_kind, best, max_scale);
      if (other.scale >= min_scale && covered(best_kind, other.scale) > current * (1 + 1e-3)) {
        tile = other;
        return;
      }
    }
    if (!(own.scale > here * (1 + 1e-9))) return;
    const Tile same = moved(tiles, t, tile, tile.source, own, max_scale);
    if (same.scale >= tile.scale && same.fitted > here) tile = same;
  }

  // The move of a tile of kind `kind` at `tile`'s place to where its exact scale among the tiles
  // other than `self` is largest: a pattern search, then linear-programming steps; `here`, when
  // given, receives the exact scale where it is.
  Move compaction_move(const std::vector<Tile>& tiles, size_t self, const Tile& tile, int kind, double max_scale,
                       double* here = nullptr) const {
    const double reach = kCompactionReach * footprints_[size_t(kind)].radius * max_scale;
    const std::vector<Obstacle> obstacles = neighbour_obstacles(tiles, self, tile, kind, max_scale, reach);
    const std::vector<Eigen::Vector2d>& star = footprints_[size_t(kind)].star;
    const auto scale_of = [&](const Move& move) {
      if (move.offset.norm() > reach) return 0.0;
      return std::min(star_scale(star, move.offset, move.turn, obstacles), kUnboundedScale * max_scale);
    };
    if (here) *here = scale_of(Move{});
    return separated(kind, tile, search(kind, tile, scale_of), obstacles, scale_of);
  }

  // The tile of kind `kind` moved by `move`, at the exact scale (up to max_scale) that the tiles
  // other than `self` leave it there.
  Tile moved(const std::vector<Tile>& tiles, size_t self, const Tile& tile, int kind, const Move& move,
             double max_scale) const {
    Tile out = tile;
    out.source = kind;
    place(out, tile.anchor + move.offset.x() * tile.axis + move.offset.y() * tile.normal.cross(tile.axis), move.turn,
          true);
    out.fitted = exact_scale(tiles, self, out, kind, max_scale, Move{});
    out.scale = std::min(out.fitted, max_scale);
    return out;
  }

  // From the pattern search's move, linear-programming steps (star_fit.h's separated_growth) while
  // they allow a larger exact scale: where the tile touches several neighbours, the pattern
  // search's axis moves all shrink it, while a joint move of centre, turn and scale may not.
  template <typename ScaleOf>
  Move separated(int source, const Tile& tile, Move move, const std::vector<Obstacle>& obstacles,
                 const ScaleOf& scale_of) const {
    const TileFootprint& footprint = footprints_[size_t(source)];
    for (int step = 0; step < kSeparatedSteps; ++step) {
      PolygonPlacement from;
      from.centre = move.offset;
      from.turn = move.turn;
      from.scale = move.scale;
      const auto next = separated_growth(footprint.star, from, obstacles, kSeparatedGrowth * from.scale,
                                         kSeparatedShift * from.scale * footprint.radius,
                                         tile.aligned ? 0.0 : kSeparatedTurn);
      if (!next) break;
      Move candidate{next->centre, next->turn, 0};
      candidate.scale = scale_of(candidate);
      if (!(candidate.scale > move.scale * (1 + 1e-9))) break;
      move = candidate;
    }
    return move;
  }

  // Inserts tiles into the holes between the placed ones: at the surface samples that no tile
  // covers, farthest from every placed outline first, each kind is started at several turns and
  // grown there among the placed tiles (checked exactly); the one that covers most is kept when it
  // reaches min_scale; returns how many. Samples inside a placed tile are no holes, though their
  // distance to the outlines is as large as a hole's.
  int insert_exact(std::vector<Tile>& tiles, double min_scale, double max_scale) {
    if (tiles.empty()) return 0;
    Points outlines(Eigen::Index(tiles.size()) * kOutlineSites, 3), anchors(Eigen::Index(tiles.size()), 3);
    for (size_t t = 0; t < tiles.size(); ++t) {
      const std::vector<Eigen::Vector3d> points =
          outline_points(tiles[t], footprints_[size_t(tiles[t].source)].outline_samples(kOutlineSites));
      for (int k = 0; k < kOutlineSites; ++k)
        outlines.row(Eigen::Index(t) * kOutlineSites + k) = points[size_t(k)].transpose();
      anchors.row(Eigen::Index(t)) = tiles[t].anchor.transpose();
    }
    const PointIndex<3> near_anchor(anchors);
    const size_t placed = tiles.size();
    const auto covered = [&](const Eigen::Vector3d& p) {
      uint32_t nearest[kCoveringTiles];
      double squared[kCoveringTiles];
      const int found = near_anchor.nearest(p.data(), kCoveringTiles, nearest, squared);
      for (int k = 0; k < found; ++k)
        if (covers(tiles[nearest[k]], p)) return true;
      for (size_t t = placed; t < tiles.size(); ++t)
        if (covers(tiles[t], p)) return true;
      return false;
    };
    const std::vector<std::pair<double, Eigen::Index>> far = farthest_samples(outlines);
    const double least = std::pow(0.5 * min_scale * smallest_radius(), 2);
    // A hole where no tile fits is tried once, not at each of its samples.
    std::vector<Eigen::Vector3d> failed;
    const auto near_failed = [&](const Eigen::Vector3d& p) {
      for (const Eigen::Vector3d& q : failed)
        if ((q - p).squaredNorm() < least) return true;
      return false;
    };
    size_t tried = 0;
    int inserted = 0;
    for (size_t c = 0; c < far.size() && tried < kInsertionCandidates && -far[c].first >= least; ++c) {
      progress_.check();
      const Eigen::Vector3d at = samples_.row(far[c].second).transpose();
      if (covered(at) || near_failed(at)) continue;
      ++tried;
      const double turn = random_.uniform() * 2 * M_PI;
      Tile best;
      double best_area = 0;
      for (int kind = 0; kind < int(footprints_.size()); ++kind)
        for (int k = 0; k < kInsertionTurns; ++k) {
          Tile start;
          place(start, at, turn + 2 * M_PI * k / kInsertionTurns);
          const Move move = compaction_move(tiles, tiles.size(), start, kind, max_scale);
          if (move.scale < min_scale) continue;
          const Tile tile = moved(tiles, tiles.size(), start, kind, move, max_scale);
          const double area = tile.scale * tile.scale * footprints_[size_t(kind)].area;
          if (tile.scale >= min_scale && area > best_area) best = tile, best_area = area;
        }
      if (best_area > 0) tiles.push_back(best), ++inserted;
      else failed.push_back(at);
    }
    return inserted;
  }

  // Whether p lies on the tile: over its outline, in its tangent plane, and nearer to that plane
  // than the tile's size.
  bool covers(const Tile& tile, const Eigen::Vector3d& p) const {
    const TileFootprint& footprint = footprints_[size_t(tile.source)];
    if (!(tile.scale > 0) || std::abs((p - tile.anchor).dot(tile.normal)) > footprint.radius * tile.scale) return false;
    return inside(footprint.outline, chart(tile, {p}).front() / tile.scale);
  }

  PackResult result(const std::vector<Tile>& tiles, double unit) const {
    PackResult result;
    for (const Tile& t : tiles) result.instances.push_back(instance(t));
    result.scale = unit;
    result.coverage = covered_area(tiles) / area();
    return result;
  }

  PackInstance instance(const Tile& tile) const {
    const TileFootprint& footprint = footprints_[size_t(tile.source)];
    Eigen::Matrix3d frame;
    frame << tile.axis, tile.normal.cross(tile.axis), tile.normal;
    PackInstance out;
    out.source = tile.source;
    out.matrix.topLeftCorner<3, 3>() = tile.scale * frame;
    out.matrix.topRightCorner<3, 1>() =
        tile.anchor - tile.scale * frame * Eigen::Vector3d(footprint.centroid.x(), footprint.centroid.y(), 0);
    return out;
  }

  double covered_area(const std::vector<Tile>& tiles) const {
    double covered = 0;
    for (const Tile& t : tiles) covered += t.scale * t.scale * footprints_[size_t(t.source)].area;
    return covered;
  }

 private:
  double smallest_radius() const {
    double r = std::numeric_limits<double>::infinity();
    for (const TileFootprint& t : footprints_) r = std::min(r, t.radius);
    return r;
  }

  // The surface samples, farthest from every point first, as (−squared distance, sample).
  std::vector<std::pair<double, Eigen::Index>> farthest_samples(const Points& points) const {
    std::vector<std::pair<double, Eigen::Index>> far;
    const PointIndex<3> index(points);
    for (Eigen::Index s = 0; s < samples_.rows(); ++s) {
      uint32_t nearest;
      double squared;
      index.nearest(samples_.row(s).data(), 1, &nearest, &squared);
      far.emplace_back(-squared, s);
    }
    std::sort(far.begin(), far.end());
    return far;
  }

  // Area-weighted random points on the surface, for the start and for finding empty places.
  void sample_surface() {
    std::vector<double> cumulative;
    double total = 0;
    for (Eigen::Index f = 0; f < base_.F.rows(); ++f) {
      const Eigen::Vector3d a = base_.V.row(base_.F(f, 0)), b = base_.V.row(base_.F(f, 1)), c = base_.V.row(base_.F(f, 2));
      total += 0.5 * (b - a).cross(c - a).norm();
      cumulative.push_back(total);
    }
    const double tile_area = std::pow(smallest_radius(), 2);
    const int count = int(std::clamp(40 * total / tile_area, 2000.0, 200000.0));
    samples_.resize(count, 3);
    for (int s = 0; s < count; ++s) {
      const size_t f = size_t(std::lower_bound(cumulative.begin(), cumulative.end(), random_.uniform() * total) -
                              cumulative.begin());
      const size_t face = std::min(f, cumulative.size() - 1);
      double u = random_.uniform(), v = random_.uniform();
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const Eigen::Vector3d a = base_.V.row(base_.F(Eigen::Index(face), 0));
      samples_.row(s) = (a + u * (Eigen::Vector3d(base_.V.row(base_.F(Eigen::Index(face), 1))) - a) +
                         v * (Eigen::Vector3d(base_.V.row(base_.F(Eigen::Index(face), 2))) - a))
                            .transpose();
    }
    for (const auto& [a, b] : boundary_edges_) {
      const Eigen::Vector3d p = base_.V.row(a), q = base_.V.row(b);
      const int steps = std::max(1, int(std::ceil((q - p).norm() / spacing_)));
      for (int k = 0; k <= steps; ++k) boundary_points_.push_back(p + (q - p) * (double(k) / steps));
    }
  }

  // Puts the tile's anchor at the surface point nearest to `point`, turns its axis by `turn`
  // (from the direction field, or from its previous axis carried to the new tangent plane).
  void place(Tile& tile, const Eigen::Vector3d& point, double turn, bool keep_axis = false) const {
    const ClosestPoint::Hit hit = closest_(point);
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) normal += hit.barycentric[k] * vertex_normals_.row(base_.F(hit.facet, k)).transpose();
    if (normal.squaredNorm() == 0) normal = Eigen::Vector3d::UnitZ();
    normal.normalize();
    Eigen::Vector3d axis = keep_axis ? tile.axis : Eigen::Vector3d::UnitX();
    tile.aligned = false;
    if (directions_.rows() > 0) {
      // A line field's directions have no sign: each corner's is taken on the side of the first's.
      const Eigen::Vector3d first = directions_.row(base_.F(hit.facet, 0)).transpose();
      Eigen::Vector3d field = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d d = directions_.row(base_.F(hit.facet, k)).transpose();
        field += hit.barycentric[k] * (line_field_ && d.dot(first) < 0 ? -d : d);
      }
      if ((field - field.dot(normal) * normal).squaredNorm() > 1e-24) axis = field, tile.aligned = true;
    }
    axis -= axis.dot(normal) * normal;
    if (axis.squaredNorm() < 1e-12) axis = normal.unitOrthogonal();
    axis.normalize();
    const Eigen::Vector3d side = normal.cross(axis);
    tile.anchor = hit.point;
    tile.normal = normal;
    tile.axis = std::cos(turn) * axis + std::sin(turn) * side;
  }

  // Points projected on the tile's tangent plane, in (axis, normal × axis) coordinates around the
  // anchor; points behind the surface's other side are kept too (conservative).
  std::vector<Eigen::Vector2d> chart(const Tile& tile, const std::vector<Eigen::Vector3d>& points) const {
    const Eigen::Vector3d side = tile.normal.cross(tile.axis);
    std::vector<Eigen::Vector2d> local;
    local.reserve(points.size());
    for (const Eigen::Vector3d& p : points) local.emplace_back((p - tile.anchor).dot(tile.axis), (p - tile.anchor).dot(side));
    return local;
  }

  // The largest scale of footprint `source` moved by `move` among the chart's points.
  double scale_at(int source, const Move& move, const std::vector<Eigen::Vector2d>& points) const {
    const TileFootprint& footprint = footprints_[size_t(source)];
    double scale = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& q : points) {
      const Eigen::Vector2d d = q - move.offset;
      const double reach = d.norm() - 0.5 * options_.gap;
      if (reach <= 0) return 0;
      scale = std::min(scale, reach / footprint.envelope_at(std::atan2(d.y(), d.x()) - move.turn));
    }
    return std::isfinite(scale) ? scale : 0;
  }

  // Pattern search over the offset and, for a tile the direction field does not align, the turn,
  // from where the tile is, for the largest scale among the chart's points.
  Move best_move(int source, const Tile& tile, const std::vector<Eigen::Vector2d>& points) const {
    return search(source, tile, [&](const Move& move) { return scale_at(source, move, points); });
  }

  // Pattern search for the move with the largest `scale_of(move)` from where the tile is.
  template <typename ScaleOf>
  Move search(int source, const Tile& tile, const ScaleOf& scale_of) const {
    Move best;
    best.scale = scale_of(best);
    const double size = footprints_[size_t(source)].radius * std::max(best.scale, options_.min_scale * 0.25);
    double step = 0.2 * size, turn_step = 0.2;
    const bool turns = !tile.aligned;
    for (int evaluations = 0; evaluations < kSearchEvaluations && step > 1e-4 * size;) {
      bool improved = false;
      const Move candidates[6] = {
          {best.offset + Eigen::Vector2d(step, 0), best.turn, 0}, {best.offset - Eigen::Vector2d(step, 0), best.turn, 0},
          {best.offset + Eigen::Vector2d(0, step), best.turn, 0}, {best.offset - Eigen::Vector2d(0, step), best.turn, 0},
          {best.offset, best.turn + turn_step, 0},                {best.offset, best.turn - turn_step, 0}};
      for (int c = 0; c < (turns ? 6 : 4); ++c) {
        Move candidate = candidates[c];
        candidate.scale = scale_of(candidate);
        ++evaluations;
        if (candidate.scale > best.scale * (1 + 1e-9)) best = candidate, improved = true;
      }
      if (!improved) step *= 0.5, turn_step *= 0.5;
    }
    return best;
  }

  // The footprint points placed on the tile's tangent plane, raised by `height` along its normal.
  std::vector<Eigen::Vector3d> outline_points(const Tile& tile, const std::vector<Eigen::Vector2d>& points,
                                              double height = 0) const {
    const Eigen::Vector3d side = tile.normal.cross(tile.axis);
    std::vector<Eigen::Vector3d> placed;
    for (const Eigen::Vector2d& p : points)
      placed.push_back(tile.anchor + tile.scale * (p.x() * tile.axis + p.y() * side + height * tile.normal));
    return placed;
  }

  // The outlines of the tiles other than `self` that a tile of kind `source` at `at`, up to scale
  // `cap` and moved by up to `reach`, might meet (by their bounding spheres), and the surface's
  // boundary edges, projected on its tangent plane and grown by the gap (half of it at the
  // boundary). Open obstacles (boundary edges, corner paths) bound nothing inside: a tile whose
  // centre lies closer to one than the relief's height would not reach min_scale anyway.
  std::vector<Obstacle> neighbour_obstacles(const std::vector<Tile>& tiles, size_t self, const Tile& at, int source,
                                            double cap, double reach) const {
    const double own = footprints_[size_t(source)].bound * cap + reach + options_.gap;
    std::vector<Obstacle> neighbours, corners, boundary;
    for (size_t j = 0; j < tiles.size(); ++j) {
      if (j == self) continue;
      const double extent = own + footprints_[size_t(tiles[j].source)].bound * tiles[j].scale;
      if ((tiles[j].anchor - at.anchor).squaredNorm() >= extent * extent) continue;
      // A tile with relief spans its outline swept from its lowest to its highest level: the
      // outlines at both levels and the paths of their corners bound that (their convex hull, for
      // a convex outline).
      const TileFootprint& footprint = footprints_[size_t(tiles[j].source)];
      Obstacle low, high;
      low.points = chart(at, outline_points(tiles[j], footprint.outline, footprint.low));
      if (footprint.high > footprint.low) {
        high.points = chart(at, outline_points(tiles[j], footprint.outline, footprint.high));
        if (footprint.convex) {
          low.points.insert(low.points.end(), high.points.begin(), high.points.end());
          low.points = convex_hull(low.points);
        } else {
          for (size_t k = 0; k < low.points.size(); ++k) corners.push_back(Obstacle{{low.points[k], high.points[k]}, false});
          neighbours.push_back(std::move(high));
        }
      }
      neighbours.push_back(std::move(low));
    }
    for (const auto& [a, b] : boundary_edges_) {
      const Eigen::Vector3d p = base_.V.row(a), q = base_.V.row(b);
      if (std::min((p - at.anchor).norm(), (q - at.anchor).norm()) >= own + (q - p).norm()) continue;
      Obstacle o;
      o.points = chart(at, {p, q});
      o.closed = false;
      boundary.push_back(std::move(o));
    }
    if (options_.gap > 0) {
      neighbours = grown(neighbours, options_.gap);
      corners = grown(corners, options_.gap);
      boundary = grown(boundary, 0.5 * options_.gap);
    }
    neighbours.insert(neighbours.end(), corners.begin(), corners.end());
    neighbours.insert(neighbours.end(), boundary.begin(), boundary.end());
    return neighbours;
  }

  // The exact largest scale of a tile of kind `source` placed as `at` and moved by `move`, among
  // the tiles other than `self` (up to `cap`: farther tiles are left out).
  double exact_scale(const std::vector<Tile>& tiles, size_t self, const Tile& at, int source, double cap,
                     const Move& move) const {
    const std::vector<Obstacle> obstacles = neighbour_obstacles(tiles, self, at, source, cap, move.offset.norm());
    return star_scale(footprints_[size_t(source)].star, move.offset, move.turn, obstacles);
  }

  std::vector<Eigen::Vector3d> sites_of(const Tile& tile) const {
    const TileFootprint& footprint = footprints_[size_t(tile.source)];
    const Eigen::Vector3d side = tile.normal.cross(tile.axis);
    std::vector<Eigen::Vector3d> sites{tile.anchor};
    for (const Eigen::Vector2d& p : footprint.outline_samples(kOutlineSites))
      sites.push_back(closest_(tile.anchor + tile.scale * (p.x() * tile.axis + p.y() * side)).point);
    return sites;
  }

  Points outline_sites(const std::vector<Tile>& tiles) const {
    Points sites(Eigen::Index(tiles.size()) * (kOutlineSites + 1), 3);
    for (size_t t = 0; t < tiles.size(); ++t) {
      const auto tile_sites = sites_of(tiles[t]);
      for (size_t k = 0; k < tile_sites.size(); ++k)
        sites.row(Eigen::Index(t * (kOutlineSites + 1) + k)) = tile_sites[k].transpose();
    }
    return sites;
  }

  // Per tile, points along the boundary of its region in the restricted Voronoi diagram of all
  // tiles' sites: bisector edges with other tiles' sites, and the surface's boundary edges.
  std::vector<std::vector<Eigen::Vector3d>> region_boundaries(const std::vector<Tile>& tiles) {
    const Points sites = outline_sites(tiles);
    rvd_.set_seeds(sites);
    const auto label = [](int seed) { return seed / (kOutlineSites + 1); };
    std::vector<std::vector<std::pair<int, Eigen::Vector3d>>> per_block(size_t(rvd_.blocks()));
    rvd_.for_each_polygon(
        [&](int block, int f, int seed, const RestrictedPolygon& polygon) {
          const int own = label(seed);
          for (int k = 0; k < polygon.size; ++k) {
            const auto& a = polygon.vertices[k];
            const auto& b = polygon.vertices[(k + 1) % polygon.size];
            if (a.edge < 0 || label(a.edge) == own) continue;
            const Eigen::Vector3d p = rvd_.point(f, a.u, a.v), q = rvd_.point(f, b.u, b.v);
            const double spacing = spacing_ * std::max(tiles[size_t(own)].scale, 1e-3);
            const int steps = std::max(1, int(std::ceil((q - p).norm() / spacing)));
            for (int s = 0; s < steps; ++s) per_block[size_t(block)].emplace_back(own, p + (q - p) * (double(s) / steps));
          }
        },
        progress_);
    std::vector<std::vector<Eigen::Vector3d>> boundaries(tiles.size());
    for (const auto& records : per_block)
      for (const auto& [own, point] : records) boundaries[size_t(own)].push_back(point);
    if (!boundary_points_.empty()) {
      const PointIndex<3> index(sites);
      for (const Eigen::Vector3d& p : boundary_points_) boundaries[size_t(label(index.nearest(p.data())))].push_back(p);
    }
    return boundaries;
  }

  const Mesh& base_;
  const std::vector<TileFootprint>& footprints_;
  const SurfacePackingOptions& options_;
  Progress& progress_;
  Random random_;
  ClosestPoint closest_;
  RestrictedVoronoiDiagram<3> rvd_;
  Eigen::MatrixXd vertex_normals_;
  Eigen::MatrixXd directions_;  // empty, or one per base vertex
  bool line_field_ = false;     // directions_ are lines (no sign), as principal directions are
  std::vector<std::pair<int, int>> boundary_edges_;
  std::vector<Eigen::Vector3d> boundary_points_;
  std::vector<std::vector<Eigen::Vector3d>> boundaries_;
  Points samples_;
  double area_ = 0, spacing_ = 0;  // spacing of boundary points for a tile of scale 1
};

}  // namespace

PackResult pack_on_surface(const Mesh& base, const std::vector<Mesh>& tiles, const SurfacePackingOptions& options,
                           Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (tiles.empty()) throw InputError("no tiles to pack");
  if (options.count < 0) throw InputError("count must be >= 0, got " + std::to_string(options.count));
  if (!(options.gap >= 0) || !std::isfinite(options.gap))
    throw InputError("gap must be a finite number >= 0, got " + std::to_string(options.gap));
  if (!(options.min_scale > 0 && options.min_scale <= options.max_scale && std::isfinite(options.max_scale)))
    throw InputError("the scale range must satisfy 0 < min <= max, got " + std::to_string(options.min_scale) + " " +
                     std::to_string(options.max_scale));
  if (options.iterations < 1) throw InputError("iterations must be >= 1, got " + std::to_string(options.iterations));
  validate_mesh(base);
  if (options.directions.size() != 0 && (options.directions.rows() != base.V.rows() || options.directions.cols() != 3 ||
                                         !options.directions.allFinite()))
    throw InputError("directions must be finite, one 3D vector per base vertex");
  std::vector<TileFootprint> footprints;
  for (size_t k = 0; k < tiles.size(); ++k) {
    const std::string name = "tile " + std::to_string(k);
    try {
      validate_mesh(tiles[k]);
    } catch (const InputError& e) {
      throw InputError(name + ": " + e.what());
    }
    footprints.push_back(tile_footprint(tiles[k], name.c_str()));
  }

  return with_threads(options.threads, [&] {
    SurfacePacker packer(base, footprints, options, progress);
    double mean_area = 0, smallest_area = std::numeric_limits<double>::infinity();
    for (const TileFootprint& f : footprints) {
      mean_area += f.area / double(footprints.size());
      smallest_area = std::min(smallest_area, f.area);
    }
    if (!(packer.area() > 0)) throw InputError("the base surface has no area");
    const bool counted = options.count > 0;
    if (!counted && smallest_area * options.min_scale * options.min_scale > packer.area())
      throw InputError("the tiles are larger than the surface: the smallest covers " +
                       std::to_string(smallest_area * options.min_scale * options.min_scale) +
                       " at the smallest scale, the surface " + std::to_string(packer.area()));
    const double mid = 0.5 * (options.min_scale + options.max_scale);
    // With a count the tiles' sizes are relative to a unit that the fits grow; without, absolute.
    const int count = counted ? options.count : std::max(1, int(kStartCoverage * packer.area() / (mean_area * mid * mid)));
    double unit = counted ? std::sqrt(0.3 * packer.area() / (count * mean_area)) / mid : 1.0;
    std::vector<Tile> placed = packer.initial_tiles(count, 0.5 * options.min_scale * unit);
    int iterations = 0;
    for (int it = 0; it < options.iterations; ++it, ++iterations) {
      progress.report(double(it) / options.iterations);
      const bool last_rounds = it >= options.iterations - 5;
      packer.fit(placed, options.max_scale * unit);
      if (counted) {
        // The largest unit at which every tile still reaches the smallest factor.
        double tightest = std::numeric_limits<double>::infinity();
        for (const Tile& t : placed) tightest = std::min(tightest, t.fitted);
        unit = tightest / options.min_scale;
        for (Tile& t : placed) t.scale = std::min(t.fitted, options.max_scale * unit);
        if (!last_rounds && it % 5 == 4) packer.relocate_tightest(placed, options.max_scale * unit);
      } else {
        if (it >= options.iterations / 4) {
          if (it % 3 == 0) packer.choose_kinds(placed, options.min_scale, options.max_scale);
          packer.replace_or_remove(placed, options.min_scale, options.max_scale, std::max<size_t>(1, placed.size() / 20));
        }
        if (!last_rounds && it % 3 == 2)
          packer.insert(placed, options.min_scale, options.max_scale, std::max(1, int(placed.size()) / 10));
      }
      if (options.on_layout) options.on_layout(packer.result(placed, unit));
    }
    // A last partition and fit, so that every tile is checked against the final regions.
    packer.fit(placed, options.max_scale * unit);
    ++iterations;
    if (counted) {
      double tightest = std::numeric_limits<double>::infinity();
      for (const Tile& t : placed) tightest = std::min(tightest, t.fitted);
      unit = std::min(unit, tightest / options.min_scale);
      for (Tile& t : placed) t.scale = std::min(t.fitted, options.max_scale * unit);
      packer.compact(placed, options.min_scale * unit, options.max_scale * unit, kCompactionSweeps, false);
      double smallest = std::numeric_limits<double>::infinity();
      for (const Tile& t : placed) smallest = std::min(smallest, t.scale);
      unit = std::min(unit, smallest / options.min_scale);
      for (Tile& t : placed) t.scale = std::min(t.scale, options.max_scale * unit);
    } else {
      // Tiles that their regions hold below min_scale may still reach it among their neighbours'
      // outlines: compaction removes those that do not.
      packer.replace_or_remove(placed, options.min_scale, options.max_scale, 0);
      for (Tile& t : placed) t.scale = std::min(t.fitted, options.max_scale);
      packer.compact(placed, options.min_scale, options.max_scale, kCompactionSweeps, true);
      placed.erase(std::remove_if(placed.begin(), placed.end(), [&](const Tile& t) { return t.scale < options.min_scale; }),
                   placed.end());
    }
    if (placed.empty() || !(unit > 0))
      throw InputError("no tile fits on the surface" +
                       std::string(options.gap > 0 ? " with a gap of " + std::to_string(options.gap) : ""));
    progress.report(1.0);
    PackResult result = packer.result(placed, unit);
    result.iterations = iterations;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  });
}

}  // namespace tessa
