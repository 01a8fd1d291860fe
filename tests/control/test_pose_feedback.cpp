// Pose feedback: the law against hand values, heading wrap-around and symmetry, the
// controller running it (and a twist field) within the workspace, bad input. Convergence of
// a simulated object from many starts and the speed budget over the footprint and the array
// are in test_control_loops.cpp (compiled at -O1 under the sanitizers).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "pose_feedback_support.hpp"
#include "test_support.hpp"

namespace da = deltaarray;
using da::Pose2;
using da::Twist2;
using da::Vec2;

TEST(PoseFeedback, CommandAndFieldAgainstHandValues) {
  // maxSpeed 0.1, R 0.07, share 0.5: caps 0.05 m/s and 0.05 / 0.07 rad/s.
  da::PoseFeedback f(Pose2(0.1, 0.1, 0.5), 0.1, 0.07);
  EXPECT_NEAR(f.maxLinearSpeed(), 0.05, 1e-15);
  EXPECT_NEAR(f.maxAngularSpeed(), 0.05 / 0.07, 1e-15);
  EXPECT_TRUE(f.command().v.isZero());  // before the first measurement
  EXPECT_TRUE(f.velocity(0, Vec2(0.3, 0.3)).isZero());
  const Twist2 t = f.commandFor(Pose2(0.09, 0.1, 0.4));
  EXPECT_TRUE(t.v.isApprox(Vec2(0.03, 0.0), 1e-12));
  EXPECT_NEAR(t.omega, 0.3, 1e-12);
  EXPECT_TRUE(f.command().v.isZero());  // commandFor does not change the field
  f.measure(Pose2(0.09, 0.1, 0.4));
  EXPECT_TRUE(f.center().isApprox(Vec2(0.09, 0.1)));
  EXPECT_TRUE(f.velocity(5, Vec2(0.09, 0.1)).isApprox(Vec2(0.03, 0.0), 1e-12));
  EXPECT_TRUE(f.velocity(5, Vec2(0.10, 0.1)).isApprox(Vec2(0.03, 0.003), 1e-12));
  EXPECT_TRUE(f.velocity(5, Vec2(0.09, 0.12)).isApprox(Vec2(0.024, 0.0), 1e-12));
  // Beyond the footprint radius the offset is shortened to R: the velocity at the rim.
  EXPECT_TRUE(f.velocity(5, Vec2(0.23, 0.1)).isApprox(Vec2(0.03, 0.3 * 0.07), 1e-12));
  // The caps: far away and turned, both saturate; the direction of v is kept.
  const Twist2 far = f.commandFor(Pose2(-0.3, 0.4, 0.5 - 2.0));
  EXPECT_NEAR(far.v.norm(), 0.05, 1e-15);
  EXPECT_NEAR(far.v.normalized().dot(Vec2(0.4, -0.3).normalized()), 1.0, 1e-12);
  EXPECT_NEAR(far.omega, 0.05 / 0.07, 1e-15);
  EXPECT_NEAR(f.commandFor(Pose2(0.1, 0.1, 0.5 + 2.0)).omega, -0.05 / 0.07, 1e-15);
  // At the goal (any equivalent heading) the command is zero.
  EXPECT_TRUE(f.commandFor(Pose2(0.1, 0.1, 0.5 + da::kTwoPi)).v.isZero());
  EXPECT_NEAR(f.commandFor(Pose2(0.1, 0.1, 0.5 + da::kTwoPi)).omega, 0.0, 1e-14);
  // A feed-forward twist adds before the caps.
  const Twist2 ff = f.commandFor(Pose2(0.1, 0.1, 0.5), Twist2(Vec2(0.01, -0.02), 0.2));
  EXPECT_TRUE(ff.v.isApprox(Vec2(0.01, -0.02), 1e-15));
  EXPECT_NEAR(ff.omega, 0.2, 1e-15);
  EXPECT_NEAR(f.commandFor(Pose2(0.1, 0.1, 0.5), Twist2(Vec2(1.0, 0.0), 9.0)).v.x(), 0.05, 1e-15);
  static_assert(da::is_velocity_field_v<da::PoseFeedback>);
}

TEST(PoseFeedback, HeadingErrorWrapsAroundPi) {
  const da::PoseFeedback f(Pose2(0.0, 0.0, 3.0), 0.05, 0.07);
  // From -3.0 to 3.0 the short way is -0.28 rad (through -pi = pi), not +6.
  EXPECT_NEAR(f.headingError(-3.0), 6.0 - da::kTwoPi, 1e-12);
  EXPECT_LT(f.commandFor(Pose2(0.0, 0.0, -3.0)).omega, 0.0);
  EXPECT_NEAR(f.headingError(3.0 - da::kPi), da::kPi, 1e-12);  // the tie: +pi
  EXPECT_NEAR(f.headingError(3.0 - da::kPi - 1e-9), -da::kPi + 1e-9, 1e-12);
  EXPECT_NEAR(f.headingError(3.0 + 4 * da::kTwoPi), 0.0, 1e-12);  // any representative
  for (int k = 0; k < 1000; ++k) {
    const double e = f.headingError(-20.0 + 0.04 * k);
    EXPECT_GT(e, -da::kPi);
    EXPECT_LE(e, da::kPi);
  }
  // A goal heading outside (-pi, pi] is wrapped.
  EXPECT_NEAR(da::PoseFeedback(Pose2(0, 0, 7.0), 0.05, 0.07).goal().yaw, 7.0 - da::kTwoPi, 1e-15);
}

TEST(PoseFeedback, SymmetryPicksTheNearestEquivalentHeading) {
  da::PoseFeedbackOptions square;
  square.symmetry = 4;
  const da::PoseFeedback f(Pose2(0.0, 0.0, 0.0), 0.05, 0.07, square);
  const double deg = da::kPi / 180;
  EXPECT_NEAR(f.headingError(80 * deg), 10 * deg, 1e-12);  // on to 90 degrees
  EXPECT_NEAR(f.headingError(44 * deg), -44 * deg, 1e-12);
  EXPECT_NEAR(f.headingError(-46 * deg), -44 * deg, 1e-12);  // on to -90
  EXPECT_NEAR(f.headingError(179 * deg), 1 * deg, 1e-12);    // on to 180
  for (int k = 0; k < 1000; ++k) {
    const double e = f.headingError(-20.0 + 0.04 * k);
    EXPECT_GT(e, -da::kPi / 4 - 1e-12);
    EXPECT_LE(e, da::kPi / 4 + 1e-12);
  }
  da::PoseFeedbackOptions rectangle;
  rectangle.symmetry = 2;
  const da::PoseFeedback g(Pose2(0.0, 0.0, 0.3), 0.05, 0.07, rectangle);
  EXPECT_NEAR(g.headingError(0.3 + da::kPi - 0.1), 0.1, 1e-12);
}

TEST(PoseFeedback, SquareEndsOnTheNearestQuarterTurn) {
  da::PoseFeedbackOptions square;
  square.symmetry = 4;
  const da::PoseFeedback law(Pose2(0.1, 0.1, 0.0), 0.05, 0.07, square);
  const double deg = da::kPi / 180;
  const auto a = pose_feedback_test::simulate(law, Pose2(0.1, 0.1, 80 * deg), 10.0);
  EXPECT_NEAR(a.final.yaw, 90 * deg, 1e-6);
  const auto b = pose_feedback_test::simulate(law, Pose2(0.1, 0.1, -170 * deg), 10.0);
  EXPECT_NEAR(b.final.yaw, -180 * deg, 1e-6);
  const auto c = pose_feedback_test::simulate(law, Pose2(0.1, 0.1, 30 * deg), 10.0);
  EXPECT_NEAR(c.final.yaw, 0.0, 1e-6);
}

TEST(PoseFeedback, ControllerRunsItWithoutSaturatingAnyStroke) {
  using Grid = pose_feedback_test::Grid;
  const Grid grid;
  const da::Ellipse ellipse;  // d1 0.01 m, period 0.5 s
  const double omegaGait = da::kTwoPi / ellipse.period();
  const double maxSpeed = 0.9 * omegaGait * std::min(ellipse.stroke(), grid.cellInradius());
  da::ArrayController controller(grid, da::TwoPhase{}, ellipse,
                                 da::PoseFeedback(Pose2(0.15, 0.13, 1.0), maxSpeed, 0.07));
  static_assert(std::is_same_v<decltype(controller)::FieldType, da::PoseFeedback>);
  controller.field().measure(Pose2(0.05, 0.2, -2.5));  // far and turned: both caps saturate
  da::PointMatrix p = controller.makeSetpointMatrix();
  const auto report = controller.setpoints(0.0, p);
  EXPECT_EQ(report.clamped, 0);
  for (int i = 0; i < Grid::kSize; ++i) {
    // Unsaturated: the stroke is |V| / omega_gait for every delta, so every fingertip moves
    // at the rigid twist's velocity at its cell.
    const Vec2 v = controller.field().velocity(i, grid.center(i));
    const double h =
        std::abs(ellipse.sample(controller.partition().phaseOffset(controller.group(i))).h);
    const Vec2 offset = p.row(i).head<2>().transpose() - grid.center(i);
    EXPECT_NEAR(offset.norm(), v.norm() / omegaGait * h, 1e-12);
    EXPECT_LT(v.norm() / omegaGait, ellipse.stroke());
  }
  for (int k = 1; k < 50; ++k)
    EXPECT_EQ(controller.setpoints(0.013 * k, p).clamped, 0);
}

TEST(TwistField, ControllerSaturatesTheStrokeFarFromTheCentreAlongTheTangent) {
  using Grid = pose_feedback_test::Grid;
  const Grid grid;
  const da::Ellipse ellipse;
  const double omegaGait = da::kTwoPi / ellipse.period();
  const Vec2 c = grid.center(grid.index(4, 4));
  da::ArrayController controller(grid, da::TwoPhase{}, ellipse, da::TwistField::rotation(c, 1.0));
  da::PointMatrix p = controller.makeSetpointMatrix();
  controller.setpoints(0.0, p);
  int saturated = 0, free = 0;
  for (int i = 0; i < Grid::kSize; ++i) {
    const Vec2 r = grid.center(i) - c;
    if (r.norm() == 0.0) continue;
    const double h =
        std::abs(ellipse.sample(controller.partition().phaseOffset(controller.group(i))).h);
    if (h < 1e-9) continue;
    const Vec2 offset = p.row(i).head<2>().transpose() - grid.center(i);
    const double expected = std::min(r.norm() / omegaGait, ellipse.stroke());
    EXPECT_NEAR(offset.norm(), expected * h, 1e-12);
    EXPECT_NEAR(offset.dot(r), 0.0, 1e-12 * r.norm());  // tangential, saturated or not
    ++(r.norm() / omegaGait > ellipse.stroke() ? saturated : free);
  }
  EXPECT_GT(saturated, 10);
  EXPECT_GT(free, 3);
}

TEST(PoseFeedback, RejectsBadInputNamingTheFunctionAndTheValue) {
  using da::test::expectInvalid;
  using da::test::kInf;
  using da::test::kNaN;
  const Pose2 goal(0.1, 0.1, 0.0);
  expectInvalid([&] { da::PoseFeedback(Pose2(kNaN, 0.0, 0.0), 0.05, 0.07); },
                "PoseFeedback: goal must be finite, got (nan, 0, 0)");
  expectInvalid([&] { da::PoseFeedback(Pose2(0.0, 0.0, kInf), 0.05, 0.07); },
                "PoseFeedback: goal must be finite");
  expectInvalid([&] { da::PoseFeedback(goal, 0.0, 0.07); },
                "PoseFeedback: maxSpeed (m/s) must be finite and > 0, got 0");
  expectInvalid([&] { da::PoseFeedback(goal, kInf, 0.07); }, "maxSpeed (m/s) must be finite");
  expectInvalid([&] { da::PoseFeedback(goal, 0.05, -0.07); },
                "PoseFeedback: footprintRadius (m) must be finite and > 0, got -0.07");
  da::PoseFeedbackOptions o;
  o.positionGain = -1.0;
  expectInvalid([&] { da::PoseFeedback(goal, 0.05, 0.07, o); },
                "PoseFeedback: options.positionGain (1/s) must be finite and > 0, got -1");
  o = {};
  o.headingGain = kNaN;
  expectInvalid([&] { da::PoseFeedback(goal, 0.05, 0.07, o); },
                "PoseFeedback: options.headingGain (1/s) must be finite and > 0, got nan");
  o = {};
  o.rotationShare = 1.0;
  expectInvalid([&] { da::PoseFeedback(goal, 0.05, 0.07, o); },
                "PoseFeedback: options.rotationShare must be in (0, 1), got 1");
  o.rotationShare = 0.0;
  expectInvalid([&] { da::PoseFeedback(goal, 0.05, 0.07, o); }, "rotationShare must be in (0, 1)");
  o = {};
  o.symmetry = -1;
  expectInvalid([&] { da::PoseFeedback(goal, 0.05, 0.07, o); },
                "PoseFeedback: options.symmetry must be >= 0");
  da::PoseFeedback f(goal, 0.05, 0.07);
  f.measure(Pose2(0.0, 0.1, 0.2));
  const Twist2 before = f.command();
  expectInvalid([&] { f.measure(Pose2(0.0, kNaN, 0.0)); },
                "PoseFeedback::commandFor: measured pose must be finite, got (0, nan, 0)");
  expectInvalid([&] { f.measure(Pose2(0.0, 0.0, 0.0), Twist2(Vec2(kInf, 0.0), 0.0)); },
                "PoseFeedback::commandFor: feed-forward twist must be finite, got (inf, 0; 0)");
  expectInvalid([&] { f.setGoal(Pose2(0.0, 0.0, kNaN)); }, "PoseFeedback: goal must be finite");
  // A rejected measurement keeps the last command and centre (no NaN reaches the array).
  EXPECT_TRUE(f.command().v.isApprox(before.v));
  EXPECT_EQ(f.command().omega, before.omega);
  EXPECT_TRUE(f.center().isApprox(Vec2(0.0, 0.1)));
  EXPECT_EQ(f.goal().x, 0.1);
}
