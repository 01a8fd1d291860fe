// deltaarray: simbody
// deltaarray-ctest: --quick --replay 0
//
// Hybrid control with raised wall deltas (paper Sec. VI-B, Fig. 8), and beyond it. A dataset
// of random stop points, each with its corner fixture (tasks/wall_design.hpp); three inverse
// models from the same rollouts: the paper's MLP (goal -> velocity tables + binary wall mask),
// a well-posed MLP (start, goal -> the fixture's stop point) and a distal teacher (that MLP
// refined through a learned forward model); all evaluated on fresh tasks beside the designed
// fixture, a single designed wall and the attractor with and without footprint activation.
// The wall gait lifts 1.5 mm, not 4 (docs/results.md, "Hybrid walls": rocking and dives).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/learning/learning.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/report/task_replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
namespace nn = deltaarray::nn;
using da::Vec2;

namespace {

using Grid = da::HexGrid8x8;
using Table = da::GridTableField<Grid>;
using Field = da::WallTableField<Grid>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Field>;
template <typename Engine>
using Workers = da::RolloutWorkers<Controller, da::ArraySimulator<Controller, Engine>>;
using Job = da::TranslationJob<Field>;
constexpr double kGain = 2.0;
constexpr double kTipRadius = 0.006;           // the scene's default fingertip radius
constexpr double kFingertipForceLimit = 20.0;  // N, about 20x the plate's weight
const da::Ellipse kWallGait({0.008, 0.0015, 0.5});

// The policies evaluated, in the table's order: the three learned ones, (a), (b) and (d)
// below; the designed fixtures; the attractor without walls.
enum Policy : int {
  kLearnedWallsMlp,      // (a) the paper's MLP: velocity tables and a binary wall mask
  kLearnedCornerMlp,     // (b) the well-posed MLP's stop point, its corner fixture
  kLearnedCornerDistal,  // (d) the distal teacher's stop point, its corner fixture
  kDesignedCornerWalls,  // the corner fixture designed for the goal itself
  kDesignedSingleWall,   // one wall across the approach (singleWall)
  kAttractorNoWalls,
  kAttractorFootprint,  // with footprint activation: only the deltas under the object move
  kPolicies
};
const char* const kPolicyName[kPolicies] = {
    "learned_walls_mlp",    "learned_corner_mlp", "learned_corner_distal", "designed_corner_walls",
    "designed_single_wall", "attractor_no_walls", "attractor_footprint"};
constexpr int kWallPolicies = kAttractorNoWalls;  // the first ones raise walls (Fig. 8)
constexpr std::size_t kFig8Tasks = 4;             // Fig. 8 draws the first tasks of each

Table attractorTable(const Grid& grid, const Vec2& c) {
  return Table::sample(grid, da::RadialAttractor(c, kGain, kGain));
}
Field fixture(const Grid& grid, const da::CornerWalls& w) {
  return da::withWalls(attractorTable(grid, w.attractorCenter), w.mask);
}
Field plain(const Grid& grid, const Vec2& c) {
  return da::withWalls(attractorTable(grid, c), da::WallMask(Grid::kSize));
}

// The paper's continuous variant as we first built it: one wall across the approach just
// beyond the goal, its tips shifted onto the line, the attractor behind it.
Field singleWall(const Grid& grid, const Vec2& start, const Vec2& goal, double halfSide) {
  const da::Wall w = da::stopWall(grid, start, goal, halfSide + kTipRadius, 2.0 * grid.spacing());
  return da::withWalls(attractorTable(grid, goal + 2.0 * halfSide * w.normal),
                       da::wallMask(grid, w, true, 0.0, 0.45 * grid.spacing()));
}

template <typename Engine>
int exampleMain(const examples::Options& opt) {
  const da::Stopwatch t0;
  const int nData = opt.quick ? 16 : 2000;
  const int nEval = opt.quick ? 3 : 20;
  const int epochs = opt.quick ? 100 : 400;
  da::TranslationOptions runOptions;
  // --quick checks the plumbing (the dataset, every model, every policy): rollouts of 100
  // ticks, 5 s (200 cost 5.6 CPU s for the run, 100 2.4, clang -O1).
  runOptions.ticks = opt.quick ? 100 : 400;

  const Grid grid;
  const double side = std::sqrt(9.0 * grid.cellArea());
  const double halfSide = 0.5 * side;
  const da::ObjectSpec object = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
  const da::TaskRegion region(grid, halfSide + 0.005);
  const da::CornerWallOptions corner;
  constexpr double kStartClearance = 0.003;  // m between a wall tip and the start footprint
  da::World scene;
  scene.object = object;
  scene.yield.maxForce = kFingertipForceLimit;  // docs/physics.md, "Jams against raised walls"
  da::ControllerOptions wallOptions;
  wallOptions.wallHeight = 0.010;
  const Controller prototype(grid, da::TwoPhase{}, kWallGait, plain(grid, Vec2::Zero()),
                             wallOptions);
  // A world the engine cannot represent is refused here, first.
  da::checkEngineAccepts<Engine>(scene, Grid::kSize, typename Engine::Options{});
  Workers<Engine> workers = Workers<Engine>::withEngineArgs(opt.threads, prototype, scene);
  Controller footprinted = prototype;  // only the deltas under the object move
  footprinted.setActivation(da::FootprintActivation(object));
  Workers<Engine> footprintWorkers =
      Workers<Engine>::withEngineArgs(opt.threads, footprinted, scene);

  // ---- dataset: random start and stop point, the corner fixture designed for it ----------
  const auto samples = da::sampleCornerWallTasks(grid, region, nData, opt.seed, 3 * grid.spacing(),
                                                 object, 0.0, kTipRadius, kStartClearance, corner);
  std::vector<Job> jobs(samples.size());
  std::vector<da::TranslationTask> dataTasks(samples.size());  // start, the fixture's stop point
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (!samples[k]) {
      jobs[k].skipReason = "no_wall_found";
      continue;
    }
    dataTasks[k] = {samples[k]->start, samples[k]->walls.goal};
    jobs[k].start = samples[k]->start;
    jobs[k].field = fixture(grid, samples[k]->walls);
  }
  da::ProgressReporter progress("wall dataset", nData);
  const auto out = examples::runTranslations(workers, jobs, runOptions, &progress);
  const auto invalid = static_cast<int>(std::count(samples.begin(), samples.end(), std::nullopt));
  // The paper's target: the fixture's attractor table and wall mask (1 where raised).
  const da::InverseDataset dataset = da::makeInverseDataset(
      out, [&](int k) { return da::encodeWallTable(*jobs[static_cast<std::size_t>(k)].field); });
  const auto n = dataset.size();
  auto task = [&](Eigen::Index j) { return dataTasks[std::size_t(dataset.used[std::size_t(j)])]; };
  da::report::datasetCsv(dataset, dataTasks).save(opt.out + "/dataset.csv");

  // ---- inverse models ------------------------------------------------------------------------
  nn::Standardizer goalScale(2);  // the wall MLP's input: the goal (scaled as the finals)
  goalScale.fit(dataset.inputs);
  nn::TrainOptions train;
  train.epochs = epochs;
  train.seed = da::Rng::derive(opt.seed, 77);
  // (a) The paper's MLP: goal -> (Vx, Vy, wall) per delta, 2 -> 10 -> 10 -> 3 x 64.
  nn::InverseMlpOptions wallNet;
  wallNet.outputsPerDelta = 3;
  nn::Sequential binary = nn::makeInverseMlp<Grid::kRows, Grid::kCols>(opt.seed + 7, wallNet);
  nn::Adam adamBinary(nn::AdamOptions{1e-2});
  const auto binaryFit =
      nn::fit(binary, adamBinary, goalScale.transform(dataset.inputs), dataset.targets, train);
  // (b) Well-posed: (start, final) -> the fixture's stop point; (c) forward: (start, stop) ->
  // final; (d) distal teacher: (b) refined so that (c) predicts the goal.
  Eigen::MatrixXd starts(2, n);
  Eigen::MatrixXd stops(2, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    starts.col(j) = task(j).start;
    stops.col(j) = task(j).goal;
  }
  // 4 -> 32 -> 32 -> 2, tanh: smooth, for the distal teacher's gradients.
  nn::PointInverseOptions stopOptions;
  stopOptions.train = train;
  stopOptions.teacher.epochs = epochs / 2;
  stopOptions.teacher.seed = da::Rng::derive(opt.seed, 78);
  stopOptions.seed = opt.seed + 8;
  nn::PointInverseModel stopModel(2, stopOptions);
  const nn::PointInverseFit stopFit = stopModel.fit(starts, stops, dataset.inputs);

  // ---- evaluation: every policy on the same fresh tasks ---------------------------------------
  const auto tasks =
      da::sampleTasks(region, nEval, da::Rng::derive(opt.seed, 2), 3 * grid.spacing());
  std::vector<std::vector<Job>> policyJobs(kPolicies, std::vector<Job>(tasks.size()));
  // The fixture for a stop point; none (a skipped task) when its walls would stand on the
  // object where it starts (cornerWalls refuses, naming the delta).
  auto cornerFor = [&](const da::TranslationTask& t, const Vec2& stopAt) -> std::optional<Field> {
    try {
      return fixture(grid, da::cornerWalls(grid, t.start, stopAt, object, 0.0, kTipRadius, corner));
    } catch (const da::invalid_argument& e) {
      std::fprintf(stderr, "skipped: %s\n", e.what());
      return std::nullopt;
    }
  };
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const auto& t = tasks[k];
    auto learnedCorner = [&](bool distal) {  // the stop point of (b) or (d)
      return cornerFor(t, stopModel.command(t.start, t.goal, distal));
    };
    std::optional<Field> fields[kPolicies];
    fields[kLearnedWallsMlp] =
        da::decodeWallTable<Grid>(binary.predict(goalScale.transform(t.goal)));
    fields[kLearnedCornerMlp] = learnedCorner(false);
    fields[kLearnedCornerDistal] = learnedCorner(true);
    fields[kDesignedCornerWalls] = cornerFor(t, t.goal);
    fields[kDesignedSingleWall] = singleWall(grid, t.start, t.goal, halfSide);
    fields[kAttractorNoWalls] = plain(grid, t.goal);
    fields[kAttractorFootprint] = plain(grid, t.goal);
    for (std::size_t p = 0; p < kPolicies; ++p) {
      Job& job = policyJobs[p][k];
      job.start = t.start;
      job.field = fields[p];
      // A wall on the object where it starts would lift it: not run, counted.
      if (!job.field || da::wallTouchesFootprint(grid, job.field->mask(), object, t.start, 0.0,
                                                 kTipRadius, 0.0)) {
        job.skipReason = "wall_under_start";
        job.field.reset();
      }
    }
  }
  std::vector<std::vector<da::TranslationOutcome>> res(kPolicies);
  std::vector<da::TranslationEvaluation> evaluation(kPolicies);
  // Every rollout's record, summarised (where wall tips touched it, how it tilted), dropped.
  const da::TranslationOptions evalOptions{runOptions.ticks, true, true};
  da::report::WallContactTable contacts;
  for (std::size_t p = 0; p < kPolicies; ++p) {
    const std::string name = kPolicyName[p];
    da::ProgressReporter pr("evaluate " + name, nEval);
    Workers<Engine>& w = p == kAttractorFootprint ? footprintWorkers : workers;
    const da::report::TaskReplay replay(policyJobs[p], opt.replay, grid);  // --replay N
    res[p] = examples::runTranslations(w, policyJobs[p], evalOptions, &pr);
    const std::string page = opt.out + "/replay_" + name + ".html";
    if (replay.save(page, w.controller(0), object, res[p], tasks, {"hybrid_walls, " + name})) {
      std::printf("wrote %s\n", page.c_str());
    } else if (opt.replay) {  // a skipped task (a wall under its start) was not rolled out
      std::printf("no replay %s: the rollout has no tick (%s)\n", page.c_str(),
                  res[p][*opt.replay].statusName().c_str());
    }
    evaluation[p] = da::evaluateTranslations(res[p], tasks);
    contacts.add(static_cast<int>(p), policyJobs[p], res[p], object);
  }
  contacts.save(opt.out + "/wall_contacts.csv");

  // ---- report --------------------------------------------------------------------------------
  da::io::Json summary;
  summary["engine"] = Engine::kName;
  summary["dataset_size"] = nData;
  summary["dataset_used"] = static_cast<double>(n);
  summary["dataset_no_wall_found"] = invalid;
  summary["dataset_failed_rollouts"] = dataset.failed - invalid;
  summary["dataset_statuses"] = da::countStatuses(out, false);  // of the rollouts that ran
  summary["fingertip_force_limit_N"] = kFingertipForceLimit;
  summary["gait_lift_m"] = kWallGait.lift();
  summary["wall_height_m"] = wallOptions.wallHeight;
  summary["train_loss"] = binaryFit.loss;  // and of the well-posed, forward and distal models:
  summary["train_losses"] =
      std::vector<double>{stopFit.direct.loss, stopFit.forward.loss, stopFit.distal.loss};
  summary["tasks"] = nEval;
  summary["ticks"] = runOptions.ticks;
  summary["paper_error_units"] = da::report::paper::kLearnedWalls.mean;
  summary["paper_std_units"] = da::report::paper::kLearnedWalls.stddev;
  summary["paper_continuous_reduction_units"] = da::report::paper::kContinuousWallReduction;
  da::io::MarkdownTable md({"policy", "error (mm)", "spacings", "failed"});
  da::report::TaskTable csv({"policy"});
  for (std::size_t p = 0; p < kPolicies; ++p) {
    const auto& ev = evaluation[p];
    csv.add({double(p)}, tasks, res[p], ev);
    md.row({kPolicyName[p], da::meanStd(ev.errors, 1e3, 1),
            da::meanStd(ev.errors, 1 / grid.spacing()), std::to_string(ev.errors.failed)});
    summary[kPolicyName[p]] = da::report::evaluationJson(ev, grid.spacing());
  }
  summary["wall_seconds"] = t0.seconds();
  summary["interrupted"] = da::interruptRequested();  // Ctrl-C: a partial run
  summary.save(opt.out + "/summary.json");
  csv.save(opt.out + "/tasks.csv");
  md.save(opt.out + "/table.md");

  // Fig. 8: a few tasks of the wall policies: walls, path, goal.
  for (std::size_t p = 0; p < kWallPolicies; ++p)
    for (std::size_t k = 0; k < std::min(kFig8Tasks, tasks.size()); ++k)
      da::report::saveWallFigure(
          opt.out + "/fig8_" + kPolicyName[p] + "_task" + std::to_string(k) + ".svg", grid,
          policyJobs[p][k].field.value_or(plain(grid, tasks[k].goal)), tasks[k], res[p][k],
          kTipRadius);
  std::printf("%s", md.str().c_str());
  std::printf("(paper: learned walls 0.418 ± 0.053 units; continuous walls 0.120 lower)\n");
  std::printf("wrote %s\n", opt.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("hybrid_walls", [&] {
    examples::Options opt;
    opt.out = "out/hybrid_walls";
    std::string engine = da::defaultEngine();
    examples::Cli cli("hybrid_walls", "attractor + raised walls (Sec. VI-B, Fig. 8)");
    cli.common(opt, examples::kAllCommon | examples::kReplay)
        .choice("--engine", engine, da::engineNames(), "the physics engine");
    cli.parse(argc, argv);
    return da::withEngine(
        engine, [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(opt); });
  });
}
