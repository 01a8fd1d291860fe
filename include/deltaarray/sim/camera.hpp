#pragma once
/// @file
/// A simulated overhead camera that measures the carried object's planar pose: frames at a
/// fixed rate, delivered a fixed latency after their capture, with Gaussian noise in position
/// and heading and frames that are lost at random (issue 14, item 3). Engine-agnostic: it is
/// fed the true pose over time (from any engine's ObjectSample) and hands out
/// PoseMeasurement s, the input of the PoseEstimator (control/pose_estimator.hpp) the closed
/// loop runs on.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object_trajectory.hpp"

namespace deltaarray {

/// One pose measurement of the object: what the camera saw at captureTime, handed over at
/// arrivalTime (>= captureTime). The pose describes the past: a consumer at time t must not
/// read it as the pose at t (PoseEstimator predicts it forward).
struct PoseMeasurement {
  double captureTime = 0.0;  ///< when the frame was exposed, s
  double arrivalTime = 0.0;  ///< when it reaches the controller, s (captureTime + latency)
  Pose2 pose;                ///< measured world_T_object (x, y, m; heading, rad in (-pi, pi])
  std::int64_t frame = 0;    ///< frame number k: captureTime = startTime + k / rate
};

/// Settings of a SimulatedCamera. The defaults are issue 14's "camera above": 30 Hz, 50 ms
/// latency, 0.5 mm per axis and 0.5 deg of noise; no dropouts unless asked for.
struct CameraOptions {
  double rate = 30.0;                       ///< frames per second (> 0)
  double latency = 0.05;                    ///< capture to delivery, s (>= 0)
  double positionNoise = 0.0005;            ///< standard deviation per axis (x, y), m (>= 0)
  double headingNoise = 0.5 * kPi / 180.0;  ///< standard deviation of the heading, rad (>= 0)
  double dropoutProbability = 0.0;          ///< each frame is lost with this probability, [0, 1]
  /// Capture time of frame 0, s (within +-kMaxTimeS, core/ranges.hpp): the frame clock's
  /// phase.
  double startTime = 0.0;
  std::uint64_t seed = 0;  ///< seeds the noise and the dropouts

  /// The time between frames, 1 / rate, s.
  double framePeriod() const { return 1.0 / rate; }

  /// @throws invalid_argument for a rate that is not finite and > 0, a latency or a noise that
  ///   is negative or not finite, a dropout probability outside [0, 1] (or NaN), a startTime
  ///   outside the time range.
  void validate() const {
    checkPositive(rate, "CameraOptions", "rate (frames/s)");
    checkNonNegative(latency, "CameraOptions", "latency (s)");
    checkNonNegative(positionNoise, "CameraOptions", "positionNoise (m)");
    checkNonNegative(headingNoise, "CameraOptions", "headingNoise (rad)");
    checkInRange(dropoutProbability, 0.0, 1.0, "CameraOptions", "dropoutProbability");
    checkTime(startTime, "CameraOptions", "startTime (s)");
  }
};

/// A camera that captures frame k at t_k = startTime + k / rate and delivers it at
/// t_k + latency, unless it is dropped (probability dropoutProbability, independently per
/// frame), with the pose
/// @code
/// x_m = x(t_k) + sigma_p n_x,   y_m = y(t_k) + sigma_p n_y,   yaw_m = wrap(yaw(t_k) + sigma_h n_h)
/// @endcode
/// for independent standard normal n_x, n_y, n_h.
///
/// The true pose is fed with observe(t, truth), once per control tick. A frame whose capture
/// time falls in (t_prev, t] of two consecutive calls sees the truth interpolated linearly
/// between them (position along the segment, heading by the shorter turn: core/pose.hpp
/// interpolate), so the frame clock is independent of the tick: frames are exactly 1 / rate
/// apart whatever the tick length, and the interpolation error is at most a dt^2 / 8 for an
/// acceleration a over a tick dt (4e-9 m at 1 m/s^2 and 0.25 ms). The heading must turn by
/// less than pi between calls. Frames before the first observe() are not captured (the
/// camera was not watching); a frame at exactly the first call's time is.
///
/// Every frame draws, in this order, one uniform number (the dropout) and three normals
/// (x, y, heading), from one Rng seeded with options.seed, also when it is dropped: the same
/// seed gives bit-identical measurements, frame k's noise does not depend on the tick length,
/// and a dropped frame does not shift the noise of the frames after it (so the noise of a
/// frame does not depend on the dropout probability either).
///
/// Measurements are handed out in capture order by poll() (one) or deliver() (all due).
/// Frames in flight sit in a ring buffer sized at construction for latency x rate frames,
/// which grows only if a single observe() captures more: after warm-up nothing allocates.
class SimulatedCamera {
 public:
  /// @throws invalid_argument for invalid @p options (CameraOptions::validate).
  explicit SimulatedCamera(const CameraOptions& options) : options_(options), rng_(options.seed) {
    options.validate();
    const double inFlight = std::ceil(options.latency * options.rate);
    buffer_.resize(static_cast<std::size_t>(inFlight < 1024.0 ? inFlight : 1024.0) + 4);
  }

  /// Feeds the true pose @p truth at time @p t (s) and captures every frame whose capture
  /// time lies in (t_prev, t] (t_prev: the previous call; the first call captures a frame at
  /// exactly t only), with the truth interpolated between the two calls. Allocation-free
  /// unless more than the buffer's frames are in flight.
  /// @throws invalid_argument for a @p t outside the time range or a @p truth outside the
  ///   position range (core/ranges.hpp), or a @p t earlier than the previous call's (t equal
  ///   to it is fine: the truth there is replaced).
  void observe(double t, const Pose2& truth) {
    checkTime(t, "SimulatedCamera::observe", "time t (s)");
    checkPose(truth, "SimulatedCamera::observe", "true pose");
    const bool first = !observed_;
    if (first) {
      nextFrame_ = firstFrameAtOrAfter(t);
    } else {
      DELTAARRAY_CHECK(t >= lastTime_, "SimulatedCamera::observe: time must not go backwards, got "
                                           << t << " after " << lastTime_);
    }
    // On the first call only a frame at exactly t is due, and for t == t_prev none is.
    for (double tk = captureTime(nextFrame_); tk <= t; tk = captureTime(++nextFrame_)) {
      const Pose2 seen =
          first ? truth : interpolate(lastTruth_, truth, (tk - lastTime_) / (t - lastTime_));
      capture(nextFrame_, tk, seen);
    }
    observed_ = true;
    lastTime_ = t;
    lastTruth_ = truth;
  }

  /// observe(s.t, the sample's planar pose: centre x, y and heading()).
  void observe(const ObjectSample& s) { observe(s.t, Pose2(s.position.head<2>(), s.heading())); }

  /// The oldest measurement delivered by time @p t (arrivalTime <= t) that was not handed out
  /// yet, or nothing. Allocation-free.
  /// @throws invalid_argument for a non-finite @p t, a @p t earlier than the previous poll or
  ///   deliver, or a @p t whose frames were not captured yet (t - latency later than the last
  ///   observe(): call observe(t, truth) first, or frames would arrive late).
  std::optional<PoseMeasurement> poll(double t) {
    checkPollTime(t, "SimulatedCamera::poll");
    if (count_ == 0 || buffer_[head_].arrivalTime > t) return std::nullopt;
    PoseMeasurement m = buffer_[head_];
    head_ = (head_ + 1) % buffer_.size();
    --count_;
    ++delivered_;
    return m;
  }

  /// Calls @p onMeasurement(const PoseMeasurement&) for every measurement delivered by @p t
  /// and not handed out yet, in capture order; returns how many. Allocation-free.
  /// @throws invalid_argument as poll().
  template <typename F>
  int deliver(double t, F&& onMeasurement) {
    int n = 0;
    for (std::optional<PoseMeasurement> m = poll(t); m; m = poll(t)) {
      onMeasurement(*m);
      ++n;
    }
    return n;
  }

  /// Every measurement delivered by @p t and not handed out yet, in capture order (allocates
  /// the vector: for tests and scripts; a control loop uses poll() or deliver()).
  /// @throws invalid_argument as poll().
  std::vector<PoseMeasurement> drain(double t) {
    std::vector<PoseMeasurement> out;
    deliver(t, [&out](const PoseMeasurement& m) { out.push_back(m); });
    return out;
  }

  /// Capture time of frame @p k: startTime + k / rate, s.
  double captureTime(std::int64_t k) const {
    return options_.startTime + static_cast<double>(k) / options_.rate;
  }
  /// Frames whose capture time has passed since the first observe(), dropped ones included.
  std::int64_t framesCaptured() const { return captured_; }
  /// Of those, the frames lost to dropouts.
  std::int64_t framesDropped() const { return dropped_; }
  /// Measurements handed out by poll(), deliver() or drain().
  std::int64_t framesDelivered() const { return delivered_; }
  /// Measurements captured and not handed out yet (in flight or due).
  std::size_t pending() const { return count_; }
  const CameraOptions& options() const { return options_; }

 private:
  std::int64_t firstFrameAtOrAfter(double t) const {
    if (t <= options_.startTime) return 0;
    const double k = std::ceil((t - options_.startTime) * options_.rate);
    DELTAARRAY_CHECK(k < 9.0e15, "SimulatedCamera::observe: time t = "
                                     << t << " s is too many frames after startTime = "
                                     << options_.startTime << " s");
    auto frame = static_cast<std::int64_t>(k);
    // The product rounds; settle on the first frame with captureTime >= t exactly.
    while (frame > 0 && captureTime(frame - 1) >= t)
      --frame;
    while (captureTime(frame) < t)
      ++frame;
    return frame;
  }

  void capture(std::int64_t k, double tk, const Pose2& truth) {
    ++captured_;
    const bool lost = rng_.uniform01() < options_.dropoutProbability;
    const double nx = rng_.normal(), ny = rng_.normal(), nh = rng_.normal();
    if (lost) {
      ++dropped_;
      return;
    }
    PoseMeasurement m;
    m.captureTime = tk;
    m.arrivalTime = tk + options_.latency;
    m.pose = Pose2(truth.x + options_.positionNoise * nx, truth.y + options_.positionNoise * ny,
                   wrapAngle(truth.yaw + options_.headingNoise * nh));
    m.frame = k;
    push(m);
  }

  void push(const PoseMeasurement& m) {
    if (count_ == buffer_.size()) {  // grow, keeping capture order
      std::vector<PoseMeasurement> bigger(2 * buffer_.size());
      for (std::size_t i = 0; i < count_; ++i)
        bigger[i] = buffer_[(head_ + i) % buffer_.size()];
      buffer_ = std::move(bigger);
      head_ = 0;
    }
    buffer_[(head_ + count_) % buffer_.size()] = m;
    ++count_;
  }

  void checkPollTime(double t, const char* where) {
    checkFinite(t, where, "time t (s)");
    DELTAARRAY_CHECK(t >= lastPoll_,
                     where << ": time must not go backwards, got " << t << " after " << lastPoll_);
    DELTAARRAY_CHECK(observed_ && t - options_.latency <= lastTime_,
                     where << ": frames due by t = " << t << " s are captured up to t - latency = "
                           << t - options_.latency << " s, but the truth was observed only up to "
                           << (observed_ ? lastTime_ : -std::numeric_limits<double>::infinity())
                           << " s (call observe(t, truth) first)");
    lastPoll_ = t;
  }

  CameraOptions options_;
  Rng rng_;
  std::vector<PoseMeasurement> buffer_;  // ring buffer of frames in flight, capture order
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  bool observed_ = false;
  double lastTime_ = 0.0;
  Pose2 lastTruth_;
  double lastPoll_ = -std::numeric_limits<double>::infinity();
  std::int64_t nextFrame_ = 0;
  std::int64_t captured_ = 0;
  std::int64_t dropped_ = 0;
  std::int64_t delivered_ = 0;
};

}  // namespace deltaarray
