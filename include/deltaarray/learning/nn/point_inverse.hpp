#pragma once
/// @file
/// A learned inverse model whose command is a point in the space of its context and outcome,
/// direct and refined by the distal teacher (distal_teacher.hpp).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/learning/nn/activation.hpp"
#include "deltaarray/learning/nn/adam.hpp"
#include "deltaarray/learning/nn/distal_teacher.hpp"
#include "deltaarray/learning/nn/inverse_models.hpp"
#include "deltaarray/learning/nn/sequential.hpp"
#include "deltaarray/learning/nn/standardizer.hpp"
#include "deltaarray/learning/nn/train.hpp"

namespace deltaarray::nn {

/// Options of PointInverseModel.
struct PointInverseOptions {
  std::vector<Eigen::Index> hidden = {32, 32};  ///< hidden widths of both networks
  /// Smooth, so that the distal teacher's gradients through the forward model are useful.
  ActivationKind activation = ActivationKind::kTanh;
  double learningRate = 3e-3;        ///< Adam's, for the direct inverse and the forward model
  double distalLearningRate = 1e-3;  ///< Adam's, for the distal refinement
  TrainOptions train;                ///< training of the direct inverse and the forward model
  DistalTeacherOptions teacher;      ///< the refinement (its contextRows: the dimension)
  std::uint64_t seed = 1;            ///< weights: the direct inverse's; the forward's seed + 1
};

/// What PointInverseModel::fit trained, model by model.
struct PointInverseFit {
  TrainResult direct, forward, distal;
};

/// An inverse model for a command that is a point in the space of its context and its
/// outcome: e.g. the stop point a corner fixture is designed for (tasks/wall_design.hpp),
/// chosen from the object's start (the context) for a goal (the outcome) that the object
/// reaches only approximately. Learned from (context, command, outcome) samples:
/// - the direct inverse (context, outcome) -> command, regressed on the samples;
/// - a forward model (context, command) -> outcome;
/// - the distal inverse: the direct one refined by the distal teacher, so that the forward
///   model's prediction of its command's outcome meets the goal (trainThroughForwardModel).
/// Every point goes through one standardisation, fitted on the outcomes. Networks: MLPs
/// 2 dim -> hidden -> dim (makeMlp).
class PointInverseModel {
 public:
  /// Untrained models for points of @p dim coordinates.
  /// @throws invalid_argument for dim < 1 and what makeMlp refuses.
  explicit PointInverseModel(Eigen::Index dim, const PointInverseOptions& options = {});

  /// Trains the three models on samples k (columns) @p contexts, @p commands, @p outcomes:
  /// the direct inverse and the forward model first (TrainOptions), then the distal inverse
  /// from the direct one. The standardisation is refitted on every call; the direct inverse
  /// and the forward model continue from their weights (a second call trains them further).
  /// @throws invalid_argument unless all three are dim x N with N >= 1, for outcomes the
  ///   standardisation cannot fit (Standardizer::fit: non-finite, or so spread that their
  ///   variance overflows, such as +-1e200), for contexts or commands that are not finite
  ///   once standardised by the outcomes' scale, and what the training refuses.
  PointInverseFit fit(const Eigen::MatrixXd& contexts, const Eigen::MatrixXd& commands,
                      const Eigen::MatrixXd& outcomes);

  /// The command for @p goal from @p context: the distal inverse's, or with @p distal false
  /// the direct one's. Not thread-safe (the networks' buffers): copy the model per thread.
  /// @throws invalid_argument for points that are not dim long or not finite, or whose
  ///   command is not finite (points so far outside the training data that the networks
  ///   overflow, or weights a diverged training left non-finite): never a NaN command.
  Eigen::VectorXd command(const Eigen::VectorXd& context, const Eigen::VectorXd& goal,
                          bool distal = true);

  const Sequential& direct() const { return direct_; }
  const Sequential& forward() const { return forward_; }
  const Sequential& distal() const { return distal_; }
  /// The standardisation of every point (fitted on the outcomes).
  const Standardizer& scale() const { return scale_; }

 private:
  static PointInverseOptions checkedOptions(Eigen::Index dim, PointInverseOptions options);

  PointInverseOptions options_;
  Standardizer scale_;
  Sequential direct_, forward_, distal_;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE PointInverseModel::PointInverseModel(Eigen::Index dim,
                                                       const PointInverseOptions& options)
    : options_(checkedOptions(dim, options)),
      scale_(dim),
      direct_(makeMlp(2 * dim, options.hidden, dim, options.activation, options.seed)),
      forward_(makeMlp(2 * dim, options.hidden, dim, options.activation, options.seed + 1)),
      distal_(direct_) {}

DELTAARRAY_INLINE PointInverseFit PointInverseModel::fit(const Eigen::MatrixXd& contexts,
                                                         const Eigen::MatrixXd& commands,
                                                         const Eigen::MatrixXd& outcomes) {
  const Eigen::Index d = scale_.features(), n = contexts.cols();
  DELTAARRAY_CHECK(n >= 1 && contexts.rows() == d && commands.rows() == d && outcomes.rows() == d &&
                       commands.cols() == n && outcomes.cols() == n,
                   "PointInverseModel::fit: contexts, commands and outcomes must be "
                       << d << " x N with N >= 1, got " << contexts.rows() << " x " << n << ", "
                       << commands.rows() << " x " << commands.cols() << " and " << outcomes.rows()
                       << " x " << outcomes.cols());
  scale_.fit(outcomes);
  Eigen::MatrixXd contextOutcome(2 * d, n), contextCommand(2 * d, n);
  contextOutcome << scale_.transform(contexts), scale_.transform(outcomes);
  contextCommand << contextOutcome.topRows(d), scale_.transform(commands);
  checkAllFinite(contextCommand, "PointInverseModel::fit",
                 "contexts and commands standardised by the outcomes' mean and stddev");
  PointInverseFit out;
  Adam directAdam(AdamOptions{options_.learningRate}),
      forwardAdam(AdamOptions{options_.learningRate});
  out.direct =
      nn::fit(direct_, directAdam, contextOutcome, contextCommand.bottomRows(d), options_.train);
  out.forward =
      nn::fit(forward_, forwardAdam, contextCommand, contextOutcome.bottomRows(d), options_.train);
  distal_ = direct_;
  Adam distalAdam(AdamOptions{options_.distalLearningRate});
  out.distal =
      trainThroughForwardModel(distal_, forward_, distalAdam, contextOutcome, options_.teacher);
  return out;
}

DELTAARRAY_INLINE Eigen::VectorXd PointInverseModel::command(const Eigen::VectorXd& context,
                                                             const Eigen::VectorXd& goal,
                                                             bool distal) {
  const Eigen::Index d = scale_.features();
  DELTAARRAY_CHECK(context.size() == d && goal.size() == d,
                   "PointInverseModel::command: context and goal must have "
                       << d << " coordinates, got " << context.size() << " and " << goal.size());
  checkAllFinite(context, "PointInverseModel::command", "context");
  checkAllFinite(goal, "PointInverseModel::command", "goal");
  Eigen::VectorXd x(2 * d);
  x << scale_.transform(context), scale_.transform(goal);
  Eigen::VectorXd u(d);
  scale_.inverseTransform((distal ? distal_ : direct_).predict(x), u);
  DELTAARRAY_CHECK(u.allFinite(), "PointInverseModel::command: the "
                                      << (distal ? "distal" : "direct")
                                      << " inverse's command must be finite, got (" << u.transpose()
                                      << ") (context and goal far outside the training "
                                         "data, or a training that diverged)");
  return u;
}

DELTAARRAY_INLINE PointInverseOptions
PointInverseModel::checkedOptions(Eigen::Index dim, PointInverseOptions options) {
  DELTAARRAY_CHECK(dim >= 1, "PointInverseModel: dim must be >= 1, got " << dim);
  checkPositive(options.learningRate, "PointInverseModel", "learningRate");
  checkPositive(options.distalLearningRate, "PointInverseModel", "distalLearningRate");
  options.teacher.contextRows = dim;
  return options;
}
#endif

}  // namespace deltaarray::nn
