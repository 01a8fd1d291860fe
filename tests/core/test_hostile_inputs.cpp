// Hostile finite inputs (issue 25, D3): values that are finite but outside every physical
// range (positions at 1e308 m, times 1e300 s, time steps of 1e-320 s, counts near INT_MAX)
// must be refused with a named deltaarray::invalid_argument at the entry point, never turned
// into a NaN or an infinity that is passed along. Each repro of the issue is a case; the
// property cases feed every entry point a handful of extreme values and require either that
// error or a finite output.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/core/ranges.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/learning/nn/point_inverse.hpp>
#include <deltaarray/sim/camera.hpp>
#include <deltaarray/sim/faults.hpp>
#include <deltaarray/sim/rollout.hpp>
#include <deltaarray/tasks/pose_task.hpp>
#include <deltaarray/tasks/wall_sampling.hpp>

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace hostile_test {

namespace da = deltaarray;
using da::Pose2;
using da::Twist2;
using da::Vec2;
using da::Vec3;
using da::test::expectInvalid;

// Finite values far outside any physical range, and ordinary ones beside them.
const std::vector<double> kExtremes = {1e308, -1e308, 1e300, -1e200, 1e-320, -1e-320, 1e154};
const std::vector<double> kExtremeTimes = {1e308, -1e308, 1e300, 1e200, 3.3e7, -3.3e7};

// Runs @p f: it must throw deltaarray::invalid_argument (any other exception fails) or return
// a value for which @p finite holds. Returns whether it threw.
template <typename F, typename Finite>
bool throwsOrFinite(F&& f, Finite&& finite, const std::string& what) {
  try {
    const auto out = f();
    EXPECT_TRUE(finite(out)) << what << ": a finite input gave a non-finite output";
    return false;
  } catch (const da::invalid_argument& e) {
    EXPECT_FALSE(std::string(e.what()).empty()) << what;
    return true;
  }
}

bool finitePose(const Pose2& p) {
  return p.isFinite();
}
bool finiteTwist(const Twist2& t) {
  return t.isFinite();
}

// --- The repros of issue 25, D3 -----------------------------------------------------------

TEST(HostileInputs, PosePathRefusesTimesCloserThanTheTimeStep) {
  const Pose2 a(0.0, 0.0, 0.0), b(0.1, 0.0, 0.0);
  // Before: accepted, and twist(0) was (1e319, ...) = inf.
  expectInvalid(
      [&] {
        da::PosePath({a, b}, {0.0, 1e-320});
      },
      "PosePath: consecutive times must be at least 1e-09 s apart (core/ranges.hpp), "
      "got time 1 = 9.99989e-321 s after 0 s");
  // One time step and more is fine, and the twist is the finite rate.
  const da::PosePath p({a, b}, {0.0, da::kMinTimeStepS});
  EXPECT_TRUE(p.twist(0.0).isFinite());
  EXPECT_NEAR(p.twist(0.0).v.x(), 0.1 / da::kMinTimeStepS, 1e-6 * 0.1 / da::kMinTimeStepS);
}

TEST(HostileInputs, PosePathRefusesWaypointsOutsideThePositionRange) {
  // Before: accepted, and twist(0.5) was inf (1e308 - (-1e308) overflows).
  expectInvalid(
      [&] {
        da::PosePath({Pose2(-1e308, 0, 0), Pose2(1e308, 0, 0)}, {0.0, 1.0});
      },
      "PosePath: waypoint 0 must have x and y within +-1000 m (core/ranges.hpp), got "
      "(-1e+308, 0, 0)");
  expectInvalid(
      [&] {
        da::PosePath::fromSpeed({Pose2(0, 0, 0), Pose2(0, 1e308, 0)}, 0.1);
      },
      "PosePath::fromSpeed: waypoint 1 must have x and y within +-1000 m");
  expectInvalid(
      [&] {
        da::PosePath({Pose2(0, 0, 0), Pose2(1, 0, 0)}, {0.0, 1e300});
      },
      "PosePath: time 1 must be within +-3.2e+07 s (core/ranges.hpp), got 1e+300 s");
  // At the edges of the ranges the path is accepted and its twist finite.
  const da::PosePath edge({Pose2(-1e3, -1e3, 0), Pose2(1e3, 1e3, 1e300), Pose2(0, 0, 0)},
                          {-da::kMaxTimeS, -da::kMaxTimeS + 1.0, da::kMaxTimeS});
  EXPECT_TRUE(edge.twist(-da::kMaxTimeS).isFinite());
  EXPECT_TRUE(edge.pose(-da::kMaxTimeS + 0.5).isFinite());
  EXPECT_TRUE(edge.twist(0.0).isFinite());
}

TEST(HostileInputs, PoseFeedbackRefusesGoalAndPoseOutsideThePositionRange) {
  // Before: the goal was accepted and commandFor gave a NaN velocity (inf * 0).
  expectInvalid([] { da::PoseFeedback(Pose2(1e308, 0, 0), 0.05, 0.071); },
                "PoseFeedback: goal must have x and y within +-1000 m (the library's position "
                "range, core/ranges.hpp), got (1e+308, 0, 0)");
  const da::PoseFeedback f(Pose2(0.1, 0.1, 0.0), 0.05, 0.071);
  expectInvalid([&] { f.commandFor(Pose2(-1e308, 0, 0)); },
                "PoseFeedback::commandFor: measured pose must have x and y within +-1000 m");
  // A goal and a pose at opposite edges of the range give a command within the caps.
  const da::PoseFeedback edge(Pose2(1e3, 0, 0), 0.05, 0.071);
  const Twist2 c = edge.commandFor(Pose2(-1e3, 0, 0));
  EXPECT_TRUE(c.isFinite());
  EXPECT_NEAR(c.v.x(), edge.maxLinearSpeed(), 1e-12);
}

TEST(HostileInputs, PoseEstimatorRefusesMeasurementsOutsideTheTimeRange) {
  da::PoseEstimator e;
  da::PoseMeasurement m;
  m.pose = Pose2(0.1, 0.1, 0.0);
  e.update(m);
  m.captureTime = 1e200;
  m.arrivalTime = 1e200;
  // Before: accepted, and the state became NaN (dt^3 overflows in the covariance).
  expectInvalid([&] { e.update(m); },
                "PoseEstimator::update: measurement captureTime (s) must be within +-3.2e+07 s");
  EXPECT_TRUE(e.state().allFinite());
  EXPECT_TRUE(e.covariance().allFinite());
  // The longest gap the range allows keeps the state and its covariance finite.
  m.captureTime = da::kMaxTimeS;
  m.arrivalTime = da::kMaxTimeS;
  m.pose = Pose2(1e3, -1e3, 3.0);
  EXPECT_EQ(e.update(m), da::EstimatorUpdate::kUpdated);
  EXPECT_TRUE(e.state().allFinite());
  EXPECT_TRUE(e.covariance().allFinite());
  EXPECT_TRUE(e.estimate(da::kMaxTimeS).isFinite());
}

TEST(HostileInputs, LiftOverHeightStaysFinite) {
  da::FaultSet known(4);
  // Before: a stuck offset of 1e308 m and a floor of -1e308 m gave an infinite height.
  expectInvalid([&] { known.setStuck(1, Vec3(0, 0, 1e308)); },
                "DeltaFault::stuck: offset (m) must be within +-1000 m");
  known.setStuck(1, Vec3(0, 0, 1e3));
  expectInvalid([&] { da::liftOverHeight(known, -1e308, 0.0); },
                "liftOverHeight: floor (m) must be within +-1000 m");
  expectInvalid([&] { da::liftOverHeight(known, 0.0, 1e308); },
                "liftOverHeight: clearance (m) must be within +-1000 m");
  const double h = da::liftOverHeight(known, -1e3, 1e3);
  EXPECT_DOUBLE_EQ(h, 3e3);
}

TEST(HostileInputs, PointInverseModelRefusesOutcomesItCannotStandardise) {
  da::nn::PointInverseOptions o;
  o.hidden = {4};
  o.train.epochs = 2;
  o.teacher.epochs = 2;
  da::nn::PointInverseModel model(1, o);
  Eigen::MatrixXd contexts(1, 4), commands(1, 4), outcomes(1, 4);
  contexts << 0.0, 0.1, 0.2, 0.3;
  commands << 0.0, 0.1, 0.2, 0.3;
  outcomes << 1e200, -1e200, 1e200, -1e200;
  // Before: the outcomes' variance overflowed, and every command was NaN.
  expectInvalid([&] { model.fit(contexts, commands, outcomes); },
                "Standardizer::fit: feature 0 must have a finite mean and standard deviation, "
                "got mean 0 and stddev inf");
  // Trained on ordinary data, the model answers a goal far outside it with an error or a
  // finite command.
  outcomes << 0.0, 0.1, 0.2, 0.3;
  model.fit(contexts, commands, outcomes);
  for (double g : kExtremes) {
    for (bool distal : {true, false}) {
      throwsOrFinite(
          [&] {
            return model.command(Eigen::VectorXd::Constant(1, 0.1), Eigen::VectorXd::Constant(1, g),
                                 distal);
          },
          [](const Eigen::VectorXd& u) { return u.allFinite(); }, "PointInverseModel::command");
    }
  }
}

TEST(HostileInputs, ProbedFieldRefusesTimesOutsideTheTimeRange) {
  auto f = da::probed(da::UniformField(), {});
  // Before: 1e300 / 0.5 was cast to std::int64_t (undefined behaviour, UBSan probe.hpp:105).
  expectInvalid([&] { f.setTime(1e300); },
                "ProbedField::setTime: time t (s) must be within +-3.2e+07 s (about a year: the "
                "library's time range, core/ranges.hpp), got 1e+300");
  EXPECT_EQ(f.time(), 0.0);  // the draw is kept
  f.setTime(da::kMaxTimeS);
  EXPECT_EQ(f.draw(), static_cast<std::int64_t>(2.0 * da::kMaxTimeS));
  // The shortest interval keeps the draw of any time within the range inside 64 bits.
  da::ProbeOptions o;
  o.interval = 1e-320;
  expectInvalid([&] { da::probed(da::UniformField(), o); },
                "ProbedField: probe interval must be >= 1e-09 s");
  o.interval = da::kMinTimeStepS;
  auto g = da::probed(da::UniformField(), o);
  g.setTime(-da::kMaxTimeS);
  EXPECT_TRUE(g.offset(3).allFinite());
}

TEST(HostileInputs, RandomFaultsCountsDoNotOverflow) {
  // Before: INT_MAX / 2 + INT_MAX / 2 + 3 overflowed an int (UBSan faults.hpp:224) to a
  // negative total that passed the check, and the draw read past the 64-entry pool.
  expectInvalid(
      [] {
        da::randomFaults(64, da::FaultCounts{INT_MAX / 2, INT_MAX / 2, 3}, 1);
      },
      "randomFaults: 2147483649 faults need as many distinct deltas, but only 64 deltas "
      "are given");
  expectInvalid(
      [] {
        da::randomFaults(64, da::FaultCounts{INT_MAX, INT_MAX, INT_MAX}, 1);
      },
      "6442450941 faults");
  const da::FaultSet s = da::randomFaults(64, da::FaultCounts{30, 30, 4}, 1);
  EXPECT_EQ(s.count(), 64);
}

// --- Property: every entry point refuses or stays finite ----------------------------------

TEST(HostileInputs, PoseEntryPointsRefuseOrStayFinite) {
  const da::PosePath path({Pose2(0, 0, 0), Pose2(0.1, 0.05, 1.0)}, {0.0, 2.0});
  const da::PoseFeedback feedback(Pose2(0.1, 0.1, 0.0), 0.05, 0.071);
  const da::PositionFeedback position(Vec2(0.1, 0.1), 3.0, 0.05);
  const da::PathTracker tracker(path, 0.05, 0.071);
  for (double v : kExtremes) {
    const std::vector<Pose2> poses = {Pose2(v, 0, 0), Pose2(0, v, 0), Pose2(0, 0, v),
                                      Pose2(v, -v, v)};
    for (const Pose2& p : poses) {
      int refused = 0;
      refused += throwsOrFinite([&] { return feedback.commandFor(p); }, finiteTwist,
                                "PoseFeedback::commandFor");
      refused +=
          throwsOrFinite([&] { return feedback.commandFor(Pose2(), Twist2(p.position(), p.yaw)); },
                         finiteTwist, "PoseFeedback::commandFor feed-forward");
      refused += throwsOrFinite(
          [&] {
            da::PoseFeedback g = feedback;
            g.setGoal(p);
            return g.commandFor(Pose2(0.05, 0.05, 0.1));
          },
          finiteTwist, "PoseFeedback::setGoal");
      refused += throwsOrFinite([&] { return position.commandFor(p.position()); },
                                [](const Vec2& u) { return u.allFinite(); },
                                "PositionFeedback::commandFor");
      refused += throwsOrFinite([&] { return tracker.commandFor(1.0, p); }, finiteTwist,
                                "PathTracker::commandFor");
      refused += throwsOrFinite(
          [&] {
            return da::PosePath({Pose2(), p}, {0.0, 1.0}).twist(0.5);
          },
          finiteTwist, "PosePath::twist");
      refused += throwsOrFinite(
          [&] {
            da::PoseEstimator e;
            da::PoseMeasurement m;
            m.pose = Pose2(0.1, 0.1, 0.0);
            e.update(m);
            m.captureTime = m.arrivalTime = 0.1;
            m.pose = p;
            e.update(m);
            return e.estimate(0.2);
          },
          finitePose, "PoseEstimator::update pose");
      (void)refused;
    }
  }
}

TEST(HostileInputs, TimeEntryPointsRefuseOrStayFinite) {
  const da::PosePath path({Pose2(0, 0, 0), Pose2(0.1, 0.05, 1.0)}, {0.0, 2.0});
  const da::PathTracker tracker(path, 0.05, 0.071);
  for (double t : kExtremeTimes) {
    throwsOrFinite([&] { return tracker.commandFor(t, Pose2(0.05, 0, 0)); }, finiteTwist,
                   "PathTracker::commandFor");
    throwsOrFinite(
        [&] {
          return da::PosePath({Pose2(), Pose2(0.1, 0, 0)}, {0.0, t}).twist(0.0);
        },
        finiteTwist, "PosePath times");
    throwsOrFinite(
        [&] {
          return da::PosePath::fromSpeed({Pose2(), Pose2(0.1, 0, 0)}, 0.1, 0.0, t).twist(t);
        },
        finiteTwist, "PosePath::fromSpeed startTime");
    throwsOrFinite(
        [&] {
          da::PoseEstimator e(da::PoseEstimatorOptions{}, 0.0);
          da::PoseMeasurement m;
          m.pose = Pose2(0.1, 0.1, 0.0);
          e.update(m);
          m.captureTime = m.arrivalTime = std::abs(t);
          e.update(m);
          return e.estimate(std::abs(t));
        },
        finitePose, "PoseEstimator::update time");
    throwsOrFinite(
        [&] {
          auto f = da::probed(da::UniformField(), {});
          f.setTime(t);
          return f.velocity(0, Vec2(0.1, 0.1));
        },
        [](const Vec2& u) { return u.allFinite(); }, "ProbedField::setTime");
    throwsOrFinite(
        [&] {
          da::SimulatedCamera camera(da::CameraOptions{});
          camera.observe(0.0, Pose2(0.1, 0.1, 0.0));
          camera.observe(std::abs(t), Pose2(0.1, 0.1, 0.0));
          return 0.0;
        },
        [](double) { return true; }, "SimulatedCamera::observe");
  }
}

TEST(HostileInputs, RolloutRequestRefusesAStartOutsideThePhysicalRanges) {
  da::RolloutRequest rq;
  rq.start.position = Vec2(0.1, 0.1);
  EXPECT_NO_THROW(rq.validate());
  rq.start.velocity = Vec3(1e5, 0, 0);
  expectInvalid([&] { rq.validate(); },
                "RolloutRequest: start speed |start.velocity| must be within [0, 10] m/s (the "
                "library's speed range, core/ranges.hpp), got 100000");
  rq.start.velocity = Vec3(1e200, 1e200, 0);  // |v| by hypot: no overflow to infinity first
  expectInvalid([&] { rq.validate(); }, "got 1.41421e+200");
  rq.start.velocity = Vec3(3, 4, 0);
  EXPECT_NO_THROW(rq.validate());
  rq.start.position = Vec2(1e308, 0);
  expectInvalid([&] { rq.validate(); },
                "RolloutRequest: start.position (m) must be within +-1000 m");
}

TEST(HostileInputs, FieldAndTaskPositionsAreCheckedTheSameWay) {
  // A twist field about a centre at 1e308 m gives omega x (p - c) = inf at every delta.
  expectInvalid([] { da::TwistField::rotation(Vec2(1e308, 0), 1.0); },
                "TwistField::rotation: center (m) must be within +-1000 m");
  da::TwistField f(Vec2::Zero(), 1.0, Vec2(1e3, -1e3));
  expectInvalid([&] { f.setCenter(Vec2(0, -1e200)); },
                "TwistField::setCenter: center (m) must be within +-1000 m");
  EXPECT_TRUE(f.velocity(0, Vec2(-1e3, 1e3)).allFinite());
  da::ObjectTrajectory trajectory;
  trajectory.push_back(da::ObjectSample{});
  expectInvalid(
      [&] {
        da::poseOutcome(trajectory, Pose2(1e308, 0, 0), {0.01, 0.1});
      },
      "poseOutcome: goal must have x and y within +-1000 m");
  const da::HexGrid<4, 4> grid(0.0375);
  expectInvalid([&] { da::stopWall(grid, Vec2(0.05, 0.05), Vec2(1e300, 0.05), 0.02, 0.05); },
                "stopWall: goal (m) must be within +-1000 m");
}

}  // namespace hostile_test
