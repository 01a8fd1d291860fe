// CPU time per simulated second of the MuJoCo engine, beside the Simbody engine's on the same
// scenes: the paper's plate (nine cells, 0.1 kg) resting on motionless level fingertips, or
// carried by a uniform 2-phase field (50 mm/s, the default ellipse), on an 8x8 and a 16x16
// hex array. Each iteration simulates 1 s (20 ticks of 50 ms) from a fresh reset.
//
//   bench_mujoco --benchmark_counters_tabular=true
//
// Counters: cpu_per_sim_s = CPU seconds per simulated second (the CPU column divided by 1 s),
// sim_x = simulated seconds per CPU second, us_per_step = CPU microseconds per engine step,
// speed_mm_s = the plate's speed along the field over the second (carrying scenes).
#include <benchmark/benchmark.h>

#include "mujoco_support.hpp"

#if DELTAARRAY_BENCH_WITH_SIMBODY
#include <deltaarray/simbody/simbody.hpp>
#endif

#include <cmath>

namespace {

using namespace deltaarray;
constexpr int kTicks = 20;  // 1 s
constexpr double kTick = 0.05;

template <typename Grid>
using Uniform = ArrayController<Grid, TwoPhase, Ellipse, UniformField>;

// The field's speed: 0 holds every fingertip still at its rest height (no stroke).
template <typename Grid>
Uniform<Grid> controller(const Grid& grid, bool carry) {
  return Uniform<Grid>(grid, TwoPhase{},
                       Ellipse(carry ? EllipseParams{} : EllipseParams{0.01, 0.0, 0.5}),
                       UniformField::fromAngle(0.0, carry ? 0.05 : 0.0));
}

void report(benchmark::State& state, long steps, double speed) {
  const double simSeconds = static_cast<double>(state.iterations()) * kTicks * kTick;
  state.counters["sim_x"] = benchmark::Counter(simSeconds, benchmark::Counter::kIsRate);
  state.counters["cpu_per_sim_s"] =
      benchmark::Counter(simSeconds, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["us_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["speed_mm_s"] = speed * 1e3;
}

// range(0): 1 carrying, 0 resting.
template <typename Grid>
void BM_MujocoArray(benchmark::State& state) {
  const Grid grid;
  const bool carry = state.range(0) != 0;
  const Uniform<Grid> ctrl = controller(grid, carry);
  test::ControllerSource<Uniform<Grid>> source(ctrl);
  World world;
  world.object = test::nineCells(grid);
  mujoco::Engine engine(world, Grid::kSize, source);
  const BodyState start =
      test::levelStart(world.object, source, world.fingertipRadius, grid.bounds().center(), 0.0);
  const FingertipMotion motion{test::peakSpeed(source, ctrl.period()), ctrl.period()};
  long steps = 0;
  double speed = 0.0;
  for (auto _ : state) {
    engine.reset(start, motion);
    const test::BareRollout r = test::runTicks(engine, kTicks, kTick);
    if (r.failure) state.SkipWithError(r.failure->c_str());
    steps += r.steps;
    speed = (r.trajectory.back().position - start.position).x() / (kTicks * kTick);
    benchmark::DoNotOptimize(r.trajectory.back().position);
  }
  report(state, steps, speed);
}
BENCHMARK_TEMPLATE(BM_MujocoArray, HexGrid<8, 8>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_MujocoArray, HexGrid<16, 16>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

#if DELTAARRAY_BENCH_WITH_SIMBODY
// The same scenes on the Simbody engine at its defaults (one rollout of 1 s per iteration:
// the start placement and metrics included, a small share).
template <typename Grid>
void BM_SimbodyArray(benchmark::State& state) {
  const Grid grid;
  const bool carry = state.range(0) != 0;
  Uniform<Grid> ctrl = controller(grid, carry);
  simbody::ArraySimulator<Uniform<Grid>> sim(ctrl, test::nineCells(grid));
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = kTicks;
  long steps = 0;
  double speed = 0.0;
  for (auto _ : state) {
    const RolloutResult r = sim.rollout(rq);
    if (!r.ok()) state.SkipWithError("rollout did not finish");
    steps += r.steps;
    speed = (r.trajectory.back().position - r.trajectory.front().position).x() / (kTicks * kTick);
    benchmark::DoNotOptimize(r.trajectory.back().position);
  }
  report(state, steps, speed);
}
BENCHMARK_TEMPLATE(BM_SimbodyArray, HexGrid<8, 8>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_SimbodyArray, HexGrid<16, 16>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
