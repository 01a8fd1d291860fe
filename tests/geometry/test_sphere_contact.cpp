// Sphere-versus-object contact (sim/contact_geometry.hpp): the disk's deep penetration.
#include <deltaarray/sim/contact_geometry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace da = deltaarray;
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

// sim/contact_geometry.hpp's disk, a centre inside the solid whose x-y the radial direction
// times rho does not give back exactly (found by comparing it with a circle's PlanarShape): it is
// pushed out through the nearer face, the top, not taken for a contact from outside with depth ~
// radius and a normal of rounding noise (what it gave before, normal (0, -1, 0)).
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
