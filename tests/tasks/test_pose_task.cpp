// Pose tasks: the sampler, the SE(2) error modulo symmetry, the evaluation of a batch (failed
// rollouts counted apart), pose and tracking jobs, tracking errors, and the start heading and
// kept headings of runTranslation (through the rollout protocol on the kinematic test engine,
// tests/common, the object turning in place).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "carrier_controller.hpp"
#include "kinematic_engine.hpp"
#include "test_support.hpp"

namespace pose_task_test {

namespace da = deltaarray;
using da::Pose2;
using da::Vec2;

// An outcome that ran to the end along @p poses, one sample every 0.05 s.
da::TranslationOutcome ranAlong(const std::vector<Pose2>& poses) {
  da::TranslationOutcome o;
  o.ran = true;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    o.path.push_back(poses[k].position());
    o.headings.push_back(poses[k].yaw);
    o.times.push_back(0.05 * static_cast<double>(k));
  }
  o.final = o.path.back();
  o.finalYaw = o.headings.back();
  return o;
}

// A law that remembers what it measured (a stand-in for PoseFeedback / PathTracker).
struct Law {
  Pose2 last;
  double lastTime = -1.0;
  int measurements = 0;
  void measure(const Pose2& p) { last = p, ++measurements; }
  void measure(double t, const Pose2& p) { lastTime = t, measure(p); }
  const da::PosePath& path() const { return *path_; }
  std::shared_ptr<da::PosePath> path_;
};

// The workers of a rollout: the fingertips turn the object in place at 0.1 rad/s about its
// start (the carrier controller with a law that only measures: no field moves it).
using Controller = da::test::CarrierController<da::HexGrid<8, 8>, Law>;
using Workers =
    da::RolloutWorkers<Controller, da::ArraySimulator<Controller, da::test::KinematicEngine>>;
inline Workers turningWorkers() {
  Controller turning;
  turning.yawRate = 0.1;
  return Workers::withEngineArgs(1, turning, da::World{});
}

}  // namespace pose_task_test

namespace da = deltaarray;
namespace pt = pose_task_test;
using da::Pose2;
using da::Vec2;

TEST(SamplePoseTasks, PositionsAsSampleTasksHeadingsUniformOverTheCircle) {
  const da::HexGrid<8, 8> grid;
  const da::TaskRegion region(grid, 0.06);
  const auto poses = da::samplePoseTasks(region, 200, 7, 2 * grid.spacing());
  const auto plain = da::sampleTasks(region, 200, 7, 2 * grid.spacing());
  ASSERT_EQ(poses.size(), 200u);
  double lo = 10, hi = -10, mean = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(poses[k].start.position(), plain[k].start);
    EXPECT_EQ(poses[k].goal.position(), plain[k].goal);
    for (double yaw : {poses[k].start.yaw, poses[k].goal.yaw}) {
      EXPECT_GT(yaw, -da::kPi);
      EXPECT_LE(yaw, da::kPi);
      lo = std::min(lo, yaw), hi = std::max(hi, yaw), mean += yaw / 400;
    }
  }
  EXPECT_LT(lo, -3.0);  // 400 uniform draws cover the circle
  EXPECT_GT(hi, 3.0);
  EXPECT_NEAR(mean, 0.0, 0.3);  // 4 standard errors of 1.81 / sqrt(400)
  EXPECT_NE(poses[0].start.yaw, poses[0].goal.yaw);
  EXPECT_EQ(da::samplePoseTasks(region, 200, 7, 0.075)[5].goal.yaw, poses[5].goal.yaw);
}

TEST(PoseError, DistanceAndHeadingToTheNearestEquivalentGoal) {
  const Pose2 goal(0.1, 0.1, 0.0);
  const da::PoseError e = da::poseError(Pose2(0.103, 0.104, 89 * da::kRadPerDeg), goal, 4);
  EXPECT_NEAR(e.position, 0.005, 1e-12);
  EXPECT_NEAR(e.heading, 1 * da::kRadPerDeg, 1e-12);  // 89 degrees is 1 from the goal's 90
  EXPECT_NEAR(da::poseError(Pose2(0.1, 0.1, 89 * da::kRadPerDeg), goal).heading,
              89 * da::kRadPerDeg, 1e-12);
  EXPECT_NEAR(
      da::poseError(Pose2(0, 0, 179 * da::kRadPerDeg), Pose2(0, 0, -179 * da::kRadPerDeg)).heading,
      2 * da::kRadPerDeg,
      1e-12);  // across the wrap
  EXPECT_NEAR(da::poseError(Pose2(0, 0, 100 * da::kRadPerDeg), goal, 2).heading,
              80 * da::kRadPerDeg, 1e-12);
  EXPECT_TRUE(da::within(e, {0.005, 1.01 * da::kRadPerDeg}));
  EXPECT_FALSE(da::within(e, {0.0049, 1.01 * da::kRadPerDeg}));
  da::test::expectInvalid([&] { da::poseError(goal, goal, -1); }, "poseError: symmetry");
}

TEST(EvaluatePoses, FinalErrorsTimesToGoalAndFailuresCountedApart) {
  std::vector<da::PoseTask> tasks(3);
  for (auto& t : tasks)
    t.goal = Pose2(0.1, 0.1, 0.0);
  // Task 0 arrives at its third sample and stays; task 1 ends 2 mm off; task 2 tipped.
  std::vector<da::TranslationOutcome> out = {
      pt::ranAlong({Pose2(0.0, 0.1, 0.5), Pose2(0.09, 0.1, 0.1),
                    Pose2(0.1, 0.1, 0.2 * da::kRadPerDeg),
                    Pose2(0.1005, 0.1, 90.1 * da::kRadPerDeg)}),
      pt::ranAlong({Pose2(0.0, 0.1, 0.0), Pose2(0.098, 0.1, 0.0)}),
      pt::ranAlong({Pose2(0.0, 0.1, 0.0), Pose2(0.1, 0.1, 0.0)})};
  out[2].status = da::RolloutStatus::kTipped;
  const da::PoseTolerance tol{0.001, 1 * da::kRadPerDeg};
  const da::PoseEvaluation e = da::evaluatePoses(out, tasks, 4, tol);
  EXPECT_EQ(e.tasks, 3);
  EXPECT_EQ(e.succeeded, 1);
  EXPECT_EQ(e.missed, (std::vector<std::size_t>{1, 2}));  // 2 mm off; tipped
  EXPECT_NEAR(e.successRate(), 1.0 / 3.0, 1e-15);
  EXPECT_EQ(e.position.count, 2);
  EXPECT_EQ(e.position.failed, 1);
  EXPECT_NEAR(e.position.mean, 0.5 * (0.0005 + 0.002), 1e-12);
  EXPECT_NEAR(e.perTaskHeading[0], 0.1 * da::kRadPerDeg, 1e-12);  // modulo 90 degrees
  EXPECT_TRUE(std::isnan(e.perTaskPosition[2]));                  // never averaged in
  EXPECT_NEAR(e.perTaskTimeToGoal[0], 0.10, 1e-12);
  EXPECT_TRUE(std::isnan(e.perTaskTimeToGoal[1]));  // never within 1 mm
  EXPECT_EQ(e.timeToGoal.count, 1);
  EXPECT_EQ(e.timeToGoal.failed, 2);
  EXPECT_EQ(e.statuses.at("ok"), 2);
  EXPECT_EQ(e.statuses.at("tipped"), 1);
  da::test::expectInvalid([&] { da::evaluatePoses(out, {}, 4, tol); },
                          "evaluatePoses: expected one task per outcome");
  da::TranslationOutcome notKept = out[0];
  notKept.headings.clear();
  da::test::expectInvalid([&] { da::poseErrorTrace(notKept, tasks[0].goal); },
                          "poseErrorTrace: expected a kept path");
}

TEST(PoseJobs, OpenLoopJobsStartAtTheStartPoseWithTheFieldOfTheTask) {
  std::vector<da::PoseTask> tasks(2);
  tasks[0].start = Pose2(0.05, 0.06, 1.0);
  tasks[1].start = Pose2(0.07, 0.08, -2.0);
  tasks[1].goal = Pose2(0.11, 0.12, 0.5);
  const auto jobs = da::translationJobs(tasks, [](const da::PoseTask& t) {
    return da::RadialAttractor(t.goal.position(), 2.0, 2.0);
  });
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[1].start, Vec2(0.07, 0.08));
  EXPECT_EQ(jobs[1].startYaw, -2.0);
  EXPECT_EQ(jobs[1].field->velocity(0, Vec2(0.11, 0.12)), Vec2::Zero());  // on its goal
  EXPECT_FALSE(jobs[1].feedback);
}

TEST(PoseJobs, TheLawMeasuresTheStartPoseAndThenEveryTickAndTheStartHeadingIsUsed) {
  std::vector<da::PoseTask> tasks(2);
  tasks[0].start = Pose2(0.05, 0.06, 1.0);
  tasks[1].start = Pose2(0.07, 0.08, -2.0);
  const auto jobs = da::poseJobs(tasks, [](const da::PoseTask&) { return pt::Law(); });
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[1].start, Vec2(0.07, 0.08));
  EXPECT_EQ(jobs[1].startYaw, -2.0);
  EXPECT_EQ(jobs[1].field->measurements, 1);
  EXPECT_EQ(jobs[1].field->last.yaw, -2.0);

  auto workers = pt::turningWorkers();
  const auto out = da::runTranslations(workers, jobs, {10, true});
  const Eigen::Quaterniond startYaw(Eigen::AngleAxisd(-2.0, da::Vec3::UnitZ()));
  EXPECT_LT(workers.engine(0).engine().start().orientation.angularDistance(startYaw), 1e-15);
  EXPECT_EQ(workers.controller(0).field().measurements, 1 + 9);  // start, then ticks 1..9
  EXPECT_NEAR(workers.controller(0).field().last.yaw, -2.0 + 0.1 * 0.45, 1e-12);
  ASSERT_EQ(out[1].headings.size(), 11u);
  ASSERT_EQ(out[1].times.size(), 11u);
  EXPECT_NEAR(out[1].headings[4], -2.0 + 0.1 * 0.2, 1e-12);
  EXPECT_NEAR(out[1].times[4], 0.2, 1e-12);
  EXPECT_NEAR(out[1].finalYaw, -2.0 + 0.1 * 0.5, 1e-12);
  EXPECT_TRUE(da::runTranslations(workers, jobs, {10, false})[0].headings.empty());
}

// A sensor that sees the object 1 mm to the side, nothing at t = 0.1 s, and is lost after
// t = 0.325 s.
struct SideSensor {
  std::optional<Pose2> step(double t, const Pose2& truth) {
    ++steps;
    if (std::abs(t - 0.1) < 1e-9) return std::nullopt;
    return Pose2(truth.x + 0.001, truth.y, truth.yaw);
  }
  std::optional<std::string> lostReason(double t) const {
    if (t > 0.325) return std::string("lost at ") + std::to_string(t);
    return std::nullopt;
  }
  int steps = 0;
};

TEST(SensedPoseJobs, TheLawMeasuresWhatTheSensorSeesAndALostSensorStopsTheRollout) {
  std::vector<da::PoseTask> tasks(1);
  tasks[0].start = Pose2(0.05, 0.06, 1.0);
  const auto jobs = da::sensedPoseJobs(
      tasks, [](const da::PoseTask&) { return pt::Law(); },
      [](const da::PoseTask&) { return SideSensor(); });
  EXPECT_EQ(jobs[0].field->measurements, 1);  // the known start
  EXPECT_EQ(jobs[0].field->last.x, 0.05);
  auto workers = pt::turningWorkers();
  const auto out = da::runTranslations(workers, jobs, {10, true});
  EXPECT_EQ(out[0].status, da::RolloutStatus::kStopped);
  EXPECT_EQ(out[0].statusName(), "stopped");
  EXPECT_NE(out[0].message.find("lost at 0.35"), std::string::npos) << out[0].message;
  // Ticks 1..6 fed (t = 0.05 .. 0.30), the one at t = 0.1 seen nothing: 1 + 5 measurements.
  EXPECT_EQ(workers.controller(0).field().measurements, 1 + 5);
  EXPECT_NEAR(workers.controller(0).field().last.x, 0.05 + 0.001, 1e-12);
}

TEST(TrackingJob, StartsAtThePathsFirstPoseMeasuredAtItsStartTime) {
  pt::Law law;
  law.path_ = std::make_shared<da::PosePath>(
      std::vector<Pose2>{Pose2(0.05, 0.05, 0.3), Pose2(0.10, 0.05, 0.3)},
      std::vector<double>{1.0, 6.0});
  const da::TranslationJob<pt::Law> job = da::trackingJob(law);
  EXPECT_EQ(job.start, Vec2(0.05, 0.05));
  EXPECT_EQ(job.startYaw, 0.3);
  EXPECT_EQ(job.field->lastTime, 1.0);
  pt::Law copy = *job.field;
  da::ObjectSample s;
  s.t = 2.5;
  job.feedback(s, copy);
  EXPECT_EQ(copy.lastTime, 2.5);
}

TEST(TrackingErrors, CrossAndAlongTrackAndHeadingFromTheSettlingTimeOn) {
  // A straight path along +x at 0.02 m/s; the object 1 mm to its left, 2 mm behind it and
  // turned by 0.5 degrees, except before 0.1 s, when it is far off.
  const da::PosePath path({Pose2(0, 0, 0), Pose2(0.1, 0, 0)}, {0.0, 5.0});
  std::vector<Pose2> poses;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.05 * k;
    poses.emplace_back(0.02 * t - 0.002, 0.001, 0.5 * da::kRadPerDeg);
    if (t < 0.1) poses.back() = Pose2(0.5, 0.5, 1.0);
  }
  const da::TrackingErrors e = da::trackingErrors(path, pt::ranAlong(poses), 0.1);
  EXPECT_EQ(e.samples, 39);
  EXPECT_NEAR(e.rmsCrossTrack, 0.001, 1e-12);
  EXPECT_NEAR(e.maxCrossTrack, 0.001, 1e-12);
  EXPECT_NEAR(e.rmsAlongTrack, 0.002, 1e-12);
  EXPECT_NEAR(e.rmsHeading, 0.5 * da::kRadPerDeg, 1e-12);
  // 90.5 degrees is 0.5 modulo a square's symmetry.
  for (auto& p : poses)
    p.yaw += 0.5 * da::kPi;
  EXPECT_NEAR(da::trackingErrors(path, pt::ranAlong(poses), 0.1, 4).rmsHeading,
              0.5 * da::kRadPerDeg, 1e-12);
  EXPECT_EQ(da::trackingErrors(path, pt::ranAlong(poses), 10.0).samples, 0);
}
