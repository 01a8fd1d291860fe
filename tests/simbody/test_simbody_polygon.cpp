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

// Every sample of the two trajectories equal bit for bit, and the step counts.
::testing::AssertionResult sameTrajectory(const RolloutResult& a, const RolloutResult& b) {
  if (a.trajectory == b.trajectory && a.steps == b.steps) return ::testing::AssertionSuccess();
  const std::size_t n = std::min(a.trajectory.size(), b.trajectory.size());
  const auto [position, angle] = gap(a, b, n);
  return ::testing::AssertionFailure()
         << a.trajectory.size() << " samples in " << a.steps << " steps against "
         << b.trajectory.size() << " in " << b.steps << "; up to " << position << " m and " << angle
         << " rad apart";
}

// Byte-equal over 1 s: the rectangle's contacts are the box code's bit for bit
// (closestOutlinePoint's foot p - d n, tests/geometry) and so are its mass properties
// (PlanarShape::inertia() in the cuboid's form, exact zeros for the products of inertia).
// Equality, not a tolerance: the gait's lifts and landings amplify an ulp ~10x per tick, so
// the cuboid against itself with its side one ulp longer is > 1e-9 m off within 1 s (shown
// here), and the old formulas (the foot a + t (b - a), Steger's second moments) were 7.8e-5 m
// off by 1 s.
TEST(SimbodyPolygon, ARectanglePolygonCarriesAsTheCuboidDoes) {
  const ObjectSpec cuboid = nineCellSquare(kGrid);
  const RolloutResult box = carry(cuboid);
  const RolloutResult poly = carry(nineCellRectangle());
  const RolloutResult ulp = carry(ObjectSpec::cuboid(cuboid.sizeX * (1.0 + 2e-16), cuboid.sizeY,
                                                     cuboid.thickness, cuboid.mass));
  ASSERT_TRUE(box.ok()) << box.message;
  ASSERT_TRUE(poly.ok()) << poly.message;
  ASSERT_TRUE(ulp.ok()) << ulp.message;
  EXPECT_TRUE(sameTrajectory(box, poly));
  EXPECT_GT(gap(box, ulp, box.trajectory.size()).first, 1e-9);
  // The plate did move: the comparison is of a carried trajectory, not of one at rest.
  EXPECT_GT(box.trajectory.back().position.x() - box.trajectory.front().position.x(), 0.005);
}

// The same for a rectangle of other sides (90 x 123 mm, symmetry 2): nothing in the
// equality is particular to the square plate.
TEST(SimbodyPolygon, AnOblongRectanglePolygonCarriesAsItsCuboidDoes) {
  const double hx = 0.045, hy = 0.0615;
  const ObjectSpec box = ObjectSpec::cuboid(2.0 * hx, 2.0 * hy, 0.01, 0.1);
  Polygon2 v(2, 4);
  v << -hx, hx, hx, -hx, -hy, -hy, hy, hy;
  const RolloutResult a = carry(box);
  const RolloutResult b = carry(ObjectSpec::shaped(PlanarShape::polygon(v, 0.01, 0.1, 2)));
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_TRUE(sameTrajectory(a, b));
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
