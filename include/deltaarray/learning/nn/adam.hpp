#pragma once
/// @file
/// The Adam optimiser (Kingma and Ba, ICLR 2015).

#include <Eigen/Core>
#include <cmath>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"

namespace deltaarray::nn {

/// Options of Adam (defaults as in the paper by Kingma and Ba, and in Keras).
struct AdamOptions {
  double learningRate = 1e-3;  ///< step size alpha > 0
  double beta1 = 0.9;          ///< first-moment decay, in [0, 1)
  double beta2 = 0.999;        ///< second-moment decay, in [0, 1)
  double epsilon = 1e-8;       ///< denominator offset > 0
};

/// Adam: m = b1 m + (1 - b1) g, v = b2 v + (1 - b2) g^2,
/// theta -= alpha (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
/// The moment vectors are sized on the first step; later steps allocate nothing.
class Adam {
 public:
  /// @throws invalid_argument on an option out of range.
  explicit Adam(const AdamOptions& options = AdamOptions{});
  /// One update of @p params with gradient @p grads (same size).
  /// @throws invalid_argument on a size mismatch (or a change of size between steps).
  void step(Eigen::Ref<Eigen::VectorXd> params, const Eigen::Ref<const Eigen::VectorXd>& grads);
  /// Forgets the moments and the step count.
  void reset() { t_ = 0; }
  /// Steps taken since construction or reset().
  long steps() const { return t_; }
  /// The options.
  const AdamOptions& options() const { return o_; }

 private:
  AdamOptions o_;
  Eigen::VectorXd m_, v_;
  long t_ = 0;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE Adam::Adam(const AdamOptions& options) : o_(options) {
  checkPositive(o_.learningRate, "Adam", "learningRate");
  DELTAARRAY_CHECK(o_.beta1 >= 0.0 && o_.beta1 < 1.0 && o_.beta2 >= 0.0 && o_.beta2 < 1.0,
                   "Adam: beta1 and beta2 must be in [0, 1), got " << o_.beta1 << ", " << o_.beta2);
  checkPositive(o_.epsilon, "Adam", "epsilon");
}

DELTAARRAY_INLINE void Adam::step(Eigen::Ref<Eigen::VectorXd> params,
                                  const Eigen::Ref<const Eigen::VectorXd>& grads) {
  DELTAARRAY_CHECK(params.size() == grads.size() && (t_ == 0 || m_.size() == params.size()),
                   "Adam::step: parameters ("
                       << params.size() << ") and gradients (" << grads.size()
                       << ") must match the first step's size " << m_.size() << " (hint: reset())");
  if (t_ == 0) {
    m_.setZero(params.size());
    v_.setZero(params.size());
  }
  ++t_;
  m_ = o_.beta1 * m_ + (1.0 - o_.beta1) * grads;
  v_ = o_.beta2 * v_ + (1.0 - o_.beta2) * grads.cwiseAbs2();
  const double c1 = 1.0 - std::pow(o_.beta1, static_cast<double>(t_));
  const double c2 = 1.0 - std::pow(o_.beta2, static_cast<double>(t_));
  params.array() -= o_.learningRate * (m_.array() / c1) / ((v_.array() / c2).sqrt() + o_.epsilon);
}
#endif

}  // namespace deltaarray::nn
