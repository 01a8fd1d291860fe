#pragma once
/// @file
/// Stochastic gradient descent with optional (heavy-ball) momentum.

#include <Eigen/Core>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"

namespace deltaarray::nn {

/// Options of Sgd.
struct SgdOptions {
  double learningRate = 1e-2;  ///< step size > 0
  double momentum = 0.0;       ///< heavy-ball momentum in [0, 1); 0 is plain SGD
};

/// SGD: u = mu u - alpha g, theta += u (plain theta -= alpha g for mu = 0).
/// The velocity is sized on the first step; later steps allocate nothing.
class Sgd {
 public:
  /// @throws invalid_argument on an option out of range.
  explicit Sgd(const SgdOptions& options = SgdOptions{});
  /// One update of @p params with gradient @p grads (same size).
  /// @throws invalid_argument on a size mismatch.
  void step(Eigen::Ref<Eigen::VectorXd> params, const Eigen::Ref<const Eigen::VectorXd>& grads);
  /// Forgets the velocity.
  void reset() { t_ = 0; }
  /// Steps taken since construction or reset().
  long steps() const { return t_; }
  /// The options.
  const SgdOptions& options() const { return o_; }

 private:
  SgdOptions o_;
  Eigen::VectorXd u_;
  long t_ = 0;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE Sgd::Sgd(const SgdOptions& options) : o_(options) {
  checkPositive(o_.learningRate, "Sgd", "learningRate");
  DELTAARRAY_CHECK(o_.momentum >= 0.0 && o_.momentum < 1.0,
                   "Sgd: momentum must be in [0, 1), got " << o_.momentum);
}

DELTAARRAY_INLINE void Sgd::step(Eigen::Ref<Eigen::VectorXd> params,
                                 const Eigen::Ref<const Eigen::VectorXd>& grads) {
  DELTAARRAY_CHECK(params.size() == grads.size() && (t_ == 0 || u_.size() == params.size()),
                   "Sgd::step: parameters (" << params.size() << ") and gradients (" << grads.size()
                                             << ") must match the first step's size " << u_.size()
                                             << " (hint: reset())");
  if (t_ == 0) u_.setZero(params.size());
  ++t_;
  if (o_.momentum == 0.0) {
    params -= o_.learningRate * grads;
    return;
  }
  u_ = o_.momentum * u_ - o_.learningRate * grads;
  params += u_;
}
#endif

}  // namespace deltaarray::nn
