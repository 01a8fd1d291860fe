#pragma once
/// @file
/// Running translation rollouts in bulk and turning them into results (paper Sec. VI):
/// per-thread workers, parallel batches of rollouts with optional feedback, error summaries
/// that keep failed rollouts apart, and the self-supervised datasets of the inverse models.
///
/// Engine-agnostic: an Engine is anything with `RolloutResult rollout(const RolloutRequest&)`
/// bound to a controller (deltaarray::ArraySimulator on any physics engine is one).

#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/core/interrupt.hpp"
#include "deltaarray/core/parallel.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/rollout.hpp"
#include "deltaarray/tasks/statistics.hpp"
#include "deltaarray/tasks/translation_task.hpp"

namespace deltaarray {

namespace detail {
/// Whether controller C takes observations of the object (ArrayController::observeObject).
template <typename C, typename = void>
struct observes_object : std::false_type {};
template <typename C>
struct observes_object<C, std::void_t<decltype(std::declval<C&>().observeObject(
                              0.0, std::declval<const Vec2&>(), 0.0, true))>> : std::true_type {};
template <typename C>
inline constexpr bool observes_object_v = observes_object<C>::value;
}  // namespace detail

/// One controller and the engine bound to it per worker thread (neither is thread safe).
template <typename Controller, typename Engine>
class RolloutWorkers {
 public:
  /// @param threads worker count (0: all cores; at most kMaxThreadCount).
  /// @param prototype copied into every worker.
  /// @param makeEngine `std::unique_ptr<Engine>(Controller&)`: builds the engine of one
  ///   worker, bound to that worker's controller (which stays at a fixed address).
  /// @throws invalid_argument for threads > kMaxThreadCount or a null engine.
  template <typename MakeEngine>
  RolloutWorkers(unsigned threads, const Controller& prototype, MakeEngine&& makeEngine) {
    checkThreadCount(threads, "RolloutWorkers");
    const unsigned n = threads == 0 ? hardwareThreads() : threads;
    slots_.reserve(n);
    for (unsigned w = 0; w < n; ++w) {
      auto slot = std::make_unique<Slot>(prototype);
      slot->engine = makeEngine(slot->controller);
      DELTAARRAY_CHECK(slot->engine != nullptr, "RolloutWorkers: makeEngine returned null");
      slots_.push_back(std::move(slot));
    }
  }

  /// Workers whose engines are built as `Engine(controller, args...)`, the usual case
  /// (e.g. `ArraySimulator(controller, world, engineOptions)`); every engine gets copies of @p
  /// args.
  /// @param threads worker count (0: all cores; at most kMaxThreadCount).
  /// @param prototype copied into every worker.
  /// @throws as the constructor.
  template <typename... Args>
  static RolloutWorkers withEngineArgs(unsigned threads, const Controller& prototype,
                                       const Args&... args) {
    return RolloutWorkers(threads, prototype,
                          [&](Controller& c) { return std::make_unique<Engine>(c, args...); });
  }

  unsigned size() const { return static_cast<unsigned>(slots_.size()); }
  /// Worker @p w's controller. @throws invalid_argument unless w < size().
  Controller& controller(unsigned w) { return slot(w, "RolloutWorkers::controller").controller; }
  /// Worker @p w's engine. @throws invalid_argument unless w < size().
  Engine& engine(unsigned w) { return *slot(w, "RolloutWorkers::engine").engine; }

 private:
  struct Slot {
    explicit Slot(const Controller& c) : controller(c) {}
    Controller controller;
    std::unique_ptr<Engine> engine;
  };
  Slot& slot(unsigned w, const char* where) {
    checkIndex(static_cast<long>(w), static_cast<long>(slots_.size()), where, "worker");
    return *slots_[w];
  }
  std::vector<std::unique_ptr<Slot>> slots_;
};

/// One translation rollout to run: where the object starts, the field the controller gets,
/// and optionally a feedback law that updates the field after every tick from the measured
/// object (closing the loop; see PositionFeedback).
template <typename Field>
struct TranslationJob {
  Vec2 start = Vec2::Zero();
  double startYaw = 0.0;       ///< the object's heading at the start, rad (pose tasks)
  std::optional<Field> field;  ///< required unless the job is skipped
  /// Called after every tick with the object's sample and the controller's field.
  std::function<void(const ObjectSample&, Field&)> feedback;
  /// Asked after every tick but the last: a reason to stop the rollout there (its status is
  /// then `stopped`), e.g. the feedback's measurement stream was lost.
  std::function<std::optional<std::string>(const ObjectSample&)> stopWhen;
  /// Set to skip the rollout (e.g. a wall would stand under the start); the reason is kept
  /// as the outcome's status and the task counts as failed.
  std::string skipReason;
  /// Keep this rollout's full record in its outcome (as TranslationOptions::keepRecord does
  /// for every job of a batch): e.g. for the replay of one task of an experiment, exactly the
  /// rollout that was evaluated, without the memory of every task's record.
  bool keepRecord = false;
};

/// One job per task: the task's start and the field @p fieldOf(task) returns (its type is the
/// jobs' field type), without feedback.
template <typename FieldOf>
auto translationJobs(const std::vector<TranslationTask>& tasks, FieldOf&& fieldOf) {
  using Field = std::decay_t<std::invoke_result_t<FieldOf&, const TranslationTask&>>;
  std::vector<TranslationJob<Field>> jobs(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    jobs[k].start = tasks[k].start;
    jobs[k].field = fieldOf(tasks[k]);
  }
  return jobs;
}

/// Closed-loop jobs, one per task: the field is the feedback law @p lawOf(task) (a
/// VelocityField with `measure(const Vec2&)`, e.g. PositionFeedback), which measures the
/// object's centre at the task's start and then after every tick.
template <typename LawOf>
auto feedbackJobs(const std::vector<TranslationTask>& tasks, LawOf&& lawOf) {
  using Law = std::decay_t<std::invoke_result_t<LawOf&, const TranslationTask&>>;
  std::vector<TranslationJob<Law>> jobs(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    Law law = lawOf(tasks[k]);
    law.measure(tasks[k].start);
    jobs[k].start = tasks[k].start;
    jobs[k].field = law;
    jobs[k].feedback = [](const ObjectSample& s, Law& f) { f.measure(s.position.head<2>()); };
  }
  return jobs;
}

/// What a translation rollout did.
struct TranslationOutcome {
  bool ran = false;  ///< false: the job was skipped
  RolloutStatus status = RolloutStatus::kOk;
  std::string skipReason;
  Vec2 final = Vec2::Zero();     ///< the object's centre at the last recorded tick
  double finalYaw = 0.0;         ///< its heading then, rad in (-pi, pi] (ObjectSample::heading)
  std::vector<Vec2> path;        ///< centre at every tick (when kept)
  std::vector<double> headings;  ///< heading at every tick, rad (when kept; as path)
  std::vector<double> times;     ///< time of every sample of path, s (when kept)
  long yieldedSteps = 0;         ///< RolloutResult::yieldedSteps (force-limited fingertips)
  std::string message;           ///< RolloutResult::message (why it stopped, when not ok)
  ObjectTrajectory trajectory;   ///< every sample of the object's state (when the record is kept)
  FingertipRecord fingertips;    ///< every fingertip at each of them (when the record is kept)
  /// What the job threw, naming it ("runTranslations: job 3 of 8 threw: ..."); empty unless
  /// the job failed (runTranslations() keeps the batch's other outcomes). Not ran then.
  std::string error;

  /// Ran every tick with the object on the array: the final position is a result.
  bool ok() const { return ran && status == RolloutStatus::kOk; }
  /// Whether the job threw (error holds what).
  bool failed() const { return !error.empty(); }
  /// "ok", "tipped", ..., the skip reason, or "error" for a job that threw.
  std::string statusName() const {
    if (failed()) return "error";
    return ran ? toString(status) : skipReason;
  }

  /// Every member, once (core/fields.hpp): what mpi::Serializer writes.
  static constexpr auto fields() {
    using O = TranslationOutcome;
    return std::make_tuple(field("ran", &O::ran), field("status", &O::status),
                           field("skipReason", &O::skipReason), field("final", &O::final),
                           field("finalYaw", &O::finalYaw), field("path", &O::path),
                           field("headings", &O::headings), field("times", &O::times),
                           field("yieldedSteps", &O::yieldedSteps), field("message", &O::message),
                           field("trajectory", &O::trajectory), field("fingertips", &O::fingertips),
                           field("error", &O::error));
  }
};
static_assert(listsEveryField<TranslationOutcome>(),
              "TranslationOutcome::fields() must list every member (core/fields.hpp)");

/// Options of a batch of translation rollouts.
struct TranslationOptions {
  int ticks = 400;        ///< control ticks per rollout (the paper: 400)
  bool keepPath = false;  ///< record the object's path (centres, headings, times) in every outcome
  /// Keep the rollout's full record in every outcome: the object's trajectory and every
  /// fingertip's position and contact at each sample (for diagnosis and replays; memory).
  bool keepRecord = false;
};

/// Runs @p job on worker @p w of @p workers. Once Ctrl-C was pressed (core/interrupt.hpp) the
/// rollout ends after its current tick with status stopped and message kInterrupted (a batch
/// that was interrupted then finishes in one tick per job left; its outcomes are no result).
template <typename Controller, typename Engine>
TranslationOutcome runTranslation(RolloutWorkers<Controller, Engine>& workers, unsigned w,
                                  const TranslationJob<typename Controller::FieldType>& job,
                                  const TranslationOptions& options = {}) {
  TranslationOutcome out;
  if (!job.skipReason.empty()) {
    out.skipReason = job.skipReason;
    return out;
  }
  DELTAARRAY_CHECK(job.field.has_value(),
                   "runTranslation: the job has neither a field nor a skip reason");
  Controller& controller = workers.controller(w);
  controller.field() = *job.field;
  RolloutRequest req;
  req.start.position = job.start;
  req.start.yaw = job.startYaw;
  req.ticks = options.ticks;
  const bool keepRecord = options.keepRecord || job.keepRecord;
  req.recordFingertips = keepRecord;
  // A controller with footprint activation learns where the object is: at the start (at
  // once), then from every tick's sample (the simulator's measurement).
  constexpr bool observes = detail::observes_object_v<Controller>;
  if constexpr (observes) controller.observeObject(0.0, req.start.position, req.start.yaw, true);
  if (job.feedback || observes)
    req.onTick = [&](int, const ObjectSample& s) {
      if constexpr (observes)
        controller.observeObject(s.t, s.position.template head<2>(), s.heading());
      if (job.feedback) job.feedback(s, controller.field());
    };
  // Ctrl-C (core/interrupt.hpp) ends the rollout after its current tick, as a stop rule would:
  // status stopped, message kInterrupted, its record up to then kept.
  req.stopWhen = [&](int, const ObjectSample& s) -> std::optional<std::string> {
    if (interruptRequested()) return std::string(kInterrupted);
    return job.stopWhen ? job.stopWhen(s) : std::nullopt;
  };
  RolloutResult r = workers.engine(w).rollout(req);
  out.ran = true;
  out.status = r.status;
  out.yieldedSteps = r.yieldedSteps;
  out.message = r.message;
  if (!r.trajectory.empty()) {
    out.final = r.trajectory.back().position.template head<2>();
    out.finalYaw = r.trajectory.back().heading();
  }
  if (options.keepPath) {
    out.path.reserve(r.trajectory.size());
    out.headings.reserve(r.trajectory.size());
    out.times.reserve(r.trajectory.size());
    for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
      out.path.push_back(r.trajectory[k].position.template head<2>());
      out.headings.push_back(r.trajectory[k].heading());
      out.times.push_back(r.trajectory[k].t);
    }
  }
  if (keepRecord) {
    out.trajectory = std::move(r.trajectory);
    out.fingertips = std::move(r.fingertips);
  }
  return out;
}

namespace detail {
/// runTranslation() of job @p k of @p jobs on worker @p w, a job that throws becoming an
/// outcome whose error names it (@p where, the job's index and what it threw).
template <typename Controller, typename Engine>
TranslationOutcome runTranslationJob(
    RolloutWorkers<Controller, Engine>& workers, unsigned w,
    const std::vector<TranslationJob<typename Controller::FieldType>>& jobs, long k,
    const TranslationOptions& options, const char* where) {
  std::string what;
  try {
    return runTranslation(workers, w, jobs[static_cast<std::size_t>(k)], options);
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
    what = "an exception that is not a std::exception";
  }
  TranslationOutcome out;
  out.error = std::string(where) + ": job " + std::to_string(k) + " of " +
              std::to_string(jobs.size()) + " threw: " + what;
  return out;
}
}  // namespace detail

/// Runs every job on all of @p workers' threads, each job's outcome in its own slot, so the
/// outcomes do not depend on the thread count. Progress goes to @p progress when given.
/// A job that throws (an engine's error, a job with neither field nor skip reason) is an
/// outcome that failed(), its error naming the job and what it threw; the batch's other
/// outcomes are kept, and evaluations count it apart under the status "error".
/// @throws invalid_argument for ticks < 1.
template <typename Controller, typename Engine>
std::vector<TranslationOutcome> runTranslations(
    RolloutWorkers<Controller, Engine>& workers,
    const std::vector<TranslationJob<typename Controller::FieldType>>& jobs,
    const TranslationOptions& options = {}, ProgressReporter* progress = nullptr) {
  DELTAARRAY_CHECK(options.ticks >= 1,
                   "runTranslations: ticks must be >= 1, got " << options.ticks);
  std::vector<TranslationOutcome> out(jobs.size());
  parallelFor(static_cast<long>(jobs.size()), {workers.size(), progress}, [&](long k, unsigned w) {
    out[static_cast<std::size_t>(k)] =
        detail::runTranslationJob(workers, w, jobs, k, options, "runTranslations");
  });
  return out;
}

/// Errors of a batch against its goals: the summary over the rollouts that ran to the end,
/// the others counted by status.
struct TranslationEvaluation {
  ErrorSummary errors;                  ///< distance final -> goal, m, over ok outcomes
  std::vector<double> perTask;          ///< error per task, NaN where the rollout failed
  std::map<std::string, int> statuses;  ///< outcome count per status name
};

/// Evaluates @p outcomes against @p goals (same order). @throws invalid_argument when the
/// sizes differ or a goal is not finite or outside the position range (core/ranges.hpp).
inline TranslationEvaluation evaluateTranslations(const std::vector<TranslationOutcome>& outcomes,
                                                  const std::vector<Vec2>& goals) {
  DELTAARRAY_CHECK(outcomes.size() == goals.size(),
                   "evaluateTranslations: expected one goal per outcome, got "
                       << goals.size() << " goals for " << outcomes.size() << " outcomes");
  TranslationEvaluation e;
  e.perTask.assign(outcomes.size(), std::numeric_limits<double>::quiet_NaN());
  int failed = 0;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    checkPositions(goals[k], "evaluateTranslations", "goal (m)");
    ++e.statuses[outcomes[k].statusName()];
    if (outcomes[k].ok())
      e.perTask[k] = (outcomes[k].final - goals[k]).norm();
    else
      ++failed;
  }
  e.errors = summarize(e.perTask, failed);
  return e;
}

/// Evaluates @p outcomes against the goals of @p tasks (same order).
/// @throws invalid_argument as evaluateTranslations(outcomes, goals).
inline TranslationEvaluation evaluateTranslations(const std::vector<TranslationOutcome>& outcomes,
                                                  const std::vector<TranslationTask>& tasks) {
  std::vector<Vec2> goals;
  goals.reserve(tasks.size());
  for (const TranslationTask& t : tasks)
    goals.push_back(t.goal);
  return evaluateTranslations(outcomes, goals);
}

/// Outcome count per status name ("ok", "tipped", ...; "error" for jobs that threw); skipped
/// jobs under their skip reason unless @p includeSkipped is false (then only the rollouts that
/// ran and the jobs that threw are counted).
inline std::map<std::string, int> countStatuses(const std::vector<TranslationOutcome>& outcomes,
                                                bool includeSkipped = true) {
  std::map<std::string, int> counts;
  for (const TranslationOutcome& o : outcomes)
    if (o.ran || o.failed() || includeSkipped) ++counts[o.statusName()];
  return counts;
}

/// A self-supervised inverse-model dataset (paper Sec. VI): each column pairs where the
/// object actually ended (input, 2 rows) with the command that took it there (target).
struct InverseDataset {
  Eigen::MatrixXd inputs;   ///< 2 x n final positions, m
  Eigen::MatrixXd targets;  ///< m x n encoded commands (e.g. InverseModel::encode)
  std::vector<int> used;    ///< index of the outcome behind each column
  int failed = 0;           ///< rollouts left out because they did not finish ok

  Eigen::Index size() const { return inputs.cols(); }

  /// @throws invalid_argument naming @p where for mismatched shapes or non-finite entries.
  void validate(const char* where) const {
    DELTAARRAY_CHECK(inputs.rows() == 2 && targets.cols() == inputs.cols() &&
                         static_cast<Eigen::Index>(used.size()) == inputs.cols(),
                     where << ": dataset must have 2 x n inputs, m x n targets and n indices, got "
                           << inputs.rows() << " x " << inputs.cols() << " inputs, "
                           << targets.rows() << " x " << targets.cols() << " targets and "
                           << used.size() << " indices");
    for (Eigen::Index j = 0; j < inputs.cols(); ++j)
      DELTAARRAY_CHECK(inputs.col(j).allFinite() && targets.col(j).allFinite(),
                       where << ": dataset column " << j << " (outcome "
                             << used[static_cast<std::size_t>(j)] << ") has non-finite entries");
  }
};

/// Builds the dataset of the ok @p outcomes: input = final position, target =
/// @p encode(k) for outcome k (an Eigen vector of a fixed length m). Failed rollouts are
/// counted in `failed` and left out.
/// @throws invalid_argument when encode returns vectors of different lengths or non-finite
///   entries, or when no rollout finished.
template <typename Encode>
InverseDataset makeInverseDataset(const std::vector<TranslationOutcome>& outcomes,
                                  Encode&& encode) {
  InverseDataset d;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    if (outcomes[k].ok())
      d.used.push_back(static_cast<int>(k));
    else
      ++d.failed;
  }
  DELTAARRAY_CHECK(!d.used.empty(), "makeInverseDataset: none of the " << outcomes.size()
                                                                       << " rollouts finished ok");
  const auto n = static_cast<Eigen::Index>(d.used.size());
  d.inputs.resize(2, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto k = d.used[static_cast<std::size_t>(j)];
    const Eigen::VectorXd t = encode(k);
    if (j == 0) d.targets.resize(t.size(), n);
    DELTAARRAY_CHECK(t.size() == d.targets.rows(), "makeInverseDataset: encode("
                                                       << k << ") returned " << t.size()
                                                       << " values, expected " << d.targets.rows());
    d.inputs.col(j) = outcomes[static_cast<std::size_t>(k)].final;
    d.targets.col(j) = t;
  }
  d.validate("makeInverseDataset");
  return d;
}

}  // namespace deltaarray
