// deltaarray: simbody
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
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/learning/learning.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/simbody/simbody.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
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

// Reward factors, chosen so that each term is of order one for the ellipse gait:
// 1 cm/s of speed, 2 mm of vertical deviation and 1 m/s^2 of peak acceleration.
struct Reward {
  double c1 = 1.0 / 0.01;   // per m/s
  double c2 = 0.5 / 0.002;  // per m
  double c3 = 0.5 / 1.0;    // per m/s^2
  double failed = -3.0;     // a rollout that tipped, diverged or left the array
};

struct Episode {
  bool ok = false;
  double ret = 0.0, speed = 0.0, vertical = 0.0, accel = 0.0;
};

template <int P>
struct Experiment {
  using Controller = da::ArrayController<Grid, da::PhasePartition<P>, Traj, da::UniformField>;
  using Simulator = da::simbody::ArraySimulator<Controller>;
  struct Worker {
    Controller controller;
    std::unique_ptr<Simulator> sim;
    Worker(const Grid& g, const da::ObjectSpec& o)
        : controller(g, da::PhasePartition<P>{}, Traj::fromEllipse(kEllipse),
                     da::UniformField::fromAngle(0.0, 1.0)) {
      sim = std::make_unique<Simulator>(controller, o);
    }
  };

  const Grid grid;
  da::ObjectSpec object;
  Reward reward;
  int ticks;
  std::vector<std::unique_ptr<Worker>> workers;

  Experiment(const da::ObjectSpec& o, int ticks_, unsigned threads) : object(o), ticks(ticks_) {
    for (unsigned t = 0; t < threads; ++t)
      workers.push_back(std::make_unique<Worker>(grid, object));
  }

  // One episode: translation along direction theta from the far side of the array.
  Episode run(Worker& w, const Weights& weights, double theta) const {
    w.controller.trajectory().profile().setWeights(weights);
    w.controller.field() = da::UniformField::fromAngle(theta, 1.0);  // saturated: full stroke
    const Vec2 u(std::cos(theta), std::sin(theta));
    const Vec2 mid = grid.bounds().center();
    da::RolloutRequest req;
    req.start.position = mid - 0.07 * u;
    req.ticks = ticks;
    req.metrics.direction = u;
    req.metrics.spacing = grid.spacing();
    req.metrics.skipTime = 0.5;  // let the dropped object settle
    const da::RolloutResult r = w.sim->rollout(req);
    Episode e;
    // An object carried off the array's edge still moved as the gait made it: measure the
    // part before it left. Tipping or divergence is a failed episode.
    std::optional<da::ObjectMetrics> metrics = r.metrics;
    if (r.status == da::RolloutStatus::kLeftArray && r.trajectory.size() > 20)
      metrics = da::computeMetrics(r.trajectory, req.metrics);
    e.ok = metrics.has_value();
    if (!e.ok) {
      e.ret = reward.failed;
      return e;
    }
    const auto& m = *metrics;
    e.speed = m.averageSpeedAlong;
    e.vertical = m.maxVerticalDeviation;
    e.accel = m.maxAcceleration;
    e.ret = reward.c1 * e.speed - reward.c2 * e.vertical - reward.c3 * e.accel;
    return e;
  }

  // Evaluates @p weights in three directions (0, 60, 120 degrees) in parallel.
  std::vector<Episode> evaluate(const Weights& weights, unsigned threads) {
    std::vector<Episode> out(3);
    da::parallelFor(3, {threads}, [&](long k, unsigned wk) {
      out[static_cast<std::size_t>(k)] =
          run(*workers[wk], weights, static_cast<double>(k) * da::kPi / 3.0);
    });
    return out;
  }
};

double meanSpeed(const std::vector<Episode>& es) {
  double s = 0;
  int n = 0;
  for (const auto& e : es)
    if (e.ok) s += e.speed, ++n;
  return n ? s / n : std::numeric_limits<double>::quiet_NaN();
}

template <int P>
da::io::Json learn(const examples::Options& opt, const da::ObjectSpec& object, int epochs,
                   da::io::LinePlot& curves, da::io::LinePlot& profiles, std::vector<double>& xs) {
  Experiment<P> ex(object, 50, opt.threads);  // 2.5 s: the object stays on the array
  const Weights start = Traj::Profile::ellipseWeights(kEllipse.lift());
  da::RepsOptions ro;
  ro.epsilon = 0.5;
  ro.samplesPerEpoch = 5;  // the paper's setting
  ro.reuseEpochs = 2;      // weight the two previous epochs too (docs/results.md)
  ro.covarianceFloor = std::pow(0.02 * kEllipse.lift(), 2);
  da::Reps reps(da::GaussianPolicy::isotropic(start, 0.3 * kEllipse.lift()), ro,
                da::Rng::derive(opt.seed, static_cast<std::uint64_t>(P)));
  std::vector<double> epochAxis, meanReturn, bestReturn;
  da::ProgressReporter progress(std::to_string(P) + "-phase REPS", epochs);
  for (int e = 0; e < epochs; ++e) {
    const Eigen::MatrixXd& w = reps.ask();
    Eigen::VectorXd returns(w.cols());
    da::parallelFor(w.cols(), {opt.threads}, [&](long k, unsigned wk) {
      // Episodes alternate direction so the gait does not overfit one heading.
      returns[k] =
          ex.run(*ex.workers[wk], w.col(k), static_cast<double>((e + k) % 3) * da::kPi / 3.0).ret;
    });
    const da::RepsUpdate up = reps.tell(returns);
    epochAxis.push_back(e);
    meanReturn.push_back(up.meanReturn);
    bestReturn.push_back(reps.bestReturn());
    progress.advance();
  }
  const Weights learned = reps.policy().mean();
  const auto base = ex.evaluate(start, opt.threads);
  const auto mine = ex.evaluate(learned, opt.threads);
  const double vBase = meanSpeed(base), vMine = meanSpeed(mine);
  curves.add(std::to_string(P) + "-phase mean return", epochAxis, meanReturn);

  // Profiles over one cycle (Fig. 5), with the contact period of the learned gait.
  const Traj::Profile learnedProfile(learned), ellipseProfile(start);
  std::vector<double> zl, ze;
  xs.clear();
  for (int k = 0; k <= 200; ++k) {
    const double psi = da::kTwoPi * k / 200.0;
    xs.push_back(k / 200.0);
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
  // fingertips, so group 0 carries it where its fingertip is within 0.3 mm of the highest
  // fingertip of all groups.
  const da::PhasePartition<P> partition;
  double contactFraction = 0;
  const int bins = 200;
  int runStart = -1;
  for (int k = 0; k <= bins; ++k) {
    const double psi = da::kTwoPi * (k + 0.5) / bins;
    double top = -1e9;
    for (int g = 0; g < P; ++g)
      top = std::max(top, learnedProfile.evaluate(psi + partition.phaseOffset(g))[0]);
    const bool contact = k < bins && learnedProfile.evaluate(psi)[0] >= top - 3e-4;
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
  std::vector<double> ev, lv;
  for (const auto& e : base)
    ev.push_back(e.ok ? e.speed : std::numeric_limits<double>::quiet_NaN());
  for (const auto& e : mine)
    lv.push_back(e.ok ? e.speed : std::numeric_limits<double>::quiet_NaN());
  j["ellipse_speed_by_direction_mps"] = ev;
  j["learned_speed_by_direction_mps"] = lv;
  std::printf(
      "%d-phase: ellipse %.4f m/s, learned %.4f m/s, ratio %.2f (paper: ~1.5); contact %.0f%% of "
      "the cycle\n",
      P, vBase, vMine, vMine / vBase, 100 * contactFraction);
  return j;
}

int exampleMain(int argc, char** argv) {
  const auto opt =
      examples::parseCommon("learn_gait", argc, argv, "out/learn_gait",
                            "learn_gait: REPS over the Gaussian z profile (Sec. V, Fig. 5)");
  const auto t0 = std::chrono::steady_clock::now();
  const int epochs = opt.quick ? 4 : 40;
  const Grid grid;
  const double side = std::sqrt(9.0 * grid.cellArea());
  const da::ObjectSpec object = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
  da::io::LinePlot curves("REPS learning curves", "epoch", "mean return");
  da::io::LinePlot profiles("learned z profiles", "cycle fraction", "z (mm)");
  std::vector<double> xs;
  da::io::Json summary;
  summary["gaussians"] = kGaussians;
  summary["samples_per_epoch"] = 5;
  summary["quick"] = opt.quick;
  da::io::Json gaits = da::io::Json::array();
  gaits.push(learn<2>(opt, object, epochs, curves, profiles, xs));
  gaits.push(learn<3>(opt, object, epochs, curves, profiles, xs));
  gaits.push(learn<4>(opt, object, epochs, curves, profiles, xs));
  summary["gaits"] = gaits;
  summary["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.save(opt.out + "/summary.json");
  curves.save(opt.out + "/learning_curves.svg");
  profiles.save(opt.out + "/profiles.svg");
  std::printf("wrote %s\n", opt.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("learn_gait", [&] { return exampleMain(argc, argv); });
}
