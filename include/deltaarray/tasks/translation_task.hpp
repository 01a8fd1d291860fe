#pragma once
/// @file
/// Translation tasks (paper Sec. VI): move the object from a start to a goal on the array.

#include <cstdint>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/grid/grid_traits.hpp"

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

}  // namespace deltaarray
