#pragma once
/// @file
/// Translation tasks (paper Sec. VI): move the object from a start to a goal on the array.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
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

/// Where starts and goals may lie: the points around which a square of half-side `margin`
/// (Shape::kSquare, the default), or a disc of radius `margin` (Shape::kDisc), lies wholly on
/// the array. A square suits an object of that half-size that keeps its heading (margin = its
/// half-side plus a clearance); a disc one that may turn (margin = its footprintCircumradius()
/// plus a clearance: its footprint at any heading lies in the disc). Not the array's bounding
/// box shrunk by the margin: a hex array's edges zigzag, and the box overhangs them.
///
/// The test is exact: a point is in the region when it lies over a cell and the square or disc
/// meets no edge of the array's outline (the cell edges that no neighbour shares), as a
/// connected shape that contains no point of the outline and whose centre is on the array
/// lies on it.
class TaskRegion {
 public:
  /// Most draws sample() makes before it gives up on a region too thin to hit.
  static constexpr int kMaxDraws = 10000;

  /// What must lie on the array around a point of the region (the class comment).
  enum class Shape {
    kSquare,  ///< the axis-aligned square of half-side margin
    kDisc,    ///< the disc of radius margin
  };

  /// @param grid the array.
  /// @param margin half-side of the square, or radius of the disc, that must lie on the array
  ///   around every point of the region, m (>= 0).
  /// @param shape square or disc.
  /// @throws invalid_argument if the margin is negative or non-finite, or leaves no room in the
  ///   array's bounding box.
  template <typename Grid>
  TaskRegion(const Grid& grid, double margin, Shape shape = Shape::kSquare)
      : margin_(margin), shape_(shape) {
    assertGridTopology<Grid>();
    checkNonNegative(margin, "TaskRegion", "margin (m)");
    box_ = shrunkBounds(grid, margin);
    DELTAARRAY_CHECK(leavesRoom(grid, margin), "TaskRegion: margin "
                                                   << margin << " m leaves no room on an array of "
                                                   << grid.bounds().sizes().transpose() << " m");
    // The outline: a cell's edge is on it when the point just outside its midpoint is off
    // the array (cells tile the plane, so a shared edge has a cell on its other side).
    const double probe = 1e-6 * grid.spacing();
    for (int i = 0; i < Grid::kSize; ++i) {
      const auto poly = grid.cellPolygon(i);
      const auto nv = static_cast<int>(poly.cols());
      for (int k = 0; k < nv; ++k) {
        const Vec2 a = poly.col(k), b = poly.col((k + 1) % nv);
        const Vec2 outward = Vec2(b.y() - a.y(), a.x() - b.x()).normalized();  // CCW cell
        if (!grid.cellContaining(0.5 * (a + b) + probe * outward)) outline_.push_back({a, b});
      }
    }
  }

  /// Whether @p margin (m) leaves room on @p grid's array: the constructor's precondition,
  /// for callers that fall back to something else where it does not.
  template <typename Grid>
  static bool leavesRoom(const Grid& grid, double margin) {
    const Box2 box = shrunkBounds(grid, margin);
    return !box.isEmpty() && (box.max() - box.min()).minCoeff() > 0.0;
  }

  /// The array's bounding box shrunk by the margin: every point of the region lies in it.
  const Box2& box() const { return box_; }
  /// The half-side of the square, or the radius of the disc, kept on the array, m.
  double margin() const { return margin_; }
  /// Square or disc.
  Shape shape() const { return shape_; }

  /// Whether the square or disc of margin() around @p p lies on the array (the class comment);
  /// false for a non-finite p.
  bool contains(const Vec2& p) const {
    if (!p.allFinite() || !box_.contains(p)) return false;
    bool inside = false;  // even-odd crossings of a ray towards +x with the outline
    for (const Edge& e : outline_) {
      if ((e.a.y() > p.y()) != (e.b.y() > p.y()) &&
          p.x() < e.a.x() + (p.y() - e.a.y()) * (e.b.x() - e.a.x()) / (e.b.y() - e.a.y()))
        inside = !inside;
      if (shape_ == Shape::kSquare ? meetsSquare(e, p) : distanceTo(e, p) <= margin_) return false;
    }
    return inside;
  }

  /// A point drawn uniformly from the region: uniform in box() and redrawn (from @p rng) until
  /// contains() holds, so the same stream gives the same point.
  /// @throws invalid_argument when kMaxDraws draws found none (the region is empty or a sliver).
  Vec2 sample(Rng& rng) const {
    Vec2 p;
    int draws = 0;
    do {
      DELTAARRAY_CHECK(
          draws++ < kMaxDraws,
          "TaskRegion::sample: expected a point whose "
              << (shape_ == Shape::kSquare ? "square of half-side " : "disc of radius ") << margin_
              << " m lies on the array, got none in " << kMaxDraws
              << " draws; the margin leaves (almost) no room");
      // x first, then y (as before the region was exact), so a valid first draw is unchanged.
      const double x = rng.uniform(box_.min().x(), box_.max().x());
      const double y = rng.uniform(box_.min().y(), box_.max().y());
      p = Vec2(x, y);
    } while (!contains(p));
    return p;
  }

 private:
  struct Edge {
    Vec2 a, b;
  };
  /// @p grid's bounding box shrunk by @p margin on every side (empty or inverted when it
  /// leaves no room).
  template <typename Grid>
  static Box2 shrunkBounds(const Grid& grid, double margin) {
    Box2 box = grid.bounds();
    box.min().array() += margin;
    box.max().array() -= margin;
    return box;
  }
  /// Whether edge @p e meets the closed square of half-side margin_ around @p p (the segment
  /// clipped to the square, Liang-Barsky, is not empty).
  bool meetsSquare(const Edge& e, const Vec2& p) const {
    const Vec2 d = e.b - e.a;
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 2; ++k) {
      const double lo = p[k] - margin_ - e.a[k], hi = p[k] + margin_ - e.a[k];
      if (d[k] == 0.0) {
        if (lo > 0.0 || hi < 0.0) return false;
        continue;
      }
      double ta = lo / d[k], tb = hi / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
    return true;
  }

  /// Distance from @p p to edge @p e, m.
  static double distanceTo(const Edge& e, const Vec2& p) {
    const Vec2 d = e.b - e.a;
    const double s = std::clamp((p - e.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - (e.a + s * d)).norm();
  }

  Box2 box_;
  double margin_ = 0.0;
  Shape shape_ = Shape::kSquare;
  std::vector<Edge> outline_;
};

/// Points a side of the array's bounding box that anyHeadingRegion() probes for room: a
/// region thinner than 1 / kFitProbes of the box is taken as none (TaskRegion::sample()
/// would need thousands of draws to hit it).
inline constexpr int kFitProbes = 64;

/// The region where @p object's centre may lie with its whole footprint on @p grid at any
/// heading, @p clearance (m) to spare: TaskRegion(grid, object.footprintCircumradius() +
/// clearance, TaskRegion::Shape::kDisc), the region the translation and pose experiments
/// draw their starts and goals from. This is where an object first meets the array, before
/// any rollout runs: an object that does not fit is refused here by name, not left to
/// TaskRegion's margin or to kMaxDraws failed draws. The test is TaskRegion::contains() (exact)
/// at the bounding box's centre and on a kFitProbes x kFitProbes lattice over the box.
/// @throws invalid_argument naming @p where for a negative or non-finite clearance, as
///   ObjectSpec::validate() for an invalid object, or an object whose bounding disc lies
///   nowhere on the array: "the object's <footprint> does
///   not fit on the array ... at every heading".
template <typename Grid>
TaskRegion anyHeadingRegion(const Grid& grid, const ObjectSpec& object, double clearance,
                            const char* where) {
  assertGridTopology<Grid>();
  checkNonNegative(clearance, where, "clearance (m)");
  object.validate();
  const double radius = object.footprintCircumradius();
  const double margin = radius + clearance;
  const Box2 bounds = grid.bounds();
  std::optional<TaskRegion> region;
  bool fits = false;
  if (TaskRegion::leavesRoom(grid, margin)) {
    region.emplace(grid, margin, TaskRegion::Shape::kDisc);
    fits = region->contains(bounds.center());
    const Vec2 step = region->box().sizes() / kFitProbes;
    for (int i = 0; i <= kFitProbes && !fits; ++i)
      for (int j = 0; j <= kFitProbes && !fits; ++j)
        fits = region->contains(region->box().min() + Vec2(i * step.x(), j * step.y()));
  }
  DELTAARRAY_CHECK(fits, where << ": the object's " << object.footprintDescription()
                               << " does not fit on the array of " << Grid::kSize
                               << " deltas (spacing " << grid.spacing() << " m, spanning ("
                               << bounds.min().x() << ", " << bounds.min().y() << ") to ("
                               << bounds.max().x() << ", " << bounds.max().y()
                               << ") m) at every heading: expected a point of the array with "
                                  "the disc of its bounding radius "
                               << radius << " m + clearance " << clearance
                               << " m about it on the array, got none");
  return *region;
}

/// @p n tasks with start and goal drawn independently and uniformly from @p region, each at
/// least @p minDistance apart (m), with per-task seeds derived from @p seed. Every start and
/// goal lies in the region (TaskRegion::contains): a draw outside it, or a pair too close, is
/// drawn again from the task's stream, so task k depends only on (@p seed, k).
/// @throws invalid_argument for n < 0, a negative or unreachable minDistance, or when
///   TaskRegion::kMaxDraws pairs of a task were all too close.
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
    int draws = 0;
    do {
      DELTAARRAY_CHECK(draws++ < TaskRegion::kMaxDraws,
                       "sampleTasks: expected start and goal at least "
                           << minDistance << " m apart in the region, got none in "
                           << TaskRegion::kMaxDraws << " draws of task " << k);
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

/// The first point of the footprint of @p object at @p pose that lies off @p grid (its
/// outline, sampled every 2 mm, tested against the cells), or none when the whole footprint
/// lies on the array; a non-finite pose is off it. For drawing poses (redrawn until one fits);
/// checkFootprintOnArray() is the named refusal.
template <typename Grid>
std::optional<Vec2> footprintOffArray(const Grid& grid, const ObjectSpec& object,
                                      const Pose2& pose) {
  if (!pose.isFinite()) return Vec2(pose.x, pose.y);
  const std::vector<Vec2> outline = object.footprintOutline(pose.position(), pose.yaw);
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const Vec2& a = outline[k];
    const Vec2& c = outline[(k + 1) % outline.size()];
    const int steps = 1 + static_cast<int>((c - a).norm() / 0.002);
    for (int j = 0; j < steps; ++j) {
      const Vec2 p = a + (c - a) * (static_cast<double>(j) / steps);
      if (!grid.cellContaining(p)) return p;
    }
  }
  return std::nullopt;
}

/// Requires the whole footprint of @p object at @p pose to lie on @p grid
/// (footprintOffArray()). @throws invalid_argument naming @p where and @p what, the pose, and
/// the first point of the footprint that is off the array (a pose outside the position range,
/// core/ranges.hpp, by that range).
template <typename Grid>
void checkFootprintOnArray(const Grid& grid, const ObjectSpec& object, const Pose2& pose,
                           const char* where, const char* what) {
  const Box2 b = grid.bounds();
  DELTAARRAY_CHECK(pose.isFinite(), where << ": " << what << " must be a finite pose, got ("
                                          << pose.x << ", " << pose.y << ", " << pose.yaw << ")");
  checkPose(pose, where, what);
  const std::optional<Vec2> off = footprintOffArray(grid, object, pose);
  DELTAARRAY_CHECK(!off, where << ": " << what << " must keep the object's whole footprint on the "
                               << "array; at (" << pose.x << ", " << pose.y << ") m, heading "
                               << pose.yaw * 180.0 / kPi << " deg it reaches (" << off->x() << ", "
                               << off->y() << ") m, off the array spanning (" << b.min().x() << ", "
                               << b.min().y() << ") to (" << b.max().x() << ", " << b.max().y()
                               << ") m");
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
