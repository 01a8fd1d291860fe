#pragma once
/// @file
/// The paper's two inverse models (Sec. VI-A): goal (x, y) -> per-delta field (Vx, Vy), as
/// a multilayer perceptron and as a transposed-convolution network, shaped for an
/// array of Rows x Cols deltas given at compile time.
///
/// Output layout (both networks, and the training targets): 2 Rows Cols values,
/// index (r * Cols + c) * 2 + k for the delta in row r, column c, with k = 0 for Vx and
/// k = 1 for Vy (the HWC layout of layer.hpp: an image of Rows x Cols pixels, 2 channels).
/// Use InverseModel::encode / decode rather than indexing by hand.

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <istream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/learning/nn/activation.hpp"
#include "deltaarray/learning/nn/dense.hpp"
#include "deltaarray/learning/nn/io.hpp"
#include "deltaarray/learning/nn/reshape.hpp"
#include "deltaarray/learning/nn/sequential.hpp"
#include "deltaarray/learning/nn/standardizer.hpp"
#include "deltaarray/learning/nn/train.hpp"
#include "deltaarray/learning/nn/transpose_conv.hpp"

namespace deltaarray::nn {

/// Options of the MLP inverse model. The paper gives the layer widths (two hidden layers of
/// 10 units) but not the activation; ReLU is the default here.
struct InverseMlpOptions {
  Eigen::Index hidden1 = 10;                          ///< units of the first hidden layer
  Eigen::Index hidden2 = 10;                          ///< units of the second hidden layer
  ActivationKind activation = ActivationKind::kRelu;  ///< hidden activation
  /// Outputs per delta: 2 for the field (Vx, Vy) of InverseModel; more for a model with
  /// further per-delta outputs, such as the wall mask of hybrid control (Sec. VI-B: 3). The
  /// network is dense, so the layout of the outputs is that of the training targets.
  Eigen::Index outputsPerDelta = 2;
};

/// A dense network @p inputs -> hidden[0] -> ... -> @p outputs, @p activation after every
/// hidden layer and a linear output, initialised from @p seed.
/// @throws invalid_argument for a non-positive size.
Sequential makeMlp(Eigen::Index inputs, const std::vector<Eigen::Index>& hidden,
                   Eigen::Index outputs, ActivationKind activation, std::uint64_t seed);

/// Options of the transposed-convolution inverse model. The paper gives the structure
/// (dense, then two 2 x 2 stride-2 transposed convolutions, linear output) but not the
/// channel counts; these defaults are ours.
struct InverseTransposeConvOptions {
  Eigen::Index denseChannels = 16;  ///< C0: the dense layer outputs C0 x Rows/4 x Cols/4
  Eigen::Index hiddenChannels = 8;  ///< C1: channels after the first transposed conv
  ActivationKind activation = ActivationKind::kRelu;  ///< activation after the hidden layers
};

/// The MLP: 2 -> hidden1 -> hidden2 -> outputsPerDelta Rows Cols (linear output), seeded
/// initialisation.
/// @tparam Rows, Cols the array size (>= 1).
/// @throws invalid_argument on hidden widths or outputsPerDelta < 1.
template <int Rows, int Cols>
Sequential makeInverseMlp(std::uint64_t seed, const InverseMlpOptions& options = {}) {
  static_assert(Rows >= 1 && Cols >= 1, "makeInverseMlp<Rows, Cols>: need Rows, Cols >= 1");
  DELTAARRAY_CHECK(options.outputsPerDelta >= 1,
                   "makeInverseMlp: outputsPerDelta must be >= 1, got " << options.outputsPerDelta);
  Sequential net(flatShape(2));
  net.add<Dense>(options.hidden1);
  net.add<Activation>(options.activation);
  net.add<Dense>(options.hidden2);
  net.add<Activation>(options.activation);
  net.add<Dense>(options.outputsPerDelta * Rows * Cols);
  net.initialize(seed);
  return net;
}

/// The transposed-convolution net: 2 -> dense (C0 Rows/4 Cols/4) -> act -> reshape to
/// C0 x Rows/4 x Cols/4 -> transposed conv 2x2 stride 2 to C1 x Rows/2 x Cols/2 -> act ->
/// transposed conv 2x2 stride 2 to 2 x Rows x Cols (linear output).
/// @tparam Rows, Cols the array size, both divisible by 4 (two stride-2 upsamplings).
/// @throws invalid_argument on channel counts < 1.
template <int Rows, int Cols>
Sequential makeInverseTransposeConv(std::uint64_t seed,
                                    const InverseTransposeConvOptions& options = {}) {
  static_assert(Rows >= 4 && Cols >= 4 && Rows % 4 == 0 && Cols % 4 == 0,
                "makeInverseTransposeConv<Rows, Cols>: Rows and Cols must be positive multiples "
                "of 4 (the net upsamples Rows/4 x Cols/4 twice by 2); use makeInverseMlp for "
                "other array sizes");
  const Eigen::Index c0 = options.denseChannels;
  Sequential net(flatShape(2));
  net.add<Dense>(c0 * (Rows / 4) * (Cols / 4));
  net.add<Activation>(options.activation);
  net.add<Reshape>(Shape{c0, Rows / 4, Cols / 4});
  net.add<TransposeConv2d>(options.hiddenChannels, 2, 2);
  net.add<Activation>(options.activation);
  net.add<TransposeConv2d>(2, 2, 2);
  net.initialize(seed);
  return net;
}

/// An inverse model for a Rows x Cols array: goal -> (Vx, Vy) per delta, with the input
/// standardiser fitted on the training goals (zero mean, unit variance, as in the paper).
///
/// Not thread-safe (predict() uses the network's buffers); copy it per thread.
template <int Rows, int Cols>
class InverseModel {
 public:
  /// One component of the field over the array: entry (r, c) is the delta in row r, column c.
  using Field = Eigen::Matrix<double, Rows, Cols>;
  /// Network outputs: 2 Rows Cols.
  static constexpr Eigen::Index kOutputs = Eigen::Index{2} * Rows * Cols;

  /// Wraps @p net (input 2, output kOutputs) with an identity standardiser.
  /// @throws invalid_argument on other shapes.
  explicit InverseModel(Sequential net) : net_(std::move(net)), std_(2) {
    DELTAARRAY_CHECK(net_.inputShape().size() == 2 && net_.outputShape().size() == kOutputs,
                     "InverseModel<" << Rows << ", " << Cols << ">: the network must map 2 "
                                     << "inputs to " << kOutputs << " outputs, got "
                                     << net_.inputShape().size() << " -> "
                                     << net_.outputShape().size());
    input_.resize(2, 1);
  }
  /// The paper's MLP (makeInverseMlp).
  static InverseModel mlp(std::uint64_t seed, const InverseMlpOptions& options = {}) {
    return InverseModel(makeInverseMlp<Rows, Cols>(seed, options));
  }
  /// The paper's transposed-convolution net (makeInverseTransposeConv).
  static InverseModel transposeConv(std::uint64_t seed,
                                    const InverseTransposeConvOptions& options = {}) {
    return InverseModel(makeInverseTransposeConv<Rows, Cols>(seed, options));
  }

  /// Fits the standardiser to @p goals, then trains on (standardised goals, fields).
  /// @param goals 2 x N goal positions (m). @param fields kOutputs x N targets (encode()).
  /// @throws invalid_argument on bad shapes or values (see Trainer::checkData).
  template <typename Optimizer>
  TrainResult fit(ConstBatchRef goals, ConstBatchRef fields, Optimizer& optimizer,
                  const TrainOptions& options) {
    DELTAARRAY_CHECK(goals.rows() == 2 && goals.cols() >= 1,
                     "InverseModel::fit: goals must be 2 x N with N >= 1, got "
                         << goals.rows() << " x " << goals.cols());
    std_.fit(goals);
    const Eigen::MatrixXd z = std_.transform(goals);
    TrainResult result = nn::fit(net_, optimizer, z, fields, options);
    // The trained region only once the fit succeeded: a refused call leaves it as it was.
    regionMin_ = goals.rowwise().minCoeff();
    regionMax_ = goals.rowwise().maxCoeff();
    hasRegion_ = true;
    return result;
  }

  /// Whether @p goal (m) lies outside the region the model was trained on, the box of the
  /// goals of the last fit() (per coordinate, their minimum to their maximum): a prediction
  /// there is the network's extrapolation, not a fit, and is to be flagged or refused.
  /// @throws invalid_argument for a non-finite goal, or for a model without a trained region
  ///   (never fitted, or loaded: a model file holds the network, not its training data).
  bool extrapolates(const Vec2& goal) const {
    checkAllFinite(goal, "InverseModel::extrapolates", "goal");
    DELTAARRAY_CHECK(hasRegion_,
                     "InverseModel::extrapolates: the model has no trained region "
                     "(it was not fitted here, e.g. loaded from a file); fit it, or "
                     "check goals against the training data's bounds");
    return (goal.array() < regionMin_.array()).any() || (goal.array() > regionMax_.array()).any();
  }

  /// Predicts the field for @p goal (m) into @p vx, @p vy.
  /// @throws invalid_argument on a non-finite goal.
  void predict(const Vec2& goal, Field& vx, Field& vy) {
    checkAllFinite(goal, "InverseModel::predict", "goal");
    std_.transform(goal, input_);
    decode(net_.forward(input_).col(0), vx, vy);
  }

  /// Writes (vx, vy) in the output layout into @p out (kOutputs).
  static void encode(const Field& vx, const Field& vy, Eigen::Ref<Eigen::VectorXd> out) {
    DELTAARRAY_CHECK(out.size() == kOutputs, "InverseModel::encode: out must have "
                                                 << kOutputs << " entries, got " << out.size());
    for (Eigen::Index r = 0; r < Rows; ++r) {
      for (Eigen::Index c = 0; c < Cols; ++c) {
        out[(r * Cols + c) * 2] = vx(r, c);
        out[(r * Cols + c) * 2 + 1] = vy(r, c);
      }
    }
  }
  /// (vx, vy) in the output layout.
  static Eigen::VectorXd encode(const Field& vx, const Field& vy) {
    Eigen::VectorXd out(kOutputs);
    encode(vx, vy, out);
    return out;
  }
  /// Splits a network output (kOutputs) into @p vx, @p vy.
  static void decode(const Eigen::Ref<const Eigen::VectorXd>& v, Field& vx, Field& vy) {
    DELTAARRAY_CHECK(v.size() == kOutputs,
                     "InverseModel::decode: expected " << kOutputs << " values, got " << v.size());
    for (Eigen::Index r = 0; r < Rows; ++r) {
      for (Eigen::Index c = 0; c < Cols; ++c) {
        vx(r, c) = v[(r * Cols + c) * 2];
        vy(r, c) = v[(r * Cols + c) * 2 + 1];
      }
    }
  }

  /// The network.
  Sequential& network() { return net_; }
  /// The network.
  const Sequential& network() const { return net_; }
  /// The input standardiser.
  const Standardizer& standardizer() const { return std_; }
  /// Replaces the input standardiser. @throws invalid_argument unless it has 2 features.
  void setStandardizer(const Standardizer& s) {
    DELTAARRAY_CHECK(s.features() == 2,
                     "InverseModel::setStandardizer: need 2 features, got " << s.features());
    std_ = s;
  }

  /// Writes the model: `deltaarray-inverse-model 1`, `array Rows Cols`, the standardiser
  /// block and the network (io.hpp).
  void save(std::ostream& os) const {
    os << "deltaarray-inverse-model " << kModelFormatVersion << '\n';
    os << "array " << Rows << ' ' << Cols << '\n';
    nn::save(os, std_);
    nn::save(os, net_);
  }
  /// Reads a model written by save().
  /// @throws invalid_argument on a model for another array size, another network shape,
  ///         or malformed / truncated input.
  static InverseModel load(std::istream& is) {
    detail::TokenReader in(is, "InverseModel::load");
    in.expect("deltaarray-inverse-model");
    const long version = in.integer("format version", 1, 1L << 30);
    DELTAARRAY_CHECK(version == kModelFormatVersion,
                     "InverseModel::load: format version " << version << " is not supported");
    in.expect("array");
    const long rows = in.integer("array rows", 1, 1L << 20);
    const long cols = in.integer("array cols", 1, 1L << 20);
    DELTAARRAY_CHECK(rows == Rows && cols == Cols,
                     "InverseModel<" << Rows << ", " << Cols << ">::load: the file holds a model "
                                     << "for a " << rows << " x " << cols << " array");
    Standardizer s = loadStandardizer(is);
    InverseModel m(loadSequential(is));
    m.setStandardizer(s);
    return m;
  }
  /// save() to a file, all or nothing (writeFileAtomically(), core/text_file.hpp).
  /// @throws io_error "InverseModel::saveFile: cannot write PATH: reason" if it cannot be
  ///   written; @p path is then as it was.
  void saveFile(const std::string& path) const {
    deltaarray::writeFileAtomically(
        path, [this](std::ostream& os) { save(os); }, "InverseModel::saveFile");
  }
  /// load() from a file. @throws invalid_argument if it cannot be opened or is malformed.
  static InverseModel loadFile(const std::string& path) {
    std::ifstream is(path);
    DELTAARRAY_CHECK(static_cast<bool>(is), "InverseModel::loadFile: cannot open '" << path << "'");
    return load(is);
  }

 private:
  Sequential net_;
  Standardizer std_;
  Eigen::MatrixXd input_;
  Vec2 regionMin_ = Vec2::Zero();  // box of the training goals (extrapolates())
  Vec2 regionMax_ = Vec2::Zero();
  bool hasRegion_ = false;
};

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE Sequential makeMlp(Eigen::Index inputs, const std::vector<Eigen::Index>& hidden,
                                     Eigen::Index outputs, ActivationKind activation,
                                     std::uint64_t seed) {
  DELTAARRAY_CHECK(inputs >= 1 && outputs >= 1, "makeMlp: inputs and outputs must be >= 1, got "
                                                    << inputs << " and " << outputs);
  Sequential net(flatShape(inputs));
  for (Eigen::Index h : hidden) {
    DELTAARRAY_CHECK(h >= 1, "makeMlp: hidden layer sizes must be >= 1, got " << h);
    net.add<Dense>(h);
    net.add<Activation>(activation);
  }
  net.add<Dense>(outputs);
  net.initialize(seed);
  return net;
}
#endif

}  // namespace deltaarray::nn
