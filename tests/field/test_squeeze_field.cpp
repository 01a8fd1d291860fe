// The fields of sensorless orienting (field/squeeze.hpp, field/schedule.hpp; issue 30): their
// laws, their bad input, the schedule's stages in time. The prediction of geometry/squeeze.hpp
// against these fields sampled over a part's area: tests/geometry/test_squeeze_sampled.cpp.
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
  // So is a last stage of 0 s: after the end the last stage that ran holds.
  da::FieldSchedule<da::UniformField> tail(
      std::vector<Stage>{{da::UniformField(Vec2(1, 0)), 1.0}, {da::UniformField(Vec2(2, 0)), 0.0}});
  for (const double t : {1.0, 5.0}) {
    tail.setTime(t);
    EXPECT_EQ(tail.current(), 0) << t;
    EXPECT_EQ(tail.velocity(0, Vec2::Zero()), Vec2(1, 0)) << t;
  }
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
