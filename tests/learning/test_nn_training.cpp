// Tests of training: optimisers, standardiser, learning known maps, divergence, determinism,
// and no heap allocation after the first batch.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>

#include "deltaarray/learning/nn/nn.hpp"
#include "test_support.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "test_learning_nn must be compiled with EIGEN_RUNTIME_NO_MALLOC (see CMakeLists.txt)"
#endif

// Counts global operator new calls, to prove that the training loop allocates nothing
// outside Eigen either (Eigen's own allocations are caught by set_is_malloc_allowed).
namespace {
std::atomic<long> gNewCalls{0};
}  // namespace
// GCC flags free() in a replaced operator delete as "mismatched" once it inlines the
// replaced operator new into callers; the pairing here is malloc/free, which is correct.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  ++gNewCalls;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace {

using namespace deltaarray::nn;
using deltaarray::Rng;
using deltaarray::Vec2;

Eigen::MatrixXd uniformGoals(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd g(2, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    g(0, j) = rng.uniform(-0.1, 0.1);
    g(1, j) = rng.uniform(0.0, 0.2);
  }
  return g;
}

// The radial attractor field of the paper (Sec. VI) on an R x C grid of 2 cm spacing, plus a
// smooth nonlinear correction: a known smooth goal -> field map.
template <int R, int C>
Eigen::MatrixXd attractorFields(const Eigen::MatrixXd& goals) {
  using Model = InverseModel<R, C>;
  Eigen::MatrixXd out(Model::kOutputs, goals.cols());
  typename Model::Field vx, vy;
  for (Eigen::Index j = 0; j < goals.cols(); ++j) {
    for (int r = 0; r < R; ++r) {
      for (int c = 0; c < C; ++c) {
        const double x = 0.02 * (c - (C - 1) / 2.0), y = 0.1 + 0.02 * (r - (R - 1) / 2.0);
        vx(r, c) = -10.0 * (x - goals(0, j)) + 0.3 * std::sin(20.0 * goals(1, j));
        vy(r, c) = -10.0 * (y - goals(1, j)) + 0.3 * std::cos(20.0 * goals(0, j));
      }
    }
    out.col(j) = Model::encode(vx, vy);
  }
  return out;
}

double variance(const Eigen::MatrixXd& m) {
  return (m.colwise() - m.rowwise().mean()).squaredNorm() / static_cast<double>(m.size());
}

TEST(Adam, StepsMatchHandComputation) {
  Adam adam(AdamOptions{0.1, 0.9, 0.999, 1e-8});
  Eigen::VectorXd p = Eigen::Vector2d(1.0, -1.0);
  adam.step(p, Eigen::Vector2d(0.5, -2.0));
  // First step: mhat = g, vhat = g^2, so the step is lr * sign(g) (up to eps).
  EXPECT_NEAR(p[0], 1.0 - 0.1, 1e-8);
  EXPECT_NEAR(p[1], -1.0 + 0.1, 1e-8);
  EXPECT_DOUBLE_EQ(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8));
  adam.step(p, Eigen::Vector2d(0.25, 0.0));
  const double m = 0.9 * 0.05 + 0.1 * 0.25, v = 0.999 * 0.00025 + 0.001 * 0.0625;
  const double mh = m / (1 - 0.81), vh = v / (1 - 0.999 * 0.999);
  const double p1 = 1.0 - 0.1 * 0.5 / (0.5 + 1e-8);  // after the first step
  EXPECT_NEAR(p[0], p1 - 0.1 * mh / (std::sqrt(vh) + 1e-8), 1e-14);
  EXPECT_EQ(adam.steps(), 2);
  EXPECT_THROW(adam.step(p, Eigen::Vector3d::Zero()), deltaarray::invalid_argument);
  EXPECT_THROW(Adam(AdamOptions{0.0}), deltaarray::invalid_argument);
  EXPECT_THROW(Adam(AdamOptions{0.1, 1.0}), deltaarray::invalid_argument);
}

TEST(Sgd, PlainAndMomentumSteps) {
  Sgd plain(SgdOptions{0.5, 0.0});
  Eigen::VectorXd p = Eigen::Vector2d(1.0, 2.0);
  plain.step(p, Eigen::Vector2d(2.0, -2.0));
  EXPECT_EQ(p, Eigen::VectorXd(Eigen::Vector2d(0.0, 3.0)));
  Sgd mom(SgdOptions{0.5, 0.5});
  Eigen::VectorXd q = Eigen::VectorXd::Zero(1);
  mom.step(q, Eigen::VectorXd::Ones(1));  // u = -0.5
  mom.step(q, Eigen::VectorXd::Ones(1));  // u = -0.25 - 0.5
  EXPECT_DOUBLE_EQ(q[0], -1.25);
  EXPECT_THROW(Sgd(SgdOptions{0.1, 1.0}), deltaarray::invalid_argument);
}

TEST(Standardizer, ZeroMeanUnitVarianceAndInverse) {
  Eigen::MatrixXd data = uniformGoals(500, 3);
  data.row(1).array() = 7.0;  // a constant feature maps to 0, not NaN
  Standardizer s(2);
  s.fit(data);
  const Eigen::MatrixXd z = s.transform(data);
  EXPECT_NEAR(z.row(0).mean(), 0.0, 1e-14);
  EXPECT_NEAR(z.row(0).squaredNorm() / 500.0, 1.0, 1e-12);
  EXPECT_EQ(z.row(1), Eigen::RowVectorXd::Zero(500));
  Eigen::MatrixXd back(2, 500);
  s.inverseTransform(z, back);
  EXPECT_LT((back - data).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_THROW(s.fit(Eigen::MatrixXd(2, 0)), deltaarray::invalid_argument);
  Eigen::MatrixXd bad = data;
  bad(0, 3) = NAN;
  EXPECT_THROW(s.fit(bad), deltaarray::invalid_argument);
  EXPECT_THROW(s.transform(Eigen::MatrixXd::Zero(3, 2)), deltaarray::invalid_argument);
  EXPECT_THROW(s.set(Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 0.0)),
               deltaarray::invalid_argument);
}

TEST(Training, DenseTanhNetLearnsASmoothFunction) {
  // y = sin(2 x1) cos(x2) on [-1, 1]^2.
  Rng rng(4);
  Eigen::MatrixXd x(2, 400), y(1, 400);
  for (int j = 0; j < 400; ++j) {
    x(0, j) = rng.uniform(-1, 1);
    x(1, j) = rng.uniform(-1, 1);
    y(0, j) = std::sin(2 * x(0, j)) * std::cos(x(1, j));
  }
  Sequential net(flatShape(2));
  net.add<Dense>(24);
  net.add<Activation>(ActivationKind::kTanh);
  net.add<Dense>(24);
  net.add<Activation>(ActivationKind::kTanh);
  net.add<Dense>(1);
  net.initialize(1);
  Adam adam(AdamOptions{0.01});
  TrainOptions o;
  o.epochs = 400;
  o.batchSize = 32;
  const TrainResult r = fit(net, adam, x, y, o);
  EXPECT_EQ(r.status, TrainStatus::kCompleted);
  EXPECT_EQ(r.epochs, 400);
  EXPECT_EQ(r.lossHistory.size(), 400u);
  // The target has variance ~0.2; a working net gets to < 1% of it.
  EXPECT_LT(MeanSquaredError::value(net.forward(x), y), 2e-3);
  EXPECT_LT(r.loss, r.lossHistory.front() * 0.05);
}

TEST(Training, BothInverseModelsLearnAnAttractorField) {
  const Eigen::MatrixXd goals = uniformGoals(1000, 1);
  const Eigen::MatrixXd fields = attractorFields<8, 8>(goals);
  const Eigen::MatrixXd testGoals = uniformGoals(200, 2);
  const Eigen::MatrixXd testFields = attractorFields<8, 8>(testGoals);
  const double v = variance(fields);
  TrainOptions o;
  o.epochs = 150;
  o.batchSize = 32;
  for (int arch = 0; arch < 2; ++arch) {
    auto model = arch == 0 ? InverseModel<8, 8>::mlp(3) : InverseModel<8, 8>::transposeConv(3);
    Adam adam(AdamOptions{0.01});
    const TrainResult r = model.fit(goals, fields, adam, o);
    EXPECT_EQ(r.status, TrainStatus::kCompleted);
    Eigen::MatrixXd pred(128, 200);
    InverseModel<8, 8>::Field vx, vy;
    for (int j = 0; j < 200; ++j) {
      model.predict(Vec2(testGoals.col(j)), vx, vy);
      pred.col(j) = InverseModel<8, 8>::encode(vx, vy);
    }
    const double mse = (pred - testFields).squaredNorm() / static_cast<double>(pred.size());
    EXPECT_LT(mse, 1e-3 * v) << (arch == 0 ? "mlp" : "transpose conv") << " mse " << mse
                             << " variance " << v;
  }
}

TEST(Training, EncodeDecodeRoundTripAndLayout) {
  InverseModel<2, 3>::Field vx, vy;
  vx << 1, 2, 3, 4, 5, 6;
  vy = -vx;
  const Eigen::VectorXd e = InverseModel<2, 3>::encode(vx, vy);
  EXPECT_EQ(e[(1 * 3 + 2) * 2], 6.0);       // row 1, column 2, Vx
  EXPECT_EQ(e[(0 * 3 + 1) * 2 + 1], -2.0);  // row 0, column 1, Vy
  InverseModel<2, 3>::Field ax, ay;
  InverseModel<2, 3>::decode(e, ax, ay);
  EXPECT_EQ(ax, vx);
  EXPECT_EQ(ay, vy);
}

TEST(Training, DivergenceStopsWithAStatus) {
  const Eigen::MatrixXd goals = uniformGoals(64, 5);
  const Eigen::MatrixXd fields = 1e3 * attractorFields<4, 4>(goals);
  Sequential net = makeInverseMlp<4, 4>(1);
  Sgd sgd(SgdOptions{1e3});
  TrainOptions o;
  o.epochs = 50;
  o.batchSize = 16;
  int callbacks = 0;
  const TrainResult r = fit(net, sgd, goals, fields, o, [&](int, double) { ++callbacks; });
  EXPECT_EQ(r.status, TrainStatus::kDiverged);
  EXPECT_LT(r.epochs, 50);
  EXPECT_EQ(callbacks, r.epochs);
  EXPECT_EQ(r.lossHistory.size(), static_cast<std::size_t>(r.epochs));
  EXPECT_TRUE(net.parameters().allFinite());  // restored to the start of the failing epoch
  EXPECT_EQ(std::string(toString(r.status)), "diverged");
}

TEST(Training, TargetLossAndCallbackStop) {
  const Eigen::MatrixXd goals = uniformGoals(100, 6);
  const Eigen::MatrixXd fields = attractorFields<4, 4>(goals);
  Sequential net = makeInverseMlp<4, 4>(2);
  Adam adam(AdamOptions{0.01});
  TrainOptions o;
  o.epochs = 1000;
  o.batchSize = 30;  // 100 = 3 x 30 + 10: a partial last batch
  o.targetLoss = 0.05;
  const TrainResult r = fit(net, adam, goals, fields, o);
  EXPECT_EQ(r.status, TrainStatus::kTargetReached);
  EXPECT_LE(r.loss, 0.05);
  EXPECT_LT(r.epochs, 1000);
  o.targetLoss = 0.0;
  const TrainResult s = fit(net, adam, goals, fields, o, [](int e, double) { return e < 4; });
  EXPECT_EQ(s.status, TrainStatus::kStoppedByCallback);
  EXPECT_EQ(s.epochs, 5);
}

// Ctrl-C (core/interrupt.hpp) during training: the epoch running finishes, no other starts,
// and the training throws instead of returning a half-trained network as a result.
TEST(Training, AnInterruptStopsTrainingWithinOneEpoch) {
  const deltaarray::test::ClearInterruptAtExit clear;
  const Eigen::MatrixXd goals = uniformGoals(20, 6);
  const Eigen::MatrixXd fields = attractorFields<4, 4>(goals);
  Sequential net = makeInverseMlp<4, 4>(2);
  Adam adam(AdamOptions{0.01});
  TrainOptions o;
  o.epochs = 100;
  int callbacks = 0;
  const auto interruptAfterTheFirst = [&](int, double) {
    ++callbacks;
    deltaarray::requestInterrupt();  // as the SIGINT handler does
  };
  try {
    fit(net, adam, goals, fields, o, interruptAfterTheFirst);
    ADD_FAILURE() << "expected interrupted_error";
  } catch (const deltaarray::interrupted_error& e) {
    EXPECT_EQ(std::string(e.what()), "Trainer::run: interrupted (Ctrl-C)");
  }
  EXPECT_EQ(callbacks, 1);
}

TEST(Training, SameSeedGivesBitIdenticalNetworks) {
  const Eigen::MatrixXd goals = uniformGoals(100, 7);
  const Eigen::MatrixXd fields = attractorFields<8, 8>(goals);
  auto train = [&](std::uint64_t seed) {
    auto model = InverseModel<8, 8>::transposeConv(seed);
    Adam adam;
    TrainOptions o;
    o.epochs = 5;
    o.seed = seed;
    model.fit(goals, fields, adam, o);
    return model.network().parameters();
  };
  const Eigen::VectorXd a = train(9);
  EXPECT_EQ(a, train(9));
  EXPECT_NE(a, train(10));
}

TEST(Training, RejectsBadData) {
  Sequential net = makeInverseMlp<4, 4>(1);
  Adam adam;
  TrainOptions o;
  const Eigen::MatrixXd goals = uniformGoals(10, 1);
  const Eigen::MatrixXd fields = attractorFields<4, 4>(goals);
  EXPECT_THROW(fit(net, adam, Eigen::MatrixXd(2, 0), Eigen::MatrixXd(32, 0), o),
               deltaarray::invalid_argument);
  EXPECT_THROW(fit(net, adam, goals, fields.topRows(31), o), deltaarray::invalid_argument);
  EXPECT_THROW(fit(net, adam, goals, fields.leftCols(9), o), deltaarray::invalid_argument);
  Eigen::MatrixXd bad = fields;
  bad(3, 3) = INFINITY;
  EXPECT_THROW(fit(net, adam, goals, bad, o), deltaarray::invalid_argument);
  Eigen::MatrixXd badGoals = goals;
  badGoals(1, 2) = NAN;
  EXPECT_THROW(fit(net, adam, badGoals, fields, o), deltaarray::invalid_argument);
  o.batchSize = 0;
  EXPECT_THROW(fit(net, adam, goals, fields, o), deltaarray::invalid_argument);
  auto model = InverseModel<4, 4>::mlp(1);
  InverseModel<4, 4>::Field vx, vy;
  EXPECT_THROW(model.predict(Vec2(NAN, 0.0), vx, vy), deltaarray::invalid_argument);
  EXPECT_THROW((InverseModel<4, 4>(makeInverseMlp<8, 8>(1))), deltaarray::invalid_argument);
}

// After the first batch, a training epoch (including a partial last batch) and the
// forward / backward passes of both architectures perform no heap allocation at all.
TEST(NoAllocation, TrainingEpochAndPassesAfterTheFirstBatch) {
  const Eigen::MatrixXd goals = uniformGoals(200, 8);  // 200 = 3 x 64 + 8
  const Eigen::MatrixXd fields = attractorFields<8, 8>(goals);
  for (int arch = 0; arch < 2; ++arch) {
    Sequential net = arch == 0 ? makeInverseMlp<8, 8>(1) : makeInverseTransposeConv<8, 8>(1);
    Adam adam;
    TrainOptions o;
    o.batchSize = 64;
    Trainer<Adam> trainer(net, adam, o);
    trainer.checkData(goals, fields);
    trainer.epoch(goals, fields);  // first epoch: buffers and optimiser state are sized
    Eigen::MatrixXd grad(128, 64), single(128, 1);
    const Eigen::MatrixXd x64 = goals.leftCols(64);
    const Eigen::Vector2d x1 = goals.col(0);
    const long before = gNewCalls.load();
    Eigen::internal::set_is_malloc_allowed(false);
    const double loss = trainer.epoch(goals, fields);
    trainer.epoch(goals, fields);
    grad = net.forward(x64);
    net.backward(grad);
    single = net.forward(x1);
    net.backward(single, true);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(gNewCalls.load(), before) << "operator new called in the steady state";
    EXPECT_TRUE(std::isfinite(loss));
  }
  // Prediction through the inverse model wrapper, after one warm-up call.
  auto model = InverseModel<8, 8>::transposeConv(2);
  InverseModel<8, 8>::Field vx, vy;
  model.predict(Vec2(0.01, 0.1), vx, vy);
  const long before = gNewCalls.load();
  Eigen::internal::set_is_malloc_allowed(false);
  model.predict(Vec2(-0.02, 0.15), vx, vy);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNewCalls.load(), before);
  EXPECT_TRUE(vx.allFinite() && vy.allFinite());
}

TEST(NoAllocation, TheGuardIsLive) {
  // Without this, a Release build (NDEBUG) would silently ignore set_is_malloc_allowed.
  Eigen::internal::set_is_malloc_allowed(false);
  bool caught = false;
  try {
    Eigen::MatrixXd m(50, 50);
    m.setZero();
  } catch (const std::logic_error&) {
    caught = true;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(caught);
}

TEST(Training, InverseMlpWithMoreOutputsPerDelta) {
  // Hybrid control's MLP (Sec. VI-B): (Vx, Vy, wall) per delta, else the paper's MLP.
  InverseMlpOptions o;
  o.outputsPerDelta = 3;
  Sequential net = makeInverseMlp<4, 4>(7, o);
  EXPECT_EQ(net.outputShape().size(), 3 * 16);
  EXPECT_EQ((makeInverseMlp<4, 4>(7).outputShape().size()), 2 * 16);
  Sequential byHand(flatShape(2));  // the same layers, initialised from the same seed
  byHand.add<Dense>(10);
  byHand.add<Activation>(ActivationKind::kRelu);
  byHand.add<Dense>(10);
  byHand.add<Activation>(ActivationKind::kRelu);
  byHand.add<Dense>(3 * 16);
  byHand.initialize(7);
  const Eigen::VectorXd x = Vec2(0.3, -1.2);
  EXPECT_EQ(net.predict(x), byHand.predict(x));
  // InverseModel decodes two outputs per delta only.
  EXPECT_THROW((InverseModel<4, 4>::mlp(7, o)), deltaarray::invalid_argument);
  o.outputsPerDelta = 0;
  EXPECT_THROW((makeInverseMlp<4, 4>(7, o)), deltaarray::invalid_argument);
}

}  // namespace

namespace {

// A linear net, inputs -> outputs, no hidden layer.
deltaarray::nn::Sequential linear(Eigen::Index in, Eigen::Index out, std::uint64_t seed) {
  deltaarray::nn::Sequential net(deltaarray::nn::flatShape(in));
  net.add<deltaarray::nn::Dense>(out);
  net.initialize(seed);
  return net;
}

}  // namespace

// The distal teacher on a problem with a known answer: the forward model learns
// outcome = context + command; trained through it, the inverse model must find
// command = goal - context, and the forward model must not change.
TEST(DistalTeacher, FindsTheCommandThroughAFrozenForwardModel) {
  namespace nn = deltaarray::nn;
  deltaarray::Rng rng(3);
  const Eigen::Index n = 256;
  Eigen::MatrixXd cu(4, n), y(2, n), cg(4, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (int r = 0; r < 4; ++r) {
      cu(r, j) = rng.uniform(-1.0, 1.0);
      cg(r, j) = rng.uniform(-1.0, 1.0);
    }
    y.col(j) = cu.col(j).head<2>() + cu.col(j).tail<2>();
  }
  nn::Sequential forward = linear(4, 2, 1);
  nn::Adam fa(nn::AdamOptions{1e-2});
  nn::TrainOptions t;
  t.epochs = 300;
  ASSERT_LT(nn::fit(forward, fa, cu, y, t).loss, 1e-8);
  const Eigen::VectorXd frozen = forward.parameters();

  nn::Sequential inverse = linear(4, 2, 2);
  nn::Adam ia(nn::AdamOptions{1e-2});
  nn::DistalTeacherOptions o;
  o.epochs = 300;
  o.contextRows = 2;
  const nn::TrainResult r = nn::trainThroughForwardModel(inverse, forward, ia, cg, o);
  EXPECT_EQ(r.epochs, 300);
  EXPECT_LT(r.loss, 1e-6);
  EXPECT_EQ(forward.parameters(), frozen);
  Eigen::VectorXd x(4);
  x << 0.3, -0.2, 0.5, 0.1;  // context (0.3, -0.2), goal (0.5, 0.1)
  const Eigen::VectorXd u = inverse.predict(x);
  EXPECT_NEAR(u[0], 0.2, 1e-3);
  EXPECT_NEAR(u[1], 0.3, 1e-3);
}

TEST(DistalTeacher, AnInterruptStopsTrainingBeforeTheNextEpoch) {
  namespace nn = deltaarray::nn;
  const deltaarray::test::ClearInterruptAtExit clear;
  nn::Sequential inverse = linear(4, 2, 1);
  nn::Sequential forward = linear(4, 2, 2);
  const Eigen::VectorXd before = inverse.parameters();
  nn::Adam a;
  nn::DistalTeacherOptions o;
  o.contextRows = 2;
  const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(4, 8);
  deltaarray::requestInterrupt();
  try {
    nn::trainThroughForwardModel(inverse, forward, a, x, o);
    ADD_FAILURE() << "expected interrupted_error";
  } catch (const deltaarray::interrupted_error& e) {
    EXPECT_EQ(std::string(e.what()), "trainThroughForwardModel: interrupted (Ctrl-C)");
  }
  EXPECT_EQ(inverse.parameters(), before);  // no epoch ran
}

TEST(DistalTeacher, ModelsThatDoNotChainAreRefused) {
  namespace nn = deltaarray::nn;
  nn::Sequential inverse = linear(4, 2, 1), forward = linear(3, 2, 2);
  nn::Adam a;
  nn::DistalTeacherOptions o;
  o.contextRows = 2;
  const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(4, 8);
  try {
    nn::trainThroughForwardModel(inverse, forward, a, x, o);
    FAIL() << "expected invalid_argument";
  } catch (const deltaarray::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("do not chain"), std::string::npos) << e.what();
  }
  nn::Sequential forward4 = linear(4, 2, 3);
  Eigen::MatrixXd bad = x;
  bad(0, 0) = NAN;
  EXPECT_THROW(nn::trainThroughForwardModel(inverse, forward4, a, bad, o),
               deltaarray::invalid_argument);
}

TEST(PointInverseModel, LearnsTheCommandThatReachesTheGoalDirectlyAndThroughTheForwardModel) {
  namespace nn = deltaarray::nn;
  // The system: the outcome is the command pulled 30 % of the way back to the context and
  // shifted by 0.1 (an object that stops short of the point it was sent to); the inverse
  // sends it beyond.
  deltaarray::Rng rng(11);
  const Eigen::Index n = 200;
  Eigen::MatrixXd contexts(2, n), commands(2, n), outcomes(2, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    contexts.col(j) << rng.uniform(0.0, 0.3), rng.uniform(0.0, 0.3);
    commands.col(j) << rng.uniform(0.0, 0.3), rng.uniform(0.0, 0.3);
    outcomes.col(j) = 0.7 * commands.col(j) + 0.3 * contexts.col(j) + Eigen::Vector2d(0.1, 0.1);
  }
  nn::PointInverseOptions o;
  o.hidden = {16};
  o.learningRate = 1e-2;
  o.train.epochs = 300;
  o.teacher.epochs = 100;
  o.seed = 5;
  nn::PointInverseModel model(2, o);
  const nn::PointInverseFit fit = model.fit(contexts, commands, outcomes);
  EXPECT_EQ(fit.direct.epochs, 300);
  EXPECT_EQ(fit.forward.epochs, 300);
  EXPECT_EQ(fit.distal.epochs, 100);
  // One standardisation, the outcomes' (about 0.25: the contexts' and commands' are 0.15).
  EXPECT_TRUE(model.scale().mean().isApprox(outcomes.rowwise().mean(), 1e-12));
  const Eigen::Vector2d context(0.1, 0.2), goal(0.3, 0.25);
  const Eigen::Vector2d exact = (goal - 0.3 * context - Eigen::Vector2d(0.1, 0.1)) / 0.7;
  for (bool distal : {false, true}) {
    const Eigen::VectorXd u = model.command(context, goal, distal);
    EXPECT_LT((u - exact).norm(), 0.01) << "distal " << distal << ": " << u.transpose();
  }
  EXPECT_EQ(model.command(context, goal, false), model.command(context, goal, false));
  // Same seed, same models.
  nn::PointInverseModel again(2, o);
  again.fit(contexts, commands, outcomes);
  EXPECT_EQ(again.distal().parameters(), model.distal().parameters());
  EXPECT_THROW(model.fit(contexts, commands, outcomes.leftCols(3)), deltaarray::invalid_argument);
  EXPECT_THROW(model.command(Eigen::Vector3d::Zero(), goal), deltaarray::invalid_argument);
  EXPECT_THROW(model.command(context, Eigen::Vector2d(NAN, 0.0)), deltaarray::invalid_argument);
  EXPECT_THROW(nn::PointInverseModel(0), deltaarray::invalid_argument);
  o.distalLearningRate = -1.0;
  EXPECT_THROW(nn::PointInverseModel(2, o), deltaarray::invalid_argument);
}
