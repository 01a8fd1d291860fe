#pragma once
/// @file
/// Mean-squared-error loss.

#include <Eigen/Core>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/learning/nn/layer.hpp"

namespace deltaarray::nn {

/// Mean squared error over every entry of a batch (Keras' "mse": the mean over outputs,
/// then over samples):  L = 1 / (D B) sum_ij (y_ij - t_ij)^2,  dL/dy = 2 (y - t) / (D B).
struct MeanSquaredError {
  /// L for prediction @p y and target @p t (both D x B).
  /// @throws invalid_argument on mismatched or empty shapes.
  static double value(ConstBatchRef y, ConstBatchRef t);
  /// Writes dL/dy into @p grad (D x B). @throws invalid_argument on mismatched shapes.
  static void gradient(ConstBatchRef y, ConstBatchRef t, BatchRef grad);

 private:
  static void check(ConstBatchRef y, ConstBatchRef t, const char* where);
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE double MeanSquaredError::value(ConstBatchRef y, ConstBatchRef t) {
  check(y, t, "MeanSquaredError::value");
  return (y - t).squaredNorm() / static_cast<double>(y.size());
}

DELTAARRAY_INLINE void MeanSquaredError::gradient(ConstBatchRef y, ConstBatchRef t, BatchRef grad) {
  check(y, t, "MeanSquaredError::gradient");
  DELTAARRAY_CHECK(grad.rows() == y.rows() && grad.cols() == y.cols(),
                   "MeanSquaredError::gradient: grad must be " << y.rows() << " x " << y.cols()
                                                               << ", got " << grad.rows() << " x "
                                                               << grad.cols());
  grad = (2.0 / static_cast<double>(y.size())) * (y - t);
}

DELTAARRAY_INLINE void MeanSquaredError::check(ConstBatchRef y, ConstBatchRef t,
                                               const char* where) {
  DELTAARRAY_CHECK(y.rows() == t.rows() && y.cols() == t.cols() && y.size() > 0,
                   where << ": prediction and target must have the same non-empty shape, got "
                         << y.rows() << " x " << y.cols() << " and " << t.rows() << " x "
                         << t.cols());
}
#endif

}  // namespace deltaarray::nn
