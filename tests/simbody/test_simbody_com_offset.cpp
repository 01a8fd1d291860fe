// Objects whose centre of mass is off the geometric centre (ObjectSpec::comOffset, issue 14,
// item 4): the mass sits at the offset, the contact geometry and the sampled position stay on
// the shape's geometric centre.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace simbody_com_offset_test {

using namespace deltaarray;
using deltaarray::test::FakeController;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Grid = HexGrid<8, 8>;
using Controller = FakeController<Grid>;

Controller still(const Grid& grid) {
  return deltaarray::test::stillFingertips(grid);
}

// Five still fingertips in one row along world x through the array's centre, 2 cm apart, the
// others 0.2 m down (out of reach): a knife edge under the plate's geometric centre.
Controller row(const Grid& grid) {
  const Vec2 c = grid.bounds().center();
  return Controller(grid, [=](double, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < Grid::kSize; ++i) {
      if (i < 5)
        P.row(i) << c.x() + 0.02 * (i - 2), c.y(), 0.0;
      else
        P.row(i) << grid.center(i).x(), grid.center(i).y(), -0.2;
      V.row(i).setZero();
    }
  });
}

// Tight integration: the resting balance without the default integrator's chatter.
simbody::EngineOptions tight() {
  simbody::EngineOptions o;
  o.integrator = simbody::IntegratorKind::kRungeKuttaMerson;
  o.accuracy = 1e-4;
  return o;
}

RolloutResult rest(const ObjectSpec& plate, const Vec2& start, int ticks, bool record,
                   const simbody::EngineOptions& options) {
  const Grid grid(0.0375);
  Controller ctrl = still(grid);
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(plate), options);
  RolloutRequest rq;
  rq.start.position = start;
  rq.start.yaw = 0.2;
  rq.ticks = ticks;
  rq.recordFingertips = record;
  return sim.rollout(rq);
}

TEST(SimbodyComOffset, ContactsBalanceGravityWithNoMomentAboutTheOffsetCentreOfMass) {
  const Grid grid(0.0375);
  const ObjectSpec uniform = nineCellSquare(grid);
  // 10 % of the side along body x, 5 % along body y.
  const Vec3 c(0.1 * uniform.sizeX, -0.05 * uniform.sizeY, 0.0);
  const ObjectSpec plate = uniform.withComOffset(c);
  const RolloutResult r = rest(plate, grid.bounds().center(), 20, true, tight());
  ASSERT_TRUE(r.ok()) << r.message;
  const ObjectSample& s = r.trajectory.back();
  const FingertipFrame& f = r.fingertips.back();
  const Vec3 weight = plate.mass * 9.81 * Vec3::UnitZ();
  const Mat3 R = s.orientation.toRotationMatrix();
  const Vec3 com = s.position + R * c;  // world centre of mass
  Vec3 force = Vec3::Zero(), aboutCom = Vec3::Zero(), aboutCentre = Vec3::Zero();
  for (int i = 0; i < f.size(); ++i) {
    if (!f.touching(i)) continue;
    const Vec3 fi = f.forces.row(i).transpose(), pi = f.points.row(i).transpose();
    force += fi;
    aboutCom += (pi - com).cross(fi);
    aboutCentre += (pi - s.position).cross(fi);
  }
  EXPECT_GE(f.contacts(), 3);
  // Newton: the contacts carry the weight.
  EXPECT_LT((force - weight).norm(), 0.005 * weight.norm()) << force.transpose();
  // Euler: no moment about the centre of mass; about the geometric centre the contacts hold
  // the weight's moment (c x m g, 1.1e-2 N m here), so a plate with its mass at the centre
  // would fail both checks.
  const double scale = (R * c).cross(weight).norm();
  EXPECT_LT(aboutCom.norm(), 0.01 * scale) << aboutCom.transpose();
  EXPECT_LT((aboutCentre - (R * c).cross(weight)).norm(), 0.01 * scale) << aboutCentre.transpose();
  // It rests level, not leaning towards its heavy side.
  EXPECT_GT(R(2, 2), std::cos(0.01));
}

TEST(SimbodyComOffset, TheSampledPositionIsTheGeometricCentre) {
  const Grid grid(0.0375);
  const ObjectSpec uniform = nineCellSquare(grid);
  const ObjectSpec plate = uniform.withComOffset(Vec3(0.1 * uniform.sizeX, 0.0, 0.0));
  const Vec2 start = grid.bounds().center() + Vec2(0.004, -0.003);
  // Tight integration: the default integrator's settling chatter moves even a uniform plate
  // by 0.3 mm (restDrift in test_simbody_physics.cpp).
  const RolloutResult r = rest(plate, start, 20, false, tight());
  ASSERT_TRUE(r.ok()) << r.message;
  // At t = 0 exactly where asked; at rest within friction creep (50 um) of it: the centre of
  // mass, 1 cm away along the heading, is not what is reported.
  EXPECT_EQ(r.trajectory.front().position.head<2>(), start);
  const ObjectSample& last = r.trajectory.back();
  EXPECT_LT((last.position.head<2>() - start).norm(), 5e-5) << last.position.transpose();
  // Resting on the fingertip tops: the geometric centre half a thickness above them.
  const double top = 0.006 + 0.5 * plate.thickness;
  EXPECT_LT(last.position.z(), top);
  EXPECT_GT(last.position.z(), top - 1e-4);
  EXPECT_LT(last.linearVelocity.norm(), 1e-4);
}

// The plate on a row of fingertips along x under its geometric centre, its mass offset by
// @p cy (body y = world y at yaw 0): how far its +y edge ends below its -y edge, m.
double tipDrop(double cy, RolloutStatus* status = nullptr, ObjectTrajectory* path = nullptr) {
  const Grid grid(0.0375);
  const ObjectSpec plate = nineCellSquare(grid).withComOffset(Vec3(0.0, cy, 0.0));
  Controller ctrl = row(grid);
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(plate));
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = 10;  // 0.5 s
  const RolloutResult r = sim.rollout(rq);
  if (status) *status = r.status;
  if (path) *path = r.trajectory;
  EXPECT_TRUE(r.ok() || r.status == RolloutStatus::kTipped) << r.message;
  const ObjectSample& s = r.trajectory.back();
  const Mat3 R = s.orientation.toRotationMatrix();
  const Vec3 edge = R * Vec3(0.0, 0.5 * plate.sizeY, 0.0);
  return (s.position - edge).z() - (s.position + edge).z();
}

TEST(SimbodyComOffset, APlateOnARowUnderItsCentreTipsTowardsItsCentreOfMass) {
  const double side = nineCellSquare(Grid(0.0375)).sizeY;
  RolloutStatus status = RolloutStatus::kOk;
  // Heavy side +y: the +y edge goes down (by more than 2 cm of its 10 cm width), and mirrored.
  const double plus = tipDrop(0.1 * side, &status);
  EXPECT_GT(plus, 0.02);
  const double minus = tipDrop(-0.1 * side);
  EXPECT_LT(minus, -0.02);
  EXPECT_NEAR(plus, -minus, 1e-3 * std::abs(plus));  // the same physics mirrored
  // Balanced on the row, the uniform plate stays level.
  const double level = tipDrop(0.0, &status);
  EXPECT_EQ(status, RolloutStatus::kOk);
  EXPECT_LT(std::abs(level), 1e-3);
}

TEST(SimbodyComOffset, DeterministicAndContinuousInTheOffset) {
  const Grid grid(0.0375);
  const ObjectSpec uniform = nineCellSquare(grid);
  ObjectTrajectory a, b;
  tipDrop(0.1 * uniform.sizeY, nullptr, &a);
  tipDrop(0.1 * uniform.sizeY, nullptr, &b);
  EXPECT_TRUE(a == b);  // bit for bit
  // A vanishing offset takes the offset branch of the mass properties yet rests as the
  // uniform plate does (on the full array: the knife edge above would amplify it), to within
  // what the adaptive integrator's different step choices leave (microns).
  const Vec2 start = grid.bounds().center();
  const RolloutResult zero = rest(uniform, start, 12, false, tight());
  const RolloutResult tiny =
      rest(uniform.withComOffset(Vec3(1e-9, -1e-9, 0.0)), start, 12, false, tight());
  ASSERT_TRUE(zero.ok() && tiny.ok());
  ASSERT_EQ(zero.trajectory.size(), tiny.trajectory.size());
  for (std::size_t k = 0; k < zero.trajectory.size(); ++k) {
    const ObjectSample &z = zero.trajectory[k], &t = tiny.trajectory[k];
    EXPECT_LT((z.position - t.position).norm(), 1e-5) << "at tick " << k;
    EXPECT_LT(z.orientation.angularDistance(t.orientation), 1e-4) << "at tick " << k;
  }
}

TEST(SimbodyComOffset, AZeroOffsetIsTheUniformObjectBitForBit) {
  const Grid grid(0.0375);
  const ObjectSpec uniform = nineCellSquare(grid);
  const RolloutResult a = rest(uniform, grid.bounds().center(), 6, false, {});
  const RolloutResult b =
      rest(uniform.withComOffset(Vec3::Zero()), grid.bounds().center(), 6, false, {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(a.trajectory == b.trajectory);
}

}  // namespace simbody_com_offset_test
