// Benchmarks of the learning module: one REPS update (dual solve + weighted ML fit) for
// 5 / 50 / 500 samples in 10 and 100 dimensions, and forward / backward passes of the
// paper's two inverse models (8 x 8 array) per sample and per batch of 64.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "deltaarray/learning/learning.hpp"

namespace {

using deltaarray::CovarianceKind;
using deltaarray::GaussianPolicy;
using deltaarray::Reps;
using deltaarray::RepsOptions;
using deltaarray::Rng;

// Args: {dimension, samples, diagonal}. Each iteration updates a fresh copy of the same
// initial distribution with the same batch, so every iteration does identical work.
void BM_RepsUpdate(benchmark::State& state) {
  const auto dim = static_cast<Eigen::Index>(state.range(0));
  const auto n = static_cast<Eigen::Index>(state.range(1));
  const auto kind = state.range(2) != 0 ? CovarianceKind::kDiagonal : CovarianceKind::kFull;
  const GaussianPolicy init = GaussianPolicy::isotropic(Eigen::VectorXd::Zero(dim), 1.0, kind);
  Rng rng(1);
  const Eigen::MatrixXd samples = init.sample(n, rng);
  const Eigen::VectorXd returns = -samples.colwise().squaredNorm().transpose();
  RepsOptions o;
  o.samplesPerEpoch = static_cast<int>(n);
  for (auto _ : state) {
    Reps reps(init, o, 1);
    benchmark::DoNotOptimize(reps.tell(samples, returns).weighting.eta);
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["updates/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RepsUpdate)
    ->ArgNames({"dim", "samples", "diag"})
    ->ArgsProduct({{10, 100}, {5, 50, 500}, {0, 1}});

// The dual alone (weights, eta, KL) for N returns.
void BM_RepsDual(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  Rng rng(2);
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n; ++i)
    r[i] = rng.normal();
  for (auto _ : state)
    benchmark::DoNotOptimize(deltaarray::repsWeighting(r, 0.5).eta);
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_RepsDual)->ArgName("samples")->Arg(5)->Arg(50)->Arg(500);

deltaarray::nn::Sequential makeNet(int arch) {
  return arch == 0 ? deltaarray::nn::makeInverseMlp<8, 8>(1)
                   : deltaarray::nn::makeInverseTransposeConv<8, 8>(1);
}

// Args: {architecture (0 MLP, 1 transposed conv), batch}. Items are samples.
void BM_Forward(benchmark::State& state) {
  deltaarray::nn::Sequential net = makeNet(static_cast<int>(state.range(0)));
  const auto b = static_cast<Eigen::Index>(state.range(1));
  Rng rng(3);
  Eigen::MatrixXd x(2, b);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    x(i) = rng.normal();
  net.forward(x);  // size the buffers
  for (auto _ : state) {
    auto y = net.forward(x);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * b);
}
BENCHMARK(BM_Forward)->ArgNames({"tc", "batch"})->ArgsProduct({{0, 1}, {1, 64}});

// Forward + MSE gradient + backward (parameter gradients), no optimiser step.
void BM_ForwardBackward(benchmark::State& state) {
  deltaarray::nn::Sequential net = makeNet(static_cast<int>(state.range(0)));
  const auto b = static_cast<Eigen::Index>(state.range(1));
  Rng rng(4);
  Eigen::MatrixXd x(2, b), t(128, b), g(128, b);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    x(i) = rng.normal();
  for (Eigen::Index i = 0; i < t.size(); ++i)
    t(i) = rng.normal();
  net.forward(x);
  for (auto _ : state) {
    const auto y = net.forward(x);
    deltaarray::nn::MeanSquaredError::gradient(y, t, g);
    net.backward(g);
    benchmark::DoNotOptimize(net.gradients().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * b);
}
BENCHMARK(BM_ForwardBackward)->ArgNames({"tc", "batch"})->ArgsProduct({{0, 1}, {1, 64}});

// One epoch of the paper's training set size (1000 samples, batch 32, Adam).
void BM_TrainEpoch(benchmark::State& state) {
  deltaarray::nn::Sequential net = makeNet(static_cast<int>(state.range(0)));
  Rng rng(5);
  Eigen::MatrixXd x(2, 1000), t(128, 1000);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    x(i) = rng.normal();
  for (Eigen::Index i = 0; i < t.size(); ++i)
    t(i) = rng.normal();
  deltaarray::nn::Adam adam;
  deltaarray::nn::TrainOptions o;
  o.batchSize = 32;
  deltaarray::nn::Trainer<deltaarray::nn::Adam> trainer(net, adam, o);
  for (auto _ : state)
    benchmark::DoNotOptimize(trainer.epoch(x, t));
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_TrainEpoch)->ArgName("tc")->Arg(0)->Arg(1);

}  // namespace
