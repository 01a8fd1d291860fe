#pragma once
/// @file
/// What a rollout is asked to do and what it returns, independent of the physics engine.

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/fingertip_record.hpp"
#include "deltaarray/sim/metrics.hpp"
#include "deltaarray/sim/object_trajectory.hpp"

namespace deltaarray {

/// How a rollout ended. Anything but ok means the metrics must not be read as a result.
enum class RolloutStatus {
  kOk,         ///< ran every requested tick with the object on the array
  kLeftArray,  ///< the object's centre left the array's bounds
  kTipped,     ///< the object tipped over or fell between/below the fingertips
  kDiverged,   ///< the state became non-finite, penetration exceeded its bound, or the
               ///< engine could not take a step
  kTunnelled,  ///< within one engine step a fingertip went from clear of the object to
               ///< beyond the penetration bound (or through it): the contact was not resolved
  kStopped     ///< stopped by the caller (RolloutRequest::stopWhen), e.g. a closed loop whose
               ///< measurement stream was lost
};

/// Lower-case name of @p s ("ok", "left_array", "tipped", "diverged", "tunnelled",
/// "stopped").
inline const char* toString(RolloutStatus s) {
  switch (s) {
    case RolloutStatus::kOk:
      return "ok";
    case RolloutStatus::kLeftArray:
      return "left_array";
    case RolloutStatus::kTipped:
      return "tipped";
    case RolloutStatus::kDiverged:
      return "diverged";
    case RolloutStatus::kTunnelled:
      return "tunnelled";
    case RolloutStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

/// Where the object starts: centre (x, y) and heading over the array. The object is placed
/// level; by default its bottom face just touches the highest fingertip under it at t = 0.
struct ObjectStart {
  Vec2 position = Vec2::Zero();  ///< world x, y of the geometric centre (ObjectSpec), m
  double yaw = 0.0;              ///< heading about world z, rad
  /// World z of the bottom face, m. Unset: resting on the highest fingertip below it. Set
  /// lower than that: the rollout is refused (the object would start inside a fingertip).
  std::optional<double> bottomZ;
  /// Initial linear velocity of the geometric centre, world frame, m/s (default at rest; the
  /// object starts without spin, so every point of it, the centre of mass too, moves so).
  /// Its speed must be at most kMaxSpeedMps (10 m/s, core/ranges.hpp); an engine may refuse
  /// less (a speed it cannot resolve: its reset() says why).
  Vec3 velocity = Vec3::Zero();
};

/// One rollout: start pose, number of control ticks, and what to measure.
struct RolloutRequest {
  ObjectStart start;  ///< the object's (part 0's)
  /// Where the other parts start (World::otherParts; issue 28): one per part beside the
  /// object, in order; empty in a world of one part.
  std::vector<ObjectStart> otherStarts;
  int ticks = 400;  ///< control ticks to run (the paper evaluates after 400 timesteps)
  /// Options for the metrics computed at the end (goal, direction, spacing, settling).
  MetricsOptions metrics;
  /// Called after every completed tick with its sample, before the next tick starts: the
  /// place to close a loop on the measured object (e.g. set the controller's field from the
  /// object's position). The engine forgets any cached fingertip setpoints after the call,
  /// so the next tick drives the controller as it is then. Keep changes to the fingertip
  /// path small from tick to tick: a jump in a setpoint is a jump in the contact force.
  /// Not called at t = 0, after the last tick, or after a tick that ended the rollout.
  std::function<void(int tick, const ObjectSample& sample)> onTick;
  /// Asked after every completed tick but the last, before onTick: a reason to stop the
  /// rollout there (status kStopped, the reason its message), e.g. a closed loop whose
  /// measurement stream stopped; nothing to go on.
  std::function<std::optional<std::string>(int tick, const ObjectSample& sample)> stopWhen;
  /// As onTick, with every part's sample (parts[k]: part k; parts[0] is onTick's), called
  /// after onTick: the place to close the loops of several parts.
  std::function<void(int tick, const std::vector<ObjectSample>& parts)> onPartsTick;
  /// Record every fingertip's position and contact with each trajectory sample
  /// (RolloutResult::fingertips): for diagnosis and replays; costs memory, not speed.
  bool recordFingertips = false;

  /// @throws invalid_argument for a non-finite start, a start position or bottomZ outside the
  ///   position range, a start speed above kMaxSpeedMps (core/ranges.hpp), or ticks < 1.
  void validate() const {
    validateStart(start, "start");
    for (std::size_t k = 0; k < otherStarts.size(); ++k)
      validateStart(otherStarts[k], "otherStarts[" + std::to_string(k) + "]");
    DELTAARRAY_CHECK(ticks >= 1, "RolloutRequest: ticks must be >= 1, got " << ticks);
  }

 private:
  static void validateStart(const ObjectStart& s, const std::string& name) {
    checkPositions(s.position, "RolloutRequest", (name + ".position (m)").c_str());
    checkFinite(s.yaw, "RolloutRequest", (name + ".yaw (rad)").c_str());
    if (s.bottomZ) checkPosition(*s.bottomZ, "RolloutRequest", (name + ".bottomZ (m)").c_str());
    checkAllFinite(s.velocity, "RolloutRequest", (name + ".velocity (m/s)").c_str());
    // hypot, not norm(): components beyond 1e154 would square to infinity.
    checkSpeed(std::hypot(s.velocity.x(), s.velocity.y(), s.velocity.z()), "RolloutRequest",
               ("start speed |" + name + ".velocity|").c_str());
  }
};

/// The outcome of one rollout: status, the recorded trajectory (one sample at t = 0 and one
/// per completed tick; only finite samples), and metrics when the status is ok.
struct RolloutResult {
  RolloutStatus status = RolloutStatus::kOk;
  /// Ticks completed (status ok: all requested).
  int ticksCompleted = 0;
  /// The tick (1-based) at which the rollout stopped, when status is not ok.
  std::optional<int> failedTick;
  /// Human-readable reason when status is not ok.
  std::string message;
  ObjectTrajectory trajectory;  ///< the object's (part 0's)
  /// The other parts' trajectories (World::otherParts, in order), sampled with trajectory.
  std::vector<ObjectTrajectory> otherTrajectories;
  /// The largest overlap of two parts after any engine step, m (0 in a world of one part).
  double maxPartPenetration = 0.0;
  /// Part-to-part contacts that began (an engine step with two parts in contact after one
  /// without, or at the start): a collision between two ticks counts; 0 with one part.
  int partContactEvents = 0;
  /// One frame per sample of trajectory when RolloutRequest::recordFingertips; else empty.
  FingertipRecord fingertips;
  /// The paper's metrics of the object's trajectory; present only when status is ok.
  std::optional<ObjectMetrics> metrics;
  /// Engine steps taken (for benchmarks).
  long steps = 0;
  /// Time with no fingertip touching the object (in flight), s, from metrics.skipTime to the
  /// end, summed over engine steps (trapezoid rule on the contact state at each step's
  /// ends; docs/gait_speed.md). Divide by the measured duration for a flight fraction.
  double airborneTime = 0.0;
  /// Engine steps after which some force-limited fingertip was held back from its
  /// setpoint (0 without a force limit, World::yield).
  long yieldedSteps = 0;

  bool ok() const { return status == RolloutStatus::kOk; }
};

}  // namespace deltaarray
