// Holding a reached goal (issue 25): PoseFeedback decides with hysteresis (holding()), the
// ArrayController stops the gait and stands the fingertips level, blending in and out.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace da = deltaarray;

namespace pose_hold_test {
using Grid = da::HexGrid<8, 8>;
using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PoseFeedback>;
const da::Pose2 kGoal(0.15, 0.13, 1.0);

Controller controller(const da::PoseFeedbackOptions& options = {}) {
  return Controller(Grid{}, da::TwoPhase{}, da::Ellipse{},
                    da::PoseFeedback(kGoal, 0.08, 0.07, options));
}
}  // namespace pose_hold_test

TEST(PoseHold, HoldsWithinTheToleranceAndReleasesBeyondTheLargerOne) {
  da::PoseFeedbackOptions o;
  o.hold.position = 0.001;
  o.hold.heading = 0.01;
  o.hold.releasePosition = 0.003;
  o.hold.releaseHeading = 0.03;
  o.hold.settle = 0;
  o.hold.fallbackPosition = 0.001;  // the fallback band as the tight one: no fallback
  o.hold.fallbackHeading = 0.01;
  o.hold.fallbackReleasePosition = 0.003;
  o.hold.fallbackReleaseHeading = 0.03;
  da::PoseFeedback law(pose_hold_test::kGoal, 0.08, 0.07, o);
  const da::Pose2& g = pose_hold_test::kGoal;
  EXPECT_FALSE(law.holding());  // before any measurement
  law.measure(da::Pose2(g.x + 0.002, g.y, g.yaw));
  EXPECT_FALSE(law.holding());  // between the tolerances, not yet held
  law.measure(da::Pose2(g.x + 0.0009, g.y, g.yaw + 0.02));
  EXPECT_FALSE(law.holding());  // the position is in, the heading not
  law.measure(da::Pose2(g.x + 0.0009, g.y, g.yaw - 0.009));
  EXPECT_TRUE(law.holding());
  law.measure(da::Pose2(g.x, g.y + 0.0029, g.yaw + 0.029));
  EXPECT_TRUE(law.holding());  // hysteresis: held up to the release tolerances
  law.measure(da::Pose2(g.x, g.y, g.yaw + 0.031));
  EXPECT_FALSE(law.holding());  // the heading drifted out
  law.measure(g);
  EXPECT_TRUE(law.holding());
  law.measure(da::Pose2(g.x, g.y - 0.0031, g.yaw));
  EXPECT_FALSE(law.holding());  // the position drifted out
  law.measure(g);
  EXPECT_TRUE(law.holding());
  // The law's command is the law's, held or not: the controller fades the gait.
  EXPECT_EQ(law.command().v, law.commandFor(g).v);
  law.setGoal(da::Pose2(0.1, 0.1, 0.0));
  EXPECT_FALSE(law.holding());  // a new goal is not reached yet
  // The symmetry's equivalent headings count as the goal's.
  da::PoseFeedbackOptions square = o;
  square.symmetry = 4;
  da::PoseFeedback four(g, 0.08, 0.07, square);
  four.measure(da::Pose2(g.x, g.y, g.yaw + da::kPi / 2 + 0.005));
  EXPECT_TRUE(four.holding());
  // Disabled: never held.
  o.hold.enabled = false;
  da::PoseFeedback off(g, 0.08, 0.07, o);
  off.measure(g);
  EXPECT_FALSE(off.holding());
  // On by default, with tolerances well inside the tasks' (0.05 spacings, 1 deg).
  const da::PoseHoldOptions defaults;
  EXPECT_TRUE(defaults.enabled);
  EXPECT_LT(defaults.fallbackReleasePosition, 0.05 * pose_hold_test::Grid::kDefaultSpacing);
  EXPECT_LE(defaults.fallbackReleaseHeading, 1.0 * da::kPi / 180.0);
}

// The defaults' two bands (issue 25 D6, second design): the hold starts only in the tight
// band while the law converges, so the error it freezes is small; the fallback band takes
// over after `patience` measurements or once the gait has carried the part out again.
TEST(PoseHold, TightBandFirstFallbackAfterPatienceOrOnceThePartRocks) {
  const da::PoseHoldOptions h;  // the defaults
  const da::Pose2& g = pose_hold_test::kGoal;
  auto at = [&](double dx) { return da::Pose2(g.x + dx, g.y, g.yaw); };
  const double between = 0.5 * (h.position + h.fallbackPosition);  // in the fallback band only
  ASSERT_LT(h.position, between);
  ASSERT_LT(between, h.fallbackPosition);
  {  // Converging: not held in the fallback band before the patience has passed ...
    da::PoseFeedback law(g, 0.08, 0.07);
    for (int i = 0; i < h.patience; ++i) {
      law.measure(at(between));
      ASSERT_FALSE(law.holding()) << "measurement " << i;
    }
    law.measure(at(0.3 * h.position));  // ... but at once in the tight band
    EXPECT_TRUE(law.holding());
    EXPECT_FALSE(law.holdingByFallback());
    // Not released while the gait fades out (settle), even by a swing beyond every band ...
    for (int i = 0; i < h.settle; ++i) {
      law.measure(at(3.0 * h.fallbackReleasePosition));
      ASSERT_TRUE(law.holding()) << "settle measurement " << i;
    }
    // ... then held up to the tight release, and released just beyond it (a creep).
    law.measure(at(0.99 * h.releasePosition));
    EXPECT_TRUE(law.holding());
    law.measure(at(1.01 * h.releasePosition));
    EXPECT_FALSE(law.holding());
    // Still within the fallback band: the part is steady, the next hold is a tight one.
    law.measure(at(between));
    EXPECT_FALSE(law.holding());
    law.measure(at(0.5 * h.position));
    EXPECT_TRUE(law.holding());
    EXPECT_FALSE(law.holdingByFallback());
  }
  {  // Never reaching the tight band: held in the fallback band after the patience.
    da::PoseFeedback law(g, 0.08, 0.07);
    law.measure(at(0.01));  // far: the count has not started
    law.measure(at(0.01));
    for (int i = 0; i < h.patience; ++i)
      law.measure(at(between));
    EXPECT_FALSE(law.holding());
    law.measure(at(3.0 * h.fallbackPosition));  // the count runs on outside the band
    EXPECT_FALSE(law.holding());
    law.measure(at(between));
    EXPECT_TRUE(law.holding());
    EXPECT_TRUE(law.holdingByFallback());
    for (int i = 0; i < h.settle; ++i)
      law.measure(at(between));
    law.measure(at(0.99 * h.fallbackReleasePosition));
    EXPECT_TRUE(law.holding());
    law.measure(at(1.01 * h.fallbackReleasePosition));
    EXPECT_FALSE(law.holding());
    law.setGoal(g);  // a new goal: the count starts again
    law.measure(at(between));
    EXPECT_FALSE(law.holding());
  }
  {  // Rocking: held in the tight band, released, and carried out of the fallback band by
     // the gait: from then on held in the fallback band at once, released beyond its release.
    da::PoseFeedback law(g, 0.08, 0.07);
    law.measure(at(0.0));
    ASSERT_TRUE(law.holding());
    for (int i = 0; i < h.settle; ++i)
      law.measure(at(0.0));
    law.measure(at(1.5 * h.fallbackPosition));  // released ...
    EXPECT_FALSE(law.holding());
    law.measure(at(1.5 * h.fallbackPosition));  // ... and out of the fallback band under the gait
    EXPECT_FALSE(law.holding());
    law.measure(at(between));
    EXPECT_TRUE(law.holding());
    EXPECT_TRUE(law.holdingByFallback());
    for (int i = 0; i < h.settle; ++i)
      law.measure(at(between));
    law.measure(at(1.01 * h.releasePosition));  // beyond the tight release: still held
    EXPECT_TRUE(law.holding());
    law.measure(at(1.01 * h.fallbackReleasePosition));
    EXPECT_FALSE(law.holding());
    law.measure(at(0.5 * h.position));  // even the tight band gives a fallback hold now
    EXPECT_TRUE(law.holdingByFallback());
  }
}

// A noisy camera (issue 27): a settled hold is judged on the mean of `average` measurements.
// A still part whose single estimates scatter beyond the release band is kept; one that is
// off the goal, or creeps off it, is released, and only on the mean.
TEST(PoseHold, NoisyHoldJudgesTheMeanOfASettledParts) {
  const da::PoseHoldOptions h = da::noisyPoseHold();
  ASSERT_GT(h.average, 2);
  da::PoseFeedbackOptions o;
  o.hold = h;
  const da::Pose2& g = pose_hold_test::kGoal;
  auto at = [&](double dx, double dyaw) { return da::Pose2(g.x + dx, g.y, g.yaw + dyaw); };
  const double beyond = 1.5 * h.releaseHeading;  // each estimate beyond the band
  auto settled = [&](da::PoseFeedback& law) {
    law.measure(g);
    EXPECT_TRUE(law.holding());
    for (int i = 0; i < h.settle; ++i)
      law.measure(at(0.0, 5.0 * beyond));  // a swing while the gait fades: not judged
    EXPECT_TRUE(law.holding());
  };
  {  // Estimates alternating +-beyond about the goal: every one out of band, their mean 0.
    da::PoseFeedback law(g, 0.08, 0.07, o);
    settled(law);
    for (int i = 0; i < 10 * h.average; ++i) {
      law.measure(
          at(i % 2 ? 0.9 * h.releasePosition : -0.9 * h.releasePosition, i % 2 ? beyond : -beyond));
      ASSERT_TRUE(law.holding()) << "measurement " << i;
    }
    // The same estimates judged one by one (the defaults' average of 1) end the hold.
    da::PoseFeedbackOptions single = o;
    single.hold.average = 1;
    da::PoseFeedback one(g, 0.08, 0.07, single);
    settled(one);
    one.measure(at(0.0, beyond));
    EXPECT_FALSE(one.holding());
  }
  {  // A part held off the goal: released once the mean is full, not before.
    da::PoseFeedback law(g, 0.08, 0.07, o);
    settled(law);
    for (int i = 0; i + 1 < h.average; ++i) {
      law.measure(at(0.0, beyond));
      ASSERT_TRUE(law.holding()) << "measurement " << i;
    }
    law.measure(at(0.0, beyond));
    EXPECT_FALSE(law.holding());
  }
  {  // A creep off the goal after a long good hold: the exponential mean follows it.
    da::PoseFeedback law(g, 0.08, 0.07, o);
    settled(law);
    for (int i = 0; i < 20 * h.average; ++i)
      law.measure(g);
    int released = -1;
    for (int i = 0; i < 20 * h.average && released < 0; ++i) {
      law.measure(at(2.0 * h.releasePosition, 0.0));
      if (!law.holding()) released = i;
    }
    EXPECT_GT(released, 0);  // not at once: the mean remembers the good hold
    EXPECT_LT(released, 2 * h.average);
  }
  {  // Each hold starts its mean afresh: released by the mean, then held again at the goal.
    da::PoseFeedback law(g, 0.08, 0.07, o);
    settled(law);
    for (int i = 0; i < h.average; ++i)
      law.measure(at(0.0, beyond));
    ASSERT_FALSE(law.holding());
    law.measure(g);
    ASSERT_TRUE(law.holding());
    for (int i = 0; i < h.settle + 2 * h.average; ++i) {
      law.measure(g);
      ASSERT_TRUE(law.holding()) << "measurement " << i << " of the second hold";
    }
  }
  // cameraPoseControl: simulatedPoseControl's settings with this hold and lower gains.
  const da::PoseControlSettings camera = da::cameraPoseControl(3);
  const da::PoseControlSettings perfect = da::simulatedPoseControl(3);
  EXPECT_EQ(camera.law.symmetry, 3);
  EXPECT_EQ(camera.law.hold.average, h.average);
  EXPECT_EQ(camera.law.hold.releaseHeading, h.releaseHeading);
  EXPECT_LT(camera.law.positionGain, perfect.law.positionGain);
  EXPECT_LT(camera.law.headingGain, perfect.law.headingGain);
  EXPECT_EQ(camera.maxSpeed, perfect.maxSpeed);
  EXPECT_EQ(camera.activation.margin, perfect.activation.margin);
}

TEST(PoseHold, RejectsBadTolerancesNamingThem) {
  using da::test::expectInvalid;
  using da::test::kNaN;
  da::PoseFeedbackOptions o;
  o.hold.position = 0.0;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "PoseFeedback: options.hold.position (m) must be finite and > 0, got 0");
  o = {};
  o.hold.heading = kNaN;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "PoseFeedback: options.hold.heading (rad) must be finite and > 0, got nan");
  o = {};
  o.hold.releasePosition = 0.5 * o.hold.position;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "PoseFeedback: options.hold.releasePosition must be finite and >= "
                "options.hold.position");
  o = {};
  o.hold.fallbackReleasePosition = 0.5 * o.hold.fallbackPosition;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "options.hold.fallbackReleasePosition must be finite and >= "
                "options.hold.fallbackPosition");
  o = {};
  o.hold.fallbackHeading = 0.5 * o.hold.heading;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "options.hold.fallbackHeading must be finite and >= options.hold.heading");
  o = {};
  o.hold.patience = -1;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "PoseFeedback: options.hold.patience (measurements) must be >= 0, got -1");
  o = {};
  o.hold.settle = -2;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "PoseFeedback: options.hold.settle (measurements) must be >= 0, got -2");
  o = {};
  o.hold.average = 0;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "PoseFeedback: options.hold.average (measurements) must be >= 1, got 0");
  o = {};
  o.hold.releaseHeading = kNaN;
  expectInvalid([&] { da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07, o); },
                "options.hold.releaseHeading must be finite and >= options.hold.heading");
  da::ControllerOptions c;
  c.holdBlendTime = 0.0;
  expectInvalid(
      [&] {
        pose_hold_test::Controller(pose_hold_test::Grid{}, da::TwoPhase{}, da::Ellipse{},
                                   da::PoseFeedback(pose_hold_test::kGoal, 0.05, 0.07), c);
      },
      "ArrayController: options.holdBlendTime (s) must be finite and > 0, got 0");
  auto ctrl = pose_hold_test::controller();
  expectInvalid([&] { ctrl.hold(kNaN, true); }, "ArrayController::hold: time t (s) must be finite");
}

TEST(PoseHold, ControllerStandsLevelThenBlendsBackIntoTheGait) {
  using pose_hold_test::Controller;
  using pose_hold_test::kGoal;
  auto held = pose_hold_test::controller();
  da::PoseFeedbackOptions noHold;
  noHold.hold.enabled = false;
  auto gait = pose_hold_test::controller(noHold);
  // A measurement 0.01 mm from the goal: the law holds; the controller learns it in
  // observeObject() (after the measurement, as on the next tick of a rollout).
  const da::Pose2 near(kGoal.x + 0.00001, kGoal.y, kGoal.yaw);
  for (Controller* c : {&held, &gait}) {
    c->observeObject(0.0, near.position(), near.yaw, true);
    c->field().measure(near);
  }
  const double t0 = 1.0, blend = held.options().holdBlendTime;
  held.observeObject(t0, near.position(), near.yaw);
  gait.observeObject(t0, near.position(), near.yaw);
  EXPECT_TRUE(held.holding());
  EXPECT_FALSE(gait.holding());
  da::PointMatrix p = held.makeSetpointMatrix(), v = p, q = p, w = p;
  // Until t0 the gait is untouched.
  held.setpoints(t0, p, v);
  gait.setpoints(t0, q, w);
  EXPECT_EQ(p, q);
  EXPECT_EQ(held.holdWeight(t0), 0.0);
  // Held: every fingertip at its rest point raised to the gait's top, still.
  const double top = da::EllipseParams{}.d2;
  EXPECT_NEAR(held.holdHeight(), top, 1e-9);
  for (double t : {t0 + blend, t0 + 3.3 * blend}) {
    const da::TickReport r = held.setpoints(t, p, v);
    EXPECT_EQ(r.held, Controller::kSize);
    for (int i = 0; i < Controller::kSize; ++i) {
      EXPECT_NEAR((p.row(i).transpose() - held.restPoint(i) - da::Vec3(0, 0, top)).norm(), 0.0,
                  1e-12);
      EXPECT_EQ(v.row(i).norm(), 0.0);
    }
  }
  // The blend in: continuous setpoints whose velocities are their derivatives (the gait's
  // alone would not be: its lift differs by up to 2 d2 between the groups).
  auto expectSmooth = [&](double from, double to) {
    constexpr double kDt = 1e-6;
    double worst = 0.0, largestStep = 0.0;
    for (double t = from; t <= to; t += 0.01) {
      held.setpoints(t - kDt, q);
      held.setpoints(t + kDt, w);
      held.setpoints(t, p, v);
      worst = std::max(worst, ((w - q) / (2 * kDt) - v).cwiseAbs().maxCoeff());
      largestStep = std::max(largestStep, (w - q).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-5);              // m/s, against |v| up to 0.05 m/s
    EXPECT_LT(largestStep, 2e-6 * 0.1);  // no jump: 2 us of motion at 0.1 m/s at most
  };
  expectSmooth(t0 + 0.005, t0 + blend - 0.005);
  // Released (2 mm out, beyond every release band, once the hold has settled): back into the
  // gait over a blend.
  for (int i = 0; i < held.field().options().hold.settle; ++i)
    held.field().measure(near);
  const da::Pose2 far(kGoal.x + 0.002, kGoal.y, kGoal.yaw);
  held.field().measure(far);
  gait.field().measure(far);
  EXPECT_FALSE(held.field().holding());
  const double t1 = t0 + 4.0;
  held.observeObject(t1, far.position(), far.yaw);
  gait.observeObject(t1, far.position(), far.yaw);
  EXPECT_FALSE(held.holding());
  expectSmooth(t1 + 0.005, t1 + blend - 0.005);
  EXPECT_GT(held.holdWeight(t1 + 0.5 * blend), 0.0);
  EXPECT_EQ(held.holdWeight(t1 + blend), 0.0);
  held.setpoints(t1 + blend + 0.13, p, v);
  gait.setpoints(t1 + blend + 0.13, q, w);
  EXPECT_EQ(p, q);
  EXPECT_EQ(v, w);
}

TEST(PoseHold, FootprintActivationKeepsItsParkedDeltasParked) {
  using pose_hold_test::kGoal;
  auto c = pose_hold_test::controller();
  c.setActivation(da::FootprintActivation(da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1)));
  c.observeObject(0.0, kGoal.position(), kGoal.yaw, true);
  c.field().measure(kGoal);
  c.observeObject(0.05, kGoal.position(), kGoal.yaw);
  da::PointMatrix p = c.makeSetpointMatrix();
  const da::TickReport r = c.setpoints(5.0, p);
  EXPECT_GT(r.parked, 0);
  EXPECT_EQ(r.held + r.parked, pose_hold_test::Controller::kSize);
  for (int i = 0; i < pose_hold_test::Controller::kSize; ++i) {
    const double z = p(i, 2) - c.restPoint(i).z();
    if (c.activation().targetActive(i))
      EXPECT_NEAR(z, c.holdHeight(), 1e-12);
    else
      EXPECT_NEAR(z, -c.activation().options().parkDepth, 1e-12);
  }
}
