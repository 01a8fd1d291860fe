#pragma once
/// @file
/// A simulated overhead camera that measures the carried object's planar pose: frames at a
/// fixed rate, delivered a fixed latency after their capture, with Gaussian noise in position
/// and heading and frames that are lost at random (issue 14, item 3). Engine-agnostic: it is
/// fed the true pose over time (from any engine's ObjectSample) and hands out
/// PoseMeasurement s, the input of the PoseEstimator (control/pose_estimator.hpp) the closed
/// loop runs on. MultiPartCamera sees N parts and reports them as shape-labelled detections in
/// a shuffled order, for a tracker to associate (control/part_tracker.hpp; issue 28, item 4).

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

/// One part as the camera saw it in one frame of a MultiPartCamera.
struct PartDetection {
  /// The measured pose, with the frame's capture and arrival times and number (as a
  /// PoseMeasurement, so that a track's PoseEstimator fuses it as it is).
  PoseMeasurement measurement;
  /// The detector's shape class: which shape the part looks like (an int label >= 0), not
  /// which part it is; parts of the same shape share it.
  int shapeClass = 0;
  /// For scoring only: the index of the part the detection came from (the order of the true
  /// poses fed to observe()). A controller must not use it: a real camera does not know it,
  /// and a tracker that read it would never swap identities. It is there so that a test or an
  /// experiment can count identity swaps (control/part_tracker.hpp countIdentitySwaps).
  int truePart = -1;
};

/// One frame of a MultiPartCamera as it is handed out: the detections of the parts that were
/// not dropped, in the camera's shuffled order. A view into the camera's buffer: valid only
/// during the deliver() callback that receives it (copy what must outlive it). A test may
/// also point one at detections of its own (PartTracker::update takes any frame).
struct DetectionFrame {
  double captureTime = 0.0;  ///< when the frame was exposed, s
  double arrivalTime = 0.0;  ///< when it reaches the controller, s (captureTime + latency)
  std::int64_t frame = 0;    ///< frame number k: captureTime = startTime + k / rate
  const PartDetection* detections = nullptr;  ///< the first of size() detections
  std::size_t count = 0;                      ///< how many (0: every part was dropped)

  /// The number of detections.
  std::size_t size() const { return count; }
  /// Detection @p i (< size(), not checked).
  const PartDetection& operator[](std::size_t i) const { return detections[i]; }
  /// The first detection (range-for over the frame).
  const PartDetection* begin() const { return detections; }
  /// One past the last detection.
  const PartDetection* end() const { return detections + count; }
};

namespace detail {

/// The machinery of SimulatedCamera and MultiPartCamera, which differ only in how many parts
/// they see and what they hand out: the frame clock, the truth interpolated between calls,
/// the noise and dropout draws, the shuffle and the ring buffer of frames in flight. @p names
/// are the public class's function names, which its error messages carry.
class CameraCore {
 public:
  /// The public function names an error message starts with.
  struct Names {
    const char* observe;  ///< e.g. "SimulatedCamera::observe"
    const char* poll;     ///< e.g. "SimulatedCamera::poll"
  };

  /// @p shapeClasses: one per part (>= 1 parts), validated by the caller.
  CameraCore(const CameraOptions& options, std::vector<int> shapeClasses, Names names)
      : options_(options), names_(names), rng_(options.seed), classes_(std::move(shapeClasses)) {
    options.validate();
    const std::size_t n = classes_.size();
    const double inFlight = std::ceil(options.latency * options.rate);
    slots_.resize(static_cast<std::size_t>(inFlight < 1024.0 ? inFlight : 1024.0) + 4);
    detections_.resize(slots_.size() * n);
    lastTruths_.resize(n);
    lost_.resize(n);
    noise_.resize(3 * n);
    order_.resize(n);
  }

  std::size_t parts() const { return classes_.size(); }
  int shapeClass(std::size_t i) const { return classes_[i]; }

  /// Feeds the true poses (one per part) at @p t; captures every frame due. Validates
  /// everything before it changes anything.
  void observe(double t, const Pose2* truths, std::size_t n) {
    checkTime(t, names_.observe, "time t (s)");
    DELTAARRAY_CHECK(n == parts(), names_.observe << ": expected one true pose per part, "
                                                  << parts() << ", got " << n);
    DELTAARRAY_CHECK(truths != nullptr,
                     names_.observe << ": expected the true poses, got a null pointer");
    for (std::size_t i = 0; i < n; ++i)
      checkPose(truths[i], names_.observe, "true pose");
    const bool first = !observed_;
    if (first) {
      nextFrame_ = firstFrameAtOrAfter(t);
    } else {
      DELTAARRAY_CHECK(t >= lastTime_, names_.observe << ": time must not go backwards, got " << t
                                                      << " after " << lastTime_);
    }
    // On the first call only a frame at exactly t is due, and for t == t_prev none is.
    for (double tk = captureTime(nextFrame_); tk <= t; tk = captureTime(++nextFrame_))
      capture(nextFrame_, tk, first, first ? 0.0 : (tk - lastTime_) / (t - lastTime_), truths);
    observed_ = true;
    lastTime_ = t;
    for (std::size_t i = 0; i < n; ++i)
      lastTruths_[i] = truths[i];
  }

  /// Checks a poll or deliver time @p t (@p where names the caller); remembers it.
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

  /// The oldest frame not handed out yet if it has arrived by @p t (checked by
  /// checkPollTime), removed from the buffer, or false. The frame's detections stay readable
  /// until the next observe().
  bool pop(double t, DetectionFrame& out) {
    if (count_ == 0 || slots_[head_].arrivalTime > t) return false;
    const Slot& s = slots_[head_];
    out.captureTime = s.captureTime;
    out.arrivalTime = s.arrivalTime;
    out.frame = s.frame;
    out.detections = detections_.data() + head_ * parts();
    out.count = s.count;
    head_ = (head_ + 1) % slots_.size();
    --count_;
    pendingDetections_ -= s.count;
    ++framesDelivered_;
    detectionsDelivered_ += static_cast<std::int64_t>(s.count);
    return true;
  }

  double captureTime(std::int64_t k) const {
    return options_.startTime + static_cast<double>(k) / options_.rate;
  }
  std::int64_t framesCaptured() const { return captured_; }
  std::int64_t detectionsDropped() const { return dropped_; }
  std::int64_t framesDelivered() const { return framesDelivered_; }
  std::int64_t detectionsDelivered() const { return detectionsDelivered_; }
  std::size_t pendingFrames() const { return count_; }
  std::size_t pendingDetections() const { return pendingDetections_; }
  const CameraOptions& options() const { return options_; }

 private:
  struct Slot {
    double captureTime = 0.0;
    double arrivalTime = 0.0;
    std::int64_t frame = 0;
    std::size_t count = 0;
  };

  std::int64_t firstFrameAtOrAfter(double t) const {
    if (t <= options_.startTime) return 0;
    const double k = std::ceil((t - options_.startTime) * options_.rate);
    DELTAARRAY_CHECK(k < 9.0e15, names_.observe << ": time t = " << t
                                                << " s is too many frames after startTime = "
                                                << options_.startTime << " s");
    auto frame = static_cast<std::int64_t>(k);
    // The product rounds; settle on the first frame with captureTime >= t exactly.
    while (frame > 0 && captureTime(frame - 1) >= t)
      --frame;
    while (captureTime(frame) < t)
      ++frame;
    return frame;
  }

  // Frame k at tk: per part in index order one uniform (its dropout) and three normals (x, y,
  // heading), then n - 1 draws of the shuffle (none for one part: the one-part camera's
  // stream), all drawn whether or not a part is dropped.
  void capture(std::int64_t k, double tk, bool first, double s, const Pose2* truths) {
    ++captured_;
    const std::size_t n = parts();
    for (std::size_t i = 0; i < n; ++i) {
      lost_[i] = rng_.uniform01() < options_.dropoutProbability;
      noise_[3 * i] = rng_.normal();
      noise_[3 * i + 1] = rng_.normal();
      noise_[3 * i + 2] = rng_.normal();
    }
    // Fisher-Yates over every part (not only the visible ones: the number of draws must not
    // depend on the dropouts).
    for (std::size_t i = 0; i < n; ++i)
      order_[i] = i;
    for (std::size_t i = n; i-- > 1;)
      std::swap(order_[i], order_[static_cast<std::size_t>(rng_.below(i + 1))]);
    if (count_ == slots_.size()) grow();
    const std::size_t slot = (head_ + count_) % slots_.size();
    PartDetection* out = detections_.data() + slot * n;
    std::size_t seen = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = order_[j];
      if (lost_[i]) {
        ++dropped_;
        continue;
      }
      const Pose2 truth = first ? truths[i] : interpolate(lastTruths_[i], truths[i], s);
      PartDetection& d = out[seen++];
      d.measurement.captureTime = tk;
      d.measurement.arrivalTime = tk + options_.latency;
      d.measurement.pose = Pose2(truth.x + options_.positionNoise * noise_[3 * i],
                                 truth.y + options_.positionNoise * noise_[3 * i + 1],
                                 wrapAngle(truth.yaw + options_.headingNoise * noise_[3 * i + 2]));
      d.measurement.frame = k;
      d.shapeClass = classes_[i];
      d.truePart = static_cast<int>(i);
    }
    Slot& sl = slots_[slot];
    sl.captureTime = tk;
    sl.arrivalTime = tk + options_.latency;
    sl.frame = k;
    sl.count = seen;
    ++count_;
    pendingDetections_ += seen;
  }

  void grow() {  // double the ring, keeping capture order
    const std::size_t n = parts(), size = slots_.size();
    std::vector<Slot> slots(2 * size);
    std::vector<PartDetection> detections(2 * size * n);
    for (std::size_t i = 0; i < count_; ++i) {
      const std::size_t from = (head_ + i) % size;
      slots[i] = slots_[from];
      for (std::size_t j = 0; j < n; ++j)
        detections[i * n + j] = detections_[from * n + j];
    }
    slots_ = std::move(slots);
    detections_ = std::move(detections);
    head_ = 0;
  }

  CameraOptions options_;
  Names names_;
  Rng rng_;
  std::vector<int> classes_;
  std::vector<Slot> slots_;                // ring buffer of frames in flight, capture order
  std::vector<PartDetection> detections_;  // slot i's detections at [i n, i n + count)
  std::vector<Pose2> lastTruths_;          // the previous observe()'s truths
  std::vector<char> lost_;                 // per part, this frame (scratch)
  std::vector<double> noise_;              // per part x, y, heading normals (scratch)
  std::vector<std::size_t> order_;         // this frame's report order (scratch)
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::size_t pendingDetections_ = 0;
  bool observed_ = false;
  double lastTime_ = 0.0;
  double lastPoll_ = -std::numeric_limits<double>::infinity();
  std::int64_t nextFrame_ = 0;
  std::int64_t captured_ = 0;
  std::int64_t dropped_ = 0;
  std::int64_t framesDelivered_ = 0;
  std::int64_t detectionsDelivered_ = 0;
};

}  // namespace detail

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
///
/// It is the one-part case of MultiPartCamera (the same machinery, detail::CameraCore, with
/// one part: a frame's draws are then exactly the four above, and a dropped frame is not
/// handed out).
class SimulatedCamera {
 public:
  /// @throws invalid_argument for invalid @p options (CameraOptions::validate).
  explicit SimulatedCamera(const CameraOptions& options)
      : core_(options, std::vector<int>(1, 0),
              {"SimulatedCamera::observe", "SimulatedCamera::poll"}) {}

  /// Feeds the true pose @p truth at time @p t (s) and captures every frame whose capture
  /// time lies in (t_prev, t] (t_prev: the previous call; the first call captures a frame at
  /// exactly t only), with the truth interpolated between the two calls. Allocation-free
  /// unless more than the buffer's frames are in flight.
  /// @throws invalid_argument for a @p t outside the time range or a @p truth outside the
  ///   position range (core/ranges.hpp), or a @p t earlier than the previous call's (t equal
  ///   to it is fine: the truth there is replaced).
  void observe(double t, const Pose2& truth) { core_.observe(t, &truth, 1); }

  /// observe(s.t, the sample's planar pose: centre x, y and heading()).
  void observe(const ObjectSample& s) { observe(s.t, Pose2(s.position.head<2>(), s.heading())); }

  /// The oldest measurement delivered by time @p t (arrivalTime <= t) that was not handed out
  /// yet, or nothing. Allocation-free.
  /// @throws invalid_argument for a non-finite @p t, a @p t earlier than the previous poll or
  ///   deliver, or a @p t whose frames were not captured yet (t - latency later than the last
  ///   observe(): call observe(t, truth) first, or frames would arrive late).
  std::optional<PoseMeasurement> poll(double t) {
    core_.checkPollTime(t, "SimulatedCamera::poll");
    DetectionFrame f;
    while (core_.pop(t, f)) {
      if (f.count == 1) return f.detections[0].measurement;  // else: the frame was dropped
    }
    return std::nullopt;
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
  double captureTime(std::int64_t k) const { return core_.captureTime(k); }
  /// Frames whose capture time has passed since the first observe(), dropped ones included.
  std::int64_t framesCaptured() const { return core_.framesCaptured(); }
  /// Of those, the frames lost to dropouts.
  std::int64_t framesDropped() const { return core_.detectionsDropped(); }
  /// Measurements handed out by poll(), deliver() or drain().
  std::int64_t framesDelivered() const { return core_.detectionsDelivered(); }
  /// Measurements captured and not handed out yet (in flight or due).
  std::size_t pending() const { return core_.pendingDetections(); }
  const CameraOptions& options() const { return core_.options(); }

 private:
  detail::CameraCore core_;
};

/// A camera that sees N parts (issue 28, item 4): each frame reports one PartDetection per
/// part that is not dropped, with the part's pose measured as SimulatedCamera measures its
/// one (the same frame clock, latency, interpolation between calls and noise model) and the
/// detector's shape class, in a shuffled order (a camera does not report parts in a fixed
/// order: a tracker must associate them). Each detection is dropped independently with the
/// dropout probability; a frame in which every part was dropped is handed out empty (it
/// still says that frame k was taken).
///
/// Every frame draws, in this order, for each part in index order one uniform (its dropout)
/// and three normals (x, y, heading), then N - 1 uniform integers (a Fisher-Yates shuffle of
/// all N parts; the visible ones are reported in the shuffled order), all from one Rng seeded
/// with options.seed and all drawn whatever is dropped: the same seed gives bit-identical
/// frames, and a part's noise does not depend on the dropout probability or the tick length.
/// With N = 1 the draws are SimulatedCamera's.
///
/// Each detection carries, for scoring only, the index of the part it came from
/// (PartDetection::truePart); a controller must not use it.
///
/// Frames are handed out in capture order by deliver(), as views into a ring buffer sized at
/// construction for latency x rate + 4 frames of N detections, which grows only if more are in
/// flight at once (a tick longer than the latency): otherwise nothing allocates after
/// construction.
class MultiPartCamera {
 public:
  /// @param options the camera (CameraOptions::validate).
  /// @param shapeClasses the shape class of each part (>= 0), one per part (>= 1 parts); part
  ///   i is the i-th true pose fed to observe().
  /// @throws invalid_argument for invalid @p options, no parts, or a negative shape class.
  MultiPartCamera(const CameraOptions& options, std::vector<int> shapeClasses)
      : core_(options, checkedClasses(std::move(shapeClasses)),
              {"MultiPartCamera::observe", "MultiPartCamera::deliver"}) {}

  /// Feeds the true poses @p truths[0 .. n) of the parts at time @p t (s) and captures every
  /// frame whose capture time lies in (t_prev, t], as SimulatedCamera::observe. Allocation-free
  /// unless more than the buffer's frames are in flight.
  /// @throws invalid_argument for @p n other than parts(), a @p t outside the time range, a
  ///   pose outside the position range (core/ranges.hpp), or a @p t earlier than the previous
  ///   call's. Nothing is changed then.
  void observe(double t, const Pose2* truths, std::size_t n) { core_.observe(t, truths, n); }
  /// observe(t, truths.data(), truths.size()).
  void observe(double t, const std::vector<Pose2>& truths) {
    observe(t, truths.data(), truths.size());
  }

  /// Calls @p onFrame(const DetectionFrame&) for every frame delivered by @p t (arrivalTime
  /// <= t) and not handed out yet, in capture order, empty frames included; returns how many.
  /// The frame is a view, valid during the call only (@p onFrame must not call observe()).
  /// Allocation-free.
  /// @throws invalid_argument for a non-finite @p t, a @p t earlier than the previous
  ///   deliver(), or a @p t whose frames were not captured yet (t - latency later than the
  ///   last observe()).
  template <typename F>
  int deliver(double t, F&& onFrame) {
    core_.checkPollTime(t, "MultiPartCamera::deliver");
    int n = 0;
    for (DetectionFrame f; core_.pop(t, f); ++n)
      onFrame(static_cast<const DetectionFrame&>(f));
    return n;
  }

  /// The number of parts N.
  std::size_t parts() const { return core_.parts(); }
  /// The shape class of part @p i. @throws invalid_argument for @p i outside [0, parts()).
  int shapeClass(std::size_t i) const {
    checkIndex(static_cast<long>(i), static_cast<long>(parts()), "MultiPartCamera::shapeClass",
               "part index");
    return core_.shapeClass(i);
  }
  /// Capture time of frame @p k: startTime + k / rate, s.
  double captureTime(std::int64_t k) const { return core_.captureTime(k); }
  /// Frames whose capture time has passed since the first observe().
  std::int64_t framesCaptured() const { return core_.framesCaptured(); }
  /// Detections lost to dropouts (of framesCaptured() x parts()).
  std::int64_t detectionsDropped() const { return core_.detectionsDropped(); }
  /// Frames handed out by deliver(), empty ones included.
  std::int64_t framesDelivered() const { return core_.framesDelivered(); }
  /// Detections in the frames handed out.
  std::int64_t detectionsDelivered() const { return core_.detectionsDelivered(); }
  /// Frames captured and not handed out yet (in flight or due).
  std::size_t pendingFrames() const { return core_.pendingFrames(); }
  const CameraOptions& options() const { return core_.options(); }

 private:
  static std::vector<int> checkedClasses(std::vector<int> classes) {
    DELTAARRAY_CHECK(!classes.empty(),
                     "MultiPartCamera: expected at least one part's shape class, got none");
    for (std::size_t i = 0; i < classes.size(); ++i) {
      DELTAARRAY_CHECK(classes[i] >= 0, "MultiPartCamera: shape class of part "
                                            << i << " must be >= 0, got " << classes[i]);
    }
    return classes;
  }

  detail::CameraCore core_;
};

}  // namespace deltaarray
