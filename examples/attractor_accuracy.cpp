// deltaarray: simbody
//
// Attractor accuracy with and without z-defects, and learned inverse models (paper Sec. VI,
// its Table and Figs. 6-7).
//
// 1. The ideal radial attractor, centred on the goal, on evaluation tasks, on the ideal array
//    and on an array whose bases carry z-defects drawn uniformly from (-d2/4, d2/4)
//    (unknown to the controller).
// 2. Self-supervised datasets, one per array: random starts and attractor centres; the label
//    of each rollout is where the object actually ended after 400 ticks.
// 3. The paper's MLP and transposed-convolution inverse models (goal -> Vx, Vy tables),
//    trained on them and evaluated on the same tasks.
// Writes table.md, summary.json, tasks.csv, dataset CSVs, Fig. 6 paths and Fig. 7 arrows.
#include <deltaarray/deltaarray.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/simbody/simbody.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "common/rollouts.hpp"

namespace da = deltaarray;
using da::Vec2;

namespace {

using Grid = da::HexGrid8x8;
using Table = da::GridTableField<Grid>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Table>;
using Model = da::nn::InverseModel<Grid::kRows, Grid::kCols>;

constexpr double kGain = 2.0;  // attractor gains kx = ky, 1/s
const da::Ellipse kGait({0.008, 0.004, 0.5});

using Worker = examples::SimWorker<Controller>;

Table attractorTable(const Grid& grid, const Vec2& center) {
  return Table::sample(grid, da::RadialAttractor(center, kGain, kGain));
}

Table modelTable(Model& model, const Vec2& goal) {
  Model::Field vx, vy;
  model.predict(goal, vx, vy);
  return Table(vx, vy);
}

}  // namespace

int main(int argc, char** argv) {
  const auto opt = examples::parse(argc, argv, "out/attractor_accuracy",
                                   "attractor_accuracy: the paper's Table (Sec. VI) and Figs. 6-7");
  const auto wallStart = std::chrono::steady_clock::now();
  const int nEval = opt.quick ? 6 : 30;
  const int nData = opt.quick ? 120 : 1000;
  const int epochs = opt.quick ? 150 : 400;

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

  std::vector<std::vector<std::unique_ptr<Worker>>> workers(2);
  for (int s = 0; s < 2; ++s)
    for (unsigned t = 0; t < opt.threads; ++t)
      workers[static_cast<std::size_t>(s)].push_back(std::make_unique<Worker>(
          Controller(grid, da::TwoPhase{}, kGait, Table()), object, *scenes[s]));

  // ---- self-supervised datasets ---------------------------------------------------------
  Model models[2][2] = {{Model::mlp(opt.seed + 1), Model::transposeConv(opt.seed + 2)},
                        {Model::mlp(opt.seed + 3), Model::transposeConv(opt.seed + 4)}};
  da::io::Json summary;
  summary["seed"] = static_cast<double>(opt.seed);
  summary["quick"] = opt.quick;
  summary["tasks"] = nEval;
  summary["dataset_size"] = nData;
  summary["object_side_m"] = side;
  for (int s = 0; s < 2; ++s) {
    const auto data = da::sampleTasks(region, nData, da::Rng::derive(opt.seed, 10 + s), 0.0);
    std::vector<examples::Outcome> out(data.size());
    da::ProgressReporter progress(std::string("dataset (") + sceneName[s] + ")", nData);
    da::parallelFor(
        nData, opt.threads,
        [&](long k, unsigned w) {
          // data[k].goal is the attractor centre; the label is where the object ended.
          out[static_cast<std::size_t>(k)] =
              examples::translate(*workers[static_cast<std::size_t>(s)][w],
                                  attractorTable(grid, data[static_cast<std::size_t>(k)].goal),
                                  data[static_cast<std::size_t>(k)].start, 400, false);
        },
        &progress);
    std::vector<int> good;
    for (int k = 0; k < nData; ++k)
      if (out[static_cast<std::size_t>(k)].ok) good.push_back(k);
    Eigen::MatrixXd goals(2, static_cast<Eigen::Index>(good.size()));
    Eigen::MatrixXd fields(Model::kOutputs, static_cast<Eigen::Index>(good.size()));
    da::io::CsvWriter csv({"start_x", "start_y", "center_x", "center_y", "final_x", "final_y"});
    for (std::size_t j = 0; j < good.size(); ++j) {
      const auto& task = data[static_cast<std::size_t>(good[j])];
      const Vec2 fin = out[static_cast<std::size_t>(good[j])].final;
      goals(0, static_cast<Eigen::Index>(j)) = fin.x();
      goals(1, static_cast<Eigen::Index>(j)) = fin.y();
      const Table t = attractorTable(grid, task.goal);
      fields.col(static_cast<Eigen::Index>(j)) = Model::encode(t.component(0), t.component(1));
      csv.row({task.start.x(), task.start.y(), task.goal.x(), task.goal.y(), fin.x(), fin.y()});
    }
    csv.save(opt.out + "/dataset_" + sceneName[s] + ".csv");
    summary[std::string("dataset_failed_") + sceneName[s]] = nData - static_cast<int>(good.size());
    for (int m = 0; m < 2; ++m) {
      da::nn::Adam adam(da::nn::AdamOptions{1e-2});
      da::nn::TrainOptions train;
      train.epochs = epochs;
      train.batchSize = 32;
      train.seed = da::Rng::derive(opt.seed, 20 + 2 * s + m);
      const auto r = models[s][m].fit(goals, fields, adam, train);
      std::fprintf(stderr, "trained %s on %s data: loss %.3g after %d epochs (%s)\n",
                   m ? "TC" : "MLP", sceneName[s], r.loss, r.epochs,
                   da::nn::trainStatusName(r.status));
      models[s][m].saveFile(opt.out + "/" + (m ? "tc_" : "mlp_") + sceneName[s] + ".model");
    }
  }

  // ---- evaluation -------------------------------------------------------------------------
  const auto tasks =
      da::sampleTasks(region, nEval, da::Rng::derive(opt.seed, 1), 2 * grid.spacing());
  const char* policyName[3] = {"ideal_attractor", "mlp", "tc"};
  std::vector<examples::Outcome> results[2][3];
  for (int s = 0; s < 2; ++s)
    for (int p = 0; p < 3; ++p) {
      auto& res = results[s][p];
      res.resize(tasks.size());
      // Tables are predicted up front: the models are not shared across threads.
      std::vector<Table> tables;
      for (const auto& t : tasks)
        tables.push_back(p == 0 ? attractorTable(grid, t.goal)
                                : modelTable(models[s][p - 1], t.goal));
      da::ProgressReporter progress(
          std::string("evaluate ") + policyName[p] + " (" + sceneName[s] + ")", nEval);
      da::parallelFor(
          nEval, opt.threads,
          [&](long k, unsigned w) {
            res[static_cast<std::size_t>(k)] = examples::translate(
                *workers[static_cast<std::size_t>(s)][w], tables[static_cast<std::size_t>(k)],
                tasks[static_cast<std::size_t>(k)].start, 400, true);
          },
          &progress);
    }

  // ---- report -------------------------------------------------------------------------------
  const double paper[3][2][2] = {{{0.143, 0.093}, {0.197, 0.076}},
                                 {{0.129, 0.011}, {0.124, 0.012}},
                                 {{0.114, 0.011}, {0.128, 0.012}}};
  std::ostringstream md;
  md << "| policy | mean error (m) | spacings | with z-defect (m) | spacings | paper | paper, "
        "z-defect |\n"
        "|---|---|---|---|---|---|---|\n";
  da::io::CsvWriter csv({"task", "scene", "policy", "start_x", "start_y", "goal_x", "goal_y",
                         "final_x", "final_y", "error_m", "ok"});
  da::io::Json table = da::io::Json::array();
  for (int p = 0; p < 3; ++p) {
    da::ErrorSummary sum[2];
    da::io::Json statuses[2];
    for (int s = 0; s < 2; ++s) {
      std::vector<double> err;
      int failed = 0;
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        const auto& o = results[s][p][k];
        auto& count = statuses[s][o.status];
        count = (count.type() == da::io::Json::Type::null ? 0.0 : count.number()) + 1.0;
        const double e = (o.final - tasks[k].goal).norm();
        if (o.ok)
          err.push_back(e);
        else
          ++failed;
        csv.row({double(k), double(s), double(p), tasks[k].start.x(), tasks[k].start.y(),
                 tasks[k].goal.x(), tasks[k].goal.y(), o.final.x(), o.final.y(), e,
                 o.ok ? 1.0 : 0.0});
      }
      sum[s] = da::summarize(err, failed);
    }
    md << "| " << policyName[p] << " | " << examples::meanStd(sum[0], 1) << " | "
       << examples::meanStd(sum[0], 1 / grid.spacing()) << " | " << examples::meanStd(sum[1], 1)
       << " | " << examples::meanStd(sum[1], 1 / grid.spacing()) << " | " << paper[p][0][0] << " ± "
       << paper[p][0][1] << " | " << paper[p][1][0] << " ± " << paper[p][1][1] << " |\n";
    da::io::Json row;
    row["policy"] = policyName[p];
    for (int s = 0; s < 2; ++s) {
      da::io::Json e;
      e["mean_m"] = sum[s].mean;
      e["std_m"] = sum[s].stddev;
      e["mean_spacings"] = sum[s].mean / grid.spacing();
      e["std_spacings"] = sum[s].stddev / grid.spacing();
      e["count"] = sum[s].count;
      e["failed"] = sum[s].failed;
      e["statuses"] = statuses[s];
      e["paper_mean_units"] = paper[p][s][0];
      e["paper_std_units"] = paper[p][s][1];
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
  da::io::writeText(opt.out + "/table.md", md.str());

  // Fig. 6: the ideal attractor's paths without and with defects. Fig. 7: arrows from the
  // intended to the achieved final position, per policy and array.
  for (int s = 0; s < 2; ++s) {
    da::io::SvgCanvas fig6 = da::io::arrayCanvas(grid, 520.0);
    da::io::drawCells(fig6, grid, [](int) { return "#f4f4f4"; });
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      fig6.polyline(results[s][0][k].path, da::io::paletteColor(static_cast<int>(k)), 1.5);
      fig6.circle(tasks[k].goal, 0.002, da::io::paletteColor(static_cast<int>(k)));
    }
    fig6.save(opt.out + "/fig6_paths_" + sceneName[s] + ".svg");
    for (int p = 0; p < 3; ++p) {
      da::io::SvgCanvas fig7 = da::io::arrayCanvas(grid, 420.0, 0.01, 24.0);
      da::io::drawCells(fig7, grid, [](int) { return "#f4f4f4"; });
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        fig7.circle(tasks[k].goal, 0.0015, "#333");
        fig7.arrow(tasks[k].goal, results[s][p][k].final, results[s][p][k].ok ? "#d62728" : "#999",
                   1.4);
      }
      fig7.textPx(Vec2(fig7.width() / 2, fig7.height() - 8),
                  std::string(policyName[p]) + ", " + sceneName[s] + " array", 13, "middle");
      fig7.save(opt.out + "/fig7_errors_" + policyName[p] + "_" + sceneName[s] + ".svg");
    }
  }
  std::printf("%s", md.str().c_str());
  std::printf("(errors in metres and in delta spacings of %.4f m; paper's units not stated)\n",
              grid.spacing());
  std::printf("wrote %s in %.0f s on %u threads\n", opt.out.c_str(), seconds, opt.threads);
  return 0;
}
