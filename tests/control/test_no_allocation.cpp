// The control tick is a hot path: it must not touch the heap. This program is built with
// Eigen's allocation guard live in every build type (tests/common/eigen_no_malloc.hpp:
// an Eigen allocation while set_is_malloc_allowed(false) throws), and a global operator new
// counts every other allocation.
#include <deltaarray/control/anomaly_score.hpp>
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/faults.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "counting_new.hpp"

using deltaarray::test::gNews;

namespace da = deltaarray;

namespace {
template <typename Controller>
void expectTickDoesNotAllocate(const Controller& c) {
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  c.setpoints(0.0, p, v);  // warm-up: any lazy static initialisation happens here
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 100; ++k) {
    c.setpoints(0.01 * k, p);
    c.setpoints(0.01 * k, p, v);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
}
}  // namespace

TEST(NoAllocation, AttractorTickOnHexAndSquare) {
  expectTickDoesNotAllocate(
      da::ArrayController<da::HexGrid<8, 8>, da::TwoPhase, da::Ellipse, da::RadialAttractor>(
          da::HexGrid<8, 8>{}, da::TwoPhase{}, da::Ellipse{},
          da::RadialAttractor(da::Vec2(0.1, 0.1))));
  expectTickDoesNotAllocate(
      da::ArrayController<da::SquareGrid<8, 8>, da::FourPhase, da::Ellipse, da::UniformField>(
          da::SquareGrid<8, 8>{}, da::FourPhase{}, da::Ellipse{}, da::UniformField{}));
}

TEST(NoAllocation, GaussianProfileTableAndWallsTick) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  auto table = da::GridTableField<Grid>::sample(grid, da::RadialAttractor(da::Vec2(0.1, 0.1)));
  da::WallMask mask(Grid::kSize);
  mask.raise(3);
  expectTickDoesNotAllocate(da::ArrayController<Grid, da::ThreePhase, da::GaussianZTrajectory<10>,
                                                da::WithWalls<da::GridTableField<Grid>>>(
      grid, da::ThreePhase{}, da::GaussianZTrajectory<10>::fromEllipse(da::Ellipse{}),
      da::withWalls(table, mask)));
}

TEST(NoAllocation, TwistAndPoseFeedbackTicks) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  expectTickDoesNotAllocate(da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::TwistField>(
      grid, da::TwoPhase{}, da::Ellipse{}, da::TwistField::rotation(da::Vec2(0.1, 0.1), 0.5)));
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PoseFeedback> pose(
      grid, da::TwoPhase{}, da::Ellipse{}, da::PoseFeedback(da::Pose2(0.15, 0.13, 1.0), 0.1, 0.07));
  pose.field().measure(da::Pose2(0.1, 0.1, -2.0));
  expectTickDoesNotAllocate(pose);
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PathTracker> tracker(
      grid, da::TwoPhase{}, da::Ellipse{},
      da::PathTracker(
          da::PosePath::fromSpeed(
              {da::Pose2(0.1, 0.1, 0.0), da::Pose2(0.2, 0.1, 1.0), da::Pose2(0.2, 0.2, 2.0)}, 0.02),
          0.1, 0.07));
  tracker.field().measure(1.0, da::Pose2(0.1, 0.1, 0.0));
  expectTickDoesNotAllocate(tracker);
}

TEST(NoAllocation, MeasurementsAndFieldSamplesOfTheClosedLoopLaws) {
  // The calls a control loop makes every tick: measure the object, sample the field.
  da::PoseFeedback feedback(da::Pose2(0.15, 0.13, 1.0), 0.1, 0.07);
  const da::PosePath path(
      {da::Pose2(0.1, 0.1, 3.0), da::Pose2(0.2, 0.1, -3.0), da::Pose2(0.2, 0.2, 0.0)},
      {0.0, 2.0, 5.0});
  da::PathTracker tracker(path, 0.1, 0.07);
  const da::TwistField twist(da::Vec2(0.01, 0.0), 0.3, da::Vec2(0.1, 0.1));
  feedback.measure(da::Pose2(0.0, 0.0, 0.0));  // warm-up
  tracker.measure(0.0, da::Pose2(0.0, 0.0, 0.0));
  double sink = 0.0;
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 200; ++k) {
    const da::Pose2 measured(0.1 + 0.001 * k, 0.1, -3.0 + 0.03 * k);
    const da::Vec2 p(0.0375 * (k % 8), 0.0325 * (k / 8 % 8));
    feedback.measure(measured);
    feedback.measure(measured, da::Twist2(da::Vec2(0.01, 0.0), 0.1));
    tracker.measure(0.03 * k, measured);
    sink += feedback.velocity(k, p).x() + tracker.velocity(k, p).y() + twist.velocity(k, p).x();
    sink += feedback.commandFor(measured).omega + tracker.commandFor(0.03 * k, measured).omega;
    sink += path.pose(0.03 * k).yaw + path.twist(0.03 * k).omega;
    sink += da::between(measured, path.pose(0.02 * k)).x;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NoAllocation, TheAveragedHoldJudgesWithoutAllocating) {
  // PoseHoldOptions::average (a camera's noisy estimates of a held part): every branch of the
  // hold, the mean filling and full, released and held again.
  const da::Pose2 goal(0.15, 0.13, 1.0);
  const da::PoseControlSettings settings = da::cameraPoseControl(4);
  da::PoseFeedback law(goal, settings.maxSpeed, 0.07, settings.law);
  law.measure(goal);  // warm-up
  int held = 0, released = 0;
  bool was = law.holding();
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 400; ++k) {
    const double off = (k / 60) % 2 ? 0.002 : 0.0;  // off the goal, then back, in turns
    const double noise = k % 2 ? 0.0002 : -0.0002;
    law.measure(da::Pose2(goal.x + off + noise, goal.y, goal.yaw - noise));
    held += law.holding() ? 1 : 0;
    released += was && !law.holding() ? 1 : 0;
    was = law.holding();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
  EXPECT_GT(held, 0);
  EXPECT_GT(released, 1);
}

TEST(NoAllocation, BatchedTickPathsOnPartialBlocks) {
  // The batched tick's paths (issue 16): blocks with a partial tail (12 x 12 = 2 blocks + 16;
  // 5 x 7 = 35), strokes limited by the workspace with clamps in z (a 5 cm, 2 cm-lift ellipse
  // in a 3.75 cm cell), a per-point field inside a batched sum, a table with a zero entry,
  // walls and faults.
  using Grid = da::SquareGrid<12, 12>;
  const Grid grid;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::TwistField> reach(
      grid, da::TwoPhase{}, da::Ellipse({0.05, 0.02, 0.4}),
      da::TwistField(da::Vec2(0.02, -0.01), 1.5, grid.bounds().center()));
  expectTickDoesNotAllocate(reach);
  da::PoseFeedback pose(da::Pose2(0.15, 0.13, 1.0), 0.1, 0.07);
  pose.measure(da::Pose2(0.1, 0.1, -2.0));
  expectTickDoesNotAllocate(
      da::ArrayController<da::HexGrid<5, 7>, da::ThreePhase, da::Ellipse,
                          da::SumField<da::RadialAttractor, da::PoseFeedback>>(
          da::HexGrid<5, 7>{}, da::ThreePhase{}, da::Ellipse{},
          da::sum(da::RadialAttractor(da::Vec2(0.1, 0.1)), pose)));
  auto table = da::GridTableField<Grid>::sample(grid, da::RadialAttractor(da::Vec2(0.1, 0.1)));
  table.set(5, da::Vec2::Zero());
  da::WallMask mask(Grid::kSize);
  mask.raise(7, da::Vec2(0.05, 0.0));  // clamped
  da::ArrayController<Grid, da::FourPhase, da::GaussianZTrajectory<10>,
                      da::WithWalls<da::GridTableField<Grid>>>
      walled(grid, da::FourPhase{}, da::GaussianZTrajectory<10>::fromEllipse(da::Ellipse{}),
             da::withWalls(table, mask));
  da::FaultSet faults(Grid::kSize);
  faults.set(3, da::DeltaFault::dead());
  walled.setFaultMask(faults);
  expectTickDoesNotAllocate(walled);
  // The batched field and clamp calls on their own.
  Eigen::ArrayX2d points = Eigen::ArrayX2d::Random(100, 2), v(100, 2);
  Eigen::ArrayX3d p = 0.1 * Eigen::ArrayX3d::Random(100, 3);
  da::FlagArray moved(100);
  const da::CellPrismWorkspace<Grid> ws(grid, -0.01, 0.01);
  const auto field = da::scaled(da::sum(da::TwistField(da::Vec2(0.01, 0.0), 0.3), pose), 2.0);
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  da::fieldVelocities(field, 0, points, v);
  EXPECT_GT(da::workspaceClamp(ws, 0, p, moved), 0);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
}

TEST(NoAllocation, TheGuardsThemselvesWork) {
  // If either guard were not in effect, the tests above would prove nothing.
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_THROW(
      {
        Eigen::MatrixXd m(20, 20);
        m.setZero();
      },
      std::logic_error);
  Eigen::internal::set_is_malloc_allowed(true);
  const long before = gNews.load();
  std::string s(200, 'x');  // heap-allocated (beyond any small-string buffer)
  EXPECT_EQ(s.size(), 200u);
  EXPECT_GE(gNews.load(), before + 1);
}

TEST(NoAllocation, FootprintActivatedTickAndObservation) {
  using Grid = da::HexGrid<8, 8>;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> c(
      Grid{}, da::TwoPhase{}, da::Ellipse{}, da::RadialAttractor(da::Vec2(0.1, 0.1)));
  c.setActivation(da::FootprintActivation(da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1)));
  const da::Vec2 start = c.grid().bounds().center();
  c.observeObject(0.0, start, 0.0, true);
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  c.setpoints(0.0, p, v);
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 1; k < 100; ++k) {
    c.observeObject(0.05 * k, start + da::Vec2(0.0005 * k, 0.0), 0.01 * k);
    c.setpoints(0.05 * k + 0.01, p);
    c.setpoints(0.05 * k + 0.02, p, v);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
}

TEST(NoAllocation, FaultMaskedTick) {
  // Known-faulty deltas are parked inside the same tick: no allocation, with or without walls
  // and footprint activation.
  using Grid = da::HexGrid<8, 8>;
  const da::FaultSet known = da::randomFaults(Grid::kSize, {3, 1, 2}, 11);
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> c(
      Grid{}, da::TwoPhase{}, da::Ellipse{}, da::RadialAttractor(da::Vec2(0.1, 0.1)));
  c.setFaultMask(known);
  expectTickDoesNotAllocate(c);
  da::WallMask mask(Grid::kSize);
  mask.raise(known.faultyDeltas().front());
  mask.raise(known.faultyDeltas().front() == 3 ? 4 : 3);
  da::ArrayController<Grid, da::ThreePhase, da::Ellipse, da::WithWalls<da::UniformField>> walls(
      Grid{}, da::ThreePhase{}, da::Ellipse{}, da::withWalls(da::UniformField{}, mask));
  walls.setFaultMask(known);
  walls.setActivation(da::FootprintActivation(da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1)));
  walls.observeObject(0.0, walls.grid().bounds().center(), 0.0, true);
  expectTickDoesNotAllocate(walls);
  da::PointMatrix p = c.makeSetpointMatrix();
  EXPECT_EQ(c.setpoints(0.3, p).faulty, 6);
  EXPECT_EQ(walls.setpoints(0.3, p).faulty, 6);
}

TEST(NoAllocation, AnomalyScoreRecorderAndMonitor) {
  // The calls a fault detector makes every tick (record the commands, mirror the
  // observation, feed the score, or let a monitor do it all) and the solve behind its results.
  using Grid = da::HexGrid<8, 8>;
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PoseFeedback>;
  const Grid grid;
  Controller c(grid, da::TwoPhase{}, da::Ellipse({0.008, 0.004, 0.5}),
               da::PoseFeedback(da::Pose2(0.15, 0.13, 1.0), 0.08, 0.07));
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.11, 0.11, 0.01, 0.1);
  c.setActivation(da::FootprintActivation(plate));
  da::ContactCommandRecorder<Controller> recorder(c, plate);
  da::DeltaAnomalyScore<Grid> score(grid);
  da::AnomalyMonitorOptions windows;
  windows.window = 5;
  da::AnomalyMonitor<Controller> perfect(c, plate), late(c, plate, windows);
  da::PoseEstimator estimator;
  da::PoseFeedback law = c.field();
  da::Pose2 pose(grid.bounds().center(), 0.2);
  recorder.start(0.0, pose);
  perfect.start(0.0, pose);
  late.start(0.0, pose);
  estimator.update({0.0, 0.0, pose, 0});
  law.measure(pose);
  recorder.record(law, 0.05, pose);  // warm-up
  score.observe(pose.position(), da::Twist2(da::Vec2(0.01, 0.0), 0.1), recorder.points(),
                recorder.commanded(), recorder.weights());
  (void)score.scores();
  double sink = 0.0;
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 2; k < 60; ++k) {
    const double t = 0.05 * k;
    recorder.record(law, t, pose);
    recorder.observeObject(t, pose);
    pose = da::Pose2(pose.x + 0.0004, pose.y, pose.yaw + 0.002);
    law.measure(pose);
    score.observe(pose.position(), da::Twist2(da::Vec2(0.008, 0.001 * (k % 3)), 0.04),
                  recorder.points(), recorder.commanded(), recorder.weights());
    recorder.clear();
    perfect.tick(law, t, pose, pose, da::Twist2(da::Vec2(0.008, 0.0), 0.04));
    estimator.update({t - 0.05, t, pose, k});
    late.tick(law, t, pose, estimator);
    if (k % 10 == 0) sink += score.scores().sum() + score.effectiveness().sum() + score.drag().x();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GT(score.observedCount(), 5);
  EXPECT_GT(perfect.score().observations(), 50);
  EXPECT_GT(late.score().observations(), 8);
}

TEST(NoAllocation, HoldingPoseFeedbackTicks) {
  // The hold of a reached goal (issue 25): the law's decision in measure(), the controller's
  // in observeObject(), and the held and blending ticks, with and without footprint activation.
  using Grid = da::HexGrid<8, 8>;
  const da::Pose2 goal(0.15, 0.13, 1.0);
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PoseFeedback> c(
      Grid{}, da::TwoPhase{}, da::Ellipse{}, da::PoseFeedback(goal, 0.08, 0.07));
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PoseFeedback> footprint = c;
  footprint.setActivation(da::FootprintActivation(da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1)));
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  for (auto* ctrl : {&c, &footprint}) {
    ctrl->observeObject(0.0, goal.position(), goal.yaw, true);
    ctrl->setpoints(0.0, p, v);
    const long before = gNews.load();
    Eigen::internal::set_is_malloc_allowed(false);
    for (int k = 1; k < 100; ++k) {
      // In and out of the hold every 20 ticks: the goal, then 2 mm away from it.
      const double dx = (k / 20) % 2 == 0 ? 0.0 : 0.002;
      const double t = 0.05 * k;
      ctrl->observeObject(t, goal.position() + da::Vec2(dx, 0.0), goal.yaw);
      ctrl->field().measure(da::Pose2(goal.x + dx, goal.y, goal.yaw));
      ctrl->setpoints(t + 0.01, p);
      ctrl->setpoints(t + 0.02, p, v);
    }
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(gNews.load(), before);
  }
}

TEST(NoAllocation, ThreePartTicksObservationsAndHolds) {
  // Several parts (issue 28): the owners' observation, each part's law and hold, and the ticks
  // with deltas changing hands, with capacity fixed when the controller took the activation.
  using Grid = da::HexGrid<16, 16>;
  using Fields = da::PartFields<da::PoseFeedback>;
  const Grid grid;
  const da::Vec2 lo = grid.bounds().min(), span = grid.bounds().sizes();
  std::array<da::Pose2, 3> poses{};
  std::vector<da::PoseFeedback> laws;
  for (int k = 0; k < 3; ++k) {
    poses[static_cast<std::size_t>(k)] =
        da::Pose2(lo.x() + (0.2 + 0.3 * k) * span.x(), lo.y() + 0.5 * span.y(), 0.1 * k);
    laws.emplace_back(poses[static_cast<std::size_t>(k)], 0.08, 0.07);
  }
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Fields> c(
      grid, da::TwoPhase{}, da::Ellipse{}, Fields(laws, Grid::kSize));
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);
  c.setActivation(da::FootprintActivation({plate, plate, plate}, {}));
  c.observeParts(0.0, poses, true);
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  c.setpoints(0.0, p, v);
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 1; k < 100; ++k) {
    const double t = 0.05 * k;
    // Part 0 stays at its goal (held); parts 1 and 2 move a spacing and back.
    for (std::size_t j = 1; j < 3; ++j)
      poses[j].y = lo.y() + 0.5 * span.y() + grid.spacing() * std::sin(0.5 * t * double(j));
    for (int j = 0; j < 3; ++j)
      c.field().part(j).measure(poses[static_cast<std::size_t>(j)]);
    c.observeParts(t, poses);
    if (k == 50) c.holdPart(2, t, true);
    c.setpoints(t + 0.01, p);
    c.setpoints(t + 0.02, p, v);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
  EXPECT_TRUE(c.partHolding(0));
}
