// ObjectSpec holding a polygon PlanarShape (issue 27): every query answers from the shape.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "deltaarray/control/control.hpp"
#include "deltaarray/field/field.hpp"
#include "deltaarray/gait/gait.hpp"
#include "deltaarray/geometry/geometry.hpp"
#include "deltaarray/grid/grid.hpp"
#include "deltaarray/sim/sim.hpp"
#include "deltaarray/trajectory/trajectory.hpp"
#include "kinematic_engine.hpp"

// A named namespace: test_sim is a unity build.
namespace sim_polygon_object_test {

using namespace deltaarray;

const ObjectSpec& star() {
  static const ObjectSpec s = ObjectSpec::shaped(benchmarkShape("star"));
  return s;
}

// The message of the deltaarray::invalid_argument that f throws ("" if none).
template <typename F>
std::string thrownBy(F&& f) {
  try {
    f();
  } catch (const invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SimPolygonObject, QueriesAnswerFromTheShape) {
  const ObjectSpec& o = star();
  const PlanarShape& shape = *o.planarShape;
  ASSERT_EQ(o.shape, ObjectShape::kPolygon);
  EXPECT_EQ(o.footprintArea(), shape.area());
  EXPECT_EQ(o.footprintCircumradius(), shape.boundingRadius());
  EXPECT_EQ(o.inertia(), shape.inertia());
  EXPECT_EQ(o.inertiaAboutGeometricCentre(), shape.inertia());  // no comOffset
  // Principal moments: the eigenvalues of the inertia (its trace, and Izz among them).
  const Vec3 p = o.principalInertia();
  EXPECT_NEAR(p.sum(), shape.inertia().trace(), 1e-15);
  EXPECT_NEAR((p.array() - shape.inertia()(2, 2)).abs().minCoeff(), 0.0, 1e-15);
  EXPECT_NE(o.footprintDescription().find("polygon footprint of 10 vertices"), std::string::npos)
      << o.footprintDescription();
  const std::vector<Vec2> outline = o.footprintOutline(Vec2(0.1, 0.2), 0.3);
  ASSERT_EQ(outline.size(), 10u);
  EXPECT_TRUE(outline[3].isApprox(Vec2(0.1, 0.2) +
                                  Eigen::Rotation2Dd(0.3) * Vec2(shape.vertices().col(3))));
  std::mt19937 rng(27);
  std::uniform_real_distribution<double> u(-0.12, 0.12), a(-3.2, 3.2);
  int inside = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 local(u(rng), u(rng));
    EXPECT_EQ(o.footprintSignedDistanceLocal(local), shape.signedDistance(local));
    const Vec2 c(u(rng), u(rng));
    const double yaw = a(rng);
    const Vec2 world = c + Eigen::Rotation2Dd(yaw) * local;
    EXPECT_NEAR(o.footprintSignedDistance(c, yaw, world), shape.signedDistance(local), 1e-15);
    if (std::abs(shape.signedDistance(local)) > 1e-12) {
      EXPECT_EQ(o.footprintContains(c, yaw, world), shape.contains(local));
    }
    inside += shape.contains(local);
  }
  EXPECT_GT(inside, 100);  // both sides of the outline were tried
}

TEST(SimPolygonObject, SphereContactIsTheShapes) {
  const ObjectSpec& o = star();
  std::mt19937 rng(2727);
  std::uniform_real_distribution<double> u(-0.11, 0.11), z(-0.015, 0.015);
  int touching = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 centre(u(rng), u(rng), z(rng));
    const SphereContact a = sphereObjectContact(o, centre, 0.006);
    const SphereContact b = sphereShapeContact(*o.planarShape, centre, 0.006);
    ASSERT_EQ(a.touching, b.touching);
    EXPECT_EQ(a.depth, b.depth);
    EXPECT_EQ(a.normal, b.normal);
    EXPECT_EQ(a.point, b.point);
    touching += a.touching;
  }
  EXPECT_GT(touching, 100);
}

TEST(SimPolygonObject, SweptTestFollowsTheOutlineNotItsBoundingSquare) {
  const ObjectSpec& o = star();
  // An inner corner of the star (between two tips) and the notch beyond it: outside the
  // outline, inside its bounding square (sizeX = sizeY = 2 bounding radius).
  const double notch = kPi / 2.0 + kPi / 5.0;  // the inner corner between the +y tip and the next
  const Vec2 dir(std::cos(notch), std::sin(notch));
  const Vec2 across(-dir.y(), dir.x());
  const Vec2 mid = 0.07 * dir;  // beyond the inner corner (37.74 mm), short of the tips (98.81)
  ASSERT_LT(o.footprintSignedDistanceLocal(mid), -0.005);
  const Vec3 a(mid.x() - 0.002 * across.x(), mid.y() - 0.002 * across.y(), 0.0);
  const Vec3 b(mid.x() + 0.002 * across.x(), mid.y() + 0.002 * across.y(), 0.0);
  EXPECT_FALSE(segmentMeetsGrownObject(o, a, b, 0.001));
  // Grown by more than the distance to the outline, the same segment meets it.
  EXPECT_TRUE(segmentMeetsGrownObject(o, a, b, -o.footprintSignedDistanceLocal(mid) + 0.001));
  // A segment through the body from one side to the other (ends outside) meets it.
  EXPECT_TRUE(segmentMeetsGrownObject(o, Vec3(0.0, -0.12, 0.0), Vec3(0.0, 0.12, 0.0), 0.0));
  // Above the faces (thickness 10 mm), the same segment does not.
  EXPECT_FALSE(segmentMeetsGrownObject(o, Vec3(0.0, -0.12, 0.008), Vec3(0.0, 0.12, 0.008), 0.0));
  EXPECT_TRUE(segmentMeetsGrownObject(o, Vec3(0.0, -0.12, 0.008), Vec3(0.0, 0.12, 0.008), 0.004));
}

TEST(SimPolygonObject, CentreOfMassMustLieInsideTheOutline) {
  const ObjectSpec& o = star();
  const double notch = kPi / 2.0 + kPi / 5.0;
  const Vec3 outside(0.06 * std::cos(notch), 0.06 * std::sin(notch), 0.0);
  const std::string m = thrownBy([&] { (void)o.withComOffset(outside); });
  EXPECT_NE(m.find("ObjectSpec: comOffset"), std::string::npos) << m;
  EXPECT_NE(m.find("polygon footprint"), std::string::npos) << m;
  const ObjectSpec shifted = o.withComOffset(Vec3(0.0, 0.05, 0.0));  // along the +y tip
  EXPECT_TRUE(shifted.hasComOffset());
}

TEST(SimPolygonObject, ACopySharesTheOutlineAndACircleIsADisk) {
  const ObjectSpec copy = star();
  EXPECT_EQ(copy.planarShape.get(), star().planarShape.get());
  const ObjectSpec disc = ObjectSpec::shaped(benchmarkShape("disc"));
  EXPECT_EQ(disc.shape, ObjectShape::kDisk);
  EXPECT_EQ(disc.radius(), benchmarkShape("disc").radius());
  EXPECT_EQ(disc.planarShape, nullptr);
}

TEST(SimPolygonObject, AShapeAndItsKindMustAgree) {
  ObjectSpec none = star();
  none.planarShape = nullptr;
  EXPECT_NE(thrownBy([&] { none.validate(); }).find("needs a polygon planarShape"),
            std::string::npos);
  ObjectSpec box = ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);
  box.planarShape = star().planarShape;
  EXPECT_NE(thrownBy([&] { box.validate(); }).find("only a kPolygon object holds a planarShape"),
            std::string::npos);
  ObjectSpec heavier = star();
  heavier.mass = 0.2;
  EXPECT_NE(thrownBy([&] { heavier.validate(); }).find("thickness and mass must be"),
            std::string::npos);
}

// Level fingertips at z = 0 on the 8x8 array, fingertip 0 moved to `raised` when set.
class RaisedTip {
 public:
  using Grid = HexGrid<8, 8>;
  const Grid& grid() const { return grid_; }
  void setpoints(double, PointMatrix& P, PointMatrix& V) const {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << grid_.center(i).x(), grid_.center(i).y(), 0.0;
      V.row(i).setZero();
    }
    if (raise) P.row(0) = raised.transpose();
  }
  bool raise = false;
  Vec3 raised = Vec3::Zero();

 private:
  Grid grid_{0.0375};
};

// The start placement rests the polygon on the fingertips under its outline: not on one in
// a notch of the star (inside its bounding square), on one under its body.
TEST(SimPolygonObject, StartsRestingOnTheFingertipsUnderTheOutline) {
  World world;
  world.object = star();
  const double r = world.fingertipRadius, h = world.object.thickness;
  RaisedTip ctrl;
  const Vec2 c = ctrl.grid().bounds().center();
  ArraySimulator<RaisedTip, test::KinematicEngine> sim(ctrl, world);
  ObjectStart start;
  start.position = c;
  const double notch = kPi / 2.0 + kPi / 5.0;
  const Vec2 inNotch = 0.07 * Vec2(std::cos(notch), std::sin(notch));
  ASSERT_GT(-world.object.footprintSignedDistanceLocal(inNotch), 2.0 * r);
  ctrl.raise = true;
  ctrl.raised = Vec3(c.x() + inNotch.x(), c.y() + inNotch.y(), 0.004);
  EXPECT_NEAR(sim.startState(start).position.z(), r + 0.5 * h, 1e-15);
  ctrl.raised = Vec3(c.x(), c.y() + 0.05, 0.004);  // under the +y tip
  EXPECT_NEAR(sim.startState(start).position.z(), 0.004 + r + 0.5 * h, 1e-15);
  ctrl.raise = false;
  RolloutRequest rq;
  rq.start.position = c;
  rq.ticks = 3;
  const RolloutResult result = sim.rollout(rq);
  EXPECT_TRUE(result.ok()) << result.message;
}

// On the kinematic engine too a centred rectangle given as a polygon carries as the cuboid
// does, bit for bit: 1 s of the 2-phase uniform-field gait (as tests/simbody's), whose support
// follows the fingertips under the footprint (the shape's signed distance,
// closestOutlinePoint's foot p - d n: exact beside a side wall, as the box's excess is).
TEST(SimPolygonObject, ARectangleCarriesAsTheCuboidOnTheKinematicEngine) {
  using Grid = HexGrid<8, 8>;
  using Gait = ArrayController<Grid, TwoPhase, Ellipse, UniformField>;
  const Grid grid(0.0375);
  const double side = std::sqrt(9.0 * grid.cellArea()), h = 0.5 * side;
  Polygon2 v(2, 4);
  v << -h, h, h, -h, -h, -h, h, h;
  auto carry = [&](const ObjectSpec& object) {
    ControllerOptions o;
    o.restHeight = 0.002;
    Gait ctrl(grid, TwoPhase{}, Ellipse(EllipseParams{0.008, 0.004, 0.5}),
              UniformField::fromAngle(0.0, 0.03), o);
    World world;
    world.object = object;
    ArraySimulator<Gait, test::KinematicEngine> sim(ctrl, world);
    RolloutRequest rq;
    rq.start.position = grid.bounds().center() - Vec2(0.03, 0.0);
    rq.ticks = 20;
    return sim.rollout(rq);
  };
  const RolloutResult box = carry(ObjectSpec::cuboid(side, side, 0.01, 0.1));
  const RolloutResult poly = carry(ObjectSpec::shaped(PlanarShape::polygon(v, 0.01, 0.1, 4)));
  ASSERT_TRUE(box.ok()) << box.message;
  ASSERT_TRUE(poly.ok()) << poly.message;
  EXPECT_EQ(box.steps, poly.steps);
  EXPECT_TRUE(box.trajectory == poly.trajectory);  // every field of every sample, bit for bit
  // The gait did carry it.
  EXPECT_GT(box.trajectory.back().position.x() - box.trajectory.front().position.x(), 0.005);
}

}  // namespace sim_polygon_object_test
