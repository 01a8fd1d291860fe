#pragma once
/// @file
/// Designed walls for hybrid control that hold an object at a goal: tips placed on a wall
/// segment from the cells that can reach it, and the corner fixture, two walls against two
/// adjacent faces of the object, the attractor behind their corner (docs/results.md,
/// "Hybrid walls": why a corner and not one wall across the approach).

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/walls.hpp"
#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/tasks/translation_task.hpp"

namespace deltaarray {

/// How wall fingertips are placed on a segment.
struct WallTipOptions {
  double reach = 0.45;    ///< largest distance of a wall tip from its cell centre, in spacings
  double minGap = 0.013;  ///< smallest distance between two wall tips, m (2 tip radii + 1 mm)

  /// @throws invalid_argument for a reach outside (0, 0.5] or a non-positive minGap.
  void validate(const char* where) const {
    DELTAARRAY_CHECK(
        std::isfinite(reach) && reach > 0.0 && reach <= 0.5,
        where << ": reach must be in (0, 0.5] spacings (a tip stays in its cell), got " << reach);
    checkPositive(minGap, where, "minGap (m)");
  }
};

/// Raises, in @p mask, deltas whose fingertips can stand on the segment @p a -> @p b: every
/// delta whose cell centre lies within options.reach spacings of it, nearest first, its tip
/// moved onto the segment's closest point, skipping one that would stand closer than
/// options.minGap to a tip already on a wall of @p mask. Returns the number raised.
/// @throws invalid_argument for end points that are non-finite, outside the position range
///   (core/ranges.hpp) or equal (a wall of zero length), a
///   mask of the wrong size, bad options, or a segment no delta can reach (off the array).
template <typename Grid>
int raiseWallTips(const Grid& grid, WallMask& mask, const Vec2& a, const Vec2& b,
                  const WallTipOptions& options = {}) {
  static_assert(is_grid_topology_v<Grid>, "deltaarray: raiseWallTips needs a Grid type");
  constexpr const char* kWhere = "raiseWallTips";
  checkPositions(a, kWhere, "a (m)");
  checkPositions(b, kWhere, "b (m)");
  options.validate(kWhere);
  DELTAARRAY_CHECK(mask.size() == Grid::kSize,
                   kWhere << ": mask has " << mask.size() << " deltas, grid has " << Grid::kSize);
  const double length = (b - a).norm();
  DELTAARRAY_CHECK(length > 1e-9 * grid.spacing(),
                   kWhere << ": the wall segment has zero length, from (" << a.transpose()
                          << ") to (" << b.transpose() << ")");
  const Vec2 u = (b - a) / length;
  const double reach = options.reach * grid.spacing();
  auto closest = [&](const Vec2& c) { return a + std::clamp((c - a).dot(u), 0.0, length) * u; };
  std::vector<std::pair<double, int>> candidates;
  for (int i = 0; i < Grid::kSize; ++i) {
    const double d = (closest(grid.center(i)) - grid.center(i)).norm();
    if (d <= reach) candidates.emplace_back(d, i);
  }
  DELTAARRAY_CHECK(!candidates.empty(),
                   kWhere << ": no delta can reach the wall from (" << a.transpose() << ") to ("
                          << b.transpose() << ") m within " << options.reach
                          << " spacings of its cell centre (the wall is off the array)");
  std::sort(candidates.begin(), candidates.end());
  int raised = 0;
  for (const auto& [distance, i] : candidates) {
    if (mask.raised(i)) continue;
    const Vec2 tip = closest(grid.center(i));
    bool clear = true;
    for (int j = 0; j < Grid::kSize && clear; ++j)
      if (mask.raised(j) && (grid.center(j) + mask.offset(j) - tip).norm() < options.minGap)
        clear = false;
    if (!clear) continue;
    mask.raise(i, tip - grid.center(i));
    ++raised;
  }
  return raised;
}

/// Whether a raised fingertip of @p mask (sphere of @p tipRadius, m) would touch the
/// footprint of @p object at @p center and @p yaw, grown by @p clearance (m).
template <typename Grid>
bool wallTouchesFootprint(const Grid& grid, const WallMask& mask, const ObjectSpec& object,
                          const Vec2& center, double yaw, double tipRadius, double clearance) {
  for (int i = 0; i < mask.size(); ++i) {
    if (!mask.raised(i)) continue;
    // Positive inside the footprint: a tip within tipRadius + clearance outside it touches.
    const Vec2 tip = grid.center(i) + mask.offset(i);
    if (object.footprintSignedDistance(center, yaw, tip) > -(tipRadius + clearance)) return true;
  }
  return false;
}

/// The corner fixture's settings.
struct CornerWallOptions {
  WallTipOptions tips;       ///< how the wall fingertips are placed
  double clearance = 0.001;  ///< gap between the object at the goal and the wall tips, m
  /// How far each wall runs back from the corner along its face, in the face's half-length
  /// beyond the face's centre (0.8: to 80 % of the way to the face's far end).
  double faceCoverage = 0.8;
  /// The attractor centre behind each wall, in the object's half-extent on that axis.
  double attractorBehind = 1.0;
  int minTips = 2;  ///< tips a wall needs; fewer (near the array's border): no such wall

  /// @throws invalid_argument for any value out of range (see each field).
  void validate() const {
    constexpr const char* kWhere = "CornerWallOptions";
    tips.validate(kWhere);
    checkNonNegative(clearance, kWhere, "clearance (m)");
    checkNonNegative(faceCoverage, kWhere, "faceCoverage");
    checkNonNegative(attractorBehind, kWhere, "attractorBehind");
    DELTAARRAY_CHECK(minTips >= 1, kWhere << ": minTips must be >= 1, got " << minTips);
  }
};

/// A corner fixture: its walls, where the object should stop, and the attractor to use.
struct CornerWalls {
  WallMask mask;                        ///< the raised deltas of both walls
  Vec2 goal = Vec2::Zero();             ///< where the object's centre stops when seated
  Vec2 corner = Vec2::Zero();           ///< the walls' ideal corner point, m
  Vec2 attractorCenter = Vec2::Zero();  ///< the attractor that pushes the object into it, m
  bool wallX = false;  ///< a wall against the object's face along its x axis exists
  bool wallY = false;  ///< a wall against the face along its y axis exists
  /// Both walls stand: the corner fixes position and heading.
  bool complete() const { return wallX && wallY; }
};

namespace detail {

/// Requires @p object to be a cuboid: the corner fixture seats two faces at right angles
/// against its walls. A polygon (ObjectSpec::shaped) or a circle (a disk) has no such pair
/// and is refused by its kind, not taken for its bounding box.
/// @throws invalid_argument naming @p where and the object's kind and footprint otherwise.
inline void checkCornerFixtureObject(const ObjectSpec& object, const char* where) {
  DELTAARRAY_CHECK(object.shape == ObjectShape::kCuboid,
                   where << ": the corner fixture needs a cuboid object (two faces at right "
                            "angles to seat against), got a "
                         << (object.shape == ObjectShape::kPolygon ? "polygon" : "circle") << ": "
                         << object.footprintDescription()
                         << " (corner walls are designed for cuboids only)");
}
template <typename Grid>
CornerWalls designCornerWalls(const Grid& grid, const Vec2& start, const Vec2& goal,
                              const ObjectSpec& object, double yaw, double tipRadius,
                              const CornerWallOptions& options = {}) {
  static_assert(is_grid_topology_v<Grid>, "deltaarray: cornerWalls needs a Grid type");
  constexpr const char* kWhere = "cornerWalls";  // the public name: errors speak of it
  checkPositions(start, kWhere, "start (m)");
  checkPositions(goal, kWhere, "goal (m)");
  checkFinite(yaw, kWhere, "yaw (rad)");
  checkPositive(tipRadius, kWhere, "tipRadius (m)");
  options.validate();
  object.validate();
  checkCornerFixtureObject(object, kWhere);
  DELTAARRAY_CHECK((goal - start).norm() > 0.0,
                   kWhere << ": start and goal must differ, both are (" << goal.transpose() << ")");
  const Vec2 ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  const Vec2 d = goal - start;
  const double sx = d.dot(ex) >= 0.0 ? 1.0 : -1.0, sy = d.dot(ey) >= 0.0 ? 1.0 : -1.0;
  const double hx = 0.5 * object.sizeX, hy = 0.5 * object.sizeY;
  const double wx = hx + tipRadius + options.clearance, wy = hy + tipRadius + options.clearance;
  CornerWalls out;
  out.goal = goal;
  out.corner = goal + sx * wx * ex + sy * wy * ey;
  out.mask = WallMask(Grid::kSize);
  // Each wall separately, so that one the array cannot hold is dropped whole.
  auto build = [&](const Vec2& along, double length) {
    WallMask m(Grid::kSize);
    int n = 0;
    try {
      n = raiseWallTips(grid, m, out.corner, out.corner - length * along, options.tips);
    } catch (const invalid_argument&) {
      n = 0;  // off the array
    }
    return std::make_pair(n, m);
  };
  const auto [nx, mx] = build(sy * ey, wy + options.faceCoverage * hy);  // against the x face
  const auto [ny, my] = build(sx * ex, wx + options.faceCoverage * hx);  // against the y face
  out.wallX = nx >= options.minTips;
  out.wallY = ny >= options.minTips;
  // Merge: the x wall first, then the y wall's tips that keep their distance from it.
  for (int i = 0; i < Grid::kSize; ++i)
    if (out.wallX && mx.raised(i)) out.mask.raise(i, mx.offset(i));
  for (int i = 0; i < Grid::kSize; ++i) {
    if (!out.wallY || !my.raised(i) || out.mask.raised(i)) continue;
    const Vec2 tip = grid.center(i) + my.offset(i);
    bool clear = true;
    for (int j = 0; j < Grid::kSize && clear; ++j)
      if (out.mask.raised(j) &&
          (grid.center(j) + out.mask.offset(j) - tip).norm() < options.tips.minGap)
        clear = false;
    if (clear) out.mask.raise(i, my.offset(i));
  }
  out.attractorCenter = goal;
  if (out.wallX) out.attractorCenter += sx * (wx + options.attractorBehind * hx) * ex;
  if (out.wallY) out.attractorCenter += sy * (wy + options.attractorBehind * hy) * ey;
  return out;
}
}  // namespace detail

/// Checks that no raised fingertip of @p mask (a sphere of @p tipRadius) touches the
/// footprint of @p object at @p center and @p yaw: a wall through the object where it starts
/// would lift it onto the wall.
/// @throws invalid_argument naming @p where, the delta and its distance otherwise.
template <typename Grid>
void checkWallsClear(const Grid& grid, const WallMask& mask, const ObjectSpec& object,
                     const Vec2& center, double yaw, double tipRadius, const char* where) {
  for (int i = 0; i < mask.size(); ++i) {
    if (!mask.raised(i)) continue;
    const Vec2 tip = grid.center(i) + mask.offset(i);
    const double d = -object.footprintSignedDistance(center, yaw, tip);  // > 0 outside
    DELTAARRAY_CHECK(d > tipRadius,
                     where << ": wall delta " << i << " at (" << tip.transpose() << ") m stands "
                           << d * 1e3 << " mm from the object's footprint at ("
                           << center.transpose() << "), within its " << tipRadius * 1e3
                           << " mm fingertip radius: the wall runs through the "
                              "object where it starts");
  }
}

/// Designs the corner fixture that stops @p object (footprint half-extents from its spec) at
/// @p goal with heading @p yaw when pushed from @p start: two walls against the two faces
/// that lead on the way start -> goal, meeting at a corner beyond the goal, the attractor
/// centre behind the corner. Pushed diagonally into a corner, a cuboid slides along one wall
/// into the other and seats against both (measured: docs/results.md). A wall that fewer than
/// options.minTips deltas can reach is left out and the attractor does not pull beyond the
/// goal on its axis.
/// @throws invalid_argument for non-finite input, a start or goal outside the position range
///   (core/ranges.hpp), start == goal, a polygon or circle object (named by its kind), a
///   non-positive tipRadius, bad options, or a wall fingertip that would touch the object
///   where it starts (checkWallsClear).
template <typename Grid>
CornerWalls cornerWalls(const Grid& grid, const Vec2& start, const Vec2& goal,
                        const ObjectSpec& object, double yaw, double tipRadius,
                        const CornerWallOptions& options = {}) {
  CornerWalls w = detail::designCornerWalls(grid, start, goal, object, yaw, tipRadius, options);
  checkWallsClear(grid, w.mask, object, start, yaw, tipRadius, "cornerWalls");
  return w;
}

/// A corner-fixture task for a self-supervised data set: where the object starts and the
/// fixture designed for a stop point drawn uniformly from the region.
struct CornerWallTask {
  Vec2 start = Vec2::Zero();  ///< object centre at the start, m
  CornerWalls walls;          ///< designed for walls.goal
};

/// Draws a CornerWallTask by rejection sampling: start and stop point uniformly from
/// @p region, at least @p minDistance (m) apart, kept when both walls stand and no wall tip
/// comes within @p startClearance (m) of the object's footprint at the start (heading
/// @p yaw). Up to @p maxTries draws, all from @p rng; nothing when none was kept.
/// @throws invalid_argument for a negative or non-finite distance, maxTries < 1, a polygon or
///   circle object (before any draw: detail::checkCornerFixtureObject), or input cornerWalls
///   rejects.
template <typename Grid>
std::optional<CornerWallTask> sampleCornerWallTask(const Grid& grid, const TaskRegion& region,
                                                   Rng& rng, double minDistance,
                                                   const ObjectSpec& object, double yaw,
                                                   double tipRadius, double startClearance,
                                                   const CornerWallOptions& options = {},
                                                   int maxTries = 100) {
  checkNonNegative(minDistance, "sampleCornerWallTask", "minDistance (m)");
  checkNonNegative(startClearance, "sampleCornerWallTask", "startClearance (m)");
  DELTAARRAY_CHECK(maxTries >= 1, "sampleCornerWallTask: maxTries must be >= 1, got " << maxTries);
  // Before any draw: a draw that fails for distance alone would otherwise never reach the
  // design's check, and nothing found would look like bad luck.
  detail::checkCornerFixtureObject(object, "sampleCornerWallTask");
  for (int attempt = 0; attempt < maxTries; ++attempt) {
    CornerWallTask t;
    t.start = region.sample(rng);
    const Vec2 goal = region.sample(rng);
    if ((goal - t.start).norm() < minDistance) continue;
    t.walls = detail::designCornerWalls(grid, t.start, goal, object, yaw, tipRadius, options);
    if (!t.walls.complete()) continue;
    if (wallTouchesFootprint(grid, t.walls.mask, object, t.start, yaw, tipRadius, startClearance))
      continue;
    return t;
  }
  return std::nullopt;
}

/// @p count corner-wall tasks (sampleCornerWallTask), task k drawn from its own generator
/// Rng::derive(@p seed, 100000 + k), so that each task is the same whatever the count.
template <typename Grid>
std::vector<std::optional<CornerWallTask>> sampleCornerWallTasks(
    const Grid& grid, const TaskRegion& region, int count, std::uint64_t seed, double minDistance,
    const ObjectSpec& object, double yaw, double tipRadius, double startClearance,
    const CornerWallOptions& options = {}) {
  DELTAARRAY_CHECK(count >= 0, "sampleCornerWallTasks: count must be >= 0, got " << count);
  std::vector<std::optional<CornerWallTask>> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    Rng rng(Rng::derive(seed, 100000 + static_cast<std::uint64_t>(k)));
    out.push_back(sampleCornerWallTask(grid, region, rng, minDistance, object, yaw, tipRadius,
                                       startClearance, options));
  }
  return out;
}

}  // namespace deltaarray
