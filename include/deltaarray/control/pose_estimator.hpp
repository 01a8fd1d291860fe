#pragma once
/// @file
/// The object's planar pose and velocity from late, noisy, intermittent camera measurements
/// (sim/camera.hpp PoseMeasurement): a constant-velocity Kalman filter over (x, y, heading)
/// that the closed loop runs on, predicting through the camera's latency and its dropouts to
/// the present (issue 14, item 3). Also the hold policy a loop whose camera is slower than
/// its tick must state, and the check that it did.

#include <cmath>
#include <cstdint>
#include <limits>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/camera.hpp"

namespace deltaarray {

/// Settings of a PoseEstimator. The measurement noise defaults match CameraOptions'; the
/// process noise is a modelling choice (see PoseEstimator).
struct PoseEstimatorOptions {
  /// q_a: spectral density of the white acceleration noise per axis (x, y), m^2/s^3 (> 0).
  /// The velocity may random-walk by sqrt(q_a T) in a time T: the default 1e-4 allows
  /// 1.8 mm/s per frame of a 30 Hz camera, 1 cm/s per second. It sets the filter's bandwidth
  /// (q_a / (sigma_p^2 T))^(1/4), about 10 rad/s with the default camera: lower is smoother
  /// at constant velocity, higher follows accelerations sooner (docs/design.md, "Camera and
  /// pose estimator", has the measured trade-off).
  double accelerationDensity = 1e-4;
  /// q_alpha: spectral density of the white angular-acceleration noise, rad^2/s^3 (> 0).
  /// The default 0.03 is q_a (sigma_h / sigma_p)^2 for the default noises: the heading gets
  /// the same bandwidth as the position.
  double angularAccelerationDensity = 0.03;
  /// Standard deviation of a measured x and y, m (> 0).
  double positionNoise = 0.0005;
  /// Standard deviation of a measured heading, rad (> 0).
  double headingNoise = 0.5 * kPi / 180.0;
  /// Prior standard deviation of each velocity component at the first measurement, m/s
  /// (> 0; the first measurement says nothing about the velocity).
  double initialVelocityStd = 0.1;
  /// Prior standard deviation of the turn rate at the first measurement, rad/s (> 0).
  double initialAngularVelocityStd = 1.0;
  /// lost(t) once no capture has been used for longer than this, s (> 0). The default 0.5 s
  /// is 15 frames at 30 Hz, far beyond the 50 ms latency and runs of dropped frames (ten in a
  /// row at a 50 % dropout rate happen once in a thousand frames).
  double maxAge = 0.5;

  /// @throws invalid_argument for any setting that is not finite and > 0.
  void validate() const;
};

/// What PoseEstimator::update did with a measurement.
enum class EstimatorUpdate {
  kInitialized,        ///< the first measurement: the state starts there, at rest
  kUpdated,            ///< predicted to its capture time and corrected
  kRejectedOutOfOrder  ///< captured before the last one used: ignored (the state is unchanged)
};

/// How a closed loop whose camera is slower than its control tick fills the ticks between
/// frames. There is no default: checkCameraLoop() requires one to be stated.
enum class HoldPolicy {
  kUnset,     ///< not stated (rejected by checkCameraLoop for a camera slower than the tick)
  kHoldLast,  ///< the last measurement as it arrived: no filtering, the latency uncorrected
  kPredict    ///< the estimator's prediction to the present, PoseEstimator::estimate(t)
};

/// The state vector (x, y, heading, vx, vy, omega) and its covariance.
using PoseState = Eigen::Matrix<double, 6, 1>;
using PoseCovariance = Eigen::Matrix<double, 6, 6>;

/// A constant-velocity Kalman filter over SE(2)'s coordinates: state
/// s = (x, y, theta, v_x, v_y, omega), positions and velocities in the world frame (so the
/// motion model is linear and the filter is an ordinary Kalman filter; theta is kept in
/// (-pi, pi]). Over a time step dt (Bar-Shalom et al., "Estimation with Applications to
/// Tracking and Navigation", 2001, Sec. 6.2.2: the continuous white-noise acceleration model):
/// @code
/// s' = F s,   F = [I  dt I; 0  I]                        (theta' wrapped)
/// P' = F P F^T + Q,   Q = [Qc dt^3/3  Qc dt^2/2; Qc dt^2/2  Qc dt],   Qc = diag(q_a, q_a, q_alpha)
/// @endcode
/// and a measurement z = (x, y, theta) + noise, R = diag(sigma_p^2, sigma_p^2, sigma_h^2):
/// @code
/// y = (z_x - x, z_y - y, wrapAngle(z_theta - theta))      // the heading innovation wrapped
/// S = H P H^T + R,  K = P H^T S^-1,  s += K y,  P = (I - K H) P (I - K H)^T + K R K^T
/// @endcode
/// (H = [I 0]; the Joseph form keeps P symmetric and positive definite).
///
/// Latency: a measurement describes the object at its capture time, not at its arrival. The
/// filter's state is kept at the capture time of the last measurement used (time()); update()
/// predicts it to the new capture time and corrects it there, and estimate(t) predicts it
/// (without changing it) from there to any later t: through the latency and through any
/// frames that were dropped. This is exact for measurements that arrive in capture order,
/// which a fixed latency guarantees; one captured before time() cannot be fused without a
/// history and is rejected with kRejectedOutOfOrder (counted in rejected()).
///
/// The state starts at the first measurement (pose as measured, velocity zero) with the
/// covariance diag(sigma_p^2, sigma_p^2, sigma_h^2, sigma_v^2, sigma_v^2, sigma_omega^2) of
/// the options. Everything is fixed-size: update(), estimate(), velocity(), covariance() and
/// the rest never allocate.
///
/// A loop on the camera (sim/camera.hpp): per tick at time t, after the engine's step,
/// @code
/// camera.observe(sample);                                      // the simulator's truth
/// camera.deliver(t, [&](const PoseMeasurement& m) { estimator.update(m); });
/// if (estimator.lost(t)) { ... stop with a status ... }
/// if (estimator.initialized()) controller.field().measure(estimator.estimate(t));
/// @endcode
class PoseEstimator {
 public:
  /// @param options noise model and maxAge (validated).
  /// @param startTime when the stream is expected to start, s (within +-kMaxTimeS,
  ///   core/ranges.hpp): before the first measurement age(t) = t - startTime, so a stream
  ///   that never starts is lost() too.
  /// @throws invalid_argument for invalid @p options or a @p startTime outside the time range.
  explicit PoseEstimator(const PoseEstimatorOptions& options = {}, double startTime = 0.0);

  /// Forgets every measurement; the stream is expected from @p startTime (s, within
  /// +-kMaxTimeS) on. @throws invalid_argument for a @p startTime outside the time range.
  void reset(double startTime = 0.0);

  /// Fuses @p m: initialises the state on the first measurement; otherwise predicts the state
  /// from time() to m.captureTime and corrects it with m.pose (a measurement captured at
  /// time() exactly is fused without a prediction); one captured before time() is rejected.
  /// Allocation-free.
  /// @throws invalid_argument for a capture or arrival time outside the time range
  ///   (+-kMaxTimeS), a pose outside the position range (x, y within +-kMaxPositionM;
  ///   core/ranges.hpp), or an arrival before the capture (the state is unchanged). The
  ///   ranges keep the prediction finite: its dt^3 over a gap of 1e200 s would overflow.
  EstimatorUpdate update(const PoseMeasurement& m);

  /// The pose predicted to time @p t (s, >= time()): position + velocity (t - time()),
  /// heading wrapped to (-pi, pi]. The state is not changed. Allocation-free.
  /// @throws invalid_argument before the first measurement, or for a @p t outside the time
  ///   range (core/ranges.hpp) or before time() (the filter holds no past).
  Pose2 estimate(double t) const;

  /// The velocity at time @p t (s, >= time()): the centre's world-frame velocity, m/s, and the
  /// turn rate, rad/s (the same at every t under the constant-velocity model; the time is
  /// validated as for estimate() so that another model can take this one's place).
  /// @throws invalid_argument as estimate().
  Twist2 velocity(double t) const;

  /// The state's covariance predicted to time @p t (s, >= time()): F P F^T + Q(t - time()),
  /// in the order (x, y, theta, v_x, v_y, omega); m, rad, s units.
  /// @throws invalid_argument as estimate().
  PoseCovariance covariance(double t) const;

  /// The pose a loop using @p policy acts on at time @p t: the last measurement's pose as it
  /// arrived for kHoldLast, estimate(t) for kPredict.
  /// @throws invalid_argument for kUnset, and as estimate().
  Pose2 poseFor(double t, HoldPolicy policy) const;

  /// Time since the capture of the last measurement used (before any: since the start time),
  /// s; it grows through dropouts and after the stream stops. Not negative-checked: a @p t
  /// before time() gives a negative age.
  /// @throws invalid_argument for a @p t outside the time range (core/ranges.hpp).
  double age(double t) const;

  /// True when age(@p t) > maxAge: no usable measurement for too long (the stream stopped, or
  /// never started), so a closed loop should stop with a status instead of steering on an
  /// extrapolation.
  /// @throws invalid_argument for a @p t outside the time range.
  bool lost(double t) const { return age(t) > options_.maxAge; }

  /// True once a measurement has been fused.
  bool initialized() const { return initialized_; }
  /// The time the state describes: the capture time of the last measurement used (before
  /// any: the start time), s.
  double time() const { return time_; }
  /// The state (x, y, theta, v_x, v_y, omega) at time().
  const PoseState& state() const { return state_; }
  /// Its covariance at time().
  const PoseCovariance& covariance() const { return covariance_; }
  /// The last measurement used (default-constructed before any).
  const PoseMeasurement& lastMeasurement() const { return last_; }
  /// Measurements fused after the first.
  std::int64_t updates() const { return updates_; }
  /// Measurements rejected as out of order.
  std::int64_t rejected() const { return rejected_; }
  const PoseEstimatorOptions& options() const { return options_; }

 private:
  void initialize(const PoseMeasurement& m);

  double stepTo(double t, const char* where) const;

  void predictInPlace(double dt);

  // P <- F P F^T + Q for F = [I dt I; 0 I], blockwise (no 6 x 6 products).
  void predictCovariance(PoseCovariance& p, double dt) const;

  void correct(const Pose2& z);

  PoseEstimatorOptions options_;
  bool initialized_ = false;
  double time_ = 0.0;
  PoseState state_ = PoseState::Zero();
  PoseCovariance covariance_ = PoseCovariance::Zero();
  PoseMeasurement last_;
  std::int64_t updates_ = 0;
  std::int64_t rejected_ = 0;
};

/// Checks that a closed loop on @p camera with control tick @p tickLength (s) says what it
/// does between frames: a camera slower than the tick (frame period 1 / rate > tickLength)
/// leaves ticks without a new frame, so @p policy must not be kUnset. A camera at least as
/// fast as the tick needs no policy.
/// @throws invalid_argument for invalid camera options, a tickLength that is not finite and
///   > 0, or a camera slower than the tick with HoldPolicy::kUnset.
void checkCameraLoop(const CameraOptions& camera, HoldPolicy policy, double tickLength);

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE void PoseEstimatorOptions::validate() const {
  checkPositive(accelerationDensity, "PoseEstimatorOptions", "accelerationDensity (m^2/s^3)");
  checkPositive(angularAccelerationDensity, "PoseEstimatorOptions",
                "angularAccelerationDensity (rad^2/s^3)");
  checkPositive(positionNoise, "PoseEstimatorOptions", "positionNoise (m)");
  checkPositive(headingNoise, "PoseEstimatorOptions", "headingNoise (rad)");
  checkPositive(initialVelocityStd, "PoseEstimatorOptions", "initialVelocityStd (m/s)");
  checkPositive(initialAngularVelocityStd, "PoseEstimatorOptions",
                "initialAngularVelocityStd (rad/s)");
  checkPositive(maxAge, "PoseEstimatorOptions", "maxAge (s)");
}

DELTAARRAY_INLINE PoseEstimator::PoseEstimator(const PoseEstimatorOptions& options,
                                               double startTime)
    : options_(options) {
  options.validate();
  checkTime(startTime, "PoseEstimator", "startTime (s)");
  reset(startTime);
}

DELTAARRAY_INLINE void PoseEstimator::reset(double startTime) {
  checkTime(startTime, "PoseEstimator::reset", "startTime (s)");
  initialized_ = false;
  time_ = startTime;
  state_.setZero();
  covariance_.setZero();
  last_ = PoseMeasurement();
  updates_ = 0;
  rejected_ = 0;
}

DELTAARRAY_INLINE EstimatorUpdate PoseEstimator::update(const PoseMeasurement& m) {
  checkTime(m.captureTime, "PoseEstimator::update", "measurement captureTime (s)");
  checkTime(m.arrivalTime, "PoseEstimator::update", "measurement arrivalTime (s)");
  checkPose(m.pose, "PoseEstimator::update", "measured pose");
  DELTAARRAY_CHECK(m.arrivalTime >= m.captureTime,
                   "PoseEstimator::update: a measurement arrives after its capture, got "
                   "arrivalTime "
                       << m.arrivalTime << " s before captureTime " << m.captureTime << " s");
  if (!initialized_) {
    initialize(m);
    return EstimatorUpdate::kInitialized;
  }
  if (m.captureTime < time_) {
    ++rejected_;
    return EstimatorUpdate::kRejectedOutOfOrder;
  }
  predictInPlace(m.captureTime - time_);
  time_ = m.captureTime;
  correct(m.pose);
  last_ = m;
  ++updates_;
  return EstimatorUpdate::kUpdated;
}

DELTAARRAY_INLINE Pose2 PoseEstimator::estimate(double t) const {
  const double dt = stepTo(t, "PoseEstimator::estimate");
  return Pose2(state_(0) + dt * state_(3), state_(1) + dt * state_(4),
               wrapAngle(state_(2) + dt * state_(5)));
}

DELTAARRAY_INLINE Twist2 PoseEstimator::velocity(double t) const {
  stepTo(t, "PoseEstimator::velocity");
  return Twist2(Vec2(state_(3), state_(4)), state_(5));
}

DELTAARRAY_INLINE PoseCovariance PoseEstimator::covariance(double t) const {
  const double dt = stepTo(t, "PoseEstimator::covariance");
  PoseCovariance p = covariance_;
  predictCovariance(p, dt);
  return p;
}

DELTAARRAY_INLINE Pose2 PoseEstimator::poseFor(double t, HoldPolicy policy) const {
  DELTAARRAY_CHECK(policy != HoldPolicy::kUnset,
                   "PoseEstimator::poseFor: a hold policy must be stated (kHoldLast or "
                   "kPredict), got kUnset");
  const Pose2 predicted = estimate(t);  // validates t and the initialisation
  return policy == HoldPolicy::kHoldLast ? last_.pose : predicted;
}

DELTAARRAY_INLINE double PoseEstimator::age(double t) const {
  checkTime(t, "PoseEstimator::age", "time t (s)");
  return t - time_;
}

DELTAARRAY_INLINE void PoseEstimator::initialize(const PoseMeasurement& m) {
  state_ << m.pose.x, m.pose.y, wrapAngle(m.pose.yaw), 0.0, 0.0, 0.0;
  const double sp = options_.positionNoise, sh = options_.headingNoise;
  const double sv = options_.initialVelocityStd, sw = options_.initialAngularVelocityStd;
  covariance_.setZero();
  covariance_.diagonal() << sp * sp, sp * sp, sh * sh, sv * sv, sv * sv, sw * sw;
  time_ = m.captureTime;
  last_ = m;
  initialized_ = true;
}

DELTAARRAY_INLINE double PoseEstimator::stepTo(double t, const char* where) const {
  DELTAARRAY_CHECK(initialized_, where << ": no measurement yet (check initialized())");
  checkTime(t, where, "time t (s)");
  DELTAARRAY_CHECK(t >= time_, where << ": time t must be >= time() = " << time_
                                     << " s (the capture time of the last measurement "
                                        "used; the filter holds no past), got "
                                     << t);
  return t - time_;
}

DELTAARRAY_INLINE void PoseEstimator::predictInPlace(double dt) {
  state_.head<3>() += dt * state_.tail<3>();
  state_(2) = wrapAngle(state_(2));
  predictCovariance(covariance_, dt);
}

DELTAARRAY_INLINE void PoseEstimator::predictCovariance(PoseCovariance& p, double dt) const {
  if (dt == 0.0) return;
  const Mat3 a = p.topLeftCorner<3, 3>(), b = p.topRightCorner<3, 3>(),
             d = p.bottomRightCorner<3, 3>();
  // [A B; B^T D] -> [A + dt (B + B^T) + dt^2 D,  B + dt D;  (.)^T,  D]
  const Mat3 bd = b + dt * d;
  p.topLeftCorner<3, 3>() = a + dt * (b + b.transpose()) + dt * dt * d;
  p.topRightCorner<3, 3>() = bd;
  p.bottomLeftCorner<3, 3>() = bd.transpose();
  const Vec3 qc(options_.accelerationDensity, options_.accelerationDensity,
                options_.angularAccelerationDensity);
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  for (int i = 0; i < 3; ++i) {
    p(i, i) += qc(i) * dt3 / 3.0;
    p(i, i + 3) += qc(i) * dt2 / 2.0;
    p(i + 3, i) += qc(i) * dt2 / 2.0;
    p(i + 3, i + 3) += qc(i) * dt;
  }
}

DELTAARRAY_INLINE void PoseEstimator::correct(const Pose2& z) {
  const Vec3 innovation(z.x - state_(0), z.y - state_(1), wrapAngle(z.yaw - state_(2)));
  const double sp2 = options_.positionNoise * options_.positionNoise;
  const double sh2 = options_.headingNoise * options_.headingNoise;
  const Vec3 r(sp2, sp2, sh2);
  Mat3 s = covariance_.topLeftCorner<3, 3>();
  s.diagonal() += r;
  // K = P H^T S^-1 = P.leftCols<3>() S^-1 (S symmetric positive definite).
  const Eigen::Matrix<double, 6, 3> k =
      s.llt().solve(covariance_.leftCols<3>().transpose()).transpose();
  state_ += k * innovation;
  state_(2) = wrapAngle(state_(2));
  // Joseph form: (I - K H) P (I - K H)^T + K R K^T.
  PoseCovariance ikh = PoseCovariance::Identity();
  ikh.leftCols<3>() -= k;
  PoseCovariance p = ikh * covariance_ * ikh.transpose();
  p.noalias() += k * r.asDiagonal() * k.transpose();
  covariance_ = 0.5 * (p + p.transpose());
}

DELTAARRAY_INLINE void checkCameraLoop(const CameraOptions& camera, HoldPolicy policy,
                                       double tickLength) {
  camera.validate();
  checkPositive(tickLength, "checkCameraLoop", "tickLength (s)");
  DELTAARRAY_CHECK(policy != HoldPolicy::kUnset || camera.framePeriod() <= tickLength,
                   "checkCameraLoop: the camera's frame period 1 / rate = "
                       << camera.framePeriod() << " s (rate " << camera.rate
                       << " /s) is longer than the control tick " << tickLength
                       << " s, so some ticks get no frame: state a hold policy "
                          "(HoldPolicy::kHoldLast or HoldPolicy::kPredict), got kUnset");
}
#endif

}  // namespace deltaarray
