#pragma once
/// @file
/// Episodic Relative Entropy Policy Search (REPS; Peters, Muelling and Altun, AAAI 2010),
/// as used by the paper (Sec. V) to learn the z profile of the fingertip trajectory.
///
/// One REPS update takes samples omega_i ~ pi(omega) and their returns R_i, i = 1..N, and
/// re-fits the Gaussian pi by weighted maximum likelihood with weights
///
///     d_i = exp(R_i / eta),
///
/// where eta > 0 minimises the dual function
///
///     g(eta) = eta * epsilon + eta * log( (1/N) sum_i exp(R_i / eta) ).
///
/// The paper prints this dual without the exp inside the sum; that formula is not the REPS
/// dual (it does not even depend on eta in the right way) and is not what is implemented here.
/// g is convex, and g'(eta) = epsilon - KL(p || u), where p_i = d_i / sum_j d_j and u is the
/// uniform weighting: at the minimiser the weighting's KL divergence from uniform equals
/// epsilon, which is how epsilon bounds the information loss of one update.
///
/// Everything is computed stably: returns are shifted by their maximum before any exp, so
/// the largest weight is exactly 1 and no exp overflows whatever the scale of the returns.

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
#include "deltaarray/core/random.hpp"
#include "deltaarray/learning/gaussian_policy.hpp"

namespace deltaarray {

// ---- the dual and its solution -----------------------------------------------------------

/// How the dual minimisation ended.
enum class RepsDualStatus {
  kConverged,           ///< |KL - epsilon| <= tolerance * epsilon, KL <= epsilon
  kConstraintInactive,  ///< epsilon >= log(N / #maxima): the minimiser is eta -> 0, the
                        ///< weighting puts equal mass on the best samples ("greedy")
  kNoInformation,       ///< all returns are equal: uniform weights, nothing to learn
  kMaxIterations        ///< the solver stopped at its iteration limit (KL still <= epsilon)
};

/// Value and derivatives of the REPS dual at one eta (all finite for eta > 0).
struct RepsDualValue {
  double value = 0.0;       ///< g(eta)
  double derivative = 0.0;  ///< g'(eta) = epsilon - KL(eta)
  double second = 0.0;      ///< g''(eta) = Var_p(R) / eta^3 >= 0
  double kl = 0.0;          ///< KL(p || uniform) of the weighting at this eta, nats
};

/// The REPS dual g(eta) = eta eps + eta log(mean_i exp(R_i/eta)) with its derivatives,
/// evaluated stably (shift by max R).
/// @param returns N >= 1 finite returns. @param epsilon KL bound > 0. @param eta > 0.
/// @throws invalid_argument on empty or non-finite returns, epsilon or eta not finite and > 0.
inline RepsDualValue repsDual(const Eigen::VectorXd& returns, double epsilon, double eta);

/// The problem a dual solver sees: returns shifted so that max r_i = 0, not all equal, and
/// an epsilon for which a finite minimiser exists, with a guaranteed bracket of log(eta):
/// KL(exp(logEtaLow)) > epsilon > KL(exp(logEtaHigh)).
struct RepsDualProblem {
  /// r_i = (R_i - max_j R_j) / s in [-4, 0], s a power of two near max |R|; eta = s e^x.
  Eigen::VectorXd shiftedReturns;
  double epsilon = 0.0;      ///< KL bound, nats
  double logEtaLow = 0.0;    ///< bracket: the constraint is violated here
  double logEtaHigh = 0.0;   ///< bracket: the constraint holds here
  double logEtaGuess = 0.0;  ///< a good first guess, inside the bracket
};

/// What a dual solver returns.
struct RepsDualSolution {
  double logEta = 0.0;     ///< log of the minimiser
  int iterations = 0;      ///< dual evaluations used
  bool converged = false;  ///< reached the tolerance
};

/// The default dual solver: Newton's method on x = log(eta) for the root of
/// h(x) = epsilon - KL(e^x) (h is increasing, h'(x) = Var_p(R / eta)), safeguarded by the
/// bracket: a step that leaves it, or does not shrink it, is replaced by bisection.
/// Converges quadratically from the guess eta0 = std(R) / sqrt(2 epsilon) (second-order
/// expansion of KL). The returned eta always satisfies KL <= epsilon.
struct NewtonDual {
  double tolerance = 1e-10;  ///< relative tolerance on |KL - epsilon| / epsilon
  int maxIterations = 100;   ///< dual evaluations

  /// Solves @p problem. Preconditions as documented on RepsDualProblem.
  inline RepsDualSolution solve(const RepsDualProblem& problem) const;
};

/// A reference dual solver: bisection on log(eta) to a bracket width of 1e-12 (about 45
/// evaluations). Slower than NewtonDual, robust, used to cross-check it.
struct BisectionDual {
  double tolerance = 1e-12;  ///< bracket width on log(eta)
  int maxIterations = 400;   ///< dual evaluations

  /// Solves @p problem. Preconditions as documented on RepsDualProblem.
  inline RepsDualSolution solve(const RepsDualProblem& problem) const;
};

/// True when @p T is a REPS dual solver: `RepsDualSolution T::solve(const RepsDualProblem&)
/// const`. See NewtonDual for the documented minimal API.
template <typename T, typename = void>
struct is_reps_dual_solver : std::false_type {};
/// @cond
template <typename T>
struct is_reps_dual_solver<
    T, std::enable_if_t<std::is_same_v<decltype(std::declval<const T&>().solve(
                                           std::declval<const RepsDualProblem&>())),
                                       RepsDualSolution>>> : std::true_type {};
/// @endcond
/// Shorthand for is_reps_dual_solver<T>::value.
template <typename T>
inline constexpr bool is_reps_dual_solver_v = is_reps_dual_solver<T>::value;

#if defined(__cpp_concepts)
/// C++20 concept form of is_reps_dual_solver_v.
template <typename T>
concept RepsDualSolver = is_reps_dual_solver_v<T>;
#endif

/// The REPS weighting of one batch of returns.
struct RepsWeighting {
  Eigen::VectorXd weights;  ///< normalised weights p_i = d_i / sum_j d_j (sum 1), N-vector
  double eta = 0.0;         ///< the dual minimiser (0 when the minimiser is the limit eta -> 0)
  double kl = 0.0;          ///< achieved KL(p || uniform) in nats, <= epsilon (or log(N/k))
  double effectiveSampleSize = 0.0;                    ///< 1 / sum_i p_i^2, in [1, N]
  double dual = 0.0;                                   ///< g(eta), in units of return
  int iterations = 0;                                  ///< dual evaluations used by the solver
  RepsDualStatus status = RepsDualStatus::kConverged;  ///< how the minimisation ended
};

/// Solves the REPS dual for @p returns and bound @p epsilon and returns the weighting.
/// @param returns N >= 1 finite returns (any scale; larger is better).
/// @param epsilon the KL bound in nats, finite and > 0. With k returns tied for the maximum
///        and epsilon >= log(N / k) the bound cannot be active: the result is the limit
///        eta -> 0 (equal weight on the best samples), status kConstraintInactive.
/// @param dual the solver policy (NewtonDual by default).
/// @throws invalid_argument on empty or non-finite returns or a bad epsilon.
template <typename Dual = NewtonDual>
RepsWeighting repsWeighting(const Eigen::VectorXd& returns, double epsilon,
                            const Dual& dual = Dual{});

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

namespace detail {

/// KL(p || u) and Var_p(r / eta) for shifted returns r (max 0) at eta, in two passes
/// without temporaries.
struct RepsKl {
  double kl = 0.0;
  double varS = 0.0;        // Var_p(r / eta)
  double logMeanExp = 0.0;  // log mean_i exp(r_i / eta)
};

inline RepsKl repsKl(const Eigen::VectorXd& r, double eta) {
  const Eigen::Index n = r.size();
  double z = 0.0, es = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = r[i] / eta;
    const double w = std::exp(s);
    z += w;
    es += w * s;
  }
  es /= z;  // z >= 1: the max term is exp(0)
  double var = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = r[i] / eta;
    const double d = s - es;
    var += std::exp(s) * d * d;
  }
  RepsKl out;
  out.varS = var / z;
  out.logMeanExp = std::log(z) - std::log(static_cast<double>(n));
  out.kl = std::max(0.0, es - out.logMeanExp);
  return out;
}

inline void checkReturns(const Eigen::VectorXd& returns, const char* where) {
  DELTAARRAY_CHECK(returns.size() >= 1, where << ": returns must not be empty (empty batch)");
  for (Eigen::Index i = 0; i < returns.size(); ++i) {
    DELTAARRAY_CHECK(std::isfinite(returns[i]),
                     where << ": return " << i << " must be finite, got " << returns[i]);
  }
}

}  // namespace detail

inline RepsDualValue repsDual(const Eigen::VectorXd& returns, double epsilon, double eta) {
  detail::checkReturns(returns, "repsDual");
  checkPositive(epsilon, "repsDual", "epsilon");
  checkPositive(eta, "repsDual", "eta");
  const double rmax = returns.maxCoeff();
  const Eigen::VectorXd r = returns.array() - rmax;
  const detail::RepsKl k = detail::repsKl(r, eta);
  RepsDualValue v;
  v.value = eta * epsilon + rmax + eta * k.logMeanExp;
  v.kl = k.kl;
  v.derivative = epsilon - k.kl;
  v.second = k.varS / eta;  // Var_p(R) / eta^3 = Var_p(R / eta) / eta
  return v;
}

inline RepsDualSolution NewtonDual::solve(const RepsDualProblem& problem) const {
  const Eigen::VectorXd& r = problem.shiftedReturns;
  const double eps = problem.epsilon;
  double lo = problem.logEtaLow, hi = problem.logEtaHigh;
  double x = std::min(std::max(problem.logEtaGuess, lo), hi);
  RepsDualSolution sol;
  for (; sol.iterations < maxIterations;) {
    const detail::RepsKl k = detail::repsKl(r, std::exp(x));
    ++sol.iterations;
    const double h = eps - k.kl;  // increasing in x
    if (h < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    if (std::abs(h) <= tolerance * eps && h >= 0.0) {
      sol.logEta = x;
      sol.converged = true;
      return sol;
    }
    if (hi - lo <= 1e-15 * std::max(1.0, std::abs(x))) break;
    if (std::abs(h) <= tolerance * eps) {
      // Within tolerance but (by rounding) on the infeasible side: step just across the
      // root, at least a few ulps, so that the returned eta satisfies KL <= epsilon.
      const double ulps = 8.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x));
      const double next = x + std::max(-2.0 * h / k.varS, ulps);
      x = next < hi ? next : hi;
      continue;
    }
    double next = k.varS > 0.0 ? x - h / k.varS : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    x = next;
  }
  // Out of iterations or bracket collapsed: hi is always feasible (KL <= epsilon).
  sol.logEta = hi;
  sol.converged = std::abs(eps - detail::repsKl(r, std::exp(hi)).kl) <= tolerance * eps;
  return sol;
}

inline RepsDualSolution BisectionDual::solve(const RepsDualProblem& problem) const {
  double lo = problem.logEtaLow, hi = problem.logEtaHigh;
  RepsDualSolution sol;
  while (hi - lo > tolerance && sol.iterations < maxIterations) {
    const double mid = 0.5 * (lo + hi);
    ++sol.iterations;
    if (detail::repsKl(problem.shiftedReturns, std::exp(mid)).kl > problem.epsilon) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  sol.logEta = hi;
  sol.converged = hi - lo <= tolerance;
  return sol;
}

template <typename Dual>
RepsWeighting repsWeighting(const Eigen::VectorXd& returns, double epsilon, const Dual& dual) {
  static_assert(is_reps_dual_solver_v<Dual>,
                "repsWeighting<Dual>: Dual must provide `RepsDualSolution solve(const "
                "RepsDualProblem&) const` (see NewtonDual in deltaarray/learning/reps.hpp)");
  detail::checkReturns(returns, "repsWeighting");
  checkPositive(epsilon, "repsWeighting", "epsilon");
  const Eigen::Index n = returns.size();
  const double rmax = returns.maxCoeff();
  // Work in units of a power of two near max |R| (exact division): shifted returns lie in
  // [-4, 0] whatever the scale of R, so no difference overflows and the bracket below
  // stays far from under- and overflow. KL is invariant to this scaling of R and eta.
  const double absMax = returns.cwiseAbs().maxCoeff();
  int exponent = 0;
  std::frexp(absMax, &exponent);
  const double scale = absMax > 0.0 ? std::ldexp(1.0, exponent - 1) : 1.0;
  RepsDualProblem problem;
  problem.shiftedReturns = returns.array() / scale - rmax / scale;
  problem.epsilon = epsilon;
  const Eigen::VectorXd& r = problem.shiftedReturns;

  Eigen::Index ties = 0;
  double minGap = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (r[i] == 0.0) {
      ++ties;
    } else {
      minGap = std::min(minGap, -r[i]);
    }
  }
  RepsWeighting out;
  const double maxKl = std::log(static_cast<double>(n) / static_cast<double>(ties));
  if (epsilon >= maxKl) {
    // g'(eta) = epsilon - KL(eta) > 0 for every eta: the infimum is the limit eta -> 0, where
    // the weighting is uniform over the k best samples, KL = log(N / k) and g = max R.
    out.weights = (r.array() == 0.0).cast<double>() / static_cast<double>(ties);
    out.eta = 0.0;
    out.kl = maxKl;
    out.effectiveSampleSize = static_cast<double>(ties);
    out.dual = rmax;
    out.status = ties == n ? RepsDualStatus::kNoInformation : RepsDualStatus::kConstraintInactive;
    return out;
  }
  // Guaranteed bracket. Low: at eta = minGap / 800 every non-maximal weight underflows
  // (exp(-800) == 0 in double), so KL = log(N / k) > epsilon. High: at
  // eta = 2 range / epsilon every r_i / eta is in [-epsilon/2, 0], so every log(N p_i) <=
  // epsilon / 2 and KL <= epsilon / 2 < epsilon.
  const double range = -r.minCoeff();
  problem.logEtaLow = std::log(minGap / 800.0);
  problem.logEtaHigh = std::log(2.0 * range / epsilon);
  const double sd = std::sqrt(r.array().square().mean() - std::pow(r.mean(), 2.0));
  const double guess = std::log(std::max(sd, 1e-300) / std::sqrt(2.0 * epsilon));
  problem.logEtaGuess = std::isfinite(guess)
                            ? std::min(std::max(guess, problem.logEtaLow), problem.logEtaHigh)
                            : 0.5 * (problem.logEtaLow + problem.logEtaHigh);

  const RepsDualSolution sol = dual.solve(problem);
  const double etaScaled = std::exp(sol.logEta);
  out.eta = scale * etaScaled;
  out.iterations = sol.iterations;
  out.status = sol.converged ? RepsDualStatus::kConverged : RepsDualStatus::kMaxIterations;
  out.weights = (r / etaScaled).array().exp();  // exp((R - max R) / eta), largest is 1
  out.weights /= out.weights.sum();
  const detail::RepsKl k = detail::repsKl(r, etaScaled);
  out.kl = k.kl;
  out.effectiveSampleSize = 1.0 / out.weights.squaredNorm();
  out.dual = out.eta * epsilon + rmax + out.eta * k.logMeanExp;
  return out;
}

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

}  // namespace deltaarray
