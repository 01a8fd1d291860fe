// The rollout protocol's own start checks and accessors (deltaarray::ArraySimulator,
// sim/simulator.hpp), on the kinematic test engine: they are the same for every engine.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <deltaarray/field/field.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>

#include "carrier_controller.hpp"
#include "kinematic_engine.hpp"
#include "test_support.hpp"

namespace rollout_protocol_test {

namespace da = deltaarray;
using da::Vec2;
using Grid = da::HexGrid<8, 8>;

// Level fingertips at z = 0, but fingertip `side` at (x, y, z) when set.
class SideController {
 public:
  const Grid& grid() const { return grid_; }
  void setpoints(double, da::PointMatrix& P, da::PointMatrix& V) const {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << grid_.center(i).x(), grid_.center(i).y(), 0.0;
      V.row(i).setZero();
    }
    if (side >= 0) P.row(side) = at.transpose();
  }
  int side = -1;
  da::Vec3 at = da::Vec3::Zero();

 private:
  Grid grid_{0.0375};
};

using Simulator = da::ArraySimulator<SideController, da::test::KinematicEngine>;

da::World plate() {
  da::World world;
  world.object = da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);
  return world;
}

TEST(RolloutProtocol, RefusesNonFiniteFingertipsAtTheStart) {
  SideController ctrl;
  ctrl.side = 0;
  ctrl.at = da::Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Simulator sim(ctrl, plate());
  da::RolloutRequest rq;
  rq.start.position = ctrl.grid().bounds().center();
  rq.ticks = 2;
  da::test::expectInvalid([&] { sim.rollout(rq); }, "the fingertips at t = 0 are not finite");
}

// A world of several parts needs a multi-part engine (sim/physics_engine.hpp): one that holds
// one part refuses it, by name, before anything runs; and a world's per-part lists are sized
// by its parts.
TEST(RolloutProtocol, RefusesSeveralPartsOnAOnePartEngine) {
  static_assert(!da::is_multi_part_engine_v<da::test::KinematicEngine>);
  SideController ctrl;
  da::World world = plate();
  world.otherParts = {da::ObjectSpec::disk(0.03, 0.01, 0.05)};
  EXPECT_EQ(world.partCount(), 2);
  EXPECT_EQ(world.part(1).shape, da::ObjectShape::kDisk);
  da::test::expectInvalid([&] { (void)world.part(2); }, "World::part");
  da::test::expectInvalid([&] { Simulator sim(ctrl, world); },
                          "the world has 2 parts, but the engine (kinematic) holds one");
  world.otherParts.clear();
  world.appliedForces = {da::Vec3::Zero(), da::Vec3::Zero()};
  da::test::expectInvalid([&] { world.validate(Grid::kSize); },
                          "appliedForces must be empty or have one entry per part (1), got 2");
  // One part: no other starts.
  world.appliedForces.clear();
  Simulator sim(ctrl, world);
  da::RolloutRequest rq;
  rq.start.position = ctrl.grid().bounds().center();
  rq.ticks = 1;
  rq.otherStarts.resize(1);
  rq.otherStarts[0].position = rq.start.position;
  da::test::expectInvalid([&] { (void)sim.rollout(rq); },
                          "expected one start per part beside the object (0");
  rq.otherStarts[0].velocity = da::Vec3(20.0, 0.0, 0.0);
  da::test::expectInvalid([&] { (void)sim.rollout(rq); }, "otherStarts[0].velocity");
}

TEST(RolloutProtocol, NamesItsEngineAndTicksAsTheWorldSays) {
  SideController ctrl;
  da::World world = plate();
  world.tickLength = 0.02;
  Simulator sim(ctrl, world);
  EXPECT_EQ(sim.name(), "kinematic");
  EXPECT_EQ(sim.tickLength(), 0.02);
  const da::ArrayEngine& engine = sim;  // the same simulator behind the virtual interface
  EXPECT_EQ(engine.name(), "kinematic");
  da::RolloutRequest rq;
  rq.start.position = ctrl.grid().bounds().center();
  rq.ticks = 3;
  const da::RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.trajectory.back().t, 3 * 0.02);
}

// An engine whose contact law is not Hunt-Crossley: 0.01 mm per newton.
class LinearLawEngine : public da::test::KinematicEngine {
 public:
  using KinematicEngine::KinematicEngine;
  double depthAtForce(double newtons) const { return 1e-5 * newtons; }
};
static_assert(da::detail::has_engine_depth_at_force<LinearLawEngine>::value);
static_assert(!da::detail::has_engine_depth_at_force<da::test::KinematicEngine>::value);

// A force-limited fingertip yields at the engine's own depth of the limit when the engine
// has depthAtForce() (asked after every reset: an engine may map its contact per rollout),
// at the world's Hunt-Crossley depth (F / k)^{2/3} otherwise. The old protocol always used
// Hunt-Crossley's, which the MuJoCo engine's contact does not follow below the resting load.
TEST(RolloutProtocol, YieldsAtTheEnginesDepthAtForceWhenItHasOne) {
  SideController ctrl;
  da::World world = plate();
  world.yield.maxForce = 20.0;
  const double hc = std::pow(20.0 / world.contact.stiffness, 2.0 / 3.0);
  da::RolloutRequest rq;
  rq.start.position = ctrl.grid().bounds().center();
  rq.ticks = 2;
  da::ArraySimulator<SideController, LinearLawEngine> own(ctrl, world);
  EXPECT_EQ(own.yieldDepth(), hc);  // no rollout yet: nothing asked of the engine
  ASSERT_TRUE(own.rollout(rq).ok());
  EXPECT_DOUBLE_EQ(own.yieldDepth(), 1e-5 * 20.0);
  Simulator plain(ctrl, world);
  ASSERT_TRUE(plain.rollout(rq).ok());
  EXPECT_EQ(plain.yieldDepth(), hc);
  Simulator unlimited(ctrl, plate());
  EXPECT_EQ(unlimited.yieldDepth(), std::numeric_limits<double>::infinity());
}

// A controller changed in onTick moves the object from the next engine step on (ArraySimulator:
// changes apply to the next force evaluation): here the whole next tick at the new speed.
TEST(RolloutProtocol, AControllerChangedInOnTickMovesTheObjectFromTheNextStep) {
  using Carrier = da::test::CarrierController<Grid, da::UniformField>;
  Carrier ctrl(Grid{0.0375}, da::UniformField(Vec2::Zero()));
  da::ArraySimulator<Carrier, da::test::KinematicEngine> sim(ctrl, plate());
  da::RolloutRequest rq;
  rq.start.position = ctrl.grid().bounds().center();
  rq.ticks = 3;
  rq.onTick = [&](int, const da::ObjectSample&) { ctrl.field() = da::UniformField(Vec2(0.01, 0)); };
  const da::RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.trajectory[1].position.x(), rq.start.position.x());
  EXPECT_NEAR(r.trajectory[2].position.x() - rq.start.position.x(), 0.05 * 0.01, 1e-15);
}

TEST(KinematicEngine, RefusesBadOptionsAndAFingertipMotionFasterThanItsLimit) {
  using Carrier = da::test::CarrierController<Grid, da::UniformField>;
  Carrier ctrl(Grid{0.0375}, da::UniformField(Vec2(0.2, 0.0)));
  using Sim = da::ArraySimulator<Carrier, da::test::KinematicEngine>;
  da::test::KinematicEngine::Options o;
  o.slip = 1.5;
  da::test::expectInvalid([&] { Sim(ctrl, plate(), o); },
                          "KinematicEngine::Options: slip must be in [0, 1], got 1.5");
  o.slip = 0.5;
  o.maxFingertipSpeed = 0.0;
  da::test::expectInvalid([&] { Sim(ctrl, plate(), o); },
                          "KinematicEngine::Options: maxFingertipSpeed (m/s) must be > 0");
  o.maxFingertipSpeed = 0.1;
  Sim sim(ctrl, plate(), o);
  da::RolloutRequest rq;
  rq.start.position = ctrl.grid().bounds().center();
  rq.ticks = 2;
  da::test::expectInvalid([&] { sim.rollout(rq); },
                          "KinematicEngine::reset: the fingertip motion cannot be resolved: a "
                          "peak fingertip speed of 0.2 m/s exceeds");
  EXPECT_EQ(sim.engine().resets(), 0);
  o.maxFingertipSpeed = 0.2;  // the limit itself is allowed; half the speed is slipped
  Sim slipping(ctrl, plate(), o);
  const da::RolloutResult r = slipping.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(slipping.engine().resets(), 1);
  EXPECT_NEAR(r.trajectory.back().position.x() - rq.start.position.x(), 2 * 0.05 * 0.1, 1e-15);
}

}  // namespace rollout_protocol_test
