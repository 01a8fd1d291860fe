// Kinematics benchmarks: inverse and forward kinematics of a whole array per call (8 x 8 and
// larger), the checked inverse, the Jacobian, and RobotWorkspace's stroke and clamp queries.
// Reports time per call, per-delta cost ("per_delta", s) and deltas per second (items/s).
//
//   build/bench/bench_kinematics --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include <deltaarray/kinematics/kinematics.hpp>

namespace {

using deltaarray::PointMatrix;
using deltaarray::Vec2;
using deltaarray::Vec3;

// Hexagonal rest points, 37.5 mm spacing, in rows of 8.
PointMatrix restPoints(int n) {
  PointMatrix rest(n, 3);
  for (int i = 0; i < n; ++i) {
    const int r = i / 8, c = i % 8;
    rest.row(i) << 0.0375 * (c + 0.5 * (r % 2)), 0.0325 * r, 0.0;
  }
  return rest;
}

// Model (array kinematics) and data (setpoints, commands, statuses) for n deltas, setpoints on
// a 2-phase gait ellipse (d1 10 mm, d2 4 mm) at a fixed time.
template <typename Robot>
class ArrayFixture : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State& state) override {
    const int n = static_cast<int>(state.range(0));
    array_ = std::make_unique<deltaarray::ArrayKinematics<Robot>>(
        deltaarray::ArrayKinematics<Robot>::fromRestPoints(Robot{}, restPoints(n)));
    setpoints_ = restPoints(n);
    for (int i = 0; i < n; ++i) {
      const double psi = 0.7 + deltaarray::kPi * (i % 2);
      setpoints_.row(i) += Vec3(0.010 * std::cos(psi) * std::cos(0.4),
                                0.010 * std::cos(psi) * std::sin(0.4), 0.004 * std::sin(psi))
                               .transpose();
    }
    commands_ = array_->makeJointMatrix();
    tips_ = array_->makePointMatrix();
    status_ = array_->makeStatus();
    if (array_->inverse(setpoints_, commands_, status_) != 0) std::abort();
  }
  void TearDown(const benchmark::State&) override { array_.reset(); }

  void report(benchmark::State& state) const {
    const double n = static_cast<double>(array_->size());
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * array_->size());
    state.counters["per_delta"] = benchmark::Counter(
        n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  }

 protected:
  std::unique_ptr<deltaarray::ArrayKinematics<Robot>> array_;
  PointMatrix setpoints_, commands_, tips_;
  deltaarray::ReachVector status_;
};

BENCHMARK_TEMPLATE_DEFINE_F(ArrayFixture, RotaryInverse, deltaarray::RotaryDelta)
(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(array_->inverse(setpoints_, commands_, status_));
    benchmark::ClobberMemory();
  }
  report(state);
}
BENCHMARK_TEMPLATE_DEFINE_F(ArrayFixture, LinearInverse, deltaarray::LinearDelta)
(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(array_->inverse(setpoints_, commands_, status_));
    benchmark::ClobberMemory();
  }
  report(state);
}
BENCHMARK_TEMPLATE_DEFINE_F(ArrayFixture, RotaryForward, deltaarray::RotaryDelta)
(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(array_->forward(commands_, tips_, status_));
    benchmark::ClobberMemory();
  }
  report(state);
}
BENCHMARK_TEMPLATE_DEFINE_F(ArrayFixture, LinearForward, deltaarray::LinearDelta)
(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(array_->forward(commands_, tips_, status_));
    benchmark::ClobberMemory();
  }
  report(state);
}
BENCHMARK_TEMPLATE_DEFINE_F(ArrayFixture, RotaryInverseChecked, deltaarray::RotaryDelta)
(benchmark::State& state) {
  for (auto _ : state) {
    array_->inverseChecked(setpoints_, commands_);
    benchmark::ClobberMemory();
  }
  report(state);
}
BENCHMARK_TEMPLATE_DEFINE_F(ArrayFixture, LinearInverseChecked, deltaarray::LinearDelta)
(benchmark::State& state) {
  for (auto _ : state) {
    array_->inverseChecked(setpoints_, commands_);
    benchmark::ClobberMemory();
  }
  report(state);
}

BENCHMARK_REGISTER_F(ArrayFixture, RotaryInverse)->Arg(64)->Arg(1024)->Arg(10000);
BENCHMARK_REGISTER_F(ArrayFixture, LinearInverse)->Arg(64)->Arg(1024)->Arg(10000);
BENCHMARK_REGISTER_F(ArrayFixture, RotaryForward)->Arg(64)->Arg(10000);
BENCHMARK_REGISTER_F(ArrayFixture, LinearForward)->Arg(64)->Arg(10000);
BENCHMARK_REGISTER_F(ArrayFixture, RotaryInverseChecked)->Arg(64);
BENCHMARK_REGISTER_F(ArrayFixture, LinearInverseChecked)->Arg(64);

template <typename Robot>
void jacobian(benchmark::State& state) {
  const Robot robot;
  deltaarray::Mat3 jac;
  Vec3 q = robot.homeJoints();
  for (auto _ : state) {
    benchmark::DoNotOptimize(robot.jacobian(q, jac));
    benchmark::DoNotOptimize(jac.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK_TEMPLATE(jacobian, deltaarray::RotaryDelta);
BENCHMARK_TEMPLATE(jacobian, deltaarray::LinearDelta);

// The two Workspace calls ArrayController makes per delta and tick, for 64 deltas: a stroke
// query per delta, and a clamp of a point outside the workspace (the expensive case).
template <typename Robot>
void robotWorkspace(benchmark::State& state) {
  const Robot robot;
  const deltaarray::RobotWorkspace<Robot> ws(robot, 64);
  const bool clampOutside = state.range(0) != 0;
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < 64; ++i) {
      const Vec2 u(std::cos(0.1 * i), std::sin(0.1 * i));
      if (clampOutside) {
        Vec3 p(0.05 * u.x(), 0.05 * u.y(), 0.002);
        ws.clamp(i, p);
        sum += p.x();
      } else {
        sum += ws.maxStroke(i, u);
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 64);
  state.counters["per_delta"] = benchmark::Counter(
      64, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_TEMPLATE(robotWorkspace, deltaarray::RotaryDelta)->ArgName("clamp")->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(robotWorkspace, deltaarray::LinearDelta)->ArgName("clamp")->Arg(0)->Arg(1);

}  // namespace
