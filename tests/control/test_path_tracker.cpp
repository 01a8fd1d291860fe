// Path tracking: feed-forward twist plus pose feedback, following a circle with a simulated
// object; the reference and error; the controller holding it; bad input.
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

#include "test_support.hpp"

namespace da = deltaarray;
using da::Pose2;
using da::Twist2;
using da::Vec2;

namespace path_tracker_test {

const Vec2 kCircleCenter(0.15, 0.13);
constexpr double kCircleRadius = 0.05;

// A counter-clockwise circle of 72 segments, heading along the tangent, at 0.02 m/s.
da::PosePath circle(int laps = 2) {
  std::vector<Pose2> w;
  const int n = 72 * laps;
  for (int k = 0; k <= n; ++k) {
    const double phi = da::kTwoPi * k / 72;
    w.emplace_back(kCircleCenter + kCircleRadius * Vec2(std::cos(phi), std::sin(phi)),
                   phi + da::kPi / 2);
  }
  return da::PosePath::fromSpeed(w, 0.02);
}

struct Tracking {
  double worstCrossTrack = 0.0;  // |error.y| over the second half, m
  double worstPosition = 0.0;    // |p - p_ref| over the second half, m
  double worstHeading = 0.0;     // |yaw error| over the second half, rad
  double worstRadial = 0.0;      // | |p - centre| - radius | over the second half, m
  double worstSpeed = 0.0;       // largest speed asked of a point of the footprint, m/s
};

// The object as a kinematic body whose twist follows the command with lag tau (0: none),
// measured and commanded at 100 Hz.
Tracking follow(da::PathTracker tracker, const Pose2& start, double tau) {
  Pose2 pose = start;
  Twist2 vel;
  Tracking out;
  const double dt = 0.01, end = tracker.path().endTime();
  for (int k = 0; k * dt < end; ++k) {
    const double t = k * dt;
    tracker.measure(t, pose);
    const double a = tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0;
    vel.v += a * (tracker.velocity(0, pose.position()) - vel.v);
    vel.omega += a * (tracker.command().omega - vel.omega);
    out.worstSpeed = std::max(
        out.worstSpeed, tracker.command().maxSpeedWithin(tracker.feedback().footprintRadius()));
    pose = Pose2(pose.x + dt * vel.v.x(), pose.y + dt * vel.v.y(),
                 da::wrapAngle(pose.yaw + dt * vel.omega));
    if (t + dt > 0.5 * end && t + dt <= end) {
      const Pose2 e = tracker.error(t + dt, pose);
      out.worstCrossTrack = std::max(out.worstCrossTrack, std::abs(e.y));
      out.worstPosition = std::max(out.worstPosition, std::hypot(e.x, e.y));
      out.worstHeading = std::max(out.worstHeading, std::abs(e.yaw));
      out.worstRadial = std::max(
          out.worstRadial, std::abs((pose.position() - kCircleCenter).norm() - kCircleRadius));
    }
  }
  return out;
}

}  // namespace path_tracker_test

TEST(PathTracker, FollowsACircleFromAnOffsetStart) {
  const auto path = path_tracker_test::circle();
  // Caps 0.05 m/s and 0.71 rad/s, above the path's 0.02 m/s and 0.4 rad/s.
  const da::PathTracker tracker(path, 0.1, 0.07);
  ASSERT_LT(path.maxLinearSpeed(), tracker.maxLinearSpeed());
  ASSERT_LT(path.maxAngularSpeed(), tracker.maxAngularSpeed());
  // Start 1 cm outside the circle, turned by 0.4 rad.
  const Pose2 start(path_tracker_test::kCircleCenter.x() + 0.06,
                    path_tracker_test::kCircleCenter.y(), da::kPi / 2 + 0.4);
  // Without lag the start error (1 cm, 0.4 rad) decays exponentially; what is left on the
  // second lap is the 100 Hz sampling of the feed-forward across the corners of the 72-gon
  // (v |turn| dt = 1.7e-5 m per corner). Without the feed-forward the object would trail by
  // v / k_p = 7 mm.
  const auto exact = path_tracker_test::follow(tracker, start, 0.0);
  EXPECT_LT(exact.worstPosition, 5e-5);
  EXPECT_LT(exact.worstHeading, 1e-9);
  EXPECT_LT(exact.worstRadial, 1e-4);  // the 72-gon is within 5e-5 m of the circle
  // With a 50 ms lag the object trails slightly, still within a fraction of a millimetre.
  const auto lagged = path_tracker_test::follow(tracker, start, 0.05);
  EXPECT_LT(lagged.worstCrossTrack, 3e-4);
  EXPECT_LT(lagged.worstPosition, 3e-4);
  EXPECT_LT(lagged.worstHeading, 1e-6);
  EXPECT_LT(lagged.worstRadial, 2.5e-4);
  EXPECT_LE(lagged.worstSpeed, 0.1 * (1 + 1e-12));
}

TEST(PathTracker, FeedForwardAloneTracksAPerfectPlantAndFeedbackAddsOnTheError) {
  const auto path = path_tracker_test::circle(1);
  da::PathTracker tracker(path, 0.1, 0.07);
  EXPECT_TRUE(tracker.command().v.isZero());  // before the first measurement
  const double t = 3.3;
  const Pose2 ref = path.pose(t);
  // On the reference: the command is the path's twist.
  tracker.measure(t, ref);
  EXPECT_TRUE(tracker.command().v.isApprox(path.twist(t).v, 1e-12));
  EXPECT_NEAR(tracker.command().omega, path.twist(t).omega, 1e-12);
  EXPECT_TRUE(tracker.velocity(0, ref.position()).isApprox(path.twist(t).v, 1e-12));
  // Off it: plus k (p_ref - p) and k_theta (yaw_ref - yaw).
  const Pose2 off(ref.x + 0.002, ref.y - 0.001, ref.yaw - 0.05);
  const Twist2 c = tracker.commandFor(t, off);
  EXPECT_TRUE(c.v.isApprox(path.twist(t).v + 3.0 * Vec2(-0.002, 0.001), 1e-12));
  EXPECT_NEAR(c.omega, path.twist(t).omega + 3.0 * 0.05, 1e-12);
  EXPECT_TRUE(tracker.command().v.isApprox(path.twist(t).v, 1e-12));  // commandFor: no change
  // The error is the pose seen from the reference.
  const Pose2 e = tracker.error(t, off);
  EXPECT_NEAR(std::hypot(e.x, e.y), std::hypot(0.002, 0.001), 1e-15);
  EXPECT_NEAR(e.yaw, -0.05, 1e-12);
  // After the end the reference holds the last pose and the feed-forward is zero.
  tracker.measure(1e3, path.waypoint(path.size() - 1));
  EXPECT_NEAR(tracker.command().v.norm(), 0.0, 1e-12);
  EXPECT_NEAR(tracker.command().omega, 0.0, 1e-12);
}

TEST(PathTracker, IsTheFieldOfAnOrdinaryController) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  da::ArrayController controller(grid, da::TwoPhase{}, da::Ellipse{},
                                 da::PathTracker(path_tracker_test::circle(1), 0.1, 0.07));
  static_assert(std::is_same_v<decltype(controller)::FieldType, da::PathTracker>);
  da::PointMatrix p = controller.makeSetpointMatrix();
  controller.field().measure(0.0, Pose2(0.2, 0.13, 1.6));
  const auto report = controller.setpoints(0.0, p);
  EXPECT_EQ(report.clamped, 0);
  EXPECT_TRUE(controller.field().command().v.norm() > 0.0);
}

TEST(PathTracker, RejectsBadInputNamingTheFunctionAndTheValue) {
  using da::test::expectInvalid;
  using da::test::kInf;
  using da::test::kNaN;
  const auto path = path_tracker_test::circle(1);
  expectInvalid([&] { da::PathTracker(path, -1.0, 0.07); },
                "PoseFeedback: maxSpeed (m/s) must be finite and > 0, got -1");
  da::PathTracker tracker(path, 0.1, 0.07);
  tracker.measure(1.0, Pose2(0.2, 0.13, 1.6));
  const Twist2 before = tracker.command();
  expectInvalid([&] { tracker.measure(kNaN, Pose2(0.2, 0.13, 1.6)); },
                "PathTracker::measure: time t (s) must be finite, got nan");
  expectInvalid([&] { tracker.measure(1.0, Pose2(0.2, kInf, 1.6)); },
                "PathTracker::measure: measured pose must be finite, got (0.2, inf, 1.6)");
  expectInvalid([&] { tracker.commandFor(kInf, Pose2(0.2, 0.13, 1.6)); },
                "PathTracker::commandFor: time t (s) must be finite, got inf");
  expectInvalid([&] { tracker.commandFor(1.0, Pose2(0.2, 0.13, kNaN)); },
                "PathTracker::commandFor: measured pose must be finite");
  EXPECT_TRUE(tracker.command().v.isApprox(before.v));
  EXPECT_EQ(tracker.command().omega, before.omega);
}
