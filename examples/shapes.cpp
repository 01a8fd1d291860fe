// deltaarray: simbody
// deltaarray-ctest: --quick --replay 0
//
// Parts of any planar shape (issue 27, item 6; beyond the paper): the ten benchmark shapes
// (geometry/benchmark_shapes.hpp: block, cross, diamond, hexagon, star, triangle,
// parallelogram, semicircle, trapezium, disc; each the 9-cell plate's area, 10 mm, 0.1 kg)
// carried on the 8x8 hex array to 20 random goal poses each, and the paper's open-loop
// attractor run on every shape.
//
// Tasks: start and goal positions uniform over the points where the disc of the shape's
// bounding radius (about its centroid) plus --clearance (5 mm) lies wholly on the array, at
// least 2 spacings apart, both headings uniform: the whole outline is on the array at any
// heading. This is conservative: an elongated shape (the parallelogram, the diamond) at a given
// heading fits at points the disc rules out, so its tasks come from a smaller region than its
// outline needs. Where the disc leaves no room for two points 2 spacings apart (the
// parallelogram: bounding radius 117 mm on an array about 270 mm tall), the start and goal
// poses are drawn one by one instead, uniform over the array's box and headings, each redrawn
// until its whole outline is on the array (summary.json: task_region "pose_by_pose"); the part
// may then overhang the array's edge while it turns between them. A shape that fits neither
// way is refused by name before any rollout runs.
//
// Closed loop, scenes `ideal` and `defect` (the paper's z-defects: base offsets uniform in
// (-d2/4, d2/4) for the paper's d2 = 4 mm, one draw for every shape): PoseFeedback through the
// camera of the robustness experiments (robustnessCameraLoop: 30 Hz, 50 ms late, 0.5 mm and
// 0.5 degree noise, 10 % of the frames dropped, a Kalman filter predicting to the present),
// footprint activation on, every shape with the one setting cameraPoseControl(symmetry) (the
// pose law's settings for this camera: gains lower than simulatedPoseControl's, the hold
// judged on a still part's averaged estimates; no gain tuned per shape), on the robustness
// experiment's low gait (1.5 mm lift: it rocks a part less) in three phases (ThreePhase: the
// two-phase rows cannot hand a narrow part lying along them from one row to the next, measured
// on the parallelogram with z-defects, docs/results.md). Heading errors up to the shape's
// symmetry (ObjectSpec::symmetryOrder(); the disc: continuous, error 0). Success: the rollout ran
// to the end and its final pose is within 0.05 spacings and 1 degree of the goal.
//
// Open loop, `attractor`: the paper's radial attractor (gain 2 / s on both axes) to each task's
// goal position on the paper's 4 mm gait, every delta active (no footprint activation, as in
// the paper), the ideal array, no sensing (open loop); where it stops is reported per shape
// (position only: it does not steer the heading).
//
// For diagnosis: --shape NAME runs one shape, --sensing perfect closes the loop on the true
// pose instead of the camera's estimate, --gait paper runs the closed loop on the 4 mm gait,
// --margin M sets the footprint activation's margin, --estimator default filters the frames with
// PoseEstimatorOptions' defaults (1e-4 m^2/s^3 and 0.03 rad^2/s^3 of process noise instead of 1e-3
// and 0.3); summary.json records the camera loop's error on a part at rest (what the hold decides
// on); --law perfect runs the camera loop with the settings for perfect sensing
// (simulatedPoseControl: gains 10 / s, the hold judged on each estimate).
// --phases 2 runs the closed loop on TwoPhase instead of ThreePhase (the parallelogram's
// stalls on z-defects, docs/results.md); --task N runs task N alone (its number kept in the
// output; --replay 0 is its page) and writes its per-tick record: trace_<shape>_<scene>.csv, a
// row a tick (pose, roll and pitch, the measured twist and the one the law gives for the true
// pose, the hold, contacts, activation, normal forces), and contacts_<shape>_<scene>.csv, a row
// per tick and delta for every delta that touches the part or is not parked (its gait group,
// activation weight, normal force, fingertip height and base offset, how far inside the
// footprint its centre lies and where in the part's frame).
//
// Every rollout runs --ticks 400 ticks of 0.05 s (20 s): the pose tasks of pose_control reach
// their goals in 3.7 s on average (docs/results.md), so 20 s leaves room for the longer moves
// and the slower shapes (the slowest task of the first full runs, two phases: 15.4 s), and it
// keeps both engines' full runs within the session (MuJoCo: 5.1 ms of CPU a tick here, Simbody
// 0.9: each full run's CPU time over its 240 000 ticks).
//
// Writes summary.json (`shapes` -> name -> `ideal`, `defect`, `attractor`), tasks_<shape>.csv
// (every task of every scene), traces_missed.csv (the error traces of the closed-loop tasks
// that missed), paths_<shape>_<scene>.svg (the first three tasks' paths with the outline every
// 2 s), overview.svg (per shape: success, errors, attractor stop error); with --replay N the
// replay page of task N of every shape and scene, replay_<shape>_<scene>.html.
//
// --quick (ctest): all ten shapes, one task each, the ideal scene and the attractor, 100
// ticks: 2.4 CPU s at clang -O3 (2.7 at -O1, the test command's build, on two phases), on one
// thread (one task per scene), so about as much wall time on an idle machine.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/kinematics/defects.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/report/task_replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Pose2;

namespace {

using Grid = da::HexGrid8x8;
const da::Ellipse kGait({0.008, 0.004, 0.5});      // the paper's: the attractor's and z-defects'
const da::Ellipse kLowGait({0.008, 0.0015, 0.5});  // the closed loop's (robustness.cpp)
constexpr double kAttractorGain = 2.0;             // 1/s, the paper's
constexpr double kPathEvery = 2.0;                 // s between outlines in the path figures
constexpr std::size_t kPathsShown = 3;             // tasks drawn per path figure
// Scenes, in tasks_<shape>.csv's `scene` column.
enum Scene : int { kIdeal, kDefect, kAttractor };
const char* const kSceneNames[] = {"ideal", "defect", "attractor"};

struct Setup {
  examples::Options opt;
  Grid grid;
  int tasks = 20;
  unsigned ticks = 400;               // 20 s (the file comment)
  double clearance = 0.005;           // m, beyond the bounding radius
  std::string only = "all";           // --shape
  bool camera = true;                 // --sensing camera (false: perfect, the simulator's pose)
  bool cameraLaw = true;              // --law camera (cameraPoseControl) or perfect (simulated)
  std::optional<double> margin;       // --margin: the activation margin (unset: the setting's)
  std::optional<unsigned> task;       // --task: run this task alone and write its traces
  unsigned phases = 3;                // --phases: the closed loop's gait partition (2 or 3)
  da::Ellipse closedGait = kLowGait;  // --gait low (paper: kGait, the diagnosis of stalls)
  da::CameraLoopOptions cameraLoop = da::robustnessCameraLoop();
  da::World ideal;
  da::World defects;  // the ideal array plus the z-defects
  const da::World& scene(Scene s) const { return s == kDefect ? defects : ideal; }
  /// Whether the closed loop runs the settings for a noisy camera (cameraPoseControl).
  bool noisyLaw() const { return camera && cameraLaw; }
  /// The closed loop's settings for a part of @p symmetry-fold symmetry.
  da::PoseControlSettings law(int symmetry) const {
    return noisyLaw() ? da::cameraPoseControl(symmetry) : da::simulatedPoseControl(symmetry);
  }
};

/// One benchmark shape and its tasks.
struct Part {
  std::string name;
  da::ObjectSpec object;
  int symmetry = 1;
  double margin = 0.0;      // m: radius of the disc kept on the array
  bool poseByPose = false;  // the disc left no room: start and goal poses drawn one by one
  std::vector<da::PoseTask> tasks;
  std::size_t firstTask = 0;  // the number of tasks[0] (--task N: N)
};

/// --task: keeps only task *x.task of @p p's tasks (its number in Part::firstTask).
/// @throws invalid_argument when there is no such task.
void keepOnlyTask(const Setup& x, Part& p) {
  if (!x.task) return;
  DELTAARRAY_CHECK(*x.task < p.tasks.size(), "shapes: --task expects a task number below "
                                                 << p.tasks.size() << ", got " << *x.task);
  p.tasks = {p.tasks[*x.task]};
  p.firstTask = *x.task;
}

/// A pose uniform over the array's bounding box and headings, redrawn from @p rng until the
/// whole outline lies on the array (and, with @p from, it is @p minDistance or more from it).
/// @throws invalid_argument naming the shape after TaskRegion::kMaxDraws draws.
Pose2 drawPose(const Grid& grid, const Part& p, da::Rng& rng, const Pose2* from,
               double minDistance) {
  const da::Box2 box = grid.bounds();
  for (int draws = 0; draws < da::TaskRegion::kMaxDraws; ++draws) {
    const double x = rng.uniform(box.min().x(), box.max().x());
    const double y = rng.uniform(box.min().y(), box.max().y());
    const Pose2 pose(x, y, da::wrapAngle(rng.uniform(-da::kPi, da::kPi)));
    if (!da::footprintOffArray(grid, p.object, pose) &&
        (!from || (pose.position() - from->position()).norm() >= minDistance))
      return pose;
  }
  DELTAARRAY_CHECK(false, "shapes: the " << p.name << " cannot be placed on the array: no pose "
                                         << (from ? "2 spacings from the start " : "")
                                         << "with its whole outline on it in "
                                         << da::TaskRegion::kMaxDraws << " draws");
  return Pose2();
}

/// The shape @p name with its tasks (the file comment: the disc region, else pose by pose); a
/// shape that cannot be placed on the array is refused here, by name, before any rollout runs.
Part makePart(const Setup& x, const std::string& name) {
  Part p;
  p.name = name;
  p.object = da::ObjectSpec::shaped(da::benchmarkShape(name));
  p.symmetry = p.object.symmetryOrder();
  p.margin = p.object.footprintCircumradius() + x.clearance;
  const double minDistance = 2.0 * x.grid.spacing();
  try {
    const da::TaskRegion region = da::anyHeadingRegion(x.grid, p.object, x.clearance, "shapes");
    p.tasks = da::samplePoseTasks(region, x.tasks, da::Rng::derive(x.opt.seed, 1), minDistance);
    keepOnlyTask(x, p);
    return p;
  } catch (const da::invalid_argument& e) {
    std::fprintf(stderr,
                 "shapes: the %s's disc of %.2f mm (bounding radius %.2f mm + %.0f mm clearance) "
                 "leaves no room for its tasks (%s): its tasks are drawn pose by pose\n",
                 name.c_str(), p.margin * 1e3, p.object.footprintCircumradius() * 1e3,
                 x.clearance * 1e3, e.what());
  }
  p.poseByPose = true;
  for (int k = 0; k < x.tasks; ++k) {
    da::Rng rng(da::Rng::derive(da::Rng::derive(x.opt.seed, 1), static_cast<std::uint64_t>(k)));
    da::PoseTask t;
    t.start = drawPose(x.grid, p, rng, nullptr, 0.0);
    t.goal = drawPose(x.grid, p, rng, &t.start, minDistance);
    t.seed = rng.bits();
    p.tasks.push_back(t);
  }
  keepOnlyTask(x, p);
  return p;
}

/// What a scene gives back for the figures and the CSV.
struct SceneResult {
  da::io::Json json;
  da::PoseEvaluation ev;
  std::vector<da::TranslationOutcome> out;
};

/// Runs @p jobs (field type Field) on controllers built from @p prototype in @p scene,
/// writing task N's replay page with --replay N.
template <typename Engine, typename Controller, typename Jobs>
std::vector<da::TranslationOutcome> runJobs(const Setup& x, const Part& p,
                                            const Controller& prototype, const da::World& scene,
                                            Jobs jobs, Scene s, da::ProgressReporter& progress) {
  da::World world = scene;
  world.object = p.object;
  if (x.task)  // --task: its record, for saveTaskTrace()
    for (auto& job : jobs)
      job.keepRecord = true;
  auto workers =
      da::RolloutWorkers<Controller, da::ArraySimulator<Controller, Engine>>::withEngineArgs(
          x.opt.threads, prototype, world, Engine::Options::poseControl());
  const da::report::TaskReplay replay(jobs, x.opt.replay, x.grid);
  auto out = examples::runTranslations(workers, jobs, {static_cast<int>(x.ticks), true}, &progress);
  const std::string name = p.name + "_" + kSceneNames[s];
  const std::string replayPath = x.opt.out + "/replay_" + name + ".html";
  if (replay.save(replayPath, workers.controller(0), p.object, out, p.tasks,
                  {"shapes, " + name, {}, {}, s == kAttractor ? 1 : p.symmetry}))
    std::printf("wrote %s\n", replayPath.c_str());
  return out;
}

/// --task N: the per-tick record of the closed-loop rollout @p o (the file comment) into
/// trace_<shape>_<scene>.csv and contacts_<shape>_<scene>.csv. The command and the hold are
/// those of the rollout's law: @p law (the task's, as the rollout started) measures after each
/// tick what the rollout's did, the true pose or, through the camera, the estimate of the
/// task's camera loop replayed from its seed (the camera draws only from its seed and the true
/// poses, so the replay sees the rollout's frames).
void saveTaskTrace(const Setup& x, const Part& p, Scene s, const da::TranslationOutcome& o,
                   da::PoseFeedback law, const std::vector<int>& groups) {
  if (o.trajectory.empty() || o.fingertips.size() != o.trajectory.size()) {
    std::fprintf(stderr,
                 "shapes: task %zu of %s, %s: no per-tick record (status %s, %zu samples, %zu "
                 "fingertip frames): no trace written\n",
                 p.firstTask, p.name.c_str(), kSceneNames[s], o.statusName().c_str(),
                 o.trajectory.size(), o.fingertips.size());
    return;
  }
  const double spacing = x.grid.spacing();
  const Eigen::VectorXd& offsets = x.scene(s).baseZOffsets;
  std::optional<da::CameraLoop> camera;  // the rollout's, as sensedPoseJobs made it
  if (x.camera) {
    camera.emplace(x.cameraLoop, x.ideal.tickLength, da::Rng::derive(p.tasks[0].seed, 9));
    camera->step(0.0, p.tasks[0].start);
  }
  da::io::CsvWriter ticks({"t",
                           "x",
                           "y",
                           "yaw_deg",
                           "roll_deg",
                           "pitch_deg",
                           "tilt_deg",
                           "z_mm",
                           "vx",
                           "vy",
                           "omega",
                           "cmd_vx",
                           "cmd_vy",
                           "cmd_omega",
                           "holding",
                           "position_error_spacings",
                           "heading_error_deg",
                           "contacts",
                           "active",
                           "touching_active",
                           "touching_parked",
                           "active_not_touching",
                           "normal_force_sum",
                           "normal_force_max",
                           "normal_force_max_delta"});
  da::io::CsvWriter deltas({"t", "delta", "group", "weight", "touching", "normal_force", "tip_z_mm",
                            "base_offset_mm", "inside_mm", "local_x_mm", "local_y_mm"});
  for (std::size_t k = 0; k < o.trajectory.size(); ++k) {
    const da::ObjectSample& q = o.trajectory[k];
    const da::FingertipFrame& f = o.fingertips[k];
    const Pose2 pose(q.position.x(), q.position.y(), q.heading());
    // The command in force during the tick that ended at this sample: the law's after the
    // sample before it (the start pose: the jobs measure it first).
    const da::Twist2 cmd = law.command();
    const bool holding = law.holding();
    const da::Mat3 R = q.orientation.toRotationMatrix();
    int active = 0, touchingActive = 0, touchingParked = 0, activeFree = 0, strongest = -1;
    double sum = 0.0, strongestForce = 0.0;
    for (int i = 0; i < f.size(); ++i) {
      const bool touching = f.touching(i);
      const double weight = f.activation.size() > 0 ? f.activation[i] : 1.0;
      const bool on = !f.parked(i);
      const double force = touching ? f.normalForce(i) : 0.0;
      active += on ? 1 : 0;
      touchingActive += touching && on ? 1 : 0;
      touchingParked += touching && !on ? 1 : 0;
      activeFree += on && !touching ? 1 : 0;
      sum += force;
      if (force > strongestForce) {
        strongestForce = force;
        strongest = i;
      }
      // The delta's centre in the part's frame (at its measured pose).
      const da::Vec2 local = da::inverse(pose).transform(x.grid.center(i));
      if (touching || on)
        deltas.row({q.t, double(i), double(groups[static_cast<std::size_t>(i)]), weight,
                    touching ? 1.0 : 0.0, force, f.positions(i, 2) * 1e3,
                    offsets.size() > 0 ? offsets[i] * 1e3 : 0.0,
                    p.object.footprintSignedDistanceLocal(local) * 1e3, local.x() * 1e3,
                    local.y() * 1e3});
    }
    ticks.row({q.t,
               pose.x,
               pose.y,
               pose.yaw * da::kDegPerRad,
               std::atan2(R(2, 1), R(2, 2)) * da::kDegPerRad,
               -std::asin(std::clamp(R(2, 0), -1.0, 1.0)) * da::kDegPerRad,
               std::acos(std::clamp(R(2, 2), -1.0, 1.0)) * da::kDegPerRad,
               q.position.z() * 1e3,
               q.linearVelocity.x(),
               q.linearVelocity.y(),
               q.angularVelocity.z(),
               cmd.v.x(),
               cmd.v.y(),
               cmd.omega,
               holding ? 1.0 : 0.0,
               (law.goal().position() - pose.position()).norm() / spacing,
               law.headingError(pose.yaw) * da::kDegPerRad,
               double(f.contacts()),
               double(active),
               double(touchingActive),
               double(touchingParked),
               double(activeFree),
               sum,
               strongestForce,
               double(strongest)});
    if (k == 0) continue;  // sample 0 is the start, which the law measured already
    if (!camera)
      law.measure(pose);
    else if (const std::optional<Pose2> seen = camera->step(q.t, pose))
      law.measure(*seen);
  }
  const std::string name = p.name + "_" + kSceneNames[s];
  ticks.save(x.opt.out + "/trace_" + name + ".csv");
  deltas.save(x.opt.out + "/contacts_" + name + ".csv");
  std::printf("wrote %s/trace_%s.csv and contacts_%s.csv (task %zu)\n", x.opt.out.c_str(),
              name.c_str(), name.c_str(), p.firstTask);
}

/// The closed loop of scene @p s (ideal or z-defects) on the gait partition @p Partition
/// (--phases: ThreePhase, or TwoPhase for the diagnosis of the stalls).
template <typename Engine, typename Partition>
std::vector<da::TranslationOutcome> runClosedLoop(const Setup& x, const Part& p, Scene s,
                                                  da::ProgressReporter& progress) {
  std::vector<da::TranslationOutcome> out;
  const da::PoseControlSettings settings = x.law(p.symmetry);
  const double radius = p.object.footprintCircumradius();
  auto law = [&](const Pose2& goal) {
    return da::PoseFeedback(goal, settings.maxSpeed, radius, settings.law);
  };
  using Controller = da::ArrayController<Grid, Partition, da::Ellipse, da::PoseFeedback>;
  Controller prototype(x.grid, Partition{}, x.closedGait, law(Pose2()));
  da::FootprintActivationOptions activation = settings.activation;
  activation.margin = x.margin.value_or(activation.margin);
  prototype.setActivation(da::FootprintActivation(p.object, activation));
  const double tick = x.ideal.tickLength;
  auto lawOf = [&](const da::PoseTask& t) { return law(t.goal); };
  if (x.camera)
    out = runJobs<Engine>(x, p, prototype, x.scene(s),
                          da::sensedPoseJobs(p.tasks, lawOf,
                                             [&](const da::PoseTask& t) {
                                               return da::CameraLoop(x.cameraLoop, tick,
                                                                     da::Rng::derive(t.seed, 9));
                                             }),
                          s, progress);
  else  // --sensing perfect: the diagnosis of the camera's share of the errors
    out = runJobs<Engine>(x, p, prototype, x.scene(s), da::poseJobs(p.tasks, lawOf), s, progress);
  if (x.task) {  // the law as the rollout started: the task's, having measured its start
    da::PoseFeedback start = law(p.tasks[0].goal);
    start.measure(p.tasks[0].start);
    std::vector<int> groups;
    for (int i = 0; i < Grid::kSize; ++i)
      groups.push_back(Partition{}.group(x.grid, i));
    saveTaskTrace(x, p, s, out[0], start, groups);
  }
  return out;
}

/// One scene of one shape: its rollouts, evaluation, JSON entry, per-task rows and traces.
template <typename Engine>
SceneResult runScene(const Setup& x, const Part& p, Scene s, da::ProgressReporter& progress,
                     da::io::CsvWriter& csv, da::io::CsvWriter& missedTraces, int shapeIndex) {
  const double spacing = x.grid.spacing();
  SceneResult r;
  if (s == kAttractor) {
    using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor>;
    const Controller prototype(
        x.grid, da::TwoPhase{}, kGait,
        da::RadialAttractor(da::Vec2::Zero(), kAttractorGain, kAttractorGain));
    r.out = runJobs<Engine>(x, p, prototype, x.scene(s),
                            da::translationJobs(p.tasks,
                                                [](const da::PoseTask& t) {
                                                  return da::RadialAttractor(t.goal.position(),
                                                                             kAttractorGain,
                                                                             kAttractorGain);
                                                }),
                            s, progress);
  } else {
    r.out = x.phases == 3 ? runClosedLoop<Engine, da::ThreePhase>(x, p, s, progress)
                          : runClosedLoop<Engine, da::TwoPhase>(x, p, s, progress);
  }
  // The attractor does not steer the heading: its success is the position's alone.
  const int symmetry = s == kAttractor ? 1 : p.symmetry;
  const da::PoseTolerance tolerance{0.05 * spacing,
                                    s == kAttractor ? da::kPi : 1.0 * da::kRadPerDeg};
  const double period = s == kAttractor ? kGait.period() : x.closedGait.period();
  r.ev = da::evaluatePoses(r.out, p.tasks, symmetry, tolerance, period);
  r.json = da::report::poseEvaluationJson(r.ev, spacing);
  std::map<std::string, int> failed = r.ev.statuses;  // by status, the ok ones left out
  failed.erase("ok");
  r.json["failed"] = failed;
  // The tasks that missed, each with its status and final errors (why: traces_missed.csv).
  da::io::Json missed = da::io::Json::array();
  for (std::size_t k : r.ev.missed) {
    da::io::Json m;
    const std::size_t number = p.firstTask + k;  // the task's number (--task N: N)
    m["task"] = static_cast<int>(number);
    m["status"] = r.out[k].statusName();
    m["position_error_spacings"] = r.ev.perTaskPosition[k] / spacing;
    m["yaw_error_deg"] = r.ev.perTaskHeading[k] * da::kDegPerRad;
    m["last_cycle_max_error_spacings"] = r.ev.perTaskLastCycleMaxPosition[k] / spacing;
    missed.push(m);
    if (s != kAttractor)
      std::fprintf(stderr, "%s %s task %zu: %s, final error %.4f spacings, %.3f deg\n",
                   p.name.c_str(), kSceneNames[s], number, r.out[k].statusName().c_str(),
                   r.ev.perTaskPosition[k] / spacing, r.ev.perTaskHeading[k] * da::kDegPerRad);
    if (s == kAttractor || r.out[k].path.empty()) continue;  // the closed loops' misses
    const da::PoseErrorTrace trace = da::poseErrorTrace(r.out[k], p.tasks[k].goal, symmetry);
    for (std::size_t i = 0; i < trace.times.size(); ++i)
      missedTraces.row({double(shapeIndex), double(s), double(number), trace.times[i],
                        trace.position[i] / spacing, trace.heading[i] * da::kDegPerRad});
  }
  r.json["missed"] = missed;
  for (std::size_t k = 0; k < p.tasks.size(); ++k) {
    const da::PoseTask& t = p.tasks[k];
    const da::TranslationOutcome& o = r.out[k];
    csv.row({double(s), double(p.firstTask + k), t.start.x, t.start.y, t.start.yaw, t.goal.x,
             t.goal.y, t.goal.yaw, o.final.x(), o.final.y(), o.finalYaw,
             r.ev.perTaskPosition[k] / spacing, r.ev.perTaskHeading[k] * da::kDegPerRad,
             r.ev.perTaskLastCycleMaxPosition[k] / spacing, r.ev.perTaskTimeToGoal[k],
             double(o.status), o.ok() ? 1.0 : 0.0});
  }
  // The first tasks' paths.
  const std::size_t shown = std::min(kPathsShown, p.tasks.size());
  std::vector<Pose2> goals;
  for (std::size_t k = 0; k < shown; ++k)
    goals.push_back(p.tasks[k].goal);
  const std::vector<da::TranslationOutcome> first(r.out.begin(), r.out.begin() + long(shown));
  char caption[200];
  std::snprintf(caption, sizeof caption,
                "%s, %s: success %d/%d; start filled, outline every %.0f s, goal dashed",
                p.name.c_str(), kSceneNames[s], r.ev.succeeded, r.ev.tasks, kPathEvery);
  da::report::savePoseFigure(x.opt.out + "/paths_" + p.name + "_" + kSceneNames[s] + ".svg", x.grid,
                             p.object, goals, first, caption, kPathEvery);
  std::printf(
      "%-13s %-9s success %2d/%d, position %.4f ± %.4f spacings, heading %.3f ± %.3f "
      "deg, time to goal %.1f s (%d reached), failed %d\n",
      p.name.c_str(), kSceneNames[s], r.ev.succeeded, r.ev.tasks, r.ev.position.mean / spacing,
      r.ev.position.stddev / spacing, r.ev.heading.mean * da::kDegPerRad,
      r.ev.heading.stddev * da::kDegPerRad, r.ev.timeToGoal.mean, r.ev.timeToGoal.count,
      r.ev.position.failed);
  return r;
}

/// The error of the pose the law acts on through the camera loop for a part at rest: rms over
/// 60 s after 5 s of warm-up, position (m) and heading (rad), and the largest heading error.
struct RestEstimate {
  double position = 0.0, heading = 0.0, maxHeading = 0.0;
};
RestEstimate estimateAtRest(const Setup& x) {
  constexpr double kWarmUp = 5.0, kWindow = 60.0;  // s
  da::CameraLoop loop(x.cameraLoop, x.ideal.tickLength, da::Rng::derive(x.opt.seed, 7));
  const Pose2 truth(0.15, 0.13, 0.3);
  RestEstimate e;
  int n = 0;
  const auto ticks = static_cast<int>(std::lround((kWarmUp + kWindow) / x.ideal.tickLength));
  for (int i = 0; i <= ticks; ++i) {
    const double t = i * x.ideal.tickLength;
    const std::optional<Pose2> seen = loop.step(t, truth);
    if (t < kWarmUp || !seen) continue;
    const double heading = std::abs(da::wrapAngle(seen->yaw - truth.yaw));
    e.position += (seen->position() - truth.position()).squaredNorm();
    e.heading += heading * heading;
    e.maxHeading = std::max(e.maxHeading, heading);
    ++n;
  }
  DELTAARRAY_CHECK(n > 0, "shapes: expected camera frames of a part at rest after "
                              << kWarmUp << " s, got none in " << kWindow << " s");
  e.position = std::sqrt(e.position / n);
  e.heading = std::sqrt(e.heading / n);
  return e;
}

/// The overview: per shape, success and mean errors of the hardest closed-loop scene run
/// (z-defects, or ideal in --quick), and the attractor's mean stop error.
void saveOverview(const std::string& file, const std::vector<std::string>& names,
                  const std::vector<const da::PoseEvaluation*>& closed, const char* scene,
                  const std::vector<const da::PoseEvaluation*>& attractor, double spacing) {
  da::io::BarPlot success(std::string("closed loop, ") + scene + ": success rate", "success rate");
  da::io::BarPlot position(std::string("closed loop, ") + scene + ": mean final position error",
                           "spacings");
  da::io::BarPlot heading(
      std::string("closed loop, ") + scene + ": mean final heading error (up to symmetry)", "deg");
  da::io::BarPlot stop("open-loop attractor: mean stop error", "spacings");
  for (std::size_t k = 0; k < names.size(); ++k) {
    success.add(names[k], closed[k]->successRate());
    position.add(names[k], closed[k]->position.mean / spacing);
    heading.add(names[k], closed[k]->heading.mean * da::kDegPerRad);
    stop.add(names[k], attractor[k]->position.mean / spacing);
  }
  constexpr double kWidth = 1100.0, kPanel = 260.0;
  da::io::SvgWriter svg(kWidth, 4 * kPanel);
  success.draw(svg, {0, 0, kWidth, kPanel});
  position.draw(svg, {0, kPanel, kWidth, kPanel});
  heading.draw(svg, {0, 2 * kPanel, kWidth, kPanel});
  stop.draw(svg, {0, 3 * kPanel, kWidth, kPanel});
  svg.save(file);
}

template <typename Engine>
int exampleMain(Setup x) {
  const da::Stopwatch wallStart;
  if (x.opt.quick) {
    x.tasks = 1;
    x.ticks = 100u;
  }
  // Before any task is drawn (a bad number must not look like a shape that leaves no room).
  DELTAARRAY_CHECK(!x.task || *x.task < static_cast<unsigned>(x.tasks),
                   "shapes: --task expects a task number below " << x.tasks << ", got " << *x.task);
  x.defects.baseZOffsets =
      da::drawBaseZOffsets(Grid::kSize, kGait.lift(), da::Rng::derive(x.opt.seed, 1000)).col(2);
  // Every shape and its tasks first: a shape that does not fit, or a world the engine cannot
  // represent, is refused before anything runs.
  std::vector<Part> parts;
  for (const char* name : da::benchmarkShapeNames())
    if (x.only == "all" || x.only == name) parts.push_back(makePart(x, name));
  for (const Part& p : parts) {
    da::World world = x.defects;
    world.object = p.object;
    da::checkEngineAccepts<Engine>(world, Grid::kSize, Engine::Options::poseControl());
  }
  std::vector<Scene> scenes = {kIdeal, kDefect, kAttractor};
  if (x.opt.quick) scenes = {kIdeal, kAttractor};

  da::io::Json summary;
  summary["engine"] = Engine::kName;
  summary["seed"] = x.opt.seed;
  summary["quick"] = x.opt.quick;
  // The tasks each shape and scene runs: --task N runs task N alone (its number: "task").
  const int tasksRun = x.task ? 1 : x.tasks;
  summary["tasks"] = tasksRun;
  if (x.task) summary["task"] = static_cast<int>(*x.task);
  summary["ticks"] = static_cast<int>(x.ticks);
  summary["tick_length_s"] = x.ideal.tickLength;
  summary["min_start_goal_distance_spacings"] = 2.0;
  summary["clearance_m"] = x.clearance;
  summary["closed_loop_gait_lift_m"] = x.closedGait.lift();
  summary["closed_loop_gait_phases"] = static_cast<int>(x.phases);
  summary["attractor_gait_lift_m"] = kGait.lift();
  summary["attractor_gain_per_s"] = kAttractorGain;
  summary["attractor_footprint_activation"] = false;
  summary["z_defect_d2_m"] = kGait.lift();
  summary["camera_rate_hz"] = x.cameraLoop.camera.rate;
  summary["camera_latency_s"] = x.cameraLoop.camera.latency;
  summary["camera_position_noise_m"] = x.cameraLoop.camera.positionNoise;
  summary["camera_heading_noise_rad"] = x.cameraLoop.camera.headingNoise;
  summary["camera_dropout"] = x.cameraLoop.camera.dropoutProbability;
  summary["estimator_acceleration_density"] = x.cameraLoop.estimator.accelerationDensity;
  summary["estimator_angular_acceleration_density"] =
      x.cameraLoop.estimator.angularAccelerationDensity;
  summary["sensing"] = x.camera ? "camera" : "perfect";
  summary["law"] = x.noisyLaw() ? "cameraPoseControl" : "simulatedPoseControl";
  // What the law sees of a part at rest through this camera loop (the misses' diagnosis).
  const RestEstimate rest = estimateAtRest(x);
  summary["camera_estimate_at_rest_rms_position_m"] = rest.position;
  summary["camera_estimate_at_rest_rms_heading_deg"] = rest.heading * da::kDegPerRad;
  summary["camera_estimate_at_rest_max_heading_deg"] = rest.maxHeading * da::kDegPerRad;
  std::printf("camera loop, a part at rest: estimate rms error %.3f mm, %.3f deg (max %.3f deg)\n",
              rest.position * 1e3, rest.heading * da::kDegPerRad, rest.maxHeading * da::kDegPerRad);
  const da::PoseControlSettings settings = x.law(1);
  summary["max_speed_m_per_s"] = settings.maxSpeed;
  summary["position_gain_per_s"] = settings.law.positionGain;
  summary["heading_gain_per_s"] = settings.law.headingGain;
  const da::PoseHoldOptions& hold = settings.law.hold;
  summary["hold_position_m"] = hold.position;
  summary["hold_heading_deg"] = hold.heading * da::kDegPerRad;
  summary["hold_release_position_m"] = hold.releasePosition;
  summary["hold_release_heading_deg"] = hold.releaseHeading * da::kDegPerRad;
  summary["hold_settle_measurements"] = hold.settle;
  summary["hold_averaged_measurements"] = hold.average;
  summary["activation_margin_m"] = x.margin.value_or(settings.activation.margin);
  summary["success_position_spacings"] = 0.05;
  summary["success_heading_deg"] = 1.0;

  da::ProgressReporter progress("shapes",
                                static_cast<long>(parts.size() * scenes.size()) * tasksRun);
  da::io::CsvWriter missedTraces(
      {"shape", "scene", "task", "t", "position_error_spacings", "yaw_error_deg"});
  da::io::Json shapes;
  std::vector<SceneResult> closed, attractor;  // for the overview
  std::vector<std::string> names;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Part& p = parts[i];
    da::io::CsvWriter csv({"scene", "task", "start_x", "start_y", "start_yaw", "goal_x", "goal_y",
                           "goal_yaw", "final_x", "final_y", "final_yaw", "position_error_spacings",
                           "yaw_error_deg", "last_cycle_max_error_spacings", "time_to_goal_s",
                           "status", "ok"});
    da::io::Json j;
    j["shape_index"] = static_cast<int>(i);  // the `shape` column of traces_missed.csv
    j["symmetry_order"] = p.symmetry;
    j["bounding_radius_m"] = p.object.footprintCircumradius();
    j["task_region"] = p.poseByPose ? "pose_by_pose" : "disc";
    j["task_region_disc_m"] = p.margin;
    j["area_cells"] = p.object.footprintArea() / x.grid.cellArea();
    for (Scene s : scenes) {
      SceneResult r = runScene<Engine>(x, p, s, progress, csv, missedTraces, int(i));
      j[kSceneNames[s]] = r.json;
      (s == kAttractor ? attractor : closed).push_back(std::move(r));
    }
    csv.save(x.opt.out + "/tasks_" + p.name + ".csv");
    shapes[p.name] = j;
    names.push_back(p.name);
  }
  missedTraces.save(x.opt.out + "/traces_missed.csv");
  // The overview shows the last closed-loop scene of each shape: z-defects (ideal in --quick).
  const std::size_t perShape = scenes.size() - 1;
  std::vector<const da::PoseEvaluation*> hardest, stops;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    hardest.push_back(&closed[i * perShape + perShape - 1].ev);
    stops.push_back(&attractor[i].ev);
  }
  saveOverview(x.opt.out + "/overview.svg", names, hardest, kSceneNames[scenes[perShape - 1]],
               stops, x.grid.spacing());
  summary["shapes"] = shapes;
  const double seconds = wallStart.seconds();
  summary["wall_seconds"] = seconds;
  summary["threads"] = x.opt.threads;
  summary["interrupted"] = da::interruptRequested();  // Ctrl-C: a partial run
  summary.save(x.opt.out + "/summary.json");
  std::printf("wrote %s (%zu shapes x %zu scenes, %d tasks each) in %.0f s on %u threads\n",
              x.opt.out.c_str(), parts.size(), scenes.size(), tasksRun, seconds, x.opt.threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("shapes", [&] {
    Setup x;
    std::string engine = da::defaultEngine();
    std::string sensing = "camera";
    std::string gait = "low";
    std::string estimator = "robustness";
    std::string law = "camera";
    x.opt.out = "out/shapes";
    std::vector<std::string> shapes = {"all"};
    shapes.insert(shapes.end(), da::benchmarkShapeNames().begin(), da::benchmarkShapeNames().end());
    examples::Cli cli("shapes", "pose control of the ten benchmark shapes (issue 27)");
    cli.common(x.opt, examples::kAllCommon | examples::kReplay)
        .choice("--engine", engine, da::engineNames(), "the physics engine")
        .choice("--shape", x.only, shapes, "only this benchmark shape")
        .integer("--ticks", x.ticks, 1u, 100000u, "N", "controller ticks of every rollout")
        .choice("--sensing", sensing, {"camera", "perfect"},
                "the closed loop sees the part through the camera, or its true pose")
        .choice("--gait", gait, {"low", "paper"},
                "the closed loop's gait: the 1.5 mm lift, or the paper's 4 mm")
        .integer("--phases", x.phases, 2u, 3u, "N",
                 "the closed loop's gait phases: 3 (ThreePhase) or 2 (TwoPhase, rows)")
        .integer("--task", x.task, 0u, 1000000u, "N",
                 "run task N alone and write its per-tick traces (trace_*.csv, contacts_*.csv)")
        .real("--margin", x.margin, -0.05, 0.05, "m",
              "footprint activation margin (default the law's settings', -0.01)")
        .choice("--law", law, {"camera", "perfect"},
                "through the camera, the law's settings for a noisy camera (cameraPoseControl: "
                "lower gains, the hold judged on averaged estimates) or those for perfect sensing "
                "(simulatedPoseControl); with --sensing perfect always the latter")
        .choice("--estimator", estimator, {"robustness", "default"},
                "the camera loop's filter: robustnessCameraLoop's, or PoseEstimatorOptions' "
                "defaults (less process noise)")
        .real("--clearance", x.clearance, 0.0, 0.5, "m",
              "kept on the array beyond each shape's bounding radius");
    cli.parse(argc, argv);
    x.camera = sensing == "camera";
    x.cameraLaw = law == "camera";
    if (gait == "paper") x.closedGait = kGait;
    if (estimator == "default") {  // the library's smoother filter (bandwidth about 10 rad/s)
      x.cameraLoop.estimator.accelerationDensity = da::PoseEstimatorOptions{}.accelerationDensity;
      x.cameraLoop.estimator.angularAccelerationDensity =
          da::PoseEstimatorOptions{}.angularAccelerationDensity;
    }
    return da::withEngine(engine,
                          [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(x); });
  });
}
