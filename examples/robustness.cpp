// deltaarray: simbody
// deltaarray-ctest: --quick --replay 0
//
// Robust manipulation (issue 14, beyond the paper): the paper's attractor, translation
// feedback and the pose controller with and without a fault mask, under dead, stuck and weak
// deltas unknown to the controller, a camera in the loop (30 Hz, 50 ms late, 0.5 mm and 0.5
// degrees of noise, 10 % of frames dropped) instead of perfect sensing, the paper's z-defects,
// and objects that differ from the one the controllers were tuned for (mass, friction, size,
// shape, centre of mass 10 % of the side off the geometric centre).
// The matrix: every fault condition x sensing x z-defects for the nominal object, then every
// other object with no fault, 6 dead and 1 stuck-raised delta, camera on, z-defects off and on.
// The closed loops run a 1.5 mm gait (the attractor the paper's 4 mm one): it rocks the plate
// less, and told of a stuck-raised fingertip the controller carries the plate over it
// (control/lift_over.hpp). Success: the rollout ran to the end and the final position is within
// 0.05 spacings (and, for the pose controllers, the heading within 2 degrees). Writes
// summary.json (`cells`), heatmap.svg, and the paths of the three hardest closed-loop cells.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/kinematics/defects.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/report/task_replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Pose2;
using da::Vec2;

namespace {

using Grid = da::HexGrid8x8;
const da::Ellipse kGait({0.008, 0.004, 0.5});      // the paper's, for the attractor
const da::Ellipse kLowGait({0.008, 0.0015, 0.5});  // the closed loops'
// The policies compared in every cell, in the heat map's column order.
enum Policy : int { kAttractor, kTranslationFeedback, kPose, kPoseFaultMask, kPolicyCount };
const char* const kPolicies[kPolicyCount] = {"attractor", "translation_feedback", "pose",
                                             "pose_fault_mask"};

struct Object {
  std::string name;
  da::ObjectSpec spec;
  double friction = 0.6;
};

struct Condition {
  std::string faults;  // none, 3_dead, 6_dead, 1_stuck_raised, 3_weak
  bool camera = false;
  bool defects = false;
  Object object;
  std::string name() const {
    return faults + (camera ? " cam" : "") + (defects ? " zd" : "") + " " + object.name;
  }
  da::io::Json json() const {
    da::io::Json j;
    j["faults"] = faults;
    j["sensing"] = camera ? "camera" : "perfect";
    j["z_defects"] = defects;
    j["object"] = object.name;
    j["mass_kg"] = object.spec.mass;
    j["friction"] = object.friction;
    j["footprint_cells"] = object.spec.footprintArea() / Grid().cellArea();
    return j;
  }
};

struct Setup {
  examples::Options opt;
  Grid grid;
  int tasks = 20;
  int ticks = 700;
  da::PoseControlSettings settings = da::simulatedPoseControl(4);
  da::CameraLoopOptions camera = da::robustnessCameraLoop();
};

// Runs policy @p policy's jobs on controllers whose field starts as @p field, in the
// condition's scene.
template <typename Engine, typename Field, typename Jobs>
std::vector<da::TranslationOutcome> run(const Setup& x, const Condition& c,
                                        const da::FaultSet& faults, const da::Ellipse& gait,
                                        const Field& field, int policy, const Jobs& jobs) {
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Field>;
  const bool mask = policy == kPoseFaultMask;
  const bool pose = policy == kPose || mask;
  // Told the faults, the controller parks them and carries the plate 1.25 mm clear of a
  // fingertip stuck above the gait.
  da::ControllerOptions options;
  if (mask)
    options.carryHeight =
        da::liftOverHeight(faults, da::supportFloor(kLowGait, da::TwoPhase{}), 0.00125);
  Controller prototype(x.grid, da::TwoPhase{}, gait, field, options);
  if (pose) prototype.setActivation(da::FootprintActivation(c.object.spec, x.settings.activation));
  if (mask) prototype.setFaultMask(faults);
  da::World scene;
  scene.object = c.object.spec;
  scene.contact.staticFriction = c.object.friction;
  scene.contact.dynamicFriction = c.object.friction;
  scene.faults = faults;
  if (c.defects)
    scene.baseZOffsets =
        da::drawBaseZOffsets(Grid::kSize, kGait.lift(), da::Rng::derive(x.opt.seed, 1000)).col(2);
  da::checkEngineAccepts<Engine>(scene, Grid::kSize, Engine::Options::poseControl());
  auto workers =
      da::RolloutWorkers<Controller, da::ArraySimulator<Controller, Engine>>::withEngineArgs(
          x.opt.threads, prototype, scene, Engine::Options::poseControl());
  Jobs all = jobs;  // --replay N: task N keeps its record for its replay page
  const da::report::TaskReplay replay(all, x.opt.replay, x.grid);
  auto out = examples::runTranslations(workers, all, {x.ticks, true});
  // replay_<faults>[_camera][_zd]_<object>_<policy>.html
  const std::string name = c.faults + (c.camera ? "_camera" : "") + (c.defects ? "_zd" : "") + "_" +
                           c.object.name + "_" + kPolicies[policy];
  const std::string replayPath = x.opt.out + "/replay_" + name + ".html";
  if (replay.save(replayPath, workers.controller(0), c.object.spec, out, {name, {}, faults, 4}))
    std::printf("wrote %s\n", replayPath.c_str());
  return out;
}

// One cell: a policy under a condition.
template <typename Engine>
da::io::Json runCell(const Setup& x, const Condition& c, int policy,
                     std::vector<std::vector<double>>& heat, da::report::HardestCells& hardest) {
  const da::FaultSet faults = da::faultCondition(x.grid, c.faults, x.opt.seed);
  const auto tasks = da::faultConditionTasks(x.grid, c.object.spec, faults, x.tasks, x.opt.seed);
  const double radius = c.object.spec.footprintCircumradius();
  const double s = x.grid.spacing();
  auto sensor = [&](const da::PoseTask& t) {
    return da::CameraLoop(x.camera, 0.05, da::Rng::derive(t.seed, 9));
  };
  auto closedLoop = [&](const auto& prototype, auto lawOf) {  // through the camera or not
    return c.camera
               ? run<Engine>(x, c, faults, kLowGait, prototype, policy,
                             da::sensedPoseJobs(tasks, lawOf, sensor))
               : run<Engine>(x, c, faults, kLowGait, prototype, policy, da::poseJobs(tasks, lawOf));
  };
  std::vector<da::TranslationOutcome> out;
  if (policy == kAttractor)
    out = run<Engine>(x, c, faults, kGait, da::RadialAttractor(Vec2::Zero(), 2.0, 2.0), policy,
                      da::translationJobs(tasks, [](const da::PoseTask& t) {
                        return da::RadialAttractor(t.goal.position(), 2.0, 2.0);
                      }));
  else if (policy == kTranslationFeedback)
    out = closedLoop(da::PositionFeedback(Vec2::Zero(), 3.0, 0.05), [](const da::PoseTask& t) {
      return da::PositionFeedback(t.goal.position(), 3.0, 0.05);
    });
  else
    out = closedLoop(da::PoseFeedback(Pose2(), x.settings.maxSpeed, radius, x.settings.law),
                     [&](const da::PoseTask& t) {
                       return da::PoseFeedback(t.goal, x.settings.maxSpeed, radius, x.settings.law);
                     });
  const bool controlsHeading = policy == kPose || policy == kPoseFaultMask;
  const double headingTolerance = controlsHeading ? 2.0 * da::kRadPerDeg : da::kPi;
  const double period = policy == kAttractor ? kGait.period() : kLowGait.period();
  const da::PoseEvaluation ev =
      da::evaluatePoses(out, tasks, 4, da::PoseTolerance{0.05 * s, headingTolerance}, period);
  da::io::Json j = da::report::poseEvaluationJson(ev, s);  // errors, success_rate, tasks
  j["condition"] = c.json();
  j["policy"] = kPolicies[policy];
  std::map<std::string, int> failed = ev.statuses;  // by status, the ok ones left out
  failed.erase("ok");
  j["failed"] = failed;
  heat.back().push_back(ev.successRate());
  if (policy != kAttractor)  // the closed loops' cells, for the figures of the hardest
    hardest.offer(c.name() + " " + kPolicies[policy], c.object.spec, faults, ev, tasks, out);
  std::fprintf(
      stderr,
      "%-15s %-7s %-3s %-9s %-21s success %.2f, %.4f ± %.4f spacings, %.2f deg, failed %d; "
      "last cycle: mean %.4f, max %.4f spacings, max heading %.2f deg\n",
      c.faults.c_str(), c.camera ? "camera" : "perfect", c.defects ? "zd" : "",
      c.object.name.c_str(), kPolicies[policy], ev.successRate(), ev.position.mean / s,
      ev.position.stddev / s, ev.heading.mean * da::kDegPerRad, ev.position.failed,
      ev.lastCycleMeanPosition.mean / s, ev.lastCycleMaxPosition.mean / s,
      ev.lastCycleMaxHeading.mean * da::kDegPerRad);
  return j;
}

template <typename Engine>
int exampleMain(Setup& x, const std::string& matrix, const std::string& only) {
  if (x.opt.quick) {
    x.tasks = 1;
    x.ticks = 150;
  }
  const da::Stopwatch t0;
  const double cell = x.grid.cellArea();
  const double side = std::sqrt(9.0 * cell);
  const Object nominal{"nominal", da::ObjectSpec::cuboid(side, side, 0.01, 0.1)};
  std::vector<Object> others = {
      {"heavy_0.5kg", da::ObjectSpec::cuboid(side, side, 0.01, 0.5)},
      {"light_0.05kg", da::ObjectSpec::cuboid(side, side, 0.01, 0.05)},
      {"slippery_mu0.3", nominal.spec, 0.3},
      {"grippy_mu1.0", nominal.spec, 1.0},
      {"small_6cells", da::ObjectSpec::cuboid(std::sqrt(6 * cell), std::sqrt(6 * cell), 0.01, 0.1)},
      {"large_20cells",
       da::ObjectSpec::cuboid(std::sqrt(20 * cell), std::sqrt(20 * cell), 0.01, 0.1)},
      {"disk_9cells", da::ObjectSpec::disk(std::sqrt(9 * cell / da::kPi), 0.01, 0.1)},
      {"com_offset_10pct", nominal.spec.withComOffset(da::Vec3(0.1 * side, 0.0, 0.0))}};
  std::vector<Condition> conditions;
  for (const char* f : {"none", "3_dead", "6_dead", "1_stuck_raised", "3_weak"})
    for (bool camera : {false, true})
      for (bool defects : {false, true})
        if (matrix != "objects") conditions.push_back({f, camera, defects, nominal});
  for (const Object& o : others)
    for (const char* f : {"none", "6_dead", "1_stuck_raised"})
      for (bool defects : {false, true})
        if (matrix != "nominal") conditions.push_back({f, true, defects, o});
  // --quick: one of each kind. The nominal conditions are in the order faults, camera,
  // z-defects (4 per fault kind): [0] none, [5] 3_dead with z-defects, [13] 1_stuck_raised
  // with z-defects, all with perfect sensing; and the last, another object with a camera.
  if (x.opt.quick) conditions = {conditions[0], conditions[5], conditions[13], conditions.back()};
  if (only != "all")
    conditions.erase(std::remove_if(conditions.begin(), conditions.end(),
                                    [&](const Condition& c) { return c.faults != only; }),
                     conditions.end());

  da::io::Json summary;
  da::io::Json cells = da::io::Json::array();
  std::vector<std::vector<double>> heat;
  std::vector<std::string> rows;
  da::report::HardestCells hardest(3, 4);  // with their first four missed tasks
  for (const Condition& c : conditions) {
    heat.emplace_back();
    rows.push_back(c.name());
    for (int p = 0; p < kPolicyCount; ++p) {
      if (p == kAttractor && c.camera) {  // open loop: the camera changes nothing, not run again
        heat.back().push_back(std::nan(""));
        continue;
      }
      cells.push(runCell<Engine>(x, c, p, heat, hardest));
    }
  }
  summary["engine"] = Engine::kName;
  summary["cells"] = cells;
  summary["tasks_per_cell"] = x.tasks;
  summary["ticks"] = x.ticks;
  summary["camera_rate_hz"] = x.camera.camera.rate;
  summary["camera_latency_s"] = x.camera.camera.latency;
  summary["camera_dropout"] = x.camera.camera.dropoutProbability;
  summary["wall_seconds"] = t0.seconds();
  summary["interrupted"] = da::interruptRequested();  // Ctrl-C: a partial run
  summary.save(x.opt.out + "/summary.json");
  da::io::saveHeatMap(x.opt.out + "/heatmap.svg", heat, rows, {kPolicies, kPolicies + kPolicyCount},
                      "success rate (conditions x policies)");
  hardest.save(x.opt.out + "/hardest_", x.grid, "outlines every 4 s, faulty cells shaded", 4.0);
  std::printf("wrote %s (%zu conditions x 4 policies, %d tasks each) in %.0f s\n",
              x.opt.out.c_str(), conditions.size(), x.tasks, t0.seconds());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("robustness", [&] {
    Setup x;
    std::string engine = da::defaultEngine();
    x.opt.out = "out/robustness";
    std::string matrix = "all";
    std::string only = "all";
    examples::Cli cli("robustness", "faults, a camera and object variation (issue 14)");
    cli.common(x.opt, examples::kAllCommon | examples::kReplay)
        .choice("--matrix", matrix, {"nominal", "objects", "all"},
                "the nominal object's conditions, the other objects', or both")
        .choice("--faults", only, {"all", "none", "3_dead", "6_dead", "1_stuck_raised", "3_weak"},
                "only the conditions with these faults")
        .choice("--engine", engine, da::engineNames(), "the physics engine");
    cli.parse(argc, argv);
    return da::withEngine(engine, [&](auto tag) {
      return exampleMain<typename decltype(tag)::Engine>(x, matrix, only);
    });
  });
}
