// Holding a reached goal (issue 25, D6), physically: a 9-cell plate put down at a goal pose
// where the gait rocks it about one row of fingertips (the goal of `translate --seed 8`)
// stays put once the controller holds it, and keeps rocking without the hold. The library's
// path (poseJobs, runTranslation: observeObject reads the law's hold), as pose_control runs it.
#include <deltaarray/kinematics/defects.hpp>
#include <deltaarray/tasks/pose_task.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "test_support.hpp"

using namespace deltaarray;
using namespace deltaarray::test;

namespace simbody_hold_test {
using Grid = HexGrid<8, 8>;
using Ctrl = ArrayController<Grid, TwoPhase, Ellipse, PoseFeedback>;

struct Swing {
  LastCycleErrors errors;
  double maxTilt = 0.0;  ///< rad, over the last cycle
  double zSwing = 0.0;   ///< max - min of the centre's height over the last cycle, m
};

/// 2.5 s (five gait cycles) at @p goal, starting on it, with or without the hold.
Swing runAtGoal(const Pose2& goal, bool hold) {
  const Grid grid;
  const ObjectSpec plate = nineCellSquare(grid);
  PoseControlSettings settings = simulatedPoseControl();
  settings.law.hold.enabled = hold;
  const Ellipse gait{EllipseParams{}};
  Ctrl prototype(
      grid, TwoPhase{}, gait,
      PoseFeedback(goal, settings.maxSpeed, plate.footprintCircumradius(), settings.law));
  prototype.setActivation(FootprintActivation(plate, settings.activation));
  RolloutWorkers<Ctrl, simbody::ArraySimulator<Ctrl>> workers(1, prototype, [&](Ctrl& c) {
    return std::make_unique<simbody::ArraySimulator<Ctrl>>(c, worldOf(plate),
                                                           simbody::EngineOptions::poseControl());
  });
  PoseTask task;
  task.start = goal;
  task.goal = goal;
  auto jobs = poseJobs(std::vector<PoseTask>{task}, [&](const PoseTask&) {
    return PoseFeedback(goal, settings.maxSpeed, plate.footprintCircumradius(), settings.law);
  });
  TranslationOptions options;
  options.ticks = 50;  // 2.5 s at 0.05 s a tick
  options.keepRecord = true;
  const TranslationOutcome out = runTranslation(workers, 0, jobs[0], options);
  EXPECT_TRUE(out.ok()) << out.statusName() << ": " << out.message;
  Swing s;
  if (out.trajectory.empty()) return s;
  const double period = gait.period();
  s.errors = lastCycleErrors(out.trajectory, goal, period);
  double zLo = 1e9, zHi = -1e9;
  const double from = out.trajectory.back().t - period * (1.0 - 1e-9);
  for (const ObjectSample& sample : out.trajectory) {
    if (!(sample.t > from)) continue;
    s.maxTilt = std::max(s.maxTilt, sample.tilt());
    zLo = std::min(zLo, sample.position.z());
    zHi = std::max(zHi, sample.position.z());
  }
  s.zSwing = zHi - zLo;
  return s;
}
}  // namespace simbody_hold_test

TEST(SimbodyHold, AHeldPlateStaysPutWhereTheGaitRocksIt) {
  const Pose2 goal(0.1171, 0.1591, -98.2 * kPi / 180.0);  // translate --seed 8's goal
  const simbody_hold_test::Swing gait = simbody_hold_test::runAtGoal(goal, false);
  const simbody_hold_test::Swing held = simbody_hold_test::runAtGoal(goal, true);
  constexpr double kDeg = kPi / 180.0;
  std::printf(
      "[ info ] last cycle, gait / held: tilt %.3f / %.3f deg, height swing %.4f / %.4f mm, "
      "error mean %.4f / %.4f mm, max %.4f / %.4f mm, heading max %.4f / %.4f deg\n",
      gait.maxTilt / kDeg, held.maxTilt / kDeg, gait.zSwing * 1e3, held.zSwing * 1e3,
      gait.errors.meanPosition * 1e3, held.errors.meanPosition * 1e3, gait.errors.maxPosition * 1e3,
      held.errors.maxPosition * 1e3, gait.errors.maxHeading / kDeg, held.errors.maxHeading / kDeg);
  // The gait at the goal: the plate rocks about a row (degrees of tilt) and is lifted and
  // dropped by the phase groups' hand-over (mm of height) every cycle.
  EXPECT_GT(gait.maxTilt, 3.0 * kDeg);
  EXPECT_GT(gait.zSwing, 0.002);
  // Held: level and still, ten times less of each, and no farther from the goal.
  EXPECT_LT(held.maxTilt, 0.3 * kDeg);
  EXPECT_LT(held.maxTilt, 0.1 * gait.maxTilt);
  EXPECT_LT(held.zSwing, 1e-4);
  EXPECT_LT(held.errors.maxPosition - held.errors.meanPosition, 1e-5);  // m: it does not swing
  EXPECT_LT(held.errors.maxPosition, 2.5e-4);  // within the hold's tolerance of its goal
  EXPECT_LT(held.errors.maxHeading, 0.25 * kDeg);
  EXPECT_LT(held.errors.maxPosition, gait.errors.maxPosition);
}

namespace simbody_hold_test {
struct Creep {
  double speed = 0.0;  ///< the centre's x-y displacement over [from, end] / the time, m/s
  double tilt = 0.0;   ///< mean tilt over it, rad
  int contacts = 0;    ///< contacts at the end
};

/// A plate held from the first tick at @p goal and never released, for @p ticks ticks, in
/// @p world (its object replaced by the nine-cell plate) on the Simbody engine with
/// @p engine: its creep from @p from s to the end.
Creep heldCreep(const Pose2& goal, World world, const simbody::EngineOptions& engine, int ticks,
                double from) {
  const Grid grid;
  const ObjectSpec plate = nineCellSquare(grid);
  world.object = plate;
  PoseControlSettings settings = simulatedPoseControl();
  PoseHoldOptions& h = settings.law.hold;
  h.position = h.heading = h.fallbackPosition = h.fallbackHeading = 1.0;  // held at once
  h.releasePosition = h.releaseHeading = 1.0;                             // and never released
  h.fallbackReleasePosition = h.fallbackReleaseHeading = 1.0;
  auto law = [&] {
    return PoseFeedback(goal, settings.maxSpeed, plate.footprintCircumradius(), settings.law);
  };
  Ctrl prototype(grid, TwoPhase{}, Ellipse{EllipseParams{}}, law());
  prototype.setActivation(FootprintActivation(plate, settings.activation));
  RolloutWorkers<Ctrl, simbody::ArraySimulator<Ctrl>> workers(1, prototype, [&](Ctrl& c) {
    return std::make_unique<simbody::ArraySimulator<Ctrl>>(c, world, engine);
  });
  PoseTask task;
  task.start = goal;
  task.goal = goal;
  auto jobs = poseJobs(std::vector<PoseTask>{task}, [&](const PoseTask&) { return law(); });
  TranslationOptions options;
  options.ticks = ticks;
  options.keepRecord = true;
  const TranslationOutcome out = runTranslation(workers, 0, jobs[0], options);
  EXPECT_TRUE(out.ok()) << out.statusName() << ": " << out.message;
  Creep c;
  if (out.trajectory.empty()) return c;
  std::size_t i0 = 0;
  while (i0 + 1 < out.trajectory.size() && out.trajectory[i0].t < from)
    ++i0;
  const ObjectSample& a = out.trajectory[i0];
  const ObjectSample& b = out.trajectory.back();
  c.speed = (b.position.head<2>() - a.position.head<2>()).norm() / (b.t - a.t);
  for (std::size_t i = i0; i < out.trajectory.size(); ++i)
    c.tilt += out.trajectory[i].tilt();
  c.tilt /= static_cast<double>(out.trajectory.size() - i0);
  c.contacts = b.contacts;
  return c;
}
}  // namespace simbody_hold_test

// What a held plate's creep is (docs/physics.md, "A held plate's creep"): on z-defects it rests
// tilted on three fingertips and slides at the regularized friction's speed for the tilt's
// share of its weight, v = v_tr tan(tilt) / (2 mu), so ten times slower at a tenth of the
// transition velocity; on level fingertips it barely creeps. Integrated at accuracy 1e-3,
// where the integrator's chatter (mean |v| 0.28 mm/s at 1e-2) is gone.
TEST(SimbodyHold, AHeldPlateCreepsAtTheRegularizedFrictionsSpeedForItsTilt) {
  const Pose2 goal(0.1171, 0.1591, -98.2 * kPi / 180.0);  // translate --seed 8's goal
  simbody::EngineOptions engine = simbody::EngineOptions::poseControl();
  engine.accuracy = 1e-3;
  World world;
  const simbody_hold_test::Creep level = simbody_hold_test::heldCreep(goal, world, engine, 50, 1.0);
  world.baseZOffsets =
      drawBaseZOffsets(simbody_hold_test::Grid::kSize, EllipseParams{}.d2, Rng::derive(8, 1))
          .col(2);  // translate --seed 8 --defects
  const simbody_hold_test::Creep tilted =
      simbody_hold_test::heldCreep(goal, world, engine, 50, 1.0);
  world.contact.transitionVelocity = 0.001;
  const simbody_hold_test::Creep stiff = simbody_hold_test::heldCreep(goal, world, engine, 50, 1.0);
  const double mu = world.contact.dynamicFriction;
  const double predicted = 0.01 * std::tan(tilted.tilt) / (2.0 * mu);
  std::printf(
      "[ info ] held creep: level %.4f mm/s (tilt %.3f deg); z-defects %.4f mm/s (tilt %.3f "
      "deg, %d contacts; v_tr tan(tilt) / (2 mu) = %.4f mm/s); v_tr 0.001: %.4f mm/s\n",
      level.speed * 1e3, level.tilt / kPi * 180, tilted.speed * 1e3, tilted.tilt / kPi * 180,
      tilted.contacts, predicted * 1e3, stiff.speed * 1e3);
  EXPECT_GT(tilted.tilt, 0.5 * kPi / 180);  // the bases' offsets tilt the "level" stand
  EXPECT_LE(tilted.contacts, 4);
  EXPECT_NEAR(tilted.speed, predicted, 0.15 * predicted);
  EXPECT_LT(stiff.speed, 0.2 * tilted.speed);  // creep scales with v_tr
  EXPECT_LT(level.speed, 0.1 * tilted.speed);
}
