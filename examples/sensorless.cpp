// deltaarray: simbody
// deltaarray-ctest: --quick --threads 2
//
// Orienting parts without a camera (issue 30, item 3; a first version): the benchmark shapes
// (geometry/benchmark_shapes.hpp) on the squeeze field and on the universal feeder field of
// field/squeeze.hpp, open loop, every delta active (no footprint activation: nothing knows
// where the part is), against what geometry/squeeze.hpp predicts from the outline.
//
// Per shape and scene (`ideal`, and `defect`: the paper's z-defects, base offsets uniform in
// (-d2/4, d2/4), one draw for every shape), --starts random start poses (centroid within a
// quarter spacing of the array's centre, heading uniform):
// - squeeze: the shape's shortest squeeze plan (planSqueezes()), each squeeze about a line
//   through the array's centre (the first along world x; SqueezeField, --speed, a linear zone
//   one spacing wide) for --squeeze-time seconds, run as a FieldSchedule. For every benchmark
//   shape the plan is a single squeeze (docs/design.md, "Sensorless orienting"), so these are
//   also the single-squeeze runs: the measured rest heading (relative to the line, modulo the
//   squeeze function's period T) against the predicted stable ones (squeezeFunction());
//   summary: `measured_rest_deg`, `rest_error_deg_max` (the largest distance of a measured
//   rest from the nearest predicted stable one, modulo T), `plan_success_rate` (final heading
//   within 3 degrees of the plan's, modulo T), `position_spread_spacings` (rms distance of the
//   final positions from their mean), `settle_time_s` (mean time after which the heading stays
//   within 1 degree of its final value), `time_s` (the plan's duration).
// - universal (the shapes whose areal Fermat-Weber point is off the centroid: the semicircle
//   and the trapezium): the unit radial field to the array's centre at --speed (a linear core
//   of half a spacing) plus a uniform field along +x at 0.3 of it, for --squeeze-time seconds;
//   `universal_success_rate` (final heading within 3 degrees of universalRestPose()'s),
//   `universal_heading_error_deg_max`, `universal_position_error_spacings_max` (against the
//   predicted pose, first order in the uniform part), `universal_position_spread_spacings`.
// The disc is listed with its squeeze function undefined (the library's error message) and
// not run. Gait: the paper's (8 mm stroke, 4 mm lift, 0.5 s), two phases.
//
// Writes summary.json (`shapes` -> name -> the prediction, and per scene the measurement),
// rests.csv (a row per rollout: shape, scene and field as numbers, start, final pose, error, ok)
// and rest_<shape>_<scene>.svg (the histogram of measured rest headings modulo T, the bins of the
// predicted stable headings in red).
//
// --quick (ctest): the ideal scene, 2 starts per shape, 5 s per rollout.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/kinematics/defects.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Pose2;
using da::Vec2;

namespace {

using Grid = da::HexGrid8x8;
const da::Ellipse kGait({0.008, 0.004, 0.5});  // the paper's gait
constexpr double kUniformShare = 0.3;          // the universal field's uniform part / speed
constexpr double kSuccessDeg = 3.0;            // the success threshold
constexpr double kSettledDeg = 1.0;            // the settle time's band about the final heading
constexpr int kHistogramBins = 12;             // bins over one period T

enum Scene : int { kIdeal, kDefect };
const char* const kSceneNames[] = {"ideal", "defect"};

struct Setup {
  examples::Options opt;
  Grid grid;
  unsigned starts = 50;
  double squeezeTime = 40.0;  // s per squeeze (the slowest settle of a first run: 39 s)
  double speed = 0.03;        // m/s
  da::World ideal;
  da::World defects;
  const da::World& scene(Scene s) const { return s == kDefect ? defects : ideal; }
  unsigned ticks() const {
    return static_cast<unsigned>(std::lround(squeezeTime / ideal.tickLength));
  }
};

/// One rollout's measurement, headings in rad.
struct Rest {
  Pose2 start;
  Pose2 final;
  bool ok = false;
  std::string status;
  double settleTime = 0.0;  // s
};

/// The random start poses of one shape: centroid within a quarter spacing of @p centre,
/// heading uniform (the same for every scene and field).
std::vector<Pose2> startPoses(const Setup& x, int shapeIndex, const Vec2& centre) {
  da::Rng rng(da::Rng::derive(x.opt.seed, 100 + static_cast<std::uint64_t>(shapeIndex)));
  std::vector<Pose2> out;
  const double r = 0.25 * x.grid.spacing();
  for (unsigned k = 0; k < x.starts; ++k) {
    const double dx = rng.uniform(-r, r);
    const double dy = rng.uniform(-r, r);
    const double yaw = rng.uniform(-da::kPi, da::kPi);
    out.emplace_back(centre.x() + dx, centre.y() + dy, yaw);
  }
  return out;
}

/// The first time after which the heading stays within kSettledDeg of its final value, s.
double settleTime(const da::TranslationOutcome& o) {
  double t = 0.0;
  for (std::size_t k = 0; k < o.path.size(); ++k) {
    const double off = std::abs(da::wrapAngle(da::poseAt(o, k).yaw - o.finalYaw));
    if (off > kSettledDeg * da::kRadPerDeg)
      t = k + 1 < o.times.size() ? o.times[k + 1] : o.times[k];
  }
  return t;
}

/// Runs one field type's jobs (a job per start, the field @p fieldOf(k), its time set after
/// every tick) for @p ticks ticks in @p scene.
template <typename Engine, typename Field, typename FieldOf>
std::vector<Rest> runField(const Setup& x, const da::PlanarShape& shape, Scene s,
                           const std::vector<Pose2>& starts, FieldOf&& fieldOf, unsigned ticks,
                           const std::string& label) {
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Field>;
  const Controller prototype(x.grid, da::TwoPhase{}, kGait, fieldOf(0));
  da::World world = x.scene(s);
  world.object = da::ObjectSpec::shaped(shape);
  auto workers =
      da::RolloutWorkers<Controller, da::ArraySimulator<Controller, Engine>>::withEngineArgs(
          x.opt.threads, prototype, world, Engine::Options::poseControl());
  std::vector<da::TranslationJob<Field>> jobs(starts.size());
  for (std::size_t k = 0; k < starts.size(); ++k) {
    jobs[k].start = starts[k].position();
    jobs[k].startYaw = starts[k].yaw;
    jobs[k].field = fieldOf(k);
    if constexpr (std::is_same_v<Field, da::FieldSchedule<da::SqueezeField>>)
      jobs[k].feedback = [](const da::ObjectSample& sample, Field& f) { f.setTime(sample.t); };
  }
  da::ProgressReporter progress(label, static_cast<long>(jobs.size()));
  const auto out =
      examples::runTranslations(workers, jobs, {static_cast<int>(ticks), true}, &progress);
  std::vector<Rest> rests;
  for (std::size_t k = 0; k < out.size(); ++k) {
    Rest r;
    r.start = starts[k];
    r.final = Pose2(out[k].final.x(), out[k].final.y(), out[k].finalYaw);
    r.ok = out[k].ok();
    r.status = out[k].statusName();
    r.settleTime = settleTime(out[k]);
    rests.push_back(r);
  }
  return rests;
}

/// @p angle reduced to [0, @p period).
double reduced(double angle, double period) {
  return angle - period * std::floor(angle / period);
}

/// The distance of @p angle from the nearest of @p stable, modulo @p period, rad.
double nearestError(double angle, const std::vector<double>& stable, double period) {
  double best = da::kPi;
  for (const double s : stable)
    best = std::min(best, std::abs(da::wrapAngle(angle - s, period)));
  return best;
}

/// rms distance of the final positions from their mean, m.
double positionSpread(const std::vector<Rest>& rests) {
  Vec2 mean = Vec2::Zero();
  for (const Rest& r : rests)
    mean += r.final.position();
  mean /= static_cast<double>(rests.size());
  double sum = 0.0;
  for (const Rest& r : rests)
    sum += (r.final.position() - mean).squaredNorm();
  return std::sqrt(sum / static_cast<double>(rests.size()));
}

/// The histogram of @p rests' headings modulo the period, the predicted stable bins in red.
void saveHistogram(const std::string& file, const std::string& title,
                   const std::vector<Rest>& rests, const da::SqueezeFunction& f, double line) {
  const double binDeg = f.period * da::kDegPerRad / kHistogramBins;
  std::vector<double> counts(kHistogramBins, 0.0);
  for (const Rest& r : rests) {
    const int bin =
        static_cast<int>(reduced(r.final.yaw - line, f.period) / f.period * kHistogramBins);
    counts[static_cast<std::size_t>(std::clamp(bin, 0, kHistogramBins - 1))] += 1.0;
  }
  da::io::BarPlot plot(title, "rollouts");
  for (int b = 0; b < kHistogramBins; ++b) {
    bool predicted = false;
    for (const double s : f.stable) {
      const int bin = static_cast<int>(reduced(s, f.period) / f.period * kHistogramBins);
      predicted = predicted || std::clamp(bin, 0, kHistogramBins - 1) == b;
    }
    char label[48];
    std::snprintf(label, sizeof label, "%.0f-%.0f", b * binDeg, (b + 1) * binDeg);
    plot.add(label, counts[static_cast<std::size_t>(b)], predicted ? "#d62728" : "");
  }
  constexpr double kWidth = 900.0;
  constexpr double kHeight = 300.0;
  da::io::SvgWriter svg(kWidth, kHeight);
  plot.draw(svg, {0, 0, kWidth, kHeight});
  svg.save(file);
}

/// The squeeze runs of one shape in one scene, with their summary entry and CSV rows.
template <typename Engine>
da::io::Json squeezeScene(const Setup& x, const std::string& name, const da::PlanarShape& shape,
                          const da::SqueezeFunction& f, const da::SqueezePlan& plan, Scene s,
                          int shapeIndex, const std::vector<Pose2>& starts,
                          da::io::CsvWriter& csv) {
  const Vec2 centre = x.grid.bounds().center();
  const double zone = x.grid.spacing();
  auto fieldOf = [&](std::size_t) {
    return da::squeezeSchedule(plan.angles, x.squeezeTime, centre, x.speed, zone);
  };
  const unsigned ticks = x.ticks() * static_cast<unsigned>(plan.angles.size());
  const std::vector<Rest> rests = runField<Engine, da::FieldSchedule<da::SqueezeField>>(
      x, shape, s, starts, fieldOf, ticks, name + " squeeze (" + kSceneNames[s] + ")");
  da::io::Json measured = da::io::Json::array();
  double worst = 0.0;
  double settle = 0.0;
  int succeeded = 0;
  int ran = 0;
  for (std::size_t k = 0; k < rests.size(); ++k) {
    const Rest& r = rests[k];
    // Rest headings relative to the last squeeze's line, as squeezeFunction() gives them.
    const double rest = reduced(r.final.yaw - plan.angles.back(), f.period);
    const double error = nearestError(r.final.yaw - plan.angles.back(), f.stable, f.period);
    const double planError = std::abs(da::wrapAngle(r.final.yaw - plan.finalHeading, f.period));
    const bool success = r.ok && planError <= kSuccessDeg * da::kRadPerDeg;
    measured.push(rest * da::kDegPerRad);
    if (r.ok) {
      ++ran;
      worst = std::max(worst, error);
      settle += r.settleTime;
    }
    succeeded += success ? 1 : 0;
    csv.row({static_cast<double>(shapeIndex), static_cast<double>(s), 0.0, static_cast<double>(k),
             r.start.x, r.start.y, r.start.yaw * da::kDegPerRad, r.final.x, r.final.y,
             r.final.yaw * da::kDegPerRad, error * da::kDegPerRad, r.settleTime, r.ok ? 1.0 : 0.0});
  }
  saveHistogram(x.opt.out + "/rest_" + name + "_" + kSceneNames[s] + ".svg",
                name + ", " + kSceneNames[s] + ": measured rest heading mod " +
                    std::to_string(static_cast<int>(std::lround(f.period * da::kDegPerRad))) +
                    " deg (predicted stable bin in red)",
                rests, f, plan.angles.back());
  da::io::Json j;
  j["measured_rest_deg"] = measured;
  j["rest_error_deg_max"] = worst * da::kDegPerRad;
  j["plan_success_rate"] = static_cast<double>(succeeded) / static_cast<double>(rests.size());
  j["position_spread_spacings"] = positionSpread(rests) / x.grid.spacing();
  j["settle_time_s"] = ran > 0 ? settle / ran : 0.0;
  j["time_s"] = x.squeezeTime * static_cast<double>(plan.angles.size());
  j["ran"] = ran;
  std::printf(
      "%-13s %-6s squeeze: success %d/%zu, rest error max %.2f deg, spread %.3f "
      "spacings, settle %.1f s\n",
      name.c_str(), kSceneNames[s], succeeded, rests.size(), worst * da::kDegPerRad,
      positionSpread(rests) / x.grid.spacing(), ran > 0 ? settle / ran : 0.0);
  return j;
}

/// The universal field's runs of one shape in one scene.
template <typename Engine>
da::io::Json universalScene(const Setup& x, const std::string& name, const da::PlanarShape& shape,
                            const da::UniversalRestPose& predicted, Scene s, int shapeIndex,
                            const std::vector<Pose2>& starts, da::io::CsvWriter& csv) {
  const Vec2 centre = x.grid.bounds().center();
  auto fieldOf = [&](std::size_t) {
    return da::universalField(centre, x.speed, Vec2(kUniformShare * x.speed, 0.0),
                              0.5 * x.grid.spacing());
  };
  const std::vector<Rest> rests = runField<Engine, da::UniversalField>(
      x, shape, s, starts, fieldOf, x.ticks(), name + " universal (" + kSceneNames[s] + ")");
  int succeeded = 0;
  double worstHeading = 0.0;
  double worstPosition = 0.0;
  for (std::size_t k = 0; k < rests.size(); ++k) {
    const Rest& r = rests[k];
    const double heading = std::abs(da::wrapAngle(r.final.yaw - predicted.pose.yaw));
    const double position = (r.final.position() - predicted.pose.position()).norm();
    if (r.ok) {
      worstHeading = std::max(worstHeading, heading);
      worstPosition = std::max(worstPosition, position);
    }
    succeeded += r.ok && heading <= kSuccessDeg * da::kRadPerDeg ? 1 : 0;
    csv.row({static_cast<double>(shapeIndex), static_cast<double>(s), 1.0, static_cast<double>(k),
             r.start.x, r.start.y, r.start.yaw * da::kDegPerRad, r.final.x, r.final.y,
             r.final.yaw * da::kDegPerRad, heading * da::kDegPerRad, r.settleTime,
             r.ok ? 1.0 : 0.0});
  }
  da::io::Json j;
  j["universal_success_rate"] = static_cast<double>(succeeded) / static_cast<double>(rests.size());
  j["universal_heading_error_deg_max"] = worstHeading * da::kDegPerRad;
  j["universal_position_error_spacings_max"] = worstPosition / x.grid.spacing();
  j["universal_position_spread_spacings"] = positionSpread(rests) / x.grid.spacing();
  std::printf("%-13s %-6s universal: success %d/%zu, heading error max %.2f deg\n", name.c_str(),
              kSceneNames[s], succeeded, rests.size(), worstHeading * da::kDegPerRad);
  return j;
}

template <typename Engine>
int exampleMain(Setup x) {
  const da::Stopwatch wallStart;
  if (x.opt.quick) {
    x.starts = 2;
    x.squeezeTime = 5.0;
  }
  x.defects.baseZOffsets =
      da::drawBaseZOffsets(Grid::kSize, kGait.lift(), da::Rng::derive(x.opt.seed, 1000)).col(2);
  std::vector<Scene> scenes = {kIdeal, kDefect};
  if (x.opt.quick) scenes = {kIdeal};
  const Vec2 centre = x.grid.bounds().center();
  // shape: its index in benchmarkShapeNames(); scene: 0 ideal, 1 defect; field: 0 squeeze,
  // 1 universal; ok: the rollout ran to its end (1) or not (0).
  da::io::CsvWriter csv({"shape", "scene", "field", "start", "start_x", "start_y", "start_yaw_deg",
                         "final_x", "final_y", "final_yaw_deg", "error_deg", "settle_time_s",
                         "ok"});
  da::io::Json shapes;
  int shapeIndex = 0;
  for (const char* name : da::benchmarkShapeNames()) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    da::io::Json entry;
    entry["symmetry_order"] = shape.symmetryOrder();
    std::string undefined;
    try {
      da::squeezeFunction(shape);
    } catch (const da::invalid_argument& e) {
      undefined = e.what();
    }
    if (!undefined.empty()) {
      entry["squeeze_function"] = undefined;
      shapes[name] = entry;
      ++shapeIndex;
      continue;
    }
    const da::SqueezeFunction f = da::squeezeFunction(shape);
    const da::SqueezePlan plan = da::planSqueezes(f);
    da::io::Json stable = da::io::Json::array();
    da::io::Json unstable = da::io::Json::array();
    da::io::Json angles = da::io::Json::array();
    for (const double s : f.stable)
      stable.push(reduced(s, f.period) * da::kDegPerRad);
    for (const double u : f.unstable)
      unstable.push(u * da::kDegPerRad);
    for (const double a : plan.angles)
      angles.push(a * da::kDegPerRad);
    entry["period_deg"] = f.period * da::kDegPerRad;
    entry["predicted_rest_deg"] = stable;
    entry["predicted_unstable_deg"] = unstable;
    entry["plan"] = angles;
    entry["plan_final_heading_deg"] = plan.finalHeading * da::kDegPerRad;
    const std::vector<Pose2> starts = startPoses(x, shapeIndex, centre);
    bool universal = true;
    da::UniversalRestPose predicted;
    try {
      predicted = da::universalRestPose(shape, centre, Vec2(1.0, 0.0));
    } catch (const da::invalid_argument& e) {
      universal = false;
      entry["universal"] = e.what();
    }
    if (universal) {
      entry["universal_predicted_pose"] = da::io::Json(std::vector<double>{
          predicted.pose.x, predicted.pose.y, predicted.pose.yaw * da::kDegPerRad});
      entry["fermat_weber_lever_m"] = predicted.lever;
    }
    for (const Scene s : scenes) {
      da::io::Json scene =
          squeezeScene<Engine>(x, name, shape, f, plan, s, shapeIndex, starts, csv);
      if (universal) {
        const da::io::Json u =
            universalScene<Engine>(x, name, shape, predicted, s, shapeIndex, starts, csv);
        for (const auto& [key, value] : u.members())
          scene[key] = value;
      }
      entry[kSceneNames[s]] = scene;
    }
    shapes[name] = entry;
    ++shapeIndex;
  }
  da::io::Json summary;
  summary["engine"] = Engine::kName;
  summary["seed"] = x.opt.seed;
  summary["quick"] = x.opt.quick;
  summary["starts"] = x.starts;
  summary["squeeze_time_s"] = x.squeezeTime;
  summary["speed_m_per_s"] = x.speed;
  summary["linear_zone_m"] = x.grid.spacing();
  summary["universal_uniform_m_per_s"] = kUniformShare * x.speed;
  summary["gait_lift_m"] = kGait.lift();
  summary["footprint_activation"] = false;
  summary["shapes"] = shapes;
  summary["wall_seconds"] = wallStart.seconds();
  summary["threads"] = x.opt.threads;
  summary["interrupted"] = da::interruptRequested();
  csv.save(x.opt.out + "/rests.csv");
  summary.save(x.opt.out + "/summary.json");
  std::printf("wrote %s in %.0f s on %u threads\n", x.opt.out.c_str(), wallStart.seconds(),
              x.opt.threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("sensorless", [&] {
    Setup x;
    std::string engine = da::defaultEngine();
    x.opt.out = "out/sensorless";
    examples::Cli cli("sensorless",
                      "orienting parts without a camera: squeeze and universal fields (issue 30)");
    cli.common(x.opt, examples::kAllCommon)
        .choice("--engine", engine, da::engineNames(), "the physics engine")
        .integer("--starts", x.starts, 1u, 10000u, "N", "random start poses per shape")
        .real("--squeeze-time", x.squeezeTime, 0.5, 600.0, "s", "duration of each squeeze")
        .real("--speed", x.speed, 0.001, 0.1, "m/s", "the fields' speed");
    cli.parse(argc, argv);
    return da::withEngine(engine,
                          [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(x); });
  });
}
