#pragma once
/// @file
/// The REPS dual (Peters, Muelling and Altun, AAAI 2010) and its solvers: for returns R_i,
/// the temperature eta > 0 minimising
///
///     g(eta) = eta * epsilon + eta * log( (1/N) sum_i exp(R_i / eta) ),
///
/// and the weighting d_i = exp(R_i / eta) it gives. The search that uses it is in reps.hpp.
///
/// The paper prints this dual without the exp inside the sum; that formula is not the REPS
/// dual (it does not even depend on eta in the right way) and is not what is implemented here.
/// g is convex, and g'(eta) = epsilon - KL(p || u), where p_i = d_i / sum_j d_j and u is the
/// uniform weighting: at the minimiser the weighting's KL divergence from uniform equals
/// epsilon, which is how epsilon bounds the information loss of one update.
///
/// Everything is computed stably: returns are shifted by their maximum before any exp, so
/// the largest weight is exactly 1 and no exp overflows whatever the scale of the returns.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"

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

/// Name of @p s: "converged", "constraint_inactive", "no_information", "max_iterations".
const char* toString(RepsDualStatus s);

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
RepsDualValue repsDual(const Eigen::VectorXd& returns, double epsilon, double eta);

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
  RepsDualSolution solve(const RepsDualProblem& problem) const;
};

/// A reference dual solver: bisection on log(eta) to a bracket width of 1e-12 (about 45
/// evaluations). Slower than NewtonDual, robust, used to cross-check it.
struct BisectionDual {
  double tolerance = 1e-12;  ///< bracket width on log(eta)
  int maxIterations = 400;   ///< dual evaluations

  /// Solves @p problem. Preconditions as documented on RepsDualProblem.
  RepsDualSolution solve(const RepsDualProblem& problem) const;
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

/// Fails compilation with a message naming what is missing when @p T is not a RepsDualSolver.
template <typename T>
constexpr void assertRepsDualSolver() {
  static_assert(is_reps_dual_solver_v<T>,
                "deltaarray: this type is not a RepsDualSolver: it needs `RepsDualSolution "
                "solve(const RepsDualProblem&) const` (see NewtonDual in "
                "deltaarray/learning/reps_dual.hpp)");
}

#ifdef __cpp_concepts
namespace concepts {
/// C++20 concept form of is_reps_dual_solver_v.
template <typename T>
concept RepsDualSolver = is_reps_dual_solver_v<T>;
}  // namespace concepts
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

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE const char* toString(RepsDualStatus s) {
  switch (s) {
    case RepsDualStatus::kConverged:
      return "converged";
    case RepsDualStatus::kConstraintInactive:
      return "constraint_inactive";
    case RepsDualStatus::kNoInformation:
      return "no_information";
    case RepsDualStatus::kMaxIterations:
      return "max_iterations";
  }
  return "unknown";
}

DELTAARRAY_INLINE RepsDualValue repsDual(const Eigen::VectorXd& returns, double epsilon,
                                         double eta) {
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

DELTAARRAY_INLINE RepsDualSolution NewtonDual::solve(const RepsDualProblem& problem) const {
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

DELTAARRAY_INLINE RepsDualSolution BisectionDual::solve(const RepsDualProblem& problem) const {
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
#endif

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

}  // namespace deltaarray
