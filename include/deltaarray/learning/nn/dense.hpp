#pragma once
/// @file
/// Fully connected layer y = W x + b.

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <ostream>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/learning/nn/layer.hpp"

namespace deltaarray::nn {

/// Fully connected (affine) layer: y = W x + b for every sample of the batch, with W of
/// size out x in (x flattened) and b of size out.
///
/// Parameter layout in the network's vector: W column-major, then b.
/// Initialisation: Glorot uniform, W_ij ~ U(-a, a), a = sqrt(6 / (in + out)); b = 0.
class Dense final : public Layer {
 public:
  /// @param input shape of one input sample (flattened). @param outputs number of outputs >= 1.
  /// @throws invalid_argument on an invalid shape, outputs < 1 or > kMaxShapeSize, or more
  ///         than kMaxLayerParameters parameters (outputs (inputs + 1)).
  Dense(Shape input, Eigen::Index outputs);

  /// "dense".
  const char* kind() const override { return "dense"; }
  /// The input shape given at construction.
  Shape inputShape() const override { return in_; }
  /// outputs x 1 x 1.
  Shape outputShape() const override { return flatShape(out_); }
  /// out * in + out.
  Eigen::Index parameterCount() const override { return out_ * in_.size() + out_; }
  /// Binds to the network's storage.
  void bind(double* params, double* grads) override {
    params_ = params;
    grads_ = grads;
  }
  /// Glorot-uniform weights, zero biases.
  void initialize(Rng& rng) override;

  /// Y = W X + b 1^T (one matrix product).
  void forward(ConstBatchRef in, BatchRef out) override;

  /// dW = dY X^T, db = dY 1, dX = W^T dY.
  void backward(ConstBatchRef in, ConstBatchRef /*out*/, ConstBatchRef gradOut, BatchRef gradIn,
                bool computeGradIn) override;

  /// "dense C H W outputs".
  void writeConfig(std::ostream& os) const override;
  /// An unbound copy.
  std::unique_ptr<Layer> clone() const override;

  /// The weight matrix W (out x in), a view of the bound parameters.
  Eigen::Map<Eigen::MatrixXd> weights() const {
    return Eigen::Map<Eigen::MatrixXd>(params_, out_, in_.size());
  }
  /// The bias b (out), a view of the bound parameters.
  Eigen::Map<Eigen::VectorXd> bias() const {
    return Eigen::Map<Eigen::VectorXd>(params_ + out_ * in_.size(), out_);
  }

 private:
  Shape in_;
  Eigen::Index out_;
  double* params_ = nullptr;
  double* grads_ = nullptr;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE Dense::Dense(Shape input, Eigen::Index outputs) : in_(input), out_(outputs) {
  DELTAARRAY_CHECK(input.valid(), "Dense: input shape must be valid (extents >= 1, at most "
                                      << kMaxShapeSize << " features), got " << input);
  DELTAARRAY_CHECK(outputs >= 1 && outputs <= kMaxShapeSize,
                   "Dense: outputs must be in [1, " << kMaxShapeSize << "], got " << outputs);
  DELTAARRAY_CHECK(detail::productAtMost(outputs, input.size() + 1, kMaxLayerParameters) >= 0,
                   "Dense: " << outputs << " outputs of " << input.size()
                             << " inputs need more than " << kMaxLayerParameters
                             << " parameters (outputs x (inputs + 1))");
}

DELTAARRAY_INLINE void Dense::initialize(Rng& rng) {
  const double a = std::sqrt(6.0 / static_cast<double>(in_.size() + out_));
  auto w = weights();
  for (Eigen::Index j = 0; j < w.cols(); ++j) {
    for (Eigen::Index i = 0; i < w.rows(); ++i)
      w(i, j) = rng.uniform(-a, a);
  }
  bias().setZero();
}

DELTAARRAY_INLINE void Dense::forward(ConstBatchRef in, BatchRef out) {
  detail::checkBatch(in, out, in_, outputShape(), "Dense::forward");
  out.noalias() = weights() * in;
  out.colwise() += bias();
}

DELTAARRAY_INLINE void Dense::backward(ConstBatchRef in, ConstBatchRef /*out*/,
                                       ConstBatchRef gradOut, BatchRef gradIn, bool computeGradIn) {
  Eigen::Map<Eigen::MatrixXd> gw(grads_, out_, in_.size());
  Eigen::Map<Eigen::VectorXd> gb(grads_ + out_ * in_.size(), out_);
  gw.noalias() = gradOut * in.transpose();
  gb.noalias() = gradOut.rowwise().sum();
  if (computeGradIn) gradIn.noalias() = weights().transpose() * gradOut;
}

DELTAARRAY_INLINE void Dense::writeConfig(std::ostream& os) const {
  os << kind() << ' ' << in_.channels << ' ' << in_.height << ' ' << in_.width << ' ' << out_;
}

DELTAARRAY_INLINE std::unique_ptr<Layer> Dense::clone() const {
  return std::make_unique<Dense>(in_, out_);
}
#endif

}  // namespace deltaarray::nn
