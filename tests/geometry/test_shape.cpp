// PlanarShape: mass properties against numerical integration, the body frame, outline
// queries (inside, signed distance, closest point), the symmetry check and every bad input.
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/sim/object.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "geometry_fixtures.hpp"
#include "test_support.hpp"

namespace da = deltaarray;
using da::Mat2;
using da::Mat3;
using da::PlanarShape;
using da::Polygon2;
using da::Vec2;
using da::Vec3;
using da::test::polygonOf;

namespace {

constexpr double kThickness = 0.01;
constexpr double kMass = 0.1;

PlanarShape shapeOf(const Polygon2& v, int symmetry = 1) {
  return PlanarShape::polygon(v, kThickness, kMass, symmetry);
}

// The shapes the integration tests run on, in the caller's (input) frame: convex and not,
// symmetric and not, near the origin and far from it.
struct NamedOutline {
  const char* name;
  Polygon2 vertices;
};
std::vector<NamedOutline> integrationOutlines() {
  const Vec2 far(0.3, -0.2);  // a frame far from the part: the centroid shift matters
  return {{"L", 0.04 * da::test::unitL()},
          {"L far off", (0.04 * da::test::unitL()).colwise() + far},
          {"triangle", polygonOf({{0.01, 0.02}, {0.09, -0.01}, {0.04, 0.07}})},
          {"parallelogram", polygonOf({{0.0, 0.0}, {0.1, 0.0}, {0.15, 0.05}, {0.05, 0.05}})},
          {"star", da::benchmarkShape("star").vertices()}};
}

}  // namespace

// Area, centroid and the second moments about it, against the midpoint rule on a 600 x 600
// grid that only asks contains(): a wrong factor or a moment left about the input origin is
// off by tens of percent, the grid by about 0.1 %.
TEST(PlanarShapeMass, AreaCentroidAndSecondMomentsMatchGridIntegration) {
  for (const NamedOutline& o : integrationOutlines()) {
    SCOPED_TRACE(o.name);
    const PlanarShape s = shapeOf(o.vertices);
    const da::Box2 box = da::test::boxOf(o.vertices);
    const double size = box.sizes().maxCoeff();
    const da::AreaMoments grid = da::test::gridAreaMoments(
        box, 600, [&](const Vec2& p) { return s.contains(p - s.inputCentroid()); });
    EXPECT_NEAR(s.area(), grid.area, 2e-3 * grid.area);
    EXPECT_NEAR((s.inputCentroid() - grid.centroid).norm(), 0.0, 1e-3 * size);
    const double scale = grid.secondMoments.trace();
    EXPECT_NEAR((s.secondMoments() - grid.secondMoments).norm(), 0.0, 4e-3 * scale)
        << "exact\n"
        << s.secondMoments() << "\ngrid\n"
        << grid.secondMoments;
  }
}

// The circle's moments too (pi R^2, centre, pi R^4 / 4 on each axis).
TEST(PlanarShapeMass, CircleMomentsMatchGridIntegration) {
  const PlanarShape s = PlanarShape::circle(0.06, kThickness, kMass);
  const da::Box2 box(Vec2(-0.06, -0.06), Vec2(0.06, 0.06));
  const da::AreaMoments grid =
      da::test::gridAreaMoments(box, 600, [&](const Vec2& p) { return s.contains(p); });
  EXPECT_NEAR(s.area(), grid.area, 2e-3 * grid.area);
  EXPECT_NEAR(grid.centroid.norm(), 0.0, 1e-4);
  EXPECT_TRUE(s.inputCentroid().isZero(0.0));
  EXPECT_NEAR((s.secondMoments() - grid.secondMoments).norm(), 0.0,
              4e-3 * grid.secondMoments.trace());
}

// The body frame: the origin at the centroid, axes as given; vertices shifted, not turned.
TEST(PlanarShapeFrame, VerticesAreTheInputLessTheCentroid) {
  const Polygon2 input = (0.04 * da::test::unitL()).colwise() + Vec2(0.3, -0.2);
  const PlanarShape s = shapeOf(input);
  ASSERT_EQ(s.vertexCount(), 6);
  for (int k = 0; k < 6; ++k)
    EXPECT_TRUE(s.vertices().col(k).isApprox(input.col(k) - s.inputCentroid(), 1e-15));
  // Exactly: the L's centroid is the area-weighted mean of its 3x1 and 1x1 rectangles.
  const Vec2 expected = Vec2(0.3, -0.2) + 0.04 * (3.0 * Vec2(1.5, 0.5) + Vec2(0.5, 1.5)) / 4.0;
  EXPECT_NEAR((s.inputCentroid() - expected).norm(), 0.0, 1e-15);
  // About its centroid the first moment of the body-frame outline vanishes.
  EXPECT_NEAR(da::polygonAreaMoments(s.vertices()).centroid.norm(), 0.0, 1e-15);
}

// The 3-D inertia of the extrusion against 3-D quadrature about the centre of mass: the
// midpoint rule on 300 x 300 in the plane, two Gauss-Legendre points through the thickness
// (exact for z^2), for each integration outline (one with a product of inertia: the
// parallelogram). The part is made about as thick as it is wide, so that the thickness's own
// term (m h^2 / 12) weighs as much as the outline's.
TEST(PlanarShapeMass, InertiaMatchesThreeDimensionalIntegration) {
  constexpr double kThick = 0.08;
  const double gauss = 0.5 * kThick / std::sqrt(3.0);  // the nodes at z = +-gauss
  for (const NamedOutline& o : integrationOutlines()) {
    SCOPED_TRACE(o.name);
    const PlanarShape s = PlanarShape::polygon(o.vertices, kThick, kMass);
    const da::Box2 box = da::test::boxOf(s.vertices());
    constexpr int kIn = 300;
    const Vec2 h = box.sizes() / kIn;
    Mat3 sum = Mat3::Zero();
    double count = 0.0;
    for (int i = 0; i < kIn; ++i)
      for (int j = 0; j < kIn; ++j) {
        const Vec2 p = box.min() + Vec2((i + 0.5) * h.x(), (j + 0.5) * h.y());
        if (!s.contains(p)) continue;
        for (double z : {-gauss, gauss}) {
          const Vec3 r(p.x(), p.y(), z);
          sum += r.squaredNorm() * Mat3::Identity() - r * r.transpose();
          count += 1.0;
        }
      }
    const Mat3 numerical = kMass * sum / count;
    EXPECT_NEAR((s.inertia() - numerical).norm(), 0.0, 5e-3 * numerical.trace())
        << "exact\n"
        << s.inertia() << "\nnumerical\n"
        << numerical;
  }
}

// A rectangle given as a polygon has the cuboid's inertia, a circle the disk's (sim/object.hpp).
TEST(PlanarShapeMass, RectangleAndCircleMatchTheCuboidAndTheDisk) {
  const double sx = 0.12, sy = 0.07;
  const PlanarShape rect = shapeOf(polygonOf({{0.0, 0.0}, {sx, 0.0}, {sx, sy}, {0.0, sy}}), 2);
  const Vec3 cuboid = da::ObjectSpec::cuboid(sx, sy, kThickness, kMass).principalInertia();
  EXPECT_TRUE(rect.inertia().isApprox(Mat3(cuboid.asDiagonal()), 1e-14)) << rect.inertia();
  EXPECT_NEAR(rect.area(), sx * sy, 1e-16);
  EXPECT_NEAR(rect.boundingRadius(), 0.5 * std::hypot(sx, sy), 1e-15);
  const PlanarShape disc = PlanarShape::circle(0.05, kThickness, kMass);
  const Vec3 disk = da::ObjectSpec::disk(0.05, kThickness, kMass).principalInertia();
  EXPECT_TRUE(disc.inertia().isApprox(Mat3(disk.asDiagonal()), 1e-14)) << disc.inertia();
  EXPECT_DOUBLE_EQ(disc.boundingRadius(), 0.05);
}

// A centred rectangle given as a polygon has the cuboid's inertia bit for bit, its products
// of inertia exact zeros (polygonAreaMoments' weighted means, PlanarShape::inertia() in the
// cuboid's form): what lets the engines carry it byte for byte as the cuboid (tests/simbody).
// 250 seeded sizes, thicknesses and masses, each outline from two starting vertices. (With
// Steger's sums for Jxx, Jyy and Jxy, and m / A J + m h^2 / 12, most sizes differed in the
// last bit and the products were ~1e-21, not 0.)
TEST(PlanarShapeMass, ACentredRectangleHasTheCuboidsInertiaBitForBit) {
  da::Rng rng(27);
  for (int k = 0; k < 250; ++k) {
    const double sx = rng.uniform(0.01, 0.5), sy = rng.uniform(0.01, 0.5);
    const double h = rng.uniform(0.002, 0.05), m = rng.uniform(0.01, 2.0);
    const double hx = 0.5 * sx, hy = 0.5 * sy;
    const Mat3 cuboid = da::ObjectSpec::cuboid(sx, sy, h, m).inertia();
    for (const Polygon2& v : {polygonOf({{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}),
                              polygonOf({{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}})}) {
      const PlanarShape rect = PlanarShape::polygon(v, h, m, 2);
      ASSERT_TRUE(rect.inertia() == cuboid) << "sides " << sx << " x " << sy << "\npolygon\n"
                                            << rect.inertia() << "\ncuboid\n"
                                            << cuboid << "\ndifference\n"
                                            << rect.inertia() - cuboid;
      ASSERT_TRUE(rect.inputCentroid().isZero(0.0));
    }
  }
}

// The bounding radius is the farthest vertex from the centroid.
TEST(PlanarShapeFrame, BoundingRadiusIsTheFarthestVertexFromTheCentroid) {
  const PlanarShape tri = shapeOf(polygonOf({{0, 0}, {0.1, 0}, {0.05, 0.05 * std::sqrt(3.0)}}), 3);
  EXPECT_NEAR(tri.boundingRadius(), 0.1 / std::sqrt(3.0), 1e-15);  // the circumradius
  const PlanarShape l = shapeOf(da::test::unitL());
  const Vec2 c = l.inputCentroid();  // (1.25, 0.75): the farthest corner is (3, 0)... or (0, 2)
  EXPECT_NEAR(l.boundingRadius(), std::max((Vec2(3, 0) - c).norm(), (Vec2(0, 2) - c).norm()),
              1e-15);
}

// Signed distance and closest point on an L, worked by hand (unit L, body = input - centroid):
// inside, outside in the notch, at the reflex corner from inside and outside.
TEST(PlanarShapeQueries, SignedDistanceAndClosestPointOnAnLByHand) {
  const PlanarShape l = shapeOf(da::test::unitL());
  struct Case {
    Vec2 p, closest;
    double distance;
  };
  const double diag = std::sqrt(0.02);
  for (const Case& c :
       {Case{{0.5, 0.5}, {0.0, 0.5}, 0.5}, Case{{2.5, 0.9}, {2.5, 1.0}, 0.1},
        Case{{1.2, 1.5}, {1.0, 1.5}, -0.2}, Case{{1.3, 1.2}, {1.3, 1.0}, -0.2},
        Case{{0.9, 0.9}, {1.0, 1.0}, diag}, Case{{4.0, 3.0}, {3.0, 1.0}, -std::sqrt(5.0)},
        Case{{3.0, 0.5}, {3.0, 0.5}, 0.0}}) {
    SCOPED_TRACE(testing::Message() << "p = " << c.p.transpose());
    const Vec2 body = c.p - l.inputCentroid();
    const da::OutlinePoint q = l.projectOntoOutline(body);
    EXPECT_NEAR(q.signedDistance, c.distance, 1e-15);
    EXPECT_NEAR(l.signedDistance(body), c.distance, 1e-15);
    if (c.distance != 0.5) {  // (0.5, 0.5) is as far from two edges: either point is right
      EXPECT_NEAR((q.point + l.inputCentroid() - c.closest).norm(), 0.0, 1e-15);
    }
    EXPECT_EQ(l.contains(body), c.distance >= 0.0);
  }
  // On the outline is inside: a vertex, an edge's midpoint.
  EXPECT_TRUE(l.contains(Vec2(1.0, 1.0) - l.inputCentroid()));
  EXPECT_TRUE(l.contains(Vec2(2.0, 0.0) - l.inputCentroid()));
}

// A rectangle as a polygon gives the cuboid footprint's signed distance, a circle the disk's,
// at random points (seed 7) in and around them.
TEST(PlanarShapeQueries, SignedDistanceMatchesObjectSpecFootprints) {
  const double sx = 0.12, sy = 0.07, r = 0.05;
  const PlanarShape rect = shapeOf(polygonOf({{-0.5 * sx, -0.5 * sy},
                                              {0.5 * sx, -0.5 * sy},
                                              {0.5 * sx, 0.5 * sy},
                                              {-0.5 * sx, 0.5 * sy}}),
                                   2);
  const PlanarShape disc = PlanarShape::circle(r, kThickness, kMass);
  const da::ObjectSpec cuboid = da::ObjectSpec::cuboid(sx, sy, kThickness, kMass);
  const da::ObjectSpec disk = da::ObjectSpec::disk(r, kThickness, kMass);
  da::Rng rng(7);
  for (int k = 0; k < 2000; ++k) {
    const double x = rng.uniform(-sx, sx);
    const Vec2 p(x, rng.uniform(-sx, sx));
    ASSERT_NEAR(rect.signedDistance(p), cuboid.footprintSignedDistanceLocal(p), 1e-16)
        << p.transpose();
    ASSERT_NEAR(disc.signedDistance(p), disk.footprintSignedDistanceLocal(p), 1e-16)
        << p.transpose();
    ASSERT_EQ(rect.contains(p), cuboid.footprintContains(Vec2::Zero(), 0.0, p)) << p.transpose();
  }
}

namespace {
// Whether @p p is inside @p polygon by its winding number (the sum of the angles its edges
// subtend at p): an algorithm independent of the crossing parity PlanarShape uses.
bool insideByWinding(const Polygon2& polygon, const Vec2& p) {
  double turn = 0.0;
  const Eigen::Index n = polygon.cols();
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const Vec2 a = polygon.col(j) - p, b = polygon.col(k) - p;
    turn += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return std::abs(turn) > da::kPi;
}
}  // namespace

// On non-convex outlines at random points (seed 11): the closest point lies on the outline,
// no point of a dense sampling of the outline is nearer, and the sign agrees with the winding
// number.
TEST(PlanarShapeQueries, ClosestPointIsNearestOutlinePointAndSignFollowsWinding) {
  da::Rng rng(11);
  for (const char* name : {"star", "cross", "semicircle", "trapezium"}) {
    SCOPED_TRACE(name);
    const PlanarShape s = da::benchmarkShape(name);
    const Polygon2& v = s.vertices();
    const Eigen::Index n = v.cols();
    std::vector<Vec2> samples;  // 200 per edge
    for (Eigen::Index j = n - 1, k = 0; k < n; j = k++)
      for (int t = 0; t < 200; ++t)
        samples.push_back(v.col(j) + (t / 200.0) * (v.col(k) - v.col(j)));
    double longest = 0.0;
    for (Eigen::Index j = n - 1, k = 0; k < n; j = k++)
      longest = std::max(longest, (v.col(k) - v.col(j)).norm());
    const double R = s.boundingRadius();
    for (int trial = 0; trial < 300; ++trial) {
      const double x = rng.uniform(-1.3 * R, 1.3 * R);
      const Vec2 p(x, rng.uniform(-1.3 * R, 1.3 * R));
      const da::OutlinePoint q = s.projectOntoOutline(p);
      EXPECT_NEAR((p - q.point).norm(), std::abs(q.signedDistance), 1e-15);
      EXPECT_NEAR(s.signedDistance(q.point), 0.0, 1e-15);
      ASSERT_GE(q.edge, 0);
      EXPECT_LT(da::detail::pointSegmentDistance(q.point, v.col(q.edge), v.col((q.edge + 1) % n)),
                1e-15);
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vec2& sample : samples)
        nearest = std::min(nearest, (p - sample).norm());
      EXPECT_LE(std::abs(q.signedDistance), nearest + 1e-15);
      EXPECT_GE(std::abs(q.signedDistance), nearest - 0.5 * longest / 200.0);
      if (std::abs(q.signedDistance) > 1e-9) {
        EXPECT_EQ(q.signedDistance > 0.0, insideByWinding(v, p)) << p.transpose();
      }
    }
  }
}

// The circle's closest point is along the ray from the centre; at the centre, on +x.
TEST(PlanarShapeQueries, CircleClosestPointIsRadialAndOnXAtTheCentre) {
  const PlanarShape disc = PlanarShape::circle(0.05, kThickness, kMass);
  const da::OutlinePoint q = disc.projectOntoOutline(Vec2(0.03, -0.04));
  EXPECT_TRUE(q.point.isApprox(Vec2(0.03, -0.04), 1e-15));  // |p| = 0.05: on the circle
  EXPECT_NEAR(q.signedDistance, 0.0, 1e-17);
  EXPECT_EQ(q.edge, -1);
  const da::OutlinePoint far = disc.projectOntoOutline(Vec2(0.0, -0.2));
  EXPECT_TRUE(far.point.isApprox(Vec2(0.0, -0.05), 1e-15));
  EXPECT_NEAR(far.signedDistance, -0.15, 1e-16);
  const da::OutlinePoint centre = disc.projectOntoOutline(Vec2::Zero());
  EXPECT_TRUE(centre.point.isApprox(Vec2(0.05, 0.0), 1e-15));
  EXPECT_DOUBLE_EQ(centre.signedDistance, 0.05);
  EXPECT_EQ(disc.radius(), 0.05);
  EXPECT_EQ(disc.outline(8).cols(), 8);
  EXPECT_NEAR(disc.outline(8).colwise().norm().maxCoeff(), 0.05, 1e-16);
}

// The declared symmetry is checked against the outline: every true order is accepted, a
// false one refused by name, within the tolerance given.
TEST(PlanarShapeSymmetry, DeclaredOrderIsCheckedAgainstTheOutline) {
  const Polygon2 square = polygonOf({{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}});
  for (int n : {1, 2, 4})
    EXPECT_EQ(shapeOf(square, n).symmetryOrder(), n);
  for (int n : {3, 5, 8})
    da::test::expectInvalid(
        [&] { shapeOf(square, n); },
        "PlanarShape::polygon: expected the declared symmetry order " + std::to_string(n));
  const Polygon2 rectangle = polygonOf({{0, 0}, {0.1, 0}, {0.1, 0.06}, {0, 0.06}});
  EXPECT_EQ(shapeOf(rectangle, 2).symmetryAngle(), da::kPi);
  da::test::expectInvalid([&] { shapeOf(rectangle, 4); }, "got a turned outline up to 0.02 m");
  // The L's vertex count is even, its outline has no turn symmetry.
  da::test::expectInvalid([&] { shapeOf(da::test::unitL(), 2); }, "symmetry order 2");
  // A corner 0.1 um off: within the default 1 um, not within 1 nm.
  Polygon2 nearly = square;
  nearly(0, 2) += 1e-7;
  EXPECT_NO_THROW(shapeOf(nearly, 4));
  da::test::expectInvalid([&] { PlanarShape::polygon(nearly, kThickness, kMass, 4, 1e-9); },
                          "(tolerance 1e-09 m)");
  // A circle: continuous symmetry.
  const PlanarShape disc = PlanarShape::circle(0.05, kThickness, kMass);
  EXPECT_TRUE(disc.hasContinuousSymmetry());
  EXPECT_EQ(disc.symmetryOrder(), PlanarShape::kContinuousSymmetry);
  EXPECT_EQ(disc.symmetryAngle(), 0.0);
}

// Every bad input is refused by name: what was expected and what came.
TEST(PlanarShapeInput, BadOutlinesAreNamedErrors) {
  using da::test::expectInvalid;
  const std::string where = "PlanarShape::polygon: ";
  auto refused = [&](const Polygon2& v, const std::string& needle) {
    const std::string message = da::test::thrownMessage([&] { shapeOf(v); });
    EXPECT_EQ(message.rfind(where, 0), 0u) << message;
    EXPECT_NE(message.find(needle), std::string::npos) << message;
    EXPECT_NE(message.find("got"), std::string::npos) << message;
  };
  refused(polygonOf({{0, 0}, {1, 0}}), "at least 3 vertices, got 2");
  refused(Polygon2(2, 0), "at least 3 vertices, got 0");
  refused(polygonOf({{0, 0}, {1, 0}, {da::test::kNaN, 1}}), "must be finite, got nan");
  refused(polygonOf({{0, 0}, {1, 0}, {1, da::test::kInf}}), "must be finite, got inf");
  refused(polygonOf({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), "distinct vertices, got vertices 1 and 2");
  refused(polygonOf({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}}),
          "distinct vertices, got vertices 2 and 5");
  refused(polygonOf({{0, 0}, {1, 0}, {2, 0}}), "positive area, got area 0");
  refused(polygonOf({{0, 0}, {3, 0}, {3, 2}, {1, -1}}), "no self-intersection");  // crossing
  refused(polygonOf({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {2, 1}}),
          "no self-intersection");  // crossing, not at a vertex
  refused(polygonOf({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}), "no self-intersection");  // touching
  refused(polygonOf({{0, 0}, {2, 0}, {1, 0}, {1, 1}}), "folding back");
  // Pentagram drawn through every second corner.
  Polygon2 pentagram(2, 5);
  for (int k = 0; k < 5; ++k)
    pentagram.col(k) = Vec2(std::cos(0.8 * da::kPi * k), std::sin(0.8 * da::kPi * k));
  refused(pentagram, "no self-intersection");
  refused(polygonOf({{0, 0}, {0, 1}, {1, 1}, {1, 0}}), "counter-clockwise outline");
  refused(polygonOf({{0, 0}, {0, 1}, {1, 1}, {1, 0}}), "got a clockwise one (signed area -1 m^2)");
}

TEST(PlanarShapeInput, BadNumbersAreNamedErrors) {
  using da::test::expectInvalid;
  using da::test::kNaN;
  const Polygon2 square = polygonOf({{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}});
  for (double bad : {0.0, -0.01, kNaN, da::test::kInf}) {
    expectInvalid([&] { PlanarShape::polygon(square, bad, kMass); },
                  "PlanarShape::polygon: thickness (m) must be finite and > 0, got");
    expectInvalid([&] { PlanarShape::polygon(square, kThickness, bad); },
                  "PlanarShape::polygon: mass (kg) must be finite and > 0, got");
    expectInvalid([&] { PlanarShape::circle(bad, kThickness, kMass); },
                  "PlanarShape::circle: radius (m) must be finite and > 0, got");
    expectInvalid([&] { PlanarShape::circle(0.05, bad, kMass); },
                  "PlanarShape::circle: thickness (m) must be finite and > 0, got");
    expectInvalid([&] { PlanarShape::circle(0.05, kThickness, bad); },
                  "PlanarShape::circle: mass (kg) must be finite and > 0, got");
    expectInvalid([&] { PlanarShape::polygon(square, kThickness, kMass, 4, bad); },
                  "symmetryTolerance (m) must be finite and > 0, got");
  }
  for (int order : {0, -4})
    expectInvalid(
        [&] { PlanarShape::polygon(square, kThickness, kMass, order); },
        "PlanarShape::polygon: expected a symmetry order >= 1, got " + std::to_string(order));
  expectInvalid([&] { shapeOf(square).radius(); },
                "PlanarShape::radius: expected a circle, got a polygon of 4 vertices");
  expectInvalid([&] { PlanarShape::circle(0.05, kThickness, kMass).outline(2); },
                "PlanarShape::outline: expected circleVertices >= 3, got 2");
}

// signedDistanceBound keeps its promise: b > 0 only inside with signedDistance > b, b < 0
// only outside with signedDistance < b, at 20000 seeded points per benchmark shape (some far
// off its bounding box); and it is informative away from the outline (nonzero for most points
// more than a grid cell's diagonal from it). 0 for a circle.
TEST(PlanarShapeQueries, SignedDistanceBoundIsAStrictBound) {
  da::Rng rng(31);
  for (const char* name : da::benchmarkShapeNames()) {
    SCOPED_TRACE(name);
    const PlanarShape shape = da::benchmarkShape(name);
    const double R = 1.5 * shape.boundingRadius();
    int far = 0, told = 0;
    for (int k = 0; k < 20000; ++k) {
      const Vec2 p(rng.uniform(-R, R), rng.uniform(-R, R));
      const double b = shape.signedDistanceBound(p), d = shape.signedDistance(p);
      if (shape.isCircle()) {
        ASSERT_EQ(b, 0.0);
        continue;
      }
      if (b > 0.0) {
        ASSERT_GT(d, b) << p.transpose();
      }
      if (b < 0.0) {
        ASSERT_LT(d, b) << p.transpose();
      }
      if (std::abs(d) > 0.015) {  // 2.2 cell diagonals of the largest shape's 32-cell grid
        ++far;
        told += b != 0.0;
      }
    }
    if (!shape.isCircle()) {
      EXPECT_GT(told, 0.9 * far);
    }
  }
}

// The shape's queries, with its edge normals stored, give closestOutlinePoint's answer on its
// vertices (normals computed on the fly) bit for bit: 5000 seeded points per benchmark polygon.
TEST(PlanarShapeQueries, StoredEdgeNormalsChangeNoAnswer) {
  da::Rng rng(37);
  for (const char* name : da::benchmarkShapeNames()) {
    SCOPED_TRACE(name);
    const PlanarShape shape = da::benchmarkShape(name);
    if (shape.isCircle()) continue;
    const double R = 1.2 * shape.boundingRadius();
    for (int k = 0; k < 5000; ++k) {
      const Vec2 p(rng.uniform(-R, R), rng.uniform(-R, R));
      const da::OutlinePoint a = shape.projectOntoOutline(p);
      const da::OutlinePoint b = da::closestOutlinePoint(shape.vertices(), p);
      ASSERT_TRUE(a.point == b.point && a.edge == b.edge && a.signedDistance == b.signedDistance)
          << p.transpose();
    }
  }
}

// The stored edge normals are the ones detail::edgeNormal gives for each edge (the normal
// sphereShapeContact takes at a point on the outline).
TEST(PlanarShapeQueries, EdgeNormalIsTheOutwardUnitNormalOfEachEdge) {
  const PlanarShape star = da::benchmarkShape("star");
  const Polygon2& v = star.vertices();
  for (Eigen::Index k = 0; k < v.cols(); ++k) {
    const Vec2 n = star.edgeNormal(k);
    const Vec2 edge = v.col((k + 1) % v.cols()) - v.col(k);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15) << "edge " << k;
    EXPECT_NEAR(n.dot(edge), 0.0, 1e-15) << "edge " << k;
    // On the edge's right (edge x n < 0): outward, the outline running counter-clockwise.
    EXPECT_LT(edge.x() * n.y() - edge.y() * n.x(), 0.0) << "edge " << k;
    EXPECT_FALSE(star.contains(Vec2(0.5 * (v.col(k) + v.col((k + 1) % v.cols())) + 1e-4 * n)))
        << "edge " << k << ": 0.1 mm along it from the edge's middle is still inside";
  }
}

// A non-finite point (a diverged state reaching a query) violates the queries' precondition:
// asserted where assertions are on; without them it has no closest point (NaN, edge -1)
// instead of a read of edge -1.
TEST(PlanarShapeQueries, ANonFinitePointHasNoClosestPoint) {
  const PlanarShape star = da::benchmarkShape("star");
  const Vec2 nan(std::numeric_limits<double>::quiet_NaN(), 0.0);
#ifdef NDEBUG
  const da::OutlinePoint q = star.projectOntoOutline(nan);
  EXPECT_EQ(q.edge, -1);
  EXPECT_TRUE(std::isnan(q.signedDistance));
  EXPECT_TRUE(std::isnan(q.point.x()) && std::isnan(q.point.y()));
#else
  EXPECT_DEATH(static_cast<void>(star.projectOntoOutline(nan)), "allFinite");
#endif
}
