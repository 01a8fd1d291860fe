// deltaarray: simbody
/// @file
/// The main job (paper Sec. VI): an 8x8 hexagonal delta array carries a flat cuboid of about
/// nine cells in area from a start to a goal with a radial attractor field and a 2-phase
/// gait, simulated in Simbody. Prints the final error in metres and in delta spacings and
/// writes the object's path as CSV and as an SVG drawing over the array.
///
///   translate [--out DIR] [--seed N] [--ticks N] [--gain K] [--defects] [--feedback]
///             [--start X,Y] [--goal X,Y]
///
/// Start and goal are drawn from --seed unless given (metres, world frame). --defects adds
/// the paper's z-defects: base offsets uniform in (-d2/4, d2/4), drawn from the seed.
/// --feedback closes the loop on the measured object position instead (PositionFeedback:
/// a uniform field K (goal - p) every tick, capped at 0.05 m/s; K from --gain, default 3).

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/kinematics/kinematics.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/simbody/simbody.hpp>
#include <deltaarray/tasks/translation_task.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "common/cli.hpp"

namespace {

using namespace deltaarray;
using Grid = HexGrid<8, 8>;
using Table = GridTableField<Grid>;
using Controller = ArrayController<Grid, TwoPhase, Ellipse, Table>;
using FeedbackController = ArrayController<Grid, TwoPhase, Ellipse, PositionFeedback>;
constexpr double kFeedbackMaxSpeed = 0.05;  // m/s

struct Args {
  std::string out = "out/translate";
  std::uint64_t seed = 1;
  int ticks = 400;
  std::optional<double> gain;
  bool defects = false;
  bool feedback = false;
  bool footprint = false;
  double margin = 0.0;
  std::optional<Vec2> start, goal;
};

// The command line, through the examples' shared parser (common/cli.hpp).
Args parse(int argc, char** argv) {
  Args a;
  examples::Cli cli("translate", "the main job (Sec. VI): carry a cuboid from start to goal");
  unsigned ticks = static_cast<unsigned>(a.ticks);
  cli.out(a.out, "where trajectory.csv, path.svg and summary.json go")
      .integer<std::uint64_t>("--seed", a.seed, 0, std::numeric_limits<std::uint64_t>::max(), "N",
                              "seed of start, goal and z-defects")
      .integer("--ticks", ticks, 1u, 1000000u, "N", "controller ticks")
      .real("--gain", a.gain, 1e-3, 1e3, "1/s",
            "attractor or feedback gain K (default 2, with --feedback 3)")
      .flag("--defects", a.defects, "add the paper's z-defects, drawn from --seed")
      .flag("--feedback", a.feedback, "close the loop on the measured object position")
      .flag("--footprint", a.footprint,
            "footprint activation: only the deltas under the object move")
      .real("--margin", a.margin, -0.05, 0.05, "m", "footprint activation margin (default 0)")
      .point("--start", a.start, "m", "start, world frame (default: drawn from --seed)")
      .point("--goal", a.goal, "m", "goal, world frame (default: drawn from --seed)");
  cli.parse(argc, argv);
  a.ticks = static_cast<int>(ticks);
  return a;
}

// The path over the array: cells by phase group, the final field, start and end footprints,
// the path (a dot every second) and the goal.
template <typename Ctrl>
void writeSvg(const std::string& file, const Ctrl& ctrl, const ObjectSpec& obj,
              const RolloutResult& r, const Vec2& goal) {
  io::SvgCanvas svg = io::arrayCanvas(ctrl.grid(), 700.0, 0.01, 40.0);
  io::drawCells(svg, ctrl.grid(),
                [&](int i) { return ctrl.group(i) == 0 ? "#eef2f7" : "#e2e8f0"; });
  io::drawFieldArrows(svg, ctrl.grid(), ctrl.field());
  io::drawFootprint(svg, obj, r.trajectory.front(), "none", "#1f77b4", 1.0, "6,4");
  io::drawFootprint(svg, obj, r.trajectory.back(), "#2ca02c", "#2ca02c", 0.12);
  io::drawPath(svg, r.trajectory, "#111", 1.6, 20);
  io::drawCross(svg, goal);
  std::ostringstream caption;
  caption.precision(3);
  caption << "path (dots every 1 s), start (dashed blue), end (green), goal (red x); status "
          << toString(r.status);
  if (r.metrics && r.metrics->finalError)
    caption << ", final error " << *r.metrics->finalError * 1000
            << " mm = " << *r.metrics->finalErrorSpacings << " spacings";
  svg.textPx(Vec2(20, svg.height() - 18), caption.str(), 12);
  svg.save(file);
}

int translate(int argc, char** argv) {
  const Args args = parse(argc, argv);
  const Grid grid(Grid::kDefaultSpacing);
  const double side = std::sqrt(9.0 * grid.cellArea());
  const ObjectSpec obj = ObjectSpec::cuboid(side, side, 0.010, 0.10);
  if (args.start) checkOnArray(grid, *args.start, "translate", "--start");
  if (args.goal) checkOnArray(grid, *args.goal, "translate", "--goal");
  // The seed's task, drawn as the experiments draw theirs (start and goal at least two
  // spacings apart, the object over the array); --start and --goal override it.
  const TranslationTask task =
      sampleTasks(TaskRegion(grid, 0.5 * side + 0.005), 1, args.seed, 2.0 * grid.spacing())[0];
  const Vec2 start = args.start.value_or(task.start), goal = args.goal.value_or(task.goal);

  const EllipseParams ellipse{};  // d1 = 10 mm, d2 = 4 mm, period 0.5 s
  const double gain = args.gain.value_or(args.feedback ? 3.0 : 2.0);
  simbody::SceneOptions scene;
  if (args.defects)
    scene.baseZOffsets =
        drawBaseZOffsets(Grid::kSize, ellipse.d2, Rng::derive(args.seed, 1)).col(2);

  RolloutRequest rq;
  rq.start.position = start;
  rq.ticks = args.ticks;
  rq.metrics.goal = goal;
  rq.metrics.spacing = grid.spacing();
  // One controller per policy; they differ only in the field: the attractor's table, or the
  // feedback law, which measures the object after every tick.
  double wall = 0.0;
  auto run = [&](auto& ctrl, auto&& feedback) {
    if (args.footprint) {
      FootprintActivationOptions activation;
      activation.margin = args.margin;
      ctrl.setActivation(FootprintActivation(obj, activation));
      ctrl.observeObject(0.0, start, 0.0, true);
    }
    rq.onTick = [&](int, const ObjectSample& s) {
      ctrl.observeObject(s.t, s.position.head<2>(), s.heading());
      feedback(s);
    };
    simbody::ArraySimulator<std::decay_t<decltype(ctrl)>> sim(ctrl, obj, scene);
    const auto t0 = std::chrono::steady_clock::now();
    RolloutResult result = sim.rollout(rq);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    writeSvg(args.out + "/path.svg", ctrl, obj, result, goal);
    return result;
  };
  RolloutResult r;
  if (args.feedback) {
    FeedbackController ctrl(grid, TwoPhase{}, Ellipse(ellipse),
                            PositionFeedback(goal, gain, kFeedbackMaxSpeed));
    ctrl.field().measure(start);
    r = run(ctrl, [&](const ObjectSample& s) { ctrl.field().measure(s.position.head<2>()); });
  } else {
    Controller ctrl(grid, TwoPhase{}, Ellipse(ellipse),
                    Table::sample(grid, RadialAttractor(goal, gain, gain)));
    r = run(ctrl, [](const ObjectSample&) {});
  }

  {
    std::ofstream csv(args.out + "/trajectory.csv");
    r.trajectory.writeCsv(csv);
  }

  const ObjectSample& last = r.trajectory.back();
  const double err = (last.position.head<2>() - goal).norm();
  std::printf(
      "deltaarray translate: 8x8 hex array (spacing %.1f mm), 2-phase gait, %s k = %.2f "
      "1/s%s\n",
      grid.spacing() * 1e3,
      args.feedback ? "position feedback on the measured object," : "radial attractor", gain,
      args.defects ? ", z-defects" : "");
  std::printf("object: cuboid %.1f x %.1f x %.1f mm, %.3f kg (%.1f cells); seed %llu\n",
              obj.sizeX * 1e3, obj.sizeY * 1e3, obj.thickness * 1e3, obj.mass,
              obj.footprintArea() / grid.cellArea(), static_cast<unsigned long long>(args.seed));
  std::printf("start (%.4f, %.4f) m -> goal (%.4f, %.4f) m, distance %.4f m\n", start.x(),
              start.y(), goal.x(), goal.y(), (goal - start).norm());
  std::printf(
      "status %s after %d of %d ticks (%.2f s simulated in %.2f s wall, %.0fx real "
      "time)%s%s\n",
      toString(r.status), r.ticksCompleted, args.ticks, last.t, wall, last.t / wall,
      r.message.empty() ? "" : ": ", r.message.c_str());
  std::printf("final position (%.4f, %.4f) m\n", last.position.x(), last.position.y());
  std::printf("final error %.4f m = %.3f delta spacings%s\n", err, err / grid.spacing(),
              r.ok() ? "" : " (rollout did not finish: not a valid result)");
  io::Json summary;
  summary["policy"] = args.feedback ? "position_feedback" : "radial_attractor";
  summary["gain_per_s"] = gain;
  summary["status"] = toString(r.status);
  summary["ticks"] = r.ticksCompleted;
  summary["tick_length_s"] = scene.tickLength;
  summary["seed"] = static_cast<double>(args.seed);
  summary["start"] = std::vector<double>{start.x(), start.y()};
  summary["goal"] = std::vector<double>{goal.x(), goal.y()};
  summary["final"] = std::vector<double>{last.position.x(), last.position.y()};
  summary["final_error_m"] = r.ok() ? io::Json(err) : io::Json(nullptr);
  summary["final_error_spacings"] = r.ok() ? io::Json(err / grid.spacing()) : io::Json(nullptr);
  summary["wall_s"] = wall;
  summary.save(args.out + "/summary.json");
  std::printf("wrote %s/trajectory.csv, %s/path.svg, %s/summary.json\n", args.out.c_str(),
              args.out.c_str(), args.out.c_str());
  return r.ok() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("translate", [&] { return translate(argc, argv); });
}
