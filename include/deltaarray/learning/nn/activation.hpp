#pragma once
/// @file
/// Element-wise activations: identity, ReLU, tanh.

#include <Eigen/Core>
#include <memory>
#include <ostream>
#include <string>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/learning/nn/layer.hpp"

namespace deltaarray::nn {

/// The element-wise function of an Activation layer.
enum class ActivationKind {
  kIdentity,  ///< y = x
  kRelu,      ///< y = max(x, 0); derivative taken as 0 at x = 0
  kTanh       ///< y = tanh(x)
};

/// Name of an activation as written in model files: "identity", "relu", "tanh".
const char* toString(ActivationKind k);

/// Parses an activation name. @throws invalid_argument on an unknown name.
ActivationKind activationFromName(const std::string& name);

/// Element-wise activation layer; the output shape is the input shape.
class Activation final : public Layer {
 public:
  /// @param shape sample shape. @param fn the function.
  /// @throws invalid_argument on an invalid shape.
  Activation(Shape shape, ActivationKind fn);

  /// "activation".
  const char* kind() const override { return "activation"; }
  /// The shape.
  Shape inputShape() const override { return shape_; }
  /// The shape.
  Shape outputShape() const override { return shape_; }
  /// The function.
  ActivationKind function() const { return fn_; }

  /// out = f(in), element-wise.
  void forward(ConstBatchRef in, BatchRef out) override;

  /// gradIn = gradOut .* f'(in) (ReLU: 1 where in > 0; tanh: 1 - out^2).
  void backward(ConstBatchRef in, ConstBatchRef out, ConstBatchRef gradOut, BatchRef gradIn,
                bool computeGradIn) override;

  /// "activation NAME C H W".
  void writeConfig(std::ostream& os) const override;
  /// A copy.
  std::unique_ptr<Layer> clone() const override;

 private:
  Shape shape_;
  ActivationKind fn_;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE const char* toString(ActivationKind k) {
  switch (k) {
    case ActivationKind::kRelu:
      return "relu";
    case ActivationKind::kTanh:
      return "tanh";
    case ActivationKind::kIdentity:
      break;
  }
  return "identity";
}

DELTAARRAY_INLINE ActivationKind activationFromName(const std::string& name) {
  if (name == "relu") return ActivationKind::kRelu;
  if (name == "tanh") return ActivationKind::kTanh;
  DELTAARRAY_CHECK(name == "identity",
                   "activationFromName: expected identity, relu or tanh, got '" << name << "'");
  return ActivationKind::kIdentity;
}

DELTAARRAY_INLINE Activation::Activation(Shape shape, ActivationKind fn) : shape_(shape), fn_(fn) {
  DELTAARRAY_CHECK(shape.valid(), "Activation: shape must be valid, got " << shape);
}

DELTAARRAY_INLINE void Activation::forward(ConstBatchRef in, BatchRef out) {
  detail::checkBatch(in, out, shape_, shape_, "Activation::forward");
  switch (fn_) {
    case ActivationKind::kRelu:
      out = in.cwiseMax(0.0);
      break;
    case ActivationKind::kTanh:
      out = in.array().tanh().matrix();
      break;
    case ActivationKind::kIdentity:
      out = in;
      break;
  }
}

DELTAARRAY_INLINE void Activation::backward(ConstBatchRef in, ConstBatchRef out,
                                            ConstBatchRef gradOut, BatchRef gradIn,
                                            bool computeGradIn) {
  if (!computeGradIn) return;
  switch (fn_) {
    case ActivationKind::kRelu:
      gradIn = (in.array() > 0.0).select(gradOut, 0.0);
      break;
    case ActivationKind::kTanh:
      gradIn = (gradOut.array() * (1.0 - out.array().square())).matrix();
      break;
    case ActivationKind::kIdentity:
      gradIn = gradOut;
      break;
  }
}

DELTAARRAY_INLINE void Activation::writeConfig(std::ostream& os) const {
  os << kind() << ' ' << toString(fn_) << ' ' << shape_.channels << ' ' << shape_.height << ' '
     << shape_.width;
}

DELTAARRAY_INLINE std::unique_ptr<Layer> Activation::clone() const {
  return std::make_unique<Activation>(shape_, fn_);
}
#endif

}  // namespace deltaarray::nn
