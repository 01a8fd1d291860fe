// RolloutResult::airborneTime: time with no fingertip touching the object (docs/gait_speed.md).
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace {

using namespace deltaarray;
using deltaarray::test::arrayCentre;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Controller = ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, UniformField>;

// Motionless level fingertips at z = 0 (zero field: no stroke; d2 = 0: no lift).
Controller stillController(const HexGrid<8, 8>& grid) {
  return Controller(grid, TwoPhase{}, Ellipse(EllipseParams{0.01, 0.0, 0.5}),
                    UniformField(Vec2::Zero()));
}

}  // namespace

TEST(SimbodyAirborne, RestingObjectIsNeverAirborne) {
  const HexGrid<8, 8> grid(0.0375);
  Controller ctrl = stillController(grid);
  // Tight integration, so that the integrator itself does not make the contact chatter: the
  // object placed on the fingertips never leaves them.
  simbody::EngineOptions opts;
  opts.integrator = simbody::IntegratorKind::kRungeKuttaMerson;
  opts.accuracy = 1e-4;
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(nineCellSquare(grid)), opts);
  RolloutRequest rq;
  rq.start.position = arrayCentre(grid);
  rq.ticks = 40;  // 2 s
  const RolloutResult r = sim.rollout(rq);
  ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
  EXPECT_LT(r.airborneTime, 1e-3);
}

TEST(SimbodyAirborne, DroppedObjectFallsForTheFreeFallTime) {
  const HexGrid<8, 8> grid(0.0375);
  Controller ctrl = stillController(grid);
  World world = worldOf(nineCellSquare(grid));
  simbody::EngineOptions opts;
  // A strongly damped contact, so that the object lands without bouncing and all its flight
  // is the fall; steps of at most 1 ms, so that the landing is resolved.
  world.contact.dissipation = 20.0;
  opts.maxStepSize = 1e-3;
  simbody::ArraySimulator<Controller> sim(ctrl, world, opts);
  for (const double height : {0.005, 0.02}) {
    RolloutRequest rq;
    rq.start.position = arrayCentre(grid);
    rq.start.bottomZ = sim.restingBottomZ(rq.start.position, 0.0) + height;
    rq.ticks = 10;  // 0.5 s: fall, land and rest
    const RolloutResult r = sim.rollout(rq);
    ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
    const double fall = std::sqrt(2.0 * height / 9.81);  // 0.032 s, 0.064 s
    EXPECT_NEAR(r.airborneTime, fall, 0.03 * fall) << "drop height " << height << " m";
    // Counted from the settling time on: a fall that ends before it is not flight.
    rq.metrics.skipTime = 0.2;
    EXPECT_LT(sim.rollout(rq).airborneTime, 1e-3) << "drop height " << height << " m";
  }
}
