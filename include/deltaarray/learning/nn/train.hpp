#pragma once
/// @file
/// Mini-batch training of a Sequential network with the mean-squared-error loss.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/interrupt.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/learning/nn/loss.hpp"
#include "deltaarray/learning/nn/sequential.hpp"

namespace deltaarray::nn {

/// Options of a training run.
struct TrainOptions {
  int epochs = 100;             ///< passes over the data, >= 0
  Eigen::Index batchSize = 32;  ///< samples per gradient step, >= 1 (the last may be smaller)
  std::uint64_t seed = 0;       ///< seed of the shuffling stream
  bool shuffle = true;          ///< reshuffle the samples every epoch
  double targetLoss = 0.0;      ///< stop once an epoch's mean loss is <= this (0: never)
};

/// How a training run ended.
enum class TrainStatus {
  kCompleted,         ///< all epochs ran
  kTargetReached,     ///< the epoch loss reached TrainOptions::targetLoss
  kDiverged,          ///< a batch loss was NaN or infinite: training stopped, and the
                      ///< parameters were restored to those at the start of that epoch
  kStoppedByCallback  ///< the per-epoch callback returned false
};

/// The name of @p s as a snake_case token, e.g. "target_reached" (as every toString of the
/// library).
const char* toString(TrainStatus s);

/// Result of a training run.
struct TrainResult {
  TrainStatus status = TrainStatus::kCompleted;  ///< how it ended
  int epochs = 0;                                ///< epochs completed (with a finite loss)
  double loss = std::numeric_limits<double>::quiet_NaN();  ///< last finite epoch loss
  std::vector<double> lossHistory;  ///< mean training loss of every completed epoch
};

/// Runs epochs of mini-batch gradient descent on (inputs, targets) for one network and one
/// optimiser, owning every buffer it needs: after its first epoch, an epoch allocates
/// nothing (the network's buffers are sized for batchSize, the last smaller batch uses a
/// block of them).
///
/// @tparam Optimizer has `void step(Eigen::Ref<Eigen::VectorXd> params,
///         const Eigen::Ref<const Eigen::VectorXd>& grads)` (Adam, Sgd).
template <typename Optimizer>
class Trainer {
 public:
  /// Keeps references to @p net and @p optimizer (they must outlive the trainer).
  /// @throws invalid_argument on bad options.
  Trainer(Sequential& net, Optimizer& optimizer, const TrainOptions& options)
      : net_(net), opt_(optimizer), o_(options), rng_(options.seed) {
    DELTAARRAY_CHECK(options.epochs >= 0, "Trainer: epochs must be >= 0, got " << options.epochs);
    DELTAARRAY_CHECK(options.batchSize >= 1,
                     "Trainer: batchSize must be >= 1, got " << options.batchSize);
    checkNonNegative(options.targetLoss, "Trainer", "targetLoss");
  }

  /// Checks a data set: inputs inputShape().size() x N, targets outputShape().size() x N,
  /// N >= 1, all finite. @throws invalid_argument otherwise (empty batch, mismatched sizes,
  /// NaN or infinity).
  void checkData(ConstBatchRef inputs, ConstBatchRef targets) const {
    const char* where = "Trainer";
    DELTAARRAY_CHECK(inputs.cols() >= 1, where << ": empty data set (no samples)");
    DELTAARRAY_CHECK(
        inputs.rows() == net_.inputShape().size() && targets.rows() == net_.outputShape().size() &&
            targets.cols() == inputs.cols(),
        where << ": expected inputs " << net_.inputShape().size() << " x N and targets "
              << net_.outputShape().size() << " x N, got " << inputs.rows() << " x "
              << inputs.cols() << " and " << targets.rows() << " x " << targets.cols());
    checkAllFinite(inputs, where, "inputs");
    checkAllFinite(targets, where, "targets");
  }

  /// One epoch over the data (checked by checkData() beforehand). Returns the mean batch
  /// loss (weighted by batch size), or NaN when a batch loss was not finite, in which case
  /// the parameters are back to those at the start of the epoch.
  double epoch(ConstBatchRef inputs, ConstBatchRef targets) {
    const Eigen::Index n = inputs.cols();
    const Eigen::Index bs = std::min(o_.batchSize, n);
    if (static_cast<Eigen::Index>(perm_.size()) != n) {
      perm_.resize(static_cast<std::size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i)
        perm_[static_cast<std::size_t>(i)] = i;
    }
    if (o_.shuffle) {
      for (std::size_t i = perm_.size(); i-- > 1;) {
        std::swap(perm_[i], perm_[static_cast<std::size_t>(rng_.below(i + 1))]);
      }
    }
    if (xb_.cols() < bs || xb_.rows() != inputs.rows()) xb_.resize(inputs.rows(), bs);
    if (tb_.cols() < bs || tb_.rows() != targets.rows()) {
      tb_.resize(targets.rows(), bs);
      gb_.resize(targets.rows(), bs);
    }
    snapshot_ = net_.parameters();  // same size after the first epoch: no allocation
    double total = 0.0;
    for (Eigen::Index start = 0; start < n; start += bs) {
      const Eigen::Index m = std::min(bs, n - start);
      for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Index src = perm_[static_cast<std::size_t>(start + j)];
        xb_.col(j) = inputs.col(src);
        tb_.col(j) = targets.col(src);
      }
      const auto y = net_.forward(xb_.leftCols(m));
      const double loss = MeanSquaredError::value(y, tb_.leftCols(m));
      if (!std::isfinite(loss)) {
        net_.parameters() = snapshot_;
        return std::numeric_limits<double>::quiet_NaN();
      }
      MeanSquaredError::gradient(y, tb_.leftCols(m), gb_.leftCols(m));
      net_.backward(gb_.leftCols(m));
      opt_.step(net_.parameters(), net_.gradients());
      total += loss * static_cast<double>(m);
    }
    return total / static_cast<double>(n);
  }

  /// Runs options().epochs epochs (or until the target loss, divergence or the callback).
  /// @param callback `bool(int epoch, double loss)` (false stops) or `void(int, double)`.
  /// @throws invalid_argument on bad data (see checkData()); interrupted_error once Ctrl-C was
  ///   pressed (core/interrupt.hpp), before the next epoch starts.
  template <typename Callback>
  TrainResult run(ConstBatchRef inputs, ConstBatchRef targets, Callback&& callback) {
    checkData(inputs, targets);
    TrainResult r;
    r.lossHistory.reserve(static_cast<std::size_t>(o_.epochs));
    for (int e = 0; e < o_.epochs; ++e) {
      throwIfInterrupted("Trainer::run");  // Ctrl-C (core/interrupt.hpp)
      const double loss = epoch(inputs, targets);
      if (!std::isfinite(loss)) {
        r.status = TrainStatus::kDiverged;
        return r;
      }
      ++r.epochs;
      r.loss = loss;
      r.lossHistory.push_back(loss);
      if (o_.targetLoss > 0.0 && loss <= o_.targetLoss) {
        r.status = TrainStatus::kTargetReached;
        return r;
      }
      if constexpr (std::is_same_v<decltype(callback(e, loss)), void>) {
        callback(e, loss);
      } else {
        if (!static_cast<bool>(callback(e, loss))) {
          r.status = TrainStatus::kStoppedByCallback;
          return r;
        }
      }
    }
    return r;
  }

  /// The options.
  const TrainOptions& options() const { return o_; }

 private:
  Sequential& net_;
  Optimizer& opt_;
  TrainOptions o_;
  Rng rng_;
  std::vector<Eigen::Index> perm_;
  Eigen::MatrixXd xb_, tb_, gb_;
  Eigen::VectorXd snapshot_;
};

/// Trains @p net on (inputs, targets) with @p optimizer; see Trainer.
/// @param inputs inputShape().size() x N. @param targets outputShape().size() x N.
/// @param callback per epoch, `bool(int epoch, double loss)` or `void(int, double)`.
/// @throws invalid_argument on bad options or data.
template <typename Optimizer, typename Callback>
TrainResult fit(Sequential& net, Optimizer& optimizer, ConstBatchRef inputs, ConstBatchRef targets,
                const TrainOptions& options, Callback&& callback) {
  Trainer<Optimizer> trainer(net, optimizer, options);
  return trainer.run(inputs, targets, std::forward<Callback>(callback));
}

/// fit() without a callback.
template <typename Optimizer>
TrainResult fit(Sequential& net, Optimizer& optimizer, ConstBatchRef inputs, ConstBatchRef targets,
                const TrainOptions& options) {
  return fit(net, optimizer, inputs, targets, options, [](int, double) {});
}

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE const char* toString(TrainStatus s) {
  switch (s) {
    case TrainStatus::kTargetReached:
      return "target_reached";
    case TrainStatus::kDiverged:
      return "diverged";
    case TrainStatus::kStoppedByCallback:
      return "stopped_by_callback";
    case TrainStatus::kCompleted:
      break;
  }
  return "completed";
}
#endif

}  // namespace deltaarray::nn
