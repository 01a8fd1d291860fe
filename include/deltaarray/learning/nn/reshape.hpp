#pragma once
/// @file
/// Reshape: reinterprets a sample as another shape of the same size.

#include <memory>
#include <ostream>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/learning/nn/layer.hpp"

namespace deltaarray::nn {

/// Changes the shape label of a sample without moving data (the HWC layout of layer.hpp:
/// a flat vector of size C H W read as an H x W image of C channels, channels fastest).
class Reshape final : public Layer {
 public:
  /// @throws invalid_argument unless both shapes are valid and of equal size.
  Reshape(Shape input, Shape output);
  /// "reshape".
  const char* kind() const override { return "reshape"; }
  /// Input shape.
  Shape inputShape() const override { return in_; }
  /// Output shape.
  Shape outputShape() const override { return out_; }
  /// out = in.
  void forward(ConstBatchRef in, BatchRef out) override;
  /// gradIn = gradOut.
  void backward(ConstBatchRef /*in*/, ConstBatchRef /*out*/, ConstBatchRef gradOut, BatchRef gradIn,
                bool computeGradIn) override {
    if (computeGradIn) gradIn = gradOut;
  }
  /// "reshape C H W C' H' W'".
  void writeConfig(std::ostream& os) const override;
  /// A copy.
  std::unique_ptr<Layer> clone() const override { return std::make_unique<Reshape>(in_, out_); }

 private:
  Shape in_;
  Shape out_;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE Reshape::Reshape(Shape input, Shape output) : in_(input), out_(output) {
  DELTAARRAY_CHECK(
      input.valid() && output.valid() && input.size() == output.size(),
      "Reshape: shapes must be valid and of equal size, got " << input << " -> " << output);
}

DELTAARRAY_INLINE void Reshape::forward(ConstBatchRef in, BatchRef out) {
  detail::checkBatch(in, out, in_, out_, "Reshape::forward");
  out = in;
}

DELTAARRAY_INLINE void Reshape::writeConfig(std::ostream& os) const {
  os << kind() << ' ' << in_.channels << ' ' << in_.height << ' ' << in_.width << ' '
     << out_.channels << ' ' << out_.height << ' ' << out_.width;
}
#endif

}  // namespace deltaarray::nn
