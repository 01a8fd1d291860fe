// deltaarray: simbody
// deltaarray-ctest: --quick --replay 1 --threads 2
//
// Pose control (issue 12, item 6): the array carries a square cuboid of about nine cells in
// area to a goal pose (position and heading) with PoseFeedback closed on the measured pose,
// footprint activation on, and follows timed paths with PathTracker. Beyond the paper.
//
// 1. Random pose tasks on the 8x8 hex array, ideal and with the paper's z-defects.
// 2. Path tracking on the ideal hex array: a square (turning in place at its corners) and a
//    circle, the heading following the tangent.
// 3. The pose tasks again on the 8x8 square array: one template over the grid type.
// Writes summary.json, tasks_<scene>.csv, traces_<scene>.csv (errors every tick), track_<path>.csv
// and SVG figures (paths with the outline every second, errors over time); with --replay N the
// replay page of task N of each scene, replay_<scene>.html.
//
// Pose tasks are told the square's 4-fold symmetry (a heading goal is any of four equivalent
// ones; the heading error is reported modulo 90 degrees); the paths are told none, so the
// heading must follow the tangent through whole turns. Gains, speed budget and activation
// margin come from a small sweep (docs/results.md, "Pose control"): PoseFeedback's defaults
// (k = 3 / s, 0.05 m/s, share 0.5) and margin 0 left the object rocking on a single row of
// deltas at some goals and the circle's turn rate capped. --hold off turns off the hold of a
// reached goal (PoseHoldOptions, on by default), for the side-by-side in docs/results.md.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/kinematics/defects.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/report/task_replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Pose2;

namespace {

const da::Ellipse kGait({0.008, 0.004, 0.5});  // d1, d2 (m), period (s), as attractor_accuracy
constexpr int kSymmetry = 4;                   // a square looks the same after 90 degrees

/// What every part shares.
struct Setup {
  examples::Options opt;
  da::ObjectSpec object;
  double side = 0.0;    // the square's side, m
  double radius = 0.0;  // its circumradius, m
  int tasks = 30;
  int ticks = 700;
  // Gains, speed budget and activation margin as chosen by the sweep in docs/results.md.
  da::PoseControlSettings settings = da::simulatedPoseControl(kSymmetry);
  da::World scene;  // the ideal array (the object set in makeWorkers())
};

template <typename Engine, typename Field, typename Grid>
auto makeWorkers(const Setup& x, const Grid& grid, const Field& field, const da::World& scene) {
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Field>;
  Controller prototype(grid, da::TwoPhase{}, kGait, field);
  prototype.setActivation(da::FootprintActivation(x.object, x.settings.activation));
  da::World world = scene;
  world.object = x.object;
  return da::RolloutWorkers<Controller, da::ArraySimulator<Controller, Engine>>::withEngineArgs(
      x.opt.threads, prototype, world, Engine::Options::poseControl());
}

/// The pose tasks of one array: the same code for every grid type.
template <typename Engine, typename Grid>
da::io::Json poseTasks(const Setup& x, const Grid& grid, const da::World& scene,
                       const std::string& name) {
  const double s = grid.spacing();
  // Start and goal headings are random: the footprint at any heading must stay on the array.
  const da::TaskRegion region(grid, x.radius + 0.005, da::TaskRegion::Shape::kDisc);
  const auto tasks = da::samplePoseTasks(region, x.tasks, da::Rng::derive(x.opt.seed, 1), 2 * s);
  auto workers = makeWorkers<Engine>(
      x, grid, da::PoseFeedback(Pose2(), x.settings.maxSpeed, x.radius, x.settings.law), scene);
  auto jobs = da::poseJobs(tasks, [&](const da::PoseTask& t) {
    return da::PoseFeedback(t.goal, x.settings.maxSpeed, x.radius, x.settings.law);
  });
  const da::report::TaskReplay replay(jobs, x.opt.replay, grid);  // --replay N
  da::ProgressReporter progress("pose tasks (" + name + ")", static_cast<long>(jobs.size()));
  const auto out = examples::runTranslations(workers, jobs, {x.ticks, true}, &progress);
  const std::string replayPath = x.opt.out + "/replay_" + name + ".html";
  if (replay.save(replayPath, workers.controller(0), x.object, out,
                  {"pose_control, " + name + " array", {}, {}, kSymmetry}))
    std::printf("wrote %s\n", replayPath.c_str());
  const da::PoseTolerance tolerance{0.05 * s, 1.0 * da::kRadPerDeg};
  const da::PoseEvaluation ev = da::evaluatePoses(out, tasks, kSymmetry, tolerance, kGait.period());

  // Per task: final errors and status; per tick: the error traces (to explain failures).
  da::io::CsvWriter csv({"task", "start_x", "start_y", "start_yaw", "goal_x", "goal_y", "goal_yaw",
                         "final_x", "final_y", "final_yaw", "position_error_spacings",
                         "yaw_error_deg", "last_cycle_mean_error_spacings",
                         "last_cycle_max_error_spacings", "last_cycle_max_heading_deg",
                         "time_to_goal_s", "ok"});
  da::io::CsvWriter traces({"task", "t", "position_error_spacings", "yaw_error_deg"});
  std::vector<da::PoseErrorTrace> shown;
  std::vector<std::string> names;
  std::vector<Pose2> goals;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const da::PoseTask& t = tasks[k];
    const double kk = static_cast<double>(k);
    csv.row({kk, t.start.x, t.start.y, t.start.yaw, t.goal.x, t.goal.y, t.goal.yaw,
             out[k].final.x(), out[k].final.y(), out[k].finalYaw, ev.perTaskPosition[k] / s,
             ev.perTaskHeading[k] * da::kDegPerRad, ev.perTaskLastCycleMeanPosition[k] / s,
             ev.perTaskLastCycleMaxPosition[k] / s,
             ev.perTaskLastCycleMaxHeading[k] * da::kDegPerRad, ev.perTaskTimeToGoal[k],
             out[k].ok() ? 1.0 : 0.0});
    const da::PoseErrorTrace trace = da::poseErrorTrace(out[k], t.goal, kSymmetry);
    for (std::size_t i = 0; i < trace.times.size(); ++i)
      traces.row({kk, trace.times[i], trace.position[i] / s, trace.heading[i] * da::kDegPerRad});
    if (k < 6) {
      shown.push_back(trace);
      names.push_back("task " + std::to_string(k));
    }
    if (k < 4) goals.push_back(t.goal);
  }
  for (std::size_t k : ev.missed)
    std::fprintf(stderr, "%s task %zu: %s, final error %.4f spacings, %.3f deg\n", name.c_str(), k,
                 out[k].statusName().c_str(), ev.perTaskPosition[k] / s,
                 ev.perTaskHeading[k] * da::kDegPerRad);
  csv.save(x.opt.out + "/tasks_" + name + ".csv");
  traces.save(x.opt.out + "/traces_" + name + ".csv");
  const std::vector<da::TranslationOutcome> first(out.begin(), out.begin() + long(goals.size()));
  da::report::savePoseFigure(x.opt.out + "/paths_" + name + ".svg", grid, x.object, goals, first,
                             name + ": start (filled), outline every 1 s, goal (dashed)");
  da::report::savePoseErrorFigure(x.opt.out + "/errors_" + name + ".svg", shown, names, s, name);

  da::io::Json j = da::report::poseEvaluationJson(ev, s);
  std::printf(
      "%-7s position %.4f ± %.4f spacings, heading %.3f ± %.3f deg, success %d/%d, "
      "time to goal %.1f s (%d reached), failed %d\n"
      "        last gait cycle: error mean %.4f spacings, max %.4f (worst task %.4f), heading "
      "max %.3f deg (worst task %.3f)\n",
      name.c_str(), ev.position.mean / s, ev.position.stddev / s, ev.heading.mean * da::kDegPerRad,
      ev.heading.stddev * da::kDegPerRad, ev.succeeded, ev.tasks, ev.timeToGoal.mean,
      ev.timeToGoal.count, ev.position.failed, ev.lastCycleMeanPosition.mean / s,
      ev.lastCycleMaxPosition.mean / s, ev.lastCycleMaxPosition.max / s,
      ev.lastCycleMaxHeading.mean * da::kDegPerRad, ev.lastCycleMaxHeading.max * da::kDegPerRad);
  return j;
}

/// A square of half side @p a about @p c, turning in place at its corners, or a circle of
/// radius a (72 waypoints); the heading along the tangent, the centre at @p speed m/s (and
/// the turns at @p turnRate rad/s).
da::PosePath tangentPath(bool square, const da::Vec2& c, double a, double speed, double turnRate) {
  std::vector<Pose2> w;
  const da::Vec2 corner[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int k = 0; square && k < 4; ++k) {
    w.emplace_back(c + a * corner[k], k * 0.5 * da::kPi);  // edge k, then the turn
    w.emplace_back(c + a * corner[(k + 1) % 4], k * 0.5 * da::kPi);
  }
  for (int k = 0; !square && k <= 72; ++k) {
    const double phi = da::kTwoPi * k / 72;
    w.emplace_back(c + a * da::Vec2(std::cos(phi), std::sin(phi)), phi + 0.5 * da::kPi);
  }
  return da::PosePath::fromSpeed(w, speed, turnRate);
}

/// One path followed on the ideal hex array; errors from @p settle seconds on.
template <typename Engine, typename Grid>
da::io::Json trackPath(const Setup& x, const Grid& grid, const std::string& name,
                       const da::PosePath& path, double settle) {
  da::checkPathOnArray(grid, x.object, path, "pose_control");
  da::PoseFeedbackOptions law = x.settings.law;
  law.symmetry = 1;  // the heading follows the tangent: a full turn must be tracked as one
  const da::PathTracker tracker(path, x.settings.maxSpeed, x.radius, law);
  auto workers = makeWorkers<Engine>(x, grid, tracker, x.scene);
  const int ticks = static_cast<int>(std::ceil(path.endTime() / x.scene.tickLength));
  const auto out = examples::runTranslations(workers, {da::trackingJob(tracker)}, {ticks, true});
  const da::TrackingErrors e = da::trackingErrors(path, out[0], settle, 1);
  da::io::CsvWriter csv({"t", "x", "y", "yaw", "ref_x", "ref_y", "ref_yaw"});
  for (std::size_t k = 0; k < out[0].path.size(); ++k) {
    const Pose2 p = da::poseAt(out[0], k);
    const Pose2 r = path.pose(out[0].times[k]);
    csv.row({out[0].times[k], p.x, p.y, p.yaw, r.x, r.y, r.yaw});
  }
  csv.save(x.opt.out + "/track_" + name + ".csv");
  da::report::savePoseFigure(x.opt.out + "/path_" + name + ".svg", grid, x.object,
                             {path.waypoints().back()}, out,
                             name + " path: outline every 2 s, status " + out[0].statusName(), 2.0);
  std::printf(
      "path %-6s %s: cross-track rms %.3f mm, max %.3f mm; heading rms %.3f deg "
      "(%.0f s, from %.0f s on)\n",
      name.c_str(), out[0].statusName().c_str(), e.rmsCrossTrack * 1e3, e.maxCrossTrack * 1e3,
      e.rmsHeading * da::kDegPerRad, path.endTime(), settle);
  da::io::Json j = da::report::trackingJson(e);
  j["status"] = out[0].statusName();
  j["duration_s"] = path.endTime();
  return j;
}

template <typename Engine>
int exampleMain(Setup x) {
  const da::Stopwatch wallStart;
  if (x.opt.quick) x.tasks = 2, x.ticks = 200;
  const da::HexGrid8x8 hex;
  x.side = std::sqrt(9.0 * hex.cellArea());  // ~9 hex cells of area, as attractor_accuracy
  x.radius = x.side / std::sqrt(2.0);
  x.object = da::ObjectSpec::cuboid(x.side, x.side, 0.01, 0.1);
  da::World defects;
  defects.baseZOffsets =
      da::drawBaseZOffsets(da::HexGrid8x8::kSize, kGait.lift(), da::Rng::derive(x.opt.seed, 1000))
          .col(2);
  da::io::Json summary;
  summary["engine"] = Engine::kName;
  summary["seed"] = x.opt.seed;
  summary["quick"] = x.opt.quick;
  summary["tasks"] = x.tasks;
  summary["ticks"] = x.ticks;
  summary["tick_length_s"] = x.scene.tickLength;
  summary["object_side_m"] = x.side;
  summary["symmetry"] = kSymmetry;
  summary["max_speed_m_per_s"] = x.settings.maxSpeed;
  summary["position_gain_per_s"] = x.settings.law.positionGain;
  summary["heading_gain_per_s"] = x.settings.law.headingGain;
  summary["rotation_share"] = x.settings.law.rotationShare;
  summary["activation_margin_m"] = x.settings.activation.margin;
  summary["hold"] = x.settings.law.hold.enabled;
  // A world the engine cannot represent is refused here, before anything runs.
  da::World world = x.scene;
  world.object = x.object;
  da::checkEngineAccepts<Engine>(world, da::HexGrid8x8::kSize, Engine::Options::poseControl());
  summary["ideal"] = poseTasks<Engine>(x, hex, x.scene, "ideal");
  summary["defect"] = poseTasks<Engine>(x, hex, defects, "defect");

  // Paths around the array's centre, slow against the caps (0.04 m/s, 0.54 rad/s).
  const da::Vec2 c = hex.bounds().center();
  const double a = 0.04;           // m: half side of the square, radius of the circle
  constexpr double kSettle = 2.0;  // s: the gait starts from rest
  da::io::Json paths;
  paths["settle_s"] = kSettle;
  paths["square"] =
      trackPath<Engine>(x, hex, "square", tangentPath(true, c, a, 0.01, 0.2), kSettle);
  paths["circle"] =
      trackPath<Engine>(x, hex, "circle", tangentPath(false, c, a, 0.01, 0.0), kSettle);
  summary["paths"] = paths;

  summary["square"] = poseTasks<Engine>(x, da::SquareGrid<8, 8>(), x.scene, "square");
  const double seconds = wallStart.seconds();
  summary["wall_seconds"] = seconds;
  summary["threads"] = x.opt.threads;
  summary["interrupted"] = da::interruptRequested();  // Ctrl-C: a partial run
  summary.save(x.opt.out + "/summary.json");
  std::printf("wrote %s in %.0f s on %u threads\n", x.opt.out.c_str(), seconds, x.opt.threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("pose_control", [&] {
    Setup x;
    std::string engine = da::defaultEngine();
    std::string hold = "on";
    x.opt.out = "out/pose_control";
    examples::Cli cli("pose_control", "pose tasks and path tracking with PoseFeedback (issue 12)");
    cli.common(x.opt, examples::kAllCommon | examples::kReplay)
        .choice("--engine", engine, da::engineNames(), "the physics engine")
        .choice("--hold", hold, {"on", "off"},
                "hold a reached goal (stop the gait, fingertips level)");
    cli.parse(argc, argv);
    x.settings.law.hold.enabled = hold == "on";
    return da::withEngine(engine,
                          [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(x); });
  });
}
