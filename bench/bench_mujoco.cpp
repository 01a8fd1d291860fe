// CPU time per simulated second of the MuJoCo engine, beside the Simbody engine's on the same
// scenes: the paper's plate (nine cells, 0.1 kg) resting on motionless level fingertips, or
// carried by a uniform 2-phase field (50 mm/s, the default ellipse), on an 8x8 and a 16x16
// hex array. Each iteration simulates 1 s (20 ticks of 50 ms) from a fresh reset.
//
//   bench_mujoco --benchmark_counters_tabular=true
//
// The sweep of docs/physics.md: bench_mujoco --benchmark_filter=Sweep
// --benchmark_counters_tabular=true (about 20 s).
//
// Counters: cpu_per_sim_s = CPU seconds per simulated second (the CPU column divided by 1 s),
// sim_x = simulated seconds per CPU second, us_per_step = CPU microseconds per engine step,
// speed_mm_s = the plate's speed along the field over the second (carrying scenes).
#include <benchmark/benchmark.h>

#include "mujoco_support.hpp"

#if DELTAARRAY_HAVE_SIMBODY
#include <deltaarray/simbody/simbody.hpp>
#endif

#include <cmath>
#include <functional>
#include <vector>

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

// Several parts (issue 28): range(0) parts of nine cells each in a 4 x 2 layout on a 16x16
// hex array (0.15 m apart, 45 mm between neighbours), all carried by the uniform 2-phase field
// (every fingertip gaits) for 1 s; they move together, so they do not touch. The goal: a 16x16
// world with 8 parts at >= 10x real time on one core (sim_x >= 10) on the faster engine.
// Measured (2026-12-25, the project's VM, clang -O3): MuJoCo 2.4-2.6x (195-205 us per 0.5 ms
// step; one part: 3.8-4.4x, 114-132 us): 88 % of the time is MuJoCo's own pipeline over the
// 256 fingertips' 768 prescribed slide joints (perf: kinematics, composite inertia,
// factorisation, RNE; our code about 2 %), against 37 us per step for the 8x8 array's 64.
// Simbody, the faster engine here (BM_SimbodyParts16x16 below), 26.6x: met there.
void BM_MujocoParts16x16(benchmark::State& state) {
  using Grid = HexGrid<16, 16>;
  const Grid grid;
  const int parts = static_cast<int>(state.range(0));
  const Uniform<Grid> ctrl = controller(grid, true);
  test::ControllerSource<Uniform<Grid>> source(ctrl);
  World world;
  world.object = test::nineCells(grid);
  world.otherParts.assign(static_cast<std::size_t>(parts - 1), world.object);
  mujoco::Engine engine(world, Grid::kSize, source);
  std::vector<BodyState> starts;
  for (int k = 0; k < parts; ++k) {
    const Vec2 at = grid.bounds().min() + Vec2(0.09 + 0.15 * (k % 4), 0.13 + 0.26 * (k / 4));
    starts.push_back(test::levelStart(world.part(k), source, world.fingertipRadius, at, 0.0));
  }
  const FingertipMotion motion{test::peakSpeed(source, ctrl.period()), ctrl.period()};
  long steps = 0;
  double speed = 0.0;
  for (auto _ : state) {
    engine.reset(starts, motion);
    for (int tick = 1; tick <= kTicks; ++tick)
      while (engine.time() < tick * kTick)
        if (const StepStatus st = engine.step(tick * kTick); !st.ok)
          state.SkipWithError(st.message.c_str());
    steps += engine.steps();
    speed = (engine.body(parts - 1).position - starts.back().position).x() / (kTicks * kTick);
    if (engine.partContacts().contacts > 0) state.SkipWithError("two parts touched");
  }
  report(state, steps, speed);
}
BENCHMARK(BM_MujocoParts16x16)->Arg(1)->Arg(8)->Unit(benchmark::kMillisecond);

// The timestep and impedance sweep of docs/physics.md ("MuJoCo engine"): one iteration runs
// the resting plate (4 s, 8x8, off-centre and turned), the 5 mm drop and 3 s of uniform-field
// carrying with 2 (theta 0 and 2.2), 3 and 4 phases, at timestep range(0) us and impedance
// 10^(-range(1)/10). Counters: drift_um (x-y, 0.5-4 s), normal_N (at 4 s), rebound_mm,
// v2_0, v2_22, v3, v4 (mm/s along the field).
template <typename Partition>
double sweepCarry(const mujoco::EngineOptions& o, double theta) {
  const HexGrid<8, 8> grid;
  using Ctrl = ArrayController<HexGrid<8, 8>, Partition, Ellipse, UniformField>;
  Ctrl ctrl(grid, Partition{}, Ellipse(EllipseParams{}), UniformField::fromAngle(theta, 0.05));
  test::ControllerSource<Ctrl> source(ctrl);
  World w;
  w.object = test::nineCells(grid);
  mujoco::Engine e(w, 64, source, o);
  e.reset(test::levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.0),
          FingertipMotion{test::peakSpeed(source, ctrl.period()), ctrl.period()});
  const test::BareRollout r = test::runTicks(e, 60, kTick);
  if (r.failure) return std::nan("");
  MetricsOptions mo;
  mo.direction = Vec2(std::cos(theta), std::sin(theta));
  return computeMetrics(r.trajectory, mo).averageSpeedAlong;
}

void BM_MujocoSweep(benchmark::State& state) {
  mujoco::EngineOptions o;
  o.timestep = static_cast<double>(state.range(0)) * 1e-6;
  o.impedance = static_cast<double>(state.range(1)) * 1e-4;
  const HexGrid<8, 8> grid;
  World w;
  w.object = test::nineCells(grid);
  const test::FunctionSource still = test::stillSource(grid);
  for (auto _ : state) {
    mujoco::Engine rest(w, 64, still, o);
    rest.reset(test::levelStart(w.object, still, w.fingertipRadius,
                                grid.bounds().center() + Vec2(0.004, -0.003), 0.3),
               FingertipMotion{});
    const test::BareRollout r = test::runTicks(rest, 80, kTick);
    state.counters["drift_um"] =
        1e6 * (r.trajectory.back().position - r.trajectory[10].position).head<2>().norm();
    state.counters["normal_N"] = rest.contacts().normalForce;
    mujoco::Engine drop(w, 64, still, o);
    const BodyState start =
        test::levelStart(w.object, still, w.fingertipRadius, grid.bounds().center(), 0.0, 0.005);
    const double touch = start.position.z() - 0.005;
    drop.reset(start, FingertipMotion{});
    double first = -1.0, rebound = -1.0;
    bool left = false;
    const std::function<void(const mujoco::Engine&)> watch = [&](const mujoco::Engine& en) {
      const int contacts = en.contacts().contacts;
      if (first < 0.0 && contacts > 0) first = en.time();
      if (first >= 0.0 && contacts == 0) left = true;
      if (left && en.time() < first + 0.2)
        rebound = std::max(rebound, en.body().position.z() - touch);
    };
    test::runTicks(drop, 8, kTick, watch);
    state.counters["rebound_mm"] = 1e3 * rebound;
    state.counters["v2_0"] = 1e3 * sweepCarry<TwoPhase>(o, 0.0);
    state.counters["v2_22"] = 1e3 * sweepCarry<TwoPhase>(o, 2.2);
    state.counters["v3"] = 1e3 * sweepCarry<ThreePhase>(o, 0.0);
    state.counters["v4"] = 1e3 * sweepCarry<FourPhase>(o, 0.0);
  }
}
BENCHMARK(BM_MujocoSweep)
    ->Args({200, 1})
    ->Args({300, 1})
    ->Args({500, 1})
    ->Args({700, 1})
    ->Args({1000, 1})
    ->Args({1500, 1})
    ->Args({2000, 1})
    ->Args({500, 10})
    ->Args({500, 100})
    ->Args({500, 1000})
    ->Args({500, 9000})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

#if DELTAARRAY_HAVE_SIMBODY
// The same scenes on the Simbody engine at its defaults (one rollout of 1 s per iteration:
// the start placement and metrics included, a small share).
template <typename Grid>
void BM_SimbodyArray(benchmark::State& state) {
  const Grid grid;
  const bool carry = state.range(0) != 0;
  Uniform<Grid> ctrl = controller(grid, carry);
  World world;
  world.object = test::nineCells(grid);
  simbody::ArraySimulator<Uniform<Grid>> sim(ctrl, world, simbody::EngineOptions{});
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

// BM_MujocoParts16x16's scene (the same layout, field and second) on the Simbody engine at its
// defaults, through the rollout protocol (RolloutRequest::otherStarts): which engine is the
// faster for the issue-28 goal of 8 parts at >= 10x real time. Counter parts_touched: 1 if
// any two parts touched (they must not).
void BM_SimbodyParts16x16(benchmark::State& state) {
  using Grid = HexGrid<16, 16>;
  const Grid grid;
  const int parts = static_cast<int>(state.range(0));
  Uniform<Grid> ctrl = controller(grid, true);
  World world;
  world.object = test::nineCells(grid);
  world.otherParts.assign(static_cast<std::size_t>(parts - 1), world.object);
  simbody::ArraySimulator<Uniform<Grid>> sim(ctrl, world, simbody::EngineOptions{});
  RolloutRequest rq;
  for (int k = 0; k < parts; ++k) {
    ObjectStart s;
    s.position = grid.bounds().min() + Vec2(0.09 + 0.15 * (k % 4), 0.13 + 0.26 * (k / 4));
    (k == 0 ? rq.start : rq.otherStarts.emplace_back()) = s;
  }
  rq.ticks = kTicks;
  long steps = 0;
  double speed = 0.0;
  for (auto _ : state) {
    const RolloutResult r = sim.rollout(rq);
    if (!r.ok()) state.SkipWithError("rollout did not finish");
    steps += r.steps;
    const ObjectTrajectory& last = parts == 1 ? r.trajectory : r.otherTrajectories.back();
    speed = (last.back().position - last.front().position).x() / (kTicks * kTick);
    state.counters["parts_touched"] = r.partContactEvents > 0 ? 1.0 : 0.0;
  }
  report(state, steps, speed);
}
BENCHMARK(BM_SimbodyParts16x16)->Arg(1)->Arg(8)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
