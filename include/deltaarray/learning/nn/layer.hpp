#pragma once
/// @file
/// The layer interface of the small neural networks, and the tensor layout they share.
///
/// Layout. A batch is a matrix with one sample per column (features x batch, column-major),
/// so each sample is contiguous and a layer's work is one matrix product over the batch. A
/// sample that is an image of C channels and H x W pixels is stored pixel-major, channels
/// fastest ("HWC"): feature index (y * W + x) * C + c. Then the whole batch, viewed as a
/// C x (H W B) matrix, has one pixel per column, which turns a 2-D transposed convolution
/// into one matrix product plus a scatter (see TransposeConv2d).

#include <Eigen/Core>
#include <memory>
#include <ostream>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"

namespace deltaarray::nn {

/// Largest number of features C H W of one sample (2^31) that a Shape may describe: every
/// size and index product the layers form from it then fits in Eigen::Index.
inline constexpr Eigen::Index kMaxShapeSize = Eigen::Index{1} << 31;
/// Largest number of trainable parameters of one layer (2^31 values, 16 GiB).
inline constexpr Eigen::Index kMaxLayerParameters = Eigen::Index{1} << 31;

namespace detail {
/// a b when a, b >= 0 and a b <= @p limit, else -1; never overflows (and -1 propagates).
inline Eigen::Index productAtMost(Eigen::Index a, Eigen::Index b, Eigen::Index limit) {
  if (a < 0 || b < 0) return -1;
  if (b != 0 && a > limit / b) return -1;
  return a * b;
}
/// a + b when a, b >= 0 and a + b <= @p limit, else -1; never overflows.
inline Eigen::Index sumAtMost(Eigen::Index a, Eigen::Index b, Eigen::Index limit) {
  if (a < 0 || b < 0 || a > limit - b) return -1;
  return a + b;
}
}  // namespace detail

/// Shape of one sample: channels x height x width (a flat vector is n x 1 x 1).
struct Shape {
  Eigen::Index channels = 1;  ///< C
  Eigen::Index height = 1;    ///< H
  Eigen::Index width = 1;     ///< W

  /// Number of features C H W. Precondition: valid() (otherwise the product may overflow).
  Eigen::Index size() const { return channels * height * width; }
  /// True when every extent is >= 1 and C H W <= kMaxShapeSize (checked without overflow).
  bool valid() const {
    return channels >= 1 && height >= 1 && width >= 1 &&
           detail::productAtMost(detail::productAtMost(channels, height, kMaxShapeSize), width,
                                 kMaxShapeSize) >= 0;
  }
  /// Shapes are equal when all extents are.
  friend bool operator==(const Shape& a, const Shape& b) {
    return a.channels == b.channels && a.height == b.height && a.width == b.width;
  }
  /// Negation of ==.
  friend bool operator!=(const Shape& a, const Shape& b) { return !(a == b); }
  /// Prints "C x H x W".
  friend std::ostream& operator<<(std::ostream& os, const Shape& s) {
    return os << s.channels << " x " << s.height << " x " << s.width;
  }
};

/// A flat vector shape n x 1 x 1.
inline Shape flatShape(Eigen::Index n) {
  return Shape{n, 1, 1};
}

/// A read-only view of a batch (features x batch), e.g. a block of leftmost columns.
using ConstBatchRef = Eigen::Ref<const Eigen::MatrixXd>;
/// A writable view of a batch (features x batch).
using BatchRef = Eigen::Ref<Eigen::MatrixXd>;

/// One layer of a Sequential network.
///
/// A layer owns no parameter storage: Sequential keeps all parameters (and their gradients)
/// of a network in one contiguous vector, so optimisers are plain vector updates, and binds
/// each layer to its slice. Buffers (batch activations) belong to Sequential as well; a
/// layer may own workspace that it sizes once for the largest batch it has seen.
class Layer {
 public:
  virtual ~Layer() = default;

  /// Layer name as written in model files ("dense", "activation", ...).
  virtual const char* kind() const = 0;
  /// Shape of one input sample.
  virtual Shape inputShape() const = 0;
  /// Shape of one output sample.
  virtual Shape outputShape() const = 0;
  /// Number of trainable parameters.
  virtual Eigen::Index parameterCount() const { return 0; }
  /// Binds the layer to parameterCount() values and as many gradient slots.
  virtual void bind(double* /*params*/, double* /*grads*/) {}
  /// Seeded initialisation of the bound parameters.
  virtual void initialize(Rng& /*rng*/) {}

  /// Batched forward pass.
  /// @param in inputShape().size() x B, contiguous columns. @param out outputShape().size()
  ///        x B, written.
  virtual void forward(ConstBatchRef in, BatchRef out) = 0;

  /// Batched backward pass: overwrites the bound parameter gradients with dL/dparams of
  /// this batch and, when @p computeGradIn, writes dL/din into @p gradIn.
  /// @param in, out the arguments of the last forward(). @param gradOut dL/dout.
  virtual void backward(ConstBatchRef in, ConstBatchRef out, ConstBatchRef gradOut, BatchRef gradIn,
                        bool computeGradIn) = 0;

  /// Writes the layer's configuration (kind and shape arguments) as one line of a model file.
  virtual void writeConfig(std::ostream& os) const = 0;
  /// A copy of the layer, unbound.
  virtual std::unique_ptr<Layer> clone() const = 0;
};

namespace detail {
void checkBatch(ConstBatchRef in, BatchRef out, const Shape& inShape, const Shape& outShape,
                const char* where);
}  // namespace detail

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE void detail::checkBatch(ConstBatchRef in, BatchRef out, const Shape& inShape,
                                          const Shape& outShape, const char* where) {
  DELTAARRAY_CHECK(in.rows() == inShape.size() && out.rows() == outShape.size() &&
                       in.cols() == out.cols() && in.cols() >= 1,
                   where << ": expected input " << inShape.size() << " x B and output "
                         << outShape.size() << " x B with B >= 1, got " << in.rows() << " x "
                         << in.cols() << " and " << out.rows() << " x " << out.cols());
}
#endif

}  // namespace deltaarray::nn
