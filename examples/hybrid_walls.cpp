// deltaarray: simbody
//
// Hybrid control with raised wall deltas (paper Sec. VI-B, Fig. 8).
//
// Walls are contiguous lines of raised deltas between the object's start and the attractor
// centre, drawn by rejection sampling (walls too close to the start are rejected). A
// self-supervised dataset of wall rollouts (label: where the object ended) trains an MLP that
// outputs the two 8 x 8 velocity tables and an 8 x 8 wall mask. Evaluated on fresh tasks
// against the paper's 0.418 +- 0.053, beside two references on the same tasks: the plain
// attractor, and a designed wall policy that places a continuous wall from the object's size
// (the paper's continuous variant, reported as a 0.120 reduction).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/learning/learning.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/simbody/simbody.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Vec2;

namespace {

using Grid = da::HexGrid8x8;
using Table = da::GridTableField<Grid>;
using Field = da::WithWalls<Table>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Field>;
using Simulator = da::simbody::ArraySimulator<Controller>;
using Workers = da::RolloutWorkers<Controller, Simulator>;
using Job = da::TranslationJob<Field>;
constexpr int kN = Grid::kSize;
constexpr double kGain = 2.0;
constexpr double kTipRadius = 0.006;           // the scene's default fingertip radius
constexpr double kFingertipForceLimit = 20.0;  // N, about 20x the plate's weight
const da::Ellipse kGait({0.008, 0.004, 0.5});

Table attractorTable(const Grid& grid, const Vec2& c) {
  return Table::sample(grid, da::RadialAttractor(c, kGain, kGain));
}

// A designed hybrid policy from the object's size: a straight wall just beyond the goal,
// perpendicular to the approach, its fingertips shifted continuously onto the line where the
// object's leading edge must stop, and the attractor centre behind it.
Field designedPolicy(const Grid& grid, const Vec2& start, const Vec2& goal, double halfSide) {
  const da::Wall w = da::stopWall(grid, start, goal, halfSide + kTipRadius, 2.0 * grid.spacing());
  return da::withWalls(attractorTable(grid, goal + 2.0 * halfSide * w.normal),
                       da::wallMask(grid, w, true, 0.0, 0.45 * grid.spacing()));
}

int exampleMain(int argc, char** argv) {
  const auto opt =
      examples::parseCommon("hybrid_walls", argc, argv, "out/hybrid_walls",
                            "hybrid_walls: attractor + raised walls (Sec. VI-B, Fig. 8)");
  const da::Stopwatch t0;
  const int nData = opt.quick ? 16 : 2000;
  const int nEval = opt.quick ? 3 : 20;
  const int epochs = opt.quick ? 100 : 400;
  const da::TranslationOptions runOptions{opt.quick ? 200 : 400, false};  // ticks, keepPath

  const Grid grid;
  const double side = std::sqrt(9.0 * grid.cellArea());
  const double halfSide = 0.5 * side;
  const da::ObjectSpec object = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
  const da::TaskRegion region(grid, halfSide + 0.005);
  da::WallSamplingOptions wallOpt;
  // Reject walls whose fingertips could touch the object where it starts.
  wallOpt.startClearance = object.footprintCircumradius() + kTipRadius + 0.003;

  // Force-limited fingertips: without a limit a plate lifted onto raised fingertips can jam
  // against a moving one beside it, which then drives into its side face without bound
  // (2 % of the dataset ended `diverged` so; docs/physics.md, "Jams against raised walls").
  da::simbody::SceneOptions scene;
  scene.yield.maxForce = kFingertipForceLimit;
  const Controller prototype(grid, da::TwoPhase{}, kGait, da::withWalls(Table(), da::WallMask(kN)));
  Workers workers = Workers::withEngineArgs(opt.threads, prototype, object, scene);

  // ---- dataset: random start, attractor centre and separating wall ----------------------
  std::vector<std::optional<da::WallTask>> samples;
  std::vector<Job> jobs(static_cast<std::size_t>(nData));
  for (int k = 0; k < nData; ++k) {
    da::Rng rng(da::Rng::derive(opt.seed, 100000 + static_cast<std::uint64_t>(k)));
    const auto& s =
        samples.emplace_back(da::sampleWallTask(grid, region, rng, 3 * grid.spacing(), wallOpt));
    Job& job = jobs[static_cast<std::size_t>(k)];
    if (!s) {
      job.skipReason = "no_wall_found";
      continue;
    }
    job.start = s->start;
    job.field = da::withWalls(attractorTable(grid, s->center), da::wallMask(grid, s->wall));
  }
  da::ProgressReporter progress("wall dataset", nData);
  const auto out = da::runTranslations(workers, jobs, runOptions, &progress);
  const auto invalid = static_cast<int>(std::count(samples.begin(), samples.end(), std::nullopt));
  // Target: the attractor's two tables and the wall mask (1 where a delta is raised).
  const da::InverseDataset dataset = da::makeInverseDataset(out, [&](int k) {
    const da::WallTask& s = *samples[static_cast<std::size_t>(k)];
    const Table t = attractorTable(grid, s.center);
    Eigen::VectorXd target = Eigen::VectorXd::Zero(3 * kN);
    target << t.table().col(0), t.table().col(1), Eigen::VectorXd::Zero(kN);
    for (int c : s.wall.cells)
      target[2 * kN + c] = 1.0;
    return target;
  });
  const int failed = dataset.failed - invalid;
  da::io::CsvWriter dataCsv(
      {"start_x", "start_y", "center_x", "center_y", "final_x", "final_y", "wall_cells"});
  for (Eigen::Index j = 0; j < dataset.size(); ++j) {
    const da::WallTask& s =
        *samples[static_cast<std::size_t>(dataset.used[static_cast<std::size_t>(j)])];
    dataCsv.row({s.start.x(), s.start.y(), s.center.x(), s.center.y(), dataset.inputs(0, j),
                 dataset.inputs(1, j), double(s.wall.cells.size())});
  }
  dataCsv.save(opt.out + "/dataset.csv");

  da::nn::Standardizer standardizer(2);
  standardizer.fit(dataset.inputs);
  da::nn::InverseMlpOptions wallNet;  // the MLP of Sec. VI-B: goal -> (Vx, Vy, wall) per delta
  wallNet.outputsPerDelta = 3;        // 2 -> 10 -> 10 -> 3 x 64
  da::nn::Sequential net = da::nn::makeInverseMlp<Grid::kRows, Grid::kCols>(opt.seed + 7, wallNet);
  da::nn::Adam adam(da::nn::AdamOptions{1e-2});
  da::nn::TrainOptions train;
  train.epochs = epochs;
  train.seed = da::Rng::derive(opt.seed, 77);
  const auto trained =
      da::nn::fit(net, adam, standardizer.transform(dataset.inputs), dataset.targets, train);
  std::fprintf(stderr, "trained wall MLP: loss %.3g after %d epochs (%s)\n", trained.loss,
               trained.epochs, da::nn::toString(trained.status));

  // ---- evaluation: learned walls, designed continuous walls, plain attractor --------------
  const auto tasks =
      da::sampleTasks(region, nEval, da::Rng::derive(opt.seed, 2), 3 * grid.spacing());
  const char* names[3] = {"learned_walls_mlp", "designed_continuous_walls", "attractor_no_walls"};
  std::vector<Field> policies[3];
  for (const auto& t : tasks) {
    const Eigen::VectorXd y = net.predict(standardizer.transform(t.goal));
    Table table;
    da::WallMask mask(kN);
    for (int i = 0; i < kN; ++i) {
      table.set(i, Vec2(y[i], y[kN + i]));
      // A predicted wall delta under the start position would lift the object: not raised.
      if (y[2 * kN + i] > 0.5 && (grid.center(i) - t.start).norm() > wallOpt.startClearance)
        mask.raise(i);
    }
    policies[0].push_back(da::withWalls(table, mask));
    policies[1].push_back(designedPolicy(grid, t.start, t.goal, halfSide));
    policies[2].push_back(da::withWalls(attractorTable(grid, t.goal), da::WallMask(kN)));
  }
  std::vector<da::TranslationOutcome> res[3];
  da::TranslationEvaluation evaluation[3];
  const da::TranslationOptions evalOptions{runOptions.ticks, true};
  for (int p = 0; p < 3; ++p) {
    std::vector<Job> evalJobs(tasks.size());
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      evalJobs[k].start = tasks[k].start;
      evalJobs[k].field = policies[p][k];
      // A designed wall may still stand under the start (goal close to start): not run.
      if (da::raisedNear(grid, policies[p][k], tasks[k].start, wallOpt.startClearance))
        evalJobs[k].skipReason = "wall_under_start";
    }
    da::ProgressReporter pr(std::string("evaluate ") + names[p], nEval);
    res[p] = da::runTranslations(workers, evalJobs, evalOptions, &pr);
    evaluation[p] = da::evaluateTranslations(res[p], tasks);
  }

  // ---- report --------------------------------------------------------------------------------
  da::io::Json summary;
  summary["dataset_size"] = nData;
  summary["dataset_used"] = static_cast<double>(dataset.size());
  summary["dataset_no_wall_found"] = invalid;
  summary["dataset_failed_rollouts"] = failed;
  summary["dataset_statuses"] = da::countStatuses(out, false);  // of the rollouts that ran
  summary["dataset_ok_rollouts_with_yield"] = std::count_if(
      out.begin(), out.end(), [](const auto& o) { return o.ok() && o.yieldedSteps > 0; });
  summary["fingertip_force_limit_N"] = kFingertipForceLimit;
  summary["train_loss"] = trained.loss;
  summary["tasks"] = nEval;
  summary["ticks"] = runOptions.ticks;
  summary["paper_error_units"] = da::report::paper::kLearnedWalls.mean;
  summary["paper_std_units"] = da::report::paper::kLearnedWalls.stddev;
  summary["paper_continuous_reduction_units"] = da::report::paper::kContinuousWallReduction;
  da::io::MarkdownTable md({"policy", "error (mm)", "spacings", "failed"});
  da::report::TaskTable csv({"policy"});
  for (int p = 0; p < 3; ++p) {
    const auto& ev = evaluation[p];
    csv.add({double(p)}, tasks, res[p], ev);
    const auto& s = ev.errors;
    md.row({names[p], da::meanStd(s, 1e3, 1), da::meanStd(s, 1 / grid.spacing()),
            std::to_string(s.failed)});
    summary[names[p]] = da::report::evaluationJson(ev, grid.spacing());
  }
  summary["wall_seconds"] = t0.seconds();
  summary.save(opt.out + "/summary.json");
  csv.save(opt.out + "/tasks.csv");
  md.save(opt.out + "/table.md");

  // Fig. 8: a few tasks of each policy: walls, path, goal.
  for (int p = 0; p < 2; ++p)
    for (std::size_t k = 0; k < std::min<std::size_t>(4, tasks.size()); ++k) {
      const auto& pol = policies[p][k];
      da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 420.0);
      da::io::drawCells(svg, grid, [&](int i) { return pol.raised(i) ? "#7f7f7f" : "#f4f4f4"; });
      for (int i = 0; i < kN; ++i)
        if (pol.raised(i)) svg.circle(grid.center(i) + pol.wallOffset(i), kTipRadius, "#333");
      svg.polyline(res[p][k].path, "#1f77b4", 2.0);
      svg.circle(tasks[k].start, 0.003, "#2ca02c");
      svg.circle(tasks[k].goal, 0.003, "#d62728");
      svg.save(opt.out + "/fig8_" + names[p] + "_task" + std::to_string(k) + ".svg");
    }
  std::printf("%s(paper: learned walls 0.418 ± 0.053 units; continuous walls 0.120 lower)\n",
              md.str().c_str());
  std::printf("wrote %s\n", opt.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("hybrid_walls", [&] { return exampleMain(argc, argv); });
}
