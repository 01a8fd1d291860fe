// deltaarray: simbody
// deltaarray-ctest: --quick --replay 0
//
// Several parts at once (issue 28, item 5; beyond the paper): N parts of mixed benchmark
// shapes (geometry/benchmark_shapes.hpp, each the 9-cell plate's area, 10 mm, 0.1 kg) carried
// on one array, each to its own goal pose, through one camera:
//
// - scenarios `hex8_2parts`, `hex8_3parts` (the paper's 8x8 hex array) and `hex16_4parts`,
//   `hex16_8parts` (a 16x16 hex array of the same spacing), 20 tasks each (--tasks);
// - a task: a shape per part drawn uniformly from the ten, start and goal poses drawn part by
//   part, uniform over the points where the part overhangs the array by at most half its
//   bounding radius (the planner's region), headings uniform, each redrawn until it keeps one
//   spacing from the parts drawn before it (the layouts are feasible; the way between them
//   need not be);
// - the plan: prioritized planning over space-time reservations of every footprint plus one
//   spacing of clearance, with the step-aside repair (tasks/multi_part_plan.hpp; --parkings 0:
//   without it), at 60 % of each part's speed caps, so that the law can catch up with its
//   reference; a plan that fails is the task's status;
// - the control: one ArrayController on the ThreePhase gait with the low 1.5 mm lift
//   (shapes.cpp's closed loop), footprint activation of every part (each delta belongs to
//   the part over it, or parks), one PoseFeedback per part (cameraPoseControl(symmetry):
//   gains 5 / s, the averaged hold) following its planned path (the path's pose as the goal
//   and its twist as the feed-forward each tick, the final pose held once the path ends);
// - the camera: MultiPartCamera + PartTracker (robustnessCameraLoop's camera and filter: 30 Hz,
//   50 ms late, 0.5 mm and 0.5 deg noise, 10 % dropouts), associating detections by shape
//   class and predicted pose; identity swaps are counted;
// - a part more than one spacing behind its reference re-plans every part from the
//   estimates (at most three times a task).
//
// Success: every part within 0.05 spacings and 1 degree (up to its symmetry) of its goal at
// the end. Makespan: the first time every part is within that tolerance and stays there,
// over the longest time alone of the plan (the slowest part planned with no other on the
// array). Unplanned contacts: part-to-part contacts begun, after any engine step
// (RolloutResult::partContactEvents; the plan keeps one spacing between footprints, so every
// contact is unplanned); unplanned_contact_ticks: ticks that ended in one.
//
// Writes tasks_<scenario>.csv (a row per task and part), paths_<scenario>.svg (the first
// planned task's parts: start and goal outlines, the planned paths dashed, the travelled ones
// solid) and summary.json (an object per scenario: success_rate, position_error_spacings_mean,
// yaw_error_deg_mean, makespan_ratio, unplanned_contacts, failed by status, identity_swaps,
// replans). --quick: 1 task per scenario, at most 10 s each. --replay N: replay_<scenario>.html,
// the replay page of task N of each scenario run (io/replay.hpp's page of several parts: every
// part's outline and label, its goal faint and its last plan dashed, the fingertips of all;
// only that task records its fingertips). --plan-only: the plans alone, no simulation:
// plans_<scenario>.csv (per task: status, plan time, makespan ratio, step-asides, layout,
// message) and summary.json (plans_solved, plan_seconds_median / _max,
// plan_makespan_ratio_mean / _max, failed by status; the table in docs/design.md, "Planning").
// Not yet built: item (c), the sorting scenario (docs/design.md, "Several parts").
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/multi_part_plan.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Pose2;

namespace {

const da::Ellipse kLowGait({0.008, 0.0015, 0.5});  // shapes.cpp's closed loop
constexpr double kPlanSpeedShare = 0.6;            // of the law's caps, for the plan
constexpr int kMaxReplans = 3;
constexpr double kReplanCooldown = 1.0;    // s between two re-plans
constexpr double kSuccessPosition = 0.05;  // spacings
constexpr double kSuccessHeading = 1.0;    // deg
constexpr double kStopAfterHeld = 2.0;     // s every part held before the rollout stops

struct Setup {
  examples::Options opt;
  unsigned tasks = 20;
  double maxSeconds = 60.0;  // a rollout's length at most, s
  std::string only = "all";  // --scenario
  bool planOnly = false;     // --plan-only: plan the tasks, simulate nothing
  unsigned parkings = unsigned(da::MultiPartPlanOptions().maxParkings);
};

struct Scenario {
  const char* name;
  int gridSide;  // 8 or 16
  int parts;
};
const Scenario kScenarios[] = {
    {"hex8_2parts", 8, 2}, {"hex8_3parts", 8, 3}, {"hex16_4parts", 16, 4}, {"hex16_8parts", 16, 8}};

/// One task: a shape per part, their starts and goals.
struct Task {
  std::vector<int> shapes;  // benchmarkShapeNames() indices: the camera's shape classes
  std::vector<Pose2> starts, goals;
  std::uint64_t seed = 0;
};

/// @p v, or null (a missing result) when it is not finite.
da::io::Json numberOrNull(double v) {
  return std::isfinite(v) ? da::io::Json(v) : da::io::Json();
}

da::ObjectSpec specOf(int shape) {
  return da::ObjectSpec::shaped(da::benchmarkShape(da::benchmarkShapeNames()[std::size_t(shape)]));
}

/// Where part @p spec's centre may go on @p grid: it overhangs by at most half its radius.
template <typename Grid>
da::TaskRegion regionOf(const Grid& grid, const da::ObjectSpec& spec) {
  return da::TaskRegion(grid, 0.5 * spec.footprintCircumradius(), da::TaskRegion::Shape::kDisc);
}

/// A pose of part @p k in its region, one spacing clear of the parts before it in @p poses.
template <typename Grid>
std::optional<Pose2> drawClear(const Grid& grid, const std::vector<da::PlanarShape>& shapes,
                               const std::vector<Pose2>& poses, std::size_t k, da::Rng& rng) {
  const da::TaskRegion region(grid, 0.5 * shapes[k].boundingRadius(), da::TaskRegion::Shape::kDisc);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Pose2 p(region.sample(rng), da::wrapAngle(rng.uniform(-da::kPi, da::kPi)));
    bool clear = true;
    for (std::size_t j = 0; j < k && clear; ++j) {
      const da::ShapeGap g = da::shapeGap(shapes[k], p, shapes[j], poses[j]);
      clear = !g.overlap && g.distance >= grid.spacing();
    }
    if (clear) return p;
  }
  return std::nullopt;
}

/// @p n tasks of @p parts parts each on @p grid, from @p seed.
template <typename Grid>
std::vector<Task> sampleTasks(const Grid& grid, int parts, int n, std::uint64_t seed) {
  std::vector<Task> out;
  for (int i = 0; out.size() < std::size_t(n); ++i) {
    DELTAARRAY_CHECK(i < 100 * n, "many_parts: no feasible layout of "
                                      << parts << " parts found in " << 100 * n << " draws");
    Task t;
    t.seed = da::Rng::derive(seed, std::uint64_t(i));
    da::Rng rng(t.seed);
    std::vector<da::PlanarShape> shapes;
    for (int k = 0; k < parts; ++k) {
      t.shapes.push_back(int(rng.below(da::benchmarkShapeNames().size())));
      shapes.push_back(specOf(t.shapes.back()).footprintShape());
    }
    bool ok = true;
    for (auto* layout : {&t.starts, &t.goals})
      for (int k = 0; k < parts && ok; ++k) {
        const std::optional<Pose2> p = drawClear(grid, shapes, *layout, std::size_t(k), rng);
        ok = p.has_value();
        if (ok) layout->push_back(*p);
      }
    if (ok) out.push_back(std::move(t));
  }
  return out;
}

/// What one task gave.
struct Outcome {
  std::string status = "ok";              // ok, plan_<status>, lost, or the rollout's status
  std::vector<double> position, heading;  // per part: final errors, spacings and deg
  bool success = false;
  double makespan = std::numeric_limits<double>::quiet_NaN();  // s (NaN: never all within)
  double alone = std::numeric_limits<double>::quiet_NaN();     // the plan's longest alone, s
  int contactEvents = 0;  // part-to-part contacts begun (after any engine step)
  int contactTicks = 0, conflicts = 0, replans = 0, replanFailures = 0;
  std::int64_t swaps = 0;
  std::vector<da::ObjectTrajectory> trajectories;  // per part (figures)
  std::vector<da::PosePath> paths;                 // the last plan's
};

template <typename Grid>
da::MultiPartPlan plan(const Setup& x, const Grid& grid, const std::vector<da::ObjectSpec>& specs,
                       const std::vector<Pose2>& from, const std::vector<Pose2>& goals, double t,
                       const da::PoseFeedback& slowest) {
  std::vector<da::PlanPart> parts;
  for (std::size_t k = 0; k < specs.size(); ++k)
    parts.push_back({specs[k].footprintShape(), from[k], goals[k], regionOf(grid, specs[k])});
  da::MultiPartPlanOptions o;
  o.clearance = grid.spacing();
  o.maxLinearSpeed = kPlanSpeedShare * slowest.maxLinearSpeed();
  o.maxAngularSpeed = kPlanSpeedShare * slowest.maxAngularSpeed();
  o.startTime = t;
  o.maxParkings = int(x.parkings);
  return da::planMultiPart(parts, o);
}

/// Labels of @p task's parts for the replay: "k shape".
std::vector<std::string> partLabels(const Task& task) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < task.shapes.size(); ++k)
    out.push_back(std::to_string(k) + " " + da::benchmarkShapeNames()[std::size_t(task.shapes[k])]);
  return out;
}

/// Part @p spec's pose law at @p start (cameraPoseControl of its symmetry).
da::PoseFeedback lawOf(const da::ObjectSpec& spec, const Pose2& start) {
  const da::PoseControlSettings s = da::cameraPoseControl(spec.symmetryOrder());
  return da::PoseFeedback(start, s.maxSpeed, spec.footprintCircumradius(), s.law);
}

/// The plan's caps: the slowest part's law (the largest footprint turns slowest).
std::vector<da::PoseFeedback>::const_iterator slowestOf(const std::vector<da::PoseFeedback>& laws) {
  return std::min_element(laws.begin(), laws.end(), [](const auto& a, const auto& b) {
    return a.maxAngularSpeed() < b.maxAngularSpeed();
  });
}

/// What planning one task gave (--plan-only).
struct PlanOutcome {
  std::string status;
  std::string message;   // the plan's, naming the part that failed
  double seconds = 0.0;  // wall time of the plan
  double ratio = std::numeric_limits<double>::quiet_NaN();  // makespan over longest alone
  long expansions = 0;
  int stepAsides = 0;
};

template <typename Grid>
PlanOutcome planTask(const Setup& x, const Grid& grid, const Task& task) {
  std::vector<da::ObjectSpec> specs;
  std::vector<da::PoseFeedback> laws;
  for (std::size_t k = 0; k < task.shapes.size(); ++k) {
    specs.push_back(specOf(task.shapes[k]));
    laws.push_back(lawOf(specs[k], task.starts[k]));
  }
  const da::Stopwatch clock;
  const da::MultiPartPlan p = plan(x, grid, specs, task.starts, task.goals, 0.0, *slowestOf(laws));
  PlanOutcome out;
  out.seconds = clock.seconds();
  out.status = da::toString(p.status);
  out.message = p.message;
  out.ratio = p.makespanRatio();
  out.expansions = p.expansions;
  out.stepAsides = p.stepAsides;
  return out;
}

/// The median of @p v (NaN when empty).
double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// --plan-only: the plans of scenario @p sc's tasks, without simulating them;
/// plans_<scenario>.csv and the scenario's summary object.
template <typename Grid>
da::io::Json planScenario(const Setup& x, const Scenario& sc, da::ProgressReporter& progress) {
  const Grid grid;
  const std::vector<Task> tasks = sampleTasks(grid, sc.parts, int(x.tasks),
                                              da::Rng::derive(x.opt.seed, std::uint64_t(sc.parts)));
  std::vector<PlanOutcome> outcomes(tasks.size());
  da::parallelFor(long(tasks.size()), {x.opt.threads, &progress}, [&](long i, unsigned) {
    outcomes[std::size_t(i)] = planTask(x, grid, tasks[std::size_t(i)]);
  });
  da::io::Json rows = da::io::Json::array();
  std::map<std::string, int> failed;
  std::vector<double> seconds;
  std::vector<double> ratios;
  int solved = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const PlanOutcome& o = outcomes[i];
    seconds.push_back(o.seconds);
    if (o.status == "solved") {
      ++solved;
      ratios.push_back(o.ratio);
    } else {
      ++failed[o.status];
    }
    da::io::Json row;
    row["task"] = int(i);
    row["status"] = o.status;
    row["plan_s"] = o.seconds;
    row["makespan_ratio"] = numberOrNull(o.ratio);
    row["expansions"] = double(o.expansions);
    row["step_asides"] = o.stepAsides;
    // The layout, to reproduce a task: "shape x y yaw > x y yaw" per part, m and rad.
    std::string layout;
    const Task& t = tasks[i];
    for (std::size_t k = 0; k < t.shapes.size(); ++k) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "%s%s %.17g %.17g %.17g > %.17g %.17g %.17g",
                    k > 0 ? "; " : "", da::benchmarkShapeNames()[std::size_t(t.shapes[k])],
                    t.starts[k].x, t.starts[k].y, t.starts[k].yaw, t.goals[k].x, t.goals[k].y,
                    t.goals[k].yaw);
      layout += buf;
    }
    row["layout"] = layout;
    std::string message = o.message;  // a CSV field: no commas
    std::replace(message.begin(), message.end(), ',', ';');
    row["message"] = message;
    rows.push(row);
  }
  da::io::writeText(x.opt.out + "/plans_" + sc.name + ".csv", da::io::recordsCsv(rows));
  double ratioMean = 0.0;
  for (double r : ratios)
    ratioMean += r / double(ratios.size());
  const double ratioMax = ratios.empty() ? NAN : *std::max_element(ratios.begin(), ratios.end());
  const double secondsMax =
      seconds.empty() ? NAN : *std::max_element(seconds.begin(), seconds.end());
  da::io::Json j;
  j["tasks"] = int(tasks.size());
  j["parts"] = sc.parts;
  j["grid"] = std::to_string(sc.gridSide) + "x" + std::to_string(sc.gridSide);
  j["plans_solved"] = solved;
  j["plan_seconds_median"] = numberOrNull(median(seconds));
  j["plan_seconds_max"] = numberOrNull(secondsMax);
  j["plan_makespan_ratio_mean"] = numberOrNull(ratios.empty() ? NAN : ratioMean);
  j["plan_makespan_ratio_max"] = numberOrNull(ratioMax);
  j["failed"] = failed;
  std::printf(
      "%-13s solved %2d/%zu, plan time median %.3f s max %.3f s, makespan ratio mean "
      "%.2f max %.2f\n",
      sc.name, solved, tasks.size(), median(seconds), secondsMax, ratios.empty() ? NAN : ratioMean,
      ratioMax);
  return j;
}

/// Runs @p task; with @p replayPath, records its fingertips and field every tick and writes its
/// replay page there, titled @p title (every part, its label, goal and last plan).
template <typename Engine, typename Grid>
Outcome runTask(const Setup& x, const Grid& grid, const Task& task,
                const std::string* replayPath = nullptr, const std::string& title = "") {
  using Controller =
      da::ArrayController<Grid, da::ThreePhase, da::Ellipse, da::PartFields<da::PoseFeedback>>;
  const std::size_t n = task.shapes.size();
  Outcome out;
  std::vector<da::ObjectSpec> specs;
  std::vector<da::PoseFeedback> laws;
  std::vector<da::TrackedPart> tracked;
  for (std::size_t k = 0; k < n; ++k) {
    specs.push_back(specOf(task.shapes[k]));
    laws.push_back(lawOf(specs[k], task.starts[k]));
    tracked.push_back({task.shapes[k], specs[k].symmetryOrder(), task.starts[k]});
  }
  const auto slowest = slowestOf(laws);
  da::MultiPartPlan p = plan(x, grid, specs, task.starts, task.goals, 0.0, *slowest);
  if (!p.solved()) {
    out.status = std::string("plan_") + da::toString(p.status);
    if (replayPath)  // nothing ran: no record to replay
      std::printf("no %s: %s has no rollout (%s)\n", replayPath->c_str(), title.c_str(),
                  out.status.c_str());
    return out;
  }
  out.alone = p.longestAloneTime();
  std::vector<da::PosePath> paths = p.paths;

  da::World world;
  world.object = specs[0];
  world.otherParts.assign(specs.begin() + 1, specs.end());
  Controller ctrl(grid, da::ThreePhase{}, kLowGait,
                  da::PartFields<da::PoseFeedback>(laws, Grid::kSize));
  ctrl.setActivation(da::FootprintActivation(specs, da::cameraPoseControl().activation));
  ctrl.observeParts(0.0, task.starts, true);
  da::MultiPartCameraLoopOptions cam;
  cam.camera = da::robustnessCameraLoop().camera;
  cam.tracker.estimator = da::robustnessCameraLoop().estimator;
  cam.hold = da::HoldPolicy::kPredict;
  da::MultiPartCameraLoop loop(cam, tracked, world.tickLength, 0.0, da::Rng::derive(task.seed, 9));
  da::ArraySimulator<Controller, Engine> sim(ctrl, world, Engine::Options::poseControl());

  da::RolloutRequest rq;
  rq.start.position = task.starts[0].position();
  rq.start.yaw = task.starts[0].yaw;
  for (std::size_t k = 1; k < n; ++k) {
    da::ObjectStart s;
    s.position = task.starts[k].position();
    s.yaw = task.starts[k].yaw;
    rq.otherStarts.push_back(s);
  }
  rq.ticks = int(std::lround(x.maxSeconds / world.tickLength));
  rq.recordFingertips = replayPath != nullptr;     // the replayed task only: it costs memory
  std::vector<std::vector<da::Vec2>> fieldFrames;  // the field every tick, for the replay
  if (replayPath) fieldFrames.push_back(da::io::replayFieldArrows(ctrl));
  std::vector<Pose2> truths(n), seen(n);
  std::vector<bool> final(n, false);
  double allWithinSince = -1.0, heldSince = -1.0;
  double lastReplan = -kReplanCooldown;  // s
  std::optional<std::string> stop;
  rq.onPartsTick = [&](int, const std::vector<da::ObjectSample>& samples) {
    const double t = samples[0].t;
    bool within = true;
    for (std::size_t k = 0; k < n; ++k) {
      truths[k] = Pose2(samples[k].position.head<2>(), samples[k].heading());
      const da::PoseError e = da::poseError(truths[k], task.goals[k], specs[k].symmetryOrder());
      within = within && e.position <= kSuccessPosition * grid.spacing() &&
               e.heading <= kSuccessHeading / da::kDegPerRad;
    }
    allWithinSince = within ? (allWithinSince < 0.0 ? t : allWithinSince) : -1.0;
    if (sim.engine().partContacts().contacts > 0) ++out.contactTicks;
    const std::vector<std::optional<Pose2>>& est = loop.step(t, truths);
    for (std::size_t k = 0; k < n; ++k) {
      if (!est[k]) {
        stop = loop.lostReason(t).value_or("a track was lost");
        return;
      }
      seen[k] = *est[k];
    }
    // A part more than a spacing behind its reference re-plans every part from here.
    bool behind = false;
    for (std::size_t k = 0; k < n; ++k)
      behind =
          behind || (t < paths[k].endTime() &&
                     (paths[k].pose(t).position() - seen[k].position()).norm() > grid.spacing());
    // At most kMaxReplans attempts, kReplanCooldown apart (a failed one keeps the old paths,
    // and the part stays behind).
    if (behind && out.replans + out.replanFailures < kMaxReplans &&
        t >= lastReplan + kReplanCooldown) {
      lastReplan = t;
      const da::MultiPartPlan again = plan(x, grid, specs, seen, task.goals, t, *slowest);
      if (again.solved()) {
        ++out.replans;
        paths = again.paths;
        std::fill(final.begin(), final.end(), false);
      } else {
        ++out.replanFailures;
      }
    }
    bool held = true;
    for (std::size_t k = 0; k < n; ++k) {
      da::PoseFeedback& law = ctrl.field().part(int(k));
      if (t < paths[k].endTime()) {
        law.setGoal(paths[k].pose(t));
        law.measure(seen[k], paths[k].twist(t));
      } else {
        if (!final[k]) law.setGoal(task.goals[k]);
        final[k] = true;
        law.measure(seen[k]);
      }
      held = held && final[k] && law.holding();
    }
    out.conflicts += ctrl.observeParts(t, seen).conflicts;
    heldSince = held ? (heldSince < 0.0 ? t : heldSince) : -1.0;
    if (held && t - heldSince >= kStopAfterHeld) stop = "every part held";
    if (replayPath) fieldFrames.push_back(da::io::replayFieldArrows(ctrl));
  };
  rq.stopWhen = [&](int, const da::ObjectSample&) { return stop; };
  const da::RolloutResult r = sim.rollout(rq);
  out.contactEvents = r.partContactEvents;
  out.trajectories.push_back(r.trajectory);
  out.trajectories.insert(out.trajectories.end(), r.otherTrajectories.begin(),
                          r.otherTrajectories.end());
  out.paths = paths;
  out.swaps = loop.identitySwaps();
  const bool finished =
      r.ok() || (r.status == da::RolloutStatus::kStopped && stop && *stop == "every part held");
  if (!finished)
    out.status = r.status == da::RolloutStatus::kStopped ? "lost" : da::toString(r.status);
  out.success = finished;
  for (std::size_t k = 0; k < n; ++k) {
    const da::ObjectSample& s = out.trajectories[k].back();
    const da::PoseError e = da::poseError(Pose2(s.position.head<2>(), s.heading()), task.goals[k],
                                          specs[k].symmetryOrder());
    out.position.push_back(e.position / grid.spacing());
    out.heading.push_back(e.heading * da::kDegPerRad);
    out.success = out.success && out.position.back() <= kSuccessPosition &&
                  out.heading.back() <= kSuccessHeading;
  }
  if (allWithinSince >= 0.0) out.makespan = allWithinSince;
  if (replayPath && r.trajectory.size() >= 2) {  // a replay needs a tick
    da::io::ReplayScene scene = da::io::replayScene(ctrl, specs[0]);
    // The page marks any status but "ok" as bad: a rollout that ended well with a part
    // outside the success tolerance is not ok.
    scene.status = out.success ? "ok" : out.status == "ok" ? "outside_tolerance" : out.status;
    scene.title = title + " (" + scene.status + ")";
    // One frame per sample: none is taken after the last tick (nothing follows it), and a
    // stopped tick returns before it.
    const std::vector<da::Vec2> last = fieldFrames.back();
    fieldFrames.resize(r.trajectory.size(), last);
    scene.fieldFrames = std::move(fieldFrames);
    // The worst part's errors (up to its symmetry), m and rad.
    scene.finalError = *std::max_element(out.position.begin(), out.position.end()) * grid.spacing();
    scene.finalHeadingError =
        *std::max_element(out.heading.begin(), out.heading.end()) / da::kDegPerRad;
    da::io::writeReplay(*replayPath, scene,
                        da::io::replayParts(r, specs, partLabels(task), task.goals, paths),
                        r.fingertips);
    std::printf("wrote %s\n", replayPath->c_str());
  }
  return out;
}

/// paths_<scenario>.svg: @p task's parts.
template <typename Grid>
void savePaths(const std::string& path, const Grid& grid, const Task& task, const Outcome& o) {
  da::io::SvgCanvas canvas = da::io::arrayCanvas(grid);
  da::io::drawCells(canvas, grid, [](int) { return std::string("#f4f4f4"); });
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                           "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  for (std::size_t k = 0; k < task.shapes.size(); ++k) {
    const std::string c = colours[k % 8];
    const da::ObjectSpec spec = specOf(task.shapes[k]);
    da::io::drawPose(canvas, spec, task.starts[k], "none", c, 1.0, "4 3");
    da::io::drawPose(canvas, spec, task.goals[k], c, c, 0.25);
    if (k < o.paths.size()) {
      std::vector<da::Vec2> planned;
      const da::PosePath& p = o.paths[k];
      for (double t = p.startTime(); t <= p.endTime(); t += 0.1)
        planned.push_back(p.pose(t).position());
      canvas.polyline(planned, c, 1.0, 0.6);
    }
    if (k < o.trajectories.size()) da::io::drawPath(canvas, o.trajectories[k], c, 1.8);
    canvas.text(task.goals[k].position(), da::benchmarkShapeNames()[std::size_t(task.shapes[k])],
                11.0);
  }
  canvas.save(path);
}

template <typename Engine, typename Grid>
da::io::Json runScenario(const Setup& x, const Scenario& sc, da::ProgressReporter& progress) {
  const Grid grid;
  const std::vector<Task> tasks = sampleTasks(grid, sc.parts, int(x.tasks),
                                              da::Rng::derive(x.opt.seed, std::uint64_t(sc.parts)));
  std::vector<Outcome> outcomes(tasks.size());
  da::parallelFor(long(tasks.size()), {x.opt.threads, &progress}, [&](long i, unsigned) {
    const std::string replay = x.opt.out + "/replay_" + sc.name + ".html";
    const bool replayed = x.opt.replay && long(*x.opt.replay) == i;
    outcomes[std::size_t(i)] =
        runTask<Engine>(x, grid, tasks[std::size_t(i)], replayed ? &replay : nullptr,
                        std::string("many_parts, ") + sc.name + ": task " + std::to_string(i));
  });
  da::io::Json rows = da::io::Json::array();
  std::map<std::string, int> failed;
  int successes = 0, contacts = 0, contactTicks = 0, replans = 0, replanFailures = 0;
  std::int64_t swaps = 0;
  double position = 0.0, heading = 0.0, ratio = 0.0;
  int errors = 0, ratios = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const Task& t = tasks[i];
    const Outcome& o = outcomes[i];
    successes += o.success;
    if (o.status != "ok") ++failed[o.status];
    contacts += o.contactEvents;
    contactTicks += o.contactTicks;
    swaps += o.swaps;
    replans += o.replans;
    replanFailures += o.replanFailures;
    if (std::isfinite(o.makespan) && o.alone > 0.0) {
      ratio += o.makespan / o.alone;
      ++ratios;
    }
    for (std::size_t k = 0; k < t.shapes.size(); ++k) {
      const bool have = k < o.position.size();
      if (have) {
        position += o.position[k];
        heading += o.heading[k];
        ++errors;
      }
      da::io::Json row;
      row["task"] = int(i);
      row["part"] = int(k);
      row["shape"] = da::benchmarkShapeNames()[std::size_t(t.shapes[k])];
      row["start_x"] = t.starts[k].x;
      row["start_y"] = t.starts[k].y;
      row["start_yaw"] = t.starts[k].yaw;
      row["goal_x"] = t.goals[k].x;
      row["goal_y"] = t.goals[k].y;
      row["goal_yaw"] = t.goals[k].yaw;
      row["position_error_spacings"] = numberOrNull(have ? o.position[k] : NAN);
      row["yaw_error_deg"] = numberOrNull(have ? o.heading[k] : NAN);
      row["status"] = o.status;
      row["success"] = o.success;
      row["makespan_s"] = numberOrNull(o.makespan);
      row["longest_alone_s"] = numberOrNull(o.alone);
      row["contacts"] = o.contactEvents;
      row["contact_ticks"] = o.contactTicks;
      row["identity_swaps"] = double(o.swaps);
      row["replans"] = o.replans;
      row["replan_failures"] = o.replanFailures;
      rows.push(row);
    }
  }
  da::io::writeText(x.opt.out + "/tasks_" + sc.name + ".csv", da::io::recordsCsv(rows));
  // The figure: the first task that was planned (else the first: its starts and goals).
  std::size_t shown = 0;
  while (shown + 1 < tasks.size() && outcomes[shown].paths.empty())
    ++shown;
  if (!tasks.empty())
    savePaths(x.opt.out + "/paths_" + sc.name + ".svg", grid, tasks[shown], outcomes[shown]);
  da::io::Json j;
  j["tasks"] = int(tasks.size());
  j["parts"] = sc.parts;
  j["grid"] = std::to_string(sc.gridSide) + "x" + std::to_string(sc.gridSide);
  j["success_rate"] = tasks.empty() ? 0.0 : double(successes) / double(tasks.size());
  j["position_error_spacings_mean"] = numberOrNull(errors > 0 ? position / errors : NAN);
  j["yaw_error_deg_mean"] = numberOrNull(errors > 0 ? heading / errors : NAN);
  j["makespan_ratio"] = numberOrNull(ratios > 0 ? ratio / ratios : NAN);
  j["makespan_ratio_tasks"] = ratios;
  j["unplanned_contacts"] = contacts;
  j["unplanned_contact_ticks"] = contactTicks;
  j["identity_swaps"] = double(swaps);
  j["replans"] = replans;
  j["replan_failures"] = replanFailures;
  j["failed"] = failed;
  std::printf(
      "%-13s success %2d/%zu, position %.4f spacings, heading %.3f deg, makespan ratio "
      "%.2f (%d tasks), contacts %d, swaps %lld, replans %d\n",
      sc.name, successes, tasks.size(), errors > 0 ? position / errors : NAN,
      errors > 0 ? heading / errors : NAN, ratios > 0 ? ratio / ratios : NAN, ratios, contacts,
      static_cast<long long>(swaps), replans);
  return j;
}

template <typename Engine>
int exampleMain(Setup x) {
  const da::Stopwatch wall;
  if (x.opt.quick) {
    x.tasks = 1;
    x.maxSeconds = 10.0;
  }
  long total = 0;
  for (const Scenario& sc : kScenarios)
    if (x.only == "all" || x.only == sc.name) total += x.tasks;
  da::ProgressReporter progress("many_parts", total);
  da::io::Json summary;
  summary["engine"] = Engine::kName;
  summary["seed"] = double(x.opt.seed);
  summary["quick"] = x.opt.quick;
  summary["success_position_spacings"] = kSuccessPosition;
  summary["success_heading_deg"] = kSuccessHeading;
  summary["plan_speed_share"] = kPlanSpeedShare;
  summary["max_seconds"] = x.maxSeconds;
  summary["plan_only"] = x.planOnly;
  summary["max_parkings"] = int(x.parkings);
  for (const Scenario& sc : kScenarios) {
    if (x.only != "all" && x.only != sc.name) continue;
    if (x.planOnly) {
      summary[sc.name] = sc.gridSide == 8 ? planScenario<da::HexGrid<8, 8>>(x, sc, progress)
                                          : planScenario<da::HexGrid<16, 16>>(x, sc, progress);
      continue;
    }
    summary[sc.name] = sc.gridSide == 8 ? runScenario<Engine, da::HexGrid<8, 8>>(x, sc, progress)
                                        : runScenario<Engine, da::HexGrid<16, 16>>(x, sc, progress);
  }
  summary["wall_seconds"] = wall.seconds();
  summary["threads"] = x.opt.threads;
  summary.save(x.opt.out + "/summary.json");
  std::printf("wrote %s in %.0f s on %u threads\n", x.opt.out.c_str(), wall.seconds(),
              x.opt.threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("many_parts", [&] {
    Setup x;
    std::string engine = da::defaultEngine();
    x.opt.out = "out/many_parts";
    std::vector<std::string> scenarios = {"all"};
    for (const Scenario& sc : kScenarios)
      scenarios.push_back(sc.name);
    examples::Cli cli("many_parts", "several parts at once, each to its own pose (issue 28)");
    cli.common(x.opt, examples::kOut | examples::kSeed | examples::kThreads | examples::kQuick |
                          examples::kReplay)
        .choice("--engine", engine, da::engineNames(), "the physics engine")
        .choice("--scenario", x.only, scenarios, "only this scenario")
        .integer("--tasks", x.tasks, 1u, 1000u, "N", "tasks per scenario")
        .flag("--plan-only", x.planOnly,
              "plan every task and write the plans' statuses, times and makespan ratios "
              "(plans_<scenario>.csv, summary.json); simulate nothing")
        .integer("--parkings", x.parkings, 0u, 1000u, "N",
                 "parking poses a blocked part tries per part in its way (0: no step-aside)");
    cli.parse(argc, argv);
    const unsigned tasks = x.opt.quick ? 1u : x.tasks;  // --quick runs one task a scenario
    if (x.opt.replay && *x.opt.replay >= tasks)
      cli.fail("--replay expects a task number below " + std::to_string(tasks) + " (--tasks" +
               (x.opt.quick ? ", 1 with --quick" : "") + "), got " + std::to_string(*x.opt.replay));
    return da::withEngine(engine,
                          [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(x); });
  });
}
