// deltaarray: simbody
// deltaarray-ctest: --quick --replay 0
/// @file
/// Gait-pattern study (paper Sec. IV-A, Figs. 3 and 4) in the Simbody simulator.
///
/// Fig. 3: a square of about nine cells crosses the 8x8 hex array in a uniform field with 2-,
/// 3- and 4-phase gaits in several directions (path, height, acceleration, attitude). Fig. 4:
/// the square's area is swept from 2 to 16 cells (vertical deviation, acceleration, roll,
/// pitch and yaw deviations, failures), and where each gait's metrics settle.
///
///   gait_comparison [--quick] [--out DIR] [--threads N]
///
/// Writes DIR/runs.csv (one line per rollout), DIR/fig3_gaits.svg, DIR/fig4_sizes.svg and
/// DIR/summary.json (every plotted number). --quick runs a reduced study (< 1 min).

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/report/task_replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/gait_episode.hpp>
#include <deltaarray/tasks/metric_table.hpp>
#include <deltaarray/tasks/statistics.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace {

using namespace deltaarray;
using Grid = HexGrid<8, 8>;

constexpr double kFieldSpeed = 0.05;  // m/s: fingertip speed at the top of the stroke
constexpr double kThickness = 0.01;   // m
constexpr double kDensity = 1000.0;   // kg/m^3 (a light plastic plate)
constexpr double kSkip = 0.5;         // s of settling excluded from the metrics
// The fastest gait's speed, m/s: each rollout starts half its travel behind the centre.
constexpr double kFastestGaitSpeed = 0.045;
constexpr double kFig3AreaCells = 9.0;  // Fig. 3's square: about nine cells of area

enum Study : int {
  kGaitStudy = 1,  // gaits x directions (Fig. 3)
  kSizeStudy = 2,  // gaits x sizes (Fig. 4)
};

struct Task {
  Study study = kGaitStudy;
  int phases = 2;
  double thetaDeg = 0.0;
  double areaCells = 9.0;
  int ticks = 80;
};

struct Outcome {
  Task task;
  RolloutResult result;
};

/// One rollout of @p task; with a @p replay path, its replay page there too.
template <typename Engine, typename Partition>
RolloutResult run(const Task& task, const std::string& replay) {
  const Grid grid(Grid::kDefaultSpacing);
  ArrayController ctrl(grid, Partition{}, Ellipse{}, UniformField{});
  const double side = std::sqrt(task.areaCells * grid.cellArea());
  const ObjectSpec obj =
      ObjectSpec::cuboid(side, side, kThickness, kDensity * side * side * kThickness);
  World world;
  world.object = obj;
  ArraySimulator<decltype(ctrl), Engine> sim(ctrl, world, typename Engine::Options{});
  // Start behind the centre so that the path crosses the middle of the array (the fastest
  // gait travels at about 45 mm/s: the object stays over the array).
  GaitEpisodeOptions episode;
  episode.ticks = task.ticks;
  episode.startOffset = 0.5 * kFastestGaitSpeed * task.ticks * sim.tickLength();
  episode.skipTime = kSkip;
  episode.fieldSpeed = kFieldSpeed;
  RolloutRequest rq = gaitEpisodeRequest(ctrl, task.thetaDeg * kPi / 180.0, episode);
  rq.recordFingertips = !replay.empty();
  const RolloutResult r = sim.rollout(rq);
  if (!replay.empty()) {
    char title[96];
    std::snprintf(title, sizeof title, "gait_comparison: %d-phase, %g deg, %g cells", task.phases,
                  task.thetaDeg, task.areaCells);
    if (report::saveReplay(replay, ctrl, obj, r, nullptr, {title}))
      std::printf("wrote %s\n", replay.c_str());
  }
  return r;
}

/// run() with the partition of @p task's gait (2, 3 or 4 phases).
template <typename Engine>
RolloutResult runGait(const Task& task, const std::string& replay) {
  switch (task.phases) {
    case 2:
      return run<Engine, TwoPhase>(task, replay);
    case 3:
      return run<Engine, ThreePhase>(task, replay);
    default:
      return run<Engine, FourPhase>(task, replay);
  }
}

// ---- aggregates --------------------------------------------------------------------------

const std::vector<MetricColumn>& kMetrics = objectMetricColumns();
constexpr std::size_t kFigureMetrics = 5;  // Fig. 4's panels: the table's first five
// Fig. 3's bars: these columns of kMetrics.
constexpr std::size_t kVerticalDeviationColumn = 0;  // max vertical deviation, mm
constexpr std::size_t kAccelerationColumn = 1;       // mean acceleration, m/s^2
// A size sweep has settled from the smallest area from which no larger one fails and Fig.
// 4's metrics stay within 25 % (or these absolute amounts) of the largest area's values.
constexpr double kSettledShare = 0.25;
const std::vector<double> kSettled = {0.3, 0.2, 3.0, 3.0, 3.0};  // mm, m/s^2, deg, deg, deg

/// The metric means of the rollouts of study @p study with @p phases (and area @p area > 0).
MetricMeans meansOf(const std::vector<Outcome>& outcomes, Study study, int phases,
                    double area = 0) {
  std::vector<std::optional<ObjectMetrics>> runs;
  for (const Outcome& o : outcomes)
    if (o.task.study == study && o.task.phases == phases && (area <= 0 || o.task.areaCells == area))
      runs.push_back(o.result.metrics);
  return metricMeans(kMetrics, runs);
}

// ---- the study ------------------------------------------------------------------------------

template <typename Engine>
int gaitComparison(const examples::Options& opt) {
  // A world the engine cannot represent is refused here, before anything runs (the tasks
  // differ only in the object's size).
  checkEngineAccepts<Engine>(World{}, Grid::kSize, typename Engine::Options{});
  const std::vector<int> gaits = {2, 3, 4};
  const std::vector<std::string> names = {"2-phase", "3-phase", "4-phase"};
  const auto directions =
      opt.quick ? std::vector<double>{0, 90} : std::vector<double>{0, 30, 60, 90, 120, 150};
  const auto areas = opt.quick ? std::vector<double>{2, 4, 8, 16}
                               : std::vector<double>{2, 3, 4, 5, 6, 8, 10, 12, 14, 16};
  const auto sizeDirections = opt.quick ? std::vector<double>{0} : std::vector<double>{0, 90};
  const int ticks = opt.quick ? 60 : 80;

  std::vector<Task> tasks;
  for (int g : gaits)
    for (double d : directions)
      tasks.push_back({kGaitStudy, g, d, kFig3AreaCells, ticks});
  for (int g : gaits)
    for (double a : areas)
      for (double d : sizeDirections)
        tasks.push_back({kSizeStudy, g, d, a, ticks});

  const Stopwatch t0;
  std::vector<Outcome> outcomes(tasks.size());
  const auto replay = report::checkedReplay(opt.replay, tasks.size());  // --replay N
  parallelFor(long(tasks.size()), {opt.threads}, [&](long i, unsigned) {
    const Task& t = tasks[std::size_t(i)];
    const std::string page = replay == unsigned(i) ? opt.out + "/replay.html" : "";
    outcomes[std::size_t(i)] = {t, runGait<Engine>(t, page)};
  });
  const double wall = t0.seconds();

  // Aggregates: per gait, means over the directions (Fig. 3) and per area (Fig. 4).
  std::vector<MetricMeans> perGait;
  std::vector<std::vector<MetricMeans>> perSize(gaits.size());
  std::vector<double> stableFrom;
  for (std::size_t g = 0; g < gaits.size(); ++g) {
    perGait.push_back(meansOf(outcomes, kGaitStudy, gaits[g]));
    for (double a : areas)
      perSize[g].push_back(meansOf(outcomes, kSizeStudy, gaits[g], a));
    stableFrom.push_back(sweepSettlesFrom(areas, perSize[g], kSettledShare, kSettled));
  }

  // runs.csv and summary.json: every rollout and every plotted number.
  io::Json summary;
  io::Json runs = io::Json::array();
  for (const Outcome& o : outcomes) {
    io::Json& run = runs.push(io::Json::object()).back();
    run["study"] = o.task.study == kGaitStudy ? "gaits" : "sizes";
    run["phases"] = o.task.phases;
    run["theta_deg"] = o.task.thetaDeg;
    run["area_cells"] = o.task.areaCells;
    run["status"] = toString(o.result.status);
    run["ticks"] = o.result.ticksCompleted;
    for (const MetricColumn& c : kMetrics)
      run[c.key] = c(o.result.metrics);  // null (an empty CSV field): no valid metric
    run["max_tilt_deg"] = maxTiltOf(o.result.trajectory) * 180.0 / kPi;
  }
  io::writeText(opt.out + "/runs.csv", io::recordsCsv(runs));
  summary["engine"] = Engine::kName;
  summary["quick"] = opt.quick;
  summary["ticks"] = ticks;
  summary["tick_length_s"] = World{}.tickLength;
  summary["field_speed_mps"] = kFieldSpeed;
  summary["skip_time_s"] = kSkip;
  summary["rollouts"] = outcomes.size();
  summary["wall_s"] = wall;
  summary["gaits"] = io::Json::object();  // (before "sizes")
  summary["sizes"]["area_cells"] = areas;
  for (std::size_t g = 0; g < gaits.size(); ++g) {
    io::Json& gait = summary["gaits"][std::to_string(gaits[g])];
    io::Json& size = summary["sizes"][std::to_string(gaits[g])];
    gait["failed"] = perGait[g].failed;
    size["stable_from_area_cells"] = stableFrom[g];
    size["failed"] = failedColumn(perSize[g]);
    for (std::size_t m = 0; m < kMetrics.size(); ++m) {
      gait[std::string("mean_") + kMetrics[m].key] = perGait[g].mean[m];
      size[kMetrics[m].key] = meanColumn(perSize[g], m);
    }
  }
  summary["runs"] = runs;
  summary["interrupted"] = interruptRequested();  // Ctrl-C: a partial run
  summary.save(opt.out + "/summary.json");

  // fig3_gaits.svg: paths, z(t), and mean acceleration / vertical deviation per gait.
  io::SvgWriter fig3(1500, 430);
  io::LinePlot paths("object paths (all directions)", "x (mm)", "y (mm)");
  io::LinePlot heights("object height, direction 0 deg", "t (s)", "z (mm)");
  io::BarPlot acc("mean acceleration", "m/s^2");
  io::BarPlot vdev("max vertical deviation", "mm");
  for (std::size_t g = 0; g < gaits.size(); ++g) {
    for (const Outcome& o : outcomes) {
      if (o.task.study != kGaitStudy || o.task.phases != gaits[g]) continue;
      const bool first = o.task.thetaDeg == 0.0;  // one legend entry per gait
      io::PlotSeries path{first ? names[g] : "", {}, {}, io::paletteColor(int(g)), false, false};
      io::PlotSeries z{names[g], {}, {}, io::paletteColor(int(g)), false, false};
      for (const ObjectSample& s : o.result.trajectory) {
        path.x.push_back(s.position.x() * 1e3);
        path.y.push_back(s.position.y() * 1e3);
        z.x.push_back(s.t);
        z.y.push_back(s.position.z() * 1e3);
      }
      paths.add(path);
      if (first) heights.add(z);
    }
    acc.add(names[g], perGait[g].mean[kAccelerationColumn], io::paletteColor(int(g)));
    vdev.add(names[g], perGait[g].mean[kVerticalDeviationColumn], io::paletteColor(int(g)));
  }
  paths.legendInside().draw(fig3, {0, 0, 380, 420});
  heights.legendInside().draw(fig3, {380, 0, 420, 420});
  acc.draw(fig3, {800, 0, 350, 420});
  vdev.draw(fig3, {1150, 0, 350, 420});
  fig3.save(opt.out + "/fig3_gaits.svg");

  // fig4_sizes.svg: Fig. 4's metrics against object area / cell area, one line per gait.
  io::SvgWriter fig4(1750, 395);
  for (std::size_t m = 0; m < kFigureMetrics; ++m) {
    io::LinePlot plot(kMetrics[m].title, "object area / cell area", kMetrics[m].unit);
    for (std::size_t g = 0; g < gaits.size(); ++g) {
      plot.add(
          {names[g], areas, meanColumn(perSize[g], m, true), io::paletteColor(int(g)), true, true});
    }
    plot.referenceX(8.0, "paper: 8x").yFromZero().legendInside();
    plot.draw(fig4, {350.0 * static_cast<double>(m), 0, 350, 370});
  }
  fig4.text(10, 388, "crosses above a panel: that gait tipped, fell or diverged at that size", 11);
  fig4.save(opt.out + "/fig4_sizes.svg");

  std::printf("gait_comparison%s: %zu rollouts in %.1f s wall on %u threads\n",
              opt.quick ? " --quick" : "", outcomes.size(), wall, opt.threads);
  for (std::size_t g = 0; g < gaits.size(); ++g) {  // (failures per size: summary.json)
    std::printf("%d-phase, Fig. 3 (9 cells, %zu directions): %d failed", gaits[g],
                directions.size(), perGait[g].failed);
    for (std::size_t m = 0; m < kMetrics.size(); ++m)
      std::printf(", %s %.3g %s", kMetrics[m].title, perGait[g].mean[m], kMetrics[m].unit);
    std::printf("; Fig. 4: settled from %.3g cells\n", stableFrom[g]);
  }
  std::printf("wrote %s/runs.csv, fig3_gaits.svg, fig4_sizes.svg, summary.json\n", opt.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("gait_comparison", [&] {
    examples::Options opt;
    opt.out = "out/gait_comparison";
    std::string engine = defaultEngine();
    examples::Cli cli("gait_comparison", "gait-pattern study (Sec. IV-A, Figs. 3 and 4)");
    cli.common(opt, examples::kOut | examples::kThreads | examples::kQuick | examples::kReplay)
        .choice("--engine", engine, engineNames(), "the physics engine");
    cli.parse(argc, argv);
    return withEngine(
        engine, [&](auto tag) { return gaitComparison<typename decltype(tag)::Engine>(opt); });
  });
}
