#pragma once
/// @file
/// Per-feature standardisation to zero mean and unit variance (the paper normalises goals).

#include <Eigen/Core>
#include <cmath>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/learning/nn/layer.hpp"

namespace deltaarray::nn {

/// z = (x - mean) / stddev per feature, with mean and (population) stddev fitted on data.
/// A feature of zero variance keeps stddev 1 (it maps to 0), so a constant input is harmless.
class Standardizer {
 public:
  /// An identity standardiser of @p features features (mean 0, stddev 1).
  /// @throws invalid_argument if features < 1.
  explicit Standardizer(Eigen::Index features = 1);

  /// Fits mean and stddev to @p data (features x N, one sample per column).
  /// @throws invalid_argument on an empty or non-finite data set, or one whose mean or
  ///   standard deviation overflows (values near 1e154 and beyond square to infinity): its
  ///   transform would be NaN (the fit is kept).
  void fit(ConstBatchRef data);

  /// Sets mean and stddev directly. @throws invalid_argument on a size mismatch, a
  /// non-finite mean or a stddev that is not finite and > 0.
  void set(const Eigen::VectorXd& mean, const Eigen::VectorXd& stddev);

  /// Number of features.
  Eigen::Index features() const { return mean_.size(); }
  /// Fitted means.
  const Eigen::VectorXd& mean() const { return mean_; }
  /// Fitted standard deviations (> 0).
  const Eigen::VectorXd& stddev() const { return stddev_; }

  /// out = (in - mean) / stddev column by column (in and out may alias).
  /// @throws invalid_argument on a shape mismatch.
  void transform(ConstBatchRef in, BatchRef out) const;
  /// The standardised copy of @p in.
  Eigen::MatrixXd transform(ConstBatchRef in) const;
  /// out = in * stddev + mean (the inverse map). @throws invalid_argument on a shape mismatch.
  void inverseTransform(ConstBatchRef in, BatchRef out) const;

 private:
  void check(ConstBatchRef in, BatchRef out, const char* where) const;

  Eigen::VectorXd mean_;
  Eigen::VectorXd stddev_;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE Standardizer::Standardizer(Eigen::Index features) {
  DELTAARRAY_CHECK(features >= 1, "Standardizer: features must be >= 1, got " << features);
  mean_.setZero(features);
  stddev_.setOnes(features);
}

DELTAARRAY_INLINE void Standardizer::fit(ConstBatchRef data) {
  DELTAARRAY_CHECK(
      data.rows() >= 1 && data.cols() >= 1,
      "Standardizer::fit: data must be non-empty, got " << data.rows() << " x " << data.cols());
  checkAllFinite(data, "Standardizer::fit", "data");
  const Eigen::VectorXd mean = data.rowwise().mean();
  Eigen::VectorXd stddev =
      ((data.colwise() - mean).array().square().rowwise().mean()).sqrt().matrix();
  for (Eigen::Index i = 0; i < stddev.size(); ++i) {
    DELTAARRAY_CHECK(std::isfinite(mean[i]) && std::isfinite(stddev[i]),
                     "Standardizer::fit: feature "
                         << i << " must have a finite mean and standard deviation, got mean "
                         << mean[i] << " and stddev " << stddev[i] << " (values from "
                         << data.row(i).minCoeff() << " to " << data.row(i).maxCoeff()
                         << ": rescale the data)");
    if (!(stddev[i] > 0.0)) stddev[i] = 1.0;
  }
  mean_ = mean;
  stddev_ = stddev;
}

DELTAARRAY_INLINE void Standardizer::set(const Eigen::VectorXd& mean,
                                         const Eigen::VectorXd& stddev) {
  DELTAARRAY_CHECK(mean.size() >= 1 && mean.size() == stddev.size(),
                   "Standardizer::set: mean and stddev must have the same size >= 1, got "
                       << mean.size() << " and " << stddev.size());
  checkAllFinite(mean, "Standardizer::set", "mean");
  for (Eigen::Index i = 0; i < stddev.size(); ++i) {
    checkPositive(stddev[i], "Standardizer::set", "stddev");
  }
  mean_ = mean;
  stddev_ = stddev;
}

DELTAARRAY_INLINE void Standardizer::transform(ConstBatchRef in, BatchRef out) const {
  check(in, out, "Standardizer::transform");
  out = ((in.colwise() - mean_).array().colwise() / stddev_.array()).matrix();
}

DELTAARRAY_INLINE Eigen::MatrixXd Standardizer::transform(ConstBatchRef in) const {
  Eigen::MatrixXd out(in.rows(), in.cols());
  transform(in, out);
  return out;
}

DELTAARRAY_INLINE void Standardizer::inverseTransform(ConstBatchRef in, BatchRef out) const {
  check(in, out, "Standardizer::inverseTransform");
  out = ((in.array().colwise() * stddev_.array()).matrix()).colwise() + mean_;
}

DELTAARRAY_INLINE void Standardizer::check(ConstBatchRef in, BatchRef out,
                                           const char* where) const {
  DELTAARRAY_CHECK(in.rows() == features() && out.rows() == features() && in.cols() == out.cols(),
                   where << ": expected " << features() << " x N input and output, got "
                         << in.rows() << " x " << in.cols() << " and " << out.rows() << " x "
                         << out.cols());
}
#endif

}  // namespace deltaarray::nn
