#pragma once
/// @file
/// A timed path of object poses: waypoints interpolated in SE(2), with the feed-forward twist
/// a tracking controller adds to its feedback (PathTracker in control/).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// Waypoint poses at increasing times, interpolated segment by segment: the position moves
/// linearly along the segment, the heading turns by the shortest angle (interpolate()), both
/// at constant rate. Before the first time the path holds the first pose, after the last time
/// the last pose (with a zero twist).
///
/// Between two waypoints the heading turns by wrapAngle(yaw_{k+1} - yaw_k), at most pi: a
/// longer turn needs intermediate waypoints. Construction allocates (two vectors); pose(t)
/// and twist(t) do not (a binary search over the times).
class PosePath {
 public:
  /// @param waypoints at least two poses: x, y within +-kMaxPositionM (1 km), m; headings
  ///   finite, in any range, rad.
  /// @param times one per waypoint, s: within +-kMaxTimeS (about a year), each at least
  ///   kMinTimeStepS (1 ns) after the one before (so the feed-forward twist, a difference of
  ///   waypoints over a difference of times, stays finite).
  /// @throws invalid_argument for fewer than two waypoints, a different number of times, or
  ///   values outside these ranges (core/ranges.hpp).
  PosePath(std::vector<Pose2> waypoints, std::vector<double> times)
      : waypoints_(std::move(waypoints)), times_(std::move(times)) {
    validateWaypoints(waypoints_, "PosePath");
    DELTAARRAY_CHECK(times_.size() == waypoints_.size(),
                     "PosePath: expected one time per waypoint (" << waypoints_.size() << "), got "
                                                                  << times_.size());
    for (std::size_t k = 0; k < times_.size(); ++k) {
      DELTAARRAY_CHECK(std::isfinite(times_[k]),
                       "PosePath: time " << k << " must be finite, got " << times_[k] << " s");
      DELTAARRAY_CHECK(isTimeInRange(times_[k]),
                       "PosePath: time " << k << " must be within +-" << kMaxTimeS
                                         << " s (core/ranges.hpp), got " << times_[k] << " s");
      DELTAARRAY_CHECK(k == 0 || times_[k] > times_[k - 1],
                       "PosePath: times must increase strictly, got time "
                           << k << " = " << times_[k] << " s after " << times_[k - 1] << " s");
      DELTAARRAY_CHECK(k == 0 || times_[k] - times_[k - 1] >= kMinTimeStepS,
                       "PosePath: consecutive times must be at least "
                           << kMinTimeStepS << " s apart (core/ranges.hpp), got time " << k << " = "
                           << times_[k] << " s after " << times_[k - 1] << " s");
    }
    for (auto& w : waypoints_)
      w.yaw = wrapAngle(w.yaw);
  }

  /// A path through @p waypoints at constant @p speed (m/s): segment k lasts
  /// |p_{k+1} - p_k| / speed, or |wrapAngle(yaw_{k+1} - yaw_k)| / angularSpeed if that is
  /// longer (so turns in place get time), starting at @p startTime (s).
  /// @param angularSpeed rad/s, >= 0; 0: the headings do not set the times (a segment that
  ///   does not move then has no duration and is rejected).
  /// @throws invalid_argument for fewer than two waypoints, waypoints outside the position
  ///   range, a speed that is not > 0, a negative angularSpeed, a segment of zero duration (a
  ///   repeated waypoint), or times the constructor refuses (a segment shorter than
  ///   kMinTimeStepS, a path that ends beyond kMaxTimeS).
  static PosePath fromSpeed(std::vector<Pose2> waypoints, double speed, double angularSpeed = 0.0,
                            double startTime = 0.0) {
    validateWaypoints(waypoints, "PosePath::fromSpeed");
    checkPositive(speed, "PosePath::fromSpeed", "speed (m/s)");
    checkNonNegative(angularSpeed, "PosePath::fromSpeed", "angularSpeed (rad/s)");
    checkTime(startTime, "PosePath::fromSpeed", "startTime (s)");
    std::vector<double> times(waypoints.size());
    times[0] = startTime;
    for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
      const Pose2& a = waypoints[k];
      const Pose2& b = waypoints[k + 1];
      double duration = (b.position() - a.position()).norm() / speed;
      if (angularSpeed > 0.0)
        duration = std::max(duration, std::abs(wrapAngle(b.yaw - a.yaw)) / angularSpeed);
      DELTAARRAY_CHECK(duration > 0.0 && times[k] + duration > times[k],
                       "PosePath::fromSpeed: segment "
                           << k << " (waypoints " << k << " and " << k + 1
                           << ") must take time > 0, got " << duration
                           << " s (repeated waypoint; for a turn in place give angularSpeed > 0)");
      times[k + 1] = times[k] + duration;
    }
    return PosePath(std::move(waypoints), std::move(times));
  }

  /// Number of waypoints (>= 2).
  int size() const { return static_cast<int>(waypoints_.size()); }
  /// Waypoint @p k (heading wrapped to (-pi, pi]). @throws invalid_argument for a bad index.
  const Pose2& waypoint(int k) const {
    checkIndex(k, size(), "PosePath::waypoint", "index");
    return waypoints_[static_cast<std::size_t>(k)];
  }
  /// Time of waypoint @p k, s. @throws invalid_argument for a bad index.
  double time(int k) const {
    checkIndex(k, size(), "PosePath::time", "index");
    return times_[static_cast<std::size_t>(k)];
  }
  const std::vector<Pose2>& waypoints() const { return waypoints_; }
  const std::vector<double>& times() const { return times_; }
  double startTime() const { return times_.front(); }
  double endTime() const { return times_.back(); }
  double duration() const { return endTime() - startTime(); }

  /// The segment that time @p t falls in: k with times[k] <= t < times[k + 1], clamped to
  /// [0, size() - 2] (t before the start gives 0, at or after the end size() - 2).
  /// @throws invalid_argument for a non-finite t.
  int segment(double t) const {
    checkFinite(t, "PosePath::segment", "time t (s)");
    return segmentOf(t);
  }

  /// The interpolated pose at time @p t (s); the first pose before the start, the last after
  /// the end. Allocation-free. @throws invalid_argument for a non-finite t.
  Pose2 pose(double t) const {
    checkFinite(t, "PosePath::pose", "time t (s)");
    if (t <= times_.front()) return waypoints_.front();
    if (t >= times_.back()) return waypoints_.back();
    const auto k = static_cast<std::size_t>(segmentOf(t));
    const double s = (t - times_[k]) / (times_[k + 1] - times_[k]);
    return interpolate(waypoints_[k], waypoints_[k + 1], s);
  }

  /// The feed-forward twist at time @p t (s): the time derivative of pose(t), the velocity of
  /// the object's centre (m/s) and its turn rate (rad/s), constant on each segment:
  /// v = (p_{k+1} - p_k) / (t_{k+1} - t_k), omega = wrapAngle(yaw_{k+1} - yaw_k) / (t_{k+1} -
  /// t_k). Right-continuous at the waypoints; zero before the start and from the end on.
  /// Allocation-free. @throws invalid_argument for a non-finite t.
  Twist2 twist(double t) const {
    checkFinite(t, "PosePath::twist", "time t (s)");
    if (t < times_.front() || t >= times_.back()) return Twist2();
    const auto k = static_cast<std::size_t>(segmentOf(t));
    const double inv = 1.0 / (times_[k + 1] - times_[k]);
    const Pose2& a = waypoints_[k];
    const Pose2& b = waypoints_[k + 1];
    return Twist2(inv * (b.position() - a.position()), inv * wrapAngle(b.yaw - a.yaw));
  }

  /// Total length of the positions' polyline, m.
  double length() const {
    double l = 0.0;
    for (std::size_t k = 0; k + 1 < waypoints_.size(); ++k)
      l += (waypoints_[k + 1].position() - waypoints_[k].position()).norm();
    return l;
  }

  /// The largest feed-forward speed of the centre over the path, m/s (to check the path
  /// against a PoseFeedback's maxLinearSpeed()).
  double maxLinearSpeed() const {
    double m = 0.0;
    for (std::size_t k = 0; k + 1 < waypoints_.size(); ++k)
      m = std::max(m, (waypoints_[k + 1].position() - waypoints_[k].position()).norm() /
                          (times_[k + 1] - times_[k]));
    return m;
  }

  /// The largest feed-forward turn rate over the path, rad/s (against maxAngularSpeed()).
  double maxAngularSpeed() const {
    double m = 0.0;
    for (std::size_t k = 0; k + 1 < waypoints_.size(); ++k)
      m = std::max(m, std::abs(wrapAngle(waypoints_[k + 1].yaw - waypoints_[k].yaw)) /
                          (times_[k + 1] - times_[k]));
    return m;
  }

 private:
  static void validateWaypoints(const std::vector<Pose2>& w, const char* where) {
    DELTAARRAY_CHECK(w.size() >= 2, where << ": expected at least two waypoints, got " << w.size());
    for (std::size_t k = 0; k < w.size(); ++k) {
      DELTAARRAY_CHECK(w[k].isFinite(),
                       where << ": waypoint " << k << " must be finite, got " << w[k]);
      DELTAARRAY_CHECK(isPositionInRange(w[k].x) && isPositionInRange(w[k].y),
                       where << ": waypoint " << k << " must have x and y within +-"
                             << kMaxPositionM << " m (core/ranges.hpp), got " << w[k]);
    }
  }

  int segmentOf(double t) const {
    // First time > t, minus one: times[k] <= t < times[k + 1].
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    const long k = static_cast<long>(it - times_.begin()) - 1;
    return static_cast<int>(std::clamp(k, 0L, static_cast<long>(times_.size()) - 2));
  }

  std::vector<Pose2> waypoints_;
  std::vector<double> times_;
};

}  // namespace deltaarray
