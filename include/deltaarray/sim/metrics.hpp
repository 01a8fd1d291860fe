#pragma once
/// @file
/// The paper's metrics of an object trajectory (Sec. IV-A, V and VI of the reference paper):
/// average speed along the desired direction, maximum vertical deviation, average and maximum
/// acceleration, maximum roll, pitch and yaw deviation, and the final position error to a goal.

#include <algorithm>
#include <cmath>
#include <optional>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object_trajectory.hpp"

namespace deltaarray {

/// What to measure a trajectory against.
struct MetricsOptions {
  /// Desired direction of travel in the plane (any length > 0; normalized inside). Without
  /// one, speeds are measured along the actual net displacement.
  std::optional<Vec2> direction;
  /// Goal position (x, y) in the world frame, m; enables the final-error metrics.
  std::optional<Vec2> goal;
  /// Delta spacing (centre-to-centre distance of neighbouring deltas), m; errors are also
  /// reported in spacings. Must be > 0.
  double spacing = 0.0375;
  /// Samples earlier than first time + skipTime are ignored (settling of a dropped object), s.
  double skipTime = 0.0;
};

/// Metrics of one trajectory. Every field is a finite number: computeMetrics() refuses
/// trajectories it cannot measure instead of returning NaN.
struct ObjectMetrics {
  double duration = 0.0;             ///< measured time span, s
  Vec2 displacement = Vec2::Zero();  ///< net x-y displacement over the span, m
  double pathLength = 0.0;           ///< x-y path length (sum of per-sample steps), m
  double averageSpeed = 0.0;         ///< |displacement| / duration, m/s
  /// displacement . direction / duration, m/s (the paper's v of the REPS return R = c1 v -
  /// c2 h - c3 a, Sec. V).
  double averageSpeedAlong = 0.0;
  /// Angle between the net displacement and the desired direction, rad in [0, pi]
  /// (0 without a direction or when the object did not move).
  double headingError = 0.0;
  /// max |z - mean z| of the object's centre (ObjectSample::position) over the span, m (the
  /// paper's h, Figs. 3-4).
  double maxVerticalDeviation = 0.0;
  /// Mean and maximum magnitude of the tick-averaged acceleration (Delta v / Delta t between
  /// consecutive samples, 3-D), m/s^2 (the paper's a, Figs. 3-4).
  double averageAcceleration = 0.0;
  double maxAcceleration = 0.0;  ///< see averageAcceleration
  /// Largest |roll|, |pitch|, |yaw| of the rotation since the first sample (world-frame
  /// Z-Y-X angles of world_R(t) * world_R(t0)^T, yaw unwrapped), rad (Fig. 4).
  double maxRollDeviation = 0.0;
  double maxPitchDeviation = 0.0;  ///< see maxRollDeviation
  double maxYawDeviation = 0.0;    ///< see maxRollDeviation
  double maxTilt = 0.0;            ///< largest angle between the body z axis and world z, rad
  /// Distance from the final x-y position to the goal, m (the paper's Table I error).
  std::optional<double> finalError;
  /// finalError in delta spacings.
  std::optional<double> finalErrorSpacings;
};

/// Roll, pitch, yaw (x, y, z; Z-Y-X convention) of rotation matrix @p R, rad.
inline Vec3 rollPitchYaw(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

/// Tilt of rotation matrix @p R: the angle between its body z axis and world z, rad in [0, pi].
inline double tiltAngle(const Mat3& R) {
  return std::acos(std::clamp(R(2, 2), -1.0, 1.0));
}

/// The largest tilt over every sample of @p traj (also before a metrics span and in a failed
/// rollout), rad; 0 for an empty trajectory.
inline double maxTiltOf(const ObjectTrajectory& traj) {
  double tilt = 0.0;
  for (std::size_t i = 0; i < traj.size(); ++i)
    tilt = std::max(tilt, traj[i].tilt());
  return tilt;
}

/// Computes the metrics of @p traj.
/// @param traj at least two finite samples within the measured span.
/// @param opts direction, goal, spacing and skipped settling time.
/// @throws invalid_argument for fewer than two samples in the span, a zero or non-finite
///   direction, a goal outside the position range (core/ranges.hpp), or a non-positive
///   spacing.
inline ObjectMetrics computeMetrics(const ObjectTrajectory& traj, const MetricsOptions& opts = {}) {
  constexpr const char* kWhere = "computeMetrics";
  checkPositive(opts.spacing, kWhere, "spacing (m)");
  checkNonNegative(opts.skipTime, kWhere, "skipTime (s)");
  std::optional<Vec2> dir;
  if (opts.direction) {
    checkAllFinite(*opts.direction, kWhere, "direction");
    DELTAARRAY_CHECK(opts.direction->norm() > 0.0,
                     kWhere << ": direction must be non-zero, got (0, 0)");
    dir = opts.direction->normalized();
  }
  if (opts.goal) checkPositions(*opts.goal, kWhere, "goal (m)");
  DELTAARRAY_CHECK(!traj.empty(), kWhere << ": expected at least 2 samples, got 0");

  std::size_t first = 0;
  const double tStart = traj.front().t + opts.skipTime;
  while (first < traj.size() && traj[first].t < tStart)
    ++first;
  DELTAARRAY_CHECK(traj.size() >= first + 2,
                   kWhere << ": expected at least 2 samples after skipTime " << opts.skipTime
                          << " s, got " << (traj.size() - first) << " (hint: a shorter skipTime "
                          << "or a longer rollout)");

  ObjectMetrics m;
  const ObjectSample& s0 = traj[first];
  const ObjectSample& s1 = traj.back();
  m.duration = s1.t - s0.t;
  m.displacement = (s1.position - s0.position).head<2>();
  m.averageSpeed = m.displacement.norm() / m.duration;
  const Vec2 along =
      dir ? *dir : (m.displacement.norm() > 0 ? m.displacement.normalized() : Vec2(1.0, 0.0));
  m.averageSpeedAlong = m.displacement.dot(along) / m.duration;
  if (dir && m.displacement.norm() > 0.0)
    m.headingError = std::acos(std::clamp(m.displacement.normalized().dot(*dir), -1.0, 1.0));

  const std::size_t n = traj.size() - first;
  double zMean = 0.0;
  for (std::size_t i = first; i < traj.size(); ++i)
    zMean += traj[i].position.z();
  zMean /= static_cast<double>(n);

  const Mat3 R0t = s0.orientation.toRotationMatrix().transpose();
  double yawPrev = 0.0, yawUnwrapped = 0.0, accSum = 0.0;
  for (std::size_t i = first; i < traj.size(); ++i) {
    const ObjectSample& s = traj[i];
    m.maxVerticalDeviation = std::max(m.maxVerticalDeviation, std::abs(s.position.z() - zMean));
    const Mat3 R = s.orientation.toRotationMatrix();
    const Vec3 rpy = rollPitchYaw(R * R0t);
    double dyaw = rpy.z() - yawPrev;
    while (dyaw > kPi)
      dyaw -= kTwoPi;
    while (dyaw < -kPi)
      dyaw += kTwoPi;
    yawUnwrapped += dyaw;
    yawPrev = rpy.z();
    m.maxRollDeviation = std::max(m.maxRollDeviation, std::abs(rpy.x()));
    m.maxPitchDeviation = std::max(m.maxPitchDeviation, std::abs(rpy.y()));
    m.maxYawDeviation = std::max(m.maxYawDeviation, std::abs(yawUnwrapped));
    m.maxTilt = std::max(m.maxTilt, tiltAngle(R));
    if (i > first) {
      const ObjectSample& p = traj[i - 1];
      m.pathLength += (s.position - p.position).head<2>().norm();
      const double a = (s.linearVelocity - p.linearVelocity).norm() / (s.t - p.t);
      accSum += a;
      m.maxAcceleration = std::max(m.maxAcceleration, a);
    }
  }
  m.averageAcceleration = accSum / static_cast<double>(n - 1);
  if (opts.goal) {
    m.finalError = (s1.position.head<2>() - *opts.goal).norm();
    m.finalErrorSpacings = *m.finalError / opts.spacing;
  }
  return m;
}

}  // namespace deltaarray
