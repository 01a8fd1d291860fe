
// Tests of saving and loading networks and inverse models.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <streambuf>
#include <string>

#include "deltaarray/learning/nn/nn.hpp"

// An address-space cap makes a test that would allocate gigabytes fail fast with
// std::bad_alloc instead. Not under sanitizers: their shadow memory needs the address space.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define DELTAARRAY_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define DELTAARRAY_TEST_SANITIZED 1
#endif
#if defined(__linux__) && !defined(DELTAARRAY_TEST_SANITIZED)
#include <sys/resource.h>
#include <unistd.h>
#define DELTAARRAY_TEST_CAP_MEMORY 1
#endif

namespace {

using namespace deltaarray::nn;
using deltaarray::Rng;

using deltaarray::test::expectInvalid;
using deltaarray::test::thrownMessage;

// While alive, caps the process's address space at its current size plus @p extraBytes (on
// Linux without sanitizers; elsewhere a no-op), so an allocation of more fails with
// std::bad_alloc rather than filling memory.
class AddressSpaceCap {
 public:
  explicit AddressSpaceCap(std::size_t extraBytes) {
#ifdef DELTAARRAY_TEST_CAP_MEMORY
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0;
    if (!(statm >> pages) || getrlimit(RLIMIT_AS, &old_) != 0) return;
    const rlim_t cap =
        static_cast<rlim_t>(pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) + extraBytes);
    if (old_.rlim_cur != RLIM_INFINITY && old_.rlim_cur <= cap) return;
    rlimit capped = old_;
    capped.rlim_cur = cap;
    active_ = setrlimit(RLIMIT_AS, &capped) == 0;
#else
    (void)extraBytes;
#endif
  }
  ~AddressSpaceCap() {
#ifdef DELTAARRAY_TEST_CAP_MEMORY
    if (active_) setrlimit(RLIMIT_AS, &old_);
#endif
  }
  AddressSpaceCap(const AddressSpaceCap&) = delete;
  AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;

 private:
#ifdef DELTAARRAY_TEST_CAP_MEMORY
  rlimit old_{};
  bool active_ = false;
#endif
};

// A stream that cannot seek (like a pipe): the loader cannot learn how much input is left.
class UnseekableBuf : public std::streambuf {
 public:
  explicit UnseekableBuf(std::string text) : text_(std::move(text)) {
    setg(text_.data(), text_.data(), text_.data() + text_.size());
  }

 private:
  std::string text_;
};

constexpr std::size_t kHeadroom = std::size_t{64} << 20;  // 64 MiB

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

// Issue 29: a goal outside the region the model was trained on is flagged, and a model that
// does not know its region (loaded from a file) says so instead of answering.
TEST(ModelIo, GoalsOutsideTheTrainedRegionAreFlagged) {
  auto model = InverseModel<4, 4>::mlp(1);
  Eigen::MatrixXd goals(2, 3);
  goals << 0.00, 0.10, 0.05, 0.02, 0.04, 0.08;
  const Eigen::MatrixXd fields = Eigen::MatrixXd::Zero(InverseModel<4, 4>::kOutputs, 3);
  Adam adam(AdamOptions{1e-3});
  TrainOptions train;
  train.epochs = 1;
  expectInvalid([&] { (void)model.extrapolates(deltaarray::Vec2(0.05, 0.05)); },
                "InverseModel::extrapolates: the model has no trained region");
  // A fit refused for its targets (a NaN) leaves the model without a region.
  Eigen::MatrixXd bad = fields;
  bad(0, 1) = std::nan("");
  EXPECT_THROW(model.fit(goals, bad, adam, train), deltaarray::invalid_argument);
  expectInvalid([&] { (void)model.extrapolates(deltaarray::Vec2(0.05, 0.05)); },
                "InverseModel::extrapolates: the model has no trained region");
  model.fit(goals, fields, adam, train);
  EXPECT_FALSE(model.extrapolates(deltaarray::Vec2(0.05, 0.05)));
  EXPECT_FALSE(model.extrapolates(deltaarray::Vec2(0.10, 0.08)));  // the box's corner
  EXPECT_TRUE(model.extrapolates(deltaarray::Vec2(0.101, 0.05)));
  EXPECT_TRUE(model.extrapolates(deltaarray::Vec2(0.05, 0.019)));
  expectInvalid([&] { (void)model.extrapolates(deltaarray::Vec2(std::nan(""), 0.05)); },
                "InverseModel::extrapolates: goal must be finite");
  std::stringstream file;
  model.save(file);
  const auto back = InverseModel<4, 4>::load(file);
  expectInvalid([&] { (void)back.extrapolates(deltaarray::Vec2(0.05, 0.05)); },
                "loaded from a file");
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

// A 90-byte file declaring a 1000 -> 10^6 dense layer made the loader zero-fill 8 GB before
// it found the parameters missing. The declared count is now checked against the rest of
// the input first, and values are stored only as they are read, so memory stays small.
// (Under the cap, the old loader fails with std::bad_alloc instead of a named error.)
TEST(ModelIo, DeclaredParametersBeyondTheInputAreRejectedBeforeAllocating) {
  const std::string text =
      "deltaarray-nn 1\ninput 1 1 1000\nlayers 1\ndense 1 1 1000 1000000\n"
      "parameters 1001000000\n0.5\nend\n";
  {
    AddressSpaceCap cap(kHeadroom);
    std::istringstream is(text);
    expectInvalid([&] { loadSequential(is); },
                  "loadSequential: 1001000000 parameter values are declared but only 9 "
                  "characters remain");
  }
  {
    AddressSpaceCap cap(kHeadroom);
    UnseekableBuf buf(text);
    std::istream is(&buf);
    expectInvalid([&] { loadSequential(is); }, "parameter 1 must be a finite number, got 'end'");
  }
}

// A layer whose parameter count no memory holds (2^48 values: the old loader threw
// std::bad_alloc), and shapes whose feature count overflows (the old loader accepted them).
TEST(ModelIo, OversizedDeclarationsAreNamedErrors) {
  AddressSpaceCap cap(kHeadroom);
  auto loadText = [](const std::string& t) {
    return [t] {
      std::istringstream in(t);
      loadSequential(in);
    };
  };
  expectInvalid(loadText("deltaarray-nn 1\ninput 1 1 16777216\nlayers 1\n"
                         "dense 1 1 16777216 16777216\nparameters 0\nend\n"),
                "Dense: 16777216 outputs of 16777216 inputs need more than 2147483648");
  expectInvalid(loadText("deltaarray-nn 1\ninput 8388608 8388608 8388608\nlayers 0\n"
                         "parameters 0\nend\n"),
                "loadSequential: input shape 8388608 x 8388608 x 8388608 has more than 16777216 "
                "features");
  expectInvalid(loadText("deltaarray-nn 1\ninput 1 1 1\nlayers 1\n"
                         "transpose_conv 1 1 1 16777216 4096 1\nparameters 0\nend\n"),
                "TransposeConv2d: the output of 16777216 channels, kernel 4096");
  expectInvalid(loadText("deltaarray-nn 1\ninput 1 1 1\nlayers 1\n"
                         "transpose_conv 1 1 1 2 4096 1\nparameters 0\nend\n"),
                "loadSequential: layer 'transpose_conv' outputs 2 x 4096 x 4096, more than "
                "16777216 features");
}

// The standardiser block declared 2^24 features, and the old loader allocated 256 MB for
// them before reading one.
TEST(ModelIo, DeclaredStandardizerBeyondTheInputIsRejectedBeforeAllocating) {
  AddressSpaceCap cap(kHeadroom);
  std::istringstream is("standardizer 16777216\n0\n1\n");
  expectInvalid([&] { loadStandardizer(is); },
                "loadStandardizer: 33554432 standardizer values are declared but only 5 "
                "characters remain");
  UnseekableBuf buf("standardizer 16777216\n0\n1\n");
  std::istream unseekable(&buf);
  expectInvalid([&] { loadStandardizer(unseekable); }, "unexpected end of input");
}

// A model file is written whole or not at all (io::writeFileAtomically): on a full disk
// (/dev/full fails every write with ENOSPC) both savers throw io_error naming the reason, and
// a model that cannot be written over an old file leaves the old file as it was. Before, they
// wrote in place with a bare ofstream.
TEST(ModelIo, SavingToAFullDiskFailsLoudly) {
#ifdef __linux__
  auto model = InverseModel<4, 8>::transposeConv(4);
  for (auto&& save : {std::function<void()>([&] { model.saveFile("/dev/full"); }),
                      std::function<void()>([&] { saveFile("/dev/full", model.network()); })}) {
    try {
      save();
      ADD_FAILURE() << "expected deltaarray::io_error";
    } catch (const deltaarray::io_error& e) {
      EXPECT_NE(std::string(e.what()).find("cannot write /dev/full: "), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos)
          << e.what();
    }
  }
#else
  GTEST_SKIP() << "needs /dev/full";
#endif
}

}  // namespace
