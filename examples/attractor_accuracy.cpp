// deltaarray: simbody
// deltaarray-ctest: --quick --replay 0
//
// Accuracy of the attractor and learned inverse models, with and without z-defects (Sec. VI).
//
// 1. The radial attractor centred on the goal, on the ideal array and on one whose bases
//    carry z-defects uniform in (-d2/4, d2/4), unknown to the controller.
// 2. Self-supervised datasets, one per array: random starts and attractor centres; a
//    rollout's label is where the object ended.
// 3. The paper's MLP and transposed-convolution inverse models (goal -> Vx, Vy tables),
//    trained on them and evaluated on the same tasks as the attractor.
// 4. Beyond the paper: position feedback (PositionFeedback), a uniform field proportional to
//    the remaining error of the measured object position.
// 5. Beyond the paper: all of it again with footprint activation (only the deltas under the
//    object move; the models trained on footprint-activated rollouts), --variants.
// Writes table.md, summary.json, tasks.csv, dataset CSVs, Fig. 6 paths and Fig. 7 arrows.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/engines/engines.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/kinematics/kinematics.hpp>
#include <deltaarray/learning/learning.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <deltaarray/report/task_replay.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;
using da::Vec2;

namespace {

using Grid = da::HexGrid8x8;
using Table = da::GridTableField<Grid>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Table>;
using Model = da::nn::InverseModel<Grid::kRows, Grid::kCols>;

constexpr double kGain = 2.0;  // attractor gains kx = ky, 1/s
const da::Ellipse kGait({0.008, 0.004, 0.5});

template <typename Engine>
using Workers = da::RolloutWorkers<Controller, da::ArraySimulator<Controller, Engine>>;
using Job = da::TranslationJob<Table>;
// Closed loop: the same controller with the feedback law as its field.
using FeedbackController =
    da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PositionFeedback>;
template <typename Engine>
using FeedbackWorkers =
    da::RolloutWorkers<FeedbackController, da::ArraySimulator<FeedbackController, Engine>>;
constexpr double kFeedbackGain = 3.0;       // 1/s
constexpr double kFeedbackMaxSpeed = 0.05;  // m/s

Table attractorTable(const Grid& grid, const Vec2& center) {
  return Table::sample(grid, da::RadialAttractor(center, kGain, kGain));
}

Table modelTable(Model& model, const Vec2& goal) {
  Model::Field vx;
  Model::Field vy;
  model.predict(goal, vx, vy);
  return Table(vx, vy);
}

// The policies, in the table's order; the first kPaperPolicies are the paper's Table rows
// (report::paper::kTable1), position feedback is ours.
enum Policy : int { kIdealAttractor, kMlp, kTc, kPositionFeedback, kPolicies };
constexpr int kPaperPolicies = kPositionFeedback;
const char* const kPolicyName[kPolicies] = {"ideal_attractor", "mlp", "tc", "position_feedback"};

// The two arrays: ideal, and with z-defects of the bases (unknown to the controller).
enum Scene : int { kIdeal, kDefect, kScenes };
const char* const kSceneName[kScenes] = {"ideal", "defect"};

// The paper's two inverse models, trained per array: its MLP and transposed convolution.
enum ModelKind : int { kMlpModel, kTcModel, kModels };
const char* const kModelName[kModels] = {"MLP", "TC"};
const char* const kModelFilePrefix[kModels] = {"mlp_", "tc_"};

/// What every variant shares: the array, the object, the scenes, the task sets and sizes.
struct Setup {
  examples::Options opt;
  Grid grid;
  da::ObjectSpec object;
  da::World scenes[kScenes];                       // the object and the array's defects
  std::vector<da::TranslationTask> data[kScenes];  // the dataset tasks, per array
  std::vector<da::TranslationTask> tasks;          // the evaluation tasks, every policy's
  da::TranslationOptions run;
};

/// One variant of the whole experiment: datasets, trained models and the evaluation of every
/// policy on both arrays, with or without footprint activation (@p footprint).
struct Variant {
  std::string suffix;  // of its file names and table rows: "" or "_footprint"
  std::vector<da::TranslationOutcome> results[kScenes][kPolicies];
  da::TranslationEvaluation evaluation[kScenes][kPolicies];
};

template <typename Engine>
Variant runVariant(const Setup& x, bool footprint, da::io::Json& summary) {
  Variant v;
  v.suffix = footprint ? "_footprint" : "";
  auto activated = [&](auto controller) {  // only the deltas under the object move
    if (footprint) controller.setActivation(da::FootprintActivation(x.object));
    return controller;
  };
  const Controller prototype = activated(Controller(x.grid, da::TwoPhase{}, kGait, Table()));
  const FeedbackController feedbackPrototype = activated(
      FeedbackController(x.grid, da::TwoPhase{}, kGait,
                         da::PositionFeedback(Vec2::Zero(), kFeedbackGain, kFeedbackMaxSpeed)));
  for (int s = 0; s < kScenes; ++s) {
    const std::string scene = kSceneName[s] + v.suffix;
    auto workers = Workers<Engine>::withEngineArgs(x.opt.threads, prototype, x.scenes[s]);
    // Self-supervised dataset: each task's goal is the attractor centre; the label is where
    // the object ended. The paper's MLP and TC models learn goal -> field from it.
    const std::vector<Job> jobs = da::translationJobs(
        x.data[s], [&](const da::TranslationTask& t) { return attractorTable(x.grid, t.goal); });
    da::ProgressReporter progress("dataset (" + scene + ")", static_cast<long>(jobs.size()));
    const auto out = examples::runTranslations(workers, jobs, x.run, &progress);
    const da::InverseDataset dataset = da::makeInverseDataset(out, [&](int k) {
      const Table& t = *jobs[static_cast<std::size_t>(k)].field;
      return Model::encode(t.component(0), t.component(1));
    });
    da::report::datasetCsv(dataset, x.data[s]).save(x.opt.out + "/dataset_" + scene + ".csv");
    summary["dataset_failed_" + scene] = dataset.failed;
    Model models[kModels] = {Model::mlp(x.opt.seed + 1 + 2 * unsigned(s)),
                             Model::transposeConv(x.opt.seed + 2 + 2 * unsigned(s))};
    for (int m = 0; m < kModels; ++m) {
      da::nn::Adam adam(da::nn::AdamOptions{1e-2});
      da::nn::TrainOptions train;
      train.epochs = x.opt.quick ? 100 : 400;
      train.seed = da::Rng::derive(x.opt.seed, 20 + 2 * unsigned(s) + unsigned(m));
      const auto r = models[m].fit(dataset.inputs, dataset.targets, adam, train);
      std::fprintf(stderr, "trained %s on %s data: loss %.3g after %d epochs (%s)\n", kModelName[m],
                   scene.c_str(), r.loss, r.epochs, da::nn::toString(r.status));
      models[m].saveFile(x.opt.out + "/" + kModelFilePrefix[m] + scene + ".model");
    }
    // Evaluation of every policy on the same tasks.
    auto feedbackWorkers =
        FeedbackWorkers<Engine>::withEngineArgs(x.opt.threads, feedbackPrototype, x.scenes[s]);
    for (int p = 0; p < kPolicies; ++p) {
      const std::string name = kPolicyName[p] + ("_" + scene);
      da::ProgressReporter pr("evaluate " + name, static_cast<long>(x.tasks.size()));
      auto evaluate = [&](auto& w, auto policyJobs) {  // --replay N: replay_<policy>_<scene>.html
        const da::report::TaskReplay replay(policyJobs, x.opt.replay, x.grid);
        v.results[s][p] = examples::runTranslations(w, policyJobs, x.run, &pr);
        const std::string page = x.opt.out + "/replay_" + name + ".html";
        if (replay.save(page, w.controller(0), x.object, v.results[s][p], x.tasks,
                        {"attractor_accuracy, " + name}))
          std::printf("wrote %s\n", page.c_str());
      };
      if (p == kPositionFeedback) {  // closed loop on the measured object: it measures every tick
        evaluate(feedbackWorkers, da::feedbackJobs(x.tasks, [](const da::TranslationTask& t) {
                   return da::PositionFeedback(t.goal, kFeedbackGain, kFeedbackMaxSpeed);
                 }));
      } else {  // fields predicted up front: the models are not shared across threads
        evaluate(workers, da::translationJobs(x.tasks, [&](const da::TranslationTask& t) {
                   if (p == kIdealAttractor) return attractorTable(x.grid, t.goal);
                   const ModelKind m = p == kMlp ? kMlpModel : kTcModel;
                   return modelTable(models[m], t.goal);
                 }));
      }
      v.evaluation[s][p] = da::evaluateTranslations(v.results[s][p], x.tasks);
      // Fig. 6: paths of the attractor and the feedback; Fig. 7: goal -> final arrows.
      if (p == kIdealAttractor || p == kPositionFeedback) {
        const std::string figure = p == kPositionFeedback ? "feedback_" : "";
        da::report::savePathFigure(x.opt.out + "/fig6_paths_" + figure + scene + ".svg", x.grid,
                                   x.tasks, v.results[s][p]);
      }
      da::report::saveErrorFigure(
          x.opt.out + "/fig7_errors_" + kPolicyName[p] + "_" + scene + ".svg", x.grid, x.tasks,
          v.results[s][p], kPolicyName[p] + v.suffix + ", " + kSceneName[s] + " array");
    }
  }
  return v;
}

template <typename Engine>
int exampleMain(Setup& x, const std::string& variants) {
  const examples::Options& opt = x.opt;
  const da::Stopwatch wallStart;
  const int nEval = opt.quick ? 3 : 30;
  // --quick checks the plumbing: 8 rollouts per dataset train both models, every rollout
  // 100 ticks (5 s; clang -O1: 16 of 200 ticks cost 14.6 CPU s, 8 of 200 10.1, 8 of 100 5.3).
  const int nData = opt.quick ? 8 : 1000;
  x.run.ticks = opt.quick ? 100 : 400;
  x.run.keepPath = true;  // Fig. 6

  const Grid& grid = x.grid;
  const double side = std::sqrt(9.0 * grid.cellArea());  // ~9 cells of area (paper Sec. VI)
  x.object = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
  const da::TaskRegion region(grid, 0.5 * side + 0.005);
  for (da::World& scene : x.scenes)
    scene.object = x.object;
  x.scenes[kDefect].baseZOffsets =
      da::drawBaseZOffsets(Grid::kSize, kGait.lift(), da::Rng::derive(opt.seed, 1000)).col(2);
  for (int s = 0; s < kScenes; ++s)
    x.data[s] = da::sampleTasks(region, nData, da::Rng::derive(opt.seed, 10 + unsigned(s)), 0.0);
  x.tasks = da::sampleTasks(region, nEval, da::Rng::derive(opt.seed, 1), 2 * grid.spacing());

  // A world the engine cannot represent is refused here, before anything runs.
  da::checkEngineAccepts<Engine>(x.scenes[kIdeal], Grid::kSize, typename Engine::Options{});
  da::io::Json summary;
  summary["engine"] = Engine::kName;
  summary["seed"] = opt.seed;
  summary["quick"] = opt.quick;
  summary["tasks"] = nEval;
  summary["ticks"] = x.run.ticks;
  summary["dataset_size"] = nData;
  summary["object_side_m"] = side;
  std::vector<Variant> done;
  for (bool footprint : {false, true})
    if (variants == "both" || (variants == "footprint") == footprint)
      done.push_back(runVariant<Engine>(x, footprint, summary));

  // The paper's Table beside ours (its units not stated; ours in mm and delta spacings).
  // Position feedback and footprint activation are not in the paper.
  const auto& paper = da::report::paper::kTable1;  // [policy][scene]
  auto paperCell = [&](int p, int s) {
    if (p >= kPaperPolicies) return std::string("—");
    return da::report::paper::text(paper[std::size_t(p)][std::size_t(s)]);
  };
  da::io::MarkdownTable md({"policy", "mean error (mm)", "spacings", "with z-defect (mm)",
                            "spacings", "paper", "paper, z-defect", "failed"});
  da::report::TaskTable csv({"scene", "policy", "footprint"});
  da::io::Json table = da::io::Json::array();
  for (const Variant& v : done)
    for (int p = 0; p < kPolicies; ++p) {
      const std::string name = kPolicyName[p] + v.suffix;
      const da::ErrorSummary& onIdeal = v.evaluation[kIdeal][p].errors;
      const da::ErrorSummary& onDefect = v.evaluation[kDefect][p].errors;
      md.row({name, da::meanStd(onIdeal, 1e3, 1), da::meanStd(onIdeal, 1 / grid.spacing()),
              da::meanStd(onDefect, 1e3, 1), da::meanStd(onDefect, 1 / grid.spacing()),
              paperCell(p, kIdeal), paperCell(p, kDefect),
              std::to_string(onIdeal.failed + onDefect.failed)});
      da::io::Json row;
      row["policy"] = name;
      row["footprint_activation"] = !v.suffix.empty();
      for (int s = 0; s < kScenes; ++s) {
        const auto& ev = v.evaluation[s][p];
        csv.add({double(s), double(p), v.suffix.empty() ? 0.0 : 1.0}, x.tasks, v.results[s][p], ev);
        da::io::Json e = da::report::evaluationJson(ev, grid.spacing());
        if (p < kPaperPolicies) {
          const da::report::paper::Reported& r = paper[std::size_t(p)][std::size_t(s)];
          e["paper_mean_units"] = r.mean;
          e["paper_std_units"] = r.stddev;
        }
        row[kSceneName[s]] = e;
      }
      table.push(row);
    }
  summary["table"] = table;
  const double seconds = wallStart.seconds();
  summary["wall_seconds"] = seconds;
  summary["threads"] = opt.threads;
  summary["interrupted"] = da::interruptRequested();  // Ctrl-C: a partial run
  summary.save(opt.out + "/summary.json");
  csv.save(opt.out + "/tasks.csv");
  md.save(opt.out + "/table.md");

  std::printf("%s", md.str().c_str());
  std::printf("(errors in mm and in delta spacings of %.1f mm; paper's units not stated)\n",
              grid.spacing() * 1e3);
  std::printf("wrote %s in %.0f s on %u threads\n", opt.out.c_str(), seconds, opt.threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("attractor_accuracy", [&] {
    Setup x;
    x.opt.out = "out/attractor_accuracy";
    std::string variants = "both";
    std::string engine = da::defaultEngine();
    examples::Cli cli("attractor_accuracy", "the paper's Table (Sec. VI) and Figs. 6-7");
    cli.common(x.opt, examples::kAllCommon | examples::kReplay)
        .choice("--variants", variants, {"plain", "footprint", "both"},
                "without and/or with footprint activation")
        .choice("--engine", engine, da::engineNames(), "the physics engine");
    cli.parse(argc, argv);
    return da::withEngine(
        engine, [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(x, variants); });
  });
}
