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
// plans_<scenario>.csv (per task: status, plan time, makespan ratio, expansions, step-asides,
// joint repairs, group repairs, order samples tried and the one kept, layout, message) and
// summary.json (plans_solved, plan_seconds_median / _max, plan_makespan_ratio_mean / _max, failed
// by status; the table in docs/design.md, "Planning"). --order-samples N and --plan-heuristic set
// the planner's MultiPartPlanOptions::orderSamples and heuristic (the defaults: 8, lattice).
//
// Scenario `sorting` (item (c)): a stream of --sort-parts parts (100) of three shapes
// (--sort-shapes, block, hexagon and disc by default; drawn uniformly, each at a uniform
// heading it keeps), one fed every T s (--sort-interval, 3 s), on the 16x16 array:
// - the feeder zone: three entry slots along the left edge (a slot's centre where the part
//   overhangs by at most half its radius, the slots two bounding radii, a spacing and a
//   quarter apart); a fed part joins the queue; the head enters at the free slot nearest its
//   exit (clear by one spacing of every part on the array, and a plan found from it), else
//   it waits; several may enter at one instant;
// - the exits: the top edge (first shape), the right edge (second) and the bottom edge
//   (third), each the point of its shape's region furthest out from the array's middle (the
//   top and bottom ones a fifth of the width right of it); the exit zone is the disc of one
//   spacing around it: a part whose true centre enters an exit zone is taken off there,
//   delivered if it is its shape's, a misroute if not;
// - routing, at 60 % of the slowest law's caps as the task scenarios (--sort-speed-share):
//   prioritized planning in a stream (planPartAround, tasks/multi_part_plan.hpp): a
//   part entering is planned once around the paths of the parts already on the array, which
//   keep theirs; a part's reservation is its path, held 1 s at the exit (the lag of a part
//   behind its plan) and then leaving the array outwards (its diameter and the clearance, at
//   twice the plan's speed), so that a part taken off frees its exit for the next one; a part
//   a spacing behind its plan is re-planned around all the others (at most 3 times, 1 s
//   apart), which keeps the set conflict-free;
// - the simulated world has a fixed set of bodies, so the stream runs in windows: one rollout
//   per window with the parts on the array then, from the last window's true poses placed at
//   rest, with new laws and a new camera loop whose tracks start at the last estimates; a
//   window ends at the next feed (T) or a tick after a part left. The cost of the reset is
//   measured: three parts fed at once run 12 s in one rollout and in windows of min(T, 6 s),
//   the largest difference of their final poses (window_reset_*; the camera's draws differ
//   after the first window, so this is an upper bound of the reset's own cost);
// - a jam: a part not delivered 20 s after its planned arrival (taken off), a part whose
//   track is lost (taken off), or a part at the head of the queue for more than 30 s (the
//   feeder blocked); jams counts all three (jams_feeder, jams_progress, jams_lost_track);
// - throughput: parts_per_min, deliveries per minute from the first delivery to the last
//   (the stream's steady rate; parts_per_min_overall: over the whole run); a run stops when
//   every part is through, or at twice the feeding time and a minute (unfinished: the parts
//   left on the array or queued then);
// - keeping up with T: at most 2 parts waiting at any feed (the one fed then included), no
//   jam and none unfinished (a queue that grows is not kept up with). The sweep
//   (--sort-sweep, 4,5,6,7,8 s; --sort-sweep-parts streams, 30) runs each T and reports
//   under largest_interval_kept_s the boundary found: the shortest T from which every longer
//   T swept was kept up with (the "largest T the array keeps up with" read as the
//   boundary: any T longer than one kept up with is kept up with too), null if none.
// Writes summary.json's `sorting` (parts, parts_per_min, misroutes, jams,
// largest_interval_kept_s and the rest), parts_sorting.csv (per part: shape, fed, entered,
// planned arrival, left, fate), sweep_sorting.csv, throughput_sorting.svg (parts fed, entered
// and delivered over time; the deliveries of the last minute) and paths_sorting.svg (every
// part's travelled track, coloured by shape, the slots and the exit zones). --quick: 2 parts,
// T = 1 s, 2 s simulated, no sweep, no reset measurement. --replay and --plan-only do not
// apply to it (--plan-only skips it).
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
#include <cstdlib>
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
  unsigned orderSamples = unsigned(da::MultiPartPlanOptions().orderSamples);
  std::string heuristic = da::toString(da::MultiPartPlanOptions().heuristic);
  // (c) sorting
  std::vector<std::string> sortShapes = {"block", "hexagon", "disc"};  // --sort-shapes
  unsigned sortParts = 100;                                            // --sort-parts
  double sortInterval = 3.0;  // --sort-interval: T, s between two feeds
  std::vector<double> sortSweep = {4.0, 5.0, 6.0, 7.0, 8.0};  // --sort-sweep: T swept, s
  unsigned sortSweepParts = 30;                               // --sort-sweep-parts
  double sortSpeedShare = kPlanSpeedShare;                    // --sort-speed-share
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

/// A pose of part @p k in @p region (its regionOf()), one spacing clear of the parts before it
/// in @p poses.
template <typename Grid>
std::optional<Pose2> drawClear(const Grid& grid, const da::TaskRegion& region,
                               const std::vector<da::PlanarShape>& shapes,
                               const std::vector<Pose2>& poses, std::size_t k, da::Rng& rng) {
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
    std::vector<da::TaskRegion> regions;
    for (int k = 0; k < parts; ++k) {
      t.shapes.push_back(int(rng.below(da::benchmarkShapeNames().size())));
      const da::ObjectSpec spec = specOf(t.shapes.back());
      shapes.push_back(spec.footprintShape());
      regions.push_back(regionOf(grid, spec));
    }
    bool ok = true;
    for (auto* layout : {&t.starts, &t.goals})
      for (int k = 0; k < parts && ok; ++k) {
        const std::optional<Pose2> p =
            drawClear(grid, regions[std::size_t(k)], shapes, *layout, std::size_t(k), rng);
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
  o.orderSamples = int(x.orderSamples);
  o.heuristic = x.heuristic == "straight_line" ? da::PlanHeuristic::kStraightLine
                                               : da::PlanHeuristic::kLattice;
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
  int jointRepairs = 0;
  int groupRepairs = 0;  // three parts searched jointly
  int orderSamples = 0;  // random first orders tried after the first
  int bestSample = -1;   // the one whose plan was kept (-1: the first order's)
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
  out.jointRepairs = p.jointRepairs;
  out.groupRepairs = p.groupRepairs;
  out.orderSamples = p.orderSamples;
  out.bestSample = p.bestSample;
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
    row["joint_repairs"] = o.jointRepairs;
    row["group_repairs"] = o.groupRepairs;
    row["order_samples"] = o.orderSamples;
    row["best_sample"] = o.bestSample;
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

// ---- (c) Sorting: a stream of parts from a feeder to the exit of each one's shape ----

using SortGrid = da::HexGrid<16, 16>;
constexpr int kSortClasses = 3;             // shapes in the stream
constexpr double kTakeOffHold = 1.0;        // s a reservation stays at its exit after arrival
constexpr double kTakeOffSpeedShare = 2.0;  // its way off the array, of the plan's speed
constexpr double kJamAfter = 20.0;          // s past the planned arrival: not delivered, jammed
constexpr double kFeederJam = 30.0;         // s at the head of the queue: the feeder is jammed
constexpr std::size_t kQueueKept = 2;       // at most this many waiting at any feed: kept up
constexpr long kAdmitBudget = 30000;        // A* expansions of one admission or re-plan
constexpr int kSortReplans = 3;             // re-plans of one part at most
constexpr double kTrackEvery = 0.25;        // s between two points of a part's drawn track

/// Where the stream enters and leaves the 16 x 16 array.
struct SortLayout {
  std::vector<int> shapes;            // per class: benchmarkShapeNames() index
  std::vector<da::ObjectSpec> specs;  // per class
  std::vector<da::TaskRegion> regions;
  std::vector<da::Vec2> slots;          // the feeder's entry points (left edge), any class
  std::vector<da::Vec2> exits;          // per class: the exit point (top, right, bottom edge)
  std::vector<da::Vec2> outward;        // per class: the exit edge's outward direction
  double exitRadius = 0.0;              // m: the exit zone is the disc around the exit point
  double speedShare = kPlanSpeedShare;  // of the slowest law's caps, for the plans
};

/// The last point of @p region from @p from along unit @p dir, in 1 mm steps.
da::Vec2 edgePoint(const da::TaskRegion& region, const da::Vec2& from, const da::Vec2& dir) {
  DELTAARRAY_CHECK(region.contains(from),
                   "many_parts sorting: expected the edge search to start in "
                   "the region, got "
                       << from.transpose());
  da::Vec2 p = from;
  while (region.contains(p + 1e-3 * dir))
    p += 1e-3 * dir;
  return p;
}

/// The layout for @p names (three distinct benchmark shape names): named errors before anything
/// runs for an unknown name, a repeated one, or a feeder whose slots cannot keep the clearance.
SortLayout sortLayout(const SortGrid& grid, const std::vector<std::string>& names) {
  DELTAARRAY_CHECK(int(names.size()) == kSortClasses, "many_parts sorting: expected "
                                                          << kSortClasses << " shape names, got "
                                                          << names.size());
  SortLayout l;
  for (std::size_t c = 0; c < names.size(); ++c) {
    (void)da::benchmarkShape(names[c]);  // names the known shapes for an unknown one
    for (std::size_t d = 0; d < c; ++d)
      DELTAARRAY_CHECK(names[d] != names[c], "many_parts sorting: expected "
                                                 << kSortClasses << " different shapes, got "
                                                 << names[c] << " twice");
    const auto& all = da::benchmarkShapeNames();
    l.shapes.push_back(int(std::find(all.begin(), all.end(), names[c]) - all.begin()));
    l.specs.push_back(specOf(l.shapes.back()));
    l.regions.push_back(regionOf(grid, l.specs.back()));
  }
  // The slots lie in every class's region: in the one of the largest margin.
  std::size_t widest = 0;
  double rmax = 0.0;
  for (std::size_t c = 0; c < l.specs.size(); ++c)
    if (l.specs[c].footprintCircumradius() > rmax) {
      rmax = l.specs[c].footprintCircumradius();
      widest = c;
    }
  const da::Box2 b = grid.bounds();
  const da::Vec2 centre = b.center();
  const double step = 2.0 * rmax + grid.spacing() + 0.25 * grid.spacing();  // bounding discs apart
  for (int s = -1; s <= 1; ++s) {
    const da::Vec2 from(centre.x(), centre.y() + s * step);
    DELTAARRAY_CHECK(l.regions[widest].contains(from),
                     "many_parts sorting: the feeder's slots, "
                         << step << " m apart, do not fit on the array for " << names[widest]
                         << " (radius " << rmax << " m)");
    l.slots.push_back(edgePoint(l.regions[widest], from, da::Vec2(-1.0, 0.0)));
  }
  // Class 0 leaves at the top edge, 1 at the right, 2 at the bottom (the far edges).
  const double w = b.sizes().x();
  const da::Vec2 starts[] = {
      {centre.x() + 0.2 * w, centre.y()}, centre, {centre.x() + 0.2 * w, centre.y()}};
  const da::Vec2 dirs[] = {{0.0, 1.0}, {1.0, 0.0}, {0.0, -1.0}};
  for (int c = 0; c < kSortClasses; ++c) {
    l.exits.push_back(edgePoint(l.regions[std::size_t(c)], starts[c], dirs[c]));
    l.outward.push_back(dirs[c]);
  }
  l.exitRadius = grid.spacing();
  return l;
}

/// One law per class of @p layout (their caps set the plan's, as in the task scenarios).
std::vector<da::PoseFeedback> classLawsOf(const SortLayout& layout) {
  std::vector<da::PoseFeedback> laws;
  for (const da::ObjectSpec& s : layout.specs)
    laws.push_back(lawOf(s, Pose2(0.0, 0.0, 0.0)));
  return laws;
}

/// One part of the stream.
struct FedPart {
  int cls = 0;        // 0 .. kSortClasses - 1
  double yaw = 0.0;   // rad: as fed, and kept to its exit
  double feed = 0.0;  // s: when it comes to the feeder
};

/// @p n parts, one every @p interval s (all at t = 0 when @p interval is 0), classes and headings
/// drawn from @p seed.
std::vector<FedPart> sortStream(int n, double interval, std::uint64_t seed) {
  da::Rng rng(seed);
  std::vector<FedPart> out;
  for (int i = 0; i < n; ++i) {
    FedPart p;
    p.cls = int(rng.below(std::uint64_t(kSortClasses)));
    p.yaw = da::wrapAngle(rng.uniform(-da::kPi, da::kPi));
    p.feed = i * interval;
    out.push_back(p);
  }
  return out;
}

/// What a sorting run gave.
struct SortOutcome {
  int parts = 0, delivered = 0, misroutes = 0, feederJams = 0, progressJams = 0, lostJams = 0;
  int unfinished = 0;  // on the array or queued when the run's time was up
  int contacts = 0, contactTicks = 0, replans = 0, replanFailures = 0, admitFailures = 0;
  int windows = 0;
  std::int64_t swaps = 0;
  std::size_t maxQueue = 0;   // parts waiting at a feed, the one fed then included
  double endTime = 0.0;       // s simulated
  double planSeconds = 0.0;   // wall time in planPartAround (admissions and re-plans)
  double buildSeconds = 0.0;  // wall time building the simulators (one per window)
  std::string status = "ok";
  std::vector<double> fedTimes, enteredTimes, deliveredTimes;  // s
  std::vector<Pose2> finalPoses;  // per part: its last true pose (the reset measurement)
  std::vector<std::vector<da::Vec2>> tracks;  // per part: true centre every kTrackEvery
  std::vector<int> classes;
  std::vector<double> enteredAt, leftAt;           // per part, s (NaN: never)
  std::vector<std::string> fate;                   // per part: delivered, misrouted, jammed, ...
  std::vector<std::optional<da::PosePath>> plans;  // per part: its last plan

  int jams() const { return feederJams + progressJams + lostJams; }
  bool keptUp() const { return maxQueue <= kQueueKept && jams() == 0 && unfinished == 0; }
};

/// A part on the array.
struct OnArray {
  int id = 0;  // in the stream
  Pose2 truth, seen;
  da::PosePath path;      // its plan to its exit
  da::PosePath reserved;  // path, held kTakeOffHold at the exit, then off the array
  int replans = 0;
  double lastReplan = -1e9;
};

/// @p path held kTakeOffHold at its end, then moved off the array along @p outward by its
/// footprint's diameter and the clearance at kTakeOffSpeedShare of @p speed: the reservation a
/// later part plans around (a part taken off leaves its exit free).
da::PosePath takeOffReservation(const da::PosePath& path, const da::Vec2& outward, double radius,
                                double clearance, double speed) {
  std::vector<Pose2> w = path.waypoints();
  std::vector<double> t = path.times();
  const Pose2 end = w.back();
  const double away = 2.0 * radius + clearance;
  w.push_back(end);
  t.push_back(t.back() + kTakeOffHold);
  w.push_back(Pose2(end.position() + away * outward, end.yaw));
  t.push_back(t.back() + away / (kTakeOffSpeedShare * speed));
  return da::PosePath(std::move(w), std::move(t));
}

/// Runs the stream @p stream through @p layout's feeder and exits, in rollouts of at most
/// @p window s (each from the last one's true poses, at rest), until every part is delivered or
/// jammed or @p maxTime s have passed.
template <typename Engine>
SortOutcome runSorting(const SortLayout& layout, const std::vector<FedPart>& stream, double window,
                       double maxTime, std::uint64_t seed) {
  using Controller =
      da::ArrayController<SortGrid, da::ThreePhase, da::Ellipse, da::PartFields<da::PoseFeedback>>;
  const SortGrid grid;
  const double c = grid.spacing();
  SortOutcome out;
  const std::size_t n = stream.size();
  out.parts = int(n);
  out.tracks.resize(n);
  out.plans.resize(n);
  out.finalPoses.resize(n);
  out.enteredAt.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.leftAt.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.fate.assign(n, "unfinished");
  for (const FedPart& p : stream)
    out.classes.push_back(p.cls);
  // The plan's caps: the slowest class's law (as the task scenarios).
  const std::vector<da::PoseFeedback> classLaws = classLawsOf(layout);
  const auto slowest = slowestOf(classLaws);
  da::MultiPartPlanOptions po;
  po.clearance = c;
  po.maxLinearSpeed = layout.speedShare * slowest->maxLinearSpeed();
  po.maxAngularSpeed = layout.speedShare * slowest->maxAngularSpeed();
  po.maxExpansionsPerPart = kAdmitBudget;
  auto footprint = [&](int id) {
    return layout.specs[std::size_t(stream[std::size_t(id)].cls)].footprintShape();
  };
  auto reservationOf = [&](int id, const da::PosePath& path) {
    const int cls = stream[std::size_t(id)].cls;
    return takeOffReservation(path, layout.outward[std::size_t(cls)],
                              layout.specs[std::size_t(cls)].footprintCircumradius(), c,
                              po.maxLinearSpeed);
  };
  // Plans part @p id from @p from at @p t around every part on the array but @p skip.
  std::vector<OnArray> active;
  auto planAround = [&](int id, const Pose2& from, double t, int skip) {
    const int cls = stream[std::size_t(id)].cls;
    std::vector<da::ReservedPart> reserved;
    for (const OnArray& a : active)
      if (a.id != skip) reserved.push_back({footprint(a.id), a.reserved});
    da::MultiPartPlanOptions o = po;
    o.startTime = t;
    const da::PlanPart part{footprint(id), from,
                            Pose2(layout.exits[std::size_t(cls)], stream[std::size_t(id)].yaw),
                            layout.regions[std::size_t(cls)]};
    const da::Stopwatch clock;
    da::MultiPartPlan p = da::planPartAround(part, reserved, o);
    out.planSeconds += clock.seconds();
    return p;
  };

  std::vector<int> queue;  // stream ids waiting at the feeder, first first
  std::vector<bool> feederJammed(n, false);
  std::size_t nextFeed = 0;
  int headOf = -1;         // the part at the head of the queue
  double headSince = 0.0;  // s: since when
  double t = 0.0;
  auto remove = [&](std::size_t k) { active.erase(active.begin() + long(k)); };
  for (;;) {
    while (nextFeed < n && stream[nextFeed].feed <= t + 1e-9) {
      queue.push_back(int(nextFeed));
      out.fedTimes.push_back(stream[nextFeed].feed);
      ++nextFeed;
      out.maxQueue = std::max(out.maxQueue, queue.size());
    }
    // The feeder: the head enters at the first slot (in turn) clear of every part on the array
    // that a plan around them leaves.
    while (!queue.empty()) {
      const int id = queue.front();
      // The slots nearest the part's exit first (the shortest way, the fewest crossings).
      const da::Vec2& exit = layout.exits[std::size_t(stream[std::size_t(id)].cls)];
      std::vector<std::size_t> slots(layout.slots.size());
      for (std::size_t s = 0; s < slots.size(); ++s)
        slots[s] = s;
      std::stable_sort(slots.begin(), slots.end(), [&](std::size_t a, std::size_t b) {
        return (layout.slots[a] - exit).norm() < (layout.slots[b] - exit).norm();
      });
      bool entered = false;
      for (std::size_t slot : slots) {
        if (entered) break;
        const Pose2 at(layout.slots[slot], stream[std::size_t(id)].yaw);
        bool clear = true;
        for (const OnArray& a : active) {
          const da::ShapeGap g = da::shapeGap(footprint(id), at, footprint(a.id), a.truth);
          clear = clear && !g.overlap && g.distance >= c;
        }
        if (!clear) continue;
        const da::MultiPartPlan p = planAround(id, at, t, -1);
        if (!p.solved()) {
          ++out.admitFailures;
          continue;
        }
        OnArray a{id, at, at, p.paths[0], reservationOf(id, p.paths[0])};
        out.plans[std::size_t(id)] = a.path;
        active.push_back(a);
        out.enteredTimes.push_back(t);
        out.enteredAt[std::size_t(id)] = t;
        out.tracks[std::size_t(id)].push_back(at.position());
        entered = true;
      }
      if (!entered) break;
      queue.erase(queue.begin());
    }
    if (!queue.empty() && headOf != queue.front()) {  // a new head of the queue
      headOf = queue.front();
      headSince = t;
    }
    if (!queue.empty() && !feederJammed[std::size_t(queue.front())] && t - headSince > kFeederJam) {
      feederJammed[std::size_t(queue.front())] = true;
      ++out.feederJams;
    }
    if (active.empty()) {
      if (nextFeed >= n) {
        if (queue.empty()) break;  // every part through
        // Nothing on the array and the head cannot enter: it never will.
        out.feederJams += int(!feederJammed[std::size_t(queue.front())]);
        queue.erase(queue.begin());
        continue;
      }
      t = stream[nextFeed].feed;  // an empty array: on to the next feed
      continue;
    }
    if (t >= maxTime - 1e-9) break;
    double until = std::min(t + window, maxTime);
    if (nextFeed < n) until = std::min(until, stream[nextFeed].feed);

    // One window: a rollout of the parts on the array, from their true poses at rest.
    const std::size_t m = active.size();
    std::vector<da::ObjectSpec> specs;
    std::vector<da::PoseFeedback> laws;
    std::vector<da::TrackedPart> tracked;
    std::vector<Pose2> seen(m), truths(m);
    for (std::size_t k = 0; k < m; ++k) {
      const int cls = stream[std::size_t(active[k].id)].cls;
      specs.push_back(layout.specs[std::size_t(cls)]);
      laws.push_back(lawOf(specs[k], active[k].seen));
      tracked.push_back(
          {layout.shapes[std::size_t(cls)], specs[k].symmetryOrder(), active[k].seen});
      seen[k] = active[k].seen;
      truths[k] = active[k].truth;
    }
    da::World world;
    world.object = specs[0];
    world.otherParts.assign(specs.begin() + 1, specs.end());
    Controller ctrl(grid, da::ThreePhase{}, kLowGait,
                    da::PartFields<da::PoseFeedback>(laws, SortGrid::kSize));
    ctrl.setActivation(da::FootprintActivation(specs, da::cameraPoseControl().activation));
    ctrl.observeParts(0.0, seen, true);
    da::MultiPartCameraLoopOptions cam;
    cam.camera = da::robustnessCameraLoop().camera;
    cam.tracker.estimator = da::robustnessCameraLoop().estimator;
    cam.hold = da::HoldPolicy::kPredict;
    da::MultiPartCameraLoop loop(cam, tracked, world.tickLength, 0.0,
                                 da::Rng::derive(seed, std::uint64_t(out.windows)));
    const da::Stopwatch buildClock;
    da::ArraySimulator<Controller, Engine> sim(ctrl, world, Engine::Options::poseControl());
    out.buildSeconds += buildClock.seconds();
    da::RolloutRequest rq;
    rq.start.position = truths[0].position();
    rq.start.yaw = truths[0].yaw;
    for (std::size_t k = 1; k < m; ++k) {
      da::ObjectStart s;
      s.position = truths[k].position();
      s.yaw = truths[k].yaw;
      rq.otherStarts.push_back(s);
    }
    const double t0 = t;
    rq.ticks = std::max(1, int(std::lround((until - t0) / world.tickLength)));
    // What ends a part's stay: delivered (to its exit or another's), jammed, lost.
    enum class Leave { kStays, kDelivered, kMisrouted, kJammed, kLost };
    std::vector<Leave> leave(m, Leave::kStays);
    std::vector<bool> final(m, false);
    std::vector<double> nextTrack(m, t0 + kTrackEvery);
    std::optional<std::string> stop;
    rq.onPartsTick = [&](int, const std::vector<da::ObjectSample>& samples) {
      const double local = samples[0].t;
      const double now = t0 + local;
      for (std::size_t k = 0; k < m; ++k) {
        truths[k] = Pose2(samples[k].position.head<2>(), samples[k].heading());
        if (now >= nextTrack[k]) {
          out.tracks[std::size_t(active[k].id)].push_back(truths[k].position());
          nextTrack[k] += kTrackEvery;
        }
      }
      if (sim.engine().partContacts().contacts > 0) ++out.contactTicks;
      const std::vector<std::optional<Pose2>>& est = loop.step(local, truths);
      for (std::size_t k = 0; k < m; ++k) {
        if (leave[k] != Leave::kStays) continue;
        if (!est[k]) {
          leave[k] = Leave::kLost;
          continue;
        }
        seen[k] = *est[k];
        const int cls = stream[std::size_t(active[k].id)].cls;
        // Taken off where the true centre enters an exit zone: its own or another's.
        for (int e = 0; e < kSortClasses; ++e)
          if ((truths[k].position() - layout.exits[std::size_t(e)]).norm() <= layout.exitRadius)
            leave[k] = e == cls ? Leave::kDelivered : Leave::kMisrouted;
        if (leave[k] == Leave::kStays && now > active[k].path.endTime() + kJamAfter)
          leave[k] = Leave::kJammed;
      }
      for (std::size_t k = 0; k < m; ++k) {
        if (leave[k] != Leave::kStays) {
          stop = "a part left the array";
          continue;
        }
        OnArray& a = active[k];
        // More than a spacing behind its plan: re-planned around every other part.
        if (now < a.path.endTime() &&
            (a.path.pose(now).position() - seen[k].position()).norm() > c &&
            a.replans < kSortReplans && now >= a.lastReplan + kReplanCooldown) {
          a.lastReplan = now;
          const da::MultiPartPlan again = planAround(a.id, seen[k], now, a.id);
          if (again.solved()) {
            ++a.replans;
            ++out.replans;
            a.path = again.paths[0];
            a.reserved = reservationOf(a.id, a.path);
            out.plans[std::size_t(a.id)] = a.path;
            final[k] = false;
          } else {
            ++out.replanFailures;
          }
        }
        da::PoseFeedback& law = ctrl.field().part(int(k));
        if (now < a.path.endTime()) {
          law.setGoal(a.path.pose(now));
          law.measure(seen[k], a.path.twist(now));
        } else {
          if (!final[k]) law.setGoal(a.path.waypoints().back());
          final[k] = true;
          law.measure(seen[k]);
        }
      }
      ctrl.observeParts(local, seen);
    };
    rq.stopWhen = [&](int, const da::ObjectSample&) { return stop; };
    const da::RolloutResult r = sim.rollout(rq);
    ++out.windows;
    out.contacts += r.partContactEvents;
    out.swaps += loop.identitySwaps();
    t = t0 + r.ticksCompleted * world.tickLength;
    if (!r.ok() && r.status != da::RolloutStatus::kStopped) {
      out.status = da::toString(r.status) + std::string(": ") + r.message;
      break;
    }
    for (std::size_t k = m; k-- > 0;) {
      active[k].truth = truths[k];
      active[k].seen = seen[k];
      out.finalPoses[std::size_t(active[k].id)] = truths[k];
      const std::size_t id = std::size_t(active[k].id);
      switch (leave[k]) {
        case Leave::kStays:
          continue;
        case Leave::kDelivered:
          ++out.delivered;
          out.deliveredTimes.push_back(t);
          out.fate[id] = "delivered";
          break;
        case Leave::kMisrouted:
          ++out.misroutes;
          out.fate[id] = "misrouted";
          break;
        case Leave::kJammed:
          ++out.progressJams;
          out.fate[id] = "jammed";
          break;
        case Leave::kLost:
          ++out.lostJams;
          out.fate[id] = "lost_track";
          break;
      }
      out.leftAt[id] = t;
      remove(k);
    }
  }
  out.endTime = t;
  out.unfinished = int(active.size() + queue.size() + (n - nextFeed));
  std::sort(out.deliveredTimes.begin(), out.deliveredTimes.end());
  return out;
}

/// Deliveries per minute from the first delivery to the last (the stream's steady rate; NaN with
/// fewer than two).
double steadyRate(const SortOutcome& o) {
  const std::vector<double>& d = o.deliveredTimes;
  if (d.size() < 2 || d.back() <= d.front()) return std::numeric_limits<double>::quiet_NaN();
  return 60.0 * double(d.size() - 1) / (d.back() - d.front());
}

/// throughput_sorting.svg: parts fed, entered and delivered over time, and the deliveries of the
/// last minute.
void saveThroughput(const std::string& path, const SortOutcome& o, double interval) {
  auto cumulative = [](const std::vector<double>& times, std::vector<double>& xs,
                       std::vector<double>& ys) {
    xs = {0.0};
    ys = {0.0};
    for (std::size_t k = 0; k < times.size(); ++k) {
      xs.push_back(times[k]);
      ys.push_back(double(k));
      xs.push_back(times[k]);
      ys.push_back(double(k + 1));
    }
  };
  char title[96];
  std::snprintf(title, sizeof title, "sorting: parts over time (T = %g s)", interval);
  da::io::LinePlot counts(title, "t (s)", "parts");
  std::vector<double> xs, ys;
  cumulative(o.fedTimes, xs, ys);
  counts.add("fed", xs, ys);
  cumulative(o.enteredTimes, xs, ys);
  counts.add("entered", xs, ys);
  cumulative(o.deliveredTimes, xs, ys);
  counts.add("delivered", xs, ys);
  da::io::LinePlot rate("deliveries in the last 60 s", "t (s)", "parts per minute");
  std::vector<double> rx, ry;
  for (double t = 60.0; t <= o.endTime + 1e-9; t += 1.0) {
    rx.push_back(t);
    ry.push_back(double(std::count_if(o.deliveredTimes.begin(), o.deliveredTimes.end(),
                                      [&](double d) { return d > t - 60.0 && d <= t; })));
  }
  if (rx.empty()) {  // a run shorter than a minute: none to draw
    rx = {0.0};
    ry = {std::numeric_limits<double>::quiet_NaN()};
  }
  rate.add("delivered", rx, ry);
  rate.add("fed (60 / T)", {rx.front(), rx.back()}, {60.0 / interval, 60.0 / interval});
  da::io::SvgWriter svg(1100, 420);
  counts.draw(svg, {0, 0, 550, 420});
  rate.legendInside().yFromZero().draw(svg, {550, 0, 550, 420});
  svg.save(path);
}

/// paths_sorting.svg: the feeder's slots, the exit zones and every part's travelled track,
/// coloured by its shape.
void saveSortPaths(const std::string& path, const SortLayout& layout, const SortOutcome& o,
                   const std::vector<std::string>& names) {
  const SortGrid grid;
  da::io::SvgCanvas canvas = da::io::arrayCanvas(grid);
  da::io::drawCells(canvas, grid, [](int) { return std::string("#f4f4f4"); });
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c"};
  for (std::size_t k = 0; k < o.tracks.size(); ++k)
    if (o.tracks[k].size() >= 2) canvas.polyline(o.tracks[k], colours[o.classes[k]], 0.8, 0.45);
  for (const da::Vec2& s : layout.slots) {
    canvas.circle(s, 0.006, "#444");
    canvas.text(s + da::Vec2(0.01, 0.01), "feed", 10.0);
  }
  for (int e = 0; e < kSortClasses; ++e) {
    canvas.circle(layout.exits[std::size_t(e)], layout.exitRadius, colours[e], colours[e], 0.3);
    canvas.text(layout.exits[std::size_t(e)] - 0.06 * layout.outward[std::size_t(e)],
                names[std::size_t(e)], 11.0, "middle");
  }
  canvas.save(path);
}

template <typename Engine>
da::io::Json sortingScenario(const Setup& x, da::ProgressReporter& progress) {
  const SortGrid grid;
  SortLayout layout = sortLayout(grid, x.sortShapes);
  layout.speedShare = x.sortSpeedShare;
  const std::uint64_t seed = da::Rng::derive(x.opt.seed, 28003);
  // A run's cap: twice the feeding time (a queue that grows still drains) and a minute for the
  // last parts to cross; a run ends earlier when every part is through.
  const double drain = 60.0;
  auto maxTimeOf = [&](int parts, double interval) {
    return x.opt.quick ? 2.0 : 2.0 * parts * interval + drain;
  };
  // The main run, the sweep of T and the window-reset measurement, as independent jobs.
  std::vector<double> sweep = x.sortSweep;
  const int sweepParts = int(x.sortSweepParts);
  // The reset's cost: three parts fed at once, run kResetSpan s in one rollout and in windows of
  // min(T, kResetSpan / 2), with the same plans (every admission comes before the first window);
  // the camera's draws differ after the first window. Not in --quick (its budget).
  constexpr double kResetSpan = 12.0;  // s: three parts, none delivered yet
  const bool measureReset = !x.opt.quick;
  std::vector<SortOutcome> sweepOut(sweep.size());
  SortOutcome main, continuous, windowed;
  const long jobs = 1 + long(sweep.size()) + (measureReset ? 2 : 0);
  da::parallelFor(jobs, {x.opt.threads, &progress}, [&](long i, unsigned) {
    const auto s = std::size_t(i - 1);
    if (i == 0) {
      main = runSorting<Engine>(layout, sortStream(int(x.sortParts), x.sortInterval, seed),
                                x.sortInterval, maxTimeOf(int(x.sortParts), x.sortInterval),
                                da::Rng::derive(seed, 1));
    } else if (s < sweep.size()) {
      sweepOut[s] =
          runSorting<Engine>(layout, sortStream(sweepParts, sweep[s], da::Rng::derive(seed, 4)),
                             sweep[s], maxTimeOf(sweepParts, sweep[s]), da::Rng::derive(seed, 5));
    } else {
      const bool one = s == sweep.size();
      const std::vector<FedPart> three = sortStream(3, 0.0, da::Rng::derive(seed, 2));
      (one ? continuous : windowed) = runSorting<Engine>(
          layout, three, one ? kResetSpan : std::min(x.sortInterval, 0.5 * kResetSpan), kResetSpan,
          da::Rng::derive(seed, 3));
    }
  });
  // The reset's cost: the largest difference of a part's final pose.
  std::optional<double> resetPosition, resetHeading;
  for (std::size_t k = 0; measureReset && k < 3; ++k) {
    const da::PoseError e =
        da::poseError(continuous.finalPoses[k], windowed.finalPoses[k],
                      layout.specs[std::size_t(continuous.classes[k])].symmetryOrder());
    resetPosition = std::max(resetPosition.value_or(0.0), e.position / grid.spacing());
    resetHeading = std::max(resetHeading.value_or(0.0), e.heading * da::kDegPerRad);
  }
  // The shortest interval kept up with (the boundary of the sweep: every longer one kept too).
  std::optional<double> shortestKept;
  da::io::Json sweepRows = da::io::Json::array();
  for (std::size_t s = 0; s < sweep.size(); ++s) {
    const SortOutcome& o = sweepOut[s];
    da::io::Json row;
    row["interval_s"] = sweep[s];
    row["parts"] = o.parts;
    row["delivered"] = o.delivered;
    row["parts_per_min"] = numberOrNull(steadyRate(o));
    row["misroutes"] = o.misroutes;
    row["jams"] = o.jams();
    row["unfinished"] = o.unfinished;
    row["max_queue"] = double(o.maxQueue);
    row["kept_up"] = o.keptUp();
    row["status"] = o.status;
    sweepRows.push(row);
  }
  // The boundary: the shortest T from which every longer T swept was kept up with.
  for (std::size_t s = sweep.size(); s-- > 0;) {
    if (!sweepOut[s].keptUp()) break;
    shortestKept = sweep[s];
  }
  if (!sweep.empty())
    da::io::writeText(x.opt.out + "/sweep_sorting.csv", da::io::recordsCsv(sweepRows));
  saveThroughput(x.opt.out + "/throughput_sorting.svg", main, x.sortInterval);
  saveSortPaths(x.opt.out + "/paths_sorting.svg", layout, main, x.sortShapes);
  da::io::Json rows = da::io::Json::array();
  for (std::size_t k = 0; k < main.classes.size(); ++k) {
    da::io::Json row;
    row["part"] = int(k);
    row["shape"] = x.sortShapes[std::size_t(main.classes[k])];
    row["fed_s"] = k < main.fedTimes.size() ? da::io::Json(main.fedTimes[k]) : da::io::Json();
    row["entered_s"] = numberOrNull(main.enteredAt[k]);
    row["planned_arrival_s"] = numberOrNull(main.plans[k] ? main.plans[k]->endTime() : NAN);
    row["left_s"] = numberOrNull(main.leftAt[k]);
    row["fate"] = main.fate[k];
    rows.push(row);
  }
  da::io::writeText(x.opt.out + "/parts_sorting.csv", da::io::recordsCsv(rows));

  da::io::Json j;
  j["grid"] = "16x16";
  std::string shapes;
  for (const std::string& s : x.sortShapes)
    shapes += (shapes.empty() ? "" : ",") + s;
  j["shapes"] = shapes;
  j["parts"] = main.parts;
  j["interval_s"] = x.sortInterval;
  j["delivered"] = main.delivered;
  j["parts_per_min"] = numberOrNull(steadyRate(main));
  j["parts_per_min_overall"] =
      numberOrNull(main.endTime > 0.0 ? 60.0 * main.delivered / main.endTime : NAN);
  j["misroutes"] = main.misroutes;
  j["jams"] = main.jams();
  j["jams_feeder"] = main.feederJams;
  j["jams_progress"] = main.progressJams;
  j["jams_lost_track"] = main.lostJams;
  j["unfinished"] = main.unfinished;
  j["max_queue"] = double(main.maxQueue);
  j["kept_up"] = main.keptUp();
  j["largest_interval_kept_s"] = shortestKept ? da::io::Json(*shortestKept) : da::io::Json();
  j["sweep_intervals_s"] = sweep;
  j["sweep_parts"] = sweepParts;
  j["unplanned_contacts"] = main.contacts;
  j["unplanned_contact_ticks"] = main.contactTicks;
  j["identity_swaps"] = double(main.swaps);
  j["replans"] = main.replans;
  j["replan_failures"] = main.replanFailures;
  j["admission_plan_failures"] = main.admitFailures;
  double wait = 0.0, transit = 0.0;
  int waits = 0, transits = 0;
  for (std::size_t k = 0; k < main.classes.size(); ++k) {
    if (std::isfinite(main.enteredAt[k])) {
      wait += main.enteredAt[k] - main.fedTimes[k];
      ++waits;
    }
    if (main.fate[k] == "delivered") {
      transit += main.leftAt[k] - main.enteredAt[k];
      ++transits;
    }
  }
  j["feeder_wait_s_mean"] = numberOrNull(waits > 0 ? wait / waits : NAN);
  j["transit_s_mean"] = numberOrNull(transits > 0 ? transit / transits : NAN);
  j["plan_speed_share"] = layout.speedShare;
  j["plan_speed_mps"] = layout.speedShare * slowestOf(classLawsOf(layout))->maxLinearSpeed();
  j["windows"] = main.windows;
  j["plan_seconds"] = main.planSeconds;
  j["build_seconds"] = main.buildSeconds;
  j["simulated_s"] = main.endTime;
  j["status"] = main.status;
  j["window_reset_position_spacings_max"] = numberOrNull(resetPosition.value_or(NAN));
  j["window_reset_heading_deg_max"] = numberOrNull(resetHeading.value_or(NAN));
  j["window_reset_span_s"] = kResetSpan;
  j["window_reset_windows"] = measureReset ? windowed.windows : 0;
  std::printf(
      "sorting       %d parts every %.2f s: delivered %d, %.1f parts/min, misroutes %d, jams %d "
      "(feeder %d, progress %d, lost %d), unfinished %d, max queue %zu, contacts %d, shortest T "
      "kept %g s; window reset %.4f spacings %.3f deg\n",
      main.parts, x.sortInterval, main.delivered, steadyRate(main), main.misroutes, main.jams(),
      main.feederJams, main.progressJams, main.lostJams, main.unfinished, main.maxQueue,
      main.contacts, shortestKept.value_or(NAN), resetPosition.value_or(NAN),
      resetHeading.value_or(NAN));
  return j;
}

template <typename Engine>
int exampleMain(Setup x) {
  const da::Stopwatch wall;
  if (x.opt.quick) {
    x.tasks = 1;
    x.maxSeconds = 10.0;
  }
  if (x.opt.quick) {  // a handful of parts on a short run
    x.sortParts = 2;
    x.sortInterval = 1.0;
    x.sortSweep.clear();  // no sweep and no reset measurement: the main run, 2 s
  }
  const bool sorting = !x.planOnly && (x.only == "all" || x.only == "sorting");
  if (sorting) (void)sortLayout(SortGrid(), x.sortShapes);  // its named errors before any run
  long total = sorting ? 1 + long(x.sortSweep.size()) + (x.opt.quick ? 0 : 2) : 0;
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
  summary["order_samples"] = int(x.orderSamples);
  summary["plan_heuristic"] = x.heuristic;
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
  if (sorting) summary["sorting"] = sortingScenario<Engine>(x, progress);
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
    scenarios.push_back("sorting");
    std::string sortShapes = "block,hexagon,disc", sortSweep = "4,5,6,7,8";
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
                 "parking poses a blocked part tries per part in its way (0: no step-aside)")
        .integer("--order-samples", x.orderSamples, 0u, 1000u, "N",
                 "random priority orders a plan tries after its first (0: the first only)")
        .choice("--plan-heuristic", x.heuristic, {"lattice", "straight_line"},
                "the single-part searches' heuristic")
        .text("--sort-shapes", sortShapes, "A,B,C",
              "sorting: the three benchmark shapes of the stream, in the order of their exits "
              "(top, right, bottom edge)")
        .integer("--sort-parts", x.sortParts, 1u, 10000u, "N", "sorting: parts in the stream")
        .real("--sort-interval", x.sortInterval, 0.5, 600.0, "s",
              "sorting: T, the time between two parts fed")
        .text("--sort-sweep", sortSweep, "T1,T2,...",
              "sorting: the intervals swept for the shortest one kept up with, s")
        .integer("--sort-sweep-parts", x.sortSweepParts, 1u, 10000u, "N",
                 "sorting: parts of each swept stream")
        .real("--sort-speed-share", x.sortSpeedShare, 0.1, 1.0, "",
              "sorting: the plans' speed caps as a share of the slowest law's");
    cli.parse(argc, argv);
    // Comma lists: named errors before anything runs.
    auto split = [](const std::string& v) {
      std::vector<std::string> out(1);
      for (char ch : v)
        if (ch == ',')
          out.emplace_back();
        else
          out.back() += ch;
      return out;
    };
    x.sortShapes = split(sortShapes);
    if (x.sortShapes.size() != 3)
      cli.fail("--sort-shapes expects three shape names A,B,C, got '" + sortShapes + "'");
    for (std::size_t k = 0; k < x.sortShapes.size(); ++k) {
      const auto& names = da::benchmarkShapeNames();
      std::string known;
      for (const char* nm : names)
        known += (known.empty() ? "" : ", ") + std::string(nm);
      if (std::find(names.begin(), names.end(), x.sortShapes[k]) == names.end())
        cli.fail("--sort-shapes: unknown shape '" + x.sortShapes[k] + "' (expected one of " +
                 known + ")");
      for (std::size_t d = 0; d < k; ++d)
        if (x.sortShapes[d] == x.sortShapes[k])
          cli.fail("--sort-shapes expects three different shapes, got '" + x.sortShapes[k] +
                   "' twice");
    }
    x.sortSweep.clear();
    for (const std::string& v : split(sortSweep)) {
      char* end = nullptr;
      const double t = std::strtod(v.c_str(), &end);
      if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(t) || t < 0.5 || t > 600.0)
        cli.fail("--sort-sweep expects intervals in [0.5, 600] s separated by commas, got '" +
                 sortSweep + "'");
      x.sortSweep.push_back(t);
    }
    std::sort(x.sortSweep.begin(), x.sortSweep.end());
    const unsigned tasks = x.opt.quick ? 1u : x.tasks;  // --quick runs one task a scenario
    if (x.opt.replay && *x.opt.replay >= tasks)
      cli.fail("--replay expects a task number below " + std::to_string(tasks) + " (--tasks" +
               (x.opt.quick ? ", 1 with --quick" : "") + "), got " + std::to_string(*x.opt.replay));
    return da::withEngine(engine,
                          [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(x); });
  });
}
