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
// 6. Beyond the paper (issue 29): the diagnosis of the learned rows from the same datasets
//    (the scatter of nearby centres' rollouts, a kNN bar, the networks' held-out fit, a map of
//    the mean residual) and three corrections, each an attractor at a learned centre: the
//    stop point's residual learned forward, a start-and-goal input, and data aggregation
//    (half the rollouts, then two rounds of the learned policy relabelled).
//    What more rollouts buy: --rollouts N per dataset (default 1000, the paper's; a dataset
//    of N holds the first N/2 rollouts of one of 2N, same seed), and in every run the
//    diagnosis' learning curve (learning_curve_<array>.svg) on 1/8, 1/4, 1/2 and all of them.
// Writes table.md, summary.json (with diagnosis_<array>), tasks.csv, dataset CSVs, loss
// curves (losses_<array>.csv), Fig. 6 paths, Fig. 7 arrows, residual maps and learning curves.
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

#include <Eigen/QR>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <utility>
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

// ---- Issue 29: what of the learned rows' error is scatter, learnable bias and fit, and the
// corrections that beat the attractor (beyond the paper) ----

/// A dataset as points (2 x n each, m): where each rollout started, the attractor centre it
/// was given, and where the object ended.
struct Samples {
  Eigen::MatrixXd start{2, 0};
  Eigen::MatrixXd centre{2, 0};
  Eigen::MatrixXd final{2, 0};
  Eigen::Index size() const { return final.cols(); }
  void append(const Vec2& s, const Vec2& c, const Vec2& f) {
    const Eigen::Index n = size();
    for (Eigen::MatrixXd* m : {&start, &centre, &final})
      m->conservativeResize(2, n + 1);
    start.col(n) = s;
    centre.col(n) = c;
    final.col(n) = f;
  }
};

/// The dataset's columns whose task index is below @p below (all by default).
Samples samplesOf(const da::InverseDataset& d, const std::vector<da::TranslationTask>& tasks,
                  int below = std::numeric_limits<int>::max()) {
  Samples x;
  for (Eigen::Index j = 0; j < d.size(); ++j) {
    const int k = d.used[std::size_t(j)];
    if (k >= below) continue;
    x.append(tasks[std::size_t(k)].start, tasks[std::size_t(k)].goal, d.inputs.col(j));
  }
  return x;
}

/// The kNN regressor of @p targets on @p inputs, k by 5-fold cross-validation among powers of
/// two (as many as the data allows; --quick has a handful of samples).
da::KnnRegressor fitKnn(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                        std::vector<da::KnnFoldScore>* scores = nullptr) {
  const auto n = static_cast<int>(inputs.cols());
  if (n < 4) return da::KnnRegressor(inputs, targets, 1);
  const int folds = std::min(5, n);
  const int largest = n - (n + folds - 1) / folds;
  std::vector<int> ks;
  for (int k = 1; k <= std::min(64, largest); k *= 2)
    ks.push_back(k);
  return da::KnnRegressor::crossValidate(inputs, targets, ks, folds, scores);
}

/// How far a goal-only map can get: for every sample, a linear fit final = a + B (centre -
/// centre_j) on the @p neighbours nearest other centres predicts its final position; the mean
/// distance of prediction and final (m) is the scatter of nearby centres' rollouts, which no
/// map from the goal removes (with the local fit's own error, small at 40 samples per
/// spacing squared).
double localScatter(const Samples& x, int neighbours) {
  const Eigen::Index n = x.size();
  const Eigen::Index k = std::min<Eigen::Index>(neighbours, n - 1);
  if (k < 1) return 0.0;
  const Eigen::Index params = k >= 6 ? 3 : 1;  // a constant where too few for a plane
  double total = 0.0;
  std::vector<std::pair<double, Eigen::Index>> d(std::size_t(n - 1));
  for (Eigen::Index j = 0; j < n; ++j) {
    std::size_t m = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (i != j) d[m++] = {(x.centre.col(i) - x.centre.col(j)).squaredNorm(), i};
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    Eigen::MatrixXd a(k, params);
    Eigen::MatrixXd b(k, 2);
    for (Eigen::Index r = 0; r < k; ++r) {
      const Eigen::Index i = d[std::size_t(r)].second;
      a(r, 0) = 1.0;
      if (params == 3) a.block(r, 1, 1, 2) = (x.centre.col(i) - x.centre.col(j)).transpose();
      b.row(r) = x.final.col(i).transpose();
    }
    const Eigen::MatrixXd coef = a.colPivHouseholderQr().solve(b);
    total += (coef.row(0).transpose() - x.final.col(j)).norm();
  }
  return total / double(n);
}

/// Held-out and training loss of one of the paper's networks, trained as the reference rows
/// (same seed, optimiser, epochs) on 4/5 of the samples (column j held out when j mod 5 == 0),
/// with the held-out loss every kLossEvery epochs and the held-out error of the centres its
/// fields encode (an attractor field is linear in its centre: c = mean_i (p_i + V_i / k)).
struct NetFit {
  std::vector<double> train;        ///< training loss of every epoch
  std::vector<double> heldOut;      ///< held-out loss every kLossEvery epochs
  double heldOutCentreError = 0.0;  ///< mean |decoded centre - true centre| on held-out, m
  double trainCentreError = 0.0;    ///< the same on the training samples, m
};
constexpr int kLossEvery = 10;

Vec2 centreOfTable(const Grid& grid, const Model::Field& vx, const Model::Field& vy) {
  Vec2 c = Vec2::Zero();
  for (int i = 0; i < Grid::kSize; ++i) {
    const int r = i / Grid::kCols;
    const int col = i % Grid::kCols;
    c += grid.center(i) + Vec2(vx(r, col), vy(r, col)) / kGain;
  }
  return c / double(Grid::kSize);
}

NetFit heldOutFit(const Grid& grid, Model model, const da::InverseDataset& d,
                  const da::nn::TrainOptions& train) {
  std::vector<Eigen::Index> in;
  std::vector<Eigen::Index> out;
  for (Eigen::Index j = 0; j < d.size(); ++j)
    (j % 5 == 0 ? out : in).push_back(j);
  NetFit f;
  if (out.empty() || in.empty()) return f;
  const Eigen::MatrixXd goals = d.inputs(Eigen::all, in);
  const Eigen::MatrixXd targets = d.targets(Eigen::all, in);
  const Eigen::MatrixXd testTargets = d.targets(Eigen::all, out);
  da::nn::Standardizer scale(2);
  scale.fit(goals);
  model.setStandardizer(scale);
  const Eigen::MatrixXd z = scale.transform(goals);
  const Eigen::MatrixXd zTest = scale.transform(d.inputs(Eigen::all, out));
  da::nn::Adam adam(da::nn::AdamOptions{1e-2});
  const auto r = da::nn::fit(model.network(), adam, z, targets, train, [&](int epoch, double) {
    if ((epoch + 1) % kLossEvery != 0) return;
    da::nn::Sequential probe = model.network();  // the trainer keeps its own buffers' sizes
    f.heldOut.push_back(da::nn::MeanSquaredError::value(probe.forward(zTest), testTargets));
  });
  f.train = r.lossHistory;
  auto centreError = [&](const std::vector<Eigen::Index>& cols) {
    double e = 0.0;
    Model::Field vx;
    Model::Field vy;
    for (Eigen::Index j : cols) {
      Model::decode(d.targets.col(j), vx, vy);
      const Vec2 truth = centreOfTable(grid, vx, vy);
      model.predict(Vec2(d.inputs.col(j)), vx, vy);
      e += (centreOfTable(grid, vx, vy) - truth).norm();
    }
    return e / double(cols.size());
  };
  f.heldOutCentreError = centreError(out);
  f.trainCentreError = centreError(in);
  return f;
}

/// The learned centre models of the corrections, one array's.
struct Corrections {
  da::KnnRegressor bar;         ///< final -> centre - final (the goal-only bar)
  da::KnnRegressor residual;    ///< centre -> final - centre (the stop point's residual)
  da::KnnRegressor startGoal;   ///< (final, w (final - start)) -> centre - final
  da::KnnRegressor aggregated;  ///< the residual model after the aggregation rounds
  double travelWeight = 0.0;    ///< of startGoal's input
};
constexpr int kScatterNeighbours = 16;  // the local fit's neighbourhood: ~0.3 spacings
constexpr int kAggregationRounds = 2;   // after the first half: 2 x 250 rollouts

/// Weight (dimensionless) of the travel (final - start) beside the goal in the start-and-goal
/// input; chosen by cross-validation in fitStartGoal.
const double kTravelWeights[] = {0.05, 0.1, 0.2};

Eigen::MatrixXd startGoalInputs(const Samples& x, double w) {
  Eigen::MatrixXd in(4, x.size());
  in.topRows(2) = x.final;
  in.bottomRows(2) = w * (x.final - x.start);
  return in;
}

/// The tasks with their goals replaced by the commanded attractor centres.
std::vector<da::TranslationTask> commanded(const std::vector<da::TranslationTask>& tasks,
                                           const std::vector<Vec2>& centres) {
  std::vector<da::TranslationTask> out = tasks;
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k].goal = centres[k];
  return out;
}

da::io::Json knnJson(const da::KnnRegressor& m, const std::vector<da::KnnFoldScore>& scores,
                     double spacing) {
  da::io::Json j;
  j["k"] = m.k();
  da::io::Json cv = da::io::Json::array();
  for (const da::KnnFoldScore& f : scores) {
    da::io::Json e;
    e["k"] = f.k;
    e["held_out_mean_spacings"] = f.meanError / spacing;
    cv.push(e);
    if (f.k == m.k()) j["held_out_mean_spacings"] = f.meanError / spacing;
  }
  j["cross_validation"] = cv;
  return j;
}

/// What more rollouts buy, from one dataset: the held-out (cross-validated) error of the kNN
/// bar and of the residual kNN, and the local scatter, on its first eighth, quarter, half and
/// all of its rollouts (the dataset tasks are drawn one after another, so a run with more
/// --rollouts holds a shorter run's dataset as its first rollouts).
/// Also drawn, the three against the rollouts used, as the SVG @p path (with two points or more).
da::io::Json learningCurve(const da::InverseDataset& dataset,
                           const std::vector<da::TranslationTask>& tasks, double spacing,
                           const std::string& path, const std::string& title) {
  da::io::Json curve = da::io::Json::array();
  std::vector<double> used, bar, residual, scatter;
  const int n = int(tasks.size());
  for (int part : {8, 4, 2, 1}) {
    const Samples sub = samplesOf(dataset, tasks, n / part);
    if (sub.size() < 2 * kScatterNeighbours) continue;  // too few for the local fits
    std::vector<da::KnnFoldScore> scores;
    da::io::Json row;
    row["rollouts"] = n / part;
    row["samples"] = sub.size();
    row["knn_goal_held_out_spacings"] = knnJson(fitKnn(sub.final, sub.centre - sub.final, &scores),
                                                scores, spacing)["held_out_mean_spacings"];
    row["residual_knn_held_out_spacings"] =
        knnJson(fitKnn(sub.centre, sub.final - sub.centre, &scores), scores,
                spacing)["held_out_mean_spacings"];
    row["scatter_spacings"] = localScatter(sub, kScatterNeighbours) / spacing;
    used.push_back(double(n / part));
    bar.push_back(row["knn_goal_held_out_spacings"].number());
    residual.push_back(row["residual_knn_held_out_spacings"].number());
    scatter.push_back(row["scatter_spacings"].number());
    curve.push(row);
  }
  if (used.size() >= 2) {
    da::io::LinePlot plot(title, "rollouts in the dataset", "spacings");
    plot.add({"kNN bar final -> centre, held out", used, bar, "#1f77b4", true});
    plot.add({"kNN centre -> final (residual), held out", used, residual, "#2ca02c", true});
    plot.add({"local scatter (16 nearest centres)", used, scatter, "#7f7f7f", true});
    plot.yFromZero().legendInside().save(path);
  }
  return curve;
}

/// Map of the mean residual (final - centre) of the rollouts whose centre lies in each delta's
/// cell: cells shaded by its length (mm), arrows from the delta centres scaled by
/// kResidualArrowScale. Returns how much of the residual's variance the cell means explain on
/// the samples they were not computed from (cell means from even columns, scored on odd ones,
/// and back): near 0 means the residual is scatter, near 1 a smooth bias of position.
constexpr double kResidualArrowScale = 4.0;
double saveResidualMap(const std::string& path, const Grid& grid, const Samples& x,
                       const std::string& caption) {
  auto cellMeans = [&](int parity, std::vector<Vec2>& mean, std::vector<int>& count) {
    mean.assign(Grid::kSize, Vec2::Zero());
    count.assign(Grid::kSize, 0);
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const auto cell = grid.cellContaining(x.centre.col(j));
      if (!cell || (parity >= 0 && j % 2 != parity)) continue;
      mean[std::size_t(*cell)] += x.final.col(j) - x.centre.col(j);
      ++count[std::size_t(*cell)];
    }
    for (int i = 0; i < Grid::kSize; ++i)
      if (count[std::size_t(i)] > 0) mean[std::size_t(i)] /= double(count[std::size_t(i)]);
  };
  double total = 0.0;
  double unexplained = 0.0;
  for (int parity = 0; parity < 2; ++parity) {
    std::vector<Vec2> mean;
    std::vector<int> count;
    cellMeans(parity, mean, count);
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const auto cell = grid.cellContaining(x.centre.col(j));
      if (!cell || j % 2 == parity) continue;
      const Vec2 r = x.final.col(j) - x.centre.col(j);
      total += r.squaredNorm();
      unexplained += (r - mean[std::size_t(*cell)]).squaredNorm();
    }
  }
  std::vector<Vec2> mean;
  std::vector<int> count;
  cellMeans(-1, mean, count);
  std::vector<double> mm(Grid::kSize, 0.0);
  for (int i = 0; i < Grid::kSize; ++i)
    mm[std::size_t(i)] = 1e3 * mean[std::size_t(i)].norm();
  da::io::SvgCanvas figure = da::io::arrayCanvas(grid, 420.0, 0.01, 24.0);
  da::io::drawDeltaScores(figure, grid, mm, 1.0);  // labels the longest only
  for (int i = 0; i < Grid::kSize; ++i)
    if (count[std::size_t(i)] > 0)
      figure.arrow(grid.center(i), grid.center(i) + kResidualArrowScale * mean[std::size_t(i)],
                   "#1f4e9c");
  figure.textPx(Vec2(figure.width() / 2, figure.height() - 8), caption, 13, "middle");
  figure.save(path);
  return total > 0.0 ? 1.0 - unexplained / total : 0.0;
}

/// The centre for @p goal from a residual model r(centre) = final - centre: the fixed point of
/// c <- goal - r(c) (kResidualIterations steps from c = goal), keeping the iterate whose
/// predicted final c + r(c) is nearest the goal (the map is piecewise, the iteration may cycle).
constexpr int kResidualIterations = 6;
Vec2 residualCentre(const da::KnnRegressor& r, const Vec2& goal, bool& extrapolated) {
  Vec2 c = goal;
  Vec2 best = goal;
  double bestMiss = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kResidualIterations; ++i) {
    const da::KnnPrediction p = r.predict(c);
    const Vec2 rc = p.value;
    const double miss = (c + rc - goal).norm();
    if (miss < bestMiss) {
      bestMiss = miss;
      best = c;
      extrapolated = p.extrapolated;
    }
    c = goal - rc;
  }
  return best;
}

// The policies, in the table's order; the first kPaperPolicies are the paper's Table rows
// (report::paper::kTable1), position feedback is ours.
// After them the corrections of issue 29 (beyond the paper; each an attractor at a learned
// centre, from the same 1000 rollouts per array): the goal-only kNN bar, the learned residual
// of the stop point, the start-and-goal input, and data aggregation.
enum Policy : int {
  kIdealAttractor,
  kMlp,
  kTc,
  kPositionFeedback,
  kKnnBar,
  kResidual,
  kStartGoal,
  kAggregated,
  kPolicies
};
constexpr int kPaperPolicies = kPositionFeedback;
constexpr int kFirstCorrection = kKnnBar;
const char* const kPolicyName[kPolicies] = {"ideal_attractor",
                                            "mlp",
                                            "tc",
                                            "position_feedback",
                                            "knn_goal",
                                            "residual_knn",
                                            "start_goal_knn",
                                            "aggregated_residual_knn"};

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
  std::optional<unsigned> rollouts;  // per dataset (--rollouts; 1000, or 8 with --quick)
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
    auto untrained = [&](int m) {
      return m == kMlpModel ? Model::mlp(x.opt.seed + 1 + 2 * unsigned(s))
                            : Model::transposeConv(x.opt.seed + 2 + 2 * unsigned(s));
    };
    Model models[kModels] = {untrained(kMlpModel), untrained(kTcModel)};
    da::io::Json diagnosis;
    da::io::CsvWriter losses({"model", "epoch", "train_loss", "split_train_loss", "held_out_loss"});
    for (int m = 0; m < kModels; ++m) {
      da::nn::Adam adam(da::nn::AdamOptions{1e-2});
      da::nn::TrainOptions train;
      train.epochs = x.opt.quick ? 100 : 400;
      train.seed = da::Rng::derive(x.opt.seed, 20 + 2 * unsigned(s) + unsigned(m));
      const auto r = models[m].fit(dataset.inputs, dataset.targets, adam, train);
      std::fprintf(stderr, "trained %s on %s data: loss %.3g after %d epochs (%s)\n", kModelName[m],
                   scene.c_str(), r.loss, r.epochs, da::nn::toString(r.status));
      models[m].saveFile(x.opt.out + "/" + kModelFilePrefix[m] + scene + ".model");
      // Diagnosis (c): the same network and training on 4/5 of the data, scored on the rest.
      const NetFit f = heldOutFit(x.grid, untrained(m), dataset, train);
      for (std::size_t e = 0; e < f.heldOut.size(); ++e) {
        const std::size_t epoch = (e + 1) * kLossEvery - 1;
        losses.row(
            {double(m), double(epoch + 1), r.lossHistory[epoch], f.train[epoch], f.heldOut[e]});
      }
      da::io::Json net;
      net["train_loss"] = r.loss;
      net["split_train_loss"] = f.train.empty() ? 0.0 : f.train.back();
      net["held_out_loss"] = f.heldOut.empty() ? 0.0 : f.heldOut.back();
      net["held_out_centre_error_spacings"] = f.heldOutCentreError / x.grid.spacing();
      net["train_centre_error_spacings"] = f.trainCentreError / x.grid.spacing();
      diagnosis[kPolicyName[kMlp + m]] = net;
    }
    losses.save(x.opt.out + "/losses_" + scene + ".csv");
    // Diagnosis (a), (b), (d) and the corrections' models, from the same rollouts.
    const double spacing = x.grid.spacing();
    const Samples samples = samplesOf(dataset, x.data[s]);
    diagnosis["mean_residual_spacings"] =
        (samples.final - samples.centre).colwise().norm().mean() / spacing;
    diagnosis["scatter_spacings"] = localScatter(samples, kScatterNeighbours) / spacing;
    diagnosis["residual_explained_by_cell_means"] =
        saveResidualMap(x.opt.out + "/residual_map_" + scene + ".svg", x.grid, samples,
                        "mean final - centre per cell (x4), " + scene + " array");
    Corrections corr;
    std::vector<da::KnnFoldScore> scores;
    corr.bar = fitKnn(samples.final, samples.centre - samples.final, &scores);
    diagnosis["knn_goal"] = knnJson(corr.bar, scores, spacing);
    corr.residual = fitKnn(samples.centre, samples.final - samples.centre, &scores);
    diagnosis["residual_knn"] = knnJson(corr.residual, scores, spacing);
    diagnosis["learning_curve"] =
        learningCurve(dataset, x.data[s], spacing, x.opt.out + "/learning_curve_" + scene + ".svg",
                      "what more rollouts buy, " + scene + " array");
    double bestCv = std::numeric_limits<double>::infinity();
    da::io::Json travel = da::io::Json::array();
    for (double w : kTravelWeights) {
      da::KnnRegressor m =
          fitKnn(startGoalInputs(samples, w), samples.centre - samples.final, &scores);
      da::io::Json j = knnJson(m, scores, spacing);
      j["travel_weight"] = w;
      travel.push(j);
      const double cv = j["held_out_mean_spacings"].number();
      if (cv < bestCv) {
        bestCv = cv;
        corr.startGoal = m;
        corr.travelWeight = w;
      }
    }
    diagnosis["start_goal_knn"] = travel;
    // (b) Data aggregation within the same budget: half the rollouts as above, then rounds of
    // the residual policy on the next dataset tasks, relabelled with where the object ended.
    const int half = int(x.data[s].size()) / 2;
    Samples aggregated = samplesOf(dataset, x.data[s], half);
    corr.aggregated = fitKnn(aggregated.centre, aggregated.final - aggregated.centre);
    for (int round = 0; round < kAggregationRounds; ++round) {
      const int n = int(x.data[s].size());
      const int begin = half + round * (n - half) / kAggregationRounds;
      const int end = half + (round + 1) * (n - half) / kAggregationRounds;
      const std::vector<da::TranslationTask> tasks(x.data[s].begin() + begin,
                                                   x.data[s].begin() + end);
      std::vector<Vec2> centres;
      for (const da::TranslationTask& t : tasks) {
        bool extrapolated = false;
        centres.push_back(residualCentre(corr.aggregated, t.goal, extrapolated));
      }
      const std::vector<da::TranslationTask> sent = commanded(tasks, centres);
      const std::vector<Job> roundJobs = da::translationJobs(
          sent, [&](const da::TranslationTask& t) { return attractorTable(x.grid, t.goal); });
      da::ProgressReporter rp("aggregation round " + std::to_string(round + 1) + " (" + scene + ")",
                              static_cast<long>(roundJobs.size()));
      const auto roundOut = examples::runTranslations(workers, roundJobs, x.run, &rp);
      double miss = 0.0;
      int ok = 0;
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        if (!roundOut[k].ok()) continue;
        aggregated.append(tasks[k].start, centres[k], roundOut[k].final);
        miss += (roundOut[k].final - tasks[k].goal).norm();
        ++ok;
      }
      diagnosis["aggregation_round_" + std::to_string(round + 1) + "_mean_error_spacings"] =
          ok > 0 ? miss / ok / spacing : 0.0;
      corr.aggregated = fitKnn(aggregated.centre, aggregated.final - aggregated.centre);
    }
    diagnosis["aggregated_samples"] = aggregated.size();
    diagnosis["start_goal_travel_weight"] = corr.travelWeight;
    // The corrections' centres for the evaluation tasks, and how many are extrapolated.
    std::vector<Vec2> centres[kPolicies];
    for (int p = kFirstCorrection; p < kPolicies; ++p) {
      int extrapolated = 0;
      for (const da::TranslationTask& t : x.tasks) {
        bool e = false;
        Vec2 c = t.goal;
        if (p == kKnnBar) {
          const da::KnnPrediction q = corr.bar.predict(t.goal);
          c = t.goal + q.value;
          e = q.extrapolated;
        } else if (p == kResidual) {
          c = residualCentre(corr.residual, t.goal, e);
        } else if (p == kStartGoal) {
          Eigen::Vector4d in;
          in << t.goal, corr.travelWeight * (t.goal - t.start);
          const da::KnnPrediction q = corr.startGoal.predict(in);
          c = t.goal + q.value;
          e = q.extrapolated;
        } else {
          c = residualCentre(corr.aggregated, t.goal, e);
        }
        centres[p].push_back(c);
        extrapolated += e ? 1 : 0;
      }
      diagnosis["extrapolated_" + std::string(kPolicyName[p])] = extrapolated;
    }
    for (int m = 0; m < kModels; ++m) {  // the paper's networks: goals beyond their data
      int extrapolated = 0;
      for (const da::TranslationTask& t : x.tasks)
        extrapolated += models[m].extrapolates(t.goal) ? 1 : 0;
      diagnosis["extrapolated_" + std::string(kPolicyName[kMlp + m])] = extrapolated;
    }
    summary["diagnosis_" + scene] = diagnosis;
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
                   if (p >= kFirstCorrection)
                     return attractorTable(x.grid, centres[p][std::size_t(&t - x.tasks.data())]);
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
  // 60 ticks (3 s; clang -O1: 16 of 200 ticks cost 14.6 CPU s, 8 of 200 10.1, 8 of 100 5.3;
  // 60 since issue 29, whose corrections about double the rollouts: 2 x 2 aggregation
  // rollouts and 4 more policies on the 3 tasks, per array and variant).
  const int nData = int(x.rollouts.value_or(opt.quick ? 8u : 1000u));
  x.run.ticks = opt.quick ? 60 : 400;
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
        .integer("--rollouts", x.rollouts, 8u, 100000u, "N",
                 "rollouts per dataset (default 1000, --quick 8)")
        .choice("--variants", variants, {"plain", "footprint", "both"},
                "without and/or with footprint activation")
        .choice("--engine", engine, da::engineNames(), "the physics engine");
    cli.parse(argc, argv);
    return da::withEngine(
        engine, [&](auto tag) { return exampleMain<typename decltype(tag)::Engine>(x, variants); });
  });
}
