// Benchmarks of the Simbody array simulator: simulated seconds per wall second for the 8x8
// scene (a cuboid of about nine cells, 2-phase gait, radial attractor), the cost of one
// integration step, the object's displacement at each accuracy (convergence), and parallel
// rollouts with one simulator per thread; and the rotation convergence set (BM_SimbodyRotation:
// yaw rate, tilt and per-tick jumps under rigid twist fields at each integrator setting).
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

#include <algorithm>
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

  explicit Scene(simbody::EngineOptions opts = {}, std::uint64_t task = 0)
      : ctrl(grid, TwoPhase{}, Ellipse{}, RadialAttractor(goal(grid, task), 2.0, 2.0)),
        sim(ctrl, world(grid), opts) {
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
  static World world(const Grid& g) {
    World w;
    w.object = object(g);
    return w;
  }
};

// One rollout of kTicks ticks per iteration with integrator range(0) (IntegratorKind) at
// accuracy 10^(-range(1)/10).
void BM_SimbodyRollout8x8(benchmark::State& state) {
  simbody::EngineOptions opts;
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
  simbody::EngineOptions opts;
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
      simbody::ArraySimulator<Controller> sim(ctrl, Scene::world(grid), opts);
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
// SEE2 at 0.5 and 0.32 (with their 10x tighter rows) converge on these moving tasks as well
// as the default does, but fail the resting-object test (BM_SimbodyRestDrift): that, not
// this table, is what keeps the default at 0.1 (docs/physics.md, "Speed").
BENCHMARK(BM_SimbodyConvergence)
    ->Args({3, 3})
    ->Args({3, 13})
    ->Args({3, 5})
    ->Args({3, 15})
    ->Args({3, 10})
    ->Args({3, 20})
    ->Args({0, 30})
    ->Args({0, 40})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Where a step's CPU goes (issue 16): the benchmark scene at the default settings, with the
// controller's setpoints counted; range(0): the fingertips' force limit in N (0: none, the
// default; hybrid_walls uses 20). Counters: steps per rollout, setpoint evaluations (the
// controller ticks the force element asks for: one per distinct time, the scene caches them)
// per step and per simulated second, us_per_step. The rest of the profile (Simbody's own
// realizations, allocations) needs a profiler: docs/physics.md gives the callgrind command.
struct CountingController : Controller {
  using Controller::Controller;
  mutable long evaluations = 0;
  template <typename P, typename V>
  void setpoints(double t, P& positions, V& velocities) const {
    ++evaluations;
    Controller::setpoints(t, positions, velocities);
  }
};

void BM_SimbodyStepProfile(benchmark::State& state) {
  const Grid grid(Grid::kDefaultSpacing);
  CountingController ctrl(grid, TwoPhase{}, Ellipse{},
                          RadialAttractor(Scene::goal(grid, 0), 2.0, 2.0));
  World world = Scene::world(grid);
  if (state.range(0) > 0) world.yield.maxForce = static_cast<double>(state.range(0));
  simbody::ArraySimulator<CountingController> sim(ctrl, world);
  RolloutRequest rq;
  rq.start.position = grid.bounds().center() - Vec2(0.05, 0.03);
  rq.ticks = kTicks;
  long steps = 0, yielded = 0;
  for (auto _ : state) {
    const RolloutResult r = sim.rollout(rq);
    if (!r.ok()) state.SkipWithError("rollout did not finish");
    steps += r.steps;
    yielded += r.yieldedSteps;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["steps"] = static_cast<double>(steps) / it;
  state.counters["evals_per_step"] =
      static_cast<double>(ctrl.evaluations) / static_cast<double>(steps);
  state.counters["evals_per_sim_s"] =
      static_cast<double>(ctrl.evaluations) / (it * kTicks * sim.tickLength());
  state.counters["us_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["sim_x"] =
      benchmark::Counter(it * kTicks * sim.tickLength(), benchmark::Counter::kIsRate);
  state.counters["yielded_steps"] = static_cast<double>(yielded) / it;
}
BENCHMARK(BM_SimbodyStepProfile)->Arg(0)->Arg(20)->Arg(2)->Unit(benchmark::kMillisecond);

// The resting-object test (tests/simbody, SimbodyPhysics.ObjectRestsOnMotionless...) at
// integrator range(0), accuracy range(1) / 100: the 9-cell plate put down on motionless
// level fingertips (yawed 0.3 rad, 5 mm off the centre), 2 s. Counters: drift_um = its x-y
// drift over the last 1.5 s (the test's bound: 100 um at the defaults), yaw_mrad, and
// normal_ratio = the mean total normal force over the last second / m g (bound: 1 +- 0.05).
// A looser accuracy that still converges on moving tasks (BM_SimbodyConvergence) can fail
// here: stick at rest is the hardest part of the regularized friction to integrate.
void BM_SimbodyRestDrift(benchmark::State& state) {
  using Uniform = ArrayController<Grid, TwoPhase, Ellipse, UniformField>;
  const Grid grid(Grid::kDefaultSpacing);
  Uniform ctrl(grid, TwoPhase{}, Ellipse(EllipseParams{0.01, 0.0, 0.5}),
               UniformField(Vec2::Zero()));
  simbody::EngineOptions opts;
  opts.integrator = static_cast<simbody::IntegratorKind>(state.range(0));
  opts.accuracy = static_cast<double>(state.range(1)) / 100.0;
  simbody::ArraySimulator<Uniform> sim(ctrl, Scene::world(grid), opts);
  RolloutRequest rq;
  rq.start.position = grid.bounds().center() + Vec2(0.004, -0.003);
  rq.start.yaw = 0.3;
  rq.ticks = 40;
  double drift = 0.0, yaw = 0.0, normal = 0.0;
  long steps = 0;
  for (auto _ : state) {
    const RolloutResult r = sim.rollout(rq);
    if (!r.ok()) state.SkipWithError("rollout did not finish");
    const ObjectSample& settled = r.trajectory[10];
    const ObjectSample& last = r.trajectory.back();
    drift = (last.position - settled.position).head<2>().norm();
    yaw = std::abs(rollPitchYaw(last.orientation.toRotationMatrix() *
                                settled.orientation.toRotationMatrix().transpose())
                       .z());
    normal = 0.0;
    for (std::size_t k = 20; k < r.trajectory.size(); ++k)
      normal += r.trajectory[k].normalForce;
    normal /= static_cast<double>(r.trajectory.size() - 20) * Scene::object(grid).mass * 9.81;
    steps = r.steps;
  }
  state.counters["drift_um"] = drift * 1e6;
  state.counters["yaw_mrad"] = yaw * 1e3;
  state.counters["normal_ratio"] = normal;
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["accuracy"] = opts.accuracy;
  state.SetLabel(simbody::toString(opts.integrator));
}
BENCHMARK(BM_SimbodyRestDrift)
    ->Args({3, 10})
    ->Args({3, 12})
    ->Args({3, 15})
    ->Args({3, 20})
    ->Args({3, 30})
    ->Args({3, 50})
    ->Args({1, 10})
    ->Args({1, 1})
    ->Args({0, 3})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Rotation convergence (issue 12.8): the 9-cell cuboid under a rigid twist field, one 10 s
// rollout per iteration, for gait Partition on grid G. range(0), the scene:
//   0  rotation: TwistField::rotation(array centre, kOmega), the object starts at the centre;
//   1  combined twist: v = kTwistSpeed along +x plus kOmega, about the object's measured centre
//      (moved to it after every tick, as PoseFeedback does), starting kTwistStart left of it;
//   2, 3  the same with footprint activation (only the deltas under the object run: the
//      setting of the pose controller, examples/translate.cpp);
//   4, 5  scenes 0 and 2 from a perturbed start (kPerturbedStart off the centre, yawed
//      kPerturbedYaw): is an artefact a property of the setting or of one trajectory?
// range(1), the setting: kRotationSettings[range(1)]. Counters: yaw_rate = unwrapped heading
// change / 10 s (rad/s), trans_mm = net x-y displacement, tilt_deg = largest tilt,
// jump_mm = largest per-tick x-y displacement of the centre of mass and t_jump_s its time
// (x-y only: the gait's heave moves z by ~1-2 mm per tick in every setting), kick_mm = largest
// change of that displacement between two ticks (a kick, independent of a steady drift), ok = 1
// when the rollout ended ok (a failed one still reports its counters).
//
// kOmega = 0.3 rad/s: the pose controller's angular-speed cap (PoseFeedback: rotation share
// 0.5 of 0.05 m/s over the footprint circumradius, 74 mm on the hex grid: 0.34 rad/s). A
// fingertip at the footprint's corner then asks for 22 mm/s (stroke 1.8 mm of d1 = 10 mm at
// the 0.5 s period) and one at the array's corner (about 0.2 m from the centre) for 60 mm/s
// (4.8 mm): no stroke saturates anywhere, so every fingertip asks for the same rigid motion;
// and the command turns the object 3 rad in 10 s (measured: 1.9-2.7 rad), never near a turn
// that would make the square footprint look unturned.
constexpr double kOmega = 0.3;             // rad/s
constexpr double kTwistSpeed = 0.02;       // m/s
constexpr double kTwistStart = 0.08;       // m left of the array centre (the combined twist)
constexpr int kRotationTicks = 200;        // 10 s
constexpr double kPerturbedYaw = 0.2;      // rad
const Vec2 kPerturbedStart(0.002, 0.001);  // m

struct RotationSetting {
  simbody::IntegratorKind integrator;
  double accuracy;
  double transitionVelocity;  // m/s
};
constexpr simbody::IntegratorKind kSee2 = simbody::IntegratorKind::kSemiExplicitEuler2;
constexpr simbody::IntegratorKind kMerson = simbody::IntegratorKind::kRungeKuttaMerson;
constexpr RotationSetting kRotationSettings[] = {
    {kSee2, 1e-1, 0.01},     // 0: the default
    {kSee2, 3e-2, 0.01},     // 1
    {kSee2, 1e-2, 0.01},     // 2
    {kMerson, 3e-3, 0.01},   // 3
    {kMerson, 3e-4, 0.01},   // 4: the reference
    {kMerson, 1e-4, 0.01},   // 5: the reference's own scatter
    {kSee2, 1e-1, 0.001},    // 6: friction transition 1 mm/s at the default integrator
    {kMerson, 3e-4, 0.001},  // 7: ... and its reference
    {kSee2, 3e-2, 0.001},    // 8
};
constexpr int kRotationSettingCount =
    static_cast<int>(sizeof(kRotationSettings) / sizeof(kRotationSettings[0]));

template <typename G, typename Partition>
void BM_SimbodyRotation(benchmark::State& state) {
  using Ctrl = ArrayController<G, Partition, Ellipse, TwistField>;
  const int scene = static_cast<int>(state.range(0));
  const RotationSetting& setting = kRotationSettings[state.range(1)];
  simbody::EngineOptions opts;
  opts.integrator = setting.integrator;
  opts.accuracy = setting.accuracy;
  const G grid(G::kDefaultSpacing);
  const Vec2 c = grid.bounds().center();
  const double side = std::sqrt(9.0 * grid.cellArea());
  const ObjectSpec obj = ObjectSpec::cuboid(side, side, 0.01, 0.1);
  World world;
  world.object = obj;
  world.contact.transitionVelocity = setting.transitionVelocity;
  const bool combined = scene == 1 || scene == 3, perturbed = scene >= 4;
  const bool footprint = scene == 2 || scene == 3 || scene == 5;
  double yawRate = 0.0, trans = 0.0, tilt = 0.0, jump = 0.0, tJump = 0.0, kick = 0.0;
  long steps = 0;
  bool ok = true;
  for (auto _ : state) {
    Ctrl ctrl(grid, Partition{}, Ellipse{},
              combined ? TwistField(Vec2(kTwistSpeed, 0.0), kOmega, c - Vec2(kTwistStart, 0.0))
                       : TwistField::rotation(c, kOmega));
    RolloutRequest rq;
    rq.start.position = ctrl.field().center() + (perturbed ? kPerturbedStart : Vec2::Zero());
    rq.start.yaw = perturbed ? kPerturbedYaw : 0.0;
    rq.ticks = kRotationTicks;
    if (footprint) {
      ctrl.setActivation(FootprintActivation(obj));
      ctrl.observeObject(0.0, rq.start.position, rq.start.yaw, true);
    }
    rq.onTick = [&](int, const ObjectSample& s) {
      if (footprint) ctrl.observeObject(s.t, s.position.head<2>(), s.heading());
      if (combined) ctrl.field().setCenter(s.position.head<2>());
    };
    simbody::ArraySimulator<Ctrl> sim(ctrl, world, opts);
    const RolloutResult r = sim.rollout(rq);
    ok = r.ok();
    steps = r.steps;
    const ObjectTrajectory& traj = r.trajectory;
    double yaw = 0.0, prevHeading = traj[0].heading();
    Vec2 prevStep = Vec2::Zero();
    jump = kick = 0.0;
    for (std::size_t i = 1; i < traj.size(); ++i) {
      yaw += std::remainder(traj[i].heading() - prevHeading, kTwoPi);
      prevHeading = traj[i].heading();
      const Vec2 step = (traj[i].position - traj[i - 1].position).template head<2>();
      if (step.norm() > jump) {
        jump = step.norm();
        tJump = traj[i].t;
      }
      if (i > 1) kick = std::max(kick, (step - prevStep).norm());
      prevStep = step;
    }
    yawRate = yaw / (traj.back().t - traj[0].t);
    trans = (traj.back().position - traj[0].position).template head<2>().norm();
    tilt = maxTiltOf(traj);
  }
  state.counters["yaw_rate"] = yawRate;
  state.counters["trans_mm"] = trans * 1e3;
  state.counters["tilt_deg"] = tilt * 180.0 / kPi;
  state.counters["jump_mm"] = jump * 1e3;
  state.counters["t_jump_s"] = tJump;
  state.counters["kick_mm"] = kick * 1e3;
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["ok"] = ok ? 1.0 : 0.0;
  state.SetLabel(std::string(simbody::toString(opts.integrator)) + " " +
                 std::to_string(opts.accuracy) + " vtr " +
                 std::to_string(world.contact.transitionVelocity));
}
void rotationArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"scene", "setting"});
  for (int scene = 0; scene < 6; ++scene)
    for (int setting = 0; setting < kRotationSettingCount; ++setting)
      b->Args({scene, setting});
}
using Hex = HexGrid<8, 8>;
using Square = SquareGrid<8, 8>;
// The whole set is 270 rollouts (about 4 CPU minutes); the ctest smoke run keeps only
// scene 0 at setting 0 (bench/CMakeLists.txt). For the table of docs/physics.md:
//   bench_simbody --benchmark_filter=Rotation --benchmark_counters_tabular=true
BENCHMARK_TEMPLATE(BM_SimbodyRotation, Hex, TwoPhase)
    ->Apply(rotationArgs)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_TEMPLATE(BM_SimbodyRotation, Hex, ThreePhase)
    ->Apply(rotationArgs)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_TEMPLATE(BM_SimbodyRotation, Hex, FourPhase)
    ->Apply(rotationArgs)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_TEMPLATE(BM_SimbodyRotation, Square, TwoPhase)
    ->Apply(rotationArgs)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_TEMPLATE(BM_SimbodyRotation, Square, FourPhase)
    ->Apply(rotationArgs)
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
      static_cast<double>(state.iterations()) * double(kTasks), benchmark::Counter::kIsRate);
  state.counters["sim_x"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * double(kTasks) * (kTicks / 2) * 0.05,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimbodyParallelRollouts)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
