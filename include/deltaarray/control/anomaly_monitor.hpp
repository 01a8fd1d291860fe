#pragma once
/// @file
/// A DeltaAnomalyScore in a closed loop: the recorder of the commands and the score fed from
/// the measured poses or a PoseEstimator.

#include <Eigen/Core>

#include "deltaarray/control/contact_command_recorder.hpp"
#include "deltaarray/control/delta_anomaly_score.hpp"
#include "deltaarray/control/pose_estimator.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object.hpp"

namespace deltaarray {

/// Settings of an AnomalyMonitor.
struct AnomalyMonitorOptions {
  AnomalyScoreOptions score;  ///< the score's settings
  /// Ticks per observation (>= 1). With pose differences, a window must not straddle a change
  /// of the phase group in stance (the two-phase gait at 0.05 s ticks and a 0.5 s period: 1
  /// or 5).
  int window = 1;
  /// Observe the object's velocity at each tick's end against the tick's commands instead of
  /// its pose difference over each window (measured worse: docs/results.md).
  bool velocity = false;
  int substeps = 10;      ///< ContactCommandRecorder's substeps per tick (>= 1)
  double zContact = 0.0;  ///< ContactCommandRecorder's contact height, m
  /// Windows kept while a camera's estimate catches up with their end (>= 1); beyond it the
  /// oldest is dropped (counted in AnomalyMonitor::dropped()).
  int maxPending = 8;

  /// @throws invalid_argument naming @p where for a value outside the ranges above.
  void validate(const char* where) const {
    score.validate(where);
    DELTAARRAY_CHECK(window >= 1, where << ": window must be >= 1 tick, got " << window);
    DELTAARRAY_CHECK(maxPending >= 1, where << ": maxPending must be >= 1, got " << maxPending);
  }
};

/// A DeltaAnomalyScore hooked into a closed loop: after every tick it records what the
/// controller commanded (ContactCommandRecorder), and feeds the score the object's motion over
/// each window from the measured poses, or from a PoseEstimator, whose estimate of a window's
/// end waits until a camera frame captured after it has been fused (the filter's state then
/// predicted back to the end: the camera's latency is waited out, not extrapolated).
///
/// Use, per rollout (e.g. in a TranslationJob's feedback, which sees the field that drove the
/// tick before the law measures):
/// @code
/// AnomalyMonitor<Controller> monitor(prototype, object);
/// monitor.start(0.0, start);
/// job.feedback = [&](const ObjectSample& s, Field& f) {
///   const Pose2 truth(s.position.x(), s.position.y(), s.heading());
///   monitor.tick(f, s.t, truth, truth, Twist2(s.linearVelocity.head<2>(), s.angularVelocity.z()));
///   f.measure(truth);
/// };
/// ... monitor.score().ranking();
/// @endcode
/// Nothing allocates after construction.
template <typename Controller>
class AnomalyMonitor {
 public:
  using Field = typename Controller::FieldType;
  using Grid = typename Controller::GridType;
  static constexpr int kSize = Controller::kSize;

  /// For a controller like @p prototype carrying @p object. Allocates (once).
  /// @throws invalid_argument for invalid options or object.
  AnomalyMonitor(const Controller& prototype, const ObjectSpec& object,
                 const AnomalyMonitorOptions& options = {})
      : options_((options.validate("AnomalyMonitor"), options)),
        recorder_(prototype, object, options.substeps, options.zContact),
        score_(prototype.grid(), options.score) {
    pending_.resize(static_cast<std::size_t>(options.maxPending));
    for (Window& w : pending_) {
      w.commanded.setZero(kSize, 2);
      w.points.setZero(kSize, 2);
      w.weights.setZero(kSize);
    }
  }

  /// A rollout starts at time @p t with the object at @p observed (the controller's first
  /// observation); the score is reset.
  /// @throws invalid_argument as ContactCommandRecorder::start.
  void start(double t, const Pose2& observed) {
    recorder_.start(t, observed);
    score_.reset();
    ticks_ = 0;
    head_ = count_ = 0;
    dropped_ = 0;
    resync_ = false;
    boundary_ = observed;
    since_ = t;
  }

  /// After the tick that ended at @p t (s), driven by @p field: @p observed is what the
  /// controller observed then (ArrayController::observeObject), @p measured the object's pose
  /// and @p velocity its twist at t (perfect sensing). Allocation-free.
  /// @throws invalid_argument as ContactCommandRecorder::record and DeltaAnomalyScore::observe.
  void tick(const Field& field, double t, const Pose2& observed, const Pose2& measured,
            const Twist2& velocity) {
    recorder_.record(field, t, measured);
    recorder_.observeObject(t, observed);
    if (options_.velocity) {
      score_.observe(measured.position(), velocity, recorder_.points(), recorder_.commanded(),
                     recorder_.weights());
      recorder_.clear();
      return;
    }
    if (++ticks_ % options_.window != 0) return;
    push(t);
    close(measured);
  }

  /// As tick() with the object seen through @p estimator (e.g. CameraLoop::estimator(), after
  /// this tick's step): the footprint at its estimate, each window observed once
  /// estimator.time() has passed its end. Before the estimator's first measurement nothing is
  /// observed. Allocation-free.
  /// @throws invalid_argument as the other tick().
  void tick(const Field& field, double t, const Pose2& observed, const PoseEstimator& estimator) {
    const bool seen = estimator.initialized();
    recorder_.record(field, t, seen ? estimator.estimate(t) : observed);
    recorder_.observeObject(t, observed);
    if (options_.velocity) {
      if (seen)
        score_.observe(estimator.estimate(t).position(), estimator.velocity(t), recorder_.points(),
                       recorder_.commanded(), recorder_.weights());
      recorder_.clear();
      return;
    }
    if (++ticks_ % options_.window == 0) push(t);
    while (count_ > 0 && seen &&
           estimator.time() >= pending_[static_cast<std::size_t>(head_)].end) {
      const PoseState& q = estimator.state();  // back to the window's end along the velocity
      const double back = pending_[static_cast<std::size_t>(head_)].end - estimator.time();
      close(Pose2(q(0) + back * q(3), q(1) + back * q(4), wrapAngle(q(2) + back * q(5))));
    }
  }

  const DeltaAnomalyScore<Grid>& score() const { return score_; }
  const ContactCommandRecorder<Controller>& recorder() const { return recorder_; }
  const AnomalyMonitorOptions& options() const { return options_; }
  /// Windows waiting for the estimator.
  int pending() const { return count_; }
  /// Windows dropped because more than maxPending were waiting.
  long dropped() const { return dropped_; }

 private:
  struct Window {
    double end = 0.0;
    Eigen::Matrix<double, Eigen::Dynamic, 2> commanded, points;
    Eigen::VectorXd weights;
  };

  // Queues the window that ends at t and starts the next one.
  void push(double t) {
    const int n = static_cast<int>(pending_.size());
    if (count_ == n) {  // full: the oldest gives way, and the next one only resynchronizes
      head_ = (head_ + 1) % n;
      --count_;
      ++dropped_;
      resync_ = true;
    }
    Window& w = pending_[static_cast<std::size_t>((head_ + count_) % n)];
    w.end = t;
    w.commanded = recorder_.commanded();
    w.points = recorder_.points();
    w.weights = recorder_.weights();
    ++count_;
    recorder_.clear();
  }

  // The oldest pending window ended at @p end: the object moved from the last boundary there.
  void close(const Pose2& end) {
    const Window& w = pending_[static_cast<std::size_t>(head_)];
    const double T = w.end - since_;
    if (T > 0.0 && !resync_)
      score_.observe(0.5 * (boundary_.position() + end.position()),
                     Twist2((end.position() - boundary_.position()) / T,
                            wrapAngle(end.yaw - boundary_.yaw) / T),
                     w.points, w.commanded, w.weights);
    boundary_ = end;
    since_ = w.end;
    resync_ = false;
    head_ = (head_ + 1) % static_cast<int>(pending_.size());
    --count_;
  }

  AnomalyMonitorOptions options_;
  ContactCommandRecorder<Controller> recorder_;
  DeltaAnomalyScore<Grid> score_;
  std::vector<Window> pending_;  // a ring of maxPending windows
  int head_ = 0, count_ = 0;
  long ticks_ = 0, dropped_ = 0;
  bool resync_ = false;  // a window was dropped: the next one's start pose is unknown
  Pose2 boundary_;
  double since_ = 0.0;
};

}  // namespace deltaarray
