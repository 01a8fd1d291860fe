// Controller tick, field and trajectory costs, beside the trigonometry baseline.
//
// Read per-delta costs as ratios: BM_SinCosBaseline<N> evaluates std::sin and std::cos once
// per delta, the least a controller that computes each delta's phase itself would pay.
// Items are deltas; "ns_per_delta" is the inverse rate. bench/tick_before_after.sh runs this
// program from an older commit and from the working tree side by side (docs/core.md).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace da = deltaarray;

namespace {

void setDeltaCounters(benchmark::State& state, int deltas) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * deltas);
  state.counters["ns_per_delta"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * deltas * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One sin and one cos per delta, of an angle that differs per delta and per call.
template <int N>
void BM_SinCosBaseline(benchmark::State& state) {
  std::vector<double> phase(N), out(2 * N);
  for (int i = 0; i < N; ++i)
    phase[static_cast<std::size_t>(i)] = 0.1 * i;
  double t = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < N; ++i) {
      const double a = phase[static_cast<std::size_t>(i)] + t;
      out[2 * static_cast<std::size_t>(i)] = std::sin(a);
      out[2 * static_cast<std::size_t>(i) + 1] = std::cos(a);
    }
    t += 1e-3;
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  setDeltaCounters(state, N);
}

template <typename Grid>
da::RadialAttractor attractorFor(const Grid& grid) {
  return da::RadialAttractor(grid.center(Grid::kSize / 2 + Grid::kCols / 2), 2.0, 2.0);
}

template <typename Grid, typename Field>
struct FieldFactory {
  static Field make(const Grid& grid) {
    if constexpr (std::is_same_v<Field, da::UniformField>) {
      (void)grid;
      return da::UniformField::fromAngle(0.3, 0.05);
    } else if constexpr (std::is_same_v<Field, da::RadialAttractor>) {
      return attractorFor(grid);
    } else if constexpr (std::is_same_v<Field, da::GridTableField<Grid>>) {
      return da::GridTableField<Grid>::sample(grid, attractorFor(grid));
    } else {
      da::WallMask mask(Grid::kSize);
      for (int c : grid.lineOfCells(grid.center(0), grid.center(Grid::kSize - 1)))
        mask.raise(c);
      return da::withWalls(attractorFor(grid), mask);
    }
  }
};

template <typename Grid, int Phases, typename Field, typename Trajectory = da::Ellipse>
void BM_Tick(benchmark::State& state) {
  const Grid grid;
  Trajectory traj = [] {
    if constexpr (std::is_same_v<Trajectory, da::Ellipse>)
      return da::Ellipse{};
    else
      return Trajectory::fromEllipse(da::Ellipse{});
  }();
  const da::ArrayController<Grid, da::PhasePartition<Phases>, Trajectory, Field> controller(
      grid, da::PhasePartition<Phases>{}, traj, FieldFactory<Grid, Field>::make(grid));
  da::PointMatrix setpoints = controller.makeSetpointMatrix();
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller.setpoints(t, setpoints));
    benchmark::ClobberMemory();
    t += 1e-3;
  }
  setDeltaCounters(state, Grid::kSize);
}

template <typename Grid>
void BM_TickWithVelocity(benchmark::State& state) {
  const Grid grid;
  const da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> controller(
      grid, da::TwoPhase{}, da::Ellipse{}, attractorFor(grid));
  da::PointMatrix p = controller.makeSetpointMatrix(), v = p;
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller.setpoints(t, p, v));
    benchmark::ClobberMemory();
    t += 1e-3;
  }
  setDeltaCounters(state, Grid::kSize);
}

// An 8x8-style attractor controller with footprint activation for a 9-cell plate.
template <typename Grid>
auto footprintController(const Grid& grid) {
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> controller(
      grid, da::TwoPhase{}, da::Ellipse{}, attractorFor(grid));
  const double side = std::sqrt(9.0 * grid.cellArea());
  controller.setActivation(da::FootprintActivation(da::ObjectSpec::cuboid(side, side, 0.01, 0.1)));
  return controller;
}

// The attractor tick with footprint activation: the plate at the array's centre, its deltas
// active and the others parked (steady), or right after the object moved by a spacing (the
// deltas entering and leaving blend).
template <typename Grid, bool Blending>
void BM_TickFootprint(benchmark::State& state) {
  const Grid grid;
  auto controller = footprintController(grid);
  const da::Vec2 c = grid.bounds().center();
  controller.observeObject(0.0, c, 0.0, true);
  if (Blending) controller.observeObject(0.0, c + da::Vec2(grid.spacing(), 0.0), 0.0);
  da::PointMatrix setpoints = controller.makeSetpointMatrix();
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller.setpoints(Blending ? 0.1 + 1e-9 * t : t, setpoints));
    benchmark::ClobberMemory();
    t += 1e-3;
  }
  setDeltaCounters(state, Grid::kSize);
}

// observeObject alone: which deltas lie under the footprint, every tick.
template <typename Grid>
void BM_ObserveObject(benchmark::State& state) {
  const Grid grid;
  auto controller = footprintController(grid);
  const da::Vec2 c = grid.bounds().center();
  double t = 0.0;
  for (auto _ : state) {
    controller.observeObject(t, c + da::Vec2(1e-3 * std::sin(t), 0.0), 0.1 * t);
    benchmark::ClobberMemory();
    t += 0.05;
  }
  setDeltaCounters(state, Grid::kSize);
}

// Several parts (issue 28): N 9-cell plates in a row-major layout of up to four columns, a
// pose law each (PartFields<PoseFeedback>), each part a spacing or more from the next.
template <typename Grid>
struct PartsScene {
  using Fields = da::PartFields<da::PoseFeedback>;
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Fields>;
  std::vector<da::Pose2> poses;
  Controller controller;

  PartsScene(const Grid& grid, int parts)
      : poses(layout(grid, parts)), controller(grid, da::TwoPhase{}, da::Ellipse{}, fields(grid)) {
    const double side = std::sqrt(9.0 * grid.cellArea());
    controller.setActivation(da::FootprintActivation(
        std::vector<da::ObjectSpec>(poses.size(), da::ObjectSpec::cuboid(side, side, 0.01, 0.1)),
        {}));
    for (int k = 0; k < parts; ++k) {
      // Off its goal by a spacing: every part runs its gait (no hold).
      const da::Pose2& goal = poses[static_cast<std::size_t>(k)];
      controller.field().part(k).measure(da::Pose2(goal.x - grid.spacing(), goal.y, goal.yaw));
    }
    controller.observeParts(0.0, poses, true);
  }

  static std::vector<da::Pose2> layout(const Grid& grid, int parts) {
    const int cols = std::min(parts, 4), rows = (parts + 3) / 4;
    const da::Box2 b = grid.bounds();
    std::vector<da::Pose2> out;
    for (int k = 0; k < parts; ++k) {
      const double fx = (k % cols + 0.5) / cols, fy = (k / cols + 0.5) / rows;
      out.emplace_back(b.min().x() + fx * b.sizes().x(), b.min().y() + fy * b.sizes().y(), 0.0);
    }
    return out;
  }
  Fields fields(const Grid& grid) const {
    std::vector<da::PoseFeedback> laws;
    for (const da::Pose2& goal : poses)
      laws.emplace_back(goal, 0.08, std::sqrt(4.5 * grid.cellArea()));
    return Fields(std::move(laws), Grid::kSize);
  }
};

// The tick with N parts: every delta under a part runs that part's law, the others park.
// "active" counts the deltas in a gait.
template <typename Grid, int Parts>
void BM_TickParts(benchmark::State& state) {
  const Grid grid;
  PartsScene<Grid> scene(grid, Parts);
  const auto& controller = scene.controller;
  da::PointMatrix setpoints = controller.makeSetpointMatrix();
  double t = 0.0;
  da::TickReport report;
  for (auto _ : state) {
    benchmark::DoNotOptimize(report = controller.setpoints(t, setpoints));
    benchmark::ClobberMemory();
    t += 1e-3;
  }
  state.counters["active"] = Grid::kSize - report.parked;
  setDeltaCounters(state, Grid::kSize);
}

// observeParts with N parts: each delta's owner from the footprints, every tick.
template <typename Grid, int Parts>
void BM_ObserveParts(benchmark::State& state) {
  const Grid grid;
  PartsScene<Grid> scene(grid, Parts);
  std::vector<da::Pose2> poses = scene.poses;
  double t = 0.0;
  for (auto _ : state) {
    for (da::Pose2& pose : poses)
      pose.yaw = 0.1 * std::sin(t);
    benchmark::DoNotOptimize(scene.controller.observeParts(t, poses));
    benchmark::ClobberMemory();
    t += 0.05;
  }
  setDeltaCounters(state, Grid::kSize);
}

// The field alone: its velocity at every delta centre.
template <typename Grid, typename Field>
void BM_Field(benchmark::State& state) {
  const Grid grid;
  const Field field = FieldFactory<Grid, Field>::make(grid);
  Eigen::Matrix<double, Eigen::Dynamic, 2> centers(Grid::kSize, 2), out(Grid::kSize, 2);
  for (int i = 0; i < Grid::kSize; ++i)
    centers.row(i) = grid.center(i).transpose();
  for (auto _ : state) {
    for (int i = 0; i < Grid::kSize; ++i)
      out.row(i) = field.velocity(i, da::Vec2(centers(i, 0), centers(i, 1))).transpose();
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  setDeltaCounters(state, Grid::kSize);
}

// The field alone, batched: fieldVelocities over the whole array, as the tick calls it (the
// field's velocities() where it has one, velocity() per row otherwise).
template <typename Grid, typename Field>
void BM_FieldBatched(benchmark::State& state) {
  const Grid grid;
  const Field field = FieldFactory<Grid, Field>::make(grid);
  Eigen::ArrayX2d centers(Grid::kSize, 2), out(Grid::kSize, 2);
  for (int i = 0; i < Grid::kSize; ++i)
    centers.row(i) = grid.center(i).transpose().array();
  for (auto _ : state) {
    da::fieldVelocities(field, 0, centers, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  setDeltaCounters(state, Grid::kSize);
}

// The trajectory alone: one cycle sample per call (the controller needs one per phase group).
template <typename Trajectory>
void BM_TrajectorySample(benchmark::State& state) {
  const Trajectory traj = [] {
    if constexpr (std::is_same_v<Trajectory, da::Ellipse>)
      return da::Ellipse{};
    else
      return Trajectory::fromEllipse(da::Ellipse{});
  }();
  double psi = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(traj.sample(psi));
    psi += 0.01;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

using Hex8 = da::HexGrid<8, 8>;
using Sq8 = da::SquareGrid<8, 8>;

}  // namespace

BENCHMARK_TEMPLATE(BM_SinCosBaseline, 64);
BENCHMARK_TEMPLATE(BM_SinCosBaseline, 1024);
BENCHMARK_TEMPLATE(BM_SinCosBaseline, 10000);

// 8 x 8, both topologies, every partition, every field.
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 2, da::UniformField);
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 3, da::UniformField);
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 4, da::UniformField);
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 2, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 3, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 4, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 2, da::GridTableField<Hex8>);
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 2, da::WithWalls<da::RadialAttractor>);
BENCHMARK_TEMPLATE(BM_Tick, Sq8, 2, da::UniformField);
BENCHMARK_TEMPLATE(BM_Tick, Sq8, 4, da::UniformField);
BENCHMARK_TEMPLATE(BM_Tick, Sq8, 2, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Tick, Sq8, 4, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Tick, Sq8, 2, da::GridTableField<Sq8>);
BENCHMARK_TEMPLATE(BM_Tick, Sq8, 2, da::WithWalls<da::RadialAttractor>);
// The learned gait's trajectory (10 Gaussians) costs per phase group, not per delta.
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 2, da::RadialAttractor, da::GaussianZTrajectory<10>);
BENCHMARK_TEMPLATE(BM_Tick, Hex8, 4, da::RadialAttractor, da::GaussianZTrajectory<10>);
BENCHMARK_TEMPLATE(BM_TickWithVelocity, Hex8);
BENCHMARK_TEMPLATE(BM_TickFootprint, Hex8, false);
BENCHMARK_TEMPLATE(BM_TickFootprint, Hex8, true);
BENCHMARK_TEMPLATE(BM_ObserveObject, Hex8);

// Several parts on the 16x16 array (issue 28): the tick and the observation with 1, 4 and 8
// parts, beside one part through the one-part path (an attractor field).
BENCHMARK_TEMPLATE(BM_TickFootprint, da::HexGrid<16, 16>, false);
BENCHMARK_TEMPLATE(BM_TickParts, da::HexGrid<16, 16>, 1);
BENCHMARK_TEMPLATE(BM_TickParts, da::HexGrid<16, 16>, 4);
BENCHMARK_TEMPLATE(BM_TickParts, da::HexGrid<16, 16>, 8);
BENCHMARK_TEMPLATE(BM_ObserveObject, da::HexGrid<16, 16>);
BENCHMARK_TEMPLATE(BM_ObserveParts, da::HexGrid<16, 16>, 1);
BENCHMARK_TEMPLATE(BM_ObserveParts, da::HexGrid<16, 16>, 4);
BENCHMARK_TEMPLATE(BM_ObserveParts, da::HexGrid<16, 16>, 8);
BENCHMARK_TEMPLATE(BM_TickParts, da::HexGrid<32, 32>, 32);

// Scaling in the number of deltas.
BENCHMARK_TEMPLATE(BM_Tick, da::HexGrid<32, 32>, 2, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Tick, da::HexGrid<100, 100>, 2, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Tick, da::SquareGrid<32, 32>, 2, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Tick, da::SquareGrid<100, 100>, 2, da::RadialAttractor);

BENCHMARK_TEMPLATE(BM_Field, Hex8, da::UniformField);
BENCHMARK_TEMPLATE(BM_Field, Hex8, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_Field, Hex8, da::GridTableField<Hex8>);
BENCHMARK_TEMPLATE(BM_FieldBatched, Hex8, da::UniformField);
BENCHMARK_TEMPLATE(BM_FieldBatched, Hex8, da::RadialAttractor);
BENCHMARK_TEMPLATE(BM_FieldBatched, Hex8, da::GridTableField<Hex8>);

BENCHMARK_TEMPLATE(BM_TrajectorySample, da::Ellipse);
BENCHMARK_TEMPLATE(BM_TrajectorySample, da::GaussianZTrajectory<10>);
BENCHMARK_TEMPLATE(BM_TrajectorySample, da::GaussianZTrajectory<20>);
