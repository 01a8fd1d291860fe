// Planar poses and twists (SE(2) helpers) and timed pose paths: values, identities,
// interpolation, feed-forward twists against finite differences, bad input.
#include <deltaarray/core/pose.hpp>
#include <deltaarray/core/pose_path.hpp>
#include <deltaarray/core/random.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Pose2;
using da::Vec2;

namespace pose_test {

// |a - b| for headings, modulo 2 pi.
double angleDistance(double a, double b) {
  return std::abs(da::wrapAngle(a - b));
}

void expectPoseNear(const Pose2& a, const Pose2& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(angleDistance(a.yaw, b.yaw), 0.0, tol) << "yaw " << a.yaw << " vs " << b.yaw;
}

// A path with turns across +-pi, different segment durations and a turn in place.
da::PosePath testPath() {
  return da::PosePath({Pose2(0.0, 0.0, 3.0), Pose2(0.1, 0.0, -3.0), Pose2(0.1, 0.05, -3.0),
                       Pose2(0.1, 0.05, -1.0), Pose2(-0.02, 0.1, 0.5)},
                      {1.0, 2.0, 2.5, 4.0, 7.0});
}

}  // namespace pose_test

TEST(WrapAngle, MapsIntoTheHalfOpenIntervalAndKeepsRepresentatives) {
  EXPECT_EQ(da::wrapAngle(0.0), 0.0);
  EXPECT_EQ(da::wrapAngle(da::kPi), da::kPi);
  EXPECT_EQ(da::wrapAngle(-da::kPi), da::kPi);  // (-pi, pi]: -pi is pi
  EXPECT_EQ(da::wrapAngle(1.0), 1.0);           // already in range: unchanged, exactly
  EXPECT_EQ(da::wrapAngle(-3.1), -3.1);
  EXPECT_NEAR(da::wrapAngle(3 * da::kPi), da::kPi, 1e-12);
  EXPECT_NEAR(da::wrapAngle(-3 * da::kPi), da::kPi, 1e-12);
  EXPECT_NEAR(da::wrapAngle(da::kPi + 0.1), -da::kPi + 0.1, 1e-12);
  EXPECT_NEAR(da::wrapAngle(-da::kPi - 0.1), da::kPi - 0.1, 1e-12);
  EXPECT_NEAR(da::wrapAngle(6.0), 6.0 - da::kTwoPi, 1e-15);
  da::Rng rng(7);
  for (int k = 0; k < 2000; ++k) {
    const double a = rng.uniform(-100.0, 100.0);
    const double w = da::wrapAngle(a);
    EXPECT_GT(w, -da::kPi);
    EXPECT_LE(w, da::kPi);
    const double turns = (a - w) / da::kTwoPi;
    EXPECT_NEAR(turns, std::round(turns), 1e-12);
  }
  EXPECT_TRUE(std::isnan(da::wrapAngle(da::test::kNaN)));
  EXPECT_TRUE(std::isnan(da::wrapAngle(da::test::kInf)));
}

TEST(WrapAngle, WithAPeriodPicksTheNearestEquivalentAngle) {
  const double q = da::kPi / 2;  // a square
  EXPECT_NEAR(da::wrapAngle(0.3, q), 0.3, 1e-15);
  EXPECT_NEAR(da::wrapAngle(80 * da::kPi / 180, q), -10 * da::kPi / 180, 1e-12);
  EXPECT_NEAR(da::wrapAngle(-80 * da::kPi / 180, q), 10 * da::kPi / 180, 1e-12);
  EXPECT_NEAR(da::wrapAngle(q / 2, q), q / 2, 1e-15);   // the tie goes to +period / 2
  EXPECT_NEAR(da::wrapAngle(-q / 2, q), q / 2, 1e-15);  // -period / 2 is excluded
  EXPECT_NEAR(da::wrapAngle(3.0, q), 3.0 - 2 * q, 1e-12);
}

TEST(Pose2, ComposeInverseAndBetweenAreTheGroupOperations) {
  const Pose2 a(0.3, -0.2, 2.5), b(-0.1, 0.4, 1.9);
  // compose by hand: R(2.5) (-0.1, 0.4) + (0.3, -0.2), heading 4.4 - 2 pi.
  const double c = std::cos(2.5), s = std::sin(2.5);
  const Pose2 ab = da::compose(a, b);
  EXPECT_NEAR(ab.x, c * -0.1 - s * 0.4 + 0.3, 1e-15);
  EXPECT_NEAR(ab.y, s * -0.1 + c * 0.4 - 0.2, 1e-15);
  EXPECT_NEAR(ab.yaw, 4.4 - da::kTwoPi, 1e-15);
  pose_test::expectPoseNear(a * b, ab, 0.0);
  // Group identities, and agreement with 3x3 homogeneous matrices.
  pose_test::expectPoseNear(da::compose(a, da::inverse(a)), Pose2::identity(), 1e-15);
  pose_test::expectPoseNear(da::compose(da::inverse(a), a), Pose2::identity(), 1e-15);
  pose_test::expectPoseNear(da::compose(a, da::between(a, b)), b, 1e-15);
  auto homogeneous = [](const Pose2& p) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    m.topLeftCorner<2, 2>() = p.rotation();
    m.topRightCorner<2, 1>() = p.position();
    return m;
  };
  const Eigen::Matrix3d m = homogeneous(a) * homogeneous(b);
  EXPECT_TRUE(m.isApprox(homogeneous(ab), 1e-14));
  EXPECT_TRUE(homogeneous(da::inverse(a)).isApprox(homogeneous(a).inverse(), 1e-14));
  const Vec2 p(0.05, 0.07);
  EXPECT_TRUE(a.transform(p).isApprox(a.rotation() * p + a.position(), 1e-15));
  EXPECT_TRUE(da::inverse(a).transform(a.transform(p)).isApprox(p, 1e-14));
  // between(goal, measured) is the error in the goal's frame.
  const Pose2 goal(1.0, 1.0, da::kPi / 2), measured(1.0, 1.2, da::kPi / 2 + 0.1);
  pose_test::expectPoseNear(da::between(goal, measured), Pose2(0.2, 0.0, 0.1), 1e-15);
}

TEST(Pose2, InterpolationTurnsTheShortWay) {
  const Pose2 a(0.0, 0.0, 3.0), b(1.0, 2.0, -3.0);  // 0.28 rad apart through pi
  const Pose2 mid = da::interpolate(a, b, 0.5);
  EXPECT_NEAR(mid.x, 0.5, 1e-15);
  EXPECT_NEAR(mid.y, 1.0, 1e-15);
  EXPECT_NEAR(mid.yaw, da::kPi, 1e-12);
  pose_test::expectPoseNear(da::interpolate(a, b, 0.0), a, 0.0);
  pose_test::expectPoseNear(da::interpolate(a, b, 1.0), b, 1e-15);
  const Pose2 q = da::interpolate(a, b, 0.25);
  EXPECT_NEAR(q.yaw, 3.0 + 0.25 * (da::kTwoPi - 6.0), 1e-12);
  // Never more than pi of turn between a and b, and monotone along the way.
  const Pose2 c(0.0, 0.0, -0.5), d(0.0, 0.0, 2.5);
  double prev = c.yaw;
  for (int k = 1; k <= 10; ++k) {
    const double y = da::interpolate(c, d, 0.1 * k).yaw;
    EXPECT_NEAR(y - prev, 0.3, 1e-12);
    prev = y;
  }
}

TEST(Twist2, PointVelocitiesAndTheirLargestSpeedOverADisk) {
  const da::Twist2 t(Vec2(0.02, -0.01), 0.5);
  EXPECT_TRUE(t.velocityAt(Vec2(0.1, 0.0)).isApprox(Vec2(0.02, 0.04), 1e-15));
  EXPECT_TRUE(t.velocityAt(Vec2(0.0, 0.1)).isApprox(Vec2(-0.03, -0.01), 1e-15));
  EXPECT_TRUE(da::crossZ(2.0, Vec2(1.0, 3.0)).isApprox(Vec2(-6.0, 2.0)));
  const double bound = t.maxSpeedWithin(0.07);
  EXPECT_NEAR(bound, std::hypot(0.02, 0.01) + 0.5 * 0.07, 1e-15);
  double largest = 0.0;
  for (int k = 0; k < 3600; ++k) {
    const double phi = da::kTwoPi * k / 3600;
    largest = std::max(largest, t.velocityAt(0.07 * Vec2(std::cos(phi), std::sin(phi))).norm());
  }
  EXPECT_LE(largest, bound + 1e-15);
  EXPECT_NEAR(largest, bound, 1e-6);  // attained: the bound is the maximum
}

TEST(PosePath, PassesThroughItsWaypointsAndHoldsOutsideItsTimes) {
  const da::PosePath path = pose_test::testPath();
  ASSERT_EQ(path.size(), 5);
  for (int k = 0; k < path.size(); ++k)
    pose_test::expectPoseNear(path.pose(path.time(k)), path.waypoint(k), 1e-15);
  pose_test::expectPoseNear(path.pose(-5.0), path.waypoint(0), 0.0);
  pose_test::expectPoseNear(path.pose(100.0), path.waypoint(4), 0.0);
  EXPECT_TRUE(path.twist(0.5).velocityAt(Vec2(1, 1)).isZero());
  EXPECT_TRUE(path.twist(7.0).v.isZero());
  EXPECT_EQ(path.twist(7.0).omega, 0.0);
  EXPECT_EQ(path.startTime(), 1.0);
  EXPECT_EQ(path.endTime(), 7.0);
  EXPECT_EQ(path.duration(), 6.0);
  EXPECT_EQ(path.segment(0.0), 0);
  EXPECT_EQ(path.segment(2.0), 1);
  EXPECT_EQ(path.segment(6.9), 3);
  EXPECT_EQ(path.segment(9.0), 3);
}

TEST(PosePath, MidpointsAreLinearInPositionAndShortestInHeading) {
  const da::PosePath path = pose_test::testPath();
  // Segment 0: (0, 0, 3) -> (0.1, 0, -3) over [1, 2]: heading through pi.
  pose_test::expectPoseNear(path.pose(1.5), Pose2(0.05, 0.0, da::kPi), 1e-12);
  // Segment 3: (0.1, 0.05, -1) -> (-0.02, 0.1, 0.5) over [4, 7].
  pose_test::expectPoseNear(path.pose(5.5), Pose2(0.04, 0.075, -0.25), 1e-12);
  // Segment 2 turns in place.
  pose_test::expectPoseNear(path.pose(3.25), Pose2(0.1, 0.05, -2.0), 1e-12);
  // Headings stay in (-pi, pi] everywhere.
  for (double t = 0.0; t < 8.0; t += 0.01) {
    EXPECT_GT(path.pose(t).yaw, -da::kPi);
    EXPECT_LE(path.pose(t).yaw, da::kPi);
  }
}

TEST(PosePath, FeedForwardTwistIsTheDerivativeOfThePose) {
  const da::PosePath path = pose_test::testPath();
  const double h = 1e-6;
  int checked = 0;
  for (double t = 1.013; t < 7.0; t += 0.05) {
    // Skip the kinks at the waypoints, where the derivative jumps.
    bool nearWaypoint = false;
    for (double tk : path.times())
      nearWaypoint = nearWaypoint || std::abs(t - tk) < 2 * h;
    if (nearWaypoint) continue;
    const Pose2 a = path.pose(t - h), b = path.pose(t + h);
    const da::Twist2 tw = path.twist(t);
    EXPECT_NEAR(tw.v.x(), (b.x - a.x) / (2 * h), 1e-8) << "t = " << t;
    EXPECT_NEAR(tw.v.y(), (b.y - a.y) / (2 * h), 1e-8) << "t = " << t;
    EXPECT_NEAR(tw.omega, da::wrapAngle(b.yaw - a.yaw) / (2 * h), 1e-7) << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // Hand values: segment 0 moves at 0.1 m/s and turns at (2 pi - 6) rad/s.
  EXPECT_TRUE(path.twist(1.5).v.isApprox(Vec2(0.1, 0.0), 1e-15));
  EXPECT_NEAR(path.twist(1.5).omega, da::kTwoPi - 6.0, 1e-12);
  EXPECT_NEAR(path.maxLinearSpeed(), 0.1, 1e-15);
  EXPECT_NEAR(path.maxAngularSpeed(), 2.0 / 1.5, 1e-12);  // the turn in place, segment 2
  EXPECT_NEAR(path.length(), 0.1 + 0.05 + std::hypot(0.12, 0.05), 1e-15);
}

TEST(PosePath, FromSpeedSetsTheTimesFromArcLengthAndTurns) {
  const std::vector<Pose2> w = {Pose2(0.0, 0.0, 0.0), Pose2(0.03, 0.04, 0.0),
                                Pose2(0.03, 0.04, 1.0), Pose2(0.03, 0.0, 1.2)};
  const auto path = da::PosePath::fromSpeed(w, 0.01, 0.5, 2.0);
  ASSERT_EQ(path.size(), 4);
  EXPECT_NEAR(path.time(0), 2.0, 0.0);
  EXPECT_NEAR(path.time(1), 7.0, 1e-12);   // 0.05 m at 0.01 m/s
  EXPECT_NEAR(path.time(2), 9.0, 1e-12);   // 1 rad at 0.5 rad/s
  EXPECT_NEAR(path.time(3), 13.0, 1e-12);  // 0.04 m at 0.01 m/s (0.2 rad needs only 0.4 s)
  EXPECT_NEAR(path.twist(4.0).v.norm(), 0.01, 1e-15);
  EXPECT_NEAR(path.twist(10.0).v.norm(), 0.01, 1e-15);
  EXPECT_NEAR(path.twist(10.0).omega, 0.05, 1e-12);
  // Without an angular speed a turn in place has no duration.
  da::test::expectInvalid([&] { da::PosePath::fromSpeed(w, 0.01); },
                          "PosePath::fromSpeed: segment 1 (waypoints 1 and 2) must take time > 0");
}

TEST(PosePath, RejectsBadInputNamingTheFunctionAndTheValue) {
  using da::test::expectInvalid;
  using da::test::kInf;
  using da::test::kNaN;
  const Pose2 a(0, 0, 0), b(0.1, 0, 0);
  expectInvalid([&] { da::PosePath({a}, {0.0}); },
                "PosePath: expected at least two waypoints, got 1");
  expectInvalid(
      [&] {
        da::PosePath({a, b}, {0.0});
      },
      "PosePath: expected one time per waypoint (2), got 1");
  expectInvalid(
      [&] {
        da::PosePath({a, b}, {1.0, 1.0});
      },
      "PosePath: times must increase strictly, got time 1 = 1 s after 1 s");
  expectInvalid([&] { da::PosePath({a, b, a}, {0.0, 2.0, 1.0}); }, "got time 2 = 1 s after 2 s");
  expectInvalid(
      [&] {
        da::PosePath({a, b}, {0.0, kNaN});
      },
      "PosePath: time 1 must be finite, got nan");
  expectInvalid(
      [&] {
        da::PosePath({a, Pose2(0.1, kInf, 0)}, {0.0, 1.0});
      },
      "PosePath: waypoint 1 must be finite, got (0.1, inf, 0)");
  expectInvalid([&] { da::PosePath({Pose2(0, 0, kNaN), b}, {0.0, 1.0}); }, "waypoint 0");
  expectInvalid([&] { da::PosePath::fromSpeed({a}, 1.0); },
                "PosePath::fromSpeed: expected at least two waypoints, got 1");
  expectInvalid(
      [&] {
        da::PosePath::fromSpeed({a, b}, 0.0);
      },
      "PosePath::fromSpeed: speed (m/s) must be finite and > 0, got 0");
  expectInvalid([&] { da::PosePath::fromSpeed({a, b}, -0.1); }, "got -0.1");
  expectInvalid([&] { da::PosePath::fromSpeed({a, b}, kInf); }, "speed (m/s) must be finite");
  expectInvalid(
      [&] {
        da::PosePath::fromSpeed({a, b}, 0.1, -1.0);
      },
      "PosePath::fromSpeed: angularSpeed (rad/s) must be finite and >= 0, got -1");
  expectInvalid(
      [&] {
        da::PosePath::fromSpeed({a, b}, 0.1, 0.0, kNaN);
      },
      "PosePath::fromSpeed: startTime (s) must be finite, got nan");
  expectInvalid([&] { da::PosePath::fromSpeed({a, a}, 0.1); }, "repeated waypoint");
  const da::PosePath path({a, b}, {0.0, 1.0});
  expectInvalid([&] { path.pose(kNaN); }, "PosePath::pose: time t (s) must be finite, got nan");
  expectInvalid([&] { path.twist(kInf); }, "PosePath::twist: time t (s) must be finite");
  expectInvalid([&] { path.segment(kNaN); }, "PosePath::segment");
  expectInvalid([&] { path.waypoint(2); }, "PosePath::waypoint: index must be in [0, 2), got 2");
  expectInvalid([&] { path.time(-1); }, "PosePath::time: index must be in [0, 2), got -1");
}
