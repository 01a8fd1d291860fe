// deltaarray: simbody
// deltaarray-ctest: --quick
//
// Learning the z profile of the gait with episodic REPS (paper Sec. V, Fig. 5).
//
// For 2-, 3- and 4-phase gaits: the fingertips keep the ellipse's x/y motion; their height is
// a normalized sum of N = 10 Gaussians whose weights REPS learns, 5 episodes per epoch, with
// the return R = c1 v - c2 h - c3 a (v: average speed along the push direction, h: maximum
// vertical deviation, a: maximum acceleration of the object). The search starts from the
// ellipse itself (weights sampled from its z). Reports the learned gait's speed relative to
// the ellipse (the paper: about 1.5x) and plots the learned profiles with their contact
// periods (Fig. 5) and the learning curves.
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

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Vec2;

namespace {

constexpr int kGaussians = 10;
using Grid = da::HexGrid8x8;
using Traj = da::GaussianZTrajectory<kGaussians>;
using Weights = Traj::Profile::Weights;
const da::Ellipse kEllipse({0.008, 0.004, 0.5});

// Episodes (tasks/gait_episode.hpp): 50 ticks (2.5 s: the object stays on the array) along
// a direction theta from the far side of the array, the field saturated (full stroke); the
// return is GaitReturn's, each term of order one for the ellipse gait. An object carried off
// the array's edge is measured before it left; tipping or divergence is a failed episode.
// --quick runs 25 ticks (1.25 s: the 0.5 s of settling, then 1.5 gait cycles measured): 2.5
// -> 1.25 CPU s, clang -O1.
da::GaitEpisodeOptions episodeOptions(bool quick) {
  da::GaitEpisodeOptions o;
  if (quick) o.ticks = 25;
  return o;
}
const da::GaitReturn kReturn;
constexpr int kSamplesPerEpoch = 5;  // episodes per REPS epoch: the paper's setting
// A gait is evaluated in kDirections directions over a half turn: 0, 60 and 120 degrees.
constexpr int kDirections = 3;
constexpr int kProfileSamples = 200;  // points of a plotted profile over one cycle
// A flat object rests on the highest fingertips: a group carries it where its fingertip is
// within this height of the highest of all groups (m).
constexpr double kContactTolerance = 3e-4;

template <int P>
using Controller = da::ArrayController<Grid, da::PhasePartition<P>, Traj, da::UniformField>;
template <typename Engine, int P>
using Workers = da::RolloutWorkers<Controller<P>, da::ArraySimulator<Controller<P>, Engine>>;

// @p weights in the kDirections directions, in parallel.
template <typename Engine, int P>
std::vector<da::GaitEpisode> evaluate(Workers<Engine, P>& workers, const Weights& weights,
                                      const da::GaitEpisodeOptions& episode) {
  return examples::runGaitEpisodes(
      workers, kDirections,
      [&](long k, Controller<P>& c) {
        c.trajectory().profile().setWeights(weights);
        return static_cast<double>(k) * da::kPi / kDirections;
      },
      episode);
}

// The speeds of @p episodes (NaN where one was not measured).
std::vector<double> speeds(const std::vector<da::GaitEpisode>& episodes) {
  std::vector<double> v;
  for (const auto& e : episodes)
    v.push_back(e.measured ? e.speed : std::numeric_limits<double>::quiet_NaN());
  return v;
}

// Mean speed of the measured episodes (NaN when none was).
double meanSpeed(const std::vector<da::GaitEpisode>& es) {
  const da::GaitEpisodeMeans m = da::meanOfMeasured(es);
  return m.measured ? m.speed : std::numeric_limits<double>::quiet_NaN();
}

template <typename Engine, int P>
da::io::Json learn(const examples::Options& opt, const da::ObjectSpec& object, int epochs,
                   da::io::LinePlot& curves, da::io::LinePlot& profiles, std::vector<double>& xs) {
  const Controller<P> prototype(Grid{}, da::PhasePartition<P>{}, Traj::fromEllipse(kEllipse),
                                da::UniformField::fromAngle(0.0, 1.0));
  da::World world;
  world.object = object;
  da::checkEngineAccepts<Engine>(world, Grid::kSize, typename Engine::Options{});  // first
  auto workers = Workers<Engine, P>::withEngineArgs(opt.threads, prototype, world);
  const Weights start = Traj::Profile::ellipseWeights(kEllipse.lift());
  const da::GaitEpisodeOptions episode = episodeOptions(opt.quick);
  da::RepsOptions ro;
  ro.epsilon = 0.5;
  ro.samplesPerEpoch = kSamplesPerEpoch;
  ro.reuseEpochs = 2;  // weight the two previous epochs too (docs/results.md)
  ro.covarianceFloor = std::pow(0.02 * kEllipse.lift(), 2);
  da::Reps reps(da::GaussianPolicy::isotropic(start, 0.3 * kEllipse.lift()), ro,
                da::Rng::derive(opt.seed, static_cast<std::uint64_t>(P)));
  std::vector<double> epochAxis;
  std::vector<double> meanReturn;
  std::vector<double> bestReturn;
  da::ProgressReporter progress(std::to_string(P) + "-phase REPS", epochs);
  for (int e = 0; e < epochs; ++e) {
    const Eigen::MatrixXd& w = reps.ask();
    // Episodes alternate direction so the gait does not overfit one heading.
    const auto episodes = examples::runGaitEpisodes(
        workers, w.cols(),
        [&](long k, Controller<P>& c) {
          c.trajectory().profile().setWeights(w.col(k));
          return static_cast<double>((e + k) % kDirections) * da::kPi / kDirections;
        },
        episode);
    const da::RepsUpdate up = reps.tell(kReturn(episodes));
    epochAxis.push_back(e);
    meanReturn.push_back(up.meanReturn);
    bestReturn.push_back(reps.bestReturn());
    progress.advance();
  }
  const Weights learned = reps.policy().mean();
  const auto base = evaluate<Engine, P>(workers, start, episode);
  const auto mine = evaluate<Engine, P>(workers, learned, episode);
  const std::string page = opt.out + "/replay_" + std::to_string(P) + "phase.html";
  if (da::report::saveGaitReplay(page, workers, learned, 0.0, episode,
                                 std::to_string(P) + "-phase learned gait, 0 deg"))
    std::printf("wrote %s\n", page.c_str());
  const double vBase = meanSpeed(base);
  const double vMine = meanSpeed(mine);
  curves.add(std::to_string(P) + "-phase mean return", epochAxis, meanReturn);

  // Profiles over one cycle (Fig. 5), with the contact period of the learned gait.
  const Traj::Profile learnedProfile(learned);
  const Traj::Profile ellipseProfile(start);
  std::vector<double> zl;  // learned, mm
  std::vector<double> ze;  // ellipse, mm
  xs.clear();
  for (int k = 0; k <= kProfileSamples; ++k) {
    const double psi = da::kTwoPi * k / double(kProfileSamples);
    xs.push_back(k / double(kProfileSamples));
    zl.push_back(1e3 * learnedProfile.evaluate(psi)[0]);
    ze.push_back(1e3 * ellipseProfile.evaluate(psi)[0]);
  }
  profiles.add(std::to_string(P) + "-phase learned", xs, zl);
  if (P == 2) profiles.add("ellipse (start)", xs, ze);

  da::io::LinePlot fig5(std::to_string(P) + "-phase learned z profile (shaded: contact)",
                        "cycle fraction", "z (mm)");
  fig5.add("learned", xs, zl);
  fig5.add("ellipse", xs, ze);
  // Contact period of group 0 (Fig. 5), kinematically: a flat object rests on the highest
  // fingertips, so group 0 carries it where its fingertip is within kContactTolerance of the
  // highest fingertip of all groups.
  const da::PhasePartition<P> partition;
  double contactFraction = 0;
  const int bins = kProfileSamples;
  int runStart = -1;
  for (int k = 0; k <= bins; ++k) {
    const double psi = da::kTwoPi * (k + 0.5) / bins;
    double top = -std::numeric_limits<double>::infinity();
    for (int g = 0; g < P; ++g)
      top = std::max(top, learnedProfile.evaluate(psi + partition.phaseOffset(g))[0]);
    const bool contact = k < bins && learnedProfile.evaluate(psi)[0] >= top - kContactTolerance;
    contactFraction += contact ? 1.0 / bins : 0.0;
    if (contact && runStart < 0) runStart = k;
    if (!contact && runStart >= 0) {
      fig5.shadeX(double(runStart) / bins, double(k) / bins);
      runStart = -1;
    }
  }
  fig5.save(opt.out + "/fig5_profile_" + std::to_string(P) + "phase.svg");

  da::io::Json j;
  j["phases"] = P;
  j["epochs"] = epochs;
  j["ellipse_speed_mps"] = vBase;
  j["learned_speed_mps"] = vMine;
  j["speed_ratio"] = vMine / vBase;
  j["learned_contact_fraction"] = contactFraction;
  j["mean_return"] = meanReturn;
  j["best_return"] = bestReturn;
  std::vector<double> lw(learned.data(), learned.data() + kGaussians);
  j["learned_weights_m"] = lw;
  j["ellipse_speed_by_direction_mps"] = speeds(base);
  j["learned_speed_by_direction_mps"] = speeds(mine);
  std::printf(
      "%d-phase: ellipse %.4f m/s, learned %.4f m/s, ratio %.2f (paper: ~1.5); contact %.0f%% of "
      "the cycle\n",
      P, vBase, vMine, vMine / vBase, 100 * contactFraction);
  return j;
}

template <typename Engine>
int exampleMain(const examples::Options& opt) {
  const da::Stopwatch t0;
  const int epochs = opt.quick ? 4 : 40;
  const Grid grid;
  const double side = std::sqrt(9.0 * grid.cellArea());
  const da::ObjectSpec object = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
  da::io::LinePlot curves("REPS learning curves", "epoch", "mean return");
  da::io::LinePlot profiles("learned z profiles", "cycle fraction", "z (mm)");
  std::vector<double> xs;
  da::io::Json summary;
  summary["engine"] = Engine::kName;
  summary["gaussians"] = kGaussians;
  summary["samples_per_epoch"] = kSamplesPerEpoch;
  summary["quick"] = opt.quick;
  da::io::Json gaits = da::io::Json::array();
  gaits.push(learn<Engine, 2>(opt, object, epochs, curves, profiles, xs));
  gaits.push(learn<Engine, 3>(opt, object, epochs, curves, profiles, xs));
  gaits.push(learn<Engine, 4>(opt, object, epochs, curves, profiles, xs));
  summary["gaits"] = gaits;
  summary["wall_seconds"] = t0.seconds();
  summary["interrupted"] = da::interruptRequested();  // Ctrl-C: a partial run
  summary.save(opt.out + "/summary.json");
  curves.save(opt.out + "/learning_curves.svg");
  profiles.save(opt.out + "/profiles.svg");
  std::printf("wrote %s\n", opt.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("learn_gait", [&] {
    examples::Options opt;
    opt.out = "out/learn_gait";
    std::string engine = da::defaultEngine();
    examples::Cli cli("learn_gait", "REPS over the Gaussian z profile (Sec. V, Fig. 5)");
    cli.common(opt).choice("--engine", engine, da::engineNames(), "the physics engine");
    cli.parse(argc, argv);
    return da::withEngine(
        engine, [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(opt); });
  });
}
