// deltaarray: simbody
// deltaarray-ctest: --quick
//
// Gait speed bounds and flight (docs/gait_speed.md): 2, 3, 4 phases, the ellipse's x/y fixed:
// kinematic bounds; speed, flight, vertical deviation, peak acceleration of the ellipse and of
// hopping z profiles; REPS from the ellipse and the fastest hop (episodes.csv: every episode).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/learning/gaussian_policy.hpp>
#include <deltaarray/learning/reps.hpp>
#include <deltaarray/report/task_replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;

namespace {

constexpr int kN = 10;
using Grid = da::HexGrid8x8;
using Traj = da::GaussianZTrajectory<kN>;
using Weights = Traj::Profile::Weights;
const da::Ellipse kEllipse({0.008, 0.004, 0.5});  // learn_gait's
// Episodes as learn_gait's (2.5 s; tasks/gait_episode.hpp), with the flight fraction; a
// motion the simulator cannot resolve is refused: a failed episode. --quick runs 25 ticks
// (1.25 s: the 0.5 s of settling, then 1.5 gait cycles measured): 7.2 -> 3.9 CPU s, clang -O1.
da::GaitEpisodeOptions episodeOptions(bool quick) {
  da::GaitEpisodeOptions o;
  if (quick) o.ticks = 25;
  return o;
}
// A profile is evaluated in kDirections directions over a half turn: 0, 60 and 120 degrees.
constexpr int kDirections = 3;

// learn_gait's return R = c1 v - c2 h - c3 a (per m/s, per m, per m/s^2), and speed alone.
const da::GaitReturn kPaperReturn{100.0, 250.0, 0.5};
const da::GaitReturn kSpeedOnly{100.0, 0.0, 0.0};
// episodes.csv is a derived view of each GaitEpisode: measured, speed, flight, vertical and
// accel beside its return (status, refused and message are in measured). A field added to
// GaitEpisode stops the build here until it is written or named as left out (core/fields.hpp).
static_assert(da::fieldsAre<da::GaitEpisode>("status", "refused", "message", "measured", "speed",
                                             "vertical", "accel", "flight"),
              "episodes.csv: GaitEpisode's fields changed: decide whether the table writes the "
              "new one, then update this list (examples/gait_speed_bounds.cpp)");
using Measure = da::GaitEpisodeMeans;  // the mean over the measured episodes of an evaluation
std::vector<double> json(const Measure& m, double boundA) {  // [v, v / (a), flight, h, a, ok]
  return {m.speed, m.speed / boundA, m.flight, m.vertical, m.accel, double(m.measured)};
}
std::string str(const Measure& m, double boundA) {
  char b[160];
  std::snprintf(b, sizeof b, "%.4f m/s = %.3f x (a), flight %.1f%%, h %.2f mm, a %.2f m/s^2",
                m.speed, m.speed / boundA, 100 * m.flight, 1e3 * m.vertical, m.accel);
  return b;
}

template <int P>
using Controller = da::ArrayController<Grid, da::PhasePartition<P>, Traj, da::UniformField>;
template <typename Engine, int P>
using Bench = da::RolloutWorkers<Controller<P>, da::ArraySimulator<Controller<P>, Engine>>;
template <typename Engine, int P>
Bench<Engine, P> makeBench(unsigned threads, double maxStepSize) {  // 0: the engine's default
  const Grid grid;
  const double side = std::sqrt(9.0 * grid.cellArea());
  da::World world;
  world.object = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
  // Steps of at most maxStepSize: Simbody's error-controlled steps get that cap; MuJoCo's fixed
  // step (5e-4 s) is below every cap used.
  const typename Engine::Options engine = Engine::Options::stepsAtMost(maxStepSize);
  da::checkEngineAccepts<Engine>(world, Grid::kSize, engine);  // before anything runs
  const Controller<P> prototype(grid, da::PhasePartition<P>{}, Traj::fromEllipse(kEllipse),
                                da::UniformField(da::Vec2::Zero()));
  return Bench<Engine, P>::withEngineArgs(threads, prototype, world, engine);
}
// A profile's kind in profiles.csv: the ellipse, a hop, or kRepsProfile + r, the mean
// learned by REPS run r.
constexpr double kEllipseProfile = 0.0;
constexpr double kHopProfile = 1.0;
constexpr double kRepsProfile = 10.0;
struct Profile {
  Weights w;
  double kind = kEllipseProfile;
  double amplitude = 0;  // a hop's: m
  double first = 0;      // a hop's first raised Gaussian
  double count = 0;      // a hop's raised Gaussians
};
// Evaluates every weight vector in the kDirections directions, in parallel.
template <typename Engine, int P>
std::vector<Measure> evaluate(Bench<Engine, P>& b, const std::vector<Profile>& ws,
                              const da::GaitEpisodeOptions& episode,
                              da::ProgressReporter* progress = nullptr) {
  const auto setUp = [&](long i, Controller<P>& c) {
    c.trajectory().profile().setWeights(ws[std::size_t(i / kDirections)].w);
    return double(i % kDirections) * da::kPi / kDirections;
  };
  const long episodes = long(kDirections * ws.size());
  const auto ep = examples::runGaitEpisodes(b, episodes, setUp, episode, progress);
  std::vector<Measure> out;
  for (std::size_t k = 0; k < ws.size(); ++k)
    out.push_back(da::meanOfMeasured(ep, kDirections * k, kDirections));
  return out;
}

// A REPS run: its name, start, initial standard deviation of each weight (m) and return.
struct RepsRun {
  std::string name;
  Weights start;
  double sd;
  da::GaitReturn reward;
};

template <typename Engine, int P>
void study(const examples::Options& opt, da::io::CsvWriter& profilesCsv,
           da::io::CsvWriter& episodesCsv, da::io::Json& gaits, da::io::LinePlot& plot) {
  const da::GaitSpeedBounds exact = da::gaitSpeedBounds(kEllipse, da::PhasePartition<P>{});
  const double a = exact.fastestGroupMean;
  const da::GaitEpisodeOptions episode = episodeOptions(opt.quick);
  // Steps of at most 1 ms: with a 50 ms cap (one tick) hops' fast fingertips cut into the object.
  Bench<Engine, P> bench = makeBench<Engine, P>(opt.threads, 1e-3);
  // The ellipse (in Gaussian form, as learn_gait starts) and the hopping family.
  std::vector<Profile> ps{{Traj::Profile::ellipseWeights(kEllipse.lift())}};
  const std::vector<double> amps =
      opt.quick ? std::vector<double>{0.008} : std::vector<double>{0.004, 0.008, 0.012, 0.015};
  // A hop raises `count` consecutive Gaussians from `first` (weight A, the others -A): about
  // one group's share of the cycle, kN / P of them, and a few shorter hops.
  const int groupShare = (kN + P - 1) / P;
  const int minCount = std::max(1, groupShare - (opt.quick ? 1 : 2));
  const int maxCount = opt.quick ? groupShare - 1 : groupShare;
  const int firstBegin = opt.quick ? 1 : 0;
  const int firstEnd = opt.quick ? 2 : 5;
  for (double A : amps)
    for (int count = minCount; count <= maxCount; ++count)
      for (int first = firstBegin; first < firstEnd; ++first) {
        const Weights hop = Weights::NullaryExpr(
            [&](Eigen::Index i) { return (i - first + kN) % kN < count ? A : -A; });
        ps.push_back({hop, kHopProfile, A, double(first), double(count)});
      }
  da::ProgressReporter sweep(std::to_string(P) + "-phase profiles", long(kDirections * ps.size()));
  const std::vector<Measure> ms = evaluate(bench, ps, episode, &sweep);
  auto row = [&](const Profile& p, const Measure& m) {
    const double kinematic =
        da::gaitSpeedBounds(Traj(kEllipse, Traj::Profile(p.w)), da::PhasePartition<P>{})
            .highestGroupMean;
    profilesCsv.row({double(P), p.kind, p.amplitude, p.first, p.count, kinematic, m.speed,
                     m.speed / a, m.flight, m.vertical, m.accel, double(m.measured)});
  };
  std::size_t best = 1;    // the fastest hop measured in every direction (ps[0]: the ellipse)
  std::vector<double> px;  // flight fraction, sorted
  std::vector<double> py;  // speed / bound (a)
  for (std::size_t k = 0; k < ps.size(); ++k) {
    row(ps[k], ms[k]);
    if (ms[k].measured < kDirections) continue;  // plotted sorted by flight fraction
    const auto at = std::upper_bound(px.begin(), px.end(), ms[k].flight) - px.begin();
    px.insert(px.begin() + at, ms[k].flight);
    py.insert(py.begin() + at, ms[k].speed / a);
    if (k > 0 && (ms[best].measured < kDirections || ms[k].speed > ms[best].speed)) best = k;
  }
  plot.add(std::to_string(P) + "-phase profiles", px, py, true);
  const std::string page = opt.out + "/replay_" + std::to_string(P) + "phase_best_hop.html";
  if (da::report::saveGaitReplay(page, bench, ps[best].w, 0.0, episode,
                                 std::to_string(P) + "-phase, the fastest hopping profile, 0 deg"))
    std::printf("wrote %s\n", page.c_str());
  Bench<Engine, P> plain =
      makeBench<Engine, P>(opt.threads, 0.0);  // learn_gait's scene: the default step cap
  const Measure ellipseDefault = evaluate(plain, {ps[0]}, episode)[0];
  // REPS as learn_gait's (its seed for run 0).
  const std::vector<RepsRun> runs{
      {"ellipse_paper_return", ps[0].w, 0.3 * kEllipse.lift(), kPaperReturn},
      {"best_hop_paper_return", ps[best].w, 0.002, kPaperReturn},
      {"best_hop_speed_only", ps[best].w, 0.002, kSpeedOnly}};
  const int epochs = opt.quick ? 1 : 40;
  da::io::Json g;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const RepsRun& run = runs[r];
    da::RepsOptions ro;  // learn_gait's: epsilon 0.5, 5 samples per epoch
    ro.reuseEpochs = 2;
    ro.covarianceFloor = std::pow(0.02 * kEllipse.lift(), 2);
    da::Reps reps(da::GaussianPolicy::isotropic(run.start, run.sd), ro,
                  da::Rng::derive(opt.seed, r == 0 ? std::uint64_t(P) : 100u * P + r));
    da::ProgressReporter progress(std::to_string(P) + "-phase REPS " + run.name, epochs);
    double flightSum = 0;
    double flightMax = 0;
    for (int e = 0; e < epochs; ++e) {
      const Eigen::MatrixXd& w = reps.ask();
      const auto setUp = [&](long k, Controller<P>& c) {
        c.trajectory().profile().setWeights(w.col(k));
        return double((e + k) % kDirections) * da::kPi / kDirections;
      };
      const auto ep = examples::runGaitEpisodes(bench, w.cols(), setUp, episode);
      const Eigen::VectorXd returns = run.reward(ep);
      for (long k = 0; k < w.cols(); ++k) {
        const da::GaitEpisode& m = ep[std::size_t(k)];
        flightSum += m.flight;
        flightMax = std::max(flightMax, m.flight);
        episodesCsv.row({double(P), double(r), double(e), double(k), double(m.measured), returns[k],
                         m.speed, m.flight, m.vertical, m.accel});
      }
      reps.tell(returns);
      progress.advance();
    }
    const Measure m = evaluate(bench, {{reps.policy().mean()}}, episode)[0];
    row({reps.policy().mean(), kRepsProfile + double(r)}, m);
    const double episodes = double(ro.samplesPerEpoch) * epochs;
    g["reps_" + run.name] = json(m, a);
    g["reps_" + run.name + "_episode_flight_mean_max"] =
        std::vector<double>{flightSum / episodes, flightMax};
    std::printf("%d-phase REPS %-21s %s; episodes' flight mean %.1f%%, max %.1f%%\n", P,
                run.name.c_str(), str(m, a).c_str(), 100 * flightSum / episodes, 100 * flightMax);
  }
  g["engine"] = Engine::kName;
  g["bounds_a_b_mps"] = std::vector<double>{a, exact.peakSpeed};
  g["ellipse"] = json(ms[0], a);
  g["ellipse_default_scene"] = json(ellipseDefault, a);
  g["best_hop_amplitude_first_count"] =
      std::vector<double>{ps[best].amplitude, ps[best].first, ps[best].count};
  g["best_hop_measure"] = json(ms[best], a);
  gaits.push(g);
  std::printf("%d-phase: bound (a) %.4f m/s, (b) %.4f m/s = %.3f x (a)\n", P, a, exact.peakSpeed,
              exact.peakSpeed / a);
  std::printf("  ellipse: %s\n", str(ms[0], a).c_str());
  std::printf("  ellipse, default scene: %s\n", str(ellipseDefault, a).c_str());
  std::printf("  best hop (A %.0f mm, first %.0f, count %.0f): %s\n", 1e3 * ps[best].amplitude,
              ps[best].first, ps[best].count, str(ms[best], a).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  // Any error (a bad flag included) is a message and exit code 2, as in every example.
  return examples::run("gait_speed_bounds", [&] {
    examples::Options opt;
    opt.out = "out/gait_speed_bounds";
    std::string engine = da::defaultEngine();
    examples::Cli cli("gait_speed_bounds", "speed bounds and flight of z profiles");
    cli.common(opt).choice("--engine", engine, da::engineNames(), "the physics engine");
    cli.parse(argc, argv);
    da::io::CsvWriter profiles({"phases", "kind", "amplitude_m", "first", "count",
                                "kinematic_speed_mps", "speed_mps", "speed_over_bound_a",
                                "flight_fraction", "vertical_m", "accel_mps2", "ok_of_3"});
    da::io::CsvWriter episodes({"phases", "reps_run", "epoch", "episode", "ok", "return",
                                "speed_mps", "flight_fraction", "vertical_m", "accel_mps2"});
    da::io::LinePlot plot("speed vs flight fraction", "flight fraction", "speed / bound (a)");
    da::io::Json gaits = da::io::Json::array();  // 2, 3, 4 phases
    da::withEngine(engine, [&](auto tag) {
      using Engine = typename decltype(tag)::Engine;
      study<Engine, 2>(opt, profiles, episodes, gaits, plot);
      study<Engine, 3>(opt, profiles, episodes, gaits, plot);
      study<Engine, 4>(opt, profiles, episodes, gaits, plot);
    });
    plot.add("bound (a)", {0.0, 0.5}, {1.0, 1.0});
    plot.add("bound (b), 2-phase", {0.0, 0.5}, {da::kPi / 2, da::kPi / 2});
    gaits.save(opt.out + "/summary.json");
    profiles.save(opt.out + "/profiles.csv");
    episodes.save(opt.out + "/episodes.csv");
    plot.save(opt.out + "/speed_vs_flight.svg");
    return 0;
  });
}
