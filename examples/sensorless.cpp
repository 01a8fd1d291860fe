// deltaarray: simbody
// deltaarray-ctest: --quick --threads 2
//
// Orienting parts without a camera (issue 30, item 3): the benchmark shapes
// (geometry/benchmark_shapes.hpp) on the squeeze field and on the universal feeder field of
// field/squeeze.hpp, open loop, every delta active (no footprint activation: nothing knows
// where the part is), against what geometry/squeeze.hpp predicts from the outline.
//
// Per shape and scene (`ideal`, and `defect`: the paper's z-defects, base offsets uniform in
// (-d2/4, d2/4), one draw for every shape), --starts random start poses (centroid within a
// quarter spacing of the array's centre, heading uniform):
// - squeeze: the shape's shortest squeeze plan (planSqueezes()), each squeeze about a line
//   through the array's centre (the first along world x; SqueezeField, --speed, a linear zone
//   --zone spacings wide) for --squeeze-time seconds, run as a FieldSchedule. For every
//   benchmark shape the plan is a single squeeze (docs/design.md, "Sensorless orienting"), so
//   these are also the single-squeeze runs: the measured rest heading (relative to the line,
//   modulo the squeeze function's period T) against the predicted stable ones
//   (squeezeFunction()); summary: `measured_rest_deg`, `rest_error_deg_max` (the largest
//   distance of a measured rest from the nearest predicted stable one, modulo T),
//   `rest_match_rate` (rests within 5 degrees of a predicted stable one),
//   `unstable_rest_rate` (within 5 degrees of a predicted unstable one), `plan_success_rate`
//   (final heading within 3 degrees of the plan's, modulo T), `position_spread_spacings` (rms
//   distance of the final positions from their mean), `settle_time_s` (mean time after which
//   the heading stays within 1 degree of its rest), `time_s` (mean time the rollouts ran:
//   until the rest rule ended them, or the plan's duration, `time_limit_s`).
// - universal (the shapes whose areal Fermat-Weber point is off the centroid: the semicircle
//   and the trapezium): the unit radial field to the array's centre at --speed (a linear core
//   of half a spacing) plus a uniform field along +x at 0.3 of it, for at most
//   --squeeze-time seconds; `universal_success_rate` (rest heading within 3 degrees of
//   universalRestPose()'s), `universal_heading_error_deg_max`,
//   `universal_position_error_spacings_max` (against the predicted pose, first order in the
//   uniform part), `universal_position_spread_spacings`, `universal_time_s`.
// The rest pose of a rollout is its mean pose over its last gait cycle (the part rocks with the
// gait); the rest rule (restRule()) ends a rollout once the cycle means have stayed within
// 0.25 degrees and 0.02 spacings for 5 s. The disc is listed with its squeeze function undefined
// (the library's error message) and not run. Gait: the paper's (8 mm stroke, 4 mm lift, 0.5 s),
// two phases.
//
// Writes summary.json (`shapes` -> name -> the prediction, and per scene the measurement),
// rests.csv (a row per rollout: shape, scene and field as numbers, start, rest pose, error,
// settle and end times, ok) and rest_<shape>_<scene>.svg (the histogram of measured rest
// headings modulo T, the bins of the predicted stable headings in red).
//
// --diagnose: instead, the instrumented cases of diagnose() (cases.json lists them), each
// changing one variable against a base case (linear zone, speed, gait phases, z-defects,
// footprint activation, time, the part's size; the universal field's share and time; a still
// field and a small uniform one for the gait's own rotation), --starts each; writes cases.csv
// (a row per rollout: rest heading, its distance from the predicted stable and unstable rests,
// how far it turned, the contacts under the part and on its edges and their torques), and for
// the traced cases trace.csv (every tick: heading, turn rate, the engine's per-contact torques
// about the centroid split into underside and edge contacts, the predicted torques),
// contacts.csv (every loaded contact: where on the part, its force, its delta's field) and
// torque_bins.csv (by heading: the mean measured turn rate against the ideal prediction and
// against the field at the loaded contacts, sum of N_i r_i x V_i). --case N runs one case.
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
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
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
constexpr double kMatchDeg = 5.0;              // the rest-match threshold
constexpr double kSettledDeg = 1.0;            // the settle time's band about the final heading
constexpr double kModeHalfWidthDeg = 2.5;      // the most common rest: a 5-degree window
constexpr int kHistogramBins = 12;             // bins over one period T

enum Scene : int { kIdeal, kDefect };
const char* const kSceneNames[] = {"ideal", "defect"};

struct Setup {
  examples::Options opt;
  Grid grid;
  unsigned starts = 50;
  double squeezeTime = 40.0;            // s per squeeze (the slowest settle of a first run: 39 s)
  double speed = 0.03;                  // m/s
  double zoneSpacings = 1.0;            // the squeeze's linear zone, spacings
  bool diagnose = false;                // run the instrumented cases instead (diagnose())
  std::vector<unsigned> diagnoseCases;  // which (empty: all)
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
  double endTime = 0.0;     // s: when the rollout ended (the rest rule, or its last tick)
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

/// Sums a gait cycle's poses into their mean (the part rocks with the gait: at rest on the
/// squeeze, the triangle by about 1.5 deg and 4.8 mm across the line within each cycle, so
/// single samples are no rest pose).
class CycleMean {
 public:
  void add(const Pose2& p) {
    if (n_ == 0) reference_ = p.yaw;
    sum_ += Eigen::Vector3d(p.x, p.y, da::wrapAngle(p.yaw - reference_));
    ++n_;
  }
  bool empty() const { return n_ == 0; }
  /// The mean, and a new cycle begins.
  Pose2 take() {
    const Eigen::Vector3d m = sum_ / static_cast<double>(std::max(n_, 1));
    sum_.setZero();
    n_ = 0;
    return Pose2(m.x(), m.y(), da::wrapAngle(reference_ + m.z()));
  }

 private:
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  double reference_ = 0.0;
  int n_ = 0;
};

/// Whether @p t (s) ends a gait cycle (a whole number of periods after 0, within 1e-6 s).
bool endsCycle(double t) {
  const double cycles = t / kGait.period();
  return t > 0.0 && std::abs(cycles - std::round(cycles)) * kGait.period() < 1e-6;
}

/// The mean pose over each whole gait cycle of @p o's path, and when each ended (s).
std::vector<std::pair<double, Pose2>> cycleMeans(const da::TranslationOutcome& o) {
  std::vector<std::pair<double, Pose2>> out;
  CycleMean mean;
  for (std::size_t k = 1; k < o.path.size(); ++k) {
    mean.add(da::poseAt(o, k));
    if (endsCycle(o.times[k])) out.emplace_back(o.times[k], mean.take());
  }
  return out;
}

/// The rest pose of @p o: the mean over its last whole gait cycle (its last sample if it
/// has none).
Pose2 restPose(const da::TranslationOutcome& o) {
  const auto means = cycleMeans(o);
  if (means.empty()) return Pose2(o.final, o.finalYaw);
  return means.back().second;
}

/// The first time after which the cycle means of the heading stay within kSettledDeg of the
/// rest heading, s.
double settleTime(const da::TranslationOutcome& o) {
  const auto means = cycleMeans(o);
  if (means.empty()) return 0.0;
  const double rest = means.back().second.yaw;
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < means.size(); ++k) {
    const double off = std::abs(da::wrapAngle(means[k].second.yaw - rest));
    if (off > kSettledDeg * da::kRadPerDeg) t = means[k + 1].first;
  }
  return t;
}

/// The rest rule (a rollout ends early once the part is at rest): at the end of a gait cycle
/// from @p notBefore on (s; the last squeeze's start plus kRestWindowS), the mean poses of the
/// last kRestWindowS / period cycles (ten) and of the cycle before them all lie within
/// kRestHeadingDeg and kRestPositionSpacings of the latest cycle's: turn and drift rates
/// below 0.05 deg/s and 0.004 spacings/s for 5 s. The status is then `stopped` with the
/// message kAtRest, which counts as a finished rollout.
constexpr double kRestWindowS = 5.0;
constexpr double kRestHeadingDeg = 0.25;
constexpr double kRestPositionSpacings = 0.02;
constexpr const char* kAtRest = "at rest";

std::function<std::optional<std::string>(const da::ObjectSample&)> restRule(const Setup& x,
                                                                            double notBefore) {
  const auto window = static_cast<std::size_t>(std::lround(kRestWindowS / kGait.period())) + 1;
  const double headingBound = kRestHeadingDeg * da::kRadPerDeg;
  const double positionBound = kRestPositionSpacings * x.grid.spacing();
  std::vector<Pose2> ring(window);
  std::size_t next = 0;
  std::size_t count = 0;
  CycleMean mean;
  return [=](const da::ObjectSample& s) mutable -> std::optional<std::string> {
    mean.add(Pose2(s.position.head<2>(), s.heading()));
    if (!endsCycle(s.t)) return std::nullopt;
    const Pose2 now = mean.take();
    ring[next] = now;
    next = (next + 1) % window;
    count = std::min(count + 1, window);
    if (s.t < notBefore - 1e-9 || count < window) return std::nullopt;
    for (const Pose2& q : ring) {
      if (std::abs(da::wrapAngle(q.yaw - now.yaw)) > headingBound) return std::nullopt;
      if ((q.position() - now.position()).norm() > positionBound) return std::nullopt;
    }
    return std::string(kAtRest);
  };
}

/// How runField() runs its jobs.
struct RunOptions {
  bool keepRecord = false;  ///< keep each rollout's trajectory and fingertip record
  /// Footprint activation (the part's pose known: not sensorless; a diagnostic that parks the
  /// deltas off the part, so none pushes its edges).
  bool footprint = false;
  double restAfter = -1.0;  ///< s: the rest rule's notBefore (< 0: run every tick)
  Scene scene = kIdeal;
};

/// Whether outcome @p o is a result: it ran every tick, or the rest rule ended it.
bool finished(const da::TranslationOutcome& o) {
  return o.ok() || (o.ran && o.status == da::RolloutStatus::kStopped && o.message == kAtRest);
}

/// Runs one field type's jobs (a job per start, the field @p fieldOf(k); a FieldSchedule has
/// its time set after every tick) for at most @p ticks ticks, gait phases @p Partition.
template <typename Engine, typename Field, typename Partition = da::TwoPhase, typename FieldOf>
std::vector<da::TranslationOutcome> runOutcomes(const Setup& x, const da::PlanarShape& shape,
                                                const RunOptions& ro,
                                                const std::vector<Pose2>& starts, FieldOf&& fieldOf,
                                                unsigned ticks, const std::string& label) {
  using Controller = da::ArrayController<Grid, Partition, da::Ellipse, Field>;
  da::World world = x.scene(ro.scene);
  world.object = da::ObjectSpec::shaped(shape);
  Controller prototype(x.grid, Partition{}, kGait, fieldOf(0));
  if (ro.footprint) prototype.setActivation(da::FootprintActivation(world.object));
  auto workers =
      da::RolloutWorkers<Controller, da::ArraySimulator<Controller, Engine>>::withEngineArgs(
          x.opt.threads, prototype, world, Engine::Options::poseControl());
  std::vector<da::TranslationJob<Field>> jobs(starts.size());
  for (std::size_t k = 0; k < starts.size(); ++k) {
    jobs[k].start = starts[k].position();
    jobs[k].startYaw = starts[k].yaw;
    jobs[k].field = fieldOf(k);
    jobs[k].keepRecord = ro.keepRecord;
    if constexpr (std::is_same_v<Field, da::FieldSchedule<da::SqueezeField>>)
      jobs[k].feedback = [](const da::ObjectSample& sample, Field& f) { f.setTime(sample.t); };
    if (ro.restAfter >= 0.0) jobs[k].stopWhen = restRule(x, ro.restAfter);
  }
  da::ProgressReporter progress(label, static_cast<long>(jobs.size()));
  return examples::runTranslations(workers, jobs, {static_cast<int>(ticks), true}, &progress);
}

/// runOutcomes(), each outcome reduced to its Rest.
template <typename Engine, typename Field, typename FieldOf>
std::vector<Rest> runField(const Setup& x, const da::PlanarShape& shape, const RunOptions& ro,
                           const std::vector<Pose2>& starts, FieldOf&& fieldOf, unsigned ticks,
                           const std::string& label) {
  const auto out = runOutcomes<Engine, Field>(x, shape, ro, starts, fieldOf, ticks, label);
  std::vector<Rest> rests;
  for (std::size_t k = 0; k < out.size(); ++k) {
    Rest r;
    r.start = starts[k];
    r.final = restPose(out[k]);
    r.ok = finished(out[k]);
    r.status = out[k].statusName();
    r.settleTime = settleTime(out[k]);
    r.endTime = out[k].times.empty() ? 0.0 : out[k].times.back();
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

/// The most common rest of @p rests (headings rad, modulo @p period): the mean of the largest
/// set of them within kModeHalfWidthDeg of one of them (modulo the period), and that set's
/// share of all; @p mode in [0, period).
void restMode(const std::vector<double>& rests, double period, double& mode, double& share) {
  const double half = kModeHalfWidthDeg * da::kRadPerDeg;
  std::size_t best = 0;
  mode = 0.0;
  for (const double r : rests) {
    std::size_t n = 0;
    double offset = 0.0;
    for (const double q : rests) {
      const double d = da::wrapAngle(q - r, period);
      if (std::abs(d) <= half) {
        ++n;
        offset += d;
      }
    }
    if (n > best) {
      best = n;
      mode = reduced(r + offset / static_cast<double>(n), period);
    }
  }
  share = rests.empty() ? 0.0 : static_cast<double>(best) / static_cast<double>(rests.size());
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
  const double zone = x.zoneSpacings * x.grid.spacing();
  auto fieldOf = [&](std::size_t) {
    return da::squeezeSchedule(plan.angles, x.squeezeTime, centre, x.speed, zone);
  };
  const unsigned ticks = x.ticks() * static_cast<unsigned>(plan.angles.size());
  RunOptions ro;
  ro.scene = s;
  ro.restAfter = x.squeezeTime * static_cast<double>(plan.angles.size() - 1) + kRestWindowS;
  const std::vector<Rest> rests = runField<Engine, da::FieldSchedule<da::SqueezeField>>(
      x, shape, ro, starts, fieldOf, ticks, name + " squeeze (" + kSceneNames[s] + ")");
  da::io::Json measured = da::io::Json::array();
  std::vector<double> restHeadings;
  double worst = 0.0;
  double settle = 0.0;
  double ended = 0.0;
  int succeeded = 0;
  int ran = 0;
  int nearStable = 0;
  int nearUnstable = 0;
  for (std::size_t k = 0; k < rests.size(); ++k) {
    const Rest& r = rests[k];
    // Rest headings relative to the last squeeze's line, as squeezeFunction() gives them.
    const double rest = reduced(r.final.yaw - plan.angles.back(), f.period);
    const double error = nearestError(r.final.yaw - plan.angles.back(), f.stable, f.period);
    const double planError = std::abs(da::wrapAngle(r.final.yaw - plan.finalHeading, f.period));
    const bool success = r.ok && planError <= kSuccessDeg * da::kRadPerDeg;
    measured.push(rest * da::kDegPerRad);
    const double offUnstable = nearestError(r.final.yaw - plan.angles.back(), f.unstable, f.period);
    if (r.ok) {
      ++ran;
      restHeadings.push_back(rest);
      worst = std::max(worst, error);
      settle += r.settleTime;
      ended += r.endTime;
      nearStable += error <= kMatchDeg * da::kRadPerDeg ? 1 : 0;
      nearUnstable += offUnstable <= kMatchDeg * da::kRadPerDeg ? 1 : 0;
    }
    succeeded += success ? 1 : 0;
    csv.row({static_cast<double>(shapeIndex), static_cast<double>(s), 0.0, static_cast<double>(k),
             r.start.x, r.start.y, r.start.yaw * da::kDegPerRad, r.final.x, r.final.y,
             r.final.yaw * da::kDegPerRad, error * da::kDegPerRad, r.settleTime, r.endTime,
             r.ok ? 1.0 : 0.0});
  }
  saveHistogram(x.opt.out + "/rest_" + name + "_" + kSceneNames[s] + ".svg",
                name + ", " + kSceneNames[s] + ": measured rest heading mod " +
                    std::to_string(static_cast<int>(std::lround(f.period * da::kDegPerRad))) +
                    " deg (predicted stable bin in red)",
                rests, f, plan.angles.back());
  da::io::Json j;
  double mode = 0.0;
  double modeShare = 0.0;
  restMode(restHeadings, f.period, mode, modeShare);
  j["measured_rest_deg"] = measured;
  j["measured_rest_mode_deg"] = mode * da::kDegPerRad;
  j["measured_rest_mode_share"] = modeShare;
  j["rest_error_deg_max"] = worst * da::kDegPerRad;
  j["plan_success_rate"] = static_cast<double>(succeeded) / static_cast<double>(rests.size());
  j["position_spread_spacings"] = positionSpread(rests) / x.grid.spacing();
  j["settle_time_s"] = ran > 0 ? settle / ran : 0.0;
  j["time_s"] = ran > 0 ? ended / ran : 0.0;
  j["time_limit_s"] = x.squeezeTime * static_cast<double>(plan.angles.size());
  j["rest_match_rate"] = static_cast<double>(nearStable) / static_cast<double>(rests.size());
  j["unstable_rest_rate"] = static_cast<double>(nearUnstable) / static_cast<double>(rests.size());
  j["ran"] = ran;
  std::printf(
      "%-13s %-6s squeeze: most common rest %.1f deg (%.0f %%), success %d/%zu, within %.0f deg of "
      "stable %d, of unstable %d, rest "
      "error max %.2f deg, spread %.3f spacings, settle %.1f s, time %.1f s\n",
      name.c_str(), kSceneNames[s], mode * da::kDegPerRad, 100.0 * modeShare, succeeded,
      rests.size(), kMatchDeg, nearStable, nearUnstable, worst * da::kDegPerRad,
      positionSpread(rests) / x.grid.spacing(), ran > 0 ? settle / ran : 0.0,
      ran > 0 ? ended / ran : 0.0);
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
  RunOptions ro;
  ro.scene = s;
  ro.restAfter = kRestWindowS;
  const std::vector<Rest> rests = runField<Engine, da::UniversalField>(
      x, shape, ro, starts, fieldOf, x.ticks(), name + " universal (" + kSceneNames[s] + ")");
  int succeeded = 0;
  int ran = 0;
  double ended = 0.0;
  double worstHeading = 0.0;
  double worstPosition = 0.0;
  std::vector<double> offsets;  // rest heading - predicted, rad
  for (std::size_t k = 0; k < rests.size(); ++k) {
    const Rest& r = rests[k];
    const double heading = std::abs(da::wrapAngle(r.final.yaw - predicted.pose.yaw));
    const double position = (r.final.position() - predicted.pose.position()).norm();
    if (r.ok) {
      ++ran;
      offsets.push_back(r.final.yaw - predicted.pose.yaw);
      ended += r.endTime;
      worstHeading = std::max(worstHeading, heading);
      worstPosition = std::max(worstPosition, position);
    }
    succeeded += r.ok && heading <= kSuccessDeg * da::kRadPerDeg ? 1 : 0;
    csv.row({static_cast<double>(shapeIndex), static_cast<double>(s), 1.0, static_cast<double>(k),
             r.start.x, r.start.y, r.start.yaw * da::kDegPerRad, r.final.x, r.final.y,
             r.final.yaw * da::kDegPerRad, heading * da::kDegPerRad, r.settleTime, r.endTime,
             r.ok ? 1.0 : 0.0});
  }
  da::io::Json j;
  j["universal_success_rate"] = static_cast<double>(succeeded) / static_cast<double>(rests.size());
  j["universal_heading_error_deg_max"] = worstHeading * da::kDegPerRad;
  j["universal_position_error_spacings_max"] = worstPosition / x.grid.spacing();
  j["universal_position_spread_spacings"] = positionSpread(rests) / x.grid.spacing();
  j["universal_time_s"] = ran > 0 ? ended / ran : 0.0;
  double mode = 0.0;
  double modeShare = 0.0;
  restMode(offsets, da::kTwoPi, mode, modeShare);
  // The most common rest heading, from the predicted one, in (-180, 180] deg.
  j["universal_rest_mode_offset_deg"] = da::wrapAngle(mode) * da::kDegPerRad;
  j["universal_rest_mode_share"] = modeShare;
  std::printf(
      "%-13s %-6s universal: success %d/%zu, heading error max %.2f deg, most common rest %.1f "
      "deg from the predicted (%.0f %%), time %.1f s\n",
      name.c_str(), kSceneNames[s], succeeded, rests.size(), worstHeading * da::kDegPerRad,
      da::wrapAngle(mode) * da::kDegPerRad, 100.0 * modeShare, ran > 0 ? ended / ran : 0.0);
  return j;
}

/// The instrumented cases of --diagnose: what moves a rest, one variable at a time.
enum DiagField : int { kSqueezeCase, kUniversalCase, kStillCase, kDriftCase };
const char* const kDiagFieldNames[] = {"squeeze", "universal", "still", "drift"};

struct DiagCase {
  const char* name;
  const char* shape;
  DiagField field;
  double zoneSpacings = 1.0;  // the squeeze's linear zone
  double speed = 0.03;        // m/s: the squeeze's or the radial field's; the drift's uniform
  int phases = 2;             // gait phases
  Scene scene = kIdeal;
  bool footprint = false;  // footprint activation: no delta off the part runs its gait
  double time = 40.0;      // s
  bool rest = true;        // the rest rule may end the rollout
  bool trace = false;      // write every tick to trace.csv
  double uniformShare = kUniformShare;
  double scale = 1.0;  // the outline scaled by this (its mass by the square: the same pressure)
};

/// The torque about the part's centroid that the field @p field would apply to @p shape at
/// @p pose, in two models: @p area, the ideal one (every area element pushed by the field's
/// velocity there: the integral of r x V dA, m^4/s, by the midpoint rule on a 24 x 24 grid
/// over the body's bounding box) and @p discrete, the array's (each delta whose base lies
/// under the part pushes alike: the sum of r x V(base), m^2/s).
template <typename Field>
void predictedTorques(const Field& field, const da::PlanarShape& shape, const Pose2& pose,
                      const Grid& grid, double& area, double& discrete) {
  constexpr int kCells = 24;
  const Vec2 lo = shape.vertices().rowwise().minCoeff();
  const Vec2 hi = shape.vertices().rowwise().maxCoeff();
  const Vec2 h = (hi - lo) / kCells;
  const double cell = h.x() * h.y();
  area = 0.0;
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j) {
      const Vec2 b = lo + Vec2((i + 0.5) * h.x(), (j + 0.5) * h.y());
      if (!shape.contains(b)) continue;
      const Vec2 p = pose.transform(b);
      const Vec2 v = field.velocity(0, p);
      const Vec2 r = p - pose.position();
      area += (r.x() * v.y() - r.y() * v.x()) * cell;
    }
  discrete = 0.0;
  const Pose2 body = da::inverse(pose);
  for (int i = 0; i < Grid::kSize; ++i) {
    const Vec2 p = grid.center(i);
    if (!shape.contains(body.transform(p))) continue;
    const Vec2 v = field.velocity(i, p);
    const Vec2 r = p - pose.position();
    discrete += r.x() * v.y() - r.y() * v.x();
  }
}

/// What the fingertips did to the part at one frame: contacts under it (the contact normal
/// within 45 deg of the vertical) and on its edges (the others), and each group's torque
/// about the centroid @p c, N m.
struct ContactSplit {
  int bottom = 0;
  int edge = 0;
  double bottomTorque = 0.0;
  double edgeTorque = 0.0;
};

ContactSplit splitContacts(const da::FingertipFrame& f, const Vec2& c) {
  ContactSplit out;
  for (int i = 0; i < f.size(); ++i) {
    if (!f.touching(i)) continue;
    const Vec2 r = f.points.row(i).head<2>().transpose() - c;
    const double torque = r.x() * f.forces(i, 1) - r.y() * f.forces(i, 0);
    if (std::abs(f.normals(i, 2)) > std::sqrt(0.5)) {
      ++out.bottom;
      out.bottomTorque += torque;
    } else {
      ++out.edge;
      out.edgeTorque += torque;
    }
  }
  return out;
}

/// One heading bin of a traced case's torque curve (sums over its ticks).
struct TorqueBin {
  double n = 0.0;
  double rate = 0.0;          // turn rate, rad/s
  double ideal = 0.0;         // the ideal prediction
  double contactField = 0.0;  // the field at the loaded contacts
};
constexpr int kTorqueBins = 12;

/// Runs case @p c, appending a row per rollout to @p cases and, when traced, a row per tick to
/// @p trace; prints the case's line.
template <typename Engine>
void diagnoseCase(const Setup& x, int caseIndex, const DiagCase& c, da::io::CsvWriter& cases,
                  da::io::CsvWriter& trace, da::io::CsvWriter& contacts,
                  da::io::CsvWriter& torqueBins) {
  const da::PlanarShape benchmark = da::benchmarkShape(c.shape);
  const da::PlanarShape shape =
      c.scale == 1.0 ? benchmark
                     : da::PlanarShape::polygon(
                           c.scale * benchmark.vertices(), benchmark.thickness(),
                           c.scale * c.scale * benchmark.mass(), benchmark.symmetryOrder());
  const auto names = da::benchmarkShapeNames();
  const int shapeIndex =
      static_cast<int>(std::find_if(names.begin(), names.end(),
                                    [&](const char* n) { return std::string(n) == c.shape; }) -
                       names.begin());
  const Vec2 centre = x.grid.bounds().center();
  const std::vector<Pose2> starts = startPoses(x, shapeIndex, centre);
  const auto ticks = static_cast<unsigned>(std::lround(c.time / x.ideal.tickLength));
  RunOptions ro;
  ro.keepRecord = true;
  ro.footprint = c.footprint;
  ro.scene = c.scene;
  ro.restAfter = c.rest ? kRestWindowS : -1.0;
  const double zone = c.zoneSpacings * x.grid.spacing();
  const da::SqueezeField squeeze(centre, Vec2::UnitX(), c.speed, zone);
  const da::UniversalField universal =
      c.field == kUniversalCase
          ? da::universalField(centre, c.speed, Vec2(c.uniformShare * c.speed, 0.0),
                               0.5 * x.grid.spacing())
          : da::universalField(centre, 0.0, Vec2(c.field == kDriftCase ? c.speed : 0.0, 0.0));
  // The predictions the rests are judged against: the squeeze function (squeeze, still and
  // drift cases: the heading relative to world x), or the universal rest heading.
  double period = da::kPi;
  std::vector<double> stable;
  std::vector<double> unstable;
  double universalYaw = 0.0;
  if (c.field == kUniversalCase) {
    universalYaw = da::universalRestPose(shape, centre, Vec2::UnitX()).pose.yaw;
  } else {
    const da::SqueezeFunction f = da::squeezeFunction(shape);
    period = f.period;
    stable = f.stable;
    unstable = f.unstable;
  }
  std::vector<da::TranslationOutcome> out;
  const std::string label = std::string("diagnose ") + c.name;
  if (c.field == kSqueezeCase) {
    auto fieldOf = [&](std::size_t) {
      return da::squeezeSchedule({0.0}, c.time, centre, c.speed, zone);
    };
    using F = da::FieldSchedule<da::SqueezeField>;
    out = c.phases == 3
              ? runOutcomes<Engine, F, da::ThreePhase>(x, shape, ro, starts, fieldOf, ticks, label)
              : runOutcomes<Engine, F>(x, shape, ro, starts, fieldOf, ticks, label);
  } else {
    auto fieldOf = [&](std::size_t) { return universal; };
    out = runOutcomes<Engine, da::UniversalField>(x, shape, ro, starts, fieldOf, ticks, label);
  }
  int atStable = 0;
  int atUnstable = 0;
  int ran = 0;
  double drift = 0.0;
  double meanBottom = 0.0;
  double meanEdge = 0.0;
  double edgeShare = 0.0;
  std::vector<TorqueBin> bins(kTorqueBins);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const da::TranslationOutcome& o = out[k];
    double bottom = 0.0;
    double edge = 0.0;
    double bottomTorque = 0.0;
    double edgeTorque = 0.0;
    double turned = 0.0;
    for (std::size_t t = 0; t < o.trajectory.size(); ++t) {
      const da::ObjectSample& s = o.trajectory[t];
      const Pose2 pose(s.position.head<2>(), s.heading());
      const ContactSplit split = splitContacts(o.fingertips[t], pose.position());
      bottom += split.bottom;
      edge += split.edge;
      bottomTorque += std::abs(split.bottomTorque);
      edgeTorque += std::abs(split.edgeTorque);
      if (t > 0) turned += da::wrapAngle(s.heading() - o.trajectory[t - 1].heading());
      if (!c.trace) continue;
      const da::FingertipFrame& frame = o.fingertips[t];
      const Pose2 body = da::inverse(pose);
      double contactField = 0.0;  // sum of N_i r_i x V(base_i), N m^2/s
      for (int i = 0; i < frame.size(); ++i) {
        if (!frame.touching(i)) continue;
        const Vec2 b = body.transform(frame.points.row(i).head<2>().transpose());
        const Vec2 v = c.field == kUniversalCase ? universal.velocity(i, x.grid.center(i))
                                                 : squeeze.velocity(i, x.grid.center(i));
        const Vec2 r = pose.rotation() * b;
        contactField += frame.normalForce(i) * (r.x() * v.y() - r.y() * v.x());
        contacts.row({static_cast<double>(caseIndex), static_cast<double>(k), s.t,
                      static_cast<double>(i), b.x(), b.y(), frame.normalForce(i),
                      frame.forces(i, 0), frame.forces(i, 1), v.x(), v.y(),
                      std::abs(frame.normals(i, 2)) > std::sqrt(0.5) ? 0.0 : 1.0});
      }
      double area = 0.0;
      double discrete = 0.0;
      double ideal = 0.0;
      double offset = 0.0;
      double alpha = 0.0;
      if (c.field == kUniversalCase) {
        predictedTorques(universal, shape, pose, x.grid, area, discrete);
        alpha = da::wrapAngle(pose.yaw - universalYaw);
        offset = (pose.position() - centre).norm();
      } else {
        predictedTorques(squeeze, shape, pose, x.grid, area, discrete);
        alpha = reduced(pose.yaw, period);
        ideal = c.speed * da::squeezeTorque(shape, pose.yaw);
        offset = squeeze.signedDistance(pose.position());
      }
      trace.row({static_cast<double>(caseIndex), static_cast<double>(k), s.t,
                 pose.yaw * da::kDegPerRad, alpha * da::kDegPerRad,
                 s.angularVelocity.z() * da::kDegPerRad, offset, static_cast<double>(split.bottom),
                 static_cast<double>(split.edge), split.bottomTorque, split.edgeTorque, ideal, area,
                 discrete, contactField});
      // The torque curves by heading: the first gait cycle left out (the part still drops
      // onto the fingertips).
      if (s.t < kGait.period()) continue;
      const double span = c.field == kUniversalCase ? da::kTwoPi : period;
      const double from = c.field == kUniversalCase ? alpha + da::kPi : alpha;
      const int bin = std::clamp(static_cast<int>(from / span * kTorqueBins), 0, kTorqueBins - 1);
      TorqueBin& tb = bins[static_cast<std::size_t>(bin)];
      tb.n += 1.0;
      tb.rate += s.angularVelocity.z();
      tb.ideal += c.field == kUniversalCase ? area : ideal;
      tb.contactField += contactField;
    }
    const double n = std::max<double>(1.0, static_cast<double>(o.trajectory.size()));
    const double yaw = restPose(o).yaw;
    double errStable = 0.0;
    double errUnstable = 0.0;
    if (c.field == kUniversalCase) {
      errStable = std::abs(da::wrapAngle(yaw - universalYaw));
      errUnstable = std::abs(da::wrapAngle(yaw - universalYaw - da::kPi));
    } else {
      errStable = nearestError(yaw, stable, period);
      errUnstable = nearestError(yaw, unstable, period);
    }
    const bool ok = finished(o);
    if (ok) {
      ++ran;
      atStable += errStable <= kSuccessDeg * da::kRadPerDeg ? 1 : 0;
      atUnstable += errUnstable <= kSuccessDeg * da::kRadPerDeg ? 1 : 0;
      drift += std::abs(turned);
      meanBottom += bottom / n;
      meanEdge += edge / n;
      edgeShare += edgeTorque / std::max(1e-12, edgeTorque + bottomTorque);
    }
    cases.row({static_cast<double>(caseIndex), static_cast<double>(k),
               starts[k].yaw * da::kDegPerRad, yaw * da::kDegPerRad,
               reduced(yaw, period) * da::kDegPerRad, errStable * da::kDegPerRad,
               errUnstable * da::kDegPerRad, turned * da::kDegPerRad,
               o.times.empty() ? 0.0 : o.times.back(), bottom / n, edge / n, bottomTorque / n,
               edgeTorque / n, ok ? 1.0 : 0.0});
  }
  if (c.trace) {
    int idealAgrees = 0;
    int contactAgrees = 0;
    int filled = 0;
    const double span = c.field == kUniversalCase ? 360.0 : period * da::kDegPerRad;
    const double first = c.field == kUniversalCase ? -180.0 : 0.0;
    for (int b = 0; b < kTorqueBins; ++b) {
      const TorqueBin& tb = bins[static_cast<std::size_t>(b)];
      if (tb.n < 1.0) continue;
      ++filled;
      const double rate = tb.rate / tb.n;
      idealAgrees += (rate > 0.0) == (tb.ideal > 0.0) ? 1 : 0;
      contactAgrees += (rate > 0.0) == (tb.contactField > 0.0) ? 1 : 0;
      torqueBins.row({static_cast<double>(caseIndex), first + (b + 0.5) * span / kTorqueBins, tb.n,
                      rate * da::kDegPerRad, tb.ideal / tb.n, tb.contactField / tb.n});
    }
    std::printf(
        "case %2d %-26s torque curve: of %d heading bins, the measured turn rate has the sign of "
        "the ideal prediction in %d, of the field at the loaded contacts in %d\n",
        caseIndex, c.name, filled, idealAgrees, contactAgrees);
  }
  const double m = std::max(1, ran);
  std::printf(
      "case %2d %-26s %-13s %-9s: ran %d/%zu, at stable %d, at unstable %d (within %.0f deg), "
      "|turn| %.1f deg, contacts under %.1f, on edges %.2f, edge share of |torque| %.2f\n",
      caseIndex, c.name, c.shape, kDiagFieldNames[c.field], ran, out.size(), atStable, atUnstable,
      kSuccessDeg, drift / m * da::kDegPerRad, meanBottom / m, meanEdge / m, edgeShare / m);
  std::fflush(stdout);
}

/// How large each benchmark shape's orienting torques are on the ideal fields (the scale the
/// array's departures are measured against): the squeeze's largest torque over the headings
/// (squeezeTorque() at 1-degree steps) at --speed, m^4/s, and divided by the part's area
/// times its bounding radius (the torque of the whole push at the part's rim: the margin,
/// dimensionless); and for the shapes with a universal rest pose, the uniform part's
/// largest torque, kUniformShare speed A |lever| (m^4/s).
da::io::Json torqueScales(const Setup& x) {
  da::io::Json out;
  for (const char* name : da::benchmarkShapeNames()) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    if (shape.isCircle()) continue;
    double largest = 0.0;
    for (int deg = 0; deg < 180; ++deg)
      largest = std::max(largest, std::abs(da::squeezeTorque(shape, deg * da::kRadPerDeg)));
    da::io::Json s;
    s["squeeze_torque_max_m4_per_s"] = x.speed * largest;
    s["squeeze_torque_margin"] = largest / (shape.area() * shape.boundingRadius());
    const double lever = da::areaFermatWeberPoint(shape).norm();
    if (lever > 1e-9 * shape.boundingRadius())
      s["universal_torque_max_m4_per_s"] = kUniformShare * x.speed * shape.area() * lever;
    out[name] = s;
    std::printf("%-13s squeeze torque max %.3g m^4/s (margin %.4f)", name, x.speed * largest,
                largest / (shape.area() * shape.boundingRadius()));
    if (lever > 1e-9 * shape.boundingRadius())
      std::printf(", universal uniform part's torque max %.3g m^4/s",
                  kUniformShare * x.speed * shape.area() * lever);
    std::printf("\n");
  }
  return out;
}

/// --diagnose: the instrumented cases (the file comment lists them).
template <typename Engine>
int diagnose(const Setup& x) {
  const da::Stopwatch wallStart;
  const double still = x.opt.quick ? 2.0 : 10.0;
  std::vector<DiagCase> list;
  auto add = [&](DiagCase c) { list.push_back(c); };
  add({"triangle base", "triangle", kSqueezeCase});
  list.back().trace = true;
  add({"triangle zone 0", "triangle", kSqueezeCase, 0.0});
  add({"triangle zone 0.5", "triangle", kSqueezeCase, 0.5});
  add({"triangle zone 2", "triangle", kSqueezeCase, 2.0});
  add({"triangle speed 0.015", "triangle", kSqueezeCase, 1.0, 0.015});
  add({"triangle speed 0.06", "triangle", kSqueezeCase, 1.0, 0.06});
  add({"triangle 3 phases", "triangle", kSqueezeCase, 1.0, 0.03, 3});
  add({"triangle defects", "triangle", kSqueezeCase, 1.0, 0.03, 2, kDefect});
  add({"triangle footprint", "triangle", kSqueezeCase, 1.0, 0.03, 2, kIdeal, true});
  list.back().trace = true;
  add({"triangle 80 s no rest rule", "triangle", kSqueezeCase, 1.0, 0.03, 2, kIdeal, false, 80.0,
       false});
  add({"triangle scaled 1.35", "triangle", kSqueezeCase});
  list.back().scale = 1.35;
  add({"parallelogram base", "parallelogram", kSqueezeCase});
  add({"parallelogram footprint", "parallelogram", kSqueezeCase, 1.0, 0.03, 2, kIdeal, true});
  add({"semicircle universal", "semicircle", kUniversalCase, 1.0, 0.03});
  list.back().trace = true;
  add({"trapezium universal", "trapezium", kUniversalCase, 1.0, 0.03});
  list.back().trace = true;
  add({"semicircle univ. footprint", "semicircle", kUniversalCase, 1.0, 0.03, 2, kIdeal, true});
  add({"semicircle univ. share 0.6", "semicircle", kUniversalCase, 1.0, 0.03});
  list.back().uniformShare = 0.6;
  add({"semicircle univ. 120 s", "semicircle", kUniversalCase, 1.0, 0.03, 2, kIdeal, false, 120.0});
  add({"trapezium univ. 120 s", "trapezium", kUniversalCase, 1.0, 0.03, 2, kIdeal, false, 120.0});
  add({"diamond base", "diamond", kSqueezeCase});
  list.back().trace = true;
  add({"semicircle squeeze", "semicircle", kSqueezeCase});
  list.back().trace = true;
  add({"triangle still", "triangle", kStillCase, 1.0, 0.0, 2, kIdeal, false, still, false});
  list.back().trace = true;
  add({"semicircle still", "semicircle", kStillCase, 1.0, 0.0, 2, kIdeal, false, still, false});
  add({"triangle drift 0.01", "triangle", kDriftCase, 1.0, 0.01, 2, kIdeal, false, still, false});
  add({"semicircle drift 0.01", "semicircle", kDriftCase, 1.0, 0.01, 2, kIdeal, false, still,
       false});
  if (x.opt.quick) list.resize(2);
  std::vector<std::size_t> run;
  for (std::size_t k = 0; k < list.size(); ++k)
    if (x.diagnoseCases.empty() || std::find(x.diagnoseCases.begin(), x.diagnoseCases.end(),
                                             static_cast<unsigned>(k)) != x.diagnoseCases.end())
      run.push_back(k);
  // case, start: indices (cases.json names the cases); alpha_deg: the heading relative to the
  // line modulo T (squeeze, still, drift), or from the predicted universal rest heading;
  // torques about the centroid, N m, from the engine's per-contact forces; predicted_ideal:
  // speed x squeezeTorque (m^4/s), predicted_area: the field sampled over the part (m^4/s),
  // predicted_discrete: the field at the deltas under the part (m^2/s).
  da::io::CsvWriter trace({"case", "start", "t", "heading_deg", "alpha_deg", "yaw_rate_deg_s",
                           "offset_m", "contacts_bottom", "contacts_edge", "torque_bottom_Nm",
                           "torque_edge_Nm", "predicted_ideal", "predicted_area",
                           "predicted_discrete", "contact_field"});
  // A row per fingertip touching the part at each tick of a traced case: where (body frame,
  // m), its normal force and force on the part (world, N), the field its delta runs (m/s) and
  // whether it touches an edge (1) or the underside (0).
  da::io::CsvWriter contacts({"case", "start", "t", "delta", "body_x", "body_y", "normal_N",
                              "force_x_N", "force_y_N", "field_vx", "field_vy", "edge"});
  // The traced cases' torque curves: per heading bin (alpha_deg its centre), the ticks in it,
  // the mean measured turn rate, the ideal prediction (squeeze: speed x squeezeTorque; universal:
  // the field sampled over the part, m^4/s) and the field at the loaded contacts (N m^2/s).
  da::io::CsvWriter torqueBins(
      {"case", "alpha_deg", "ticks", "yaw_rate_deg_s", "predicted_ideal", "contact_field"});
  da::io::CsvWriter cases({"case", "start", "start_yaw_deg", "final_yaw_deg", "final_mod_T_deg",
                           "error_stable_deg", "error_unstable_deg", "turned_deg", "end_time_s",
                           "contacts_bottom", "contacts_edge", "abs_torque_bottom_Nm",
                           "abs_torque_edge_Nm", "ok"});
  da::io::Json names = da::io::Json::array();
  for (const std::size_t k : run) {
    diagnoseCase<Engine>(x, static_cast<int>(k), list[k], cases, trace, contacts, torqueBins);
    da::io::Json c;
    c["name"] = list[k].name;
    c["shape"] = list[k].shape;
    c["field"] = kDiagFieldNames[list[k].field];
    c["linear_zone_spacings"] = list[k].zoneSpacings;
    c["speed_m_per_s"] = list[k].speed;
    c["phases"] = list[k].phases;
    c["scene"] = kSceneNames[list[k].scene];
    c["footprint_activation"] = list[k].footprint;
    c["time_s"] = list[k].time;
    c["rest_rule"] = list[k].rest;
    c["uniform_share"] = list[k].uniformShare;
    names.push(c);
  }
  da::io::Json summary;
  summary["engine"] = Engine::kName;
  summary["seed"] = x.opt.seed;
  summary["starts"] = x.starts;
  summary["cases"] = names;
  summary["torque_scales"] = torqueScales(x);
  summary["wall_seconds"] = wallStart.seconds();
  trace.save(x.opt.out + "/trace.csv");
  contacts.save(x.opt.out + "/contacts.csv");
  torqueBins.save(x.opt.out + "/torque_bins.csv");
  cases.save(x.opt.out + "/cases.csv");
  summary.save(x.opt.out + "/cases.json");
  std::printf("wrote %s in %.0f s\n", x.opt.out.c_str(), wallStart.seconds());
  return 0;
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
  if (x.diagnose) return diagnose<Engine>(x);
  std::vector<Scene> scenes = {kIdeal, kDefect};
  if (x.opt.quick) scenes = {kIdeal};
  const Vec2 centre = x.grid.bounds().center();
  // shape: its index in benchmarkShapeNames(); scene: 0 ideal, 1 defect; field: 0 squeeze,
  // 1 universal; ok: the rollout ran to its end (1) or not (0).
  da::io::CsvWriter csv({"shape", "scene", "field", "start", "start_x", "start_y", "start_yaw_deg",
                         "final_x", "final_y", "final_yaw_deg", "error_deg", "settle_time_s",
                         "end_time_s", "ok"});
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
    std::optional<unsigned> diagnoseCase;
    std::string engine = da::defaultEngine();
    x.opt.out = "out/sensorless";
    examples::Cli cli("sensorless",
                      "orienting parts without a camera: squeeze and universal fields (issue 30)");
    cli.common(x.opt, examples::kAllCommon)
        .choice("--engine", engine, da::engineNames(), "the physics engine")
        .integer("--starts", x.starts, 1u, 10000u, "N", "random start poses per shape")
        .real("--squeeze-time", x.squeezeTime, 0.5, 600.0, "s", "duration of each squeeze")
        .real("--speed", x.speed, 0.001, 0.1, "m/s", "the fields' speed")
        .real("--zone", x.zoneSpacings, 0.0, 8.0, "spacings", "the squeeze's linear zone width")
        .flag("--diagnose", x.diagnose, "run the instrumented cases (trace.csv, cases.csv)")
        .integer("--case", diagnoseCase, 0u, 1000u, "N",
                 "with --diagnose: run case N only (cases.json lists them)");
    cli.parse(argc, argv);
    if (diagnoseCase) x.diagnoseCases.push_back(*diagnoseCase);
    return da::withEngine(engine,
                          [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(x); });
  });
}
