// Force-limited fingertips (sim/fingertip_yield.hpp): the yield offsets, engine-agnostic.
#include <gtest/gtest.h>

#include <cmath>

#include "deltaarray/sim/sim.hpp"
#include "test_support.hpp"

namespace fingertip_yield_test {

using namespace deltaarray;

const ObjectSpec kBox = ObjectSpec::cuboid(0.1, 0.06, 0.01, 0.1);
constexpr double kRadius = 0.006;

// One fingertip pressed `depth` into the +x side face of kBox (centred at p, heading yaw).
PointMatrix sideFaceTip(const Vec3& p, double yaw, double depth) {
  const Mat3 R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  PointMatrix P(1, 3);
  P.row(0) = (p + R * Vec3(0.05 + kRadius - depth, 0.01, 0.0)).transpose();
  return P;
}

TEST(FingertipYield, OptionsRejectWhatIsNotALimit) {
  FingertipYieldOptions o;
  EXPECT_FALSE(o.limited());
  o.maxForce = 20.0;
  EXPECT_TRUE(o.limited());
  o.validate();
  for (const double bad : {0.0, -1.0, test::kNaN}) {
    o.maxForce = bad;
    test::expectInvalid([&] { o.validate(); }, "FingertipYieldOptions: maxForce must be > 0 N");
  }
  o.maxForce = 20.0;
  for (const double bad : {0.0, -0.1, test::kInf, test::kNaN}) {
    o.recoverySpeed = bad;
    test::expectInvalid([&] { o.validate(); }, "recoverySpeed (m/s)");
  }
}

TEST(FingertipYield, APressingFingertipIsHeldBackToTheYieldDepthAlongTheNormal) {
  const Vec3 p(0.2, -0.1, 0.03);
  const double yaw = 0.7;
  const Mat3 R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  const PointMatrix P = sideFaceTip(p, yaw, 0.004);
  PointMatrix offsets = PointMatrix::Zero(1, 3);
  ASSERT_TRUE(yieldFingertips(kBox, R, p, P, kRadius, 0.001, 0.0, offsets));
  // Back along the face normal (world: R x) by exactly the excess depth.
  EXPECT_TRUE(offsets.row(0).transpose().isApprox(0.003 * (R * Vec3::UnitX()), 1e-12));
  const Vec3 tip = (P + offsets).row(0).transpose();
  const SphereContact c = sphereObjectContact(kBox, R.transpose() * (tip - p), kRadius);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.depth, 0.001, 1e-12);
}

TEST(FingertipYield, AFingertipWithinTheLimitIsLeftAlone) {
  const PointMatrix P = sideFaceTip(Vec3::Zero(), 0.0, 0.0008);
  PointMatrix offsets = PointMatrix::Zero(1, 3);
  EXPECT_FALSE(
      yieldFingertips(kBox, Mat3::Identity(), Vec3::Zero(), P, kRadius, 0.001, 1e-4, offsets));
  EXPECT_TRUE(offsets.isZero(0.0));
}

TEST(FingertipYield, AYieldedFingertipReturnsAtTheRecoverySpeedUntilItPressesAgain) {
  // Yielded by 3 mm along +x; the obstruction is gone (the object moved away).
  PointMatrix P(1, 3);
  P << 1.0, 1.0, 1.0;
  PointMatrix offsets(1, 3);
  offsets << 0.003, 0.0, 0.0;
  ASSERT_TRUE(
      yieldFingertips(kBox, Mat3::Identity(), Vec3::Zero(), P, kRadius, 0.001, 0.001, offsets));
  EXPECT_NEAR(offsets(0, 0), 0.002, 1e-15);
  ASSERT_TRUE(
      yieldFingertips(kBox, Mat3::Identity(), Vec3::Zero(), P, kRadius, 0.001, 0.005, offsets));
  EXPECT_EQ(offsets(0, 0), 0.0);  // no overshoot past the setpoint
  EXPECT_FALSE(
      yieldFingertips(kBox, Mat3::Identity(), Vec3::Zero(), P, kRadius, 0.001, 0.005, offsets));

  // Still obstructed: the return is undone and the fingertip stays at the yield depth.
  const PointMatrix Q = sideFaceTip(Vec3::Zero(), 0.0, 0.004);
  offsets << 0.003, 0.0, 0.0;
  ASSERT_TRUE(
      yieldFingertips(kBox, Mat3::Identity(), Vec3::Zero(), Q, kRadius, 0.001, 0.0005, offsets));
  EXPECT_NEAR(offsets(0, 0), 0.003, 1e-15);
}

}  // namespace fingertip_yield_test
