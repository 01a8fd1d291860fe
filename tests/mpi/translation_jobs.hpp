#pragma once
// A kinematic stand-in engine for the MPI tests (as tests/tasks uses one): the object moves
// with the controller's field at its centre, plus a small seeded wobble so that every
// outcome carries full-precision doubles (bit-identity is then a real check). It records
// fingertips when asked, and throws on a job whose start heading is kThrowYaw (a rank that
// fails during its share).

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpi_test {

namespace da = deltaarray;
using Grid = da::HexGrid<4, 4>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor>;
inline constexpr double kThrowYaw = 1.25;

class KinematicEngine {
 public:
  explicit KinematicEngine(Controller& c) : controller_(&c) {}

  da::RolloutResult rollout(const da::RolloutRequest& req) {
    req.validate();
    if (req.start.yaw == kThrowYaw)
      throw std::runtime_error("KinematicEngine: asked to fail at start (" +
                               std::to_string(req.start.position.x()) + ", " +
                               std::to_string(req.start.position.y()) + ")");
    da::RolloutResult r;
    da::ObjectSample s;
    s.position << req.start.position, 0.01;
    s.orientation = Eigen::AngleAxisd(req.start.yaw, da::Vec3::UnitZ());
    r.trajectory.push_back(s);
    const da::Box2 bounds = controller_->grid().bounds();
    for (int tick = 1; tick <= req.ticks; ++tick) {
      const da::Vec2 p = s.position.head<2>();
      const da::Vec2 wobble(1e-4 * std::sin(37.0 * p.y() + tick), 1e-4 * std::cos(29.0 * p.x()));
      s.position.head<2>() = p + kTick * controller_->field().velocity(0, p) + wobble;
      s.linearVelocity.head<2>() = (s.position.head<2>() - p) / kTick;
      s.normalForce = std::exp(-p.squaredNorm());
      s.t = tick * kTick;
      r.trajectory.push_back(s);
      r.ticksCompleted = tick;
      if (req.recordFingertips) {
        da::FingertipFrame f = da::FingertipFrame::zero(3, s.t);
        f.positions.col(0).setConstant(p.x());
        f.depths << std::sqrt(2.0) * tick, -0.0, std::log1p(p.y());
        f.activation = Eigen::Vector3d(1.0, 1.0 / (1.0 + tick), std::exp(p.x()) - 1.0);
        r.fingertips.push_back(f);
      }
      if (!bounds.contains(da::Vec2(s.position.head<2>()))) {
        r.status = da::RolloutStatus::kLeftArray;
        r.failedTick = tick;
        r.message = "left the array at tick " + std::to_string(tick);
        break;
      }
      if (req.onTick && tick < req.ticks) req.onTick(tick, s);
    }
    r.yieldedSteps = static_cast<long>(1000.0 * std::abs(s.position.x()));
    return r;
  }

  static constexpr double kTick = 0.05;

 private:
  Controller* controller_;
};

using Workers = da::RolloutWorkers<Controller, KinematicEngine>;

inline Workers makeWorkers(unsigned threads) {
  return Workers(threads,
                 Controller(Grid{}, da::TwoPhase{}, da::Ellipse({0.008, 0.004, 0.5}),
                            da::RadialAttractor(da::Vec2::Zero(), 0.5, 0.5)),
                 [](Controller& c) { return std::make_unique<KinematicEngine>(c); });
}

/// @p n jobs from seeded random tasks: attractor fields, one skipped job, one with its full
/// record, one with feedback (every third job).
inline std::vector<da::TranslationJob<da::RadialAttractor>> makeJobs(long n, std::uint64_t seed) {
  std::vector<da::TranslationJob<da::RadialAttractor>> jobs;
  const da::Box2 b = Grid{}.bounds();
  for (long k = 0; k < n; ++k) {
    da::Rng rng(da::Rng::derive(seed, static_cast<std::uint64_t>(k)));
    da::TranslationJob<da::RadialAttractor> j;
    j.start = b.center() + 0.3 * da::Vec2(rng.uniform(-1, 1) * b.sizes().x(),
                                          rng.uniform(-1, 1) * b.sizes().y());
    const da::Vec2 goal = b.center() + 0.3 * da::Vec2(rng.uniform(-1, 1) * b.sizes().x(),
                                                      rng.uniform(-1, 1) * b.sizes().y());
    j.field = da::RadialAttractor(goal, rng.uniform(0.2, 2.0), rng.uniform(0.2, 2.0));
    if (k == 2) j.skipReason = "wall_under_start";
    if (k == 1) j.keepRecord = true;
    if (k % 3 == 0)
      j.feedback = [](const da::ObjectSample& s, da::RadialAttractor& f) {
        f = da::RadialAttractor(f.center() + 1e-3 * s.position.head<2>(), 0.5, 0.5);
      };
    jobs.push_back(std::move(j));
  }
  return jobs;
}

}  // namespace mpi_test
