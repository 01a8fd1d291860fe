#pragma once
/// @file
/// Following a timed pose path: feed-forward twist plus pose feedback on the tracking error.

#include <utility>

#include "deltaarray/control/pose_feedback.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/pose_path.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// Path tracking as a VelocityField: at time t the reference is path.pose(t), and the command
/// is the path's feed-forward twist plus PoseFeedback on the error to the reference,
/// @code
/// v     = v_ref(t) + k_p (p_ref(t) - p),                  |v| <= maxLinearSpeed()
/// omega = omega_ref(t) + k_theta wrapAngle(yaw_ref(t) - theta, 2 pi / n),  |omega| <= ...
/// @endcode
/// about the measured centre, with the caps applied to the sum, so the speed budget of
/// PoseFeedback holds along the whole path (see there). A path asking for more than the caps
/// (PosePath::maxLinearSpeed() > maxLinearSpeed(), or the angular equivalents) cannot be
/// followed on time: the object lags and the feedback catches up where the path slows.
/// With a perfect first-order plant (the object moves at the commanded twist) the tracking
/// error decays as exp(-k t) on each segment.
///
/// The field of an ordinary `ArrayController<Grid, Partition, Trajectory, PathTracker>`
/// whose onTick calls `controller.field().measure(t, pose)` with the controller's time.
/// Before the first measurement the command is zero.
class PathTracker {
 public:
  /// @param path the poses to follow, in the controller's time.
  /// @param maxSpeed, footprintRadius, options as for PoseFeedback.
  /// @throws invalid_argument as PoseFeedback.
  PathTracker(PosePath path, double maxSpeed, double footprintRadius,
              const PoseFeedbackOptions& options = {})
      : path_(std::move(path)), feedback_(path_.waypoint(0), maxSpeed, footprintRadius, options) {}

  /// VelocityField: the current command's velocity at @p world_p (PoseFeedback::velocity).
  Vec2 velocity(int index, const Vec2& world_p) const { return feedback_.velocity(index, world_p); }

  /// Closes the loop at time @p t (s) on the measured @p pose: the reference becomes
  /// path().pose(t) and the command commandFor(t, pose). Allocation-free.
  /// @throws invalid_argument for a t outside the time range or a pose outside the position
  ///   range (core/ranges.hpp; the command is kept).
  void measure(double t, const Pose2& pose) {
    checkInputs(t, pose, "PathTracker::measure");
    feedback_.setGoal(path_.pose(t));
    feedback_.measure(pose, path_.twist(t));
  }

  /// The command at time @p t for a measured @p pose; the field is not changed.
  /// @throws invalid_argument for a t outside the time range or a pose outside the position
  ///   range (core/ranges.hpp).
  Twist2 commandFor(double t, const Pose2& pose) const {
    checkInputs(t, pose, "PathTracker::commandFor");
    PoseFeedback law = feedback_;
    law.setGoal(path_.pose(t));
    return law.commandFor(pose, path_.twist(t));
  }

  /// The tracking error of @p pose at time @p t: the pose seen from the reference,
  /// between(path().pose(t), pose) (x along the reference heading, y across it: the
  /// cross-track error). @throws invalid_argument for a non-finite t.
  Pose2 error(double t, const Pose2& pose) const { return between(path_.pose(t), pose); }

  /// The current command: a twist about the last measured centre.
  const Twist2& command() const { return feedback_.command(); }
  const PosePath& path() const { return path_; }
  const PoseFeedback& feedback() const { return feedback_; }
  double maxLinearSpeed() const { return feedback_.maxLinearSpeed(); }
  double maxAngularSpeed() const { return feedback_.maxAngularSpeed(); }

 private:
  static void checkInputs(double t, const Pose2& pose, const char* where) {
    checkTime(t, where, "time t (s)");
    checkPose(pose, where, "measured pose");
  }

  PosePath path_;
  PoseFeedback feedback_;
};

static_assert(is_velocity_field_v<PathTracker>, "deltaarray: PathTracker must be a VelocityField");

}  // namespace deltaarray
