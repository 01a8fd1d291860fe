// The control module's closed loops over many ticks, compiled at -O1 under the sanitizers
// (deltaarray_sanitizer_optimize) while the rest of test_control is compiled at -O0: at -O0
// these four cases were 94 % of that program's run (78.8 CPU s under ASan+UBSan), and at -O1
// the whole program cost 110-120 CPU s to compile. Pose feedback driving a simulated object
// from many starts and its speed budget (test_pose_feedback.cpp's other cases), the anomaly
// monitor on a kinematic world (test_anomaly_score.cpp's other cases).
#include <deltaarray/control/anomaly_score.hpp>
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pose_feedback_support.hpp"
#include "test_support.hpp"

namespace da = deltaarray;
using da::Pose2;

TEST(PoseFeedback, DrivesASimulatedObjectToTheGoalFromManyStarts) {
  const Pose2 goal(0.15, 0.13, 0.7);
  const double maxSpeed = 0.05, radius = 0.07;
  const std::vector<double> turns = {-da::kPi, -da::kPi + 0.01, -2.0,   -0.5, 0.0, 0.5,
                                     2.0,      da::kPi - 0.01,  da::kPi};
  for (int n : {1, 4}) {
    da::PoseFeedbackOptions options;
    options.symmetry = n;
    const da::PoseFeedback law(goal, maxSpeed, radius, options);
    int runs = 0;
    for (int k = 0; k < 6; ++k)
      for (double turn : turns) {
        const double phi = da::kTwoPi * k / 6, dist = 0.02 + 0.015 * k;
        const Pose2 start(goal.x + dist * std::cos(phi), goal.y + dist * std::sin(phi),
                          goal.yaw + turn);
        const auto run = pose_feedback_test::simulate(law, start, 20.0);
        SCOPED_TRACE(::testing::Message() << "n " << n << ", start " << start);
        EXPECT_NEAR(run.final.x, goal.x, 1e-6);
        EXPECT_NEAR(run.final.y, goal.y, 1e-6);
        // It took the shortest turn to an equivalent heading (a tie, turn = +-pi / n, may go
        // either way), and ended on it.
        const double expected = pose_feedback_test::shortestTurn(start.yaw, goal.yaw, n);
        EXPECT_NEAR(std::abs(run.final.yaw - start.yaw), std::abs(expected), 1e-6);
        EXPECT_NEAR(law.headingError(run.final.yaw), 0.0, 1e-6);
        // The budget held on every tick, over the footprint and over the whole array.
        EXPECT_LE(run.worstDeltaSpeed, maxSpeed * (1 + 1e-12));
        EXPECT_LE(run.worstFootprintSpeed, maxSpeed * (1 + 1e-12));
        ++runs;
      }
    EXPECT_EQ(runs, 54);
  }
}

TEST(PoseFeedback, TheBudgetHoldsForEveryShareAndIsUsed) {
  const pose_feedback_test::Grid grid;
  da::Rng rng(12);
  for (double share : {0.1, 0.5, 0.9}) {
    da::PoseFeedbackOptions options;
    options.rotationShare = share;
    options.positionGain = 20.0;
    options.headingGain = 20.0;
    da::PoseFeedback f(Pose2(0.15, 0.13, 0.0), 0.04, 0.06, options);
    double largest = 0.0;
    for (int k = 0; k < 300; ++k) {
      f.measure(Pose2(rng.uniform(-0.1, 0.4), rng.uniform(-0.1, 0.4), rng.uniform(-4.0, 4.0)));
      const double speed = std::max(pose_feedback_test::largestDeltaSpeed(f, grid),
                                    pose_feedback_test::largestFootprintSpeed(f));
      EXPECT_LE(speed, 0.04 * (1 + 1e-12));
      largest = std::max(largest, speed);
      EXPECT_LE(f.command().maxSpeedWithin(0.06), 0.04 * (1 + 1e-12));
    }
    EXPECT_GT(largest, 0.039);  // not a loose bound: both caps together reach it
  }
}

namespace anomaly_score_test {

using da::Twist2;
using da::Vec2;
using Grid = da::HexGrid<8, 8>;
using Rows = Eigen::Matrix<double, Eigen::Dynamic, 2>;
constexpr int kN = Grid::kSize;

using Probed = da::ProbedField<da::UniformField>;
using ProbedController = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Probed>;

// A kinematic world for the monitor: each tick the plate moves with the fit of what its live
// deltas in contact were commanded (the model, dead deltas absent), and the monitor is fed
// either the true poses or a PoseEstimator that receives them one tick late.
struct World {
  ProbedController controller{
      Grid{}, da::TwoPhase{}, da::Ellipse({0.008, 0.004, 0.5}),
      da::probed(da::UniformField(Vec2(0.008, 0.002)), {0.01, 0.5, da::test::kInf, 11})};
  da::ObjectSpec plate = da::ObjectSpec::cuboid(0.11, 0.11, 0.01, 0.1);
  std::vector<int> dead;
  da::Pose2 start;
  World() {
    controller.setActivation(da::FootprintActivation(plate));
    start = da::Pose2(controller.grid().bounds().center() - Vec2(0.03, 0.01), 0.1);
    for (int i = 0; i < kN && dead.size() < 3; ++i)
      if ((controller.grid().center(i) - start.position()).norm() < 0.8 * Grid{}.spacing())
        dead.push_back(i);
  }

  // Runs @p ticks ticks, calling @p feed(field, t, pose, twist) after each.
  template <typename Feed>
  void run(int ticks, Feed&& feed) {
    da::ContactCommandRecorder<ProbedController> world(controller, plate);
    Probed field = controller.field();
    da::Pose2 pose = start;
    world.start(0.0, pose);
    for (int k = 1; k <= ticks; ++k) {
      const double t = 0.05 * k;
      world.record(field, t, pose);
      Eigen::VectorXd live = world.weights();
      for (int i : dead)
        live(i) = 0.0;
      Rows u = world.commanded();
      // The live fit about the plate's centre (the test's respond() uses delta centres;
      // here the contact points).
      Eigen::VectorXd n(kN);
      da::loadShares(pose.position(), world.points(), live, n);
      Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
      Eigen::Vector3d h = Eigen::Vector3d::Zero();
      const double L = Grid{}.spacing();
      for (int i = 0; i < kN; ++i) {
        if (live(i) == 0.0) continue;
        const Vec2 r = world.points().row(i).transpose() - pose.position();
        const Eigen::Vector3d jx(1.0, 0.0, -r.y() / L), jy(0.0, 1.0, r.x() / L);
        G += live(i) * n(i) * (jx * jx.transpose() + jy * jy.transpose());
        h += live(i) * n(i) * (u(i, 0) * jx + u(i, 1) * jy);
      }
      const Eigen::Vector3d z = G.ldlt().solve(h);
      const Twist2 twist(Vec2(z(0), z(1)), z(2) / L);
      pose = da::Pose2(pose.position() + 0.05 * twist.v, pose.yaw + 0.05 * twist.omega);
      feed(field, t, pose, twist);
      world.observeObject(t, pose);
      world.clear();
      field.setTime(t);
    }
  }

  std::vector<int> top3(const da::DeltaAnomalyScore<Grid>& score) const {
    std::vector<int> top = score.ranking();
    top.resize(std::min<std::size_t>(top.size(), 3));
    std::sort(top.begin(), top.end());
    return top;
  }
};

TEST(AnomalyMonitor, RanksTheDeadDeltasFirstFromPosesAndFromALateEstimator) {
  World w;
  ASSERT_EQ(w.dead.size(), 3u);
  for (int window : {1, 5}) {
    da::AnomalyMonitorOptions o;
    o.window = window;
    da::AnomalyMonitor<ProbedController> perfect(w.controller, w.plate, o),
        late(w.controller, w.plate, o);
    perfect.start(0.0, w.start);
    late.start(0.0, w.start);
    da::PoseEstimatorOptions eo;
    eo.accelerationDensity = 1.0;  // a filter that follows the (noise-free) frames closely
    eo.angularAccelerationDensity = 10.0;
    eo.positionNoise = 1e-6;
    eo.headingNoise = 1e-5;
    da::PoseEstimator estimator(eo);
    da::Pose2 last = w.start;
    double lastTime = 0.0;
    int maxPending = 0;
    w.run(200, [&](const Probed& f, double t, const da::Pose2& pose, const Twist2& twist) {
      perfect.tick(f, t, pose, pose, twist);
      estimator.update({lastTime, t, last, 0});  // the previous tick's frame arrives now
      late.tick(f, t, pose, estimator);
      maxPending = std::max(maxPending, late.pending());
      last = pose;
      lastTime = t;
    });
    EXPECT_EQ(w.top3(perfect.score()), w.dead) << "window " << window;
    EXPECT_EQ(w.top3(late.score()), w.dead) << "window " << window;
    EXPECT_EQ(maxPending, 1);  // a window waits for one late frame
    EXPECT_EQ(late.dropped(), 0);
    EXPECT_EQ(perfect.score().observations(), 200 / window);
    EXPECT_EQ(late.score().observations(), 200 / window - 1);  // the last one still waits
  }
}

TEST(AnomalyMonitor, VelocityModeAndDroppedWindowsAndBadOptions) {
  World w;
  da::AnomalyMonitorOptions o;
  o.velocity = true;
  da::AnomalyMonitor<ProbedController> byVelocity(w.controller, w.plate, o);
  byVelocity.start(0.0, w.start);
  // A stream that never delivers: with maxPending 2 the oldest windows give way, and nothing
  // is observed.
  o = {};
  o.maxPending = 2;
  da::AnomalyMonitor<ProbedController> starved(w.controller, w.plate, o);
  starved.start(0.0, w.start);
  const da::PoseEstimator silent;
  w.run(100, [&](const Probed& f, double t, const da::Pose2& pose, const Twist2& twist) {
    byVelocity.tick(f, t, pose, pose, twist);
    starved.tick(f, t, pose, silent);
  });
  EXPECT_EQ(w.top3(byVelocity.score()), w.dead);
  EXPECT_EQ(byVelocity.score().observations(), 100);
  EXPECT_EQ(starved.pending(), 2);
  EXPECT_EQ(starved.dropped(), 98);
  EXPECT_EQ(starved.score().observations(), 0);
  using da::test::expectInvalid;
  o = {};
  o.window = 0;
  expectInvalid([&] { da::AnomalyMonitor<ProbedController> m(w.controller, w.plate, o); },
                "AnomalyMonitor: window must be >= 1 tick, got 0");
  o = {};
  o.maxPending = 0;
  expectInvalid([&] { da::AnomalyMonitor<ProbedController> m(w.controller, w.plate, o); },
                "AnomalyMonitor: maxPending must be >= 1, got 0");
  o = {};
  o.score.ridge = da::test::kNaN;
  expectInvalid([&] { da::AnomalyMonitor<ProbedController> m(w.controller, w.plate, o); },
                "AnomalyMonitor: options.ridge must be finite and > 0, got nan");
}

}  // namespace anomaly_score_test
