// The rollout protocol's own start checks and accessors (deltaarray::ArraySimulator,
// sim/simulator.hpp), on the kinematic test engine: they are the same for every engine.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>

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

}  // namespace rollout_protocol_test
