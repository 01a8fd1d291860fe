// Designed walls (tasks/wall_design.hpp): tips placed on a segment, the corner fixture, and
// bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "deltaarray/geometry/geometry.hpp"
#include "deltaarray/grid/grid.hpp"
#include "deltaarray/sim/sim.hpp"
#include "deltaarray/tasks/tasks.hpp"

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace wall_design_test {

using namespace deltaarray;
using Grid = HexGrid8x8;
constexpr double kTip = 0.006;

ObjectSpec plate(const Grid& grid) {
  const double side = std::sqrt(9.0 * grid.cellArea());
  return ObjectSpec::cuboid(side, side, 0.01, 0.1);
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const invalid_argument& e) {
    return e.what();
  }
  return "";
}

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

TEST(RaiseWallTips, TipsStandOnTheSegmentWithinReachAndApart) {
  const Grid grid;
  WallMask mask(Grid::kSize);
  const Vec2 a(0.05, 0.11), b(0.23, 0.14);
  const WallTipOptions o;
  const int n = raiseWallTips(grid, mask, a, b, o);
  EXPECT_GE(n, 5);
  EXPECT_EQ(n, mask.count());
  for (int i = 0; i < Grid::kSize; ++i) {
    if (!mask.raised(i)) continue;
    const Vec2 tip = grid.center(i) + mask.offset(i);
    EXPECT_LT(distanceToSegment(tip, a, b), 1e-12) << "delta " << i;
    EXPECT_LE(mask.offset(i).norm(), o.reach * grid.spacing() + 1e-12);
    for (int j = i + 1; j < Grid::kSize; ++j) {
      if (mask.raised(j)) {
        EXPECT_GE((grid.center(j) + mask.offset(j) - tip).norm(), o.minGap - 1e-12);
      }
    }
  }
}

TEST(RaiseWallTips, BadInputNamesTheFunctionAndTheValue) {
  const Grid grid;
  WallMask mask(Grid::kSize);
  const Vec2 p(0.1, 0.1);
  EXPECT_NE(errorOf([&] { raiseWallTips(grid, mask, p, p); }).find("zero length"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { raiseWallTips(grid, mask, p, Vec2(NAN, 0.1)); }).find("raiseWallTips"),
            std::string::npos);
  const std::string off = errorOf([&] { raiseWallTips(grid, mask, Vec2(1, 1), Vec2(1.2, 1)); });
  EXPECT_NE(off.find("off the array"), std::string::npos) << off;
  WallTipOptions far;
  far.reach = 0.7;
  EXPECT_NE(errorOf([&] { raiseWallTips(grid, mask, p, p + Vec2(0.05, 0), far); }).find("reach"),
            std::string::npos);
  WallMask small(3);
  EXPECT_NE(errorOf([&] { raiseWallTips(grid, small, p, p + Vec2(0.05, 0)); }).find("mask"),
            std::string::npos);
  EXPECT_EQ(mask.count(), 0);  // nothing raised by a refused call
}

// Every tip of a complete fixture stands tipRadius + clearance outside the footprint at the
// goal or farther, the nearest exactly there (touching the faces it holds).
void expectSeatsAgainstFaces(const Grid& grid, const CornerWalls& w, const ObjectSpec& object,
                             double yaw, const CornerWallOptions& o) {
  double nearest = -1e9;
  for (int i = 0; i < Grid::kSize; ++i) {
    if (!w.mask.raised(i)) continue;
    const double d = object.footprintSignedDistance(w.goal, yaw, grid.center(i) + w.mask.offset(i));
    EXPECT_LE(d, -(kTip + o.clearance) + 1e-12) << "delta " << i;
    nearest = std::max(nearest, d);
  }
  EXPECT_NEAR(nearest, -(kTip + o.clearance), 1e-9);
}

TEST(CornerWalls, TwoWallsAgainstTheLeadingFacesAndTheAttractorBehindTheCorner) {
  const Grid grid;
  const ObjectSpec object = plate(grid);
  const CornerWallOptions o;
  for (double yaw : {0.0, 0.3}) {
    const Vec2 start(0.06, 0.05), goal(0.15, 0.12);
    const CornerWalls w = cornerWalls(grid, start, goal, object, yaw, kTip, o);
    ASSERT_TRUE(w.complete()) << "yaw " << yaw;
    expectSeatsAgainstFaces(grid, w, object, yaw, o);
    EXPECT_FALSE(wallTouchesFootprint(grid, w.mask, object, start, yaw, kTip, 0.0));
    // The attractor lies beyond both faces: it pushes the object into the corner.
    const Vec2 ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
    const Vec2 d = w.attractorCenter - goal;
    EXPECT_GT(std::abs(d.dot(ex)), 0.5 * object.sizeX + kTip);
    EXPECT_GT(std::abs(d.dot(ey)), 0.5 * object.sizeY + kTip);
    EXPECT_GT(d.dot(goal - start), 0.0);
  }
}

TEST(CornerWalls, AWallTheArrayCannotHoldIsLeftOutAndTheAttractorStopsAtTheGoal) {
  const Grid grid;
  const ObjectSpec object = plate(grid);
  const Box2 b = grid.bounds();
  // Goal close to the +x border, approached along +x: no delta reaches the x face's wall.
  const Vec2 goal(b.max().x() - 0.5 * object.sizeX - 0.005, b.center().y());
  const CornerWalls w = cornerWalls(grid, goal - Vec2(0.12, 0.03), goal, object, 0.0, kTip);
  EXPECT_FALSE(w.wallX);
  EXPECT_TRUE(w.wallY);
  EXPECT_NEAR(w.attractorCenter.x(), goal.x(), 1e-12);
}

TEST(CornerWalls, BadInputNamesTheFunctionAndTheValue) {
  const Grid grid;
  const ObjectSpec object = plate(grid);
  const Vec2 p(0.1, 0.1);
  EXPECT_NE(errorOf([&] { cornerWalls(grid, p, p, object, 0.0, kTip); }).find("must differ"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { cornerWalls(grid, p, Vec2(0.2, 0.2), object, NAN, kTip); }).find("yaw"),
            std::string::npos);
  // A polygon or a circle has no pair of faces to seat against: refused by its kind, not
  // taken for its box.
  const std::string needs =
      "cornerWalls: the corner fixture needs a cuboid object (two faces at right angles to seat "
      "against), got a ";
  EXPECT_EQ(errorOf([&] {
              cornerWalls(grid, p, Vec2(0.2, 0.2), ObjectSpec::shaped(benchmarkShape("star")), 0.0,
                          kTip);
            }).rfind(needs + "polygon: polygon footprint of 10 vertices", 0),
            0u);
  EXPECT_EQ(errorOf([&] {
              cornerWalls(grid, p, Vec2(0.2, 0.2), ObjectSpec::shaped(benchmarkShape("disc")), 0.0,
                          kTip);
            }).rfind(needs + "circle: disk footprint of radius", 0),
            0u);
  EXPECT_NE(
      errorOf([&] { cornerWalls(grid, p, Vec2(0.2, 0.2), object, 0.0, -1.0); }).find("tipRadius"),
      std::string::npos);
  CornerWallOptions o;
  o.minTips = 0;
  EXPECT_NE(
      errorOf([&] { cornerWalls(grid, p, Vec2(0.2, 0.2), object, 0.0, kTip, o); }).find("minTips"),
      std::string::npos);
}

TEST(SampleCornerWallTask, CompleteFixturesClearOfTheStartAndSeeded) {
  const Grid grid;
  const ObjectSpec object = plate(grid);
  const TaskRegion region(grid, 0.5 * object.sizeX + 0.005);
  int found = 0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    Rng a(Rng::derive(5, k)), b(Rng::derive(5, k));
    const auto t = sampleCornerWallTask(grid, region, a, 0.11, object, 0.0, kTip, 0.003);
    const auto u = sampleCornerWallTask(grid, region, b, 0.11, object, 0.0, kTip, 0.003);
    ASSERT_EQ(t.has_value(), u.has_value());
    if (!t) continue;
    ++found;
    EXPECT_EQ(t->start, u->start);
    EXPECT_EQ(t->walls.goal, u->walls.goal);
    EXPECT_TRUE(t->walls.complete());
    EXPECT_GE((t->walls.goal - t->start).norm(), 0.11);
    EXPECT_FALSE(wallTouchesFootprint(grid, t->walls.mask, object, t->start, 0.0, kTip, 0.003));
  }
  EXPECT_GE(found, 18);
}

// A polygon is refused before any draw, by its kind: a draw that fails for distance alone
// (here every one: 1 m apart on a 0.3 m array) never reached the design's check, and the
// sampler returned nothing, as if unlucky.
TEST(SampleCornerWallTask, APolygonOrCircleIsRefusedBeforeAnyDraw) {
  const Grid grid;
  const TaskRegion region(grid, 0.06);
  for (const char* name : {"cross", "disc"}) {
    const ObjectSpec object = ObjectSpec::shaped(benchmarkShape(name));
    Rng rng(3);
    const std::string e =
        errorOf([&] { sampleCornerWallTask(grid, region, rng, 1.0, object, 0.0, kTip, 0.003); });
    EXPECT_EQ(e.rfind("sampleCornerWallTask: the corner fixture needs a cuboid object", 0), 0u)
        << name << ": " << e;
    EXPECT_NE(e.find(std::string("got a ") + (object.planarShape ? "polygon" : "circle")),
              std::string::npos)
        << e;
  }
}

TEST(CornerWalls, AWallThroughTheStartFootprintIsRefused) {
  const Grid grid;
  const ObjectSpec object = plate(grid);
  // An object just inside the fixture's corner: its walls would stand on it. (cornerWalls
  // runs this check for the start; its walls lead the start, so only a start at the goal
  // itself can trip it.)
  const Vec2 goal(0.15, 0.12);
  const CornerWalls w = cornerWalls(grid, Vec2(0.06, 0.05), goal, object, 0.0, kTip);
  const std::string e = errorOf([&] {
    checkWallsClear(grid, w.mask, object, w.corner - Vec2(0.03, 0.03), 0.0, kTip, "here");
  });
  EXPECT_NE(e.find("here: wall delta"), std::string::npos) << e;
  EXPECT_NE(e.find("runs through the object"), std::string::npos) << e;
  EXPECT_EQ(errorOf([&] { checkWallsClear(grid, w.mask, object, goal, 0.0, kTip, "x"); }), "");
}

TEST(WallMaskFromScores, RaisesAboveTheThresholdAndRefusesNaN) {
  Eigen::VectorXd y(4);
  y << 0.2, 0.51, 0.5, 3.0;
  const WallMask m = WallMask::fromScores(y, 0.5);
  EXPECT_EQ(m.size(), 4);
  EXPECT_FALSE(m.raised(0));
  EXPECT_TRUE(m.raised(1));
  EXPECT_FALSE(m.raised(2));
  EXPECT_TRUE(m.raised(3));
  y[2] = NAN;
  EXPECT_NE(errorOf([&] { WallMask::fromScores(y, 0.5); }).find("WallMask::fromScores"),
            std::string::npos);
}

TEST(WallSampling, WallMaskRefusesAZeroLengthOrOffArrayWall) {
  const Grid grid;
  Wall w;
  w.a = w.b = Vec2(0.1, 0.1);
  w.cells = {3};
  EXPECT_NE(errorOf([&] { wallMask(grid, w); }).find("zero length"), std::string::npos);
  w.b = Vec2(0.2, 0.1);
  w.cells.clear();
  EXPECT_NE(errorOf([&] { wallMask(grid, w); }).find("off the array"), std::string::npos);
  w.cells = {3};
  w.a.x() = INFINITY;
  EXPECT_NE(errorOf([&] { wallMask(grid, w); }).find("wall.a"), std::string::npos);
}

// A synthetic record: a plate at rest, tilted 10 degrees, with one wall tip on its top face,
// one on a side face and one gait tip under it.
TEST(WallContacts, SitesTiltAndLargestForceFromARecord) {
  const ObjectSpec object = ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);
  WallMask walls(3);
  walls.raise(0);
  walls.raise(1);
  ObjectTrajectory traj;
  FingertipRecord rec;
  for (int k = 0; k < 40; ++k) {  // the 95th percentile of 40 tilts: the 39th, 0
    ObjectSample s;
    s.t = 0.05 * k;
    s.position = Vec3(0.0, 0.0, 0.02);
    const double a = k == 10 ? 10.0 * M_PI / 180.0 : 0.0;
    s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(a, Vec3::UnitX()));
    traj.push_back(s);
    FingertipFrame f = FingertipFrame::zero(3, s.t);
    const Mat3 R = s.orientation.toRotationMatrix();
    f.depths << 1e-4, (k == 10 ? 1e-4 : 0.0), 1e-4;
    f.points.row(0) = (s.position + R * Vec3(0.05, 0.0, 0.005)).transpose();  // top edge
    f.normals.row(0) = Vec3(1, 0, 0).transpose();
    f.forces.row(0) = -2.0 * f.normals.row(0);
    f.points.row(1) = (s.position + R * Vec3(-0.05, 0.0, 0.0)).transpose();  // side
    f.normals.row(1) = Vec3(-1, 0, 0).transpose();
    f.forces.row(1) = -3.0 * f.normals.row(1);
    f.points.row(2) = (s.position + R * Vec3(0.0, 0.0, -0.005)).transpose();  // under: gait
    f.normals.row(2) = Vec3(0, 0, -1).transpose();
    f.forces.row(2) = -9.0 * f.normals.row(2);
    rec.push_back(f);
  }
  const WallContactSummary c = summarizeWallContacts(walls, object, traj, rec);
  EXPECT_EQ(c.samples, 40);
  EXPECT_EQ(c.topSamples, 40);
  EXPECT_EQ(c.sideSamples, 1);
  EXPECT_EQ(c.bottomSamples, 0);  // the gait tip under the plate is not a wall
  EXPECT_NEAR(c.maxTilt, 10.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(c.tilt95, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.maxWallForce, 3.0);
  EXPECT_EQ(c.maxForceSite, ContactSite::kSide);
  rec.pop_back();
  EXPECT_NE(errorOf([&] {
              summarizeWallContacts(walls, object, traj, rec);
            }).find("one fingertip frame per sample"),
            std::string::npos);
}

}  // namespace wall_design_test
