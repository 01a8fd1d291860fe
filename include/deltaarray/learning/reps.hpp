#pragma once
/// @file
/// Episodic Relative Entropy Policy Search (REPS; Peters, Muelling and Altun, AAAI 2010),
/// as used by the paper (Sec. V) to learn the z profile of the fingertip trajectory.
///
/// One REPS update takes samples omega_i ~ pi(omega) and their returns R_i, i = 1..N, and
/// re-fits the Gaussian pi by weighted maximum likelihood with weights d_i = exp(R_i / eta),
/// eta from the dual (reps_dual.hpp, where the dual and its stable evaluation are derived).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <type_traits>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/interrupt.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/learning/gaussian_policy.hpp"
#include "deltaarray/learning/reps_dual.hpp"

namespace deltaarray {

// ---- the search ----------------------------------------------------------------------------

/// Options of a REPS search.
struct RepsOptions {
  /// KL bound per update, nats, > 0. Should be below log(samplesPerEpoch) to be active.
  double epsilon = 0.5;
  /// Samples drawn by ask() (the paper uses 5 episodes per epoch). >= 2.
  int samplesPerEpoch = 5;
  /// Smallest variance (eigenvalue of the covariance) kept after an update, > 0, in squared
  /// parameter units: stops the search from collapsing onto a point.
  double covarianceFloor = 1e-8;
  /// When false only the mean is updated (the covariance stays the initial one).
  bool updateCovariance = true;
  /// Number of previous epochs whose samples and returns are weighted together with the
  /// current ones (0: only the current epoch, as in the paper). Reusing a few epochs is the
  /// usual remedy when samplesPerEpoch is small compared with the dimension: the weighted
  /// ML fit then sees more samples and the covariance collapses far less.
  int reuseEpochs = 0;
};

/// What one REPS update did.
struct RepsUpdate {
  RepsWeighting weighting;         ///< weights, eta, achieved KL, effective sample size
  double meanReturn = 0.0;         ///< mean of the returns told
  double maxReturn = 0.0;          ///< best return told
  double policyKl = 0.0;           ///< KL(new pi || old pi) between the Gaussians, nats
  bool covarianceFloored = false;  ///< the floor lifted at least one variance / eigenvalue
  int epoch = 0;                   ///< index of this update, starting at 0
};

/// Per-epoch information given to the run() callback.
struct RepsEpoch {
  int epoch = 0;                                ///< epoch index, from 0
  const RepsUpdate* update = nullptr;           ///< this epoch's update
  const GaussianPolicy* policy = nullptr;       ///< the distribution after the update
  double bestReturn = 0.0;                      ///< best return seen so far
  const Eigen::VectorXd* bestSample = nullptr;  ///< the sample that achieved it
};

/// Result of run().
struct RepsRunResult {
  int epochs = 0;                                                ///< epochs completed
  bool stoppedEarly = false;                                     ///< the callback asked to stop
  double bestReturn = -std::numeric_limits<double>::infinity();  ///< best return seen
  Eigen::VectorXd bestSample;                                    ///< the sample that achieved it
};

/// Episodic REPS over a Gaussian search distribution, with an ask/tell interface.
///
/// @tparam Dual the dual solver policy (see NewtonDual for the API; use Reps for the usual
///         choice).
///
/// Usage: `auto& w = reps.ask();` (d x n samples, columns) -> evaluate each column anywhere
/// (in parallel, in a simulator, on hardware) -> `reps.tell(returns)`. The distribution's
/// covariance kind (full or diagonal) is the initial policy's.
///
/// The update (Peters et al. 2010, eq. for the episodic case): mean' = sum_i p_i w_i,
/// Sigma' = sum_i p_i (w_i - mean')(w_i - mean')^T (diagonal part only for a diagonal
/// policy), then every eigenvalue (variance) below covarianceFloor is raised to it. When all
/// returns are equal the distribution is left exactly as it was.
template <typename Dual>
class RepsType {
  static_assert(is_reps_dual_solver_v<Dual>,
                "RepsType<Dual>: Dual must provide `RepsDualSolution solve(const "
                "RepsDualProblem&) const` (see NewtonDual in deltaarray/learning/reps.hpp)");

 public:
  /// @param initial the initial search distribution. @param options see RepsOptions.
  /// @param seed seed of the sampling stream. @param dual the dual solver.
  /// @throws invalid_argument on bad options.
  RepsType(const GaussianPolicy& initial, const RepsOptions& options, std::uint64_t seed,
           const Dual& dual = Dual{})
      : policy_(initial), options_(options), dual_(dual), rng_(seed) {
    checkPositive(options.epsilon, "RepsType", "epsilon");
    DELTAARRAY_CHECK(options.samplesPerEpoch >= 2,
                     "RepsType: samplesPerEpoch must be >= 2, got " << options.samplesPerEpoch);
    checkPositive(options.covarianceFloor, "RepsType", "covarianceFloor");
    DELTAARRAY_CHECK(options.reuseEpochs >= 0,
                     "RepsType: reuseEpochs must be >= 0, got " << options.reuseEpochs);
  }

  /// Draws options().samplesPerEpoch samples; returns them as a d x n matrix (columns).
  /// The reference stays valid until the next ask().
  const Eigen::MatrixXd& ask() { return ask(options_.samplesPerEpoch); }

  /// Draws @p n >= 2 samples (d x n, columns). @throws invalid_argument if n < 2.
  const Eigen::MatrixXd& ask(Eigen::Index n) {
    DELTAARRAY_CHECK(n >= 2, "RepsType::ask: need n >= 2 samples, got " << n);
    policy_.sample(n, rng_, samples_);
    pending_ = true;
    return samples_;
  }

  /// Updates the distribution with the returns of the samples of the last ask().
  /// @param returns one finite return per sample (size n).
  /// @throws invalid_argument without a pending ask(), on a size mismatch or a non-finite
  ///         return.
  RepsUpdate tell(const Eigen::VectorXd& returns) {
    DELTAARRAY_CHECK(pending_,
                     "RepsType::tell: no samples pending (hint: call ask() first, "
                     "or tell(samples, returns))");
    pending_ = false;
    return tell(samples_, returns);
  }

  /// Updates the distribution with externally drawn samples (d x n, columns) and their
  /// returns (n >= 1).
  /// @throws invalid_argument on mismatched sizes, an empty batch or non-finite values.
  RepsUpdate tell(const Eigen::MatrixXd& samples, const Eigen::VectorXd& returns);

  /// Runs @p epochs epochs of ask -> evaluate -> tell.
  /// @param objective callable `double(const Eigen::VectorXd& omega)`, the return of one
  ///        episode (larger is better); a non-finite return throws invalid_argument.
  /// @param epochs number of epochs, >= 0.
  /// @param callback callable `bool(const RepsEpoch&)` (return false to stop) or
  ///        `void(const RepsEpoch&)`, called after every update.
  /// @throws interrupted_error once Ctrl-C was pressed (core/interrupt.hpp), before the next
  ///   epoch starts.
  template <typename Objective, typename Callback>
  RepsRunResult run(Objective&& objective, int epochs, Callback&& callback);

  /// run() without a callback.
  template <typename Objective>
  RepsRunResult run(Objective&& objective, int epochs) {
    return run(std::forward<Objective>(objective), epochs, [](const RepsEpoch&) {});
  }

  /// The current search distribution.
  const GaussianPolicy& policy() const { return policy_; }
  /// The options.
  const RepsOptions& options() const { return options_; }
  /// Number of updates so far.
  int epoch() const { return epoch_; }
  /// Best return told so far (-inf before the first tell).
  double bestReturn() const { return bestReturn_; }
  /// The sample that achieved bestReturn() (empty before the first tell).
  const Eigen::VectorXd& bestSample() const { return bestSample_; }

 private:
  GaussianPolicy policy_;
  RepsOptions options_;
  Dual dual_;
  Rng rng_;
  Eigen::MatrixXd samples_;
  bool pending_ = false;
  int epoch_ = 0;
  double bestReturn_ = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd bestSample_;
  std::deque<Eigen::MatrixXd> historySamples_;
  std::deque<Eigen::VectorXd> historyReturns_;
};

/// REPS with the safeguarded Newton dual solver.
using Reps = RepsType<NewtonDual>;

// ---- implementation ------------------------------------------------------------------------

template <typename Dual>
RepsUpdate RepsType<Dual>::tell(const Eigen::MatrixXd& samples, const Eigen::VectorXd& returns) {
  const char* where = "RepsType::tell";
  DELTAARRAY_CHECK(samples.cols() >= 1, where << ": empty batch (no samples)");
  DELTAARRAY_CHECK(samples.rows() == policy_.dim(), where << ": samples must have " << policy_.dim()
                                                          << " rows, got " << samples.rows());
  DELTAARRAY_CHECK(returns.size() == samples.cols(), where << ": need one return per sample ("
                                                           << samples.cols() << "), got "
                                                           << returns.size());
  checkAllFinite(samples, where, "samples");
  detail::checkReturns(returns, where);

  RepsUpdate up;
  up.epoch = epoch_++;
  up.meanReturn = returns.mean();
  Eigen::Index best = 0;
  up.maxReturn = returns.maxCoeff(&best);
  if (up.maxReturn > bestReturn_) {
    bestReturn_ = up.maxReturn;
    bestSample_ = samples.col(best);
  }

  // The batch that is weighted: this epoch's samples, preceded by up to reuseEpochs older
  // epochs when sample reuse is on (only then is a concatenated copy made).
  Eigen::MatrixXd all;
  Eigen::VectorXd allReturns;
  if (!historySamples_.empty()) {
    Eigen::Index total = samples.cols();
    for (const Eigen::VectorXd& r : historyReturns_)
      total += r.size();
    all.resize(samples.rows(), total);
    allReturns.resize(total);
    Eigen::Index at = 0;
    for (std::size_t k = 0; k < historySamples_.size(); ++k) {
      const Eigen::Index m = historySamples_[k].cols();
      all.middleCols(at, m) = historySamples_[k];
      allReturns.segment(at, m) = historyReturns_[k];
      at += m;
    }
    all.rightCols(samples.cols()) = samples;
    allReturns.tail(returns.size()) = returns;
  }
  const Eigen::MatrixXd& batch = historySamples_.empty() ? samples : all;
  const Eigen::VectorXd& batchReturns = historySamples_.empty() ? returns : allReturns;
  if (options_.reuseEpochs > 0) {
    historySamples_.push_back(samples);
    historyReturns_.push_back(returns);
    if (historySamples_.size() > static_cast<std::size_t>(options_.reuseEpochs)) {
      historySamples_.pop_front();
      historyReturns_.pop_front();
    }
  }

  up.weighting = repsWeighting(batchReturns, options_.epsilon, dual_);
  if (up.weighting.status == RepsDualStatus::kNoInformation) return up;  // unchanged

  const GaussianPolicy old = policy_;
  const Eigen::VectorXd& p = up.weighting.weights;
  const Eigen::VectorXd mean = batch * p;
  policy_.setMean(mean);
  if (options_.updateCovariance) {
    const double floor = options_.covarianceFloor;
    if (policy_.isDiagonal()) {
      // Column by column: no d x N temporary.
      Eigen::VectorXd var = Eigen::VectorXd::Zero(batch.rows());
      for (Eigen::Index i = 0; i < batch.cols(); ++i) {
        var += p[i] * (batch.col(i) - mean).cwiseAbs2();
      }
      up.covarianceFloored = var.minCoeff() < floor;
      policy_.setVariances(var.cwiseMax(floor));
    } else {
      const Eigen::MatrixXd centred = batch.colwise() - mean;
      const Eigen::Index d = centred.rows(), n = centred.cols();
      Eigen::MatrixXd cov;
      if (n < d) {
        // Fewer samples than dimensions: C = A A^T, A = centred diag(sqrt p), has rank < d.
        // Its nonzero eigenpairs come from the small n x n Gram matrix A^T A = V L V^T
        // (u_j = A v_j / sqrt(l_j)), the other eigenvalues are 0, so clamping every
        // eigenvalue to the floor gives floor I + sum_{l_j > floor} (l_j - floor) u_j u_j^T:
        // the same matrix as the d x d eigen-decomposition, in O(n^2 d) instead of O(d^3).
        const Eigen::MatrixXd a = centred * p.cwiseSqrt().asDiagonal();
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a.transpose() * a);
        cov = floor * Eigen::MatrixXd::Identity(d, d);
        for (Eigen::Index j = 0; j < n; ++j) {
          const double l = es.eigenvalues()[j];
          if (!(l > floor)) continue;
          const Eigen::VectorXd u = a * es.eigenvectors().col(j) / std::sqrt(l);
          cov.noalias() += (l - floor) * u * u.transpose();
        }
        up.covarianceFloored = true;
      } else {
        cov = centred * p.asDiagonal() * centred.transpose();
        cov = 0.5 * (cov + cov.transpose());
        // Fast path: cov - floor I positive definite means every eigenvalue is above the floor.
        Eigen::LLT<Eigen::MatrixXd> llt(cov - floor * Eigen::MatrixXd::Identity(d, d));
        if (llt.info() != Eigen::Success) {
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
          const Eigen::VectorXd lambda = es.eigenvalues().cwiseMax(floor);
          cov = es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
          up.covarianceFloored = true;
        }
      }
      cov = 0.5 * (cov + cov.transpose());
      policy_.setCovariance(cov);
    }
  }
  up.policyKl = GaussianPolicy::klDivergence(policy_, old);
  return up;
}

template <typename Dual>
template <typename Objective, typename Callback>
RepsRunResult RepsType<Dual>::run(Objective&& objective, int epochs, Callback&& callback) {
  DELTAARRAY_CHECK(epochs >= 0, "RepsType::run: epochs must be >= 0, got " << epochs);
  RepsRunResult result;
  Eigen::VectorXd returns(options_.samplesPerEpoch);
  Eigen::VectorXd omega(policy_.dim());
  for (int e = 0; e < epochs; ++e) {
    throwIfInterrupted("RepsType::run");  // Ctrl-C (core/interrupt.hpp)
    const Eigen::MatrixXd& w = ask();
    for (Eigen::Index i = 0; i < w.cols(); ++i) {
      omega = w.col(i);
      returns[i] = static_cast<double>(objective(static_cast<const Eigen::VectorXd&>(omega)));
    }
    const RepsUpdate up = tell(returns);
    ++result.epochs;
    RepsEpoch info;
    info.epoch = up.epoch;
    info.update = &up;
    info.policy = &policy_;
    info.bestReturn = bestReturn_;
    info.bestSample = &bestSample_;
    if constexpr (std::is_same_v<decltype(callback(info)), void>) {
      callback(info);
    } else {
      if (!static_cast<bool>(callback(info))) {
        result.stoppedEarly = true;
        break;
      }
    }
  }
  result.bestReturn = bestReturn_;
  result.bestSample = bestSample_;
  return result;
}

// The compiled mode (core/compiled_lib.hpp): REPS with the default solver is instantiated once
// in deltaarray::compiled (its member templates, such as run(), still where they are used).
#if defined(DELTAARRAY_COMPILED_LIB) && !defined(DELTAARRAY_COMPILING_LIB)
extern template class RepsType<NewtonDual>;
extern template RepsWeighting repsWeighting<NewtonDual>(const Eigen::VectorXd&, double,
                                                        const NewtonDual&);
#endif

}  // namespace deltaarray
