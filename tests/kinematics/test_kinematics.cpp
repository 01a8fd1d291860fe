// Tests of the kinematics module: rotary and linear delta robots (one conformance suite for
// both), workspace queries, array-wide commands, defects and RobotWorkspace.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <deltaarray/kinematics/kinematics.hpp>
#if __has_include(<deltaarray/control/array_controller.hpp>)
#include <deltaarray/control/array_controller.hpp>
#include <deltaarray/field/fields.hpp>
#include <deltaarray/gait/phase_partition.hpp>
#include <deltaarray/grid/hex_grid.hpp>
#include <deltaarray/trajectory/ellipse.hpp>
#endif

#include "test_support.hpp"

namespace {

using deltaarray::ArrayKinematics;
using deltaarray::DeltaDefects;
using deltaarray::kPi;
using deltaarray::LinearDelta;
using deltaarray::LinearDeltaGeometry;
using deltaarray::Mat3;
using deltaarray::PointMatrix;
using deltaarray::Reach;
using deltaarray::ReachVector;
using deltaarray::RotaryDelta;
using deltaarray::RotaryDeltaGeometry;
using deltaarray::Vec2;
using deltaarray::Vec3;
using deltaarray::test::expectInvalid;
using deltaarray::test::kInf;
using deltaarray::test::kNaN;

// ---- compile-time interface -----------------------------------------------------------------

struct OnlyInverse {
  static constexpr const char* kName = "OnlyInverse";
  Reach inverse(const Vec3&, Vec3&) const { return Reach::kOk; }
};
static_assert(deltaarray::is_delta_robot_v<RotaryDelta>);
static_assert(deltaarray::is_delta_robot_v<LinearDelta>);
static_assert(!deltaarray::is_delta_robot_v<int>);
static_assert(!deltaarray::is_delta_robot_v<OnlyInverse>);
#ifdef __cpp_concepts
static_assert(deltaarray::concepts::DeltaRobot<RotaryDelta> &&
              !deltaarray::concepts::DeltaRobot<OnlyInverse>);
#endif

// Rz(angle) p.
Vec3 rotZ(double angle, const Vec3& p) {
  return Vec3(std::cos(angle) * p.x() - std::sin(angle) * p.y(),
              std::sin(angle) * p.x() + std::cos(angle) * p.y(), p.z());
}

// Seeded reachable points inside the robot's reachable bounds.
template <typename Robot>
PointMatrix samples(const Robot& robot, int n, std::uint64_t seed) {
  const Eigen::AlignedBox3d box = deltaarray::reachableBounds(robot, 9, 1e-3);
  PointMatrix p = deltaarray::sampleReachable(robot, box, n, seed);
  EXPECT_EQ(p.rows(), n);
  return p;
}

// The default geometry with joint limits so wide that the legs' reach bounds the workspace.
template <typename Robot>
Robot widened();
template <>
RotaryDelta widened<RotaryDelta>() {
  RotaryDeltaGeometry g;
  g.jointMin = -kPi;
  g.jointMax = kPi;
  return RotaryDelta(g);
}
template <>
LinearDelta widened<LinearDelta>() {
  LinearDeltaGeometry g;
  g.strokeMin = -1.0;
  g.strokeMax = 1.0;
  return LinearDelta(g);
}

// ---- conformance suite for every robot model ------------------------------------------------

// Names the typed tests by the robot ("RobotConformance/RotaryDelta.HomeIs...").
struct RobotNames {
  template <typename T>
  static std::string GetName(int) {
    return T::kName;
  }
};

template <typename Robot>
class RobotConformance : public ::testing::Test {};
using Robots = ::testing::Types<RotaryDelta, LinearDelta>;
TYPED_TEST_SUITE(RobotConformance, Robots, RobotNames);

TYPED_TEST(RobotConformance, ForwardOfInverseIsIdentityOnThousandsOfReachablePoints) {
  const TypeParam robot;
  const PointMatrix p = samples(robot, 4000, 20261214);
  double worst = 0.0, worstJoint = 0.0;
  for (int i = 0; i < p.rows(); ++i) {
    const Vec3 target = p.row(i).transpose();
    Vec3 q = Vec3::Zero(), back = Vec3::Zero(), q2 = Vec3::Zero();
    ASSERT_EQ(robot.inverse(target, q), Reach::kOk) << target.transpose();
    ASSERT_EQ(robot.forward(q, back), Reach::kOk) << q.transpose();
    ASSERT_EQ(robot.inverse(back, q2), Reach::kOk);
    worst = std::max(worst, (back - target).norm());
    worstJoint = std::max(worstJoint, (q2 - q).cwiseAbs().maxCoeff());
    EXPECT_TRUE(robot.withinLimits(q));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worstJoint, 1e-9);
}

// Geometries a user may build, each with how far apart random joints may be for its legs to
// close often: the default, one with the joint range widened until the legs bound the reach,
// and ones far from the defaults (for the linear delta: R 200 mm, leg 300 mm, stroke
// -100..250 mm, where legs can point below their carriages, and a 2 m stroke).
template <typename Robot>
struct GeometryCase {
  Robot robot;
  double jointSpread;  // rad or m
};
template <typename Robot>
std::vector<GeometryCase<Robot>> variedGeometries();
template <>
std::vector<GeometryCase<RotaryDelta>> variedGeometries<RotaryDelta>() {
  RotaryDeltaGeometry big;
  big.baseRadius = 0.2;
  big.effectorRadius = 0.05;
  big.upperArm = 0.15;
  big.forearm = 0.4;
  return {{RotaryDelta(), kPi}, {widened<RotaryDelta>(), kPi}, {RotaryDelta(big), kPi}};
}
template <>
std::vector<GeometryCase<LinearDelta>> variedGeometries<LinearDelta>() {
  LinearDeltaGeometry big;
  big.baseRadius = 0.2;
  big.platformRadius = 0.05;
  big.leg = 0.3;
  big.strokeMin = -0.1;
  big.strokeMax = 0.25;
  big.homeStroke = 0.0;
  LinearDeltaGeometry longStroke;  // default triangles and leg, a 2 m stroke
  longStroke.strokeMin = -1.0;
  longStroke.strokeMax = 1.0;
  longStroke.homeStroke = 0.0;
  return {{LinearDelta(), 0.02},
          {widened<LinearDelta>(), 0.09},
          {LinearDelta(big), 0.35},
          {LinearDelta(longStroke), 0.09}};
}

// Forward and inverse describe one assembly branch: every pose forward() accepts is one that
// inverse() returns the same joints for, over random joints anywhere in the joint box.
TYPED_TEST(RobotConformance, InverseOfForwardIsIdentityOverRandomJointsForVariedGeometries) {
  int geometry = 0;
  for (const auto& [robot, jointSpread] : variedGeometries<TypeParam>()) {
    std::mt19937_64 rng(20261214 + static_cast<unsigned>(geometry));
    const Vec3 lo = robot.lowerLimits(), hi = robot.upperLimits();
    int accepted = 0, mismatched = 0;
    for (int i = 0; i < 4000; ++i) {
      const double centre = std::uniform_real_distribution<double>(lo(0), hi(0))(rng);
      Vec3 q;
      for (int k = 0; k < 3; ++k)
        q(k) = std::clamp(
            centre + std::uniform_real_distribution<double>(-jointSpread, jointSpread)(rng), lo(k),
            hi(k));
      Vec3 p, q2 = Vec3::Zero();
      if (!deltaarray::ok(robot.forward(q, p))) continue;
      ++accepted;
      if (robot.inverse(p, q2) != Reach::kOk || !((q2 - q).cwiseAbs().maxCoeff() < 1e-9)) {
        if (mismatched++ < 3)
          ADD_FAILURE() << "geometry " << geometry << ": q = " << q.transpose()
                        << " -> p = " << p.transpose() << " -> " << q2.transpose();
      }
    }
    EXPECT_EQ(mismatched, 0) << "geometry " << geometry << " of " << accepted << " accepted";
    EXPECT_GT(accepted, 400) << "geometry " << geometry;
    ++geometry;
  }
}

TYPED_TEST(RobotConformance, JacobianMatchesCentralDifferencesOfForward) {
  const TypeParam robot;
  const PointMatrix p = samples(robot, 300, 7);
  const double h = 1e-6;
  int checked = 0;
  for (int i = 0; i < p.rows(); ++i) {
    Vec3 q;
    ASSERT_EQ(robot.inverse(p.row(i).transpose(), q), Reach::kOk);
    Mat3 jac, num;
    bool inside = true;
    for (int j = 0; j < 3 && inside; ++j) {
      Vec3 plus, minus;
      inside = deltaarray::ok(robot.forward(q + h * Vec3::Unit(j), plus)) &&
               deltaarray::ok(robot.forward(q - h * Vec3::Unit(j), minus));
      if (inside) num.col(j) = (plus - minus) / (2.0 * h);
    }
    if (!inside || !deltaarray::ok(robot.jacobian(q, jac))) continue;  // at a joint limit
    ++checked;
    EXPECT_LT((jac - num).norm(), 1e-6 * (1.0 + jac.norm())) << "at p = " << p.row(i);
    Mat3 jinv;
    if (deltaarray::ok(robot.inverseJacobian(p.row(i).transpose(), jinv))) {
      EXPECT_LT((jinv * jac - Mat3::Identity()).norm(), 1e-8);
    }
  }
  EXPECT_GT(checked, 250);
}

TYPED_TEST(RobotConformance, HomeIsOnTheAxisWithEqualJoints) {
  const TypeParam robot;
  const Vec3& home = robot.homePosition();
  EXPECT_NEAR(home.x(), 0.0, 1e-15);
  EXPECT_NEAR(home.y(), 0.0, 1e-15);
  EXPECT_GT(home.z(), 0.0);
  Vec3 q;
  ASSERT_EQ(robot.inverse(home, q), Reach::kOk);
  EXPECT_NEAR(q(0), q(1), 1e-12);
  EXPECT_NEAR(q(1), q(2), 1e-12);
  EXPECT_NEAR(q(0), robot.homeJoints()(0), 1e-12);
  // Any point on the axis has equal joints.
  ASSERT_EQ(robot.inverse(home + Vec3(0, 0, 1e-3), q), Reach::kOk);
  EXPECT_NEAR(q(0), q(1), 1e-12);
  EXPECT_NEAR(q(0), q(2), 1e-12);
}

TYPED_TEST(RobotConformance, RotatingThePointBy120DegreesPermutesTheJoints) {
  const TypeParam robot;
  const PointMatrix p = samples(robot, 200, 99);
  int checked = 0;
  for (int i = 0; i < p.rows(); ++i) {
    const Vec3 a = p.row(i).transpose();
    Vec3 q, q1, q2;
    ASSERT_EQ(robot.inverse(a, q), Reach::kOk);
    // The workspace is symmetric, so rotated points are reachable too.
    ASSERT_EQ(robot.inverse(rotZ(2.0 * kPi / 3.0, a), q1), Reach::kOk);
    ASSERT_EQ(robot.inverse(rotZ(4.0 * kPi / 3.0, a), q2), Reach::kOk);
    EXPECT_NEAR(q1(0), q(2), 1e-10);  // arm k sees what arm k - 1 saw
    EXPECT_NEAR(q1(1), q(0), 1e-10);
    EXPECT_NEAR(q1(2), q(1), 1e-10);
    EXPECT_NEAR(q2(0), q(1), 1e-10);
    EXPECT_NEAR(q2(1), q(2), 1e-10);
    EXPECT_NEAR(q2(2), q(0), 1e-10);
    ++checked;
  }
  EXPECT_EQ(checked, 200);
}

TYPED_TEST(RobotConformance, PointsJustOutsideTheBoundaryAreUnreachable) {
  const TypeParam robot;
  const Vec3 c = robot.homePosition();
  for (int j = 0; j < 60; ++j) {
    const double az = 2.0 * kPi * j / 60.0, el = -1.2 + 2.4 * ((j * 7) % 60) / 60.0;
    const Vec3 u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double s = deltaarray::rayReach(robot, c, u, 0.0, {1e-10, 64});
    EXPECT_GT(s, 1e-3);
    EXPECT_TRUE(deltaarray::isReachable(robot, Vec3(c + (s - 1e-7) * u)));
    EXPECT_FALSE(deltaarray::isReachable(robot, Vec3(c + (s + 1e-7) * u))) << "direction " << j;
  }
  // Far away in every direction: out of reach, and the output is not touched.
  Vec3 q(1.0, 2.0, 3.0);
  EXPECT_EQ(robot.inverse(Vec3(1.0, 0.0, 0.0), q), Reach::kOutOfReach);
  EXPECT_EQ(robot.inverse(Vec3(0.0, 1.0, 0.03), q), Reach::kOutOfReach);
  EXPECT_NE(robot.inverse(Vec3(0.0, 0.0, -1.0), q), Reach::kOk);
  EXPECT_EQ(q, Vec3(1.0, 2.0, 3.0));
}

TYPED_TEST(RobotConformance, ReachableSetIsStarShapedAboutHomeAlongRays) {
  // RobotWorkspace's bisections rely on this; check it densely for the default geometry.
  const TypeParam robot;
  const Vec3 c = robot.homePosition();
  for (int j = 0; j < 48; ++j) {
    const double az = 2.0 * kPi * j / 48.0, el = -1.4 + 2.8 * ((j * 11) % 48) / 48.0;
    const Vec3 u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double s = deltaarray::rayReach(robot, c, u, 0.0, {1e-9, 0});
    for (int k = 1; k <= 400; ++k) {
      const double t = 2.0 * robot.reachRadius() * k / 400.0;
      EXPECT_EQ(deltaarray::isReachable(robot, Vec3(c + t * u)), t <= s) << j << " " << t;
    }
  }
}

TYPED_TEST(RobotConformance, SingularityMeasureIsOneOverTheConditionNumber) {
  const TypeParam robot;
  double m = -1.0;
  ASSERT_EQ(robot.singularityMeasure(robot.homeJoints(), m), Reach::kOk);
  Mat3 jac;
  ASSERT_EQ(robot.jacobian(robot.homeJoints(), jac), Reach::kOk);
  const Eigen::JacobiSVD<Mat3> svd(jac);
  EXPECT_NEAR(m, svd.singularValues()(2) / svd.singularValues()(0), 1e-12);
  EXPECT_GT(m, 0.1);
  EXPECT_LE(m, 1.0);
  // Approaching a workspace boundary where a leg cannot stretch further (a serial
  // singularity), the measure goes to 0: widen the joint limits so that this boundary is met.
  const TypeParam wide = widened<TypeParam>();
  const Vec3 c = wide.homePosition();
  int found = 0;
  for (int j = 0; j < 36; ++j) {
    const Vec3 u =
        Vec3(std::cos(0.3 + j * 0.17), std::sin(0.3 + j * 0.17), -0.2 + 0.01 * j).normalized();
    const double s = deltaarray::rayReach(wide, c, u, 0.0, {1e-13, 64});
    Vec3 q, qOut;
    if (wide.inverse(c + (s + 1e-11) * u, qOut) != Reach::kOutOfReach) continue;
    ASSERT_EQ(wide.inverse(c + s * u, q), Reach::kOk);
    double edge = -1.0;
    ASSERT_EQ(wide.singularityMeasure(q, edge), Reach::kOk);
    EXPECT_LT(edge, 1e-3);
    ++found;
  }
  EXPECT_GT(found, 10);
}

TYPED_TEST(RobotConformance, RejectsNonFinitePositionsAndJoints) {
  const TypeParam robot;
  Vec3 q, p;
  Mat3 j;
  double m = 0.0;
  const std::string name = TypeParam::kName;
  expectInvalid([&] { robot.inverse(Vec3(kNaN, 0, 0.03), q); }, name + "::inverse");
  expectInvalid([&] { robot.inverse(Vec3(0, kInf, 0.03), q); }, "inf");
  expectInvalid([&] { robot.forward(Vec3(0, 0, kNaN), p); }, name + "::forward");
  expectInvalid([&] { robot.forward(Vec3(-kInf, 0, 0), p); }, "inf");
  expectInvalid([&] { robot.jacobian(Vec3(kNaN, 0, 0), j); }, "nan");
  expectInvalid([&] { robot.inverseJacobian(Vec3(kNaN, 0, 0), j); }, "nan");
  expectInvalid([&] { robot.singularityMeasure(Vec3(kNaN, 0, 0), m); }, "nan");
}

TYPED_TEST(RobotConformance, ForwardOutsideTheJointLimitsIsAStatus) {
  const TypeParam robot;
  Vec3 p(7.0, 7.0, 7.0);
  EXPECT_EQ(robot.forward(robot.upperLimits() + Vec3(1e-9, 0, 0), p), Reach::kJointLimit);
  EXPECT_EQ(robot.forward(robot.lowerLimits() - Vec3(0, 0, 1e-9), p), Reach::kJointLimit);
  EXPECT_EQ(p, Vec3(7.0, 7.0, 7.0));
}

// ---- rotary delta: hand-computed values and bad geometry -------------------------------------

TEST(RotaryDelta, HandComputedPoses) {
  const RotaryDelta robot;  // R 9 mm, r 4 mm, L 12 mm, l 30 mm, home 20 deg
  Vec3 p;
  // All arms horizontal: z = sqrt(l^2 - (R - r + L)^2) = sqrt(0.03^2 - 0.017^2).
  ASSERT_EQ(robot.forward(Vec3::Zero(), p), Reach::kOk);
  EXPECT_NEAR(p.x(), 0.0, 1e-15);
  EXPECT_NEAR(p.y(), 0.0, 1e-15);
  EXPECT_NEAR(p.z(), 0.02471841418861655, 1e-15);
  Vec3 q;
  ASSERT_EQ(robot.inverse(Vec3(0, 0, 0.02471841418861655), q), Reach::kOk);
  EXPECT_LT(q.cwiseAbs().maxCoeff(), 1e-12);
  // Home, all at 20 deg: z = L sin(th) + sqrt(l^2 - (R - r + L cos th)^2).
  EXPECT_NEAR(robot.homePosition().z(), 0.02930506880159573, 1e-15);
  // Elbow-out branch: at home the elbow is outside the base joint circle and above the base.
  for (int k = 0; k < 3; ++k) {
    const Vec3 elbow = robot.elbow(k, robot.homeJoints()(k));
    EXPECT_GT(elbow.head<2>().norm(), robot.geometry().baseRadius);
    EXPECT_GT(elbow.z(), 0.0);
  }
}

TEST(RotaryDelta, JointLimitIsReportedAsAStatus) {
  RotaryDeltaGeometry g;
  g.jointMax = 0.5;
  const RotaryDelta robot(g);
  Vec3 p;
  ASSERT_EQ(robot.forward(Vec3::Constant(0.5), p), Reach::kOk);
  Vec3 q(9, 9, 9);
  EXPECT_EQ(robot.inverse(p, q), Reach::kOk);
  EXPECT_EQ(q, Vec3::Constant(0.5));  // on the limit, not past it by rounding
  q = Vec3(9, 9, 9);
  EXPECT_EQ(robot.inverse(p + Vec3(0, 0, 1e-6), q), Reach::kJointLimit);  // needs theta > 0.5
  EXPECT_EQ(q, Vec3(9, 9, 9));
}

TEST(RotaryDelta, RejectsBadGeometry) {
  auto make = [](auto edit) {
    RotaryDeltaGeometry g;
    edit(g);
    return RotaryDelta(g);
  };
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.baseRadius = 0.0; }); }, "baseRadius");
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.baseRadius = -0.01; }); }, "-0.01");
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.effectorRadius = 0.0; }); },
                "effectorRadius");
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.upperArm = -1.0; }); }, "upperArm");
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.forearm = kNaN; }); }, "forearm");
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.forearm = kInf; }); }, "forearm");
  expectInvalid(
      [&] {
        make([](RotaryDeltaGeometry& g) {
          g.jointMin = 1.0;
          g.jointMax = 0.5;
        });
      },
      "jointMin must be < jointMax");
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.jointMin = -4.0; }); }, "jointMin");
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.jointMax = kNaN; }); }, "jointMax");
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.homeAngle = 2.0; }); }, "homeAngle");
  // Forearm too short to reach from the elbow to the effector joint.
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.forearm = 0.01; }); }, "cannot close");
  // The effector joints are farther from the base joints than both links together.
  expectInvalid([&] { make([](RotaryDeltaGeometry& g) { g.baseRadius = 0.1; }); }, "cannot close");
  EXPECT_NO_THROW(make([](RotaryDeltaGeometry&) {}));
}

// ---- linear delta -----------------------------------------------------------------------------

TEST(LinearDelta, DefaultsArePublishedGeometryAndHandComputedPoses) {
  const LinearDelta robot;
  EXPECT_NEAR(robot.geometry().baseRadius, 0.043 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(robot.geometry().platformRadius, 0.015 / std::sqrt(3.0), 1e-15);
  EXPECT_EQ(robot.geometry().leg, 0.045);
  // Home at mid-stroke: z = s + sqrt(l^2 - (R - r)^2), R - r = 28 mm / sqrt(3).
  EXPECT_NEAR(robot.homePosition().z(), 0.051996031558549274, 1e-15);
  // Effector right above actuator 0's leg joint line: leg 0 is vertical, s_0 = z - l.
  const double e = 0.01616580753730952;
  Vec3 q;
  ASSERT_EQ(robot.inverse(Vec3(e, 0.0, 0.05), q), Reach::kOk);
  EXPECT_NEAR(q(0), 0.05 - 0.045, 1e-15);
  // Legs 1 and 2 are symmetric about the x axis: equal carriages,
  // s = z - sqrt(l^2 - |(e, 0) - e (-1/2, sqrt(3)/2)|^2) = z - sqrt(l^2 - 3 e^2).
  EXPECT_NEAR(q(1), 0.05 - std::sqrt(0.045 * 0.045 - 3.0 * e * e), 1e-15);
  EXPECT_NEAR(q(2), q(1), 1e-15);
  // Top of the workspace on the axis: all carriages at strokeMax.
  const double zTop = 0.020 + std::sqrt(0.045 * 0.045 - e * e);
  EXPECT_TRUE(deltaarray::isReachable(robot, Vec3(0, 0, zTop - 1e-12)));
  EXPECT_EQ(robot.inverse(Vec3(0, 0, zTop + 1e-12), q), Reach::kJointLimit);
  EXPECT_EQ(robot.inverse(Vec3(0, 0, 0.042 - 1e-4), q), Reach::kJointLimit);  // below strokeMin
}

TEST(LinearDelta, JacobianIsVerticalTranslationOnTheAxis) {
  const LinearDelta robot;
  Mat3 jac;
  ASSERT_EQ(robot.jacobian(robot.homeJoints(), jac), Reach::kOk);
  // Raising all three carriages by ds raises the effector by ds.
  EXPECT_LT((jac * Vec3::Ones() - Vec3::UnitZ()).norm(), 1e-12);
}

TEST(LinearDelta, LegTiltLimit) {
  LinearDeltaGeometry g;
  g.maxLegTilt = 0.4;  // rad; home tilt is asin(e / l) = 0.368
  const LinearDelta robot(g);
  Vec3 q;
  EXPECT_EQ(robot.inverse(robot.homePosition(), q), Reach::kOk);
  EXPECT_EQ(robot.inverse(robot.homePosition() + Vec3(-0.003, 0, 0), q), Reach::kJointLimit);
  g.maxLegTilt = 0.3;
  expectInvalid([&] { LinearDelta{g}; }, "maxLegTilt");
}

TEST(LinearDelta, RejectsBadGeometry) {
  auto make = [](auto edit) {
    LinearDeltaGeometry g;
    edit(g);
    return LinearDelta(g);
  };
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.baseRadius = 0.0; }); }, "baseRadius");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.platformRadius = -1.0; }); },
                "platformRadius");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.leg = kNaN; }); }, "leg");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.leg = 0.0; }); }, "leg");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.platformRadius = 0.03; }); },
                "must be > platformRadius");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.leg = 0.01; }); }, "cannot close");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.strokeMax = -0.01; }); },
                "strokeMin must be < strokeMax");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.strokeMin = kInf; }); }, "strokeMin");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.homeStroke = 0.03; }); }, "homeStroke");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.maxLegTilt = 0.0; }); }, "maxLegTilt");
  expectInvalid([&] { make([](LinearDeltaGeometry& g) { g.maxLegTilt = 2.0; }); }, "maxLegTilt");
  expectInvalid([] { LinearDeltaGeometry::fromSides(0.043, -0.015, 0.045); }, "platformSide");
  const LinearDeltaGeometry g = LinearDeltaGeometry::fromSides(0.043, 0.015, 0.045);
  EXPECT_NEAR(g.baseRadius, LinearDeltaGeometry{}.baseRadius, 1e-15);
}

// ---- workspace --------------------------------------------------------------------------------

template <typename Robot>
bool ellipseFits(const Robot& robot, const Vec3& c, double d1, double d2, int dirs, int phases) {
  for (int i = 0; i < dirs; ++i)
    for (int j = 0; j < phases; ++j) {
      const double th = 2 * kPi * i / dirs, psi = 2 * kPi * j / phases;
      const Vec3 p = c + Vec3(d1 * std::cos(psi) * std::cos(th), d1 * std::cos(psi) * std::sin(th),
                              d2 * std::sin(psi));
      if (!deltaarray::isReachable(robot, p)) return false;
    }
  return true;
}

TEST(Workspace, LargestEllipseIsReachableAndMaximal) {
  const RotaryDelta rotary;
  const LinearDelta linear;
  const deltaarray::EllipseSearchOptions opts{36, 60, 1e-8};
  const auto er = deltaarray::largestEllipse(rotary, rotary.homePosition(), 0.4, opts);
  const auto el = deltaarray::largestEllipse(linear, linear.homePosition(), 0.4, opts);
  EXPECT_NEAR(er.d2, 0.4 * er.d1, 1e-15);
  // The library's default gait ellipse (d1 10 mm, d2 4 mm) fits both default robots.
  EXPECT_GT(er.d1, 0.010);
  EXPECT_GT(el.d1, 0.010);
  EXPECT_TRUE(ellipseFits(rotary, rotary.homePosition(), er.d1, er.d2, 36, 60));
  EXPECT_FALSE(ellipseFits(rotary, rotary.homePosition(), er.d1 + 1e-6, er.d2 + 0.4e-6, 36, 60));
  EXPECT_TRUE(ellipseFits(linear, linear.homePosition(), el.d1, el.d2, 36, 60));
  EXPECT_FALSE(ellipseFits(linear, linear.homePosition(), el.d1 + 1e-6, el.d2 + 0.4e-6, 36, 60));
  // One direction allows at least as much as all directions.
  const auto one =
      deltaarray::largestEllipseInDirection(linear, linear.homePosition(), 0.3, 0.4, opts);
  EXPECT_GE(one.d1, el.d1 - 1e-8);
  // Largest stroke for a given lift: consistent with the ellipse search.
  const double d1 = deltaarray::largestStroke(linear, linear.homePosition(), el.d2, opts);
  EXPECT_NEAR(d1, el.d1, 1e-6);
  // A lift larger than the vertical range leaves no stroke.
  EXPECT_EQ(deltaarray::largestStroke(linear, linear.homePosition(), 0.011, opts), 0.0);
}

TEST(Workspace, SlicesLieOnTheBoundary) {
  const RotaryDelta robot;
  const Vec3 c = robot.homePosition();
  const PointMatrix v = deltaarray::verticalSlice(robot, c, 0.4, 90);
  const PointMatrix h = deltaarray::horizontalSlice(robot, c, 90);
  ASSERT_EQ(v.rows(), 90);
  ASSERT_EQ(h.rows(), 90);
  for (const PointMatrix* m : {&v, &h}) {
    for (int j = 0; j < m->rows(); ++j) {
      const Vec3 b = m->row(j).transpose();
      const Vec3 u = (b - c).normalized();
      EXPECT_TRUE(deltaarray::isReachable(robot, b));
      EXPECT_FALSE(deltaarray::isReachable(robot, Vec3(b + 1e-6 * u)));
    }
  }
  EXPECT_NEAR(h.col(2).maxCoeff(), c.z(), 1e-15);
  // Vertical slice lies in the plane spanned by (cos 0.4, sin 0.4, 0) and z.
  const Vec3 n(-std::sin(0.4), std::cos(0.4), 0.0);
  EXPECT_LT((v.rowwise() - c.transpose()).matrix().operator*(n).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Workspace, SamplingIsSeededAndReachable) {
  const LinearDelta robot;
  const Eigen::AlignedBox3d box = deltaarray::reachableBounds(robot);
  EXPECT_TRUE(box.contains(robot.homePosition()));
  const PointMatrix a = deltaarray::sampleReachable(robot, box, 50, 1);
  const PointMatrix b = deltaarray::sampleReachable(robot, box, 50, 1);
  const PointMatrix c = deltaarray::sampleReachable(robot, box, 50, 2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (int i = 0; i < a.rows(); ++i)
    EXPECT_TRUE(deltaarray::isReachable(robot, a.row(i).transpose()));
  // A box outside the workspace yields nothing within the attempt budget.
  const Eigen::AlignedBox3d far(Vec3(1, 1, 1), Vec3(2, 2, 2));
  EXPECT_EQ(deltaarray::sampleReachable(robot, far, 5, 3, 1000).rows(), 0);
}

TEST(Workspace, RejectsBadInput) {
  const RotaryDelta robot;
  const Vec3 c = robot.homePosition();
  expectInvalid([&] { deltaarray::rayReach(robot, Vec3(1, 0, 0), Vec3::UnitX()); },
                "not reachable");
  expectInvalid([&] { deltaarray::rayReach(robot, c, Vec3::Zero()); }, "non-zero");
  expectInvalid([&] { deltaarray::rayReach(robot, c, Vec3(kNaN, 0, 0)); }, "direction");
  expectInvalid([&] { deltaarray::rayReach(robot, c, Vec3::UnitX(), kInf); }, "maxDistance");
  expectInvalid([&] { deltaarray::largestEllipse(robot, c, -0.4); }, "aspect");
  expectInvalid([&] { deltaarray::largestEllipse(robot, Vec3(0, 0, kNaN), 0.4); }, "centre");
  expectInvalid([&] { deltaarray::largestEllipse(robot, c, 0.4, {0, 10, 1e-6}); }, "directions");
  expectInvalid([&] { deltaarray::largestStroke(robot, c, -1e-3); }, "d2");
  expectInvalid([&] { deltaarray::verticalSlice(robot, c, 0.0, 2); }, "rays");
  expectInvalid([&] { deltaarray::verticalSlice(robot, Vec3(0, 0, -1), 0.0); }, "not reachable");
  expectInvalid([&] { deltaarray::sampleReachable(robot, Eigen::AlignedBox3d(), 3, 1); }, "box");
}

// ---- defects ---------------------------------------------------------------------------------

TEST(Defects, PaperModelIsUniformInAQuarterOfD2AndSeeded) {
  const double d2 = 0.004;
  const PointMatrix a = deltaarray::drawBaseZOffsets(4000, d2, 42);
  EXPECT_EQ(a, deltaarray::drawBaseZOffsets(4000, d2, 42));
  EXPECT_NE(a, deltaarray::drawBaseZOffsets(4000, d2, 43));
  EXPECT_EQ(a.topRows(10), deltaarray::drawBaseZOffsets(10, d2, 42));  // prefix-stable
  EXPECT_EQ(a.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.col(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(a.col(2).maxCoeff(), d2 / 4);
  EXPECT_GT(a.col(2).minCoeff(), -d2 / 4);
  EXPECT_GT(a.col(2).maxCoeff(), 0.99 * d2 / 4);  // fills the range
  EXPECT_LT(a.col(2).minCoeff(), -0.99 * d2 / 4);
  EXPECT_NEAR(a.col(2).mean(), 0.0, 4.0 * (d2 / 4) / std::sqrt(3.0 * 4000));  // 4 sigma
  const double var = a.col(2).squaredNorm() / 4000;
  EXPECT_NEAR(var, (d2 / 4) * (d2 / 4) / 3.0, 0.1 * (d2 / 4) * (d2 / 4) / 3.0);
  const DeltaDefects d = deltaarray::paperZDefects(64, d2, 42);
  EXPECT_EQ(d.baseOffset, a.topRows(64));
  EXPECT_EQ(d.actuatorOffset, PointMatrix::Zero(64, 3));
  const PointMatrix act = deltaarray::drawActuatorOffsets(100, 0.01, 5);
  EXPECT_LT(act.cwiseAbs().maxCoeff(), 0.01);
  expectInvalid([] { deltaarray::drawBaseZOffsets(-1, 0.004, 1); }, "-1");
  expectInvalid([] { deltaarray::drawBaseZOffsets(3, 0.0, 1); }, "d2");
  expectInvalid([] { deltaarray::drawActuatorOffsets(3, kNaN, 1); }, "halfWidth");
  expectInvalid([] { DeltaDefects::none(-2); }, "-2");
}

// ---- array kinematics ---------------------------------------------------------------------------

// An 8 x 8 hexagonal layout, 37.5 mm spacing, rest points at z = 0.
PointMatrix hexRestPoints() {
  PointMatrix rest(64, 3);
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 8; ++c)
      rest.row(8 * r + c) << 0.0375 * (c + 0.5 * (r % 2)), 0.0375 * 0.8660254037844386 * r, 0.0;
  return rest;
}

// Setpoints on each delta's gait ellipse at phase psi (d1 10 mm, d2 4 mm, direction theta).
PointMatrix gaitSetpoints(const PointMatrix& rest, double psi, double theta) {
  PointMatrix p = rest;
  for (int i = 0; i < rest.rows(); ++i) {
    const double ph = psi + kPi * (i % 2);
    p.row(i) += Vec3(0.010 * std::cos(ph) * std::cos(theta), 0.010 * std::cos(ph) * std::sin(theta),
                     0.004 * std::sin(ph))
                    .transpose();
  }
  return p;
}

template <typename Robot>
class ArrayConformance : public ::testing::Test {};
TYPED_TEST_SUITE(ArrayConformance, Robots, RobotNames);

TYPED_TEST(ArrayConformance, WholeArrayMatchesPerDeltaInverseAndRoundTrips) {
  const TypeParam robot;
  const auto array = ArrayKinematics<TypeParam>::fromRestPoints(robot, hexRestPoints());
  ASSERT_EQ(array.size(), 64);
  PointMatrix q = array.makeJointMatrix();
  PointMatrix tips = array.makePointMatrix();
  EXPECT_LT((tips - hexRestPoints()).cwiseAbs().maxCoeff(), 1e-15);
  ReachVector status = array.makeStatus();
  for (int step = 0; step < 16; ++step) {
    const PointMatrix p = gaitSetpoints(hexRestPoints(), 2 * kPi * step / 16, 0.7);
    ASSERT_EQ(array.inverse(p, q, status), 0);
    for (int i = 0; i < 64; ++i) {
      Vec3 qi;
      ASSERT_EQ(
          robot.inverse(Vec3(p.row(i).transpose() - array.basePositions().row(i).transpose()), qi),
          Reach::kOk);
      EXPECT_EQ(Vec3(q.row(i).transpose()), qi);
      EXPECT_EQ(status[static_cast<std::size_t>(i)], Reach::kOk);
    }
    ASSERT_EQ(array.forward(q, tips, status), 0);
    EXPECT_LT((tips - p).cwiseAbs().maxCoeff(), 1e-12);
    PointMatrix q2 = array.makeJointMatrix();
    array.inverseChecked(p, q2);
    EXPECT_EQ(q2, q);
  }
}

TYPED_TEST(ArrayConformance, JointVelocitiesMatchDifferencesOfTheInverse) {
  const TypeParam robot;
  const PointMatrix rest = hexRestPoints();
  const auto array = ArrayKinematics<TypeParam>::fromRestPoints(
      robot, rest, deltaarray::paperZDefects(64, 0.004, 8));
  const double psi = 0.9, dpsi = 1e-6;
  const PointMatrix p = gaitSetpoints(rest, psi, 0.3);
  // Velocity along the ellipse per unit phase rate, by central differences of the setpoints.
  const PointMatrix v =
      (gaitSetpoints(rest, psi + dpsi, 0.3) - gaitSetpoints(rest, psi - dpsi, 0.3)) / (2 * dpsi);
  PointMatrix qdot = array.makeJointMatrix(), qa = qdot, qb = qdot;
  ReachVector status = array.makeStatus();
  ASSERT_EQ(array.inverseVelocity(p, v, qdot, status), 0);
  ASSERT_EQ(array.inverse(gaitSetpoints(rest, psi + dpsi, 0.3), qa, status), 0);
  ASSERT_EQ(array.inverse(gaitSetpoints(rest, psi - dpsi, 0.3), qb, status), 0);
  const PointMatrix numeric = (qa - qb) / (2 * dpsi);
  EXPECT_LT((qdot - numeric).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + numeric.cwiseAbs().maxCoeff()));
  EXPECT_GT(qdot.cwiseAbs().maxCoeff(), 1e-3);
  // An unreachable delta gets the velocity of its held command: zero.
  PointMatrix far = p;
  far(9, 2) += 1.0;
  EXPECT_EQ(array.inverseVelocity(far, v, qdot, status), 1);
  EXPECT_EQ(qdot.row(9), Eigen::RowVector3d::Zero());
  EXPECT_NE(status[9], Reach::kOk);
  PointMatrix badV = v;
  badV(4, 1) = kNaN;
  expectInvalid([&] { array.inverseVelocity(p, badV, qdot, status); }, "world_v_tip (m/s)");
}

TYPED_TEST(ArrayConformance, UnreachableDeltasKeepTheirCommandAndAreReported) {
  const TypeParam robot;
  const auto array = ArrayKinematics<TypeParam>::fromRestPoints(robot, hexRestPoints());
  PointMatrix p = gaitSetpoints(hexRestPoints(), 0.3, 0.0);
  p(5, 0) += 1.0;   // far out: out of reach
  p(17, 2) += 1.0;  // far above
  PointMatrix q = array.makeJointMatrix();
  const PointMatrix before = q;
  ReachVector status = array.makeStatus();
  EXPECT_EQ(array.inverse(p, q, status), 2);
  EXPECT_NE(status[5], Reach::kOk);
  EXPECT_NE(status[17], Reach::kOk);
  EXPECT_EQ(q.row(5), before.row(5));
  EXPECT_EQ(q.row(17), before.row(17));
  EXPECT_NE(q.row(6), before.row(6));
  EXPECT_TRUE(q.allFinite());
  // The checked variant names the first unreachable delta and writes nothing.
  PointMatrix q2 = before;
  expectInvalid([&] { array.inverseChecked(p, q2); }, "delta 5 (");
  expectInvalid([&] { array.inverseChecked(p, q2); }, "2 of 64 deltas unreachable");
  EXPECT_EQ(q2, before);
}

TYPED_TEST(ArrayConformance, KnownDefectsAreCompensatedExactly) {
  const TypeParam robot;
  const PointMatrix rest = hexRestPoints();
  DeltaDefects defects = deltaarray::paperZDefects(64, 0.004, 11);
  const auto nominal = ArrayKinematics<TypeParam>::fromRestPoints(robot, rest);
  // The true hardware: bases displaced by the defects.
  const ArrayKinematics<TypeParam> truth(robot, nominal.basePositions(), defects);
  const PointMatrix p = gaitSetpoints(rest, 1.1, 2.0);
  PointMatrix q = nominal.makeJointMatrix(), tips = p;
  ReachVector status = nominal.makeStatus();
  // Unknown defect: the fingertips miss by exactly the base offsets.
  ASSERT_EQ(nominal.inverse(p, q, status), 0);
  ASSERT_EQ(truth.forward(q, tips, status), 0);
  EXPECT_LT((tips - p - defects.baseOffset).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((tips - p).cwiseAbs().maxCoeff(), 1e-4);
  // Known defect: commands from the calibrated model land exactly.
  ASSERT_EQ(truth.inverse(p, q, status), 0);
  ASSERT_EQ(truth.forward(q, tips, status), 0);
  EXPECT_LT((tips - p).cwiseAbs().maxCoeff(), 1e-12);
  // Actuator offsets too.
  const double scale = robot.upperLimits()(0) - robot.lowerLimits()(0);
  defects.actuatorOffset = deltaarray::drawActuatorOffsets(64, 0.01 * scale, 12);
  const ArrayKinematics<TypeParam> truth2(robot, nominal.basePositions(), defects);
  ASSERT_EQ(nominal.inverse(p, q, status), 0);
  ASSERT_EQ(truth2.forward(q, tips, status), 0);
  EXPECT_GT((tips - p).cwiseAbs().maxCoeff(), 1e-5);
  ASSERT_EQ(truth2.inverse(p, q, status), 0);
  ASSERT_EQ(truth2.forward(q, tips, status), 0);
  EXPECT_LT((tips - p).cwiseAbs().maxCoeff(), 1e-12);
  // Home commands subtract the actuator offsets.
  EXPECT_LT((truth2.makeJointMatrix() + defects.actuatorOffset)
                .rowwise()
                .
                operator-(robot.homeJoints().transpose())
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
}

TEST(ArrayKinematics, RejectsBadInput) {
  const RotaryDelta robot;
  const auto array = ArrayKinematics<RotaryDelta>::fromRestPoints(robot, hexRestPoints());
  PointMatrix p = array.makePointMatrix(), q = array.makeJointMatrix();
  ReachVector status = array.makeStatus();
  PointMatrix wrong(63, 3);
  ReachVector shortStatus(10);
  expectInvalid([&] { array.inverse(wrong, q, status); }, "must be 64 x 3, got 63 x 3");
  expectInvalid([&] { array.inverse(p, wrong, status); }, "output must be 64 x 3");
  expectInvalid([&] { array.inverse(p, q, shortStatus); }, "status must have 64 entries");
  p(3, 1) = kNaN;
  expectInvalid([&] { array.inverse(p, q, status); }, "at (3, 1)");
  expectInvalid([&] { array.inverseChecked(p, q); }, "nan");
  q(2, 0) = kInf;
  expectInvalid([&] { array.forward(q, p, status); }, "ArrayKinematics::forward");
  Vec3 out;
  expectInvalid([&] { array.inverse(64, Vec3::Zero(), out); }, "delta index");
  expectInvalid([&] { ArrayKinematics<RotaryDelta>(robot, PointMatrix(0, 3)); }, "at least one");
  PointMatrix base = hexRestPoints();
  base(0, 0) = kNaN;
  expectInvalid([&] { ArrayKinematics<RotaryDelta>(robot, base); }, "world_p_base");
  expectInvalid(
      [&] { ArrayKinematics<RotaryDelta>(robot, hexRestPoints(), DeltaDefects::none(3)); },
      "baseOffset must be 64 x 3");
}

// ---- RobotWorkspace, through the controller's Workspace interface only -------------------------

// The calls ArrayController makes.
template <typename W>
double strokeOf(const W& w, int i, const Vec2& u) {
  return w.maxStroke(i, u);
}
template <typename W>
bool clampOf(const W& w, int i, Vec3& p) {
  return w.clamp(i, p);
}

// A box |x|, |y| <= a, z in [lo, hi] around the rest point: a stand-in cell prism.
struct BoxWorkspace {
  double a = 0.006, lo = -0.003, hi = 0.003;
  double maxStroke(int, const Vec2& u) const {
    return a / std::max(std::abs(u.x()), std::abs(u.y()));
  }
  bool clamp(int, Vec3& p) const {
    const Vec3 old = p;
    const double m = std::max(std::abs(p.x()), std::abs(p.y()));
    if (m > a) p.head<2>() *= a / m;
    p.z() = std::clamp(p.z(), lo, hi);
    return p != old;
  }
  // The derivative of the clamp above (CellPrismWorkspace's, for a square of half-width a).
  Vec3 clampVelocity(int, const Vec3& p, const Vec3& v) const {
    Vec3 out = v;
    const double m = std::max(std::abs(p.x()), std::abs(p.y()));
    double rate = -1e300;  // largest outward rate over the active faces
    if (std::abs(p.x()) == m) rate = std::max(rate, std::copysign(1.0, p.x()) * v.x());
    if (std::abs(p.y()) == m) rate = std::max(rate, std::copysign(1.0, p.y()) * v.y());
    if (m > a) {
      out.head<2>() = (a / m) * (v.head<2>() - p.head<2>() * (rate / m));
    } else if (m == a && rate > 0.0) {
      out.head<2>() = v.head<2>() - p.head<2>() * (rate / m);
    }
    if (p.z() > hi || p.z() < lo) out.z() = 0.0;
    if (p.z() == hi) out.z() = std::min(v.z(), 0.0);
    if (p.z() == lo) out.z() = std::max(v.z(), 0.0);
    return out;
  }
};

template <typename Robot>
class RobotWorkspaceConformance : public ::testing::Test {};
TYPED_TEST_SUITE(RobotWorkspaceConformance, Robots, RobotNames);

TYPED_TEST(RobotWorkspaceConformance, MaxStrokeIsTheBoundaryAlongTheDirection) {
  const TypeParam robot;
  const deltaarray::RobotWorkspace<TypeParam> ws(robot, 4);
  const Vec3 rest = robot.homePosition();
  for (int j = 0; j < 24; ++j) {
    const Vec2 u(std::cos(0.1 + j * kPi / 12), std::sin(0.1 + j * kPi / 12));
    const double s = strokeOf(ws, j % 4, u);
    EXPECT_GT(s, 0.01);
    EXPECT_TRUE(deltaarray::isReachable(robot, Vec3(rest + (s - 1e-8) * Vec3(u.x(), u.y(), 0))));
    EXPECT_FALSE(deltaarray::isReachable(robot, Vec3(rest + (s + 1e-8) * Vec3(u.x(), u.y(), 0))));
    // Same value for a non-unit direction.
    EXPECT_NEAR(strokeOf(ws, 0, Vec2(3.0 * u)), s, 1e-9);
  }
}

TYPED_TEST(RobotWorkspaceConformance, ClampPullsOutsidePointsBackToTheBoundary) {
  const TypeParam robot;
  const deltaarray::RobotWorkspace<TypeParam> ws(robot, 2);
  const Vec3 rest = robot.homePosition();
  Vec3 inside(0.002, -0.001, 0.001);
  EXPECT_FALSE(clampOf(ws, 1, inside));
  EXPECT_EQ(inside, Vec3(0.002, -0.001, 0.001));
  for (int j = 0; j < 20; ++j) {
    const Vec3 dir(std::cos(j * 0.6), std::sin(j * 0.6), 0.5 * std::sin(j * 1.3));
    Vec3 p = 0.2 * dir;  // far outside
    EXPECT_TRUE(clampOf(ws, 0, p));
    EXPECT_LT((p.normalized() - dir.normalized()).norm(), 1e-12);  // direction kept
    EXPECT_TRUE(deltaarray::isReachable(robot, Vec3(rest + p)));
    EXPECT_FALSE(deltaarray::isReachable(robot, Vec3(rest + p + 1e-8 * dir.normalized())));
    Vec3 again = p;
    EXPECT_FALSE(clampOf(ws, 0, again));  // idempotent
  }
}

TYPED_TEST(RobotWorkspaceConformance, IntersectionWithAPrism) {
  const TypeParam robot;
  const deltaarray::RobotWorkspace<TypeParam, BoxWorkspace> ws(robot, 2, robot.homePosition(),
                                                               BoxWorkspace{});
  const deltaarray::RobotWorkspace<TypeParam> real(robot, 2);
  for (int j = 0; j < 16; ++j) {
    const Vec2 u(std::cos(j * 0.4), std::sin(j * 0.4));
    EXPECT_NEAR(strokeOf(ws, 0, u), std::min(strokeOf(real, 0, u), BoxWorkspace{}.maxStroke(0, u)),
                1e-15);
    Vec3 p(0.05 * u.x(), 0.05 * u.y(), 0.01 * std::sin(j));
    EXPECT_TRUE(clampOf(ws, 1, p));
    EXPECT_LE(std::max(std::abs(p.x()), std::abs(p.y())), 0.006 * (1 + 1e-12));
    EXPECT_LE(std::abs(p.z()), 0.003);
    EXPECT_TRUE(deltaarray::isReachable(robot, Vec3(robot.homePosition() + p)));
  }
  EXPECT_TRUE(ws.contains(0, Vec3(0.001, 0, 0)));
  EXPECT_FALSE(ws.contains(0, Vec3(0.007, 0, 0)));  // outside the box only
}

TEST(RobotWorkspace, KnownBaseOffsetsShiftEachRestPoint) {
  const LinearDelta robot;
  DeltaDefects d = DeltaDefects::none(3);
  d.baseOffset(1, 2) = 0.001;
  const auto ws =
      deltaarray::RobotWorkspace<LinearDelta>::withDefects(robot, robot.homePosition(), d);
  EXPECT_EQ(ws.rest(0), robot.homePosition());
  EXPECT_NEAR(ws.rest(1).z(), robot.homePosition().z() - 0.001, 1e-15);
  // A delta whose base sits 1 mm higher has 1 mm less room downwards.
  const double down0 = deltaarray::rayReach(robot, ws.rest(0), -Vec3::UnitZ());
  const double down1 = deltaarray::rayReach(robot, ws.rest(1), -Vec3::UnitZ());
  EXPECT_NEAR(down0 - down1, 0.001, 1e-8);
}

TEST(RobotWorkspace, RejectsBadInput) {
  const RotaryDelta robot;
  const deltaarray::RobotWorkspace<RotaryDelta> ws(robot, 3);
  Vec3 p(kNaN, 0, 0);
  expectInvalid([&] { ws.clamp(0, p); }, "offset p");
  Vec3 ok = Vec3::Zero();
  expectInvalid([&] { ws.clamp(3, ok); }, "delta index");
  expectInvalid([&] { ws.maxStroke(-1, Vec2(1, 0)); }, "delta index");
  expectInvalid([&] { ws.maxStroke(0, Vec2(0, 0)); }, "non-zero");
  expectInvalid([&] { deltaarray::RobotWorkspace<RotaryDelta>(robot, 0); }, ">= 1");
  expectInvalid([&] { deltaarray::RobotWorkspace<RotaryDelta>(robot, 2, Vec3(0, 0, -0.01)); },
                "rest point of delta 0");
}

// ---- with the real controller -------------------------------------------------------------------

#if __has_include(<deltaarray/control/array_controller.hpp>)
TEST(RobotWorkspace, KeepsEveryControllerSetpointReachable) {
  using Grid = deltaarray::HexGrid<8, 8>;
  using Prism = deltaarray::CellPrismWorkspace<Grid>;
  using Real = deltaarray::RobotWorkspace<RotaryDelta, Prism>;
  const Grid grid;
  const RotaryDelta robot;
  deltaarray::ControllerOptions options;
  options.wallHeight = 0.005;
  // An ellipse larger than the robot can follow: d1 30 mm (beyond the cell), d2 12 mm.
  const deltaarray::Ellipse big(deltaarray::EllipseParams{0.030, 0.012, 0.5});
  const auto field = deltaarray::UniformField::fromAngle(0.5, 1.0);
  deltaarray::ArrayController<Grid, deltaarray::PhasePartition<2>, deltaarray::Ellipse,
                              deltaarray::UniformField, Real>
      real(grid, {}, big, field,
           Real(robot, Grid::kSize, robot.homePosition(), Prism(grid, options.zMin, options.zMax)),
           options);
  deltaarray::ArrayController<Grid, deltaarray::PhasePartition<2>, deltaarray::Ellipse,
                              deltaarray::UniformField>
      prismOnly(grid, {}, big, field, options);
  PointMatrix rest(Grid::kSize, 3);
  for (int i = 0; i < Grid::kSize; ++i)
    rest.row(i) = real.restPoint(i).transpose();
  const auto array = ArrayKinematics<RotaryDelta>::fromRestPoints(robot, rest);
  PointMatrix p = real.makeSetpointMatrix(), q = array.makeJointMatrix();
  ReachVector status = array.makeStatus();
  int clamped = 0, unreachableReal = 0, unreachablePrism = 0;
  for (int k = 0; k < 32; ++k) {
    const double t = 0.5 * k / 32;
    clamped += real.setpoints(t, p).clamped;
    unreachableReal += array.inverse(p, q, status);
    prismOnly.setpoints(t, p);
    unreachablePrism += array.inverse(p, q, status);
  }
  EXPECT_GT(clamped, 0);
  EXPECT_EQ(unreachableReal, 0);
  EXPECT_GT(unreachablePrism, 0);  // the cell prism alone lets the robot be commanded out of reach
}
#endif

}  // namespace
