// Sphere against an extruded outline: a rectangle and a circle give the cuboid's and the
// disk's contacts (sim/contact_geometry.hpp) at random sphere positions; an L's faces, side
// walls, edges, vertices and its concave corner by hand.
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/sim/contact_geometry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geometry_fixtures.hpp"

namespace da = deltaarray;
using da::PlanarShape;
using da::SphereContact;
using da::Vec2;
using da::Vec3;

namespace {

constexpr double kPlateThickness = 0.01;
constexpr double kTipRadius = 0.008;

::testing::AssertionResult sameContact(const SphereContact& got, const SphereContact& expected,
                                       double tol) {
  if (got.touching != expected.touching)
    return ::testing::AssertionFailure()
           << "touching " << got.touching << ", expected " << expected.touching;
  if (!expected.touching) return ::testing::AssertionSuccess();
  if (std::abs(got.depth - expected.depth) > tol || (got.normal - expected.normal).norm() > tol ||
      (got.point - expected.point).norm() > tol)
    return ::testing::AssertionFailure()
           << "depth " << got.depth << " normal " << got.normal.transpose() << " point "
           << got.point.transpose() << ", expected depth " << expected.depth << " normal "
           << expected.normal.transpose() << " point " << expected.point.transpose();
  return ::testing::AssertionSuccess();
}

}  // namespace

// A centred rectangle as a polygon touches as the cuboid does bit for bit (closestOutlinePoint's
// foot p - d n keeps a side wall's along-edge coordinate exact, as the box's clamp does; the
// foot a + t (b - a) gave 10 % of these contacts a normal or a point an ulp off), and a circle
// as the disk within 1e-12, at 20000 random sphere centres (seed 13) over and around them:
// above and below the faces, past the side walls and the corners, and deep inside.
TEST(SphereShapeContact, RectangleAndCircleMatchTheCuboidAndDiskCode) {
  const double sx = 0.1, sy = 0.06, r = 0.05;
  const PlanarShape rect = PlanarShape::polygon(da::test::polygonOf({{-0.5 * sx, -0.5 * sy},
                                                                     {0.5 * sx, -0.5 * sy},
                                                                     {0.5 * sx, 0.5 * sy},
                                                                     {-0.5 * sx, 0.5 * sy}}),
                                                kPlateThickness, 0.1, 2);
  const PlanarShape disc = PlanarShape::circle(r, kPlateThickness, 0.1);
  const da::ObjectSpec cuboid = da::ObjectSpec::cuboid(sx, sy, kPlateThickness, 0.1);
  const da::ObjectSpec disk = da::ObjectSpec::disk(r, kPlateThickness, 0.1);
  da::Rng rng(13);
  int touching = 0, deep = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = rng.uniform(-0.07, 0.07);
    const double y = rng.uniform(-0.07, 0.07);
    const Vec3 c(x, y, rng.uniform(-0.015, 0.015));
    const SphereContact expectedRect = da::sphereObjectContact(cuboid, c, kTipRadius);
    ASSERT_TRUE(sameContact(da::sphereShapeContact(rect, c, kTipRadius), expectedRect, 0.0))
        << "rectangle, centre " << c.transpose();
    ASSERT_TRUE(sameContact(da::sphereShapeContact(disc, c, kTipRadius),
                            da::sphereObjectContact(disk, c, kTipRadius), 1e-12))
        << "circle, centre " << c.transpose();
    touching += expectedRect.touching;
    deep += expectedRect.touching && expectedRect.depth > kTipRadius;
  }
  // The draw reached every kind of case.
  EXPECT_GT(touching, 2000);
  EXPECT_GT(deep, 500);
}

// An L of 40 mm arms (unit L x 0.04), 10 mm thick, by hand in the input frame: over the top
// face, under the bottom, against a side wall, at a convex vertical edge, at a top edge, in the
// concave corner (both walls within reach: the nearer one), and deep inside.
TEST(SphereShapeContact, AnLsFacesWallsEdgesAndConcaveCornerByHand) {
  const double a = 0.04, hz = 0.005, rt = kTipRadius;
  const PlanarShape l = PlanarShape::polygon(a * da::test::unitL(), 2 * hz, 0.1);
  const Vec2 o = l.inputCentroid();
  auto contactAt = [&](const Vec3& input) {
    SphereContact c = da::sphereShapeContact(l, input - Vec3(o.x(), o.y(), 0.0), rt);
    c.point += Vec3(o.x(), o.y(), 0.0);  // back to the input frame
    return c;
  };
  auto expectContact = [&](const Vec3& centre, double depth, const Vec3& normal,
                           const Vec3& point) {
    SphereContact e;
    e.touching = true;
    e.depth = depth;
    e.normal = normal;
    e.point = point;
    // 1e-12: a normal is a difference of coordinates of 0.1 m over a few mm, divided by it.
    EXPECT_TRUE(sameContact(contactAt(centre), e, 1e-12)) << "centre " << centre.transpose();
  };
  // Top face, 3 mm above it: depth 5 mm, straight up.
  expectContact({0.02, 0.02, hz + 0.003}, rt - 0.003, Vec3::UnitZ(), {0.02, 0.02, hz});
  // Bottom face.
  expectContact({0.1, 0.02, -hz - 0.002}, rt - 0.002, -Vec3::UnitZ(), {0.1, 0.02, -hz});
  // The outer wall x = 3a, 4 mm out.
  expectContact({3 * a + 0.004, 0.02, 0.0}, rt - 0.004, Vec3::UnitX(), {3 * a, 0.02, 0.0});
  // The convex vertical edge at (3a, 0): 3 mm out along the diagonal.
  const Vec3 diagonal = Vec3(1, -1, 0).normalized();
  expectContact(Vec3(3 * a, 0, 0) + 0.003 * diagonal, rt - 0.003, diagonal, {3 * a, 0, 0});
  // The top edge over the wall y = 0, 4 mm away at 45 degrees.
  const Vec3 up = Vec3(0, -1, 1).normalized();
  expectContact(Vec3(0.06, 0, hz) + 0.004 * up, rt - 0.004, up, {0.06, 0, hz});
  // The concave corner (a, a): 2 mm from the wall x = a and 3 mm above the wall y = a.
  expectContact({a + 0.002, a + 0.003, 0.0}, rt - 0.002, Vec3::UnitX(), {a, a + 0.003, 0.0});
  // Deep inside, 1 mm below the top face and 10 mm from every wall: out through the top.
  expectContact({0.01, 0.01, hz - 0.001}, rt + 0.001, Vec3::UnitZ(), {0.01, 0.01, hz});
  // Deep inside, at mid-thickness 1 mm from the wall x = 0: out through that wall.
  expectContact({0.001, 0.06, 0.0}, rt + 0.001, -Vec3::UnitX(), {0.0, 0.06, 0.0});
  // Out of reach: nothing.
  EXPECT_FALSE(contactAt({0.02, 0.02, hz + rt + 1e-6}).touching);
  EXPECT_FALSE(contactAt({a + 0.009, a + 0.009, 0.0}).touching);
}

// On the star (not convex) at random centres (seed 17): a contact's point lies on the solid
// (inside the outline or on it, within the faces), the sphere's centre lies a radius less
// the depth from it along the normal (outside) or the depth less a radius behind it (deep),
// and no contact means the centre is a radius or more from the solid.
TEST(SphereShapeContact, StarContactsLieOnTheSolidAlongTheirNormals) {
  const PlanarShape star = da::benchmarkShape("star");
  const double hz = 0.5 * star.thickness(), R = star.boundingRadius();
  da::Rng rng(17);
  int touching = 0;
  for (int k = 0; k < 5000; ++k) {
    const double x = rng.uniform(-1.1 * R, 1.1 * R);
    const double y = rng.uniform(-1.1 * R, 1.1 * R);
    const Vec3 c(x, y, rng.uniform(-0.015, 0.015));
    const SphereContact s = da::sphereShapeContact(star, c, kTipRadius);
    const bool inside = star.contains(c.head<2>()) && std::abs(c.z()) <= hz;
    if (!s.touching) {
      const Vec2 qxy = star.contains(c.head<2>()) ? Vec2(c.head<2>())
                                                  : star.projectOntoOutline(c.head<2>()).point;
      const Vec3 q(qxy.x(), qxy.y(), std::clamp(c.z(), -hz, hz));
      EXPECT_GE((c - q).norm(), kTipRadius) << c.transpose();
      continue;
    }
    ++touching;
    EXPECT_NEAR(s.normal.norm(), 1.0, 1e-15);
    EXPECT_GE(star.signedDistance(s.point.head<2>()), -1e-15) << c.transpose();
    EXPECT_LE(std::abs(s.point.z()), hz + 1e-15);
    const double along = inside ? -(s.depth - kTipRadius) : kTipRadius - s.depth;
    EXPECT_NEAR((c - (s.point + along * s.normal)).norm(), 0.0, 1e-15) << c.transpose();
  }
  EXPECT_GT(touching, 500);
}

// sim/contact_geometry.hpp's disk, a centre inside the solid whose x-y the radial direction
// times rho does not give back exactly (found by the random comparison above): it is pushed
// out through the nearer face, the top, not taken for a contact from outside with depth
// ~ radius and a normal of rounding noise (what it gave before, normal (0, -1, 0)).
TEST(DiskContact, DeepCentreIsPushedOutThroughTheNearerFace) {
  const da::ObjectSpec disk = da::ObjectSpec::disk(0.05, kPlateThickness, 0.1);
  const Vec3 c(-0.031776597566228221, 0.024936224288276115, 0.0014720741888255978);
  const SphereContact s = da::sphereObjectContact(disk, c, kTipRadius);
  SphereContact e;
  e.touching = true;
  e.depth = kTipRadius + (0.5 * kPlateThickness - c.z());
  e.normal = Vec3::UnitZ();
  e.point = Vec3(c.x(), c.y(), 0.5 * kPlateThickness);
  EXPECT_TRUE(sameContact(s, e, 1e-17));
}

// The bound grid's early outs change no contact: for every benchmark shape, at 40000 seeded
// centres over and around it (seed 29; z over the faces' reach, radii of 2 to 10 mm),
// sphereShapeContact equals the full computation (detail::sphereOutlineContact) bit for bit.
// The draw reaches both early outs often: centres the grid places beyond the radius outside,
// and deep inside ones.
TEST(SphereShapeContact, TheEarlyOutsGiveTheFullComputationsContact) {
  da::Rng rng(29);
  for (const char* name : da::benchmarkShapeNames()) {
    SCOPED_TRACE(name);
    const PlanarShape shape = da::benchmarkShape(name);
    if (shape.isCircle()) continue;  // no grid: one path
    const double R = shape.boundingRadius() + 0.01, hz = 0.5 * shape.thickness();
    int rejected = 0, accepted = 0;
    for (int k = 0; k < 40000; ++k) {
      const Vec3 c(rng.uniform(-R, R), rng.uniform(-R, R), rng.uniform(-hz - 0.01, hz + 0.01));
      const double r = rng.uniform(0.002, 0.01);
      const SphereContact fast = da::sphereShapeContact(shape, c, r);
      const SphereContact full = da::detail::sphereOutlineContact(shape, c, r);
      ASSERT_EQ(fast.touching, full.touching) << c.transpose();
      ASSERT_TRUE(fast.depth == full.depth && fast.normal == full.normal &&
                  fast.point == full.point)
          << "centre " << c.transpose() << " radius " << r;
      const double bound = shape.signedDistanceBound(c.head<2>());
      rejected += bound <= -r;
      accepted += bound > 0.0 && hz - std::abs(c.z()) <= bound;
    }
    EXPECT_GT(rejected, 4000);
    EXPECT_GT(accepted, 2000);
  }
}
