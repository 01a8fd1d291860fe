// deltaarray: simbody
// deltaarray-ctest: --quick --replay 0
//
// Detecting unknown faults (issue 14): the pose controller (footprint activation, camera)
// carries the 9-cell plate through random pose tasks among dead, weak or stuck-raised deltas
// it is not told of; AnomalyMonitors rank the deltas from the plate's response (camera, and
// perfect sensing). Per condition, without and with a probe (ProbedField): the share of the
// observed true faults in the top k (k = their number, 2k), chance, precision, and the pose
// tasks' success and error. Writes summary.json, hit_rates.svg and scores.svg.
#include <deltaarray/control/anomaly_score.hpp>
#include <deltaarray/deltaarray.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/report/task_replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/fault_conditions.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Pose2;
using da::Vec2;

namespace {

using Grid = da::HexGrid8x8;
using Law = da::ProbedField<da::PoseFeedback>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Law>;
using Monitor = da::AnomalyMonitor<Controller>;
const da::Ellipse kGait({0.008, 0.004, 0.5});
constexpr double kTick = 0.05;  // s, the scene's control tick (World::tickLength)
constexpr int kSymmetry = 4;    // the square plate looks the same after a quarter turn

// The two sensings each rollout's deltas are ranked under (Detector::monitors).
enum Sensing : int { kPerfect, kCamera, kSensings };

struct Setup {
  examples::Options opt;
  Grid grid;
  int tasks = 20;
  int ticks = 700;
  bool effectRank = false;
  double amplitude = 0.01;  // probe speed, m/s
  double until = 0.5;       // the probe is on for this share of the rollout
  da::AnomalyMonitorOptions monitor;
  da::PoseControlSettings settings = da::simulatedPoseControl(kSymmetry);
  da::CameraLoopOptions camera = da::robustnessCameraLoop();
  double side = std::sqrt(9.0 * grid.cellArea());  // the nominal plate: 9 cells, 0.1 kg
  da::ObjectSpec object = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
};

// One rollout's camera loop (the law's sensing) and a monitor per sensing (perfect, camera).
struct Detector {
  Detector(const Setup& x, const Controller& c, const da::PoseTask& t)
      : camera(x.camera, kTick, da::Rng::derive(t.seed, 9)),
        monitors{{Monitor(c, x.object, x.monitor), Monitor(c, x.object, x.monitor)}} {
    camera.step(0.0, t.start);
    monitors[kPerfect].start(0.0, t.start);
    monitors[kCamera].start(0.0, t.start);
  }
  da::CameraLoop camera;
  std::array<Monitor, kSensings> monitors;
};

// After every tick, before the law measures (the field is still the one that drove it): the
// monitors record it, seen perfectly and through the camera (the controller saw the truth).
void feedback(Detector& d, const da::ObjectSample& s, Law& law) {
  const Pose2 truth(s.position.x(), s.position.y(), s.heading());
  const std::optional<Pose2> seen = d.camera.step(s.t, truth);
  d.monitors[kPerfect].tick(law, s.t, truth, truth,
                            da::Twist2(s.linearVelocity.head<2>(), s.angularVelocity.z()));
  d.monitors[kCamera].tick(law, s.t, truth, d.camera.estimator());
  if (seen) law.measure(*seen);
  law.setTime(s.t);  // the next tick's probe
}

// Sums over the deltas of one health (the true faults, or the healthy deltas) of every task.
struct DeltaSums {
  double count = 0;
  double effectiveness = 0;
  double excitation = 0;
};

// Hits of one sensing over a cell's tasks (those with an observed true fault), and the mean
// estimates of the true faults and of the healthy deltas (the instrumented reason).
// With @p shown, the scores of the first task with an observed fault go there.
da::io::Json hitsJson(const Setup& x, const std::vector<std::shared_ptr<Detector>>& ds,
                      const da::FaultSet& faults, Sensing sensing, double& hitRate,
                      std::vector<double>* shown = nullptr) {
  // Sums over the tasks with an observed fault: hit rates and chance in the top k and 2k.
  double hitsTopK = 0;
  double hitsTop2k = 0;
  double chanceTopK = 0;
  double chanceTop2k = 0;
  double precisionTop2k = 0;
  DeltaSums faulty;
  DeltaSums healthy;
  int n = 0;
  int truths = 0;
  for (const auto& d : ds) {
    const da::DeltaAnomalyScore<Grid>& sc = d->monitors[static_cast<std::size_t>(sensing)].score();
    std::vector<int> rank = sc.ranking();
    if (x.effectRank)
      std::stable_sort(rank.begin(), rank.end(),
                       [&](int a, int b) { return sc.effect()(a) > sc.effect()(b); });
    for (int i : rank) {
      DeltaSums& sums = faults.faulty(i) ? faulty : healthy;
      sums.count += 1;
      sums.effectiveness += sc.effectiveness()(i);
      sums.excitation += sc.excitation(i);
    }
    const std::vector<int> truth = faults.faultyDeltas();
    const int m = da::topKHits(rank, truth, 0).truths;
    if (m == 0) continue;
    if (shown && shown->empty())
      shown->assign(sc.scores().data(), sc.scores().data() + Grid::kSize);
    const da::TopKHits topK = da::topKHits(rank, truth, m);
    const da::TopKHits top2k = da::topKHits(rank, truth, 2 * m);
    hitsTopK += topK.hitRate();
    hitsTop2k += top2k.hitRate();
    chanceTopK += topK.chance();
    chanceTop2k += top2k.chance();
    precisionTop2k += top2k.precision();
    ++n;
    truths += m;
  }
  const double w = std::max(n, 1);
  hitRate = hitsTopK / w;
  da::io::Json j;
  j["tasks_with_observed_faults"] = n;
  j["observed_faults"] = truths;
  j["hit_rate_top_k"] = hitRate;
  j["hit_rate_top_2k"] = hitsTop2k / w;
  j["chance_top_k"] = chanceTopK / w;
  j["chance_top_2k"] = chanceTop2k / w;
  // (At k, precision is the hit rate: k is the number of true faults.)
  j["precision_top_2k"] = precisionTop2k / w;
  j["faulty_mean_effectiveness"] = faulty.effectiveness / std::max(faulty.count, 1.0);
  j["faulty_mean_excitation"] = faulty.excitation / std::max(faulty.count, 1.0);
  j["healthy_mean_effectiveness"] = healthy.effectiveness / std::max(healthy.count, 1.0);
  j["healthy_mean_excitation"] = healthy.excitation / std::max(healthy.count, 1.0);
  return j;
}

struct Cell {
  da::io::Json json;
  double hit[kSensings] = {0, 0};
  std::vector<double> shown;  // camera scores of the first task with an observed fault
};

template <typename Engine>
Cell runCell(const Setup& x, const std::string& fault, bool probe) {
  const da::FaultSet faults = da::faultCondition(x.grid, fault, x.opt.seed);
  const auto tasks = da::faultConditionTasks(x.grid, x.object, faults, x.tasks, x.opt.seed);
  const double radius = x.object.footprintCircumradius();
  const double s = x.grid.spacing();
  auto law = [&](const Pose2& goal, std::uint64_t seed) {
    return Law(da::PoseFeedback(goal, x.settings.maxSpeed, radius, x.settings.law),
               {probe ? x.amplitude : 0.0, kGait.period(), x.until * x.ticks * kTick, seed});
  };
  Controller prototype(x.grid, da::TwoPhase{}, kGait, law(Pose2(), 0));
  prototype.setActivation(da::FootprintActivation(x.object, x.settings.activation));
  std::vector<std::shared_ptr<Detector>> ds;
  std::vector<da::TranslationJob<Law>> jobs(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    auto d = std::make_shared<Detector>(x, prototype, tasks[k]);
    ds.push_back(d);
    jobs[k].start = tasks[k].start.position();
    jobs[k].startYaw = tasks[k].start.yaw;
    jobs[k].field = law(tasks[k].goal, da::Rng::derive(tasks[k].seed, 21));
    jobs[k].field->measure(tasks[k].start);
    jobs[k].feedback = [d](const da::ObjectSample& smp, Law& f) { feedback(*d, smp, f); };
    jobs[k].stopWhen = [d](const da::ObjectSample& smp) { return d->camera.lostReason(smp.t); };
  }
  da::World scene;
  scene.object = x.object;
  scene.faults = faults;
  da::checkEngineAccepts<Engine>(scene, Grid::kSize, Engine::Options::poseControl());
  auto workers =
      da::RolloutWorkers<Controller, da::ArraySimulator<Controller, Engine>>::withEngineArgs(
          x.opt.threads, prototype, scene, Engine::Options::poseControl());
  // --replay N: replay_<faults>_probe_<on|off>.html, the faults drawn (the controller does not
  // know them)
  const da::report::TaskReplay replay(jobs, x.opt.replay, x.grid);
  // Not examples::runTranslations: the detectors the jobs feed are read below, and only
  // outcomes travel between MPI ranks; under mpirun every rank runs every job.
  const auto out = da::runTranslations(workers, jobs, {x.ticks, true});
  const std::string name = fault + "_probe_" + (probe ? "on" : "off");
  const std::string page = x.opt.out + "/replay_" + name + ".html";
  if (replay.save(page, workers.controller(0), x.object, out, tasks,
                  {"fault_detection, " + name, {}, faults, kSymmetry}))
    std::printf("wrote %s\n", page.c_str());
  const da::PoseEvaluation ev =
      da::evaluatePoses(out, tasks, kSymmetry, da::PoseTolerance{0.05 * s, 2.0 * da::kRadPerDeg});
  Cell c;
  c.json = da::report::poseEvaluationJson(ev, s);
  c.json["faults"] = fault;
  c.json["probe"] = probe;
  c.json["perfect"] = hitsJson(x, ds, faults, kPerfect, c.hit[kPerfect]);
  c.json["camera"] = hitsJson(x, ds, faults, kCamera, c.hit[kCamera], &c.shown);
  std::fprintf(stderr, "%-15s probe %-3s hit@k perfect %.2f camera %.2f | success %.2f, %.4f sp\n",
               fault.c_str(), probe ? "on" : "off", c.hit[kPerfect], c.hit[kCamera],
               ev.successRate(), ev.position.mean / s);
  return c;
}

template <typename Engine>
int exampleMain(Setup& x, const std::string& motion, const std::string& only, unsigned window,
                unsigned tasks, bool flat) {
  x.monitor.velocity = motion == "velocity";
  x.monitor.window = static_cast<int>(window);
  x.tasks = x.opt.quick ? 2 : static_cast<int>(tasks);
  if (x.opt.quick) x.ticks = 200;
  x.monitor.score.loadSharing = !flat;
  std::vector<std::string> conditions = {"3_dead", "6_dead", "3_weak", "1_stuck_raised"};
  if (only != "all" || x.opt.quick) conditions = {x.opt.quick ? "6_dead" : only};
  const da::Stopwatch t0;
  da::io::Json summary;
  summary["engine"] = Engine::kName;
  da::io::Json cells = da::io::Json::array();
  // The heat map's columns, per condition (their labels at saveHeatMap below).
  enum HeatColumn : int {
    kPerfectOff,
    kPerfectProbe,
    kCameraOff,
    kCameraProbe,
    kChance,
    kHeatColumns
  };
  std::vector<std::vector<double>> heat;
  std::vector<double> shown;
  for (const std::string& c : conditions) {
    heat.emplace_back(kHeatColumns, 0.0);
    for (bool probe : {false, true}) {
      Cell r = runCell<Engine>(x, c, probe);
      cells.push(r.json);
      heat.back()[probe ? kPerfectProbe : kPerfectOff] = r.hit[kPerfect];
      heat.back()[probe ? kCameraProbe : kCameraOff] = r.hit[kCamera];
      heat.back()[kChance] = r.json["camera"]["chance_top_k"].number();
      if (probe && shown.empty()) shown = r.shown;
    }
  }
  summary["cells"] = cells;
  summary["motion"] = motion + (x.monitor.velocity ? "" : " per " + std::to_string(window));
  summary["probe_amplitude_m_per_s"] = x.amplitude;
  summary["probe_until_share"] = x.until;
  summary["ridge"] = x.monitor.score.ridge;
  summary["load_sharing"] = x.monitor.score.loadSharing;
  summary["drag"] = x.monitor.score.drag;
  summary["rank_by"] = x.effectRank ? "effect" : "standard_errors";
  summary["ticks"] = x.ticks;
  summary["wall_seconds"] = t0.seconds();
  summary["interrupted"] = da::interruptRequested();  // Ctrl-C: a partial run
  summary.save(x.opt.out + "/summary.json");
  da::io::saveHeatMap(x.opt.out + "/hit_rates.svg", heat, conditions,
                      {"perfect", "perfect, probe", "camera", "camera, probe", "chance"},
                      "share of the observed true faults ranked in the top k (k = their number)");
  da::io::SvgCanvas svg = da::io::arrayCanvas(x.grid, 520.0, 0.01, 24.0);
  shown.resize(Grid::kSize, 0.0);               // none when no task observed a fault
  da::io::drawDeltaScores(svg, x.grid, shown);  // the top score full red, the higher written
  for (int i : da::faultCondition(x.grid, conditions.front(), x.opt.seed).faultyDeltas())
    svg.circle(x.grid.center(i) + Vec2(0.0, 0.008), 0.004, "#111");
  svg.textPx(Vec2(20, svg.height() - 10),
             conditions.front() + ", probe, camera: a task's scores (std. errors); dots: faults");
  svg.save(x.opt.out + "/scores.svg");
  std::printf("wrote %s in %.0f s\n", x.opt.out.c_str(), t0.seconds());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("fault_detection", [&] {
    Setup x;
    std::string engine = da::defaultEngine();
    x.opt.out = "out/fault_detection";
    std::string motion = "displacement";
    std::string only = "all";
    unsigned window = 1;
    unsigned tasks = 20;
    bool flat = false;
    examples::Cli cli("fault_detection", "per-delta anomaly scores of unknown faults (issue 14)");
    cli.common(x.opt, examples::kAllCommon | examples::kReplay)
        .choice("--motion", motion, {"displacement", "velocity"},
                "pose differences over windows, or velocities")
        .integer("--window", window, 1u, 100u, "TICKS", "ticks per displacement window")
        .real("--amplitude", x.amplitude, 0.0, 0.05, "m/s", "probe speed")
        .real("--until", x.until, 0.0, 1.0, "", "share of the rollout the probe is on for")
        .real("--ridge", x.monitor.score.ridge, 1e-6, 1e3, "", "ridge towards healthy")
        .flag("--flat", flat, "equal load shares")
        .flag("--drag", x.monitor.score.drag, "fit the free drag")
        .flag("--rank-effect", x.effectRank, "rank by |1 - e|, not by standard errors")
        .integer("--tasks", tasks, 1u, 1000u, "N", "pose tasks per condition")
        .choice("--faults", only, {"all", "3_dead", "6_dead", "3_weak", "1_stuck_raised"},
                "one condition")
        .choice("--engine", engine, da::engineNames(), "the physics engine");
    cli.parse(argc, argv);
    return da::withEngine(engine, [&](auto tag) {
      return exampleMain<typename decltype(tag)::Engine>(x, motion, only, window, tasks, flat);
    });
  });
}
