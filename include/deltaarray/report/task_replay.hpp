#pragma once
/// @file
/// The replay page of one task of an experiment (io/replay.hpp writes the page): TaskReplay
/// marks job N of a batch to keep its record and the field it ran after every tick, and
/// writes that rollout's page once the batch has run, so the page shows exactly the rollout
/// that was evaluated. saveReplay() writes the page of any rollout or outcome with the field
/// that ran it; saveGaitReplay() that of a gait episode.

#include "deltaarray/control/feedback.hpp"
#include "deltaarray/control/pose_feedback.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/field/field_traits.hpp"
#include "deltaarray/field/fields.hpp"
#include "deltaarray/io/replay.hpp"
#include "deltaarray/tasks/evaluation.hpp"
#include "deltaarray/tasks/gait_episode.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace deltaarray::report {

/// What a replay shows besides the record and the array.
struct ReplayInfo {
  ReplayInfo(std::string title_ = "", std::optional<Pose2> goal_ = {}, FaultSet faults_ = {},
             int symmetry_ = 1)
      : title(std::move(title_)), goal(goal_), symmetry(symmetry_), faults(std::move(faults_)) {}
  std::string title;          ///< the page's first line
  std::optional<Pose2> goal;  ///< the goal (unset: none)
  bool goalHeading = true;    ///< false: a goal position only
  /// the object looks the same after 2 pi / symmetry (its heading error; 0: continuous)
  int symmetry = 1;
  FaultSet faults;  ///< the scene's faults, unknown to the controller
};

/// The goal a field steers to, if it tells: a pose feedback's pose, a position feedback's
/// position, a radial attractor's centre (also inside walls); else nothing. Second: whether
/// the goal has a heading.
template <typename Field>
std::optional<std::pair<Pose2, bool>> goalOf(const Field& f) {
  if constexpr (has_walls_v<Field>) {
    return goalOf(f.inner());
  } else if constexpr (std::is_same_v<Field, RadialAttractor>) {
    return std::make_pair(Pose2(f.center(), 0.0), false);
  } else if constexpr (std::is_base_of_v<PoseFeedback, Field>) {
    return std::make_pair(f.goal(), true);
  } else if constexpr (std::is_base_of_v<PositionFeedback, Field>) {
    return std::make_pair(Pose2(f.goal(), 0.0), false);
  } else {
    return std::nullopt;
  }
}

/// The field a rollout ran, at every delta centre (m/s): a frame at the start and one after
/// every tick; the walls of its field, if it has walls; its goal, if it tells (goalOf()).
struct ReplayFields {
  std::vector<std::vector<Vec2>> frames;
  std::vector<std::uint8_t> walls;
  std::optional<std::pair<Pose2, bool>> goal;

  ReplayFields() = default;
  /// The first frame: @p field at @p grid's centres.
  template <typename Grid, typename Field>
  ReplayFields(const Grid& grid, const Field& field) {
    add(grid, field);
  }

  /// Appends @p field at @p grid's centres (and takes its walls the first time).
  template <typename Grid, typename Field>
  void add(const Grid& grid, const Field& field) {
    std::vector<Vec2> v;
    for (int i = 0; i < Grid::kSize; ++i)
      v.push_back(field.velocity(i, grid.center(i)));
    if (frames.empty()) goal = goalOf(field);
    frames.push_back(std::move(v));
    if constexpr (has_walls_v<Field>)
      if (walls.empty())
        for (int i = 0; i < Grid::kSize; ++i)
          walls.push_back(field.raised(i) ? 1 : 0);
  }
};

/// The job to replay, @p n, of a batch of @p count jobs: @p n itself (unset: no replay).
/// @throws invalid_argument "TaskReplay: expected a job number below COUNT, got N" when there
///   is no job @p n.
inline std::optional<unsigned> checkedReplay(std::optional<unsigned> n, std::size_t count) {
  DELTAARRAY_CHECK(!n || *n < count,
                   "TaskReplay: expected a job number below " << count << ", got " << *n);
  return n;
}

/// Job @p n of @p jobs keeps its record (TranslationJob::keepRecord) and its field after
/// every tick (and its goal), into the returned recorder; nothing is changed (and null returned)
/// when @p n is unset. @throws invalid_argument as checkedReplay() when there is no job @p n.
template <typename Field, typename Grid>
std::shared_ptr<ReplayFields> keepForReplay(std::vector<TranslationJob<Field>>& jobs,
                                            std::optional<unsigned> n, const Grid& grid) {
  if (!checkedReplay(n, jobs.size())) return nullptr;
  auto fields = std::make_shared<ReplayFields>();
  TranslationJob<Field>& job = jobs[*n];
  job.keepRecord = true;
  if (job.field) fields->add(grid, *job.field);
  auto inner = std::move(job.feedback);
  if (inner)
    job.feedback = [inner, fields, grid](const ObjectSample& s, Field& f) {
      inner(s, f);
      fields->add(grid, f);
    };
  return fields;
}

template <typename Controller>
bool saveReplay(const std::string& path, const Controller& controller, const ObjectSpec& object,
                const TranslationOutcome& outcome, const ReplayFields* fields,
                const ReplayInfo& info);

/// The replay of job N of an experiment's job list: job N keeps its record and its field
/// after every tick (keepForReplay()); save() writes its page once the jobs have run. Does
/// nothing when N is unset (an experiment run without a replay).
///
///     auto jobs = poseJobs(tasks, law);
///     const report::TaskReplay replay(jobs, n, grid);
///     const auto out = runTranslations(workers, jobs, {ticks, true});
///     replay.save(dir + "/replay.html", workers.controller(0), object, out, {"pose"});
class TaskReplay {
 public:
  /// @throws invalid_argument as checkedReplay() when there is no job @p n.
  template <typename Field, typename Grid>
  TaskReplay(std::vector<TranslationJob<Field>>& jobs, std::optional<unsigned> n, const Grid& grid)
      : n_(n), fields_(keepForReplay(jobs, n, grid)) {}

  /// Writes @p path, the page of job N of @p outcomes run by @p controller carrying
  /// @p object; its title is @p info's followed by ": task N (status)". Returns whether a
  /// page was written: not when N is unset, nor when the rollout has no tick (skipped).
  /// @throws invalid_argument if @p outcomes has no job N; as io::writeReplay.
  template <typename Controller>
  bool save(const std::string& path, const Controller& controller, const ObjectSpec& object,
            const std::vector<TranslationOutcome>& outcomes, ReplayInfo info) const {
    if (!fields_) return false;
    checkedReplay(n_, outcomes.size());
    const TranslationOutcome& o = outcomes[*n_];
    info.title += ": task " + std::to_string(*n_) + " (" + o.statusName() + ")";
    return saveReplay(path, controller, object, o, fields_.get(), info);
  }
  /// save(), the goal shown that of task N of @p tasks (TranslationTask: a position, PoseTask:
  /// a pose), for fields that do not tell their goal (a table).
  template <typename Controller, typename Task>
  bool save(const std::string& path, const Controller& controller, const ObjectSpec& object,
            const std::vector<TranslationOutcome>& outcomes, const std::vector<Task>& tasks,
            ReplayInfo info) const {
    if (!fields_) return false;
    checkedReplay(n_, tasks.size());
    const auto& goal = tasks[*n_].goal;
    if constexpr (std::is_same_v<std::decay_t<decltype(goal)>, Pose2>) {
      info.goal = goal;
    } else {
      info.goal = Pose2(goal, 0.0);
      info.goalHeading = false;
    }
    return save(path, controller, object, outcomes, std::move(info));
  }

 private:
  std::optional<unsigned> n_;
  std::shared_ptr<ReplayFields> fields_;
};

/// Writes the replay page of the rollout in @p trajectory and @p fingertips (status
/// @p status) driven by @p controller (cells, phase groups, walls, fault mask) carrying
/// @p object, its field from @p fields (null: the controller's now; also the goal unless
/// @p info has one), to @p path. Returns whether it was written: a rollout without a tick
/// (a skipped job has no record at all) has no page.
/// @throws as io::writeReplay.
template <typename Controller>
bool saveReplay(const std::string& path, const Controller& controller, const ObjectSpec& object,
                const ObjectTrajectory& trajectory, const FingertipRecord& fingertips,
                const std::string& status, const ReplayFields* fields, const ReplayInfo& info) {
  if (trajectory.size() < 2) return false;  // a replay needs a tick
  io::ReplayScene scene = io::replayScene(controller, object, info.faults);
  scene.title = info.title;
  scene.goal = info.goal;
  scene.goalHeading = info.goalHeading;
  if (!info.goal && fields && fields->goal)  // the goal the field steered to
    std::tie(scene.goal, scene.goalHeading) = *fields->goal;
  if (fields && !fields->frames.empty()) {
    // One frame per sample: the field is not sampled after the last tick (nothing follows it).
    scene.fieldFrames = fields->frames;
    scene.fieldFrames.resize(trajectory.size(), scene.fieldFrames.back());
  }
  if (fields && !fields->walls.empty()) scene.walls = fields->walls;
  io::setReplayOutcome(scene, status, trajectory);
  if (scene.goal && scene.goalHeading)
    scene.finalHeadingError =
        symmetricHeadingError(trajectory.back().heading() - scene.goal->yaw, info.symmetry);
  io::writeReplay(path, scene, trajectory, fingertips);
  return true;
}

/// saveReplay() of a rollout (RolloutRequest::recordFingertips set).
template <typename Controller>
bool saveReplay(const std::string& path, const Controller& controller, const ObjectSpec& object,
                const RolloutResult& result, const ReplayFields* fields, const ReplayInfo& info) {
  return saveReplay(path, controller, object, result.trajectory, result.fingertips,
                    toString(result.status), fields, info);
}

// An outcome's replay shows its record (trajectory, fingertips) and its status (statusName():
// ran, status, skipReason, error); the path, headings and times repeat the trajectory, and
// final, finalYaw, yieldedSteps and message are not on the page. A field added to
// TranslationOutcome stops the build here until it is shown or named as left out.
static_assert(fieldsAre<TranslationOutcome>("ran", "status", "skipReason", "final", "finalYaw",
                                            "path", "headings", "times", "yieldedSteps", "message",
                                            "trajectory", "fingertips", "error"),
              "saveReplay: TranslationOutcome's fields changed: decide whether the replay shows "
              "the new one, then update this list (report/task_replay.hpp)");

/// saveReplay() of an experiment's outcome (its record kept: keepForReplay()).
template <typename Controller>
bool saveReplay(const std::string& path, const Controller& controller, const ObjectSpec& object,
                const TranslationOutcome& outcome, const ReplayFields* fields,
                const ReplayInfo& info) {
  return saveReplay(path, controller, object, outcome.trajectory, outcome.fingertips,
                    outcome.statusName(), fields, info);
}

/// Writes @p path, the replay page of a gait episode (tasks/gait_episode.hpp) along @p theta
/// (rad) on worker 0 of @p workers, its trajectory's profile weights set to @p weights.
/// Returns whether it was written (as saveReplay()).
template <typename Workers, typename Weights>
bool saveGaitReplay(const std::string& path, Workers& workers, const Weights& weights, double theta,
                    const GaitEpisodeOptions& options, const std::string& title) {
  auto& controller = workers.controller(0);
  controller.trajectory().profile().setWeights(weights);
  RolloutRequest rq = gaitEpisodeRequest(controller, theta, options);
  rq.recordFingertips = true;
  return saveReplay(path, controller, workers.engine(0).object(), workers.engine(0).rollout(rq),
                    nullptr, {title});
}

}  // namespace deltaarray::report
