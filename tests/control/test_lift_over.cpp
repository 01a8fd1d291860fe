// Lifting over stuck-raised fingertips: the support floor of a gait, the carry height that
// clears the known stuck ones, and the controller's carry height (ControllerOptions).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/faults.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace lift_over_test {

namespace da = deltaarray;

using Grid = da::HexGrid<8, 8>;
constexpr double kD2 = 0.004;
const da::Ellipse kGait({0.008, kD2, 0.5});

TEST(LiftOver, SupportFloorIsWhereTheHighestGroupIsLowest) {
  // Groups spread evenly over the cycle: the highest of n sines is lowest half-way between two
  // crests, at d2 sin(pi / 2 - pi / n) = d2 cos(pi / n).
  EXPECT_NEAR(da::supportFloor(kGait, da::TwoPhase{}), 0.0, 1e-12);
  EXPECT_NEAR(da::supportFloor(kGait, da::ThreePhase{}), kD2 * std::cos(da::kPi / 3), 1e-6);
  EXPECT_NEAR(da::supportFloor(kGait, da::FourPhase{}), kD2 * std::cos(da::kPi / 4), 1e-6);
  da::test::expectInvalid([] { da::supportFloor(kGait, da::TwoPhase{}, 7); }, "samples");
}

TEST(LiftOver, CarryHeightClearsTheHighestStuckFingertip) {
  da::FaultSet known(Grid::kSize);
  EXPECT_EQ(da::liftOverHeight(known, 0.0, 0.001), 0.0);  // nothing stuck: stay down
  known.setDead(3).setStuck(10, da::Vec3(0.0, 0.0, 0.008)).setStuck(11, da::Vec3(0.0, 0.0, 0.012));
  EXPECT_NEAR(da::liftOverHeight(known, 0.0, 0.001), 0.013, 1e-15);
  EXPECT_NEAR(da::liftOverHeight(known, 0.002, 0.001), 0.011, 1e-15);  // a higher floor
  // A stuck fingertip below the floor (less the clearance) needs no lift.
  EXPECT_EQ(
      da::liftOverHeight(da::FaultSet(Grid::kSize).setStuck(4, da::Vec3(0, 0, -0.002)), 0.0, 0.001),
      0.0);
  da::test::expectInvalid([&] { da::liftOverHeight(known, 0.0, -1e-3); }, "clearance");
  da::test::expectInvalid([&] { da::liftOverHeight(known, da::test::kNaN, 1e-3); }, "floor");
}

TEST(LiftOver, ControllerRaisesTheGaitNotTheParkedDeltas) {
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor>;
  const da::RadialAttractor field(da::Vec2(0.15, 0.12));
  const da::Ellipse low({0.008, 0.0015, 0.5});
  da::ControllerOptions raised;
  raised.carryHeight = 0.013;
  Controller plain(Grid{}, da::TwoPhase{}, low, field),
      lifted(Grid{}, da::TwoPhase{}, low, field, raised);
  lifted.setFaultMask(da::FaultSet(Grid::kSize).setStuck(20, da::Vec3(0.0, 0.0, 0.012)));
  da::PointMatrix p0 = plain.makeSetpointMatrix(), p1 = p0, v0 = p0, v1 = p0;
  for (double t : {0.0, 0.13, 0.29}) {
    plain.setpoints(t, p0, v0);
    lifted.setpoints(t, p1, v1);
    for (int i = 0; i < Grid::kSize; ++i) {
      if (i == 20) {  // known faulty: parked below rest, not raised
        EXPECT_LT(p1(i, 2), plain.restPoint(i).z()) << i;
        continue;
      }
      EXPECT_NEAR(p1(i, 2) - p0(i, 2), 0.013, 1e-15) << i;
      EXPECT_EQ(p1.row(i).head<2>(), p0.row(i).head<2>()) << i;
      EXPECT_EQ(v1.row(i), v0.row(i)) << i;  // a constant shift: same velocity
    }
  }
}

TEST(LiftOver, ControllerRefusesACarryHeightOutsideTheWorkspace) {
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField>;
  da::ControllerOptions o;
  o.carryHeight = 0.012;  // the 4 mm gait's top at 16 mm, above the 15 mm ceiling
  const std::string m = da::test::thrownMessage(
      [&] { Controller(Grid{}, da::TwoPhase{}, kGait, da::UniformField(), o); });
  EXPECT_NE(m.find("carryHeight 0.012"), std::string::npos) << m;
  EXPECT_NE(m.find("outside the workspace"), std::string::npos) << m;
  o.carryHeight = da::test::kNaN;
  da::test::expectInvalid([&] { Controller(Grid{}, da::TwoPhase{}, kGait, da::UniformField(), o); },
                          "carryHeight");
  o.carryHeight = 0.010;  // [6, 14] mm: inside
  EXPECT_NO_THROW(Controller(Grid{}, da::TwoPhase{}, kGait, da::UniformField(), o));
}

}  // namespace lift_over_test
