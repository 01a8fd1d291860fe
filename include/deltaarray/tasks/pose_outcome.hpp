#pragma once
/// @file
/// How a rollout ended against a goal pose (x, y, heading): final position and heading
/// errors, and the first time it was within tolerance of the goal.

#include <cmath>
#include <optional>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object_trajectory.hpp"

namespace deltaarray {

/// When a pose counts as at its goal.
struct PoseTolerance {
  double position = 0.05 * 0.0375;  ///< m (default: 0.05 spacings of the paper's array)
  double heading = kPi / 180.0;     ///< rad (default: 1 degree)
  /// The object looks the same every 2 pi / symmetry (a square: 4), so headings are compared
  /// modulo that (1: the exact heading).
  int symmetry = 1;
};

/// The errors of a rollout against its goal pose.
struct PoseOutcome {
  double positionError = 0.0;  ///< final distance to the goal position, m
  double headingError = 0.0;   ///< final heading minus the goal's, wrapped (modulo symmetry), rad
  std::optional<double> timeToGoal;  ///< first sample time within tolerance, s (none: never)
};

/// The heading error of @p yaw against @p goalYaw, wrapped to (-pi / symmetry, pi / symmetry].
/// @throws invalid_argument for a symmetry below 1.
inline double headingError(double yaw, double goalYaw, int symmetry = 1) {
  DELTAARRAY_CHECK(symmetry >= 1, "headingError: symmetry must be >= 1, got " << symmetry);
  return wrapAngle(yaw - goalYaw, kTwoPi / symmetry);
}

/// The outcome of @p trajectory against @p goal under @p tolerance.
/// @throws invalid_argument for an empty trajectory, a non-finite goal or a bad tolerance.
inline PoseOutcome poseOutcome(const ObjectTrajectory& trajectory, const Pose2& goal,
                               const PoseTolerance& tolerance = {}) {
  DELTAARRAY_CHECK(!trajectory.empty(), "poseOutcome: the trajectory is empty");
  DELTAARRAY_CHECK(goal.isFinite(), "poseOutcome: expected a finite goal, got ("
                                        << goal.x << ", " << goal.y << ", " << goal.yaw << ")");
  checkPositive(tolerance.position, "poseOutcome", "tolerance.position (m)");
  checkPositive(tolerance.heading, "poseOutcome", "tolerance.heading (rad)");
  PoseOutcome o;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const ObjectSample& s = trajectory[k];
    o.positionError = (s.position.head<2>() - goal.position()).norm();
    o.headingError = headingError(s.heading(), goal.yaw, tolerance.symmetry);
    if (!o.timeToGoal && o.positionError <= tolerance.position &&
        std::abs(o.headingError) <= tolerance.heading)
      o.timeToGoal = s.t;
  }
  return o;
}

}  // namespace deltaarray
