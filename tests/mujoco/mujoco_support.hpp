#pragma once
// Shared helpers of the MuJoCo engine tests and benchmarks: a fingertip source over any
// controller, and a bare rollout loop (until the protocol of sim/ drives engines, the tests
// drive mujoco::Engine themselves: one step() at a time up to each tick, as the protocol will).

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/mujoco/mujoco.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace deltaarray::test {

/// The fingertips of a controller (anything with setpoints(t, P, V) and a grid()).
template <typename Controller>
class ControllerSource final : public FingertipSource {
 public:
  explicit ControllerSource(const Controller& c) : c_(&c) {}
  int fingertipCount() const override { return std::decay_t<decltype(c_->grid())>::kSize; }
  void fingertips(double t, PointMatrix& P, PointMatrix& V) const override {
    c_->setpoints(t, P, V);
  }

 private:
  const Controller* c_;
};

/// Any fingertip function of time.
class FunctionSource final : public FingertipSource {
 public:
  using Fn = std::function<void(double, PointMatrix&, PointMatrix&)>;
  FunctionSource(int n, Fn fn) : n_(n), fn_(std::move(fn)) {}
  int fingertipCount() const override { return n_; }
  void fingertips(double t, PointMatrix& P, PointMatrix& V) const override { fn_(t, P, V); }

 private:
  int n_;
  Fn fn_;
};

/// Every fingertip of @p grid still at its cell centre at height @p z.
template <typename Grid>
FunctionSource stillSource(const Grid& grid, double z = 0.0) {
  return FunctionSource(Grid::kSize, [grid, z](double, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << grid.center(i).x(), grid.center(i).y(), z;
      V.row(i).setZero();
    }
  });
}

/// The paper's object (Sec. VI): a flat square of about nine cells in area.
template <typename Grid>
ObjectSpec nineCells(const Grid& grid, double mass = 0.1) {
  const double side = std::sqrt(9.0 * grid.cellArea());
  return ObjectSpec::cuboid(side, side, 0.01, mass);
}

/// World z of the bottom of @p obj (level, centred at @p xy, heading @p yaw) resting on the
/// highest of the fingertips @p P (radius @p r) under it.
inline double restingBottom(const ObjectSpec& obj, const PointMatrix& P, double r, const Vec2& xy,
                            double yaw) {
  double top = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double s = obj.footprintSignedDistance(xy, yaw, P.row(i).head<2>().transpose());
    const double horiz = std::max(0.0, -s);
    if (horiz >= r) continue;
    top = std::max(top, P(i, 2) + std::sqrt(r * r - horiz * horiz));
  }
  return top;
}

/// A level start of @p obj at @p xy, heading @p yaw, its bottom @p lift above the highest
/// fingertip under it at t = 0.
inline BodyState levelStart(const ObjectSpec& obj, const FingertipSource& source, double r,
                            const Vec2& xy, double yaw, double lift = 0.0) {
  PointMatrix P(source.fingertipCount(), 3), V(source.fingertipCount(), 3);
  source.fingertips(0.0, P, V);
  BodyState s;
  s.position << xy, restingBottom(obj, P, r, xy, yaw) + lift + 0.5 * obj.thickness;
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  return s;
}

/// The object's state and contact totals as an ObjectSample at the engine's time.
template <typename Engine>
ObjectSample sampleOf(const Engine& e) {
  return objectSample(e.time(), e.body(), e.contacts());
}

/// What a bare rollout returns.
struct BareRollout {
  ObjectTrajectory trajectory;  ///< t = 0 and every tick
  std::optional<std::string> failure;
  long steps = 0;
};

/// Steps @p e (reset already) for @p ticks ticks of @p tick s, sampling every tick, calling
/// @p onStep(e) after every step when given.
template <typename Engine>
BareRollout runTicks(Engine& e, int ticks, double tick,
                     const std::function<void(const Engine&)>& onStep = {}) {
  BareRollout out;
  out.trajectory.push_back(sampleOf(e));
  for (int k = 1; k <= ticks && !out.failure; ++k) {
    const double tEnd = k * tick;
    while (e.time() < tEnd) {
      const StepStatus st = e.step(tEnd);
      if (!st.ok) {
        out.failure = st.message;
        break;
      }
      if (onStep) onStep(e);
    }
    out.trajectory.push_back(sampleOf(e));
  }
  out.steps = e.steps();
  return out;
}

/// An object resting on the 8x8 hex array's level, still fingertips, off-centre and turned
/// (the Simbody plate test's pose), run for @p seconds at @p options: the resting scene of
/// the MuJoCo physics and polygon tests.
struct Rested {
  HexGrid<8, 8> grid{0.0375};
  World world;
  FunctionSource source = stillSource(grid);
  BareRollout run;
  std::optional<mujoco::Engine> engine;
  Rested(const ObjectSpec& object, double seconds, const mujoco::EngineOptions& options = {}) {
    world.object = object;
    engine.emplace(world, 64, source, options);
    engine->reset(levelStart(world.object, source, world.fingertipRadius,
                             grid.bounds().center() + Vec2(0.004, -0.003), 0.3),
                  FingertipMotion{});
    run = runTicks(*engine, static_cast<int>(std::lround(seconds / 0.05)), 0.05);
  }
};

/// How far a resting object moved from sample @p settled of @p run (by then at rest) to the
/// last: horizontally and vertically (m), and its turn about z (rad, magnitude).
struct RestDrift {
  double horizontal = 0.0;
  double vertical = 0.0;
  double yaw = 0.0;
};
inline RestDrift restDrift(const BareRollout& run, std::size_t settled = 10) {
  DELTAARRAY_CHECK(settled < run.trajectory.size(),
                   "restDrift: expected a settled sample within the run's " << run.trajectory.size()
                                                                            << ", got " << settled);
  const ObjectSample& from = run.trajectory[settled];
  const ObjectSample& last = run.trajectory.back();
  RestDrift d;
  d.horizontal = (last.position - from.position).head<2>().norm();
  d.vertical = std::abs(last.position.z() - from.position.z());
  d.yaw = std::abs(rollPitchYaw(last.orientation.toRotationMatrix() *
                                from.orientation.toRotationMatrix().transpose())
                       .z());
  return d;
}

/// Peak fingertip speed of @p source over @p span s (64 samples).
inline double peakSpeed(const FingertipSource& source, double span) {
  PointMatrix P(source.fingertipCount(), 3), V(source.fingertipCount(), 3);
  double peak = 0.0;
  for (int k = 0; k < 64; ++k) {
    source.fingertips(span * k / 64.0, P, V);
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      peak = std::max(peak, V.row(i).norm());
  }
  return peak;
}

}  // namespace deltaarray::test
