// Tests of the sphere-object narrow phase and of ObjectSpec.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "deltaarray/sim/sim.hpp"

namespace {

using deltaarray::ObjectSpec;
using deltaarray::sphereObjectContact;
using deltaarray::Vec3;

TEST(SimGeometry, SphereUnderABoxFaceTouchesAlongMinusZ) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.06, 0.01, 0.1);
  const auto c = sphereObjectContact(box, Vec3(0.02, -0.01, -0.005 - 0.004), 0.006);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.depth, 0.002, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Vec3(0, 0, -1)));
  EXPECT_TRUE(c.point.isApprox(Vec3(0.02, -0.01, -0.005)));
  EXPECT_FALSE(sphereObjectContact(box, Vec3(0.0, 0.0, -0.012), 0.006).touching);
}

TEST(SimGeometry, SphereAtAnEdgePushesDiagonally) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.06, 0.01, 0.1);
  // Centre beyond the x face and below the bottom face: closest point is the edge.
  const double e = 0.003;
  const auto c = sphereObjectContact(box, Vec3(0.05 + e, 0.0, -0.005 - e), 0.006);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.depth, 0.006 - std::sqrt(2.0) * e, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Vec3(1, 0, -1).normalized()));
  EXPECT_TRUE(c.point.isApprox(Vec3(0.05, 0.0, -0.005)));
}

TEST(SimGeometry, CentreInsideTheBoxLeavesThroughTheNearestFace) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.06, 0.01, 0.1);
  const auto c = sphereObjectContact(box, Vec3(0.0, 0.0, -0.004), 0.006);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.depth, 0.006 + 0.001, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Vec3(0, 0, -1)));
}

TEST(SimGeometry, DiskBottomRimAndSide) {
  const ObjectSpec disk = ObjectSpec::disk(0.05, 0.01, 0.1);
  auto c = sphereObjectContact(disk, Vec3(0.03, 0.0, -0.010), 0.006);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.depth, 0.001, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Vec3(0, 0, -1)));
  // At 45 degrees just outside the rim, level with the mid-plane: pushed radially.
  const Vec3 radial = Vec3(1, 1, 0).normalized();
  c = sphereObjectContact(disk, 0.054 * radial, 0.006);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.depth, 0.002, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(radial));
  // Inside the disk's square bounding box but outside the disk: no contact.
  EXPECT_FALSE(sphereObjectContact(disk, Vec3(0.045, 0.045, 0.0), 0.006).touching);
}

// The swept test behind the `tunnelled` status (issue 10 item 9): a fingertip path that
// crosses the object between two steps meets it even when both ends are clear of it.
TEST(SimGeometry, SegmentThroughTheObjectMeetsItEvenWithBothEndsOutside) {
  using deltaarray::segmentMeetsGrownObject;
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.06, 0.01, 0.1);
  // Straight through the plate, top to bottom: both ends 2 cm clear.
  EXPECT_TRUE(segmentMeetsGrownObject(box, Vec3(0.01, 0.0, 0.025), Vec3(0.01, 0.0, -0.025), 0.0));
  // Beside it, and ending short of it.
  EXPECT_FALSE(segmentMeetsGrownObject(box, Vec3(0.06, 0.0, 0.025), Vec3(0.06, 0.0, -0.025), 0.0));
  EXPECT_FALSE(segmentMeetsGrownObject(box, Vec3(0.0, 0.0, -0.02), Vec3(0.0, 0.0, -0.008), 0.0));
  // The margin grows it: ending 2 mm below the bottom face meets it grown by 2.5 mm.
  EXPECT_TRUE(segmentMeetsGrownObject(box, Vec3(0.0, 0.0, -0.02), Vec3(0.0, 0.0, -0.007), 0.0025));
  // Diagonal through a corner region only.
  EXPECT_TRUE(segmentMeetsGrownObject(box, Vec3(0.06, 0.0, 0.0), Vec3(0.0, 0.04, 0.0), 0.0));
  EXPECT_FALSE(segmentMeetsGrownObject(box, Vec3(0.12, 0.0, 0.0), Vec3(0.0, 0.07, 0.0), 0.0));
  // A degenerate segment is a point test.
  EXPECT_TRUE(segmentMeetsGrownObject(box, Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 0.0), 0.0));
  // A box shrunk to nothing is never met.
  EXPECT_FALSE(segmentMeetsGrownObject(box, Vec3(0.0, 0.0, 0.1), Vec3(0.0, 0.0, -0.1), -0.006));

  const ObjectSpec disk = ObjectSpec::disk(0.05, 0.01, 0.1);
  // A chord of the rim's plane through the disk, and one that passes outside the rim.
  EXPECT_TRUE(segmentMeetsGrownObject(disk, Vec3(-0.07, 0.04, 0.0), Vec3(0.07, 0.04, 0.0), 0.0));
  EXPECT_FALSE(segmentMeetsGrownObject(disk, Vec3(-0.07, 0.06, 0.0), Vec3(0.07, 0.06, 0.0), 0.0));
  EXPECT_TRUE(
      segmentMeetsGrownObject(disk, Vec3(-0.07, 0.052, 0.0), Vec3(0.07, 0.052, 0.0), 0.003));
  // Through the faces, and above them.
  EXPECT_TRUE(segmentMeetsGrownObject(disk, Vec3(0.03, 0.0, 0.02), Vec3(0.03, 0.0, -0.02), 0.0));
  EXPECT_FALSE(segmentMeetsGrownObject(disk, Vec3(0.03, 0.0, 0.02), Vec3(-0.03, 0.0, 0.01), 0.0));
}

TEST(SimObject, ValidatesAndDescribes) {
  EXPECT_THROW(ObjectSpec::cuboid(std::nan(""), 0.1, 0.01, 0.1), deltaarray::invalid_argument);
  EXPECT_THROW(ObjectSpec::cuboid(0.1, 0.1, 0.01, -1.0), deltaarray::invalid_argument);
  EXPECT_THROW(ObjectSpec::cuboid(0.1, 0.1, 0.0, 0.1), deltaarray::invalid_argument);
  EXPECT_THROW(ObjectSpec::disk(0.05, 0.01, std::nan("")), deltaarray::invalid_argument);
  const ObjectSpec box = ObjectSpec::cuboid(0.2, 0.1, 0.01, 0.3);
  EXPECT_NEAR(box.footprintArea(), 0.02, 1e-15);
  const Vec3 I = box.principalInertia();
  EXPECT_NEAR(I.z(), 0.3 / 12.0 * (0.04 + 0.01), 1e-15);
  EXPECT_TRUE(box.footprintContains({0, 0}, deltaarray::kPi / 2, {0.0, 0.09}));
  EXPECT_FALSE(box.footprintContains({0, 0}, 0.0, {0.0, 0.09}));
  EXPECT_NEAR(ObjectSpec::disk(0.05, 0.01, 0.1).footprintArea(), deltaarray::kPi * 0.0025, 1e-15);
}

}  // namespace

TEST(ObjectFootprint, OutlineEnclosesTheFootprintArea) {
  using deltaarray::Vec2;
  const auto area = [](const std::vector<Vec2>& p) {  // shoelace: > 0 counter-clockwise
    double a = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vec2& u = p[k];
      const Vec2& v = p[(k + 1) % p.size()];
      a += 0.5 * (u.x() * v.y() - v.x() * u.y());
    }
    return a;
  };
  const ObjectSpec box = ObjectSpec::cuboid(0.10, 0.06, 0.01, 0.1);
  const Vec2 c(0.2, -0.1);
  const auto corners = box.footprintOutline(c, 0.7);
  ASSERT_EQ(corners.size(), 4u);
  EXPECT_NEAR(area(corners), box.footprintArea(), 1e-15);
  for (const Vec2& p : corners) {  // on the boundary: inside when pulled in, outside pushed out
    EXPECT_TRUE(box.footprintContains(c, 0.7, c + 0.999 * (p - c)));
    EXPECT_FALSE(box.footprintContains(c, 0.7, c + 1.001 * (p - c)));
  }
  const ObjectSpec disk = ObjectSpec::disk(0.05, 0.01, 0.1);
  const auto ring = disk.footprintOutline(c, 0.0, 360);
  EXPECT_NEAR(area(ring), disk.footprintArea(), 1e-4 * disk.footprintArea());
  EXPECT_THROW(box.footprintOutline(Vec2(std::nan(""), 0), 0.0), deltaarray::invalid_argument);
  EXPECT_THROW(disk.footprintOutline(c, 0.0, 2), deltaarray::invalid_argument);
}

TEST(ObjectFootprint, HeadingIsTheYawOfTheSample) {
  deltaarray::ObjectSample s;
  s.orientation = Eigen::AngleAxisd(2.5, Vec3::UnitZ()) * Eigen::AngleAxisd(0.1, Vec3::UnitX());
  EXPECT_NEAR(s.heading(), 2.5, 1e-12);
  s.orientation = Eigen::AngleAxisd(-3.0, Vec3::UnitZ());
  EXPECT_NEAR(s.heading(), -3.0, 1e-12);
}

TEST(ObjectFootprint, SignedDistanceIsPositiveInsideAndExactForBothShapes) {
  using deltaarray::Vec2;
  const ObjectSpec box = ObjectSpec::cuboid(0.10, 0.06, 0.01, 0.1);
  const Vec2 c(0.2, -0.1);
  const double yaw = deltaarray::kPi / 2;  // body x along world y
  // Body (0.02, 0): 0.03 from the x side, 0.03 from the y side.
  EXPECT_NEAR(box.footprintSignedDistance(c, yaw, c + Vec2(0.0, 0.02)), 0.03, 1e-12);
  EXPECT_NEAR(box.footprintSignedDistance(c, yaw, c + Vec2(0.01, 0.0)), 0.02, 1e-12);
  // Outside a side, and beyond a corner (Euclidean distance to it).
  EXPECT_NEAR(box.footprintSignedDistance(c, yaw, c + Vec2(0.04, 0.0)), -0.01, 1e-12);
  EXPECT_NEAR(box.footprintSignedDistance(c, yaw, c + Vec2(0.034, 0.054)),
              -std::hypot(0.004, 0.004), 1e-12);
  const ObjectSpec disk = ObjectSpec::disk(0.05, 0.01, 0.1);
  EXPECT_NEAR(disk.footprintSignedDistance(c, 1.0, c + Vec2(0.03, 0.0)), 0.02, 1e-12);
  EXPECT_NEAR(disk.footprintSignedDistance(c, 1.0, c + Vec2(0.0, -0.08)), -0.03, 1e-12);
  // Consistent with footprintContains.
  for (double x = -0.07; x <= 0.07; x += 0.0133)
    for (double y = -0.07; y <= 0.07; y += 0.0117) {
      const Vec2 p = c + Vec2(x, y);
      EXPECT_EQ(box.footprintSignedDistance(c, 0.4, p) >= 0.0, box.footprintContains(c, 0.4, p));
    }
}
