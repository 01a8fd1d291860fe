#pragma once
/// @file
/// Replay pages for the examples (deltaarray/io/replay.hpp): translate writes one for its
/// rollout; the experiments write one for task N with --replay N (Options::replay, TaskReplay).
/// The replayed rollout is the one evaluated (TranslationJob::keepRecord), with the field the
/// controller ran after every tick.

#include <deltaarray/control/feedback.hpp>
#include <deltaarray/control/pose_feedback.hpp>
#include <deltaarray/field/field_traits.hpp>
#include <deltaarray/field/fields.hpp>
#include <deltaarray/io/replay.hpp>
#include <deltaarray/tasks/evaluation.hpp>
#include <deltaarray/tasks/gait_episode.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace examples {

/// What a replay shows besides the record and the array.
struct ReplayInfo {
  ReplayInfo(std::string title_ = "", std::optional<deltaarray::Pose2> goal_ = {},
             deltaarray::FaultSet faults_ = {}, int symmetry_ = 1)
      : title(std::move(title_)), goal(goal_), symmetry(symmetry_), faults(std::move(faults_)) {}
  std::string title;                      ///< the page's first line
  std::optional<deltaarray::Pose2> goal;  ///< the goal (unset: none)
  bool goalHeading = true;                ///< false: a goal position only
  int symmetry = 1;  ///< the object looks the same after 2 pi / symmetry (its heading error)
  deltaarray::FaultSet faults;  ///< the scene's faults, unknown to the controller
};

/// The goal a field steers to, if it tells: a pose feedback's pose, a position feedback's
/// position, a radial attractor's centre (also inside walls); else nothing. Second: whether
/// the goal has a heading.
template <typename Field>
std::optional<std::pair<deltaarray::Pose2, bool>> goalOf(const Field& f) {
  namespace da = deltaarray;
  if constexpr (da::has_walls_v<Field>) {
    return goalOf(f.inner());
  } else if constexpr (std::is_same_v<Field, da::RadialAttractor>) {
    return std::make_pair(da::Pose2(f.center(), 0.0), false);
  } else if constexpr (std::is_base_of_v<da::PoseFeedback, Field>) {
    return std::make_pair(f.goal(), true);
  } else if constexpr (std::is_base_of_v<da::PositionFeedback, Field>) {
    return std::make_pair(da::Pose2(f.goal(), 0.0), false);
  } else {
    return std::nullopt;
  }
}

/// The field a rollout ran, at every delta centre (m/s): a frame at the start and one after
/// every tick; the walls of its field, if it has walls; its goal, if it tells (goalOf()).
struct ReplayFields {
  std::vector<std::vector<deltaarray::Vec2>> frames;
  std::vector<std::uint8_t> walls;
  std::optional<std::pair<deltaarray::Pose2, bool>> goal;

  ReplayFields() = default;
  /// The first frame: @p field at @p grid's centres.
  template <typename Grid, typename Field>
  ReplayFields(const Grid& grid, const Field& field) {
    add(grid, field);
  }

  /// Appends @p field at @p grid's centres (and takes its walls the first time).
  template <typename Grid, typename Field>
  void add(const Grid& grid, const Field& field) {
    std::vector<deltaarray::Vec2> v;
    for (int i = 0; i < Grid::kSize; ++i)
      v.push_back(field.velocity(i, grid.center(i)));
    if (frames.empty()) goal = goalOf(field);
    frames.push_back(std::move(v));
    if constexpr (deltaarray::has_walls_v<Field>)
      if (walls.empty())
        for (int i = 0; i < Grid::kSize; ++i)
          walls.push_back(field.raised(i) ? 1 : 0);
  }
};

/// --replay @p n for an experiment of @p count rollouts: @p n itself (unset: no replay).
/// @throws std::runtime_error "--replay expects ..." when there is no rollout @p n.
inline std::optional<unsigned> checkedReplay(std::optional<unsigned> n, std::size_t count) {
  if (n && *n >= count)
    throw std::runtime_error("--replay expects a task number below " + std::to_string(count) +
                             ", got " + std::to_string(*n));
  return n;
}

/// Job @p n of @p jobs keeps its record (TranslationJob::keepRecord) and its field after
/// every tick (and its goal), into the returned recorder; nothing is changed (and null returned)
/// when @p n is unset. @throws std::runtime_error "--replay expects ..." when there is no task @p
/// n.
template <typename Field, typename Grid>
std::shared_ptr<ReplayFields> keepForReplay(std::vector<deltaarray::TranslationJob<Field>>& jobs,
                                            std::optional<unsigned> n, const Grid& grid) {
  if (!checkedReplay(n, jobs.size())) return nullptr;
  auto fields = std::make_shared<ReplayFields>();
  deltaarray::TranslationJob<Field>& job = jobs[*n];
  job.keepRecord = true;
  if (job.field) fields->add(grid, *job.field);
  auto inner = std::move(job.feedback);
  if (inner)
    job.feedback = [inner, fields, grid](const deltaarray::ObjectSample& s, Field& f) {
      inner(s, f);
      fields->add(grid, f);
    };
  return fields;
}

template <typename Controller>
void saveReplay(const std::string& path, const Controller& controller,
                const deltaarray::ObjectSpec& object, const deltaarray::TranslationOutcome& outcome,
                const ReplayFields* fields, const ReplayInfo& info);

/// --replay N of an experiment's job list: job N keeps its record and its field after every
/// tick (keepForReplay()); save() writes its page once the jobs have run. Does nothing when N
/// is unset.
///
///     auto jobs = da::poseJobs(tasks, law);
///     const examples::TaskReplay replay(jobs, opt.replay, grid);
///     const auto out = da::runTranslations(workers, jobs, {ticks, true});
///     replay.save(opt.out + "/replay.html", workers.controller(0), object, out, {"pose"});
class TaskReplay {
 public:
  /// @throws std::runtime_error "--replay expects ..." when there is no job @p n.
  template <typename Field, typename Grid>
  TaskReplay(std::vector<deltaarray::TranslationJob<Field>>& jobs, std::optional<unsigned> n,
             const Grid& grid)
      : n_(n), fields_(keepForReplay(jobs, n, grid)) {}

  /// Writes @p path, the page of job N of @p outcomes run by @p controller carrying
  /// @p object; its title is @p info's followed by ": task N (status)".
  template <typename Controller>
  void save(const std::string& path, const Controller& controller,
            const deltaarray::ObjectSpec& object,
            const std::vector<deltaarray::TranslationOutcome>& outcomes, ReplayInfo info) const {
    if (!fields_) return;
    const deltaarray::TranslationOutcome& o = outcomes.at(*n_);
    info.title += ": task " + std::to_string(*n_) + " (" + o.statusName() + ")";
    saveReplay(path, controller, object, o, fields_.get(), info);
  }
  /// save(), the goal shown that of task N of @p tasks (TranslationTask: a position, PoseTask:
  /// a pose), for fields that do not tell their goal (a table).
  template <typename Controller, typename Task>
  void save(const std::string& path, const Controller& controller,
            const deltaarray::ObjectSpec& object,
            const std::vector<deltaarray::TranslationOutcome>& outcomes,
            const std::vector<Task>& tasks, ReplayInfo info) const {
    if (!fields_) return;
    const auto& goal = tasks.at(*n_).goal;
    if constexpr (std::is_same_v<std::decay_t<decltype(goal)>, deltaarray::Pose2>) {
      info.goal = goal;
    } else {
      info.goal = deltaarray::Pose2(goal, 0.0);
      info.goalHeading = false;
    }
    save(path, controller, object, outcomes, std::move(info));
  }

 private:
  std::optional<unsigned> n_;
  std::shared_ptr<ReplayFields> fields_;
};

/// Writes the replay page of the rollout in @p trajectory and @p fingertips (status
/// @p status) driven by @p controller (cells, phase groups, walls, fault mask) carrying
/// @p object, its field from @p fields (null: the controller's now; also the goal unless
/// @p info has one), to @p path, and prints
/// "wrote PATH (N kB)".
/// @throws as io::writeReplay.
template <typename Controller>
void saveReplay(const std::string& path, const Controller& controller,
                const deltaarray::ObjectSpec& object,
                const deltaarray::ObjectTrajectory& trajectory,
                const deltaarray::FingertipRecord& fingertips, const std::string& status,
                const ReplayFields* fields, const ReplayInfo& info) {
  namespace da = deltaarray;
  if (trajectory.size() < 2) {  // a replay needs a tick (a skipped job has no record at all)
    std::printf("no replay %s: the rollout has no tick (%s)\n", path.c_str(), status.c_str());
    return;
  }
  da::io::ReplayScene scene = da::io::replayScene(controller, object, info.faults);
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
  da::io::setReplayOutcome(scene, status, trajectory);
  if (scene.goal && scene.goalHeading)
    scene.finalHeadingError =
        da::wrapAngle(trajectory.back().heading() - scene.goal->yaw, da::kTwoPi / info.symmetry);
  da::io::writeReplay(path, scene, trajectory, fingertips);
  std::printf("wrote %s (%.0f kB)\n", path.c_str(),
              static_cast<double>(std::filesystem::file_size(path)) / 1e3);
}

/// saveReplay() of a rollout (RolloutRequest::recordFingertips set).
template <typename Controller>
void saveReplay(const std::string& path, const Controller& controller,
                const deltaarray::ObjectSpec& object, const deltaarray::RolloutResult& result,
                const ReplayFields* fields, const ReplayInfo& info) {
  saveReplay(path, controller, object, result.trajectory, result.fingertips,
             deltaarray::toString(result.status), fields, info);
}

/// saveReplay() of an experiment's outcome (its record kept: keepForReplay()).
template <typename Controller>
void saveReplay(const std::string& path, const Controller& controller,
                const deltaarray::ObjectSpec& object, const deltaarray::TranslationOutcome& outcome,
                const ReplayFields* fields, const ReplayInfo& info) {
  saveReplay(path, controller, object, outcome.trajectory, outcome.fingertips, outcome.statusName(),
             fields, info);
}

/// Writes @p path, the replay page of a gait episode (tasks/gait_episode.hpp) along @p theta
/// (rad) on worker 0 of @p workers, its trajectory's profile weights set to @p weights.
template <typename Workers, typename Weights>
void saveGaitReplay(const std::string& path, Workers& workers, const Weights& weights, double theta,
                    const deltaarray::GaitEpisodeOptions& options, const std::string& title) {
  auto& controller = workers.controller(0);
  controller.trajectory().profile().setWeights(weights);
  deltaarray::RolloutRequest rq = deltaarray::gaitEpisodeRequest(controller, theta, options);
  rq.recordFingertips = true;
  saveReplay(path, controller, workers.engine(0).object(), workers.engine(0).rollout(rq), nullptr,
             {title});
}

}  // namespace examples
