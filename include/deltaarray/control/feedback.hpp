#pragma once
/// @file
/// Closing the loop on the measured object position (an extension of the paper, whose
/// policies are open loop).
///
/// The radial attractor asks the deltas under the object to push in different directions
/// (towards a point inside the footprint); near the goal the fingertips on either side work
/// against each other and the object sticks where their frictional pushes balance, which in
/// our simulation is 0.5 delta spacings away on average. PositionFeedback instead asks every
/// delta for the same velocity, proportional to the remaining error of the measured object
/// position and capped, so all fingertips in contact agree and the object is carried until
/// the error vanishes. It needs the object's position once per control tick (a camera or a
/// motion-capture marker on hardware; the ObjectSample in simulation, see
/// RolloutRequest::onTick).

#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// Proportional position feedback as a VelocityField: every delta is asked for the same
/// velocity V = K (goal - p) for the last measured object centre p, its magnitude capped at
/// maxSpeed. A closed-loop controller is an ordinary
/// `ArrayController<Grid, Partition, Trajectory, PositionFeedback>` whose field measure()s the
/// object once per tick:
/// @code
/// ArrayController controller(grid, TwoPhase{}, Ellipse{}, PositionFeedback(goal, 3.0, 0.05));
/// controller.field().measure(start);
/// request.onTick = [&](int, const ObjectSample& s) {
///   controller.field().measure(s.position.head<2>());
/// };
/// @endcode
/// Before the first measurement the command is zero (the fingertips lift in place).
class PositionFeedback {
 public:
  /// @param goal where the object's centre should go (world x, y, m; finite, within
  ///   +-kMaxPositionM, core/ranges.hpp).
  /// @param gain K, 1/s (> 0). With the ellipse gait of period T the loop gain per cycle is
  ///   about K T / (2 pi) times the fraction of the stroke the object follows; 3 / s at
  ///   T = 1 s converges in a few cycles without overshoot in our simulation.
  /// @param maxSpeed cap of |V|, m/s (> 0): far from the goal the array runs its gait at the
  ///   stroke this speed asks for (it saturates at the trajectory's stroke anyway).
  /// @throws invalid_argument for a goal outside the position range or a non-positive gain or
  ///   cap.
  PositionFeedback(const Vec2& goal, double gain, double maxSpeed) {
    checkPositions(goal, "PositionFeedback", "goal (m)");
    checkPositive(gain, "PositionFeedback", "gain (1/s)");
    checkPositive(maxSpeed, "PositionFeedback", "maxSpeed (m/s)");
    goal_ = goal;
    gain_ = gain;
    maxSpeed_ = maxSpeed;
  }

  /// VelocityField: the current command, the same at every delta, m/s.
  Vec2 velocity(int /*index*/, const Vec2& /*world_p*/) const { return command_; }

  /// Closes the loop: the command becomes commandFor(@p p) for a measured centre @p p.
  /// @throws invalid_argument for a measurement outside the position range (the command is
  ///   kept).
  void measure(const Vec2& p) { command_ = commandFor(p); }
  /// Closes the loop on a measured pose (a camera's, a pose estimator's): its position; the
  /// heading is not controlled. Lets the law run where pose feedback does (poseJobs,
  /// sensedPoseJobs). @throws invalid_argument for a position outside the position range (the
  /// command is kept).
  void measure(const Pose2& pose) { measure(pose.position()); }

  /// The command the law gives for a measured centre @p p, m/s (the field is not changed).
  /// @throws invalid_argument for a measurement that is not finite or not within
  ///   +-kMaxPositionM (core/ranges.hpp): a lost track must not become a NaN velocity on the
  ///   hardware.
  Vec2 commandFor(const Vec2& p) const {
    checkPositions(p, "PositionFeedback::commandFor", "measured position (m)");
    Vec2 v = gain_ * (goal_ - p);
    const double speed = v.norm();
    if (speed > maxSpeed_) v *= maxSpeed_ / speed;
    return v;
  }

  /// The current command, m/s.
  const Vec2& command() const { return command_; }
  const Vec2& goal() const { return goal_; }
  double gain() const { return gain_; }
  double maxSpeed() const { return maxSpeed_; }

 private:
  Vec2 goal_ = Vec2::Zero();
  double gain_ = 1.0;
  double maxSpeed_ = 1.0;
  Vec2 command_ = Vec2::Zero();
};

static_assert(is_velocity_field_v<PositionFeedback>,
              "deltaarray: PositionFeedback must be a VelocityField");

}  // namespace deltaarray
