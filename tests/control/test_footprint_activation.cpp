// Footprint activation (control/footprint_activation.hpp): only the deltas under the object
// run their gait; the others park, and the switch is continuous in position and velocity.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_support.hpp"

namespace da = deltaarray;

namespace footprint_activation_test {

using Grid = da::HexGrid<8, 8>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField>;

const da::ObjectSpec kPlate = da::ObjectSpec::cuboid(0.1047, 0.1047, 0.01, 0.1);

Controller controller() {
  return Controller(Grid{}, da::TwoPhase{}, da::Ellipse({0.008, 0.004, 0.5}),
                    da::UniformField::fromAngle(0.4, 0.05));
}

bool under(const Controller& c, int i, const da::Vec2& center, double yaw, double margin = 0.0) {
  return kPlate.footprintSignedDistance(center, yaw, c.center(i)) >= margin;
}

TEST(FootprintActivation, DeltasUnderTheFootprintRunTheGaitTheOthersPark) {
  Controller plain = controller(), active = controller();
  active.setActivation(da::FootprintActivation(kPlate));
  const da::Vec2 center = plain.grid().bounds().center();
  const double yaw = 0.3;
  active.observeObject(0.0, center, yaw, true);
  da::PointMatrix p0 = plain.makeSetpointMatrix(), p1 = p0, v0 = p0, v1 = p0;
  int inside = 0;
  for (double t : {0.0, 0.13, 0.77}) {
    plain.setpoints(t, p0, v0);
    const da::TickReport report = active.setpoints(t, p1, v1);
    inside = 0;
    for (int i = 0; i < Grid::kSize; ++i) {
      if (under(plain, i, center, yaw)) {
        ++inside;
        EXPECT_EQ(p1.row(i), p0.row(i)) << i;
        EXPECT_EQ(v1.row(i), v0.row(i)) << i;
      } else {
        const da::Vec3 parked = plain.restPoint(i) - da::Vec3(0, 0, 0.010);
        EXPECT_EQ(p1.row(i), parked.transpose()) << i;
        EXPECT_EQ(v1.row(i).norm(), 0.0) << i;
      }
    }
    EXPECT_EQ(report.parked, Grid::kSize - inside);
    EXPECT_EQ(report.blending, 0);
  }
  EXPECT_GE(inside, 6);  // a plate of 9 cell areas covers about 9 centres
  EXPECT_LE(inside, 12);
}

TEST(FootprintActivation, ActivationWeightIsTheParkingTheTickApplies) {
  Controller plain = controller(), active = controller();
  active.setActivation(da::FootprintActivation(kPlate));
  const da::Vec2 center = active.grid().bounds().center();
  active.observeObject(0.0, center, 0.3, true);
  da::PointMatrix p = active.makeSetpointMatrix(), v = p;
  const da::TickReport report = active.setpoints(0.2, p, v);
  int parked = 0;
  for (int i = 0; i < Grid::kSize; ++i) {
    EXPECT_EQ(plain.activationWeight(i, 0.2), 1.0) << i;  // no activation: every delta runs
    const double w = active.activationWeight(i, 0.2);
    EXPECT_EQ(w, under(active, i, center, 0.3) ? 1.0 : 0.0) << i;
    parked += w == 0.0;
  }
  EXPECT_EQ(parked, report.parked);
  EXPECT_THROW(active.activationWeight(-1, 0.2), da::invalid_argument);
  EXPECT_THROW(active.activationWeight(Grid::kSize, 0.2), da::invalid_argument);
  EXPECT_THROW(active.activationWeight(0, std::numeric_limits<double>::quiet_NaN()),
               da::invalid_argument);
}

TEST(FootprintActivation, SwitchingBlendsContinuouslyAndVelocitiesAreTheDerivative) {
  Controller c = controller();
  da::FootprintActivationOptions options;
  options.blendTime = 0.4;
  c.setActivation(da::FootprintActivation(kPlate, options));
  const da::Vec2 a = c.grid().bounds().center(), b = a + da::Vec2(0.03, 0.01);
  c.observeObject(0.0, a, 0.0, true);
  c.observeObject(1.0, b, 0.0);  // some deltas start to park, others to join
  int joining = 0, leaving = 0;
  for (int i = 0; i < Grid::kSize; ++i) {
    joining += !under(c, i, a, 0.0) && under(c, i, b, 0.0);
    leaving += under(c, i, a, 0.0) && !under(c, i, b, 0.0);
  }
  ASSERT_GT(joining, 0);
  ASSERT_GT(leaving, 0);
  da::PointMatrix p = c.makeSetpointMatrix(), v = p, pp = p, pm = p, vd = p;
  const double h = 1e-6;
  double worstJump = 0.0;
  for (double t = 1.0; t < 1.5; t += 0.01) {
    const da::TickReport r = c.setpoints(t, p, v);
    if (t > 1.0 + 1e-9 && t < 1.4 - 1e-9) {
      EXPECT_EQ(r.blending, joining + leaving) << t;
    }
    c.setpoints(t + h, pp, vd);
    c.setpoints(t - h, pm, vd);
    const da::PointMatrix fd = (pp - pm) / (2 * h);
    EXPECT_LT((fd - v).cwiseAbs().maxCoeff(), 1e-6) << "t " << t;
    worstJump = std::max(worstJump, (pp - p).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worstJump, 1e-6);  // no step anywhere: speeds stay below 1 m/s
  // After the blend the new set runs its gait, the old one is parked.
  const da::TickReport done = c.setpoints(1.45, p);
  EXPECT_EQ(done.blending, 0);
  for (int i = 0; i < Grid::kSize; ++i)
    EXPECT_EQ(c.activation().targetActive(i), under(c, i, b, 0.0)) << i;
}

TEST(FootprintActivation, TheMarginMovesTheBoundaryInwardOrOutward) {
  for (double margin : {-0.01, 0.0, 0.01}) {
    Controller c = controller();
    da::FootprintActivationOptions options;
    options.margin = margin;
    c.setActivation(da::FootprintActivation(kPlate, options));
    const da::Vec2 center = c.grid().bounds().center() + da::Vec2(0.004, -0.007);
    c.observeObject(0.0, center, 0.9, true);
    for (int i = 0; i < Grid::kSize; ++i)
      EXPECT_EQ(c.activation().targetActive(i), under(c, i, center, 0.9, margin))
          << "margin " << margin << " delta " << i;
  }
}

TEST(FootprintActivation, WithoutActivationObservationsChangeNothing) {
  Controller plain = controller(), observed = controller();
  observed.observeObject(0.0, da::Vec2(5, 5), 0.0, true);  // disabled: ignored, not checked
  da::PointMatrix p0 = plain.makeSetpointMatrix(), p1 = p0;
  plain.setpoints(0.3, p0);
  const da::TickReport r = observed.setpoints(0.3, p1);
  EXPECT_EQ(p0, p1);
  EXPECT_EQ(r.parked, 0);
}

TEST(FootprintActivation, RejectsBadInput) {
  Controller c = controller();
  da::FootprintActivationOptions deep;
  deep.parkDepth = 0.02;  // below the default workspace floor (-15 mm)
  da::test::expectInvalid([&] { c.setActivation(da::FootprintActivation(kPlate, deep)); },
                          "ArrayController::setActivation: parkDepth 0.02 m puts delta 0's parked "
                          "fingertip outside its workspace");
  da::FootprintActivationOptions bad;
  bad.blendTime = 0.0;
  da::test::expectInvalid([&] { da::FootprintActivation(kPlate, bad); },
                          "FootprintActivation: blendTime (s)");
  bad = {};
  bad.margin = da::test::kNaN;
  da::test::expectInvalid([&] { da::FootprintActivation(kPlate, bad); },
                          "FootprintActivation: margin (m)");
  c.setActivation(da::FootprintActivation(kPlate));
  da::test::expectInvalid([&] { c.observeObject(0.0, da::Vec2(da::test::kNaN, 0), 0.0); },
                          "FootprintActivation::observe: expected a finite pose, got (nan, 0, 0)");
  da::test::expectInvalid([&] { c.observeObject(0.0, da::Vec2(0.1, 0.1), da::test::kInf); },
                          "FootprintActivation::observe: expected a finite pose");
  da::test::expectInvalid([&] { c.observeObject(0.0, da::Vec2(2.0, 2.0), 0.0); },
                          "FootprintActivation::observe: the footprint at (2, 2) m, heading 0 "
                          "rad covers no delta centre by the margin of 0 m");
}

}  // namespace footprint_activation_test
