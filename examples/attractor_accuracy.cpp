// deltaarray: simbody
//
// Accuracy of the attractor and learned inverse models, with and without z-defects (Sec. VI).
//
// 1. The ideal radial attractor, centred on the goal, on evaluation tasks, on the ideal array
//    and on an array whose bases carry z-defects drawn uniformly from (-d2/4, d2/4)
//    (unknown to the controller).
// 2. Self-supervised datasets, one per array: random starts and attractor centres; the label
//    of each rollout is where the object actually ended after 400 ticks.
// 3. The paper's MLP and transposed-convolution inverse models (goal -> Vx, Vy tables),
//    trained on them and evaluated on the same tasks.
// 4. Beyond the paper: position feedback (PositionFeedback), a uniform field proportional to
//    the remaining error of the measured object position, on the same tasks and arrays.
// Writes table.md, summary.json, tasks.csv, dataset CSVs, Fig. 6 paths and Fig. 7 arrows.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/kinematics/kinematics.hpp>
#include <deltaarray/learning/learning.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/simbody/simbody.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <chrono>
#include <cstdio>
#include <sstream>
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

using Simulator = da::simbody::ArraySimulator<Controller>;
using Workers = da::RolloutWorkers<Controller, Simulator>;
using Job = da::TranslationJob<Table>;
// Closed loop: the same controller with the feedback law as its field.
using FeedbackController =
    da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PositionFeedback>;
using FeedbackWorkers =
    da::RolloutWorkers<FeedbackController, da::simbody::ArraySimulator<FeedbackController>>;
constexpr double kFeedbackGain = 3.0;       // 1/s
constexpr double kFeedbackMaxSpeed = 0.05;  // m/s

Table attractorTable(const Grid& grid, const Vec2& center) {
  return Table::sample(grid, da::RadialAttractor(center, kGain, kGain));
}

Table modelTable(Model& model, const Vec2& goal) {
  Model::Field vx, vy;
  model.predict(goal, vx, vy);
  return Table(vx, vy);
}

int exampleMain(int argc, char** argv) {
  const auto opt =
      examples::parseCommon("attractor_accuracy", argc, argv, "out/attractor_accuracy",
                            "attractor_accuracy: the paper's Table (Sec. VI) and Figs. 6-7");
  const auto wallStart = std::chrono::steady_clock::now();
  const int nEval = opt.quick ? 3 : 30;
  const int nData = opt.quick ? 16 : 1000;
  const int epochs = opt.quick ? 100 : 400;
  const da::TranslationOptions runOptions{opt.quick ? 200 : 400, false};  // ticks, keepPath

  const Grid grid;
  const double side = std::sqrt(9.0 * grid.cellArea());  // ~9 cells of area (paper Sec. VI)
  const da::ObjectSpec object = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
  const da::TaskRegion region(grid, 0.5 * side + 0.005);

  da::simbody::SceneOptions ideal;
  da::simbody::SceneOptions defect = ideal;
  defect.baseZOffsets =
      da::drawBaseZOffsets(Grid::kSize, kGait.lift(), da::Rng::derive(opt.seed, 1000)).col(2);
  const da::simbody::SceneOptions* scenes[2] = {&ideal, &defect};
  const char* sceneName[2] = {"ideal", "defect"};

  const Controller prototype(grid, da::TwoPhase{}, kGait, Table());
  const FeedbackController feedbackPrototype(
      grid, da::TwoPhase{}, kGait,
      da::PositionFeedback(Vec2::Zero(), kFeedbackGain, kFeedbackMaxSpeed));
  std::vector<Workers> workers;
  std::vector<FeedbackWorkers> feedbackWorkers;
  for (int s = 0; s < 2; ++s) {
    workers.push_back(Workers::withEngineArgs(opt.threads, prototype, object, *scenes[s]));
    feedbackWorkers.push_back(
        FeedbackWorkers::withEngineArgs(opt.threads, feedbackPrototype, object, *scenes[s]));
  }

  // ---- self-supervised datasets ---------------------------------------------------------
  Model models[2][2] = {{Model::mlp(opt.seed + 1), Model::transposeConv(opt.seed + 2)},
                        {Model::mlp(opt.seed + 3), Model::transposeConv(opt.seed + 4)}};
  da::io::Json summary;
  summary["seed"] = static_cast<double>(opt.seed);
  summary["quick"] = opt.quick;
  summary["tasks"] = nEval;
  summary["ticks"] = runOptions.ticks;
  summary["dataset_size"] = nData;
  summary["object_side_m"] = side;
  for (int s = 0; s < 2; ++s) {
    // Each task's goal is the attractor centre; the label is where the object ended.
    const auto data = da::sampleTasks(region, nData, da::Rng::derive(opt.seed, 10 + s), 0.0);
    const std::vector<Job> jobs = da::translationJobs(
        data, [&](const da::TranslationTask& t) { return attractorTable(grid, t.goal); });
    da::ProgressReporter progress(std::string("dataset (") + sceneName[s] + ")", nData);
    const auto out =
        da::runTranslations(workers[static_cast<std::size_t>(s)], jobs, runOptions, &progress);
    const da::InverseDataset dataset = da::makeInverseDataset(out, [&](int k) {
      const Table& t = *jobs[static_cast<std::size_t>(k)].field;
      return Model::encode(t.component(0), t.component(1));
    });
    da::report::datasetCsv(dataset, data).save(opt.out + "/dataset_" + sceneName[s] + ".csv");
    summary[std::string("dataset_failed_") + sceneName[s]] = dataset.failed;
    for (int m = 0; m < 2; ++m) {
      da::nn::Adam adam(da::nn::AdamOptions{1e-2});
      da::nn::TrainOptions train;
      train.epochs = epochs;
      train.seed = da::Rng::derive(opt.seed, 20 + 2 * s + m);
      const auto r = models[s][m].fit(dataset.inputs, dataset.targets, adam, train);
      std::fprintf(stderr, "trained %s on %s data: loss %.3g after %d epochs (%s)\n",
                   m ? "TC" : "MLP", sceneName[s], r.loss, r.epochs, da::nn::toString(r.status));
      models[s][m].saveFile(opt.out + "/" + (m ? "tc_" : "mlp_") + sceneName[s] + ".model");
    }
  }

  // ---- evaluation -------------------------------------------------------------------------
  const auto tasks =
      da::sampleTasks(region, nEval, da::Rng::derive(opt.seed, 1), 2 * grid.spacing());
  constexpr int kPolicies = 4;
  const char* policyName[kPolicies] = {"ideal_attractor", "mlp", "tc", "position_feedback"};
  std::vector<da::TranslationOutcome> results[2][kPolicies];
  da::TranslationEvaluation evaluation[2][kPolicies];
  const da::TranslationOptions evalOptions{runOptions.ticks, true};
  for (int s = 0; s < 2; ++s)
    for (int p = 0; p < kPolicies; ++p) {
      da::ProgressReporter progress(
          std::string("evaluate ") + policyName[p] + " (" + sceneName[s] + ")", nEval);
      const auto w = static_cast<std::size_t>(s);
      if (p == 3) {
        // Closed loop on the measured object: the field measures it after every tick.
        const auto jobs = da::feedbackJobs(tasks, [](const da::TranslationTask& t) {
          return da::PositionFeedback(t.goal, kFeedbackGain, kFeedbackMaxSpeed);
        });
        results[s][p] = da::runTranslations(feedbackWorkers[w], jobs, evalOptions, &progress);
      } else {
        // Fields are predicted up front: the models are not shared across threads.
        const auto jobs = da::translationJobs(tasks, [&](const da::TranslationTask& t) {
          return p == 0 ? attractorTable(grid, t.goal) : modelTable(models[s][p - 1], t.goal);
        });
        results[s][p] = da::runTranslations(workers[w], jobs, evalOptions, &progress);
      }
      evaluation[s][p] = da::evaluateTranslations(results[s][p], tasks);
    }

  // ---- report -------------------------------------------------------------------------------
  // The paper's Table (units not stated; compared with our delta spacings). Position
  // feedback is not in the paper.
  const double paper[3][2][2] = {{{0.143, 0.093}, {0.197, 0.076}},
                                 {{0.129, 0.011}, {0.124, 0.012}},
                                 {{0.114, 0.011}, {0.128, 0.012}}};
  auto paperCell = [&](int p, int s) {
    if (p >= 3) return std::string("—");
    std::ostringstream c;
    c << paper[p][s][0] << " ± " << paper[p][s][1];
    return c.str();
  };
  da::io::MarkdownTable md({"policy", "mean error (mm)", "spacings", "with z-defect (mm)",
                            "spacings", "paper", "paper, z-defect", "failed"});
  da::io::CsvWriter csv({"task", "scene", "policy", "start_x", "start_y", "goal_x", "goal_y",
                         "final_x", "final_y", "error_m", "ok"});
  da::io::Json table = da::io::Json::array();
  for (int p = 0; p < kPolicies; ++p) {
    const da::ErrorSummary& onIdeal = evaluation[0][p].errors;
    const da::ErrorSummary& onDefect = evaluation[1][p].errors;
    md.row({policyName[p], da::meanStd(onIdeal, 1e3, 1), da::meanStd(onIdeal, 1 / grid.spacing()),
            da::meanStd(onDefect, 1e3, 1), da::meanStd(onDefect, 1 / grid.spacing()),
            paperCell(p, 0), paperCell(p, 1), std::to_string(onIdeal.failed + onDefect.failed)});
    da::io::Json row;
    row["policy"] = policyName[p];
    for (int s = 0; s < 2; ++s) {
      const auto& ev = evaluation[s][p];
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        const auto& o = results[s][p][k];
        csv.row({double(k), double(s), double(p), tasks[k].start.x(), tasks[k].start.y(),
                 tasks[k].goal.x(), tasks[k].goal.y(), o.final.x(), o.final.y(), ev.perTask[k],
                 o.ok() ? 1.0 : 0.0});
      }
      da::io::Json e = da::report::evaluationJson(ev, grid.spacing());
      if (p < 3) {
        e["paper_mean_units"] = paper[p][s][0];
        e["paper_std_units"] = paper[p][s][1];
      }
      row[sceneName[s]] = e;
    }
    table.push(row);
  }
  summary["table"] = table;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  summary["wall_seconds"] = seconds;
  summary["threads"] = static_cast<double>(opt.threads);
  summary.save(opt.out + "/summary.json");
  csv.save(opt.out + "/tasks.csv");
  md.save(opt.out + "/table.md");

  // Fig. 6: the ideal attractor's paths without and with defects. Fig. 7: arrows from the
  // intended to the achieved final position, per policy and array.
  for (int s = 0; s < 2; ++s) {
    for (int p : {0, 3}) {
      da::io::SvgCanvas fig6 = da::io::arrayCanvas(grid, 520.0);
      da::io::drawCells(fig6, grid, [](int) { return "#f4f4f4"; });
      da::report::drawPaths(fig6, tasks, results[s][p]);
      fig6.save(opt.out + "/fig6_paths_" + (p ? "feedback_" : "") + sceneName[s] + ".svg");
    }
    for (int p = 0; p < kPolicies; ++p) {
      da::io::SvgCanvas fig7 = da::io::arrayCanvas(grid, 420.0, 0.01, 24.0);
      da::io::drawCells(fig7, grid, [](int) { return "#f4f4f4"; });
      da::report::drawErrorArrows(fig7, tasks, results[s][p]);
      fig7.textPx(Vec2(fig7.width() / 2, fig7.height() - 8),
                  std::string(policyName[p]) + ", " + sceneName[s] + " array", 13, "middle");
      fig7.save(opt.out + "/fig7_errors_" + policyName[p] + "_" + sceneName[s] + ".svg");
    }
  }
  std::printf("%s", md.str().c_str());
  std::printf("(errors in mm and in delta spacings of %.1f mm; paper's units not stated)\n",
              grid.spacing() * 1e3);
  std::printf("wrote %s in %.0f s on %u threads\n", opt.out.c_str(), seconds, opt.threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("attractor_accuracy", [&] { return exampleMain(argc, argv); });
}
