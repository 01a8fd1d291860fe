#pragma once
/// @file
/// A multivariate Gaussian search distribution over policy parameters, with a full or a
/// diagonal covariance: the upper-level policy pi(omega) of episodic REPS (the paper's Sec. V).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"

namespace deltaarray {

/// Which covariance structure a GaussianPolicy keeps.
enum class CovarianceKind {
  kFull,     ///< a symmetric positive definite d x d matrix
  kDiagonal  ///< independent parameters: only the d variances are kept
};

/// A d-dimensional Gaussian N(mean, covariance) over parameter vectors.
///
/// The Cholesky factor of the covariance is computed once per change of covariance, so
/// drawing samples costs one triangular matrix product. Samples are columns of a d x n matrix.
///
/// @invariant the covariance is symmetric positive definite (full) or has positive finite
///            variances (diagonal); every constructor and setter checks it.
class GaussianPolicy {
 public:
  /// A full-covariance Gaussian.
  /// @param mean d-vector, d >= 1, finite.
  /// @param covariance d x d, symmetric (to 1e-10 relative) and positive definite.
  /// @throws invalid_argument on an empty or non-finite mean, a mismatched, non-symmetric
  ///         or singular / indefinite covariance.
  GaussianPolicy(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance);

  /// A diagonal Gaussian with the given per-parameter variances.
  /// @param mean d-vector, d >= 1, finite.
  /// @param variances d-vector of finite variances > 0 (units: parameter units squared).
  /// @throws invalid_argument on an empty or non-finite mean, mismatched sizes, or a
  ///         variance that is not finite and > 0.
  static GaussianPolicy diagonal(const Eigen::VectorXd& mean, const Eigen::VectorXd& variances);

  /// An isotropic Gaussian N(mean, stddev^2 I) stored with the given covariance kind.
  /// @throws invalid_argument unless @p stddev is finite and > 0 (and as the constructors).
  static GaussianPolicy isotropic(const Eigen::VectorXd& mean, double stddev,
                                  CovarianceKind kind = CovarianceKind::kFull);

  /// Number of parameters d.
  Eigen::Index dim() const { return mean_.size(); }
  /// The covariance structure.
  CovarianceKind kind() const { return kind_; }
  /// True for a diagonal covariance.
  bool isDiagonal() const { return kind_ == CovarianceKind::kDiagonal; }
  /// The mean, d-vector.
  const Eigen::VectorXd& mean() const { return mean_; }
  /// The covariance, d x d (diagonal for a diagonal policy).
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  /// The lower Cholesky factor L with L L^T = covariance (diagonal of std devs if diagonal).
  const Eigen::MatrixXd& choleskyFactor() const { return chol_; }
  /// Per-parameter standard deviations, sqrt(diag(covariance)).
  Eigen::VectorXd stddevs() const { return covariance_.diagonal().cwiseSqrt(); }

  /// Replaces the mean. @throws invalid_argument if empty, of another size, or non-finite.
  void setMean(const Eigen::VectorXd& mean);

  /// Replaces the covariance (a full policy keeps the full matrix; a diagonal policy
  /// requires a diagonal matrix).
  /// @throws invalid_argument on a wrong shape, non-finite entries, asymmetry, a
  ///         non-diagonal matrix for a diagonal policy, or a matrix that is not positive
  ///         definite (singular covariance).
  void setCovariance(const Eigen::MatrixXd& covariance);

  /// Replaces the variances of a diagonal policy (or the covariance of a full policy by
  /// diag(variances)).
  /// @throws invalid_argument on a wrong size or a variance that is not finite and > 0.
  void setVariances(const Eigen::VectorXd& variances);

  /// Draws @p n samples into the columns of @p out (resized to d x n).
  /// @throws invalid_argument if @p n < 1.
  void sample(Eigen::Index n, Rng& rng, Eigen::MatrixXd& out) const;

  /// Draws @p n samples as the columns of a d x n matrix. @throws invalid_argument if n < 1.
  Eigen::MatrixXd sample(Eigen::Index n, Rng& rng) const;

  /// Log density log N(x; mean, covariance).
  /// @throws invalid_argument unless @p x is a finite d-vector.
  double logDensity(const Eigen::VectorXd& x) const;

  /// KL(p || q) between two Gaussians of equal dimension, in nats:
  /// 0.5 (tr(Sq^-1 Sp) + (mq - mp)^T Sq^-1 (mq - mp) - d + log det Sq - log det Sp).
  /// @throws invalid_argument on a dimension mismatch.
  static double klDivergence(const GaussianPolicy& p, const GaussianPolicy& q);

 private:
  GaussianPolicy() = default;

  CovarianceKind kind_ = CovarianceKind::kFull;
  Eigen::VectorXd mean_;
  Eigen::MatrixXd covariance_;
  Eigen::MatrixXd chol_;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE GaussianPolicy::GaussianPolicy(const Eigen::VectorXd& mean,
                                                 const Eigen::MatrixXd& covariance)
    : kind_(CovarianceKind::kFull) {
  setMean(mean);
  setCovariance(covariance);
}

DELTAARRAY_INLINE GaussianPolicy GaussianPolicy::diagonal(const Eigen::VectorXd& mean,
                                                          const Eigen::VectorXd& variances) {
  GaussianPolicy p;
  p.kind_ = CovarianceKind::kDiagonal;
  p.setMean(mean);
  p.setVariances(variances);
  return p;
}

DELTAARRAY_INLINE GaussianPolicy GaussianPolicy::isotropic(const Eigen::VectorXd& mean,
                                                           double stddev, CovarianceKind kind) {
  checkPositive(stddev, "GaussianPolicy::isotropic", "stddev");
  const Eigen::VectorXd var = Eigen::VectorXd::Constant(mean.size(), stddev * stddev);
  if (kind == CovarianceKind::kDiagonal) return diagonal(mean, var);
  return GaussianPolicy(mean, Eigen::MatrixXd(var.asDiagonal()));
}

DELTAARRAY_INLINE void GaussianPolicy::setMean(const Eigen::VectorXd& mean) {
  DELTAARRAY_CHECK(mean.size() >= 1,
                   "GaussianPolicy::setMean: mean must have >= 1 entry, got " << mean.size());
  DELTAARRAY_CHECK(
      mean_.size() == 0 || mean.size() == mean_.size(),
      "GaussianPolicy::setMean: mean must have size " << mean_.size() << ", got " << mean.size());
  checkAllFinite(mean, "GaussianPolicy::setMean", "mean");
  mean_ = mean;
}

DELTAARRAY_INLINE void GaussianPolicy::setCovariance(const Eigen::MatrixXd& covariance) {
  const char* where = "GaussianPolicy::setCovariance";
  checkShape(covariance, static_cast<long>(dim()), static_cast<long>(dim()), where, "covariance");
  checkAllFinite(covariance, where, "covariance");
  const double scale = covariance.cwiseAbs().maxCoeff();
  const double asym = (covariance - covariance.transpose()).cwiseAbs().maxCoeff();
  DELTAARRAY_CHECK(asym <= 1e-10 * scale, where << ": covariance must be symmetric, got "
                                                << "max |C - C^T| = " << asym);
  if (isDiagonal()) {
    const Eigen::MatrixXd off = covariance - Eigen::MatrixXd(covariance.diagonal().asDiagonal());
    DELTAARRAY_CHECK(off.cwiseAbs().maxCoeff() == 0.0,
                     where << ": a diagonal policy needs a diagonal covariance, got an "
                              "off-diagonal entry of magnitude "
                           << off.cwiseAbs().maxCoeff() << " (hint: use setVariances)");
    setVariances(covariance.diagonal());
    return;
  }
  const Eigen::MatrixXd sym = 0.5 * (covariance + covariance.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(sym);
  DELTAARRAY_CHECK(llt.info() == Eigen::Success,
                   where << ": covariance must be positive definite, got a singular or "
                            "indefinite matrix (hint: add a small multiple of the identity)");
  covariance_ = sym;
  chol_ = llt.matrixL();
}

DELTAARRAY_INLINE void GaussianPolicy::setVariances(const Eigen::VectorXd& variances) {
  const char* where = "GaussianPolicy::setVariances";
  DELTAARRAY_CHECK(variances.size() == dim(),
                   where << ": variances must have size " << dim() << ", got " << variances.size());
  for (Eigen::Index i = 0; i < variances.size(); ++i) {
    DELTAARRAY_CHECK(std::isfinite(variances[i]) && variances[i] > 0.0,
                     where << ": variance " << i << " must be finite and > 0, got " << variances[i]
                           << " (singular covariance)");
  }
  covariance_ = variances.asDiagonal();
  chol_ = variances.cwiseSqrt().asDiagonal();
}

DELTAARRAY_INLINE void GaussianPolicy::sample(Eigen::Index n, Rng& rng,
                                              Eigen::MatrixXd& out) const {
  DELTAARRAY_CHECK(n >= 1, "GaussianPolicy::sample: n must be >= 1, got " << n);
  out.resize(dim(), n);
  // Draw column by column so the stream does not depend on the storage order.
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < dim(); ++i)
      out(i, j) = rng.normal();
  }
  if (isDiagonal()) {
    out = chol_.diagonal().asDiagonal() * out;
  } else {
    out = chol_.triangularView<Eigen::Lower>() * out;
  }
  out.colwise() += mean_;
}

DELTAARRAY_INLINE Eigen::MatrixXd GaussianPolicy::sample(Eigen::Index n, Rng& rng) const {
  Eigen::MatrixXd out;
  sample(n, rng, out);
  return out;
}

DELTAARRAY_INLINE double GaussianPolicy::logDensity(const Eigen::VectorXd& x) const {
  DELTAARRAY_CHECK(x.size() == dim(), "GaussianPolicy::logDensity: x must have size "
                                          << dim() << ", got " << x.size());
  checkAllFinite(x, "GaussianPolicy::logDensity", "x");
  const Eigen::VectorXd z = chol_.triangularView<Eigen::Lower>().solve(Eigen::VectorXd(x - mean_));
  const double logDet = 2.0 * chol_.diagonal().array().log().sum();
  constexpr double kLog2Pi = 1.8378770664093454836;
  return -0.5 * (z.squaredNorm() + logDet + static_cast<double>(dim()) * kLog2Pi);
}

DELTAARRAY_INLINE double GaussianPolicy::klDivergence(const GaussianPolicy& p,
                                                      const GaussianPolicy& q) {
  DELTAARRAY_CHECK(p.dim() == q.dim(), "GaussianPolicy::klDivergence: dimensions must match, got "
                                           << p.dim() << " and " << q.dim());
  if (p.isDiagonal() && q.isDiagonal()) {  // O(d) closed form
    const Eigen::ArrayXd vp = p.covariance_.diagonal().array();
    const Eigen::ArrayXd vq = q.covariance_.diagonal().array();
    return 0.5 * ((vp / vq).sum() + ((q.mean_ - p.mean_).array().square() / vq).sum() -
                  static_cast<double>(p.dim()) + (vq.log() - vp.log()).sum());
  }
  const auto lq = q.chol_.triangularView<Eigen::Lower>();
  const Eigen::MatrixXd a = lq.solve(p.chol_);  // Lq^-1 Lp: tr(Sq^-1 Sp) = ||a||_F^2
  const Eigen::VectorXd z = lq.solve(Eigen::VectorXd(q.mean_ - p.mean_));
  const double logDetP = 2.0 * p.chol_.diagonal().array().log().sum();
  const double logDetQ = 2.0 * q.chol_.diagonal().array().log().sum();
  return 0.5 *
         (a.squaredNorm() + z.squaredNorm() - static_cast<double>(p.dim()) + logDetQ - logDetP);
}
#endif

}  // namespace deltaarray
