// Benchmarks of the Simbody array simulator: simulated seconds per wall second for the 8x8
// scene (a cuboid of about nine cells, 2-phase gait, radial attractor), the cost of one
// integration step, the object's displacement at each accuracy (convergence), and parallel
// rollouts with one simulator per thread.
//
//   bench_simbody --benchmark_counters_tabular=true
//
// Counters: sim_x = simulated seconds per CPU second of the thread (the "x real time"
// factor on an otherwise idle core), us_per_step = CPU microseconds per integrator step, disp_mm =
// the object's net x-y displacement after the rollout (compare across accuracies for convergence).
#include <benchmark/benchmark.h>

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/simbody/simbody.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace deltaarray;
using Grid = HexGrid<8, 8>;
using Controller = ArrayController<Grid, TwoPhase, Ellipse, RadialAttractor>;

constexpr int kTicks = 200;  // 10 s at the default 50 ms tick

struct Scene {
  Grid grid{Grid::kDefaultSpacing};
  Controller ctrl;
  simbody::ArraySimulator<Controller> sim;
  RolloutRequest request;

  explicit Scene(simbody::SceneOptions opts = {}, std::uint64_t task = 0)
      : ctrl(grid, TwoPhase{}, Ellipse{}, RadialAttractor(goal(grid, task), 2.0, 2.0)),
        sim(ctrl, object(grid), opts) {
    request.start.position = grid.bounds().center() - Vec2(0.05, 0.03);
    request.ticks = kTicks;
  }
  static Vec2 goal(const Grid& g, std::uint64_t task) {
    const double a = 0.7 * static_cast<double>(task);
    return g.bounds().center() + Vec2(0.06 * std::cos(a), 0.04 + 0.02 * std::sin(a));
  }
  static ObjectSpec object(const Grid& g) {
    const double side = std::sqrt(9.0 * g.cellArea());
    return ObjectSpec::cuboid(side, side, 0.01, 0.1);
  }
};

// One rollout of kTicks ticks per iteration with integrator range(0) (IntegratorKind) at
// accuracy 10^(-range(1)/10).
void BM_SimbodyRollout8x8(benchmark::State& state) {
  simbody::SceneOptions opts;
  opts.integrator = static_cast<simbody::IntegratorKind>(state.range(0));
  opts.accuracy = std::pow(10.0, -static_cast<double>(state.range(1)) / 10.0);
  Scene scene(opts);
  long steps = 0;
  double disp = 0.0;
  for (auto _ : state) {
    const RolloutResult r = scene.sim.rollout(scene.request);
    benchmark::DoNotOptimize(r.trajectory.back().position);
    if (!r.ok()) state.SkipWithError("rollout did not finish");
    steps += r.steps;
    disp = (r.trajectory.back().position - r.trajectory.front().position).head<2>().norm();
  }
  const double simSeconds =
      static_cast<double>(state.iterations()) * kTicks * scene.sim.tickLength();
  state.counters["sim_x"] = benchmark::Counter(simSeconds, benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
  state.counters["us_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["disp_mm"] = disp * 1e3;
  state.counters["accuracy"] = opts.accuracy;
  state.SetLabel(simbody::toString(opts.integrator));
}
// Semi-explicit Euler 2 (3) at 1e-1 (the default), 3e-2, 1e-2; RK-Merson (0) at 3e-2 .. 1e-4.
// Rates use CPU time (robust on a shared machine); compare the Time and CPU columns.
BENCHMARK(BM_SimbodyRollout8x8)
    ->Args({3, 10})
    ->Args({3, 15})
    ->Args({3, 20})
    ->Args({0, 15})
    ->Args({0, 20})
    ->Args({0, 25})
    ->Args({0, 30})
    ->Args({0, 40})
    ->Unit(benchmark::kMillisecond);

// Convergence: four 20 s attractor tasks (start, goal) per iteration with integrator
// range(0) at accuracy 10^(-range(1)/10); counters d0_mm..d3_mm are each task's net x-y
// displacement. Compare a row with the row of 10x tighter accuracy (docs/physics.md).
void BM_SimbodyConvergence(benchmark::State& state) {
  simbody::SceneOptions opts;
  opts.integrator = static_cast<simbody::IntegratorKind>(state.range(0));
  opts.accuracy = std::pow(10.0, -static_cast<double>(state.range(1)) / 10.0);
  const Grid grid(Grid::kDefaultSpacing);
  const Vec2 c = grid.bounds().center();
  const Vec2 tasks[4][2] = {{c - Vec2(0.05, 0.03), c + Vec2(0.06, 0.04)},
                            {c + Vec2(0.06, 0.05), c - Vec2(0.05, 0.02)},
                            {c + Vec2(-0.07, 0.06), c + Vec2(0.04, -0.06)},
                            {c + Vec2(0.02, -0.07), c + Vec2(-0.03, 0.07)}};
  double d[4] = {0, 0, 0, 0};
  for (auto _ : state) {
    for (int k = 0; k < 4; ++k) {
      Controller ctrl(grid, TwoPhase{}, Ellipse{}, RadialAttractor(tasks[k][1], 2.0, 2.0));
      simbody::ArraySimulator<Controller> sim(ctrl, Scene::object(grid), opts);
      RolloutRequest rq;
      rq.start.position = tasks[k][0];
      rq.ticks = 400;
      const RolloutResult r = sim.rollout(rq);
      if (!r.ok()) state.SkipWithError("rollout did not finish");
      d[k] = (r.trajectory.back().position - r.trajectory.front().position).head<2>().norm();
    }
  }
  for (int k = 0; k < 4; ++k)
    state.counters["d" + std::to_string(k) + "_mm"] = d[k] * 1e3;
  state.counters["sim_x"] = benchmark::Counter(static_cast<double>(state.iterations()) * 80.0,
                                               benchmark::Counter::kIsRate);
  state.SetLabel(simbody::toString(opts.integrator));
}
BENCHMARK(BM_SimbodyConvergence)
    ->Args({3, 10})
    ->Args({3, 20})
    ->Args({0, 30})
    ->Args({0, 40})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// 8 rollouts (different goals) per iteration on range(0) threads, one simulator per thread.
void BM_SimbodyParallelRollouts(benchmark::State& state) {
  const unsigned threads = static_cast<unsigned>(state.range(0));
  constexpr std::size_t kTasks = 8;
  std::vector<std::unique_ptr<Scene>> scenes;  // one simulator per thread, built once
  for (unsigned t = 0; t < threads; ++t)
    scenes.push_back(std::make_unique<Scene>());
  std::vector<double> finals(kTasks);
  for (auto _ : state) {
    parallelFor(static_cast<long>(kTasks), {threads}, [&](long task, unsigned t) {
      Scene& scene = *scenes[t];
      scene.ctrl.field().setCenter(Scene::goal(scene.grid, static_cast<std::uint64_t>(task)));
      scene.request.ticks = kTicks / 2;
      finals[static_cast<std::size_t>(task)] =
          scene.sim.rollout(scene.request).trajectory.back().position.x();
    });
    benchmark::DoNotOptimize(finals.data());
  }
  state.counters["rollouts_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kTasks), benchmark::Counter::kIsRate);
  state.counters["sim_x"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kTasks) * (kTicks / 2) * 0.05,
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimbodyParallelRollouts)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
