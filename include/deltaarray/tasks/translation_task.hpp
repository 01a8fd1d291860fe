#pragma once
/// @file
/// Translation tasks (paper Sec. VI): move the object from a start to a goal on the array.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/pose_path.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/sim/object.hpp"

namespace deltaarray {

/// One translation task: start and goal of the object's centre (world x, y, m).
struct TranslationTask {
  Vec2 start = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  std::uint64_t seed = 0;  ///< seed of anything random inside this task (defects, noise)
};

/// Where starts and goals may lie: the array's bounds shrunk by a margin, so that an object
/// of the given half-size stays over the array.
class TaskRegion {
 public:
  /// @param grid the array.
  /// @param margin inset from the array's bounds, m (>= 0; e.g. the object's half-side).
  /// @throws invalid_argument if the margin is negative or leaves no region.
  template <typename Grid>
  TaskRegion(const Grid& grid, double margin) {
    assertGridTopology<Grid>();
    checkNonNegative(margin, "TaskRegion", "margin (m)");
    box_ = grid.bounds();
    box_.min().array() += margin;
    box_.max().array() -= margin;
    DELTAARRAY_CHECK(!box_.isEmpty() && (box_.max() - box_.min()).minCoeff() > 0.0,
                     "TaskRegion: margin " << margin << " m leaves no room on an array of "
                                           << grid.bounds().sizes().transpose() << " m");
  }

  const Box2& box() const { return box_; }
  bool contains(const Vec2& p) const { return box_.contains(p); }

  /// A point drawn uniformly from the region.
  Vec2 sample(Rng& rng) const {
    return {rng.uniform(box_.min().x(), box_.max().x()),
            rng.uniform(box_.min().y(), box_.max().y())};
  }

 private:
  Box2 box_;
};

/// @p n tasks with start and goal drawn independently and uniformly from @p region, each at
/// least @p minDistance apart (m), with per-task seeds derived from @p seed.
/// @throws invalid_argument for n < 0 or a negative or unreachable minDistance.
inline std::vector<TranslationTask> sampleTasks(const TaskRegion& region, int n, std::uint64_t seed,
                                                double minDistance = 0.0) {
  DELTAARRAY_CHECK(n >= 0, "sampleTasks: n must be >= 0, got " << n);
  checkNonNegative(minDistance, "sampleTasks", "minDistance (m)");
  DELTAARRAY_CHECK(
      minDistance < 0.9 * region.box().sizes().norm(),
      "sampleTasks: minDistance " << minDistance << " m is too large for the task region");
  std::vector<TranslationTask> tasks(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    Rng rng(Rng::derive(seed, static_cast<std::uint64_t>(k)));
    TranslationTask& t = tasks[static_cast<std::size_t>(k)];
    do {
      t.start = region.sample(rng);
      t.goal = region.sample(rng);
    } while ((t.goal - t.start).norm() < minDistance);
    t.seed = rng.bits();
  }
  return tasks;
}

/// Requires @p goal to lie on @p grid. @throws invalid_argument naming @p where otherwise.
template <typename Grid>
void checkOnArray(const Grid& grid, const Vec2& goal, const char* where, const char* what) {
  const Box2 b = grid.bounds();
  DELTAARRAY_CHECK(goal.allFinite() && grid.cellContaining(goal).has_value(),
                   where << ": " << what << " must lie on the array, got (" << goal.x() << ", "
                         << goal.y() << ") m; the array spans (" << b.min().x() << ", "
                         << b.min().y() << ") to (" << b.max().x() << ", " << b.max().y() << ") m");
}

/// Requires the whole footprint of @p object at @p pose to lie on @p grid (its outline,
/// sampled every few millimetres, over cells). @throws invalid_argument naming @p where and
/// @p what, the pose, and the first point of the footprint that is off the array (a pose
/// outside the position range, core/ranges.hpp, by that range).
template <typename Grid>
void checkFootprintOnArray(const Grid& grid, const ObjectSpec& object, const Pose2& pose,
                           const char* where, const char* what) {
  const Box2 b = grid.bounds();
  DELTAARRAY_CHECK(pose.isFinite(), where << ": " << what << " must be a finite pose, got ("
                                          << pose.x << ", " << pose.y << ", " << pose.yaw << ")");
  checkPose(pose, where, what);
  const std::vector<Vec2> outline = object.footprintOutline(pose.position(), pose.yaw);
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const Vec2& a = outline[k];
    const Vec2& c = outline[(k + 1) % outline.size()];
    const int steps = 1 + static_cast<int>((c - a).norm() / 0.002);
    for (int j = 0; j < steps; ++j) {
      const Vec2 p = a + (c - a) * (static_cast<double>(j) / steps);
      DELTAARRAY_CHECK(grid.cellContaining(p).has_value(),
                       where << ": " << what << " must keep the object's whole footprint on the "
                             << "array; at (" << pose.x << ", " << pose.y << ") m, heading "
                             << pose.yaw * 180.0 / kPi << " deg it reaches (" << p.x() << ", "
                             << p.y() << ") m, off the array spanning (" << b.min().x() << ", "
                             << b.min().y() << ") to (" << b.max().x() << ", " << b.max().y()
                             << ") m");
    }
  }
}

/// Requires the whole footprint of @p object to stay on @p grid along @p path: at every
/// waypoint and every 2 mm or 0.02 rad of the interpolated motion between them.
/// @throws invalid_argument naming @p where, as checkFootprintOnArray(), with the time of the
///   first pose that leaves the array.
template <typename Grid>
void checkPathOnArray(const Grid& grid, const ObjectSpec& object, const PosePath& path,
                      const char* where) {
  for (int k = 0; k + 1 < path.size(); ++k) {
    const Pose2 a = path.waypoint(k), b = path.waypoint(k + 1);
    const double turn = std::abs(wrapAngle(b.yaw - a.yaw));
    const int steps =
        1 + static_cast<int>(std::max((b.position() - a.position()).norm() / 0.002, turn / 0.02));
    for (int j = 0; j <= steps; ++j) {
      const double t = path.time(k) + (path.time(k + 1) - path.time(k)) * j / double(steps);
      const std::string what = "the path's pose at t = " + std::to_string(t) + " s";
      checkFootprintOnArray(grid, object, path.pose(t), where, what.c_str());
    }
  }
}

}  // namespace deltaarray
