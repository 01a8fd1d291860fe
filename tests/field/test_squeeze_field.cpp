// The fields of sensorless orienting (field/squeeze.hpp, field/schedule.hpp; issue 30): their
// laws, their bad input, the schedule's stages in time, and the prediction of
// geometry/squeeze.hpp against the fields themselves sampled over a part's area (the ideal
// model: each area element pushed by the field's velocity there).
#include <deltaarray/field/field.hpp>
#include <deltaarray/geometry/geometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"

namespace squeeze_field_test {

namespace da = deltaarray;
using da::kPi;
using da::Vec2;

// Net force (per unit force density) and torque about `about` of `field` on `shape` at
// `pose`, by the midpoint rule on an n x n grid of area elements over the body's bounding box.
template <typename Field>
void sampledWrench(const Field& field, const da::PlanarShape& shape, const da::Pose2& pose,
                   const Vec2& about, int n, Vec2& force, double& torque) {
  const Vec2 lo = shape.vertices().rowwise().minCoeff(), hi = shape.vertices().rowwise().maxCoeff();
  const Vec2 h = (hi - lo) / n;
  const double cell = h.x() * h.y();
  const da::Mat2 R = Eigen::Rotation2Dd(pose.yaw).toRotationMatrix();
  force.setZero();
  torque = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 b = lo + Vec2((i + 0.5) * h.x(), (j + 0.5) * h.y());
      if (!shape.contains(b)) continue;
      const Vec2 p = Vec2(pose.x, pose.y) + R * b;
      const Vec2 v = field.velocity(0, p);
      force += v * cell;
      const Vec2 r = p - about;
      torque += (r.x() * v.y() - r.y() * v.x()) * cell;
    }
}

}  // namespace squeeze_field_test

using namespace squeeze_field_test;

TEST(SqueezeField, PushesTowardsTheLineAtItsSpeedAndLinearlyInItsZone) {
  // The line y = 0.1 along +x: normal +y.
  const da::SqueezeField sign(Vec2(0.3, 0.1), Vec2(2.0, 0.0), 0.04);
  EXPECT_EQ(sign.velocity(0, Vec2(0.0, 0.3)), Vec2(0.0, -0.04));
  EXPECT_EQ(sign.velocity(0, Vec2(5.0, 0.1 - 1e-9)), Vec2(0.0, 0.04));
  EXPECT_EQ(sign.velocity(0, Vec2(-2.0, 0.1)).norm(), 0.0);  // on the line
  EXPECT_NEAR(sign.angle(), 0.0, 0.0);
  const da::SqueezeField zone(Vec2(0.3, 0.1), Vec2(1.0, 0.0), 0.04, 0.02);
  EXPECT_NEAR(zone.velocity(0, Vec2(0.0, 0.105)).y(), -0.02, 1e-15);  // half-way into the zone
  EXPECT_NEAR(zone.velocity(0, Vec2(0.0, 0.09)).y(), 0.04, 1e-15);    // its edge
  EXPECT_NEAR(zone.velocity(0, Vec2(0.0, 0.2)).y(), -0.04, 1e-15);
  // fromAngle: the line at 30 deg, 0.05 m from the origin along its normal.
  const double a = kPi / 6.0;
  const da::SqueezeField f = da::SqueezeField::fromAngle(a, 0.05, 0.03);
  const Vec2 n(-std::sin(a), std::cos(a));
  EXPECT_NEAR(f.signedDistance(0.05 * n + 0.7 * Vec2(std::cos(a), std::sin(a))), 0.0, 1e-15);
  EXPECT_LT((f.velocity(0, Vec2::Zero()) - 0.03 * n).norm(), 1e-15);  // origin below the line
  EXPECT_NEAR(f.angle(), a, 1e-15);
}

TEST(SqueezeField, BadInputIsRefusedByName) {
  using da::test::expectInvalid;
  using da::test::kInf;
  using da::test::kNaN;
  expectInvalid([] { da::SqueezeField(Vec2::Zero(), Vec2::Zero(), 0.02); },
                "SqueezeField: expected a non-zero line direction");
  expectInvalid([] { da::SqueezeField(Vec2::Zero(), Vec2(kNaN, 1.0), 0.02); }, "SqueezeField");
  expectInvalid([] { da::SqueezeField(Vec2(kInf, 0.0), Vec2(1.0, 0.0), 0.02); }, "SqueezeField");
  expectInvalid([] { da::SqueezeField(Vec2::Zero(), Vec2(1.0, 0.0), -0.02); }, "speed");
  expectInvalid([] { da::SqueezeField(Vec2::Zero(), Vec2(1.0, 0.0), 0.02, -1e-3); }, "linear zone");
  expectInvalid([] { da::SqueezeField::fromAngle(kNaN, 0.0, 0.02); }, "SqueezeField::fromAngle");
  expectInvalid([] { da::UnitRadialField(Vec2(kNaN, 0.0)); }, "UnitRadialField");
  expectInvalid([] { da::UnitRadialField(Vec2::Zero(), 0.02, -1.0); }, "core radius");
  expectInvalid([] { da::universalField(Vec2::Zero(), 0.02, Vec2(kInf, 0.0)); }, "UniformField");
  // A refused change keeps the field.
  da::SqueezeField f(Vec2::Zero(), Vec2(1.0, 0.0), 0.02);
  expectInvalid([&] { f.setLine(Vec2::Zero(), Vec2::Zero()); }, "SqueezeField");
  EXPECT_EQ(f.direction(), Vec2(1.0, 0.0));
}

TEST(UnitRadialField, PullsTowardsItsCentreAtItsSpeed) {
  const Vec2 c(0.1, 0.2);
  const da::UnitRadialField f(c, 0.03);
  EXPECT_LT((f.velocity(0, c + Vec2(0.3, 0.4)) - Vec2(-0.018, -0.024)).norm(), 1e-15);
  EXPECT_EQ(f.velocity(0, c).norm(), 0.0);
  const da::UnitRadialField core(c, 0.03, 0.01);
  EXPECT_LT((core.velocity(0, c + Vec2(0.005, 0.0)) - Vec2(-0.015, 0.0)).norm(), 1e-15);
  const da::UniversalField u = da::universalField(c, 0.03, Vec2(0.003, 0.0));
  EXPECT_LT((u.velocity(0, c + Vec2(0.0, 1.0)) - Vec2(0.003, -0.03)).norm(), 1e-15);
}

TEST(FieldSchedule, RunsEachStageForItsDurationThenHoldsTheLast) {
  const Vec2 q(0.15, 0.12);
  da::FieldSchedule<da::SqueezeField> s =
      da::squeezeSchedule({0.0, 0.5 * kPi, 0.25 * kPi}, 1.5, q, 0.02);
  EXPECT_EQ(s.stages(), 3);
  EXPECT_DOUBLE_EQ(s.duration(), 4.5);
  EXPECT_EQ(s.current(), 0);
  const Vec2 p = q + Vec2(0.03, 0.05);
  EXPECT_EQ(s.velocity(3, p), Vec2(0.0, -0.02));  // the first squeeze: towards y = 0.12
  Eigen::ArrayX2d points(2, 2), out(2, 2);
  points << p.x(), p.y(), q.x() - 0.01, q.y();
  const std::vector<std::pair<double, int>> times = {
      {0.0, 0}, {1.49, 0}, {1.5 - 1e-12, 1}, {1.5, 1},   {2.9, 1},
      {3.0, 2}, {4.4, 2},  {4.5, 2},         {100.0, 2}, {-1.0, 0}};
  for (const auto& [t, stage] : times) {
    s.setTime(t);
    EXPECT_EQ(s.current(), stage) << t;
    EXPECT_EQ(s.finished(), t >= 4.5) << t;
    const da::SqueezeField& g = s.stage(stage).field;
    EXPECT_EQ(s.velocity(7, p), g.velocity(7, p)) << t;
    da::fieldVelocities(s, 0, points, out);
    EXPECT_EQ(Vec2(out(1, 0), out(1, 1)), g.velocity(1, Vec2(points(1, 0), points(1, 1)))) << t;
  }
  s.setTime(2.0);  // the second squeeze, about the vertical line x = 0.15: towards -x
  EXPECT_LT((s.velocity(0, p) - Vec2(-0.02, 0.0)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(s.start(2), 3.0);
  // A stage of 0 s is skipped.
  using Stage = da::FieldSchedule<da::UniformField>::Stage;
  da::FieldSchedule<da::UniformField> z(std::vector<Stage>{{da::UniformField(Vec2(1, 0)), 1.0},
                                                           {da::UniformField(Vec2(2, 0)), 0.0},
                                                           {da::UniformField(Vec2(3, 0)), 1.0}});
  z.setTime(1.0);
  EXPECT_EQ(z.velocity(0, Vec2::Zero()), Vec2(3, 0));
}

TEST(FieldSchedule, BadSchedulesAreRefusedByName) {
  using da::test::expectInvalid;
  using Stage = da::FieldSchedule<da::UniformField>::Stage;
  expectInvalid([] { da::FieldSchedule<da::UniformField>(std::vector<Stage>{}); },
                "FieldSchedule: expected at least one stage, got an empty schedule");
  for (const double d : {-1.0, da::test::kNaN, da::test::kInf})
    expectInvalid(
        [&] {
          da::FieldSchedule<da::UniformField>(std::vector<Stage>{{da::UniformField(), d}});
        },
        "FieldSchedule: stage 0's duration");
  expectInvalid([] { da::squeezeSchedule({}, 1.0, Vec2::Zero(), 0.02); },
                "squeezeSchedule: expected at least one squeeze angle");
  expectInvalid(
      [] {
        da::squeezeSchedule({0.0, da::test::kNaN}, 1.0, Vec2::Zero(), 0.02);
      },
      "squeezeSchedule");
  expectInvalid([] { da::squeezeSchedule({0.0}, -1.0, Vec2::Zero(), 0.02); }, "duration");
  da::FieldSchedule<da::SqueezeField> s = da::squeezeSchedule({0.0, 1.0}, 1.0, Vec2::Zero(), 0.02);
  expectInvalid([&] { s.setTime(da::test::kNaN); }, "FieldSchedule::setTime");
  expectInvalid([&] { s.stage(2); }, "FieldSchedule::stage");
}

TEST(SqueezePrediction, TheTorqueIsTheSignFieldsSampledOverThePart) {
  // Each part at heading theta on the squeeze about a line at angle phi, placed where the
  // prediction says the line bisects it: the sampled sign field's net force vanishes (to the
  // grid's resolution) and its torque is speed times the predicted torque.
  const double speed = 0.03, phi = 0.4;
  const Vec2 q(0.15, 0.12);
  const da::SqueezeField field(q, Vec2(std::cos(phi), std::sin(phi)), speed);
  for (const char* name : {"trapezium", "triangle", "semicircle", "cross"}) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    const double scale = speed * shape.area();
    for (const double theta : {0.1, 0.9, 2.0, -1.2}) {
      const da::SqueezeBalance b = da::squeezeBalance(shape, theta - phi);
      // The centroid at -offset along the normal from the line, anywhere along it.
      const Vec2 at = q + 0.01 * field.direction() - b.offset * field.normal();
      Vec2 force;
      double torque = 0.0;
      sampledWrench(field, shape, da::Pose2(at.x(), at.y(), theta), at, 400, force, torque);
      EXPECT_LT(force.norm(), 5e-4 * scale) << name << " " << theta;
      const double predicted = speed * b.torque;
      EXPECT_NEAR(torque, predicted, 1e-3 * scale * shape.boundingRadius()) << name << " " << theta;
    }
    // Off the bisecting position the net force pushes the part back towards it.
    const da::SqueezeBalance b = da::squeezeBalance(shape, 0.3);
    const Vec2 at = q - (b.offset + 0.01) * field.normal();
    Vec2 force;
    double torque = 0.0;
    sampledWrench(field, shape, da::Pose2(at.x(), at.y(), phi + 0.3), at, 300, force, torque);
    EXPECT_GT(force.dot(field.normal()), 0.1 * scale) << name;
  }
}

TEST(UniversalPrediction, AtThePredictedPoseTheSampledFieldIsBalancedAndRestoring) {
  // The universal field sampled over the part at universalRestPose(): the radial part's net
  // force is zero with the Fermat-Weber point on the centre, the torque about the centre
  // (the uniform part's alone: the radial field has none about its centre) vanishes, and a
  // turn either way about the centre is turned back.
  const Vec2 c(0.15, 0.12), e(0.6, 0.8);
  const double speed = 0.03, delta = 0.003;
  const da::UniversalField field = da::universalField(c, speed, delta * e);
  const da::UnitRadialField radial(c, speed);
  for (const char* name : {"semicircle", "trapezium"}) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    const da::UniversalRestPose rest = da::universalRestPose(shape, c, e);
    const double scale = speed * shape.area();
    Vec2 force;
    double torque = 0.0;
    sampledWrench(radial, shape, rest.pose, c, 600, force, torque);
    EXPECT_LT(force.norm(), 5e-4 * scale) << name;  // the Fermat-Weber balance
    EXPECT_LT(std::abs(torque), 1e-3 * scale * shape.boundingRadius()) << name;
    sampledWrench(field, shape, rest.pose, c, 600, force, torque);
    const double lever = delta * shape.area() * rest.lever;  // the uniform part's torque scale
    EXPECT_LT(std::abs(torque), 0.01 * lever) << name;
    for (const double turn : {-0.3, 0.3}) {
      // Turned about the centre: the Fermat-Weber point stays on it.
      const da::Mat2 R = Eigen::Rotation2Dd(turn).toRotationMatrix();
      const Vec2 origin = c + R * (Vec2(rest.pose.x, rest.pose.y) - c);
      sampledWrench(field, shape, da::Pose2(origin.x(), origin.y(), rest.pose.yaw + turn), c, 300,
                    force, torque);
      EXPECT_LT(torque * turn, 0.0) << name << " " << turn;
      EXPECT_NEAR(torque, -lever * std::sin(turn), 0.01 * lever) << name << " " << turn;
    }
  }
}
