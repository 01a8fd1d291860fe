// Pose outcomes (tasks/pose_outcome.hpp) and footprints on the array (translation_task.hpp).
#include <deltaarray/core/pose_path.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/tasks/pose_task.hpp>
#include <deltaarray/tasks/translation_task.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace da = deltaarray;

namespace pose_outcome_test {

/// A trajectory closing in on (0.1, 0.1, 0.5 rad): error halves every 0.1 s.
da::ObjectTrajectory closingIn() {
  da::ObjectTrajectory traj;
  for (int k = 0; k <= 40; ++k) {
    da::ObjectSample s;
    s.t = 0.1 * k;
    const double f = std::pow(0.5, k);
    s.position = da::Vec3(0.1 + 0.02 * f, 0.1, 0.01);
    s.orientation = Eigen::AngleAxisd(0.5 + 1.0 * f, da::Vec3::UnitZ());
    traj.push_back(s);
  }
  return traj;
}

}  // namespace pose_outcome_test

TEST(PoseOutcome, FinalErrorsAndTheFirstTimeWithinTolerance) {
  const auto traj = pose_outcome_test::closingIn();
  const da::PoseTolerance tolerance{0.05 * 0.0375, da::kPi / 180.0};
  const da::PoseOutcome o = da::poseOutcome(traj, da::Pose2(0.1, 0.1, 0.5), tolerance);
  EXPECT_NEAR(o.positionError, 0.02 * std::pow(0.5, 40), 1e-15);
  EXPECT_NEAR(o.headingError, std::pow(0.5, 40), 1e-12);
  // Within 1.875 mm from k = 4 (1.25 mm), within 1 degree from k = 6 (1/64 rad = 0.9 deg).
  ASSERT_TRUE(o.timeToGoal.has_value());
  EXPECT_NEAR(*o.timeToGoal, 0.6, 1e-12);
  da::PoseTolerance loose = tolerance;
  loose.heading = 0.3;  // now the position decides: k = 4
  EXPECT_NEAR(*da::poseOutcome(traj, da::Pose2(0.1, 0.1, 0.5), loose).timeToGoal, 0.4, 1e-12);
  EXPECT_FALSE(da::poseOutcome(traj, da::Pose2(0.2, 0.1, 0.5), tolerance).timeToGoal.has_value());
}

TEST(PoseOutcome, HeadingsWrapAndRespectTheShapesSymmetry) {
  da::ObjectTrajectory turned;
  da::ObjectSample s;
  s.orientation = Eigen::AngleAxisd(da::kPi / 2 + 0.01, da::Vec3::UnitZ());
  turned.push_back(s);
  const da::PoseTolerance tolerance{0.001, 0.02};
  EXPECT_NEAR(da::poseOutcome(turned, da::Pose2(0, 0, 0), tolerance, 4).headingError, 0.01, 1e-12);
  EXPECT_NEAR(da::poseOutcome(turned, da::Pose2(0, 0, 0), tolerance, 1).headingError,
              da::kPi / 2 + 0.01, 1e-12);
  EXPECT_NEAR(da::poseOutcome(turned, da::Pose2(0, 0, da::kPi), tolerance).headingError,
              0.01 - da::kPi / 2, 1e-12);  // wrapped: the short way round
  EXPECT_TRUE(da::poseOutcome(turned, da::Pose2(0, 0, 0), tolerance, 4).timeToGoal.has_value());
  da::test::expectInvalid([&] { da::poseOutcome(turned, da::Pose2(), tolerance, -1); },
                          "poseError: symmetry must be >= 0 (0: continuous), got -1");
  da::test::expectInvalid([&] { da::poseOutcome(da::ObjectTrajectory{}, da::Pose2(), tolerance); },
                          "poseOutcome: the trajectory is empty");
  da::test::expectInvalid(
      [&] { da::poseOutcome(turned, da::Pose2(0, da::test::kNaN, 0), tolerance); },
      "poseOutcome: expected a finite goal");
  da::test::expectInvalid([&] { da::poseOutcome(turned, da::Pose2(), da::PoseTolerance{}); },
                          "poseOutcome: tolerance.position (m)");
}

TEST(FootprintOnArray, TheWholeFootprintMustFitNotOnlyItsCentre) {
  const da::HexGrid<8, 8> grid;
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.1047, 0.1047, 0.01, 0.1);
  const da::Vec2 middle = grid.bounds().center();
  da::checkFootprintOnArray(grid, plate, da::Pose2(middle, 0.7), "f", "goal");  // fits
  // Centre on the array, a corner off it.
  const da::Vec2 nearEdge = grid.center(0);
  ASSERT_TRUE(grid.cellContaining(nearEdge).has_value());
  da::test::expectInvalid(
      [&] { da::checkFootprintOnArray(grid, plate, da::Pose2(nearEdge, 0.0), "f", "goal"); },
      "f: goal must keep the object's whole footprint on the array; at (");
  da::test::expectInvalid(
      [&] {
        da::checkFootprintOnArray(grid, plate, da::Pose2(middle, da::test::kInf), "f", "goal");
      },
      "f: goal must be a finite pose");
}

TEST(FootprintOnArray, APathMustKeepTheFootprintOnTheArrayAllAlong) {
  const da::HexGrid<8, 8> grid;
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.06, 0.06, 0.01, 0.1);
  const da::Vec2 c = grid.bounds().center();
  const da::PosePath inside({da::Pose2(c, 0.0), da::Pose2(c + da::Vec2(0.03, 0.0), 1.0)}, {0, 2});
  da::checkPathOnArray(grid, plate, inside, "f");
  // A waypoint beyond the array's edge: the motion towards it leaves the array on the way.
  const da::Vec2 far(grid.bounds().max().x() + 0.2, c.y());
  const da::PosePath out({da::Pose2(c, 0.0), da::Pose2(far, 0.0)}, {0, 2});
  da::test::expectInvalid([&] { da::checkPathOnArray(grid, plate, out, "f"); },
                          "f: the path's pose at t = ");
}

namespace pose_outcome_test {
/// 2 s at 0.05 s a sample about the goal (0.1, 0.1, 0.5 rad): in the last cycle of 0.5 s
/// (samples 31-40) the position error is 1 mm (k mod 10) along x and the heading error
/// 0.01 rad (k mod 5), so the final sample (k = 40) is exactly on the goal; sample 30, a
/// period before the last (the same gait phase), is 0.5 m and 1 rad off and not in the cycle.
da::ObjectTrajectory wobblingAtTheGoal() {
  da::ObjectTrajectory traj;
  for (int k = 0; k <= 40; ++k) {
    da::ObjectSample s;
    s.t = 0.05 * k;
    const bool before = k == 30;
    s.position = da::Vec3(0.1 + (before ? 0.5 : 0.001 * (k % 10)), 0.1, 0.01);
    s.orientation = Eigen::AngleAxisd(0.5 + (before ? 1.0 : 0.01 * (k % 5)), da::Vec3::UnitZ());
    traj.push_back(s);
  }
  return traj;
}
}  // namespace pose_outcome_test

TEST(LastCycleErrors, MeanAndWorstOverTheLastPeriodBesideTheFinalSample) {
  const da::ObjectTrajectory traj = pose_outcome_test::wobblingAtTheGoal();
  const da::Pose2 goal(0.1, 0.1, 0.5);
  const da::PoseOutcome o = da::poseOutcome(traj, goal, {0.01, 0.1});
  EXPECT_NEAR(o.positionError, 0.0, 1e-15);  // the final sample says: on the goal
  const da::LastCycleErrors c = da::lastCycleErrors(traj, goal, 0.5);
  EXPECT_EQ(c.samples, 10);
  EXPECT_NEAR(c.meanPosition, 0.0045, 1e-12);  // 1 mm x (1 + ... + 9 + 0) / 10
  EXPECT_NEAR(c.maxPosition, 0.009, 1e-12);
  EXPECT_NEAR(c.meanHeading, 0.02, 1e-12);  // 0.01 x 2 (1 + 2 + 3 + 4 + 0) / 10
  EXPECT_NEAR(c.maxHeading, 0.04, 1e-12);
  // A longer period reaches sample 30.
  EXPECT_NEAR(da::lastCycleErrors(traj, goal, 0.52).maxPosition, 0.5, 1e-12);
  // The kept path of an outcome gives the same, and evaluatePoses reports it per task.
  da::TranslationOutcome out;
  out.ran = true;
  for (const da::ObjectSample& s : traj) {
    out.path.push_back(s.position.head<2>());
    out.headings.push_back(s.heading());
    out.times.push_back(s.t);
  }
  out.final = out.path.back();
  out.finalYaw = out.headings.back();
  const da::LastCycleErrors k = da::lastCycleErrors(out, goal, 0.5);
  EXPECT_EQ(k.samples, 10);
  EXPECT_NEAR(k.meanPosition, c.meanPosition, 1e-12);
  EXPECT_NEAR(k.maxHeading, c.maxHeading, 1e-12);
  da::PoseTask task;
  task.goal = goal;
  const da::PoseEvaluation e = da::evaluatePoses({out, out}, {task, task}, 1, {0.01, 0.1}, 0.5);
  EXPECT_NEAR(e.perTaskLastCycleMeanPosition[1], 0.0045, 1e-12);
  EXPECT_NEAR(e.perTaskLastCycleMaxPosition[0], 0.009, 1e-12);
  EXPECT_NEAR(e.perTaskLastCycleMaxHeading[0], 0.04, 1e-12);
  EXPECT_EQ(e.lastCycleMaxPosition.count, 2);
  EXPECT_NEAR(e.lastCycleMeanPosition.mean, 0.0045, 1e-12);
  // Without the period: not computed.
  const da::PoseEvaluation none = da::evaluatePoses({out}, {task}, 1, {0.01, 0.1});
  EXPECT_TRUE(std::isnan(none.perTaskLastCycleMaxPosition[0]));
  EXPECT_EQ(none.lastCycleMaxPosition.failed, 1);
  // Bad input.
  da::test::expectInvalid([&] { da::lastCycleErrors(traj, goal, 0.0); },
                          "lastCycleErrors: period (s) must be finite and > 0, got 0");
  da::test::expectInvalid([&] { da::lastCycleErrors(da::ObjectTrajectory(), goal, 0.5); },
                          "lastCycleErrors: expected at least one sample");
  da::test::expectInvalid([&] { da::lastCycleErrors(da::TranslationOutcome(), goal, 0.5); },
                          "lastCycleErrors: expected at least one sample");
  out.times.pop_back();
  da::test::expectInvalid([&] { da::lastCycleErrors(out, goal, 0.5); },
                          "lastCycleErrors: expected a kept path");
  da::test::expectInvalid(
      [&] {
        da::evaluatePoses({}, {}, 1, {0.01, 0.1}, -1.0);
      },
      "evaluatePoses: gaitPeriod (s) must be finite and >= 0, got -1");
}
