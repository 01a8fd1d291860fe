// The fault mask (ArrayController::setFaultMask): deltas the controller knows to be faulty
// get no stroke and are parked; every other delta's setpoint is unchanged.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/faults.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace fault_mask_test {

namespace da = deltaarray;

using Grid = da::HexGrid<8, 8>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor>;

Controller controller() {
  da::ControllerOptions o;
  o.restHeight = 0.02;
  return Controller(Grid{}, da::TwoPhase{}, da::Ellipse({0.008, 0.004, 0.5}),
                    da::RadialAttractor(da::Vec2(0.15, 0.12)), o);
}

// Delta 5 dead, 20 stuck raised, 33 weak.
da::FaultSet known() {
  return da::FaultSet(Grid::kSize)
      .setDead(5)
      .setStuck(20, da::Vec3(0.0, 0.0, 0.012))
      .setWeak(33, 0.1, 0.5);
}

TEST(FaultMask, MaskedDeltasAreParkedTheOthersUnchanged) {
  Controller plain = controller(), masked = controller();
  da::PointMatrix offsets = da::PointMatrix::Zero(Grid::kSize, 3);
  offsets(20, 2) = 0.001;  // parking is relative to the rest point, base offset included
  plain.setBaseOffsets(offsets);
  masked.setBaseOffsets(offsets);
  masked.setFaultMask(known(), 0.008);
  EXPECT_EQ(masked.faultParkDepth(), 0.008);
  da::PointMatrix p0 = plain.makeSetpointMatrix(), p1 = p0, v0 = p0, v1 = p0, q = p0;
  for (double t : {0.0, 0.11, 0.37, 0.8}) {
    plain.setpoints(t, p0, v0);
    const da::TickReport r = masked.setpoints(t, p1, v1);
    EXPECT_EQ(r.faulty, 3);
    EXPECT_EQ(r.parked, 0);
    for (int i = 0; i < Grid::kSize; ++i) {
      if (i == 5 || i == 20 || i == 33) {
        const da::Vec3 parked = masked.restPoint(i) - da::Vec3(0.0, 0.0, 0.008);
        EXPECT_EQ(p1.row(i), parked.transpose()) << i;
        EXPECT_EQ(v1.row(i).norm(), 0.0) << i;
        EXPECT_GT((p0.row(i) - p1.row(i)).norm(), 1e-4) << i;  // the gait would have moved it
      } else {
        EXPECT_EQ(p1.row(i), p0.row(i)) << i;
        EXPECT_EQ(v1.row(i), v0.row(i)) << i;
      }
    }
    masked.setpoints(t, q);  // without velocities: the same positions
    EXPECT_EQ(q, p1);
  }
  EXPECT_EQ(masked.restPoint(20).z(), 0.021);

  // Clearing the mask (an empty set, or one without faults) restores the gait everywhere.
  for (const da::FaultSet& none : {da::FaultSet(), da::FaultSet(Grid::kSize)}) {
    masked.setFaultMask(none);
    const da::TickReport r = masked.setpoints(0.37, p1, v1);
    plain.setpoints(0.37, p0, v0);
    EXPECT_EQ(r.faulty, 0);
    EXPECT_EQ(p1, p0);
    EXPECT_EQ(v1, v0);
    EXPECT_FALSE(masked.knownFaulty(5));
  }
}

TEST(FaultMask, APlannerCanAskWhichDeltasAreFaultyAndWhereFixedTipsStand) {
  Controller c = controller();
  EXPECT_FALSE(c.knownFaulty(20));
  EXPECT_FALSE(c.knownFaultyFingertip(20).has_value());
  c.setFaultMask(known());
  EXPECT_EQ(c.faultMask().count(), 3);
  EXPECT_EQ(c.faultMask().kind(20), da::FaultKind::kStuck);
  EXPECT_EQ(c.faultParkDepth(), Controller::kFaultParkDepth);
  for (int i = 0; i < Grid::kSize; ++i)
    EXPECT_EQ(c.knownFaulty(i), i == 5 || i == 20 || i == 33) << i;
  // The stuck-raised fingertip is an obstacle 12 mm above its rest point; the dead one waits
  // at its lowest point; a weak one moves, so it stands nowhere in particular.
  EXPECT_EQ(*c.knownFaultyFingertip(20), c.restPoint(20) + da::Vec3(0.0, 0.0, 0.012));
  EXPECT_EQ(*c.knownFaultyFingertip(5),
            c.restPoint(5) - da::Vec3(0.0, 0.0, da::DeltaFault::kDefaultParkDepth));
  EXPECT_FALSE(c.knownFaultyFingertip(33).has_value());
  EXPECT_FALSE(c.knownFaultyFingertip(0).has_value());
  da::test::expectInvalid([&] { c.knownFaulty(64); },
                          "ArrayController::knownFaulty: index must be in [0, 64), got 64");
  da::test::expectInvalid([&] { c.knownFaultyFingertip(-1); },
                          "ArrayController::knownFaultyFingertip: index");
}

TEST(FaultMask, TheMaskComesBeforeWallsAndFootprintActivation) {
  const Grid grid;
  da::WallMask walls(Grid::kSize);
  walls.raise(20);
  walls.raise(21);
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::WithWalls<da::UniformField>> c(
      grid, da::TwoPhase{}, da::Ellipse{},
      da::withWalls(da::UniformField::fromAngle(0.3, 0.03), walls));
  c.setFaultMask(known());
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);
  c.setActivation(da::FootprintActivation(plate));
  c.observeObject(0.0, grid.center(33), 0.0, true);  // delta 33 is under the plate
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  const da::TickReport r = c.setpoints(0.2, p, v);
  EXPECT_EQ(r.faulty, 3);
  EXPECT_EQ(r.raised, 1);  // 21 only: 20 is known faulty
  int away = 0;            // neither faulty nor a wall, and off the footprint: parked by activation
  for (int i = 0; i < Grid::kSize; ++i)
    away += !c.knownFaulty(i) && i != 21 &&
            plate.footprintSignedDistance(grid.center(33), 0.0, grid.center(i)) < 0.0;
  EXPECT_GT(away, 40);
  EXPECT_EQ(r.parked, away);  // faulty ones are not counted twice
  for (int i : {5, 20, 33})
    EXPECT_EQ(p.row(i), (c.restPoint(i) - da::Vec3(0, 0, Controller::kFaultParkDepth)).transpose());
}

TEST(FaultMask, RejectsBadMasks) {
  Controller c = controller();
  EXPECT_EQ(da::test::thrownMessage([&] { c.setFaultMask(da::FaultSet(10).setDead(3)); }),
            "ArrayController::setFaultMask: faults must be empty or have one entry per delta "
            "(64), got 10 (hint: FaultSet(n) for the grid's kSize deltas)");
  for (const double bad : {0.0, -0.01, da::test::kNaN})
    da::test::expectInvalid([&] { c.setFaultMask(known(), bad); },
                            "ArrayController::setFaultMask: parkDepth (m) must be finite and > 0");
  EXPECT_EQ(da::test::thrownMessage([&] { c.setFaultMask(known(), 0.02); }),
            "ArrayController::setFaultMask: parkDepth 0.02 m puts faulty delta 5's parked "
            "fingertip outside its workspace");
  EXPECT_EQ(c.faultMask().size(), 0);  // a refused mask changes nothing
  EXPECT_FALSE(c.knownFaulty(5));
}

}  // namespace fault_mask_test
