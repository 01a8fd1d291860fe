#pragma once
/// @file
/// 2-D transposed convolution ("deconvolution"), no padding, square kernel and stride.

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <ostream>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/learning/nn/layer.hpp"

namespace deltaarray::nn {

/// 2-D transposed convolution: every input pixel (y, x) scatters its channel vector,
/// multiplied by a k x k grid of Cout x Cin kernel matrices, onto the output pixels
/// (s y + ky, s x + kx), 0 <= ky, kx < k, which are summed, plus a per-channel bias:
///
///     out(s y + ky, s x + kx, :) += K(ky, kx) in(y, x, :),   out(., ., co) += b(co).
///
/// Input H x W x Cin gives output ((H - 1) s + k) x ((W - 1) s + k) x Cout. With k = s
/// (the paper's 2 x 2 kernel, stride 2) the kernel footprints tile the output without
/// overlap and the layer exactly doubles the resolution.
///
/// Implementation: with the HWC layout of layer.hpp the batch is a Cin x (H W B) matrix X,
/// one pixel per column; P = Kall X, with Kall the (k k Cout) x Cin stack of all kernel
/// matrices, is one matrix product, followed by a scatter of the Cout-blocks of P. The
/// backward pass gathers dP from dOut, then dKall = dP X^T and dX = Kall^T dP.
///
/// Parameter layout: Kall column-major (row (ky k + kx) Cout + co, column ci), then b.
/// Initialisation: Glorot uniform with fan-in Cin k^2 / s^2 and fan-out Cout k^2 / s^2
/// (the average number of kernel taps per pixel), b = 0.
class TransposeConv2d final : public Layer {
 public:
  /// @param input input shape Cin x H x W. @param outChannels Cout >= 1.
  /// @param kernel k >= 1 (pixels). @param stride s >= 1 (pixels).
  /// @throws invalid_argument on an invalid shape, a parameter < 1, an output shape of more
  ///         than kMaxShapeSize features or more than kMaxLayerParameters parameters.
  TransposeConv2d(Shape input, Eigen::Index outChannels, Eigen::Index kernel, Eigen::Index stride);

  /// "transpose_conv".
  const char* kind() const override { return "transpose_conv"; }
  /// Cin x H x W.
  Shape inputShape() const override { return in_; }
  /// Cout x ((H-1)s+k) x ((W-1)s+k).
  Shape outputShape() const override {
    return Shape{cout_, (in_.height - 1) * s_ + k_, (in_.width - 1) * s_ + k_};
  }
  /// Kernel size k.
  Eigen::Index kernel() const { return k_; }
  /// Stride s.
  Eigen::Index stride() const { return s_; }
  /// k^2 Cout Cin + Cout.
  Eigen::Index parameterCount() const override { return taps() * cout_ * in_.channels + cout_; }
  /// Binds to the network's storage.
  void bind(double* params, double* grads) override {
    params_ = params;
    grads_ = grads;
  }
  /// Glorot uniform (see the class comment), zero bias.
  void initialize(Rng& rng) override;

  /// P = Kall X, scatter-add into the output, add the bias.
  void forward(ConstBatchRef in, BatchRef out) override;

  /// Gather dP from dOut; dKall = dP X^T, db = sum of dOut over pixels, dX = Kall^T dP.
  void backward(ConstBatchRef in, ConstBatchRef /*out*/, ConstBatchRef gradOut, BatchRef gradIn,
                bool computeGradIn) override;

  /// "transpose_conv Cin H W Cout k s".
  void writeConfig(std::ostream& os) const override;
  /// An unbound copy.
  std::unique_ptr<Layer> clone() const override;

  /// Kall, (k k Cout) x Cin: rows (ky k + kx) Cout + co hold kernel tap (ky, kx).
  Eigen::Map<Eigen::MatrixXd> kernels() const {
    return Eigen::Map<Eigen::MatrixXd>(params_, taps() * cout_, in_.channels);
  }
  /// The Cout x Cin kernel matrix of tap (ky, kx), a view into kernels().
  auto kernel(Eigen::Index ky, Eigen::Index kx) const {
    return kernels().middleRows((ky * k_ + kx) * cout_, cout_);
  }
  /// The bias, Cout.
  Eigen::Map<Eigen::VectorXd> bias() const {
    return Eigen::Map<Eigen::VectorXd>(params_ + taps() * cout_ * in_.channels, cout_);
  }

 private:
  Eigen::Index taps() const { return k_ * k_; }
  // Calls f(pc, oc, row) for every kernel tap of a batch of @p b samples: input pixel column
  // pc of P (one per sample and input pixel), the output pixel column oc it lands on, and the
  // first of the tap's cout_ rows in P. The scatter of forward() and the gather of backward()
  // walk the same map.
  template <typename F>
  void forEachTap(Eigen::Index b, F&& f) const {
    const Eigen::Index pixIn = in_.height * in_.width;
    const Shape os = outputShape();
    const Eigen::Index pixOut = os.height * os.width;
    for (Eigen::Index n = 0; n < b; ++n)
      for (Eigen::Index iy = 0; iy < in_.height; ++iy)
        for (Eigen::Index ix = 0; ix < in_.width; ++ix) {
          const Eigen::Index pc = n * pixIn + iy * in_.width + ix;
          for (Eigen::Index ky = 0; ky < k_; ++ky)
            for (Eigen::Index kx = 0; kx < k_; ++kx)
              f(pc, n * pixOut + (iy * s_ + ky) * os.width + ix * s_ + kx, (ky * k_ + kx) * cout_);
        }
  }
  // Workspace for P (forward) and dP (backward): grows to the largest batch, then stays.
  void reserve(Eigen::Index cols) {
    if (p_.cols() < cols || p_.rows() != taps() * cout_) p_.resize(taps() * cout_, cols);
  }

  Shape in_;
  Eigen::Index cout_, k_, s_;
  double* params_ = nullptr;
  double* grads_ = nullptr;
  Eigen::MatrixXd p_;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE TransposeConv2d::TransposeConv2d(Shape input, Eigen::Index outChannels,
                                                   Eigen::Index kernel, Eigen::Index stride)
    : in_(input), cout_(outChannels), k_(kernel), s_(stride) {
  DELTAARRAY_CHECK(input.valid(),
                   "TransposeConv2d: input shape must be valid (extents >= 1, "
                   "at most "
                       << kMaxShapeSize << " features), got " << input);
  DELTAARRAY_CHECK(outChannels >= 1 && kernel >= 1 && stride >= 1,
                   "TransposeConv2d: outChannels, kernel and stride must be >= 1, got "
                       << outChannels << ", " << kernel << ", " << stride);
  // Every product below is formed without overflow before outputShape() and
  // parameterCount() form it plainly.
  using detail::productAtMost;
  using detail::sumAtMost;
  const Eigen::Index m = kMaxShapeSize;
  const Eigen::Index h = sumAtMost(productAtMost(input.height - 1, stride, m), kernel, m);
  const Eigen::Index w = sumAtMost(productAtMost(input.width - 1, stride, m), kernel, m);
  DELTAARRAY_CHECK(outChannels <= m && stride <= m && h >= 0 && w >= 0 &&
                       productAtMost(productAtMost(outChannels, h, m), w, m) >= 0,
                   "TransposeConv2d: the output of " << outChannels << " channels, kernel "
                                                     << kernel << ", stride " << stride << " on "
                                                     << input << " has more than " << m
                                                     << " features (or a stride above it)");
  const Eigen::Index p = kMaxLayerParameters;
  DELTAARRAY_CHECK(
      sumAtMost(productAtMost(productAtMost(productAtMost(kernel, kernel, p), outChannels, p),
                              input.channels, p),
                outChannels, p) >= 0,
      "TransposeConv2d: kernel " << kernel << ", " << input.channels << " -> " << outChannels
                                 << " channels need more than " << p
                                 << " parameters (k^2 Cout Cin + Cout)");
}

DELTAARRAY_INLINE void TransposeConv2d::initialize(Rng& rng) {
  const double s2 = static_cast<double>(s_ * s_);
  const double fanIn = static_cast<double>(in_.channels * taps()) / s2;
  const double fanOut = static_cast<double>(cout_ * taps()) / s2;
  const double a = std::sqrt(6.0 / (fanIn + fanOut));
  auto k = kernels();
  for (Eigen::Index j = 0; j < k.cols(); ++j) {
    for (Eigen::Index i = 0; i < k.rows(); ++i)
      k(i, j) = rng.uniform(-a, a);
  }
  bias().setZero();
}

DELTAARRAY_INLINE void TransposeConv2d::forward(ConstBatchRef in, BatchRef out) {
  detail::checkBatch(in, out, in_, outputShape(), "TransposeConv2d::forward");
  DELTAARRAY_CHECK(in.outerStride() == in.rows() && out.outerStride() == out.rows(),
                   "TransposeConv2d::forward: batch columns must be contiguous (a matrix or "
                   "a block of whole columns)");
  const Eigen::Index b = in.cols();
  const Eigen::Index pixIn = in_.height * in_.width;
  const Shape os = outputShape();
  const Eigen::Index pixOut = os.height * os.width;
  Eigen::Map<const Eigen::MatrixXd> x(in.data(), in_.channels, pixIn * b);
  Eigen::Map<Eigen::MatrixXd> y(out.data(), cout_, pixOut * b);
  reserve(pixIn * b);
  auto p = p_.leftCols(pixIn * b);
  p.noalias() = kernels() * x;
  // With k == s every output pixel receives exactly one tap: assign instead of add.
  const bool tiles = k_ == s_;
  if (!tiles) y.setZero();
  forEachTap(b, [&](Eigen::Index pc, Eigen::Index oc, Eigen::Index row) {
    if (tiles) {
      y.col(oc) = p.col(pc).segment(row, cout_);
    } else {
      y.col(oc) += p.col(pc).segment(row, cout_);
    }
  });
  y.colwise() += bias();
}

DELTAARRAY_INLINE void TransposeConv2d::backward(ConstBatchRef in, ConstBatchRef /*out*/,
                                                 ConstBatchRef gradOut, BatchRef gradIn,
                                                 bool computeGradIn) {
  DELTAARRAY_CHECK(in.rows() == in_.size() && gradOut.rows() == outputShape().size() &&
                       gradOut.cols() == in.cols() && in.outerStride() == in.rows() &&
                       gradOut.outerStride() == gradOut.rows(),
                   "TransposeConv2d::backward: expected contiguous input "
                       << in_.size() << " x B and gradient " << outputShape().size() << " x B, got "
                       << in.rows() << " x " << in.cols() << " and " << gradOut.rows() << " x "
                       << gradOut.cols());
  const Eigen::Index b = in.cols();
  const Eigen::Index pixIn = in_.height * in_.width;
  const Shape os = outputShape();
  const Eigen::Index pixOut = os.height * os.width;
  Eigen::Map<const Eigen::MatrixXd> x(in.data(), in_.channels, pixIn * b);
  Eigen::Map<const Eigen::MatrixXd> gy(gradOut.data(), cout_, pixOut * b);
  reserve(pixIn * b);
  auto dp = p_.leftCols(pixIn * b);
  forEachTap(b, [&](Eigen::Index pc, Eigen::Index oc, Eigen::Index row) {
    dp.col(pc).segment(row, cout_) = gy.col(oc);
  });
  Eigen::Map<Eigen::MatrixXd> gk(grads_, taps() * cout_, in_.channels);
  Eigen::Map<Eigen::VectorXd> gb(grads_ + taps() * cout_ * in_.channels, cout_);
  gk.noalias() = dp * x.transpose();
  gb.noalias() = gy.rowwise().sum();
  if (computeGradIn) {
    DELTAARRAY_CHECK(gradIn.rows() == in.rows() && gradIn.cols() == in.cols() &&
                         gradIn.outerStride() == gradIn.rows(),
                     "TransposeConv2d::backward: gradIn must be a contiguous "
                         << in.rows() << " x " << in.cols() << " batch");
    Eigen::Map<Eigen::MatrixXd> gx(gradIn.data(), in_.channels, pixIn * b);
    gx.noalias() = kernels().transpose() * dp;
  }
}

DELTAARRAY_INLINE void TransposeConv2d::writeConfig(std::ostream& os) const {
  os << kind() << ' ' << in_.channels << ' ' << in_.height << ' ' << in_.width << ' ' << cout_
     << ' ' << k_ << ' ' << s_;
}

DELTAARRAY_INLINE std::unique_ptr<Layer> TransposeConv2d::clone() const {
  return std::make_unique<TransposeConv2d>(in_, cout_, k_, s_);
}
#endif

}  // namespace deltaarray::nn
