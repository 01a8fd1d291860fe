// A start the scene cannot represent is refused before any step, and an object that becomes
// faster than the scene resolves ends the rollout by status (issue 25, D3b: a start at 1e4
// m/s took 333 337 integrator steps and 20.5 s for one tick; 1e5 m/s did not return in 90 s).
#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"

namespace simbody_start_speed_test {

using namespace deltaarray;
using deltaarray::test::arrayCentre;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using SpeedController = ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, UniformField>;

// The message of the deltaarray::invalid_argument @p f throws ("" if none).
template <typename F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const invalid_argument& e) {
    return e.what();
  }
  return "";
}

SpeedController makeSpeedController() {
  return SpeedController(HexGrid<8, 8>(0.0375), TwoPhase{}, Ellipse{}, UniformField(Vec2(0.05, 0)));
}

TEST(SimbodyStartSpeed, RefusesAStartFasterThanThePhysicalRangeBeforeAnyStep) {
  SpeedController ctrl = makeSpeedController();
  simbody::ArraySimulator<SpeedController> sim(ctrl, worldOf(nineCellSquare(ctrl.grid())));
  RolloutRequest rq;
  rq.start.position = arrayCentre(ctrl.grid());
  rq.ticks = 1;
  for (double v : {1e4, 1e5, 1e300}) {
    rq.start.velocity = Vec3(v, 0, 0);
    const std::string why = refusal([&] { sim.rollout(rq); });
    EXPECT_NE(why.find("RolloutRequest: start speed |start.velocity| must be within [0, 10] m/s"),
              std::string::npos)
        << why;
  }
}

TEST(SimbodyStartSpeed, RefusesAStartTheStepCapCannotResolve) {
  // A 0.5 s tick allows steps down to 0.5 ms (1000 a tick): 0.25 fingertip radii (1.5 mm)
  // per step resolves 3 m/s less the fingertips' peak speed, so 5 m/s is inside the physical
  // range but not representable in this scene.
  SpeedController ctrl = makeSpeedController();
  World o = worldOf(nineCellSquare(ctrl.grid()));
  o.tickLength = 0.5;
  simbody::ArraySimulator<SpeedController> sim(ctrl, o);
  RolloutRequest rq;
  rq.start.position = arrayCentre(ctrl.grid());
  rq.ticks = 1;
  rq.start.velocity = Vec3(5.0, 0, 0);
  const std::string why = refusal([&] { sim.rollout(rq); });
  EXPECT_NE(why.find("simbody::Engine::reset: start speed |start.velocity| must be at most"),
            std::string::npos)
      << why;
}

TEST(SimbodyStartSpeed, AStartWithinRangeRuns) {
  SpeedController ctrl = makeSpeedController();
  simbody::ArraySimulator<SpeedController> sim(ctrl, worldOf(nineCellSquare(ctrl.grid())));
  RolloutRequest rq;
  rq.start.position = arrayCentre(ctrl.grid());
  rq.ticks = 2;
  rq.start.velocity = Vec3(0.05, 0, 0);
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kOk) << r.message;
  EXPECT_EQ(r.ticksCompleted, 2);
  // The fastest start in range, thrown sideways, leaves by status within a bounded number of
  // steps (10 m/s: 1.5 mm per step, at most 1000 steps a tick).
  rq.start.velocity = Vec3(kMaxSpeedMps, 0, 0);
  const RolloutResult fast = sim.rollout(rq);
  EXPECT_LE(fast.steps, 2 * 1000 + 10) << fast.message;
}

TEST(SimbodyStartSpeed, AnObjectFasterThanTheSceneResolvesEndsTheRolloutByStatus) {
  // Dropped from 0.9 m under 100 g, the plate passes 30 m/s (what 1000 steps of 0.25
  // fingertip radii resolve in a 50 ms tick) after a fall of 0.45 m, before it lands: the
  // rollout stops there. (Under 1000 g it would fall through the fingertips within its first
  // step, capped by its speed at rest, and stop as tunnelled.)
  SpeedController ctrl = makeSpeedController();
  World o = worldOf(nineCellSquare(ctrl.grid()));
  o.gravity = 1e3;
  simbody::ArraySimulator<SpeedController> sim(ctrl, o);
  RolloutRequest rq;
  rq.start.position = arrayCentre(ctrl.grid());
  rq.start.bottomZ = sim.restingBottomZ(rq.start.position, 0.0) + 0.9;
  rq.ticks = 4;
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kDiverged) << r.message;
  EXPECT_NE(r.message.find("faster than the scene resolves"), std::string::npos) << r.message;
  EXPECT_LE(r.steps, 4 * 1000 + 10);
}

}  // namespace simbody_start_speed_test
