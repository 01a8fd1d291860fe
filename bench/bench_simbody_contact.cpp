// The cost of the fingertip contact by object shape (issue 27's goal: the star, 10 vertices and
// not convex, within 2x the cuboid's time per step): the Simbody engine's per-step contact
// evaluation (simbody::Engine::contactSummary, i.e. FingertipContactForce::summarize: the
// fingertip source, the broad phase, sphereObjectContact and the Hunt-Crossley force of
// each fingertip) for the 8x8 hex array under the 9-cell cuboid and under the benchmark
// star, over the states of a gait; and the whole Simbody step for both.
//
//   bench_simbody_contact --benchmark_repetitions=5 --benchmark_counters_tabular=true
//
// BM_ContactEvaluation: each shape's own 3 s rollout (2-phase gait, uniform field along +x
// across the array's centre) is recorded once, at every tick (61 states: the object's pose and
// velocity, the 64 fingertips' setpoints), then each iteration evaluates the contact of all
// 61 states for the cuboid and for the star, interleaved, timed by the thread's CPU clock
// (robust on a shared machine; the iteration time is their sum). Counters (CPU ns):
// cuboid_ns_step / star_ns_step = one step's contact evaluation of all 64 fingertips, and
// ratio_step = star / cuboid, the goal's number; cuboid_ns_query / star_ns_query = one
// narrow-phase query (sphereObjectContact alone, over the body-frame centres that pass the
// engine's broad phase) and ratio_query; cuboid_queries / star_queries = such centres per
// step, cuboid_contacts / star_contacts = touching ones per step.
//
// BM_SimbodyShapeStep/0 (cuboid), /1 (star): the whole 3 s rollout, us_per_step as
// bench_simbody's BM_SimbodyStepProfile.
#include <benchmark/benchmark.h>

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/simbody/simbody.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <time.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

namespace {

using namespace deltaarray;
using Grid = HexGrid<8, 8>;
using Controller = ArrayController<Grid, TwoPhase, Ellipse, UniformField>;

constexpr int kTicks = 60;  // 3 s at the default 50 ms tick

const Grid& grid() {
  static const Grid g(Grid::kDefaultSpacing);
  return g;
}

// The uniform-field gait of tests/simbody/test_simbody_polygon.cpp (+x at 30 mm/s), which
// carries the star (under bench_simbody's radial-attractor scene it tips over): 3 s from
// 45 mm left of the centre, across it.
Controller sceneController() {
  ControllerOptions o;
  o.restHeight = 0.002;
  return Controller(grid(), TwoPhase{}, Ellipse(EllipseParams{0.008, 0.004, 0.5}),
                    UniformField::fromAngle(0.0, 0.03), o);
}

RolloutRequest sceneRequest() {
  RolloutRequest rq;
  rq.start.position = grid().bounds().center() - Vec2(0.045, 0.0);
  rq.ticks = kTicks;
  return rq;
}

// 0: the 9-cell cuboid (bench_simbody's plate); 1: the benchmark star (the same area).
ObjectSpec sceneObject(int shape) {
  if (shape == 1) return ObjectSpec::shaped(benchmarkShape("star"));
  const double side = std::sqrt(9.0 * grid().cellArea());
  return ObjectSpec::cuboid(side, side, 0.01, 0.1);
}

// Fingertips replayed from recorded setpoints: state k (at t = k tick) gets recording k.
class Replay : public FingertipSource {
 public:
  Replay(std::vector<PointMatrix> P, std::vector<PointMatrix> V, double tick)
      : P_(std::move(P)), V_(std::move(V)), tick_(tick) {}
  int fingertipCount() const override { return static_cast<int>(P_.front().rows()); }
  void fingertips(double t, PointMatrix& P, PointMatrix& V) const override {
    // Asked only at the recorded samples' times (.at: anything else is a bug here).
    const auto k = static_cast<std::size_t>(std::lround(t / tick_));
    P = P_.at(k);
    V = V_.at(k);
  }

 private:
  std::vector<PointMatrix> P_, V_;
  double tick_;
};

double threadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

// One shape's recorded gait, an engine over it, its states realized to Velocity stage, and
// the body-frame centres its broad phase passes (for the narrow-phase query loop).
struct Recording {
  World world;
  std::unique_ptr<Replay> source;
  std::unique_ptr<simbody::Engine> engine;
  std::vector<SimTK::State> states;
  std::vector<Vec3> queries;  // body frame, m
  long contacts = 0;          // touching fingertips over all states

  explicit Recording(int shape) {
    world.object = sceneObject(shape);
    Controller ctrl = sceneController();
    simbody::ArraySimulator<Controller> sim(ctrl, world);
    const RolloutResult r = sim.rollout(sceneRequest());
    DELTAARRAY_CHECK(r.ok(), "bench_simbody_contact: the recording rollout failed: " << r.message);
    const int n = grid().size();
    std::vector<PointMatrix> P, V;
    for (const ObjectSample& s : r.trajectory) {
      PointMatrix p(n, 3), v(n, 3);
      ctrl.setpoints(s.t, p, v);
      P.push_back(p);
      V.push_back(v);
    }
    source = std::make_unique<Replay>(P, V, world.tickLength);
    engine = std::make_unique<simbody::Engine>(world, n, *source, simbody::EngineOptions{});
    // The force element's broad phase (FingertipContactForce's bound).
    const double bound = world.object.boundingSphereRadius() + world.fingertipRadius;
    for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
      const ObjectSample& s = r.trajectory[k];
      BodyState b;
      b.position = s.position;
      b.orientation = s.orientation;
      b.linearVelocity = s.linearVelocity;
      b.angularVelocity = s.angularVelocity;
      SimTK::State state = engine->makeState(b);
      state.setTime(s.t);
      contacts += engine->contactSummary(state).contacts;  // realizes it
      states.push_back(state);
      const Mat3 R = s.orientation.toRotationMatrix();
      for (int i = 0; i < n; ++i) {
        const Vec3 rel = P[k].row(i).transpose() - s.position;
        if (rel.squaredNorm() < bound * bound) queries.push_back(R.transpose() * rel);
      }
    }
  }

  // CPU ns of one pass of the engine's contact evaluation over every state.
  double stepPass() const {
    const double t0 = threadCpuNs();
    for (const SimTK::State& s : states)
      benchmark::DoNotOptimize(engine->contactSummary(s).force);
    return threadCpuNs() - t0;
  }
  // CPU ns of one pass of the narrow phase over every centre past the broad phase.
  double queryPass() const {
    const double t0 = threadCpuNs();
    for (const Vec3& c : queries)
      benchmark::DoNotOptimize(sphereObjectContact(world.object, c, world.fingertipRadius).depth);
    return threadCpuNs() - t0;
  }
};

void BM_ContactEvaluation(benchmark::State& state) {
  static const Recording cuboid(0), star(1);
  double cuboidStep = 0.0, starStep = 0.0, cuboidQuery = 0.0, starQuery = 0.0;
  for (auto _ : state) {
    const double a = cuboid.stepPass(), b = star.stepPass();
    const double c = cuboid.queryPass(), d = star.queryPass();
    cuboidStep += a;
    starStep += b;
    cuboidQuery += c;
    starQuery += d;
    state.SetIterationTime(1e-9 * (a + b + c + d));
  }
  const double it = static_cast<double>(state.iterations());
  const auto steps = static_cast<double>(cuboid.states.size());
  const auto nc = static_cast<double>(cuboid.queries.size());
  const auto ns = static_cast<double>(star.queries.size());
  state.counters["cuboid_ns_step"] = cuboidStep / (it * steps);
  state.counters["star_ns_step"] = starStep / (it * steps);
  state.counters["ratio_step"] = starStep / cuboidStep;
  state.counters["cuboid_ns_query"] = cuboidQuery / (it * nc);
  state.counters["star_ns_query"] = starQuery / (it * ns);
  state.counters["ratio_query"] = (starQuery / ns) / (cuboidQuery / nc);
  state.counters["cuboid_queries"] = nc / steps;
  state.counters["star_queries"] = ns / steps;
  state.counters["cuboid_contacts"] = static_cast<double>(cuboid.contacts) / steps;
  state.counters["star_contacts"] = static_cast<double>(star.contacts) / steps;
}
BENCHMARK(BM_ContactEvaluation)->UseManualTime()->Unit(benchmark::kMicrosecond);

// The whole Simbody step: one 3 s rollout per iteration of shape range(0) (0: cuboid, 1: star).
void BM_SimbodyShapeStep(benchmark::State& state) {
  const int shape = static_cast<int>(state.range(0));
  World world;
  world.object = sceneObject(shape);
  Controller ctrl = sceneController();
  simbody::ArraySimulator<Controller> sim(ctrl, world);
  const RolloutRequest rq = sceneRequest();
  long steps = 0;
  for (auto _ : state) {
    const RolloutResult r = sim.rollout(rq);
    if (!r.ok()) {
      state.SkipWithError("rollout did not finish");
      break;
    }
    steps += r.steps;
  }
  state.counters["steps"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
  state.counters["us_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(shape == 1 ? "star" : "cuboid");
}
BENCHMARK(BM_SimbodyShapeStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
