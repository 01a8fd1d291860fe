#pragma once
/// @file
/// Pose tasks (an extension of the paper's translation tasks, Sec. VI): carry the object from
/// a start pose to a goal pose, position and heading. The SE(2) error of a pose modulo the
/// footprint's symmetry, jobs that close the loop on the measured pose (PoseFeedback) or
/// follow a timed path (PathTracker), and the evaluation of their rollouts.
///
/// Like the rest of tasks/, engine- and controller-agnostic: a law is anything with
/// `measure(const Pose2&)` (pose jobs) or `measure(double t, const Pose2&)` and `path()`
/// (tracking jobs).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/pose_path.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object_trajectory.hpp"
#include "deltaarray/tasks/evaluation.hpp"
#include "deltaarray/tasks/statistics.hpp"
#include "deltaarray/tasks/translation_task.hpp"

namespace deltaarray {

/// One pose task: start and goal poses of the object (world x, y, m; heading, rad).
struct PoseTask {
  Pose2 start;
  Pose2 goal;
  std::uint64_t seed = 0;  ///< seed of anything random inside this task
};

/// @p n pose tasks: positions as sampleTasks(@p region, @p n, @p seed, @p minDistance) (the
/// same positions for the same arguments), start and goal headings independent and uniform
/// in (-pi, pi].
/// @throws invalid_argument as sampleTasks.
inline std::vector<PoseTask> samplePoseTasks(const TaskRegion& region, int n, std::uint64_t seed,
                                             double minDistance = 0.0) {
  const std::vector<TranslationTask> positions = sampleTasks(region, n, seed, minDistance);
  std::vector<PoseTask> tasks(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) {
    Rng rng(Rng::derive(positions[k].seed, 1));
    // uniform in [-pi, pi); wrapAngle maps -pi to pi.
    tasks[k].start = Pose2(positions[k].start, wrapAngle(rng.uniform(-kPi, kPi)));
    tasks[k].goal = Pose2(positions[k].goal, wrapAngle(rng.uniform(-kPi, kPi)));
    tasks[k].seed = rng.bits();
  }
  return tasks;
}

/// The error of a pose against a goal: distance of the centres, m, and the heading error
/// to the nearest equivalent goal heading, rad in [0, pi / n].
struct PoseError {
  double position = 0.0;  ///< |p - goal.p|, m
  double heading = 0.0;   ///< |wrapAngle(goal.yaw - yaw, 2 pi / n)|, rad
};

/// How close counts as reached: both errors at most these.
struct PoseTolerance {
  double position = 0.0;  ///< m
  double heading = 0.0;   ///< rad
};

/// The error of @p pose against @p goal for a footprint of @p symmetry-fold symmetry (it
/// looks the same after a turn of 2 pi / symmetry; a square: 4; ObjectSpec::symmetryOrder()),
/// as PoseFeedback measures it. Symmetry 0 is continuous (a disk): the heading error is 0.
/// @throws invalid_argument for a negative symmetry.
inline PoseError poseError(const Pose2& pose, const Pose2& goal, int symmetry = 1) {
  DELTAARRAY_CHECK(symmetry >= 0,
                   "poseError: symmetry must be >= 0 (0: continuous), got " << symmetry);
  return {(pose.position() - goal.position()).norm(),
          std::abs(symmetricHeadingError(goal.yaw - pose.yaw, symmetry))};
}

/// True when both errors of @p e are within @p tolerance.
inline bool within(const PoseError& e, const PoseTolerance& tolerance) {
  return e.position <= tolerance.position && e.heading <= tolerance.heading;
}

/// The pose of an outcome's sample @p k (a kept path: TranslationOptions::keepPath).
inline Pose2 poseAt(const TranslationOutcome& o, std::size_t k) {
  return Pose2(o.path[k], o.headings[k]);
}

/// Errors over time of a rollout kept with its path (TranslationOptions::keepPath).
struct PoseErrorTrace {
  std::vector<double> times;     ///< s
  std::vector<double> position;  ///< m
  std::vector<double> heading;   ///< rad
};

/// The errors of every kept sample of @p outcome against @p goal (poseError).
/// @throws invalid_argument when the path, headings and times differ in length, or for a
///   negative symmetry.
inline PoseErrorTrace poseErrorTrace(const TranslationOutcome& outcome, const Pose2& goal,
                                     int symmetry = 1) {
  DELTAARRAY_CHECK(
      outcome.headings.size() == outcome.path.size() && outcome.times.size() == outcome.path.size(),
      "poseErrorTrace: expected a kept path (keepPath) with one heading and time per "
      "sample, got "
          << outcome.path.size() << " positions, " << outcome.headings.size() << " headings and "
          << outcome.times.size() << " times");
  PoseErrorTrace t;
  for (std::size_t k = 0; k < outcome.path.size(); ++k) {
    const PoseError e = poseError(poseAt(outcome, k), goal, symmetry);
    t.times.push_back(outcome.times[k]);
    t.position.push_back(e.position);
    t.heading.push_back(e.heading);
  }
  return t;
}

/// The first time of @p trace at which both errors are within @p tolerance, s; NaN if never.
inline double firstTimeWithin(const PoseErrorTrace& trace, const PoseTolerance& tolerance) {
  for (std::size_t k = 0; k < trace.times.size(); ++k)
    if (within(PoseError{trace.position[k], trace.heading[k]}, tolerance)) return trace.times[k];
  return std::numeric_limits<double>::quiet_NaN();
}

/// How a rollout ended against a goal pose: the final errors (signed heading error, wrapped
/// to (-pi / symmetry, pi / symmetry]) and the first time within a tolerance.
struct PoseOutcome {
  double positionError = 0.0;        ///< final distance to the goal position, m
  double headingError = 0.0;         ///< final heading minus the goal's, wrapped, rad
  std::optional<double> timeToGoal;  ///< first sample time within the tolerance, s
};

/// The outcome of @p trajectory (every sample of a rollout) against @p goal.
/// @throws invalid_argument for an empty trajectory, a goal that is not finite or outside
///   the position range (core/ranges.hpp), a tolerance that is not positive, or a negative
///   symmetry.
inline PoseOutcome poseOutcome(const ObjectTrajectory& trajectory, const Pose2& goal,
                               const PoseTolerance& tolerance, int symmetry = 1) {
  DELTAARRAY_CHECK(!trajectory.empty(), "poseOutcome: the trajectory is empty");
  DELTAARRAY_CHECK(goal.isFinite(), "poseOutcome: expected a finite goal, got ("
                                        << goal.x << ", " << goal.y << ", " << goal.yaw << ")");
  checkPose(goal, "poseOutcome", "goal");
  checkPositive(tolerance.position, "poseOutcome", "tolerance.position (m)");
  checkPositive(tolerance.heading, "poseOutcome", "tolerance.heading (rad)");
  PoseOutcome o;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Pose2 pose(trajectory[k].position.head<2>(), trajectory[k].heading());
    const PoseError e = poseError(pose, goal, symmetry);
    if (!o.timeToGoal && within(e, tolerance)) o.timeToGoal = trajectory[k].t;
    o.positionError = e.position;
    o.headingError = symmetricHeadingError(pose.yaw - goal.yaw, symmetry);
  }
  return o;
}

/// The errors over the last gait cycle of a rollout: a single final sample can fall where a
/// part that keeps moving at its goal happens to pass it (at a whole cycle, the gait's phase
/// repeats), so the mean and the worst over the samples of the last period say whether it
/// stays there.
struct LastCycleErrors {
  int samples = 0;            ///< samples in the last cycle
  double meanPosition = 0.0;  ///< mean |p - goal.p| over them, m
  double maxPosition = 0.0;   ///< largest |p - goal.p|, m
  double meanHeading = 0.0;   ///< mean |heading error| (as poseError), rad
  double maxHeading = 0.0;    ///< largest |heading error|, rad
};

namespace detail {
/// lastCycleErrors() over @p n samples whose time and pose @p sample(k, t, pose) gives.
template <typename Sample>
LastCycleErrors lastCycleErrorsOf(std::size_t n, const Pose2& goal, double period, int symmetry,
                                  const char* where, Sample&& sample) {
  DELTAARRAY_CHECK(n > 0, where << ": expected at least one sample, got none");
  DELTAARRAY_CHECK(goal.isFinite(), where << ": expected a finite goal, got " << goal);
  checkPositive(period, where, "period (s)");
  DELTAARRAY_CHECK(symmetry >= 0,
                   where << ": symmetry must be >= 0 (0: continuous), got " << symmetry);
  double tLast = 0.0;
  Pose2 pose;
  sample(n - 1, tLast, pose);
  // The samples of (tLast - period, tLast]: one whole cycle, the sample a period before the
  // last (the same phase) left out, allowing for rounding in the sample times.
  const double from = tLast - period * (1.0 - 1e-9);
  LastCycleErrors e;
  for (std::size_t k = n; k-- > 0;) {
    double t = 0.0;
    sample(k, t, pose);
    if (!(t > from)) break;
    const PoseError err = poseError(pose, goal, symmetry);
    e.meanPosition += err.position;
    e.meanHeading += err.heading;
    e.maxPosition = std::max(e.maxPosition, err.position);
    e.maxHeading = std::max(e.maxHeading, err.heading);
    ++e.samples;
  }
  e.meanPosition /= e.samples;  // >= 1: the last sample is always in
  e.meanHeading /= e.samples;
  return e;
}
}  // namespace detail

/// The errors against @p goal of the samples of @p trajectory in its last @p period (s, the
/// gait's period; times in (t_last - period, t_last]), for a footprint of @p symmetry-fold
/// symmetry (poseError).
/// @throws invalid_argument for an empty trajectory, a non-finite goal, a period that is not
///   > 0, or a negative symmetry.
inline LastCycleErrors lastCycleErrors(const ObjectTrajectory& trajectory, const Pose2& goal,
                                       double period, int symmetry = 1) {
  return detail::lastCycleErrorsOf(trajectory.size(), goal, period, symmetry, "lastCycleErrors",
                                   [&](std::size_t k, double& t, Pose2& pose) {
                                     t = trajectory[k].t;
                                     pose = Pose2(trajectory[k].position.head<2>(),
                                                  trajectory[k].heading());
                                   });
}

/// lastCycleErrors() of an outcome kept with its path (TranslationOptions::keepPath).
/// @throws invalid_argument as the other overload, or for an outcome without a kept path.
inline LastCycleErrors lastCycleErrors(const TranslationOutcome& outcome, const Pose2& goal,
                                       double period, int symmetry = 1) {
  DELTAARRAY_CHECK(
      outcome.headings.size() == outcome.path.size() && outcome.times.size() == outcome.path.size(),
      "lastCycleErrors: expected a kept path (keepPath) with one heading and time per sample, "
      "got "
          << outcome.path.size() << " positions, " << outcome.headings.size() << " headings and "
          << outcome.times.size() << " times");
  return detail::lastCycleErrorsOf(outcome.path.size(), goal, period, symmetry, "lastCycleErrors",
                                   [&](std::size_t k, double& t, Pose2& pose) {
                                     t = outcome.times[k];
                                     pose = poseAt(outcome, k);
                                   });
}

/// Final errors of a batch of pose rollouts: summaries over the rollouts that ran to the
/// end (failed ones counted by status, never averaged in).
struct PoseEvaluation {
  int tasks = 0;
  ErrorSummary position;    ///< final position error, m
  ErrorSummary heading;     ///< final heading error, rad
  ErrorSummary timeToGoal;  ///< first time within the tolerance, s, over the ok rollouts
                            ///< that got there (its `failed`: the tasks that did not)
  int succeeded = 0;        ///< ok rollouts whose final pose is within the tolerance
  /// The other tasks (failed rollouts, final poses outside the tolerance), in task order.
  std::vector<std::size_t> missed;
  std::vector<double> perTaskPosition, perTaskHeading, perTaskTimeToGoal;  ///< NaN: none
  /// Over the last gait cycle of each ok rollout with a kept path, when evaluatePoses() was
  /// given the period (lastCycleErrors; NaN otherwise): mean and largest position error, m,
  /// and largest heading error, rad.
  std::vector<double> perTaskLastCycleMeanPosition, perTaskLastCycleMaxPosition,
      perTaskLastCycleMaxHeading;
  ErrorSummary lastCycleMeanPosition;   ///< of perTaskLastCycleMeanPosition, m
  ErrorSummary lastCycleMaxPosition;    ///< of perTaskLastCycleMaxPosition, m
  ErrorSummary lastCycleMaxHeading;     ///< of perTaskLastCycleMaxHeading, rad
  std::map<std::string, int> statuses;  ///< outcome count per status name

  /// succeeded / tasks (failed rollouts count as unsuccessful); NaN without tasks.
  double successRate() const {
    return tasks > 0 ? static_cast<double>(succeeded) / tasks
                     : std::numeric_limits<double>::quiet_NaN();
  }
};

/// Evaluates @p outcomes against the goals of @p tasks (same order) for a footprint of
/// @p symmetry-fold symmetry. Times to goal need kept paths (NaN otherwise), and so do the
/// errors over the last gait cycle, computed for a @p gaitPeriod (s) > 0 (0: not computed).
/// @throws invalid_argument when the sizes differ, for a negative symmetry or for a gait period
///   that is negative or not finite.
inline PoseEvaluation evaluatePoses(const std::vector<TranslationOutcome>& outcomes,
                                    const std::vector<PoseTask>& tasks, int symmetry,
                                    const PoseTolerance& tolerance, double gaitPeriod = 0.0) {
  DELTAARRAY_CHECK(outcomes.size() == tasks.size(),
                   "evaluatePoses: expected one task per outcome, got "
                       << tasks.size() << " tasks for " << outcomes.size() << " outcomes");
  checkNonNegative(gaitPeriod, "evaluatePoses", "gaitPeriod (s)");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  PoseEvaluation e;
  e.tasks = static_cast<int>(tasks.size());
  e.perTaskPosition.assign(tasks.size(), kNaN);
  e.perTaskHeading.assign(tasks.size(), kNaN);
  e.perTaskTimeToGoal.assign(tasks.size(), kNaN);
  e.perTaskLastCycleMeanPosition.assign(tasks.size(), kNaN);
  e.perTaskLastCycleMaxPosition.assign(tasks.size(), kNaN);
  e.perTaskLastCycleMaxHeading.assign(tasks.size(), kNaN);
  int failed = 0, neverReached = 0, noCycle = 0;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const TranslationOutcome& o = outcomes[k];
    ++e.statuses[o.statusName()];
    if (!o.ok()) {
      ++failed;
      ++neverReached;
      ++noCycle;
      e.missed.push_back(k);
      continue;
    }
    const PoseError err = poseError(Pose2(o.final, o.finalYaw), tasks[k].goal, symmetry);
    e.perTaskPosition[k] = err.position;
    e.perTaskHeading[k] = err.heading;
    if (within(err, tolerance))
      ++e.succeeded;
    else
      e.missed.push_back(k);
    if (!o.path.empty())
      e.perTaskTimeToGoal[k] =
          firstTimeWithin(poseErrorTrace(o, tasks[k].goal, symmetry), tolerance);
    neverReached += std::isnan(e.perTaskTimeToGoal[k]) ? 1 : 0;
    if (gaitPeriod > 0.0 && !o.path.empty()) {
      const LastCycleErrors c = lastCycleErrors(o, tasks[k].goal, gaitPeriod, symmetry);
      e.perTaskLastCycleMeanPosition[k] = c.meanPosition;
      e.perTaskLastCycleMaxPosition[k] = c.maxPosition;
      e.perTaskLastCycleMaxHeading[k] = c.maxHeading;
    } else {
      ++noCycle;
    }
  }
  e.position = summarize(e.perTaskPosition, failed);
  e.heading = summarize(e.perTaskHeading, failed);
  e.timeToGoal = summarize(e.perTaskTimeToGoal, neverReached);
  e.lastCycleMeanPosition = summarize(e.perTaskLastCycleMeanPosition, noCycle);
  e.lastCycleMaxPosition = summarize(e.perTaskLastCycleMaxPosition, noCycle);
  e.lastCycleMaxHeading = summarize(e.perTaskLastCycleMaxHeading, noCycle);
  return e;
}

/// Open-loop jobs for pose tasks, one per task: the task's start pose (centre and heading)
/// and the field @p fieldOf(task) returns (e.g. an attractor on the goal's position), without
/// feedback; as translationJobs() does for translation tasks.
template <typename FieldOf>
auto translationJobs(const std::vector<PoseTask>& tasks, FieldOf&& fieldOf) {
  using Field = std::decay_t<std::invoke_result_t<FieldOf&, const PoseTask&>>;
  std::vector<TranslationJob<Field>> jobs(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    jobs[k].start = tasks[k].start.position();
    jobs[k].startYaw = tasks[k].start.yaw;
    jobs[k].field = fieldOf(tasks[k]);
  }
  return jobs;
}

/// Closed-loop pose jobs, one per task: the field is the law @p lawOf(task) (a VelocityField
/// with `measure(const Pose2&)`, e.g. PoseFeedback), which measures the start pose and then
/// the object's pose (centre, ObjectSample::heading()) after every tick.
template <typename LawOf>
auto poseJobs(const std::vector<PoseTask>& tasks, LawOf&& lawOf) {
  using Law = std::decay_t<std::invoke_result_t<LawOf&, const PoseTask&>>;
  std::vector<TranslationJob<Law>> jobs(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    Law law = lawOf(tasks[k]);
    law.measure(tasks[k].start);
    jobs[k].start = tasks[k].start.position();
    jobs[k].startYaw = tasks[k].start.yaw;
    jobs[k].field = std::move(law);
    jobs[k].feedback = [](const ObjectSample& s, Law& f) {
      f.measure(Pose2(s.position.x(), s.position.y(), s.heading()));
    };
  }
  return jobs;
}

/// Pose jobs whose law sees the object through a sensor: @p sensorOf(task) returns one per
/// task (e.g. a CameraLoop seeded from the task's seed) with `std::optional<Pose2> step(double
/// t, const Pose2& truth)` (the pose to act on, nothing before its first measurement) and
/// `std::optional<std::string> lostReason(double t)`. The law knows the start pose; after
/// every tick the sensor is fed the true pose and the law measures what it returns, and the
/// rollout stops (status `stopped`) when the sensor is lost. The jobs run once: each holds its
/// sensor's state (shared by copies of the job), so running them again would feed a sensor
/// times that go backwards (the camera refuses them); build the jobs again for a second run.
template <typename LawOf, typename SensorOf>
auto sensedPoseJobs(const std::vector<PoseTask>& tasks, LawOf&& lawOf, SensorOf&& sensorOf) {
  using Law = std::decay_t<std::invoke_result_t<LawOf&, const PoseTask&>>;
  using Sensor = std::decay_t<std::invoke_result_t<SensorOf&, const PoseTask&>>;
  std::vector<TranslationJob<Law>> jobs(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    Law law = lawOf(tasks[k]);
    law.measure(tasks[k].start);
    auto sensor = std::make_shared<Sensor>(sensorOf(tasks[k]));
    sensor->step(0.0, tasks[k].start);
    jobs[k].start = tasks[k].start.position();
    jobs[k].startYaw = tasks[k].start.yaw;
    jobs[k].field = std::move(law);
    jobs[k].feedback = [sensor](const ObjectSample& s, Law& f) {
      if (const std::optional<Pose2> seen =
              sensor->step(s.t, Pose2(s.position.x(), s.position.y(), s.heading())))
        f.measure(*seen);
    };
    jobs[k].stopWhen = [sensor](const ObjectSample& s) { return sensor->lostReason(s.t); };
  }
  return jobs;
}

/// A path-tracking job: the object starts at the path's first pose, and @p tracker (a
/// VelocityField with `path()` and `measure(double t, const Pose2&)`, e.g. PathTracker)
/// measures it there at the path's start time and then after every tick at the sample's time.
template <typename Tracker>
TranslationJob<Tracker> trackingJob(Tracker tracker) {
  const double t0 = tracker.path().startTime();
  const Pose2 start = tracker.path().pose(t0);
  tracker.measure(t0, start);
  TranslationJob<Tracker> job;
  job.start = start.position();
  job.startYaw = start.yaw;
  job.field = std::move(tracker);
  job.feedback = [](const ObjectSample& s, Tracker& f) {
    f.measure(s.t, Pose2(s.position.x(), s.position.y(), s.heading()));
  };
  return job;
}

/// Tracking errors of a rollout against a timed path, over the samples from a settling time.
struct TrackingErrors {
  int samples = 0;             ///< samples summarised
  double rmsCrossTrack = 0.0;  ///< m
  double maxCrossTrack = 0.0;  ///< m
  double rmsHeading = 0.0;     ///< rad
  double maxHeading = 0.0;     ///< rad
  double rmsAlongTrack = 0.0;  ///< m (lag or lead along the reference heading)
};

/// The errors of @p outcome's kept samples at times t >= @p from (s) against @p path: the
/// pose seen from the reference, e = between(path.pose(t), pose) (PathTracker::error):
/// cross-track |e.y|, along-track |e.x|, heading |symmetricHeadingError(e.yaw,
/// symmetry)|. Zero
/// errors and no samples when none is that late.
/// @throws invalid_argument for a path not kept (keepPath) or a negative symmetry.
inline TrackingErrors trackingErrors(const PosePath& path, const TranslationOutcome& outcome,
                                     double from, int symmetry = 1) {
  DELTAARRAY_CHECK(symmetry >= 0,
                   "trackingErrors: symmetry must be >= 0 (0: continuous), got " << symmetry);
  DELTAARRAY_CHECK(
      outcome.headings.size() == outcome.path.size() && outcome.times.size() == outcome.path.size(),
      "trackingErrors: expected a kept path (keepPath) with one heading and time per sample");
  TrackingErrors e;
  double cross2 = 0.0, along2 = 0.0, heading2 = 0.0;
  for (std::size_t k = 0; k < outcome.path.size(); ++k) {
    if (outcome.times[k] < from) continue;
    const Pose2 err = between(path.pose(outcome.times[k]), poseAt(outcome, k));
    const double heading = std::abs(symmetricHeadingError(err.yaw, symmetry));
    cross2 += err.y * err.y;
    along2 += err.x * err.x;
    heading2 += heading * heading;
    e.maxCrossTrack = std::max(e.maxCrossTrack, std::abs(err.y));
    e.maxHeading = std::max(e.maxHeading, heading);
    ++e.samples;
  }
  if (e.samples > 0) {
    e.rmsCrossTrack = std::sqrt(cross2 / e.samples);
    e.rmsAlongTrack = std::sqrt(along2 / e.samples);
    e.rmsHeading = std::sqrt(heading2 / e.samples);
  }
  return e;
}

}  // namespace deltaarray
