// A polygon object (ObjectSpec::shaped, issue 27) in the Simbody engine: a rectangle given as a
// polygon carries as the cuboid does, and the benchmark star goes where the field points.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include <deltaarray/geometry/geometry.hpp>

#include "test_support.hpp"

// One namespace for the whole file, as in the unity-built test_simbody.
namespace simbody_polygon_test {

using namespace deltaarray;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Grid = HexGrid<8, 8>;
using Controller = ArrayController<Grid, TwoPhase, Ellipse, UniformField>;

const Grid kGrid(0.0375);

// The uniform-field gait along +x at 30 mm/s (as test_simbody_faults').
Controller fieldGait() {
  ControllerOptions o;
  o.restHeight = 0.002;
  return Controller(kGrid, TwoPhase{}, Ellipse(EllipseParams{0.008, 0.004, 0.5}),
                    UniformField::fromAngle(0.0, 0.03), o);
}

// A 1 s rollout of @p object under fieldGait(), starting left of the array's centre.
RolloutResult carry(const ObjectSpec& object) {
  Controller ctrl = fieldGait();
  const World world = worldOf(object);
  simbody::ArraySimulator<Controller> sim(ctrl, world);
  RolloutRequest rq;
  rq.start.position = kGrid.bounds().center() - Vec2(0.03, 0.0);
  rq.ticks = static_cast<int>(std::lround(1.0 / world.tickLength));
  return sim.rollout(rq);
}

// The 9-cell plate's rectangle as a polygon (counter-clockwise, centred on the origin).
ObjectSpec nineCellRectangle() {
  const ObjectSpec box = nineCellSquare(kGrid);
  const double hx = 0.5 * box.sizeX, hy = 0.5 * box.sizeY;
  Polygon2 v(2, 4);
  v << -hx, hx, hx, -hx, -hy, -hy, hy, hy;
  return ObjectSpec::shaped(PlanarShape::polygon(v, box.thickness, box.mass, 4));
}

// Largest distance between the positions (m) and orientations (rad) of @p a and @p b over
// their first @p samples samples.
std::pair<double, double> gap(const RolloutResult& a, const RolloutResult& b, std::size_t samples) {
  double position = 0.0, angle = 0.0;
  for (std::size_t k = 0; k < samples; ++k) {
    position = std::max(position, (a.trajectory[k].position - b.trajectory[k].position).norm());
    angle =
        std::max(angle, a.trajectory[k].orientation.angularDistance(b.trajectory[k].orientation));
  }
  return {position, angle};
}

// Not byte-equal: sphereShapeContact's closest point on a side wall is the foot on the edge,
// a + t (b - a), which can round the along-edge coordinate an ulp off the box code's clamp
// (within 1e-12 m, tests/geometry), its products of inertia round to 4e-21 kg m^2, not 0; and
// the gait's lifts and landings amplify an ulp ~10x per
// tick, so over 1 s not even the cuboid keeps 1e-9 m against itself with its side one ulp
// longer (3.5e-5 to 1.8e-4 m in five gaits measured). So: within 1e-9 m over the first 5 ticks
// (0.25 s, before the amplification; measured 1.8e-13 m), and the 1 s spread of the cuboid
// under a one-ulp change shown here as the reason.
TEST(SimbodyPolygon, ARectanglePolygonCarriesAsTheCuboidDoes) {
  const ObjectSpec cuboid = nineCellSquare(kGrid);
  const RolloutResult box = carry(cuboid);
  const RolloutResult poly = carry(nineCellRectangle());
  const RolloutResult ulp = carry(ObjectSpec::cuboid(cuboid.sizeX * (1.0 + 2e-16), cuboid.sizeY,
                                                     cuboid.thickness, cuboid.mass));
  ASSERT_TRUE(box.ok()) << box.message;
  ASSERT_TRUE(poly.ok()) << poly.message;
  ASSERT_TRUE(ulp.ok()) << ulp.message;
  ASSERT_EQ(box.trajectory.size(), poly.trajectory.size());
  const auto early = gap(box, poly, 6);  // t = 0 and ticks 1-5
  EXPECT_LT(early.first, 1e-9);
  EXPECT_LT(early.second, 1e-9);
  const auto late = gap(box, poly, box.trajectory.size());
  const auto spread = gap(box, ulp, box.trajectory.size());
  std::printf(
      "[ info ] rectangle polygon vs cuboid: %.3g m, %.3g rad over 0.25 s; %.3g m, %.3g "
      "rad over 1 s (the cuboid vs itself one ulp longer: %.3g m)\n",
      early.first, early.second, late.first, late.second, spread.first);
  EXPECT_GT(spread.first, 1e-9);  // why the 1 s comparison cannot hold 1e-9 m
  // Over 1 s the two carry the plate alike (a sanity bound, 1 mm, far above the ulp spread).
  EXPECT_LT(late.first, 1e-3);
  // The plate did move: the comparison is of a carried trajectory, not of one at rest.
  EXPECT_GT(box.trajectory.back().position.x() - box.trajectory.front().position.x(), 0.005);
}

TEST(SimbodyPolygon, TheStarGoesWhereTheUniformFieldPoints) {
  const RolloutResult r = carry(ObjectSpec::shaped(benchmarkShape("star")));
  ASSERT_TRUE(r.ok()) << r.message;
  const Vec3 d = r.trajectory.back().position - r.trajectory.front().position;
  std::printf("[ info ] the star moved (%.4f, %.4f) m in 1 s under a +x field of 0.03 m/s\n", d.x(),
              d.y());
  EXPECT_GT(d.x(), 0.005);                   // along the field (+x)
  EXPECT_LT(std::abs(d.y()), 0.25 * d.x());  // not across it
}

}  // namespace simbody_polygon_test
