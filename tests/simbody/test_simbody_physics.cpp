// Physical validation of the Simbody array simulator (issue: physics, item 3). Every test
// compares against a physical expectation that a wrong sign, a wrong frame or a missing
// term would violate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"

#include <deltaarray/kinematics/kinematics.hpp>
#include <deltaarray/tasks/tasks.hpp>

namespace {

using namespace deltaarray;
using deltaarray::test::arrayCentre;
using deltaarray::test::FakeController;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

template <typename Grid, typename Partition>
using UniformController = ArrayController<Grid, Partition, Ellipse, UniformField>;

double angleOf(const Vec2& v) {
  return std::atan2(v.y(), v.x());
}
double angleDiff(double a, double b) {
  return std::remainder(a - b, kTwoPi);
}

// Runs a uniform-field rollout and returns the metrics (asserting status ok).
template <typename Grid, typename Partition>
ObjectMetrics uniformRollout(const Grid& grid, double theta, double speed, int ticks,
                             EllipseParams ellipse = {}) {
  UniformController<Grid, Partition> ctrl(grid, Partition{}, Ellipse(ellipse),
                                          UniformField::fromAngle(theta, speed));
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(nineCellSquare(grid)));
  RolloutRequest rq;
  rq.start.position = arrayCentre(grid);
  rq.ticks = ticks;
  rq.metrics.direction = Vec2(std::cos(theta), std::sin(theta));
  rq.metrics.spacing = grid.spacing();
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kOk) << r.message;
  return r.metrics.value_or(ObjectMetrics{});
}

// Rests on motionless level fingertips: returns {x-y drift, |yaw drift|} over the last 1.5 s
// of a 2 s rollout, after checking the weight balance.
std::pair<double, double> restDrift(double transitionVelocity, bool tightIntegration) {
  const HexGrid<8, 8> grid(0.0375);
  // Zero field: no stroke; d2 = 0: no lift. Every fingertip holds still at z = 0.
  UniformController<HexGrid<8, 8>, TwoPhase> ctrl(
      grid, TwoPhase{}, Ellipse(EllipseParams{0.01, 0.0, 0.5}), UniformField(Vec2::Zero()));
  const ObjectSpec obj = nineCellSquare(grid, 0.1);
  World world = worldOf(obj);
  world.contact.transitionVelocity = transitionVelocity;
  simbody::EngineOptions opts;
  if (tightIntegration) {  // isolates the friction model's creep from integration error
    opts.integrator = simbody::IntegratorKind::kRungeKuttaMerson;
    opts.accuracy = 1e-4;
  }
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, world, opts);
  RolloutRequest rq;
  rq.start.position = arrayCentre(grid) + Vec2(0.004, -0.003);
  rq.start.yaw = 0.3;
  rq.ticks = 40;  // 2 s
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kOk) << r.message;
  const ObjectSample& settled = r.trajectory[10];  // t = 0.5 s
  const ObjectSample& last = r.trajectory.back();
  // The fingertips carry the weight: the sum of normal forces equals m g within 0.5 % with
  // tight integration; with the default (fast) integrator it chatters by a few percent from
  // tick to tick, so its mean over the last second is held to 5 %.
  double meanNormal = 0.0;
  for (std::size_t k = 20; k < r.trajectory.size(); ++k)
    meanNormal += r.trajectory[k].normalForce;
  meanNormal /= static_cast<double>(r.trajectory.size() - 20);
  const double weight = obj.mass * 9.81;
  if (tightIntegration) {
    EXPECT_NEAR(last.normalForce, weight, 0.005 * weight);
  } else {
    EXPECT_NEAR(meanNormal, weight, 0.05 * weight);
  }
  EXPECT_GE(last.contacts, 3);
  EXPECT_LT(std::abs(last.position.z() - settled.position.z()), 1e-5);
  // Resting on the fingertip tops: centre at radius + half thickness, minus a small
  // Hertz penetration (< 0.1 mm).
  const double top = sim.world().fingertipRadius + 0.5 * obj.thickness;
  EXPECT_LT(last.position.z(), top);
  EXPECT_GT(last.position.z(), top - 1e-4);
  const double yaw = rollPitchYaw(last.orientation.toRotationMatrix() *
                                  settled.orientation.toRotationMatrix().transpose())
                         .z();
  return {(last.position - settled.position).head<2>().norm(), std::abs(yaw)};
}

TEST(SimbodyPhysics, ObjectRestsOnMotionlessLevelFingertipsAndWeighsItsWeight) {
  // Regularized Coulomb friction has no true stiction: fingertips touching the object's
  // bottom edge push sideways and it creeps at about v_tr * (F_t / F_n) / (2 mu). At the
  // default settings (v_tr = 0.01 m/s, default integrator) the object stays within 0.1 mm
  // and 0.01 rad over 1.5 s. With tight integration the creep is ~4e-5 m and shrinks with
  // v_tr, which shows where it comes from.
  const auto [drift, yaw] = restDrift(0.01, false);
  EXPECT_LT(drift, 1e-4);
  EXPECT_LT(yaw, 0.01);
  const auto [driftTight, yawTight] = restDrift(0.001, true);
  EXPECT_LT(driftTight, 2e-5);
  EXPECT_LT(yawTight, 0.002);
}

template <typename Grid, typename Partition>
void expectMovesAlong(const Grid& grid, double theta) {
  const ObjectMetrics m = uniformRollout<Grid, Partition>(grid, theta, 0.05, 60);
  // Moves (at least 2 mm/s along theta) and within 0.15 rad of the commanded direction.
  EXPECT_GT(m.averageSpeedAlong, 0.002) << "phases " << Partition::kPhases << " theta " << theta;
  EXPECT_LT(m.headingError, 0.15) << "phases " << Partition::kPhases << " theta " << theta;
}

TEST(SimbodyPhysics, UniformFieldMovesTheObjectInTheCommandedDirectionHex) {
  const HexGrid<8, 8> grid(0.0375);
  for (double theta : {0.0, 2.2}) {
    expectMovesAlong<HexGrid<8, 8>, TwoPhase>(grid, theta);
    expectMovesAlong<HexGrid<8, 8>, ThreePhase>(grid, theta);
    expectMovesAlong<HexGrid<8, 8>, FourPhase>(grid, theta);
  }
}

TEST(SimbodyPhysics, UniformFieldMovesTheObjectInTheCommandedDirectionSquare) {
  const SquareGrid<8, 8> grid(0.0375);
  for (double theta : {0.0, -2.0}) {
    expectMovesAlong<SquareGrid<8, 8>, TwoPhase>(grid, theta);
    expectMovesAlong<SquareGrid<8, 8>, FourPhase>(grid, theta);
  }
}

TEST(SimbodyPhysics, LargerStrokeOrHigherFrequencyMovesFaster) {
  const HexGrid<8, 8> grid(0.0375);
  // A fast field saturates the stroke at d1, so d1 and the period set the fingertip speed.
  const double speed = 1.0;
  const double vSmall = uniformRollout<HexGrid<8, 8>, TwoPhase>(grid, 0.0, speed, 30,
                                                                EllipseParams{0.005, 0.004, 0.5})
                            .averageSpeedAlong;
  const double vLarge = uniformRollout<HexGrid<8, 8>, TwoPhase>(grid, 0.0, speed, 30,
                                                                EllipseParams{0.010, 0.004, 0.5})
                            .averageSpeedAlong;
  const double vFast = uniformRollout<HexGrid<8, 8>, TwoPhase>(grid, 0.0, speed, 30,
                                                               EllipseParams{0.005, 0.004, 0.3})
                           .averageSpeedAlong;
  EXPECT_GT(vSmall, 0.002);
  EXPECT_GT(vLarge, 1.4 * vSmall);  // kinematically 2x; slip makes it somewhat less
  EXPECT_GT(vFast, 1.3 * vSmall);   // kinematically 5/3 x
}

TEST(SimbodyPhysics, RotatingTheFieldRotatesThePath) {
  const HexGrid<8, 8> grid(0.0375);
  const double a = 0.4, b = a + kPi / 2.0;
  const ObjectMetrics ma = uniformRollout<HexGrid<8, 8>, TwoPhase>(grid, a, 0.05, 60);
  const ObjectMetrics mb = uniformRollout<HexGrid<8, 8>, TwoPhase>(grid, b, 0.05, 60);
  EXPECT_NEAR(angleDiff(angleOf(mb.displacement), angleOf(ma.displacement)), kPi / 2.0, 0.15);
  EXPECT_NEAR(mb.displacement.norm(), ma.displacement.norm(), 0.25 * ma.displacement.norm());
}

TEST(SimbodyPhysics, RadialAttractorBringsTheObjectTowardsItsCentre) {
  const HexGrid<8, 8> grid(0.0375);
  const Vec2 goal = arrayCentre(grid) + Vec2(0.05, 0.03);
  ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, RadialAttractor> ctrl(
      grid, TwoPhase{}, Ellipse{}, RadialAttractor(goal, 1.0, 1.0));
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(nineCellSquare(grid)));
  RolloutRequest rq;
  rq.start.position = arrayCentre(grid) - Vec2(0.04, 0.03);
  rq.ticks = 200;
  rq.metrics.goal = goal;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
  const double initial = (rq.start.position - goal).norm();
  EXPECT_LT(*r.metrics->finalError, 0.35 * initial);
}

TEST(SimbodyPhysics, SameSeedGivesIdenticalTrajectories) {
  const HexGrid<8, 8> grid(0.0375);
  auto run = [&](std::uint64_t seed) {
    ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, RadialAttractor> ctrl(
        grid, TwoPhase{}, Ellipse{}, RadialAttractor(arrayCentre(grid), 1.0, 1.0));
    World opts = worldOf(nineCellSquare(grid));
    opts.baseZOffsets = drawBaseZOffsets(64, 0.004, seed).col(2);
    simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, opts);
    RolloutRequest rq;
    rq.start.position = arrayCentre(grid) + Vec2(0.03, -0.02);
    rq.ticks = 30;
    return sim.rollout(rq).trajectory;
  };
  const ObjectTrajectory a = run(7), b = run(7), c = run(8);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(SimbodyPhysics, RepeatedRolloutsOnOneSimulatorAreIdentical) {
  const HexGrid<8, 8> grid(0.0375);
  UniformController<HexGrid<8, 8>, TwoPhase> ctrl(grid, TwoPhase{}, Ellipse{},
                                                  UniformField(Vec2(0.05, 0.0)));
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(nineCellSquare(grid)));
  RolloutRequest rq;
  rq.start.position = arrayCentre(grid);
  rq.ticks = 20;
  const RolloutResult a = sim.rollout(rq), b = sim.rollout(rq);
  EXPECT_TRUE(a.trajectory == b.trajectory);
  EXPECT_EQ(a.steps, b.steps);
}

TEST(SimbodyStatus, LeavingTheArrayStopsWithLeftArrayAndNoMetrics) {
  const HexGrid<8, 8> grid(0.0375);
  UniformController<HexGrid<8, 8>, TwoPhase> ctrl(grid, TwoPhase{}, Ellipse{},
                                                  UniformField(Vec2(0.2, 0.0)));
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(nineCellSquare(grid)));
  RolloutRequest rq;
  rq.start.position = Vec2(grid.bounds().max().x() - 0.06, arrayCentre(grid).y());
  rq.ticks = 400;
  const RolloutResult r = sim.rollout(rq);
  // Either it leaves the bounds, or it tips off the last row first: both end the rollout.
  ASSERT_TRUE(r.status == RolloutStatus::kLeftArray || r.status == RolloutStatus::kTipped)
      << toString(r.status);
  ASSERT_TRUE(r.failedTick.has_value());
  EXPECT_LT(*r.failedTick, 400);
  EXPECT_EQ(r.ticksCompleted, *r.failedTick);
  EXPECT_FALSE(r.metrics.has_value());
  EXPECT_FALSE(r.message.empty());
}

TEST(SimbodyStatus, ObjectOverhangingASunkenHalfTipsOver) {
  const HexGrid<8, 8> grid(0.0375);
  const double xCut = arrayCentre(grid).x();
  // Fingertips right of xCut are 50 cm down: the object, centred 2.5 cm right of the cut,
  // has its centre of mass beyond its support and must tip over the edge.
  FakeController<HexGrid<8, 8>> ctrl(grid, [&](double, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < 64; ++i) {
      const Vec2 c = grid.center(i);
      P.row(i) << c.x(), c.y(), c.x() > xCut ? -0.5 : 0.0;
    }
    V.setZero();
  });
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(nineCellSquare(grid)));
  RolloutRequest rq;
  rq.start.position = Vec2(xCut + 0.025, arrayCentre(grid).y());
  rq.ticks = 60;
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kTipped) << r.message;
  EXPECT_FALSE(r.metrics.has_value());
}

TEST(SimbodyStatus, NonFiniteFingertipsEndWithDivergedAndTheTick) {
  const HexGrid<8, 8> grid(0.0375);
  FakeController<HexGrid<8, 8>> ctrl(grid, [&](double t, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < 64; ++i) {
      const Vec2 c = grid.center(i);
      P.row(i) << c.x(), c.y(), 0.0;
    }
    V.setZero();
    if (t > 0.22) V(27, 0) = std::nan("");  // a broken controller
  });
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(nineCellSquare(grid)));
  RolloutRequest rq;
  rq.start.position = arrayCentre(grid);
  rq.ticks = 20;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_EQ(r.status, RolloutStatus::kDiverged);
  EXPECT_EQ(r.failedTick.value_or(-1), 5);  // t in (0.20, 0.25]
  EXPECT_FALSE(r.metrics.has_value());
  for (const ObjectSample& s : r.trajectory)
    EXPECT_TRUE(s.allFinite());
}

// Issue 10 item 8: dataset rollout 31 of attractor_accuracy's z-defect array (seed 1)
// diverged at tick 78 (penetration 5.0 mm > 4.5 mm). Measured cause: the 2-phase hand-off
// throws the object (vz 0.2 m/s, no contact at t = 3.85 s); without contact the integrator's
// error estimate is zero, so it took one 50 ms step (the old cap, one tick) and the object
// landed 5 mm deep on rising fingertips. The automatic cap, which shrinks the step with the
// object's speed, resolves the landing.
TEST(SimbodyStatus, AThrownObjectLandsWithoutDiverging) {
  using Grid = HexGrid8x8;
  using Table = GridTableField<Grid>;
  using Ctrl = ArrayController<Grid, TwoPhase, Ellipse, Table>;
  const Grid grid;
  const Ellipse gait({0.008, 0.004, 0.5});
  const double side = std::sqrt(9.0 * grid.cellArea());
  // The task that threw the object: task 31 of sampleTasks(TaskRegion(grid, 0.5 * side +
  // 0.005), 32, Rng::derive(1, 11)), attractor_accuracy's data draw, as drawn before the
  // region became exact (issue 25 D1 redraws its goal, which overhung the hex array's edge).
  TranslationTask task;
  task.start = Vec2(0.11414024593976971, 0.14253308760639619);
  task.goal = Vec2(0.22444509119730657, 0.11878629925809135);
  World scene = worldOf(ObjectSpec::cuboid(side, side, 0.01, 0.1));
  scene.baseZOffsets = drawBaseZOffsets(Grid::kSize, gait.lift(), Rng::derive(1, 1000)).col(2);
  Ctrl ctrl(grid, TwoPhase{}, gait, Table::sample(grid, RadialAttractor(task.goal, 2.0, 2.0)));
  simbody::ArraySimulator<Ctrl> sim(ctrl, scene);
  RolloutRequest rq;
  rq.start.position = task.start;
  rq.ticks = 90;
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kOk) << r.message;
  double maxZ = 0.0;  // the throws stay small: under 1 cm above the fingertip tops
  for (const ObjectSample& smp : r.trajectory)
    maxZ = std::max(maxZ, smp.position.z());
  EXPECT_LT(maxZ, 0.006 + 0.004 + 0.001 + 0.005 + 0.01);
}

// Issue 10 item 9: an object dropped from 0.5 m hits the fingertips at 3.1 m/s. With a
// fixed cap of one tick (50 ms, the old default) a step carries it from clear of the
// fingertips to through them without resolving the contact: that is tunnelling and must be
// reported as such (it was reported `tipped`, having fallen below the fingertips). The
// automatic cap shrinks the steps with the object's speed and resolves the landing.
TEST(SimbodyStatus, ADropThroughTheFingertipsIsTunnelledNotTipped) {
  const HexGrid<8, 8> grid(0.0375);
  FakeController<HexGrid<8, 8>> ctrl(grid, [&](double, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < 64; ++i) {
      const Vec2 c = grid.center(i);
      P.row(i) << c.x(), c.y(), 0.0;
    }
    V.setZero();
  });
  RolloutRequest rq;
  rq.start.position = arrayCentre(grid);
  rq.start.bottomZ = 0.006 + 0.5;
  rq.ticks = 20;
  simbody::EngineOptions coarse;
  coarse.maxStepSize = World{}.tickLength;
  simbody::ArraySimulator<decltype(ctrl)> coarseSim(ctrl, worldOf(nineCellSquare(grid)), coarse);
  const RolloutResult r = coarseSim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kTunnelled) << toString(r.status) << ": " << r.message;
  EXPECT_STREQ(toString(r.status), "tunnelled");
  EXPECT_FALSE(r.metrics.has_value());
  // It fell for sqrt(2 h / g) = 0.32 s: the status comes at the landing tick, not later.
  EXPECT_EQ(r.failedTick.value_or(-1), 7);
  // The automatic cap: the landing is resolved (not tunnelled, not fallen through).
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(nineCellSquare(grid)));
  const RolloutResult landed = sim.rollout(rq);
  EXPECT_NE(landed.status, RolloutStatus::kTunnelled) << landed.message;
  EXPECT_NE(landed.status, RolloutStatus::kTipped) << landed.message;
}

// Issue 10 item 9: a gait period of 1e-6 s (fingertips at ~5e4 m/s) ran to `ok` in 362 steps
// that sampled the cycle at aliased phases. A motion the integrator cannot resolve within
// kMaxStepsPerTick steps per tick, or a step cap coarser than it needs, is refused.
TEST(SimbodyInput, RejectsFingertipMotionTheIntegratorCannotResolve) {
  const HexGrid<8, 8> grid(0.0375);
  auto rolloutWith = [&](double period, double maxStep) {
    UniformController<HexGrid<8, 8>, TwoPhase> ctrl(
        grid, TwoPhase{}, Ellipse({0.008, 0.004, period}), UniformField(Vec2(0.05, 0.0)));
    simbody::EngineOptions o;
    o.maxStepSize = maxStep;
    simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(nineCellSquare(grid)), o);
    RolloutRequest rq;
    rq.start.position = arrayCentre(grid);
    rq.ticks = 2;
    return sim.rollout(rq);
  };
  for (double period : {1e-6, 5e-4}) {
    try {
      rolloutWith(period, 0.0);
      ADD_FAILURE() << "period " << period << " s was accepted";
    } catch (const invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("simbody::Engine::reset: the fingertip motion "
                                           "cannot be resolved"),
                std::string::npos)
          << e.what();
    }
  }
  // A period of 50 ms needs steps <= 2.5 ms: an explicit 50 ms cap is refused, the automatic
  // cap runs.
  EXPECT_THROW(rolloutWith(0.05, 0.05), invalid_argument);
  EXPECT_EQ(rolloutWith(0.05, 0.0).status, RolloutStatus::kOk);
}

TEST(SimbodyPhysics, DiskIsCarriedToo) {
  const HexGrid<8, 8> grid(0.0375);
  UniformController<HexGrid<8, 8>, TwoPhase> ctrl(grid, TwoPhase{}, Ellipse{},
                                                  UniformField(Vec2(0.0, 0.05)));
  const double radius = std::sqrt(9.0 * grid.cellArea() / kPi);
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, worldOf(ObjectSpec::disk(radius, 0.01, 0.1)));
  RolloutRequest rq;
  rq.start.position = arrayCentre(grid) - Vec2(0.0, 0.04);
  rq.ticks = 40;
  rq.metrics.direction = Vec2(0.0, 1.0);
  const RolloutResult r = sim.rollout(rq);
  ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
  EXPECT_GT(r.metrics->averageSpeedAlong, 0.002);
  EXPECT_LT(r.metrics->headingError, 0.15);
}

}  // namespace

// The per-tick hook closes the loop: position feedback through tasks/ on Simbody carries the
// object to the goal far closer than the open-loop attractor on the same task.
TEST(SimbodyFeedback, OnTickSeesEveryTickAndFeedbackBeatsTheOpenLoopAttractor) {
  using Grid = HexGrid<8, 8>;
  using Ctrl = ArrayController<Grid, TwoPhase, Ellipse, PositionFeedback>;
  const Grid grid;
  const Ellipse gait({0.008, 0.004, 0.5});
  const Vec2 start = arrayCentre(grid) - Vec2(0.04, 0.03);
  const Vec2 goal = arrayCentre(grid) + Vec2(0.05, 0.03);
  const PositionFeedback law(goal, 3.0, 0.05);
  RolloutWorkers<Ctrl, simbody::ArraySimulator<Ctrl>> workers(
      1, Ctrl(grid, TwoPhase{}, gait, law), [&](Ctrl& c) {
        return std::make_unique<simbody::ArraySimulator<Ctrl>>(c, worldOf(nineCellSquare(grid)));
      });
  std::vector<int> ticks;
  TranslationJob<PositionFeedback> job;
  job.start = start;
  job.field = law;
  job.field->measure(start);
  job.feedback = [&](const ObjectSample& s, PositionFeedback& f) {
    ticks.push_back(static_cast<int>(std::lround(s.t / 0.05)));
    f.measure(s.position.head<2>());
  };
  TranslationOptions opt;
  opt.ticks = 300;
  const TranslationOutcome closed = runTranslation(workers, 0, job, opt);
  ASSERT_TRUE(closed.ok()) << closed.statusName();
  ASSERT_EQ(ticks.size(), 299u);
  for (std::size_t k = 0; k < ticks.size(); ++k)
    ASSERT_EQ(ticks[k], static_cast<int>(k) + 1);

  ArrayController<Grid, TwoPhase, Ellipse, RadialAttractor> open(grid, TwoPhase{}, gait,
                                                                 RadialAttractor(goal, 2.0, 2.0));
  simbody::ArraySimulator<decltype(open)> sim(open, worldOf(nineCellSquare(grid)));
  RolloutRequest rq;
  rq.start.position = start;
  rq.ticks = 300;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  const double openError = (r.trajectory.back().position.head<2>() - goal).norm();
  const double closedError = (closed.final - goal).norm();
  EXPECT_LT(closedError, 0.003);
  EXPECT_LT(closedError, 0.25 * openError) << "open loop " << openError;
}
