
// Tests of saving and loading networks and inverse models.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cstdio>
#include <sstream>
#include <string>

#include "deltaarray/learning/nn/nn.hpp"

namespace {

using namespace deltaarray::nn;
using deltaarray::Rng;

using deltaarray::test::thrownMessage;

Eigen::MatrixXd randomInputs(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd x(2, n);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    x(i) = rng.normal();
  return x;
}

// Parameters with full 53-bit mantissas, so a round trip that lost a digit would show.
Sequential perturbed(Sequential net, std::uint64_t seed) {
  Rng rng(seed);
  for (Eigen::Index i = 0; i < net.parameterCount(); ++i)
    net.parameters()[i] += rng.normal() / 3.0;
  return net;
}

std::string saved(const Sequential& net) {
  std::ostringstream os;
  save(os, net);
  return os.str();
}

TEST(ModelIo, RoundTripIsBitIdenticalForBothArchitectures) {
  for (int arch = 0; arch < 2; ++arch) {
    Sequential net =
        perturbed(arch == 0 ? makeInverseMlp<8, 8>(1) : makeInverseTransposeConv<8, 8>(1), 2);
    std::istringstream is(saved(net));
    Sequential back = loadSequential(is);
    EXPECT_EQ(back.parameters(), net.parameters());
    ASSERT_EQ(back.layerCount(), net.layerCount());
    for (std::size_t i = 0; i < net.layerCount(); ++i) {
      EXPECT_EQ(std::string(back.layer(i).kind()), net.layer(i).kind());
      EXPECT_EQ(back.layer(i).outputShape(), net.layer(i).outputShape());
    }
    const Eigen::MatrixXd x = randomInputs(64, 3);
    const Eigen::MatrixXd a = net.forward(x);
    EXPECT_EQ(Eigen::MatrixXd(back.forward(x)), a);  // exactly equal, not approximately
    EXPECT_EQ(saved(back), saved(net));
  }
}

TEST(ModelIo, InverseModelFileRoundTrip) {
  auto model = InverseModel<4, 8>::transposeConv(4);
  model.network() = perturbed(model.network(), 5);
  Standardizer s(2);
  s.set(Eigen::Vector2d(0.013, 0.1), Eigen::Vector2d(0.057, 0.0333));
  model.setStandardizer(s);
  const std::string path = ::testing::TempDir() + "deltaarray_inverse_model_test.txt";
  model.saveFile(path);
  auto back = InverseModel<4, 8>::loadFile(path);
  std::remove(path.c_str());
  EXPECT_EQ(back.standardizer().mean(), s.mean());
  EXPECT_EQ(back.standardizer().stddev(), s.stddev());
  InverseModel<4, 8>::Field ax, ay, bx, by;
  model.predict(deltaarray::Vec2(0.02, 0.11), ax, ay);
  back.predict(deltaarray::Vec2(0.02, 0.11), bx, by);
  EXPECT_EQ(ax, bx);
  EXPECT_EQ(ay, by);
}

TEST(ModelIo, WrongShapeIsAClearError) {
  std::ostringstream os;
  InverseModel<4, 4>::mlp(1).save(os);
  std::istringstream is(os.str());
  EXPECT_NE(thrownMessage([&] {
              (InverseModel<8, 8>::load(is));
            }).find("InverseModel<8, 8>::load: the file holds a model for a 4 x 4 array"),
            std::string::npos);
  // A network of the wrong output size behind a matching header.
  std::string text = os.str();
  text.replace(text.find("array 4 4"), 9, "array 8 8");
  std::istringstream is2(text);
  EXPECT_NE(thrownMessage([&] {
              (InverseModel<8, 8>::load(is2));
            }).find("must map 2 inputs to 128 outputs, got 2 -> 32"),
            std::string::npos);
}

TEST(ModelIo, TruncatedFilesAreRejectedAtEveryLength) {
  const std::string text = saved(perturbed(makeInverseTransposeConv<4, 4>(1), 1));
  int rejected = 0;
  for (std::size_t len = 0; len + 1 < text.size(); len += 1 + len / 8) {
    std::istringstream is(text.substr(0, len));
    EXPECT_THROW(loadSequential(is), deltaarray::invalid_argument) << "length " << len;
    ++rejected;
  }
  EXPECT_GT(rejected, 30);
  std::istringstream cut(text.substr(0, text.size() / 2));
  EXPECT_NE(
      thrownMessage([&] { loadSequential(cut); }).find("unexpected end of input (truncated file?)"),
      std::string::npos);
}

TEST(ModelIo, MalformedFilesAreRejected) {
  const std::string good = saved(makeInverseMlp<2, 2>(1));
  auto loadText = [](const std::string& t) {
    std::istringstream is(t);
    return thrownMessage([&] { loadSequential(is); });
  };
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_EQ(loadText(good), "");
  EXPECT_NE(loadText(edit("deltaarray-nn 1", "keras-model 1")).find("expected 'deltaarray-nn'"),
            std::string::npos);
  EXPECT_NE(loadText(edit("deltaarray-nn 1", "deltaarray-nn 2"))
                .find("format version 2 is not supported"),
            std::string::npos);
  EXPECT_NE(loadText(edit("dense 2 1 1 10", "conv3d 2 1 1 10")).find("unknown layer kind 'conv3d'"),
            std::string::npos);
  EXPECT_NE(loadText(edit("dense 10 1 1 8", "dense 11 1 1 8")).find("expects input 11 x 1 x 1"),
            std::string::npos);
  EXPECT_NE(
      loadText(edit("parameters 228", "parameters 227")).find("the layers have 228 parameters"),
      std::string::npos);
  EXPECT_NE(loadText(edit("activation relu", "activation swish")).find("got 'swish'"),
            std::string::npos);
  std::string nanText = good;
  const std::size_t at = nanText.find('\n', nanText.find("parameters")) + 1;
  nanText.replace(at, nanText.find('\n', at) - at, "nan");
  EXPECT_NE(loadText(nanText).find("parameter 0 must be a finite number, got 'nan'"),
            std::string::npos);
  EXPECT_NE(loadText(edit("layers 5", "layers x")).find("layer count must be an integer"),
            std::string::npos);
  EXPECT_NE(
      thrownMessage([] { loadSequentialFile("/nonexistent/dir/model.txt"); }).find("cannot open"),
      std::string::npos);
}

}  // namespace
