#pragma once
/// @file
/// A sequential network: a chain of layers with one contiguous parameter vector.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/learning/nn/layer.hpp"

namespace deltaarray::nn {

/// A block of whole leading columns of a batch buffer (what forward() returns).
using BatchBlock = Eigen::Block<Eigen::MatrixXd, Eigen::Dynamic, Eigen::Dynamic, true>;

/// A feed-forward chain of layers.
///
/// All parameters live in one vector (parameters()) and their gradients in another
/// (gradients()), each layer bound to its slice in order, so an optimiser updates the whole
/// network with a few vector operations. Batch activations and gradients are kept in
/// buffers sized for the largest batch seen: after the first batch of a given (or larger)
/// size, forward() and backward() allocate nothing.
///
/// Not thread-safe (forward() writes the buffers); copy the network per thread. Copies are
/// deep and independent.
class Sequential {
 public:
  /// An empty network taking samples of shape @p input.
  /// @throws invalid_argument on an invalid shape.
  explicit Sequential(Shape input);
  /// Deep copy (layers cloned, parameters copied, buffers not).
  Sequential(const Sequential& other);
  /// Deep copy assignment.
  Sequential& operator=(const Sequential& other) {
    if (this != &other) {
      Sequential tmp(other);
      *this = std::move(tmp);
    }
    return *this;
  }
  /// Move (layers keep their bindings: the vectors' heap storage moves with them).
  Sequential(Sequential&&) noexcept = default;
  /// Move assignment.
  Sequential& operator=(Sequential&&) noexcept = default;
  ~Sequential() = default;

  /// Appends a layer constructed as `L(outputShape(), args...)` and returns it.
  /// New parameters are zero until initialize().
  template <typename L, typename... Args>
  L& add(Args&&... args) {
    auto layer = std::make_unique<L>(outputShape(), std::forward<Args>(args)...);
    L& ref = *layer;
    add(std::move(layer));
    return ref;
  }

  /// Appends @p layer. @throws invalid_argument if its input shape is not outputShape().
  void add(std::unique_ptr<Layer> layer);

  /// Seeded initialisation of every layer's parameters, in layer order.
  void initialize(std::uint64_t seed);

  /// Shape of one input sample.
  Shape inputShape() const { return input_; }
  /// Shape of one output sample (the input shape for an empty network).
  Shape outputShape() const { return layers_.empty() ? input_ : layers_.back()->outputShape(); }
  /// Number of layers.
  std::size_t layerCount() const { return layers_.size(); }
  /// Layer @p i. @throws invalid_argument if out of range.
  const Layer& layer(std::size_t i) const {
    checkIndex(static_cast<long>(i), static_cast<long>(layers_.size()), "Sequential::layer", "i");
    return *layers_[i];
  }
  /// Number of trainable parameters.
  Eigen::Index parameterCount() const { return params_.size(); }
  /// All parameters, in layer order (writable: optimisers update it in place).
  Eigen::VectorXd& parameters() { return params_; }
  /// All parameters.
  const Eigen::VectorXd& parameters() const { return params_; }
  /// Gradients of the last backward(), same layout as parameters().
  const Eigen::VectorXd& gradients() const { return grads_; }

  /// Replaces all parameters. @throws invalid_argument on a size mismatch or non-finite values.
  void setParameters(const Eigen::VectorXd& p);

  /// Batched forward pass.
  /// @param input inputShape().size() x B, B >= 1.
  /// @return the output, outputShape().size() x B, a view of an internal buffer valid
  ///         until the next forward().
  /// @throws invalid_argument on a wrong number of rows or an empty batch.
  BatchBlock forward(ConstBatchRef input);

  /// Forward pass of one sample. @throws invalid_argument on a wrong size.
  Eigen::VectorXd predict(const Eigen::VectorXd& x);

  /// Batched backward pass for the batch of the last forward(): fills gradients() with
  /// dL/dparameters given @p gradOutput = dL/doutput (outputShape().size() x B).
  /// @param computeInputGradient also compute dL/dinput, then read by inputGradient().
  /// @throws invalid_argument without a previous forward() or on a shape mismatch.
  void backward(ConstBatchRef gradOutput, bool computeInputGradient = false);

  /// dL/dinput (inputShape().size() x B) of the last backward(g, true); a view of an
  /// internal buffer.
  BatchBlock inputGradient();

 private:
  void rebind();
  void reserve(Eigen::Index b);

  Shape input_;
  std::vector<std::unique_ptr<Layer>> layers_;
  Eigen::VectorXd params_;
  Eigen::VectorXd grads_;
  std::vector<Eigen::MatrixXd> acts_;
  std::vector<Eigen::MatrixXd> gradsBuf_;
  Eigen::Index capacity_ = 0;
  Eigen::Index batch_ = 0;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE Sequential::Sequential(Shape input) : input_(input) {
  DELTAARRAY_CHECK(input.valid(), "Sequential: input shape must be valid, got " << input);
}

DELTAARRAY_INLINE Sequential::Sequential(const Sequential& other) : input_(other.input_) {
  for (const auto& l : other.layers_)
    layers_.push_back(l->clone());
  params_ = other.params_;
  rebind();
}

DELTAARRAY_INLINE void Sequential::add(std::unique_ptr<Layer> layer) {
  DELTAARRAY_CHECK(layer != nullptr, "Sequential::add: layer must not be null");
  DELTAARRAY_CHECK(layer->inputShape() == outputShape(),
                   "Sequential::add: layer '" << layer->kind() << "' expects input "
                                              << layer->inputShape() << ", the network ends in "
                                              << outputShape());
  const Eigen::Index old = params_.size();
  layers_.push_back(std::move(layer));
  params_.conservativeResize(old + layers_.back()->parameterCount());
  params_.tail(layers_.back()->parameterCount()).setZero();
  rebind();
  capacity_ = 0;  // buffers are re-made on the next forward()
}

DELTAARRAY_INLINE void Sequential::initialize(std::uint64_t seed) {
  Rng rng(seed);
  for (auto& l : layers_)
    l->initialize(rng);
}

DELTAARRAY_INLINE void Sequential::setParameters(const Eigen::VectorXd& p) {
  DELTAARRAY_CHECK(p.size() == params_.size(), "Sequential::setParameters: expected "
                                                   << params_.size() << " parameters, got "
                                                   << p.size());
  checkAllFinite(p, "Sequential::setParameters", "parameters");
  params_ = p;  // same size: no reallocation, bindings stay valid
}

DELTAARRAY_INLINE BatchBlock Sequential::forward(ConstBatchRef input) {
  DELTAARRAY_CHECK(input.rows() == input_.size() && input.cols() >= 1,
                   "Sequential::forward: expected input "
                       << input_.size() << " x B with B >= 1, got " << input.rows() << " x "
                       << input.cols());
  const Eigen::Index b = input.cols();
  reserve(b);
  batch_ = b;
  acts_[0].leftCols(b) = input;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    layers_[i]->forward(acts_[i].leftCols(b), acts_[i + 1].leftCols(b));
  }
  return acts_.back().leftCols(b);
}

DELTAARRAY_INLINE Eigen::VectorXd Sequential::predict(const Eigen::VectorXd& x) {
  return forward(x);
}

DELTAARRAY_INLINE void Sequential::backward(ConstBatchRef gradOutput, bool computeInputGradient) {
  DELTAARRAY_CHECK(batch_ >= 1, "Sequential::backward: call forward() first");
  DELTAARRAY_CHECK(gradOutput.rows() == outputShape().size() && gradOutput.cols() == batch_,
                   "Sequential::backward: expected gradient "
                       << outputShape().size() << " x " << batch_ << ", got " << gradOutput.rows()
                       << " x " << gradOutput.cols());
  const Eigen::Index b = batch_;
  gradsBuf_.back().leftCols(b) = gradOutput;
  for (std::size_t j = layers_.size(); j-- > 0;) {
    layers_[j]->backward(acts_[j].leftCols(b), acts_[j + 1].leftCols(b),
                         gradsBuf_[j + 1].leftCols(b), gradsBuf_[j].leftCols(b),
                         j > 0 || computeInputGradient);
  }
}

DELTAARRAY_INLINE BatchBlock Sequential::inputGradient() {
  DELTAARRAY_CHECK(batch_ >= 1, "Sequential::inputGradient: call forward() first");
  return gradsBuf_[0].leftCols(batch_);
}

DELTAARRAY_INLINE void Sequential::rebind() {
  grads_.setZero(params_.size());
  Eigen::Index at = 0;
  for (auto& l : layers_) {
    l->bind(params_.data() + at, grads_.data() + at);
    at += l->parameterCount();
  }
}

DELTAARRAY_INLINE void Sequential::reserve(Eigen::Index b) {
  if (b <= capacity_) return;
  acts_.resize(layers_.size() + 1);
  gradsBuf_.resize(layers_.size() + 1);
  for (std::size_t i = 0; i <= layers_.size(); ++i) {
    const Eigen::Index rows = i == 0 ? input_.size() : layers_[i - 1]->outputShape().size();
    acts_[i].resize(rows, b);
    gradsBuf_[i].resize(rows, b);
  }
  capacity_ = b;
}
#endif

}  // namespace deltaarray::nn
