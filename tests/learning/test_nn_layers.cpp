// Tests of the network layers: finite-difference gradients, transposed convolution
// against a direct scatter-add reference and hand-computed cases, shapes and rejections.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "deltaarray/learning/nn/nn.hpp"
#include "test_support.hpp"

namespace {

using namespace deltaarray::nn;
using deltaarray::Rng;
using deltaarray::test::expectInvalid;

Eigen::MatrixXd randomMatrix(Eigen::Index r, Eigen::Index c, Rng& rng, double scale = 1.0) {
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j) {
    for (Eigen::Index i = 0; i < r; ++i)
      m(i, j) = scale * rng.uniform(-1.0, 1.0);
  }
  return m;
}

// A single layer bound to its own parameter storage, for testing it in isolation.
struct Bound {
  std::unique_ptr<Layer> layer;
  Eigen::VectorXd params, grads;
  explicit Bound(std::unique_ptr<Layer> l, std::uint64_t seed) : layer(std::move(l)) {
    params.setZero(layer->parameterCount());
    grads.setZero(layer->parameterCount());
    layer->bind(params.data(), grads.data());
    Rng rng(seed);
    layer->initialize(rng);
    for (Eigen::Index i = 0; i < params.size(); ++i)
      params[i] += 0.3 * rng.uniform(-1, 1);
  }
  Eigen::MatrixXd forward(const Eigen::MatrixXd& x) {
    Eigen::MatrixXd y(layer->outputShape().size(), x.cols());
    layer->forward(x, y);
    return y;
  }
};

// Checks dL/dparams and dL/dinput of L = sum(G .* layer(X)) against central differences.
void checkLayerGradients(std::unique_ptr<Layer> l, Eigen::Index batch, std::uint64_t seed,
                         double inputScale = 1.0, double minAbsInput = 0.0) {
  Rng rng(seed);
  Bound b(std::move(l), seed + 1);
  Eigen::MatrixXd x = randomMatrix(b.layer->inputShape().size(), batch, rng, inputScale);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (std::abs(x(i)) < minAbsInput) x(i) = x(i) < 0 ? -minAbsInput : minAbsInput;
  }
  const Eigen::MatrixXd g = randomMatrix(b.layer->outputShape().size(), batch, rng);
  const Eigen::MatrixXd y = b.forward(x);
  Eigen::MatrixXd gx(x.rows(), x.cols());
  b.layer->backward(x, y, g, gx, true);
  const Eigen::VectorXd analytic = b.grads;
  auto loss = [&](const Eigen::MatrixXd& xx) { return (g.array() * b.forward(xx).array()).sum(); };
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < b.params.size(); ++i) {
    const double keep = b.params[i];
    b.params[i] = keep + h;
    const double up = loss(x);
    b.params[i] = keep - h;
    const double down = loss(x);
    b.params[i] = keep;
    const double fd = (up - down) / (2 * h);
    EXPECT_NEAR(analytic[i], fd, 1e-7 * std::max(1.0, std::abs(fd)))
        << b.layer->kind() << " parameter " << i;
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::MatrixXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    const double fd = (loss(xp) - loss(xm)) / (2 * h);
    EXPECT_NEAR(gx(i), fd, 1e-7 * std::max(1.0, std::abs(fd))) << b.layer->kind() << " input " << i;
  }
  // The analytic gradient is not trivially zero (the check would pass for a no-op).
  EXPECT_GT(gx.norm(), 1e-3);
}

TEST(LayerGradients, Dense) {
  checkLayerGradients(std::make_unique<Dense>(Shape{3, 1, 1}, 4), 5, 1);
  checkLayerGradients(std::make_unique<Dense>(Shape{2, 2, 3}, 3), 2, 2);
}

TEST(LayerGradients, Activations) {
  checkLayerGradients(std::make_unique<Activation>(Shape{6, 1, 1}, ActivationKind::kTanh), 4, 3,
                      2.0);
  // ReLU away from its kink, where the central difference is exact.
  checkLayerGradients(std::make_unique<Activation>(Shape{6, 1, 1}, ActivationKind::kRelu), 4, 4,
                      1.0, 1e-3);
  checkLayerGradients(std::make_unique<Activation>(Shape{2, 2, 2}, ActivationKind::kIdentity), 3,
                      5);
}

TEST(LayerGradients, Reshape) {
  checkLayerGradients(std::make_unique<Reshape>(Shape{12, 1, 1}, Shape{3, 2, 2}), 3, 6);
}

TEST(LayerGradients, TransposeConvPaperKernel) {
  checkLayerGradients(std::make_unique<TransposeConv2d>(Shape{3, 2, 3}, 2, 2, 2), 3, 7);
}

TEST(LayerGradients, TransposeConvOverlappingAndGappedKernels) {
  checkLayerGradients(std::make_unique<TransposeConv2d>(Shape{2, 3, 2}, 3, 3, 2), 2, 8);  // overlap
  checkLayerGradients(std::make_unique<TransposeConv2d>(Shape{2, 2, 2}, 2, 2, 3), 2, 9);  // gaps
  checkLayerGradients(std::make_unique<TransposeConv2d>(Shape{1, 3, 3}, 2, 3, 1), 2, 10);
}

// Reference: the textbook scatter-add, one multiply-add per (pixel, tap, cout, cin), with
// HWC indexing written out independently of the layer.
Eigen::MatrixXd referenceTransposeConv(const TransposeConv2d& l, const Eigen::MatrixXd& x) {
  const Shape in = l.inputShape(), out = l.outputShape();
  const Eigen::Index k = l.kernel(), s = l.stride();
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(out.size(), x.cols());
  for (Eigen::Index n = 0; n < x.cols(); ++n) {
    for (Eigen::Index iy = 0; iy < in.height; ++iy) {
      for (Eigen::Index ix = 0; ix < in.width; ++ix) {
        for (Eigen::Index ky = 0; ky < k; ++ky) {
          for (Eigen::Index kx = 0; kx < k; ++kx) {
            const Eigen::Index oy = iy * s + ky, ox = ix * s + kx;
            for (Eigen::Index co = 0; co < out.channels; ++co) {
              for (Eigen::Index ci = 0; ci < in.channels; ++ci) {
                y((oy * out.width + ox) * out.channels + co, n) +=
                    l.kernel(ky, kx)(co, ci) * x((iy * in.width + ix) * in.channels + ci, n);
              }
            }
          }
        }
      }
    }
    for (Eigen::Index p = 0; p < out.height * out.width; ++p) {
      for (Eigen::Index co = 0; co < out.channels; ++co)
        y(p * out.channels + co, n) += l.bias()[co];
    }
  }
  return y;
}

TEST(TransposeConv, MatchesDirectScatterAddReference) {
  Rng rng(21);
  struct Case {
    Shape in;
    Eigen::Index cout, k, s;
  };
  for (const Case& c :
       {Case{{3, 2, 2}, 2, 2, 2}, Case{{2, 3, 4}, 3, 3, 2}, Case{{1, 2, 3}, 2, 2, 3},
        Case{{4, 1, 1}, 5, 2, 2}, Case{{2, 4, 4}, 2, 3, 1}, Case{{16, 2, 2}, 8, 2, 2}}) {
    Bound b(std::make_unique<TransposeConv2d>(c.in, c.cout, c.k, c.s), 3);
    const Eigen::MatrixXd x = randomMatrix(c.in.size(), 4, rng);
    const Eigen::MatrixXd y = b.forward(x);
    const auto& l = static_cast<const TransposeConv2d&>(*b.layer);
    EXPECT_LT((y - referenceTransposeConv(l, x)).cwiseAbs().maxCoeff(), 1e-14) << c.in;
  }
}

TEST(TransposeConv, HandCheckedTwoByTwoStrideTwo) {
  // 1 channel, input [[1, 2], [3, 4]], kernel [[1, 2], [3, 4]], bias 0.5: every input pixel
  // stamps its own scaled copy of the kernel into its 2 x 2 output block.
  Bound b(std::make_unique<TransposeConv2d>(Shape{1, 2, 2}, 1, 2, 2), 0);
  b.params << 1, 2, 3, 4, 0.5;  // taps (0,0), (0,1), (1,0), (1,1), then bias
  const Eigen::MatrixXd y = b.forward((Eigen::MatrixXd(4, 1) << 1, 2, 3, 4).finished());
  Eigen::Matrix4d expected;
  expected << 1, 2, 2, 4,  //
      3, 4, 6, 8,          //
      3, 6, 4, 8,          //
      9, 12, 12, 16;
  expected.array() += 0.5;
  const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> got(y.data());
  EXPECT_EQ(Eigen::Matrix4d(got), expected);
}

TEST(TransposeConv, HandCheckedOverlapAndChannels) {
  // Stride 1, kernel of ones: overlapping footprints add up.
  Bound a(std::make_unique<TransposeConv2d>(Shape{1, 1, 2}, 1, 2, 1), 0);
  a.params << 1, 1, 1, 1, 0;
  const Eigen::MatrixXd ya = a.forward((Eigen::MatrixXd(2, 1) << 1, 1).finished());
  EXPECT_EQ(ya, (Eigen::MatrixXd(6, 1) << 1, 2, 1, 1, 2, 1).finished());
  // Two input channels (a, b) = (2, -1), one output channel, 1 x 1 input, 2 x 2 kernel:
  // out(ky, kx) = K(ky,kx)[0] a + K(ky,kx)[1] b. Layout: rows are taps, columns channels.
  Bound c(std::make_unique<TransposeConv2d>(Shape{2, 1, 1}, 1, 2, 2), 0);
  c.params << 1, 2, 3, 4, /* channel 1: */ 10, 20, 30, 40, /* bias */ 0;
  const Eigen::MatrixXd yc = c.forward((Eigen::MatrixXd(2, 1) << 2, -1).finished());
  EXPECT_EQ(yc, (Eigen::MatrixXd(4, 1) << 2 - 10, 4 - 20, 6 - 30, 8 - 40).finished());
  // Two output channels interleave (HWC): pixel p, channel co at p * 2 + co.
  Bound d(std::make_unique<TransposeConv2d>(Shape{1, 1, 1}, 2, 1, 1), 0);
  d.params << 3, -5, 0.25, 0.75;
  EXPECT_EQ(d.forward((Eigen::MatrixXd(1, 1) << 2).finished()),
            (Eigen::MatrixXd(2, 1) << 6.25, -9.25).finished());
}

TEST(TransposeConv, OutputShape) {
  EXPECT_EQ(TransposeConv2d(Shape{16, 2, 2}, 8, 2, 2).outputShape(), (Shape{8, 4, 4}));
  EXPECT_EQ(TransposeConv2d(Shape{1, 3, 5}, 2, 3, 2).outputShape(), (Shape{2, 7, 11}));
  EXPECT_EQ(TransposeConv2d(Shape{1, 3, 5}, 2, 3, 2).parameterCount(), 9 * 2 * 1 + 2);
}

TEST(Activation, Values) {
  Bound r(std::make_unique<Activation>(Shape{3, 1, 1}, ActivationKind::kRelu), 0);
  EXPECT_EQ(r.forward(Eigen::Vector3d(-1.0, 0.0, 2.5)),
            Eigen::MatrixXd(Eigen::Vector3d(0.0, 0.0, 2.5)));
  Bound t(std::make_unique<Activation>(Shape{1, 1, 1}, ActivationKind::kTanh), 0);
  EXPECT_DOUBLE_EQ(t.forward((Eigen::MatrixXd(1, 1) << 0.3).finished())(0), std::tanh(0.3));
  EXPECT_EQ(activationFromName("tanh"), ActivationKind::kTanh);
  EXPECT_THROW(activationFromName("sigmoid"), deltaarray::invalid_argument);
}

// Whole-network gradients of L = MSE(net(X), T) against central differences.
void checkNetworkGradients(Sequential net, std::uint64_t seed) {
  Rng rng(seed);
  const Eigen::MatrixXd x = randomMatrix(net.inputShape().size(), 3, rng, 1.5);
  const Eigen::MatrixXd t = randomMatrix(net.outputShape().size(), 3, rng);
  // Perturb the (zero) biases so every unit sees a generic input.
  for (Eigen::Index i = 0; i < net.parameterCount(); ++i)
    net.parameters()[i] += 0.1 * rng.uniform(-1, 1);
  Eigen::MatrixXd g(t.rows(), t.cols());
  MeanSquaredError::gradient(net.forward(x), t, g);
  net.backward(g, true);
  const Eigen::VectorXd analytic = net.gradients();
  const Eigen::MatrixXd gx = net.inputGradient();
  auto loss = [&](const Eigen::MatrixXd& xx) {
    return MeanSquaredError::value(net.forward(xx), t);
  };
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < net.parameterCount(); i += 7) {
    const double keep = net.parameters()[i];
    net.parameters()[i] = keep + h;
    const double up = loss(x);
    net.parameters()[i] = keep - h;
    const double down = loss(x);
    net.parameters()[i] = keep;
    const double fd = (up - down) / (2 * h);
    EXPECT_NEAR(analytic[i], fd, 1e-6 * std::max(1e-2, std::abs(fd))) << "parameter " << i;
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::MatrixXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    const double fd = (loss(xp) - loss(xm)) / (2 * h);
    EXPECT_NEAR(gx(i), fd, 1e-6 * std::max(1e-2, std::abs(fd))) << "input " << i;
  }
}

TEST(NetworkGradients, PaperMlp) {
  InverseMlpOptions o;
  o.activation = ActivationKind::kTanh;
  checkNetworkGradients(makeInverseMlp<4, 4>(1, o), 2);
}

TEST(NetworkGradients, PaperTransposeConvNet) {
  InverseTransposeConvOptions o;
  o.activation = ActivationKind::kTanh;
  o.denseChannels = 4;
  o.hiddenChannels = 3;
  checkNetworkGradients(makeInverseTransposeConv<8, 4>(3, o), 4);
}

TEST(MeanSquaredError, ValueAndGradient) {
  const Eigen::MatrixXd y = (Eigen::MatrixXd(2, 2) << 1, 2, 3, 4).finished();
  const Eigen::MatrixXd t = (Eigen::MatrixXd(2, 2) << 0, 2, 5, 4).finished();
  EXPECT_DOUBLE_EQ(MeanSquaredError::value(y, t), (1.0 + 4.0) / 4.0);
  Eigen::MatrixXd g(2, 2);
  MeanSquaredError::gradient(y, t, g);
  EXPECT_EQ(g, (Eigen::MatrixXd(2, 2) << 0.5, 0, -1, 0).finished());
  EXPECT_THROW(MeanSquaredError::value(y, Eigen::MatrixXd::Zero(2, 3)),
               deltaarray::invalid_argument);
}

TEST(Builders, ShapesFollowTheArraySize) {
  const Sequential mlp = makeInverseMlp<8, 8>(1);
  EXPECT_EQ(mlp.inputShape().size(), 2);
  EXPECT_EQ(mlp.outputShape().size(), 128);
  // 2*10+10, 10*10+10, 10*128+128
  EXPECT_EQ(mlp.parameterCount(), 30 + 110 + 1408);
  EXPECT_EQ((makeInverseMlp<16, 16>(1).outputShape().size()), 512);
  EXPECT_EQ((makeInverseMlp<5, 7>(1).outputShape().size()), 70);
  const Sequential tc = makeInverseTransposeConv<16, 16>(1);
  EXPECT_EQ(tc.outputShape(), (Shape{2, 16, 16}));
  EXPECT_EQ(tc.layer(2).outputShape(), (Shape{16, 4, 4}));
  EXPECT_EQ((makeInverseTransposeConv<8, 12>(1).outputShape()), (Shape{2, 8, 12}));
  EXPECT_EQ(std::string(tc.layer(3).kind()), "transpose_conv");
  // Seeded initialisation: same seed, same weights; other seed, other weights.
  EXPECT_EQ((makeInverseTransposeConv<8, 8>(5).parameters()),
            (makeInverseTransposeConv<8, 8>(5).parameters()));
  EXPECT_NE((makeInverseMlp<8, 8>(5).parameters()), (makeInverseMlp<8, 8>(6).parameters()));
}

TEST(Sequential, CopiesAreDeepAndIndependent) {
  Sequential a = makeInverseMlp<4, 4>(1);
  Sequential b = a;
  const Eigen::Vector2d x(0.3, -0.7);
  EXPECT_EQ(a.predict(x), b.predict(x));
  b.parameters()[0] += 1.0;
  EXPECT_NE(a.predict(x), b.predict(x));
  Sequential c = std::move(b);
  EXPECT_EQ(c.parameters()[0], a.parameters()[0] + 1.0);
  EXPECT_NE(a.predict(x), c.predict(x));
}

TEST(Layers, RejectBadConfigurationAndInput) {
  EXPECT_THROW(Dense(Shape{2, 1, 1}, 0), deltaarray::invalid_argument);
  EXPECT_THROW(Dense(Shape{0, 1, 1}, 3), deltaarray::invalid_argument);
  EXPECT_THROW(TransposeConv2d(Shape{1, 2, 2}, 1, 0, 2), deltaarray::invalid_argument);
  EXPECT_THROW(TransposeConv2d(Shape{1, 2, 2}, 1, 2, 0), deltaarray::invalid_argument);
  EXPECT_THROW(Reshape(Shape{4, 1, 1}, Shape{1, 2, 3}), deltaarray::invalid_argument);
  Sequential net(flatShape(2));
  net.add<Dense>(4);
  EXPECT_THROW(net.add(std::make_unique<Dense>(flatShape(3), 2)), deltaarray::invalid_argument);
  EXPECT_THROW(net.add(std::unique_ptr<Layer>()), deltaarray::invalid_argument);
  EXPECT_THROW(net.backward(Eigen::MatrixXd::Zero(4, 1)), deltaarray::invalid_argument);
  EXPECT_THROW(net.forward(Eigen::MatrixXd::Zero(3, 2)), deltaarray::invalid_argument);
  EXPECT_THROW(net.forward(Eigen::MatrixXd::Zero(2, 0)), deltaarray::invalid_argument);
  net.forward(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_THROW(net.backward(Eigen::MatrixXd::Zero(4, 3)), deltaarray::invalid_argument);
  EXPECT_THROW(net.setParameters(Eigen::VectorXd::Zero(3)), deltaarray::invalid_argument);
  EXPECT_THROW(net.setParameters(Eigen::VectorXd::Constant(12, NAN)), deltaarray::invalid_argument);
  EXPECT_THROW(net.layer(1), deltaarray::invalid_argument);
}

// Extents each under the file format's 2^24 cap multiply past 2^63 (signed overflow). The
// products are now formed without overflow, and such shapes and layers are rejected by name.
TEST(Layers, SizeProductsThatOverflowAreRejected) {
  const Eigen::Index e = Eigen::Index{1} << 23;
  const Eigen::Index k16 = Eigen::Index{1} << 16;
  EXPECT_FALSE((Shape{e, e, e}.valid()));         // 2^69 features
  EXPECT_FALSE((Shape{2, k16, k16}.valid()));     // 2^33 > kMaxShapeSize
  EXPECT_TRUE((Shape{1, k16, k16 / 2}.valid()));  // 2^31 = kMaxShapeSize
  expectInvalid([&] { (void)Dense(Shape{e, e, e}, 1); }, "Dense: input shape must be valid");
  expectInvalid([&] { (void)Sequential(Shape{e, e, e}); }, "Sequential: input shape must be valid");
  expectInvalid(
      [&] {
        (void)Activation(Shape{e, e, e}, ActivationKind::kRelu);
      },
      "Activation: shape must be valid");
  // 2^24 outputs of 2^24 inputs: 2^48 parameters (a 2 PB vector once added to a network).
  expectInvalid([] { (void)Dense(flatShape(Eigen::Index{1} << 24), Eigen::Index{1} << 24); },
                "Dense: 16777216 outputs of 16777216 inputs need more than 2147483648 parameters");
  // k^2 Cout Cin = 2^36 parameters.
  expectInvalid(
      [] {
        (void)TransposeConv2d(Shape{1 << 12, 1, 1}, 1 << 12, 64, 1);
      },
      "need more than 2147483648 parameters");
  // An output of (2^15 - 1) 2^20 + 2 rows.
  expectInvalid(
      [] {
        (void)TransposeConv2d(Shape{1, 1 << 15, 1 << 15}, 1, 2, 1 << 20);
      },
      "has more than 2147483648 features");
  // Large but representable layers stay accepted.
  EXPECT_EQ(Dense(flatShape(1 << 15), 1 << 15).parameterCount(),
            (Eigen::Index{1} << 30) + (1 << 15));
  EXPECT_EQ(TransposeConv2d(Shape{4, 8, 8}, 2, 3, 2).outputShape(), (Shape{2, 17, 17}));
}

}  // namespace
