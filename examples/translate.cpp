// deltaarray: simbody
// deltaarray-ctest:
/// @file
/// The main job (paper Sec. VI, and beyond it): an 8x8 hex delta array carries a cuboid of
/// about nine cells from a start to a goal pose with a 2-phase gait, simulated in Simbody
/// (default) or MuJoCo (--engine mujoco, when built with it).
/// Prints the final position and heading errors; writes the path (CSV, SVG), its replay page.
///
///   translate [--out DIR] [--seed N] [--ticks N] [--policy pose|attractor|feedback]
///             [--gain K] [--footprint auto|on|off] [--margin M] [--hold on|off] [--defects]
///             [--start X,Y] [--goal X,Y[,YAW_DEG]] [--engine simbody|mujoco]
///             [--shape NAME | --polygon "X1,Y1;X2,Y2;..." [--symmetry N]]
///
/// Start and goal (position and heading) are drawn from --seed unless given (metres and degrees,
/// world frame). Policies: `pose` (the default and the most accurate) closes the loop on the
/// measured pose (PoseFeedback: a rigid twist towards the goal pose, capped so that no stroke
/// saturates); `attractor` is the paper's radial attractor (open loop, gain --gain, default 2 /s);
/// `feedback` closes the loop on the measured position only (PositionFeedback, K = --gain, default
/// 3 /s). --footprint (default auto: on for pose) moves only the deltas under the object. --hold
/// (pose only, default on) stops the gait and stands the fingertips level once the goal is
/// reached (PoseHoldOptions), so the object stays put; off keeps the gait running. Besides the
/// final sample, the errors over the last gait cycle (mean and largest) are reported. --defects
/// adds the paper's z-defects: base offsets uniform in (-d2/4, d2/4), drawn from the seed.
/// --shape NAME carries one of the ten benchmark parts instead (geometry/benchmark_shapes.hpp:
/// block, cross, ..., disc; the area of the plate), --polygon any simple counter-clockwise
/// outline (metres, body frame; 10 mm thick, 0.1 kg) with --symmetry N its symmetry order
/// (default 1; checked against the outline, summary.json's symmetry_order). Pose goals are
/// met at any heading the outline's symmetry makes equivalent (ObjectSpec::symmetryOrder; the
/// default square plate: 4). An object that does not fit on the array at every heading
/// (anyHeadingRegion), or that an engine cannot carry, is refused by name before anything runs.

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/kinematics/kinematics.hpp>
#include <deltaarray/report/task_replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/pose_task.hpp>
#include <deltaarray/tasks/translation_task.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <cstdint>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace {

using namespace deltaarray;
using Grid = HexGrid<8, 8>;
using Table = GridTableField<Grid>;
using Controller = ArrayController<Grid, TwoPhase, Ellipse, Table>;
using FeedbackController = ArrayController<Grid, TwoPhase, Ellipse, PositionFeedback>;
using PoseController = ArrayController<Grid, TwoPhase, Ellipse, PoseFeedback>;
constexpr double kFeedbackMaxSpeed = 0.05;  // m/s
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const PoseTolerance kAtGoal{0.05 * HexGrid8x8::kDefaultSpacing,
                            1.0 * kRadPerDeg};  // 0.05 sp, 1 deg

struct Args {
  std::string out = "out/translate";
  std::uint64_t seed = 1;
  int ticks = 400;
  std::optional<double> gain;
  bool defects = false;
  std::string policy = "pose";
  std::string footprint = "auto";
  std::string hold = "on";
  std::optional<double> margin;
  std::optional<Vec2> start;
  std::optional<examples::PoseArg> goal;
  std::string engine = defaultEngine();
  std::optional<std::string> shape;    // a benchmark part (geometry/benchmark_shapes.hpp)
  std::optional<PlanarShape> polygon;  // --polygon's outline, checked
  std::optional<unsigned> symmetry;    // --polygon's declared symmetry order (default 1)
};

// The command line, through the examples' shared parser (common/cli.hpp).
Args parse(int argc, char** argv) {
  Args a;
  examples::Cli cli("translate", "the main job (Sec. VI): carry a cuboid from start to goal");
  unsigned ticks = static_cast<unsigned>(a.ticks);
  cli.out(a.out, "where trajectory.csv, path.svg, replay.html and summary.json go")
      .integer<std::uint64_t>("--seed", a.seed, 0, std::numeric_limits<std::uint64_t>::max(), "N",
                              "seed of start, goal and z-defects")
      .integer("--ticks", ticks, 1u, 1000000u, "N", "controller ticks")
      .choice("--policy", a.policy, {"pose", "attractor", "feedback"},
              "pose feedback, the paper's radial attractor, or position feedback")
      .real("--gain", a.gain, 1e-3, 1e3, "1/s",
            "attractor or position-feedback gain K (default 2, with feedback 3)")
      .choice("--footprint", a.footprint, {"auto", "on", "off"},
              "footprint activation: only the deltas under the object move (auto: for pose)")
      .choice("--hold", a.hold, {"on", "off"},
              "pose: hold a reached goal (stop the gait, fingertips level)")
      .real("--margin", a.margin, -0.05, 0.05, "m", "activation margin (default 0, pose -0.01)")
      .flag("--defects", a.defects, "add the paper's z-defects, drawn from --seed")
      .point("--start", a.start, "m", "start, world frame (default: drawn from --seed)")
      .pose("--goal", a.goal, "m", "goal, world frame (default: drawn from --seed)")
      .choice("--engine", a.engine, engineNames(), "the physics engine");
  std::vector<std::string> shapes(benchmarkShapeNames().begin(), benchmarkShapeNames().end());
  std::optional<std::vector<Vec2>> vertices;
  cli.choice("--shape", a.shape, shapes,
             "carry this benchmark part instead of the cuboid plate (the plate's area)")
      .points("--polygon", vertices, 3, "m",
              "carry this simple counter-clockwise outline instead (body frame; 10 mm thick, "
              "0.1 kg)")
      .integer("--symmetry", a.symmetry, 1u, 1000u, "N",
               "--polygon's symmetry order: a turn of 360 / N deg maps it onto itself (checked "
               "against the outline; default 1)");
  cli.parse(argc, argv);
  if (a.shape && vertices) cli.fail("--shape and --polygon are exclusive: give one");
  if (a.symmetry && !vertices)
    cli.fail(
        "--symmetry declares --polygon's symmetry order, got no --polygon (a --shape part "
        "and the plate have their own)");
  if (vertices) {
    Polygon2 outline(2, static_cast<Eigen::Index>(vertices->size()));
    for (std::size_t k = 0; k < vertices->size(); ++k)
      outline.col(static_cast<Eigen::Index>(k)) = (*vertices)[k];
    try {  // PlanarShape::polygon's own check of the outline, without building it
      checkSimplePolygon(outline, "PlanarShape::polygon");
    } catch (const invalid_argument& e) {
      cli.fail(std::string("--polygon expects a simple counter-clockwise outline: ") + e.what());
    }
    // The outline first (its errors are --polygon's), then the declared order against it.
    const int order = static_cast<int>(a.symmetry.value_or(1u));
    try {
      a.polygon =
          PlanarShape::polygon(outline, kBenchmarkShapeThickness, kBenchmarkShapeMass, order);
    } catch (const invalid_argument& e) {
      cli.fail("--symmetry " + std::to_string(order) +
               " expects an order the --polygon outline has: " + e.what());
    }
  }
  a.ticks = static_cast<int>(ticks);
  return a;
}

// The path over the array: cells by phase group, the final field, start, end and goal
// footprints with their headings, the path (a dot every second), and a two-line caption.
template <typename Ctrl>
void writeSvg(const std::string& file, const Ctrl& ctrl, const ObjectSpec& obj,
              const RolloutResult& r, const Pose2& goal, const std::string& caption) {
  io::SvgCanvas svg = io::arrayCanvas(ctrl.grid(), 700.0, 0.01, 52.0);
  io::drawCells(svg, ctrl.grid(),
                [&](int i) { return ctrl.group(i) == 0 ? "#eef2f7" : "#e2e8f0"; });
  io::drawFieldArrows(svg, ctrl.grid(), ctrl.field());
  io::drawPose(svg, obj, goal, "none", "#d62728", 1.0, "2,3");
  io::drawPose(svg, obj, r.trajectory.front(), "none", "#1f77b4", 1.0, "6,4");
  io::drawPose(svg, obj, r.trajectory.back(), "#2ca02c", "#2ca02c", 0.12);
  io::drawPath(svg, r.trajectory, "#111", 1.6, 20);
  io::drawCross(svg, goal.position());
  svg.textPx(Vec2(20, svg.height() - 32),
             "path (dots every 1 s); start dashed blue, end green, goal dotted red (x); "
             "lines: headings",
             12);
  svg.textPx(Vec2(20, svg.height() - 14), caption, 12);
  svg.save(file);
}

template <typename Engine>
int translate(const Args& args) {
  const Grid grid(Grid::kDefaultSpacing);
  const double side = std::sqrt(9.0 * grid.cellArea());
  const ObjectSpec obj = args.polygon ? ObjectSpec::shaped(*args.polygon)
                         : args.shape ? ObjectSpec::shaped(benchmarkShape(*args.shape))
                                      : ObjectSpec::cuboid(side, side, 0.010, 0.10);
  const int symmetry = obj.symmetryOrder();  // goal headings equivalent under the outline
  // The seed's task, drawn as the experiments draw theirs (start and goal at least two
  // spacings apart, the object over the array at any heading); --start and --goal override it.
  // An object that cannot fit is refused here, naming the flag that gave it, before anything
  // runs.
  const char* where = args.polygon ? "translate: --polygon"
                      : args.shape ? "translate: --shape"
                                   : "translate";
  const TaskRegion region = anyHeadingRegion(grid, obj, 0.005, where);
  const TranslationTask task = sampleTasks(region, 1, args.seed, 2.0 * grid.spacing())[0];
  const Pose2 start(args.start.value_or(task.start), 0.0);
  const double drawnYaw = Rng(task.seed).uniform(-kPi, kPi);
  const Pose2 goal(args.goal ? args.goal->position : task.goal,
                   args.goal && args.goal->yawDeg ? *args.goal->yawDeg * kRadPerDeg : drawnYaw);
  checkFootprintOnArray(grid, obj, start, "translate", "--start");
  checkFootprintOnArray(grid, obj, goal, "translate", "--goal");

  const EllipseParams ellipse{};  // d1 = 10 mm, d2 = 4 mm, period 0.5 s
  const bool attractor = args.policy == "attractor";
  const bool pose = args.policy == "pose";
  const double gain = args.gain.value_or(attractor ? 2.0 : 3.0);
  const bool footprint = args.footprint == "on" || (args.footprint == "auto" && pose);
  PoseControlSettings posePolicy = simulatedPoseControl(symmetry);  // docs/results.md
  posePolicy.law.hold.enabled = args.hold == "on";
  World world;
  world.object = obj;
  const typename Engine::Options engine =
      pose ? Engine::Options::poseControl() : typename Engine::Options{};
  if (args.defects)
    world.baseZOffsets =
        drawBaseZOffsets(Grid::kSize, ellipse.d2, Rng::derive(args.seed, 1)).col(2);
  checkEngineAccepts<Engine>(world, Grid::kSize, engine);  // before anything runs

  RolloutRequest rq;
  rq.start.position = start.position();
  rq.start.yaw = start.yaw;
  rq.ticks = args.ticks;
  rq.metrics.goal = goal.position();
  rq.metrics.spacing = grid.spacing();
  rq.recordFingertips = true;  // for the replay
  rq.stopWhen = [](int, const ObjectSample&) { return stopIfInterrupted(); };
  // One controller per policy; they differ only in the field: the attractor's table, or a
  // feedback law that measures the object after every tick.
  double wall = 0.0;
  std::string caption;
  auto run = [&](auto& ctrl, auto&& measure) {
    if (footprint) {
      FootprintActivationOptions activation =
          pose ? posePolicy.activation : FootprintActivationOptions{};
      activation.margin = args.margin.value_or(activation.margin);
      ctrl.setActivation(FootprintActivation(obj, activation));
      ctrl.observeObject(0.0, start.position(), start.yaw, true);
    }
    measure(start);
    report::ReplayFields fields(ctrl.grid(), ctrl.field());  // the field run, for the replay
    rq.onTick = [&](int, const ObjectSample& s) {
      ctrl.observeObject(s.t, s.position.head<2>(), s.heading());
      measure(Pose2(s.position.head<2>(), s.heading()));
      fields.add(ctrl.grid(), ctrl.field());
    };
    ArraySimulator<std::decay_t<decltype(ctrl)>, Engine> sim(ctrl, world, engine);
    const Stopwatch t0;
    RolloutResult result = sim.rollout(rq);
    wall = t0.seconds();
    const PoseOutcome o = poseOutcome(result.trajectory, goal, kAtGoal, symmetry);
    std::ostringstream c;
    c << std::fixed << std::setprecision(2) << args.policy
      << (footprint ? " + footprint activation" : "") << ": " << toString(result.status)
      << ", final error " << o.positionError * 1e3 << " mm = " << std::setprecision(4)
      << o.positionError / grid.spacing() << " spacings, heading " << std::setprecision(2)
      << o.headingError * kDegPerRad << " deg";
    caption = c.str();
    writeSvg(args.out + "/path.svg", ctrl, obj, result, goal, caption);
    const std::string replayPath = args.out + "/replay.html";
    if (report::saveReplay(replayPath, ctrl, obj, result, &fields, {caption, goal, {}, symmetry}))
      std::printf("wrote %s\n", replayPath.c_str());
    return result;
  };
  RolloutResult r;
  if (pose) {
    PoseController ctrl(
        grid, TwoPhase{}, Ellipse(ellipse),
        PoseFeedback(goal, posePolicy.maxSpeed, obj.footprintCircumradius(), posePolicy.law));
    r = run(ctrl, [&](const Pose2& p) { ctrl.field().measure(p); });
  } else if (!attractor) {
    FeedbackController ctrl(grid, TwoPhase{}, Ellipse(ellipse),
                            PositionFeedback(goal.position(), gain, kFeedbackMaxSpeed));
    r = run(ctrl, [&](const Pose2& p) { ctrl.field().measure(p.position()); });
  } else {
    Controller ctrl(grid, TwoPhase{}, Ellipse(ellipse),
                    Table::sample(grid, RadialAttractor(goal.position(), gain, gain)));
    r = run(ctrl, [](const Pose2&) {});
  }
  r.trajectory.saveCsv(args.out + "/trajectory.csv");

  const ObjectSample& last = r.trajectory.back();
  const PoseOutcome o = poseOutcome(r.trajectory, goal, kAtGoal, symmetry);
  const LastCycleErrors cycle = lastCycleErrors(r.trajectory, goal, ellipse.period, symmetry);
  std::printf("deltaarray translate: 8x8 hex array (spacing %.1f mm), 2-phase gait, %s%s, %s\n",
              grid.spacing() * 1e3, caption.substr(0, caption.find(':')).c_str(),
              args.defects ? ", z-defects" : "", Engine::kName);
  const std::string shapeName = args.polygon ? "polygon" : args.shape.value_or("cuboid");
  if (obj.shape == ObjectShape::kCuboid)
    std::printf("object: cuboid %.1f x %.1f x %.1f mm, %.3f kg (%.1f cells); seed %llu\n",
                obj.sizeX * 1e3, obj.sizeY * 1e3, obj.thickness * 1e3, obj.mass,
                obj.footprintArea() / grid.cellArea(), static_cast<unsigned long long>(args.seed));
  else
    std::printf("object: %s, %s, %.1f mm thick, %.3f kg (%.1f cells), symmetry %d; seed %llu\n",
                shapeName.c_str(), obj.footprintDescription().c_str(), obj.thickness * 1e3,
                obj.mass, obj.footprintArea() / grid.cellArea(), symmetry,
                static_cast<unsigned long long>(args.seed));
  std::printf("start (%.4f, %.4f) m, %.1f deg -> goal (%.4f, %.4f) m, %.1f deg; distance %.4f m\n",
              start.x, start.y, start.yaw * kDegPerRad, goal.x, goal.y, goal.yaw * kDegPerRad,
              (goal.position() - start.position()).norm());
  std::printf("status %s after %d of %d ticks (%.2f s simulated in %.2f s wall)%s%s\n",
              toString(r.status), r.ticksCompleted, args.ticks, last.t, wall,
              r.message.empty() ? "" : ": ", r.message.c_str());
  std::printf("final pose (%.4f, %.4f) m, %.2f deg; within 0.05 spacings and 1 deg from %.2f s\n",
              last.position.x(), last.position.y(), last.heading() * kDegPerRad,
              o.timeToGoal.value_or(kNaN));
  std::printf("final heading error %.3f deg\n", o.headingError * kDegPerRad);
  std::printf("final error %.4f m = %.3f delta spacings%s\n", o.positionError,
              o.positionError / grid.spacing(),
              r.ok() ? "" : " (rollout did not finish: not a valid result)");
  std::printf(
      "last gait cycle (%d samples): error mean %.4f, max %.4f spacings; heading error "
      "mean %.3f, max %.3f deg\n",
      cycle.samples, cycle.meanPosition / grid.spacing(), cycle.maxPosition / grid.spacing(),
      cycle.meanHeading * kDegPerRad, cycle.maxHeading * kDegPerRad);
  auto valid = [&](double v) { return r.ok() ? io::Json(v) : io::Json(nullptr); };
  io::Json summary;
  summary["engine"] = Engine::kName;
  summary["shape"] = shapeName;          // "cuboid", a benchmark name or "polygon"
  summary["symmetry_order"] = symmetry;  // 0: continuous (a disk)
  if (args.polygon) {
    // As given; the object's position (every pose above) is the outline's centroid.
    io::Json vertices = io::Json::array();
    const Polygon2& v = args.polygon->vertices();
    const Vec2& centroid = args.polygon->inputCentroid();
    for (Eigen::Index k = 0; k < v.cols(); ++k)
      vertices.push(std::vector<double>{v(0, k) + centroid.x(), v(1, k) + centroid.y()});
    summary["polygon_vertices_m"] = vertices;
    summary["polygon_centroid_m"] = std::vector<double>{centroid.x(), centroid.y()};
  }
  summary["policy"] = pose ? "pose_feedback" : attractor ? "radial_attractor" : "position_feedback";
  summary["footprint_activation"] = footprint;
  summary["hold"] = pose && posePolicy.law.hold.enabled;
  summary["gain_per_s"] = pose ? io::Json(nullptr) : io::Json(gain);
  summary["status"] = toString(r.status);
  summary["ticks"] = r.ticksCompleted;
  summary["tick_length_s"] = world.tickLength;
  summary["seed"] = args.seed;
  summary["start"] = std::vector<double>{start.x, start.y, start.yaw * kDegPerRad};
  summary["goal"] = std::vector<double>{goal.x, goal.y, goal.yaw * kDegPerRad};
  summary["final"] =
      std::vector<double>{last.position.x(), last.position.y(), last.heading() * kDegPerRad};
  summary["final_error_m"] = valid(o.positionError);
  summary["final_error_spacings"] = valid(o.positionError / grid.spacing());
  summary["final_yaw_error_deg"] = valid(o.headingError * kDegPerRad);
  summary["last_cycle_mean_error_spacings"] = valid(cycle.meanPosition / grid.spacing());
  summary["last_cycle_max_error_spacings"] = valid(cycle.maxPosition / grid.spacing());
  summary["last_cycle_mean_heading_deg"] = valid(cycle.meanHeading * kDegPerRad);
  summary["last_cycle_max_heading_deg"] = valid(cycle.maxHeading * kDegPerRad);
  summary["time_to_goal_s"] = r.ok() && o.timeToGoal ? io::Json(*o.timeToGoal) : io::Json(nullptr);
  summary["wall_s"] = wall;
  summary["interrupted"] = interruptRequested();  // Ctrl-C: a partial run
  summary.save(args.out + "/summary.json");
  std::printf("wrote %s: trajectory.csv, path.svg, replay.html, summary.json\n", args.out.c_str());
  return r.ok() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("translate", [&] {
    const Args args = parse(argc, argv);
    return withEngine(args.engine,
                      [&](auto tag) { return translate<typename decltype(tag)::Engine>(args); });
  });
}
