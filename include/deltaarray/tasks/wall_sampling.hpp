#pragma once
/// @file
/// Walls for hybrid control (paper Sec. VI-B): contiguous lines of raised deltas between the
/// object's start and the attractor centre, drawn by rejection sampling.

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/walls.hpp"
#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/tasks/translation_task.hpp"

namespace deltaarray {

/// A wall: the ideal straight segment and the raised cells along it.
struct Wall {
  Vec2 a = Vec2::Zero(), b = Vec2::Zero();  ///< end points of the ideal segment, m
  std::vector<int> cells;                   ///< contiguous raised deltas, from a to b
  /// Unit normal of the segment pointing from the start's side to the attractor's side.
  Vec2 normal = Vec2::UnitX();
};

/// How walls are drawn.
struct WallSamplingOptions {
  double minHalfLength = 1.5;  ///< half-length of the segment, in spacings
  double maxHalfLength = 3.0;  ///< half-length of the segment, in spacings
  double maxTilt = 0.5;        ///< largest tilt from perpendicular to start -> centre, rad
  double minFraction = 0.35;   ///< where the wall crosses start -> centre: fraction range
  double maxFraction = 0.8;
  /// Reject walls with a cell centre closer than this to the start, m (the paper: "too close
  /// to the start position"; use the object's half-diagonal plus a fingertip radius).
  double startClearance = 0.06;
  int maxTries = 200;
};

/// Draws a wall separating @p start from the attractor centre @p center by rejection sampling
/// (paper Sec. VI-B). Returns nothing when no acceptable wall was found in maxTries draws.
/// @throws invalid_argument for points that are not finite or outside the position range
///   (core/ranges.hpp), or inconsistent options.
template <typename Grid>
std::optional<Wall> sampleWall(const Grid& grid, const Vec2& start, const Vec2& center, Rng& rng,
                               const WallSamplingOptions& o = {}) {
  DELTAARRAY_CHECK(start.allFinite() && center.allFinite(),
                   "sampleWall: start and center must be finite");
  checkPositions(start, "sampleWall", "start (m)");
  checkPositions(center, "sampleWall", "center (m)");
  DELTAARRAY_CHECK(o.minHalfLength > 0 && o.minHalfLength <= o.maxHalfLength &&
                       o.minFraction >= 0 && o.minFraction <= o.maxFraction && o.maxFraction <= 1 &&
                       o.maxTilt >= 0 && o.maxTries >= 1 && std::isfinite(o.startClearance) &&
                       o.startClearance >= 0,
                   "sampleWall: inconsistent WallSamplingOptions");
  const Vec2 d = center - start;
  if (d.norm() < 1e-12) return std::nullopt;
  const Vec2 n = d.normalized();
  for (int attempt = 0; attempt < o.maxTries; ++attempt) {
    const Vec2 p = start + rng.uniform(o.minFraction, o.maxFraction) * d;
    const double tilt = rng.uniform(-o.maxTilt, o.maxTilt);
    const Vec2 normal(std::cos(tilt) * n.x() - std::sin(tilt) * n.y(),
                      std::sin(tilt) * n.x() + std::cos(tilt) * n.y());
    const Vec2 along(-normal.y(), normal.x());
    const double half = rng.uniform(o.minHalfLength, o.maxHalfLength) * grid.spacing();
    Wall w;
    w.a = p - half * along;
    w.b = p + half * along;
    w.normal = normal;
    w.cells = grid.lineOfCells(w.a, w.b);
    if (w.cells.size() < 2) continue;
    bool ok = true;
    for (int c : w.cells) {
      if ((grid.center(c) - start).norm() < o.startClearance) ok = false;
      if ((grid.center(c) - center).norm() < 0.5 * grid.spacing()) ok = false;
    }
    for (std::size_t k = 1; ok && k < w.cells.size(); ++k)
      ok = grid.areNeighbours(w.cells[k - 1], w.cells[k]);  // contiguous
    if (ok) return w;
  }
  return std::nullopt;
}

/// A hybrid-control task (paper Sec. VI-B): where the object starts, the attractor centre, and
/// a wall between them.
struct WallTask {
  Vec2 start = Vec2::Zero();   ///< object centre at the start, m
  Vec2 center = Vec2::Zero();  ///< attractor centre, m
  Wall wall;                   ///< separates start from center (sampleWall)
};

/// Draws a WallTask by rejection sampling: start and centre uniformly from @p region, at least
/// @p minDistance (m) apart, then a wall between them (sampleWall with @p options); up to
/// @p maxTries draws of start and centre, all from @p rng. Returns nothing when none of them
/// gave a wall.
/// @throws invalid_argument for a negative or non-finite minDistance, maxTries < 1, or
///   options sampleWall rejects.
template <typename Grid>
std::optional<WallTask> sampleWallTask(const Grid& grid, const TaskRegion& region, Rng& rng,
                                       double minDistance, const WallSamplingOptions& options = {},
                                       int maxTries = 100) {
  checkNonNegative(minDistance, "sampleWallTask", "minDistance (m)");
  DELTAARRAY_CHECK(maxTries >= 1, "sampleWallTask: maxTries must be >= 1, got " << maxTries);
  for (int attempt = 0; attempt < maxTries; ++attempt) {
    WallTask t;
    t.start = region.sample(rng);
    t.center = region.sample(rng);
    if ((t.center - t.start).norm() < minDistance) continue;
    const std::optional<Wall> wall = sampleWall(grid, t.start, t.center, rng, options);
    if (!wall) continue;
    t.wall = *wall;
    return t;
  }
  return std::nullopt;
}

/// A designed wall that stops the object at @p goal (the paper's continuous variant, placed
/// from the object's size): a straight segment perpendicular to the approach start -> goal,
/// @p standoff (m) beyond the goal (e.g. the object's half-side plus a fingertip radius), of
/// half-length @p halfLength (m), its normal along the approach.
/// @throws invalid_argument for non-finite points, start == goal, a negative or non-finite
///   standoff, a non-positive halfLength, or points or lengths outside the position range
///   (core/ranges.hpp).
template <typename Grid>
Wall stopWall(const Grid& grid, const Vec2& start, const Vec2& goal, double standoff,
              double halfLength) {
  DELTAARRAY_CHECK(start.allFinite() && goal.allFinite() && (goal - start).norm() > 0.0,
                   "stopWall: start and goal must be finite and apart, got ("
                       << start.transpose() << ") and (" << goal.transpose() << ")");
  checkPositions(start, "stopWall", "start (m)");
  checkPositions(goal, "stopWall", "goal (m)");
  checkNonNegative(standoff, "stopWall", "standoff (m)");
  checkPosition(standoff, "stopWall", "standoff (m)");
  checkPositive(halfLength, "stopWall", "halfLength (m)");
  checkPosition(halfLength, "stopWall", "halfLength (m)");
  const Vec2 n = (goal - start).normalized();
  const Vec2 along(-n.y(), n.x());
  const Vec2 wallPoint = goal + standoff * n;
  Wall w;
  w.a = wallPoint - halfLength * along;
  w.b = wallPoint + halfLength * along;
  w.normal = n;
  w.cells = grid.lineOfCells(w.a, w.b);
  return w;
}

/// Whether a raised delta of @p walls (anything with `bool raised(int) const`: a WallMask,
/// a WithWalls field) has its cell centre closer than @p clearance (m) to @p p, where a wall
/// fingertip would touch an object resting there.
template <typename Grid, typename Walls>
bool raisedNear(const Grid& grid, const Walls& walls, const Vec2& p, double clearance) {
  for (int i = 0; i < Grid::kSize; ++i)
    if (walls.raised(i) && (grid.center(i) - p).norm() < clearance) return true;
  return false;
}

/// The raised-delta mask of @p wall. With @p continuous, each wall fingertip is moved within
/// its cell (up to @p reach, m) onto the ideal segment, shifted by @p shift (m) along the
/// wall's normal: the paper's variant that places walls continuously, e.g. using the object's
/// size. Without it, wall fingertips stand at their cell centres.
/// @throws invalid_argument for a non-finite shift or normal, a negative or non-finite reach,
///   wall end points that are not finite or outside the position range (core/ranges.hpp),
///   a wall of zero length, or one that crosses no cell.
template <typename Grid>
WallMask wallMask(const Grid& grid, const Wall& wall, bool continuous = false, double shift = 0.0,
                  double reach = 0.0) {
  checkFinite(shift, "wallMask", "shift (m)");
  checkNonNegative(reach, "wallMask", "reach (m)");
  checkPositions(wall.a, "wallMask", "wall.a (m)");
  checkPositions(wall.b, "wallMask", "wall.b (m)");
  checkAllFinite(wall.normal, "wallMask", "wall.normal");
  DELTAARRAY_CHECK((wall.b - wall.a).norm() > 0.0,
                   "wallMask: the wall segment has zero length, at (" << wall.a.transpose() << ")");
  DELTAARRAY_CHECK(!wall.cells.empty(), "wallMask: the wall from ("
                                            << wall.a.transpose() << ") to (" << wall.b.transpose()
                                            << ") m crosses no cell (off the array)");
  WallMask mask(Grid::kSize);
  const Vec2 along = (wall.b - wall.a).normalized();
  for (int c : wall.cells) {
    Vec2 offset = Vec2::Zero();
    if (continuous) {
      const Vec2 rel = grid.center(c) - wall.a;
      const Vec2 onLine = wall.a + along * rel.dot(along) + shift * wall.normal;
      offset = onLine - grid.center(c);
      const double len = offset.norm();
      if (len > reach && len > 0) offset *= reach / len;
    }
    mask.raise(c, offset);
  }
  return mask;
}

}  // namespace deltaarray
