#pragma once
/// @file
/// The distal teacher (Jordan & Rumelhart 1992, "Forward models: supervised learning with a
/// distal teacher"): an inverse model trained through a learned forward model. Where many
/// commands give one outcome (the paper's ill-posed wall map, Sec. VI-B), regressing commands
/// on outcomes averages the solutions; training the inverse model so that the forward
/// model's prediction of its command's outcome meets the goal picks one of them.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/interrupt.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/learning/nn/loss.hpp"
#include "deltaarray/learning/nn/sequential.hpp"
#include "deltaarray/learning/nn/train.hpp"

namespace deltaarray::nn {

/// Options of trainThroughForwardModel().
struct DistalTeacherOptions {
  int epochs = 200;             ///< passes over the data, >= 0
  Eigen::Index batchSize = 32;  ///< samples per gradient step, >= 1
  /// Leading rows of each input that are context (for example the object's start), passed
  /// to the forward model unchanged before the command; the remaining rows are the goal.
  Eigen::Index contextRows = 0;
  std::uint64_t seed = 1;  ///< shuffling
};

/// Trains @p inverse, mapping x = [context; goal] to a command u, so that @p forward, mapping
/// [context; u] to an outcome, predicts the goal: minimises the mean over @p inputs of
/// |forward([context; inverse(x)]) - goal|^2 (MeanSquaredError) by gradient steps of
/// @p optimizer on the inverse model's parameters only; the forward model is not changed.
/// Returns the per-epoch losses as fit() does (status kDiverged, parameters restored to the
/// epoch's start, on a non-finite loss).
/// @throws invalid_argument when the shapes do not chain (inverse input contextRows + G
///   rows, inverse output U rows, forward input contextRows + U, forward output G), on an
///   empty or non-finite data set, or bad options; interrupted_error once Ctrl-C was pressed
///   (core/interrupt.hpp), before the next epoch starts.
template <typename Optimizer>
TrainResult trainThroughForwardModel(Sequential& inverse, Sequential& forward, Optimizer& optimizer,
                                     ConstBatchRef inputs,
                                     const DistalTeacherOptions& options = {}) {
  constexpr const char* kWhere = "trainThroughForwardModel";
  DELTAARRAY_CHECK(options.epochs >= 0, kWhere << ": epochs must be >= 0, got " << options.epochs);
  DELTAARRAY_CHECK(options.batchSize >= 1,
                   kWhere << ": batchSize must be >= 1, got " << options.batchSize);
  const Eigen::Index c = options.contextRows;
  const Eigen::Index in = inverse.inputShape().size(), u = inverse.outputShape().size();
  const Eigen::Index g = in - c;
  DELTAARRAY_CHECK(
      c >= 0 && g >= 1 && forward.inputShape().size() == c + u && forward.outputShape().size() == g,
      kWhere << ": models do not chain: inverse " << in << " -> " << u << ", forward "
             << forward.inputShape().size() << " -> " << forward.outputShape().size() << " with "
             << c << " context rows (expected forward " << c + u << " -> " << g << ")");
  DELTAARRAY_CHECK(inputs.rows() == in && inputs.cols() >= 1,
                   kWhere << ": expected inputs " << in << " x N with N >= 1, got " << inputs.rows()
                          << " x " << inputs.cols());
  checkAllFinite(inputs, kWhere, "inputs");

  const Eigen::Index n = inputs.cols(), bs = std::min(options.batchSize, n);
  std::vector<Eigen::Index> perm(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    perm[static_cast<std::size_t>(i)] = i;
  Rng rng(options.seed);
  Eigen::MatrixXd x(in, bs), fx(c + u, bs), gy(g, bs), gu(u, bs);
  TrainResult r;
  r.lossHistory.reserve(static_cast<std::size_t>(options.epochs));
  for (int e = 0; e < options.epochs; ++e) {
    throwIfInterrupted(kWhere);  // Ctrl-C (core/interrupt.hpp)
    for (std::size_t i = perm.size(); i-- > 1;)
      std::swap(perm[i], perm[static_cast<std::size_t>(rng.below(i + 1))]);
    const Eigen::VectorXd snapshot = inverse.parameters();
    double total = 0.0;
    for (Eigen::Index start = 0; start < n; start += bs) {
      const Eigen::Index m = std::min(bs, n - start);
      for (Eigen::Index j = 0; j < m; ++j)
        x.col(j) = inputs.col(perm[static_cast<std::size_t>(start + j)]);
      const auto command = inverse.forward(x.leftCols(m));
      fx.topLeftCorner(c, m) = x.topLeftCorner(c, m);
      fx.bottomLeftCorner(u, m) = command;
      const auto y = forward.forward(fx.leftCols(m));
      const double loss = MeanSquaredError::value(y, x.bottomLeftCorner(g, m));
      if (!std::isfinite(loss)) {
        inverse.parameters() = snapshot;
        r.status = TrainStatus::kDiverged;
        return r;
      }
      MeanSquaredError::gradient(y, x.bottomLeftCorner(g, m), gy.leftCols(m));
      forward.backward(gy.leftCols(m), true);
      gu.leftCols(m) = forward.inputGradient().bottomRows(u);
      inverse.backward(gu.leftCols(m));
      optimizer.step(inverse.parameters(), inverse.gradients());
      total += loss * static_cast<double>(m);
    }
    ++r.epochs;
    r.loss = total / static_cast<double>(n);
    r.lossHistory.push_back(r.loss);
  }
  return r;
}

}  // namespace deltaarray::nn
