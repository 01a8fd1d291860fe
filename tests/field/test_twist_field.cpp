// Twist fields: rigid planar motion as a velocity field, against hand values and finite
// differences of the rigid motion; the rotation special case; composition; bad input.
#include <deltaarray/core/pose.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/grid/grid.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;

namespace twist_field_test {

// Where the body point that is at p at time 0 is at time t, when the body's point c moves
// at v and the body turns at omega: c + v t + R(omega t) (p - c).
Vec2 movedPoint(const Vec2& v, double omega, const Vec2& c, const Vec2& p, double t) {
  return c + v * t + Eigen::Rotation2Dd(omega * t) * (p - c);
}

}  // namespace twist_field_test

TEST(TwistField, HandComputedVelocities) {
  const da::TwistField f(Vec2(0.02, -0.01), 0.5, Vec2(0.1, 0.2));
  // At the centre: v. One decimetre along +x: v + 0.5 (0, 0.1). Along +y: v + 0.5 (-0.1, 0).
  EXPECT_TRUE(f.velocity(0, Vec2(0.1, 0.2)).isApprox(Vec2(0.02, -0.01), 1e-15));
  EXPECT_TRUE(f.velocity(3, Vec2(0.2, 0.2)).isApprox(Vec2(0.02, 0.04), 1e-15));
  EXPECT_TRUE(f.velocity(7, Vec2(0.1, 0.3)).isApprox(Vec2(-0.03, -0.01), 1e-15));
  EXPECT_TRUE(f.velocity(1, Vec2(0.0, 0.0)).isApprox(Vec2(0.02 + 0.1, -0.01 - 0.05), 1e-15));
  EXPECT_EQ(f.omega(), 0.5);
  EXPECT_TRUE(f.center().isApprox(Vec2(0.1, 0.2)));
  EXPECT_TRUE(f.twist().v.isApprox(Vec2(0.02, -0.01)));
  static_assert(da::is_velocity_field_v<da::TwistField>);
  static_assert(!da::has_walls_v<da::TwistField>);
}

TEST(TwistField, IsTheDerivativeOfTheRigidMotion) {
  const Vec2 v(-0.03, 0.015), c(0.05, -0.02);
  const double omega = -1.3, h = 1e-6;
  const da::TwistField f(v, omega, c);
  for (int k = 0; k < 50; ++k) {
    const Vec2 p = c + 0.002 * k * Vec2(std::cos(0.7 * k), std::sin(0.7 * k));
    const Vec2 fd = (twist_field_test::movedPoint(v, omega, c, p, h) -
                     twist_field_test::movedPoint(v, omega, c, p, -h)) /
                    (2 * h);
    EXPECT_NEAR((f.velocity(k, p) - fd).norm(), 0.0, 1e-9) << "p = " << p.transpose();
    // Rigid: the relative velocity of two points is perpendicular to their separation.
    const Vec2 q = p + Vec2(0.01, -0.02);
    EXPECT_NEAR((f.velocity(0, q) - f.velocity(0, p)).dot(q - p), 0.0, 1e-16);
  }
}

TEST(TwistField, RotationIsTheSpecialCaseWithoutTranslation) {
  const Vec2 c(0.1, 0.1);
  const auto rot = da::TwistField::rotation(c, 0.8);
  EXPECT_TRUE(rot.velocity().isZero());
  EXPECT_TRUE(rot.velocity(0, c).isZero());
  for (int k = 0; k < 24; ++k) {
    const Vec2 r = (0.01 + 0.004 * k) * Vec2(std::cos(0.3 * k), std::sin(0.3 * k));
    const Vec2 vel = rot.velocity(k, c + r);
    EXPECT_NEAR(vel.dot(r), 0.0, 1e-17);                // tangential
    EXPECT_NEAR(vel.norm(), 0.8 * r.norm(), 1e-15);     // speed grows with the radius
    EXPECT_GT(r.x() * vel.y() - r.y() * vel.x(), 0.0);  // counter-clockwise for omega > 0
    EXPECT_TRUE(vel.isApprox(da::TwistField(Vec2::Zero(), 0.8, c).velocity(k, c + r)));
  }
  // A rotation about another point is a rotation about c plus a translation: v = omega x (c - d).
  const Vec2 d(0.3, -0.2);
  const da::TwistField moved(da::crossZ(0.8, c - d), 0.8, c);
  const auto aboutD = da::TwistField::rotation(d, 0.8);
  for (int k = 0; k < 10; ++k) {
    const Vec2 p(0.03 * k, -0.01 * k);
    EXPECT_TRUE(moved.velocity(0, p).isApprox(aboutD.velocity(0, p), 1e-14));
  }
}

TEST(TwistField, ComposesWithTheOtherFields) {
  const auto rot = da::TwistField::rotation(Vec2(0.1, 0.1), 0.5);
  const da::UniformField drift(Vec2(0.01, 0.02));
  const auto both = da::sum(rot, drift);
  const auto half = da::scaled(both, 0.5);
  static_assert(da::is_velocity_field_v<decltype(half)>);
  for (int k = 0; k < 10; ++k) {
    const Vec2 p(0.02 * k, 0.15 - 0.01 * k);
    // rotation + uniform = the twist with that translation.
    const Vec2 expected = da::TwistField(Vec2(0.01, 0.02), 0.5, Vec2(0.1, 0.1)).velocity(k, p);
    EXPECT_TRUE(both.velocity(k, p).isApprox(expected, 1e-15));
    EXPECT_TRUE(half.velocity(k, p).isApprox(0.5 * expected, 1e-15));
  }
  // Two twists add as twists (about the same centre).
  const auto twoTwists = da::sum(da::TwistField(Vec2(0.01, 0.0), 0.2, Vec2::Zero()),
                                 da::TwistField(Vec2(0.0, 0.01), -0.5, Vec2::Zero()));
  EXPECT_TRUE(
      twoTwists.velocity(0, Vec2(0.1, 0.0))
          .isApprox(da::TwistField(Vec2(0.01, 0.01), -0.3).velocity(0, Vec2(0.1, 0.0)), 1e-15));
  // With walls on top, as every other field.
  da::WallMask mask(4);
  mask.raise(1);
  const auto walled = da::withWalls(rot, mask);
  EXPECT_TRUE(walled.raised(1));
  EXPECT_TRUE(walled.velocity(2, Vec2(0.2, 0.1)).isApprox(rot.velocity(2, Vec2(0.2, 0.1))));
}

TEST(TwistField, DoesNotCapItsSpeedLikeTheOtherOpenLoopFields) {
  // Saturation is the controller's (per-delta stroke, tests/control); the field is linear.
  const auto rot = da::TwistField::rotation(Vec2::Zero(), 2.0);
  EXPECT_NEAR(rot.velocity(0, Vec2(1000.0, 0.0)).y(), 2000.0, 1e-9);
}

TEST(TwistField, RejectsNonFiniteParametersNamingTheFunction) {
  using da::test::expectInvalid;
  using da::test::kInf;
  using da::test::kNaN;
  expectInvalid([] { da::TwistField(Vec2(kNaN, 0.0)); },
                "TwistField::setVelocity: velocity (m/s) must be finite, got nan at (0, 0)");
  expectInvalid([] { da::TwistField(Vec2::Zero(), kInf); },
                "TwistField::setOmega: omega (rad/s) must be finite, got inf");
  expectInvalid([] { da::TwistField(Vec2::Zero(), 0.0, Vec2(0.0, -kInf)); },
                "TwistField::setCenter: center (m) must be finite, got -inf at (1, 0)");
  expectInvalid([] { da::TwistField::rotation(Vec2(kNaN, 0.0), 1.0); },
                "TwistField::rotation: center (m) must be finite");
  expectInvalid([] { da::TwistField::rotation(Vec2::Zero(), kNaN); },
                "TwistField::rotation: omega (rad/s) must be finite, got nan");
  da::TwistField f(Vec2(0.01, 0.0), 0.1);
  expectInvalid([&] { f.setTwist(da::Twist2(Vec2::Zero(), kNaN)); },
                "TwistField::setTwist: twist omega (rad/s) must be finite, got nan");
  expectInvalid([&] { f.setTwist(da::Twist2(Vec2(kInf, 0.0), 0.0)); },
                "TwistField::setTwist: twist velocity (m/s) must be finite");
  expectInvalid([&] { f.setOmega(kNaN); }, "TwistField::setOmega");
  // A failed setter keeps the field.
  EXPECT_EQ(f.omega(), 0.1);
  EXPECT_TRUE(f.velocity().isApprox(Vec2(0.01, 0.0)));
}
