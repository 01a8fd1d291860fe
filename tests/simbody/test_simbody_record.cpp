// RolloutRequest::recordFingertips: every fingertip's position and contact at every sample,
// the record the wall-failure diagnosis of hybrid_walls was made with (docs/results.md).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace simbody_record_test {

using namespace deltaarray;
using deltaarray::test::FakeController;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Grid = HexGrid<8, 8>;
using Controller = FakeController<Grid>;

Controller still(const Grid& grid) {
  return deltaarray::test::stillFingertips(grid);
}

TEST(SimbodyRecord, OneFramePerSampleMatchingItsContactTotals) {
  const Grid grid(0.0375);
  const ObjectSpec plate = nineCellSquare(grid);
  Controller ctrl = still(grid);
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(plate));
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = 20;
  rq.recordFingertips = true;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.fingertips.size(), r.trajectory.size());
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const FingertipFrame& f = r.fingertips[k];
    const ObjectSample& s = r.trajectory[k];
    ASSERT_EQ(f.size(), Grid::kSize);
    EXPECT_EQ(f.t, s.t);
    EXPECT_EQ(f.contacts(), s.contacts) << "at t = " << s.t;
    double normal = 0.0;
    for (int i = 0; i < f.size(); ++i) {
      EXPECT_EQ(f.positions.row(i), Vec3(grid.center(i).x(), grid.center(i).y(), 0.0).transpose());
      if (!f.touching(i)) {
        EXPECT_EQ(f.forces.row(i).norm(), 0.0);
        continue;
      }
      normal += f.normalForce(i);
      EXPECT_NEAR(f.normals.row(i).norm(), 1.0, 1e-12);
      // The contact point lies on the object's surface, a radius minus the overlap from the
      // fingertip's centre against the normal.
      const Vec3 expected =
          f.positions.row(i).transpose() - (0.006 - f.depths[i]) * f.normals.row(i).transpose();
      EXPECT_LT((f.points.row(i).transpose() - expected).norm(), 1e-12);
    }
    EXPECT_NEAR(normal, s.normalForce, 1e-9 * (1.0 + s.normalForce));
    // Newton: the recorded contact forces and gravity accelerate the plate as sampled.
    const Vec3 net = f.forces.colwise().sum().transpose() - plate.mass * Vec3(0, 0, 9.81);
    EXPECT_LT((net - plate.mass * s.linearAcceleration).norm(), 1e-9) << "at t = " << s.t;
  }
}

// With footprint activation the record says which deltas were parked at every sample: the
// controller's weights at the sample's time (before it observes that sample), so a parked
// delta's recorded fingertip stands at its parking point. A controller without it: none.
TEST(SimbodyRecord, FootprintActivationWeightsPerSample) {
  const Grid grid(0.0375);
  const ObjectSpec plate = nineCellSquare(grid);
  ArrayController ctrl(grid, TwoPhase{}, Ellipse(), UniformField(Vec2(0.01, 0.0)));
  ctrl.setActivation(FootprintActivation(plate));
  // The controller and the engine deduced (the guide in simbody/simulator.hpp).
  ArraySimulator sim(ctrl, worldOf(plate), simbody::EngineOptions{});
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = 10;
  rq.recordFingertips = true;
  ctrl.observeObject(0.0, rq.start.position, 0.0, true);
  std::vector<Eigen::VectorXd> expected;  // the weights at each sample, before observing it
  auto weights = [&](double t) {
    Eigen::VectorXd w(Grid::kSize);
    for (int i = 0; i < Grid::kSize; ++i)
      w[i] = ctrl.activationWeight(i, t);
    return w;
  };
  expected.push_back(weights(0.0));
  rq.onTick = [&](int, const ObjectSample& s) {
    expected.push_back(weights(s.t));
    ctrl.observeObject(s.t, s.position.head<2>(), s.heading());
  };
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.fingertips.size(), r.trajectory.size());
  int parked = 0;
  for (std::size_t k = 0; k < r.fingertips.size(); ++k) {
    const FingertipFrame& f = r.fingertips[k];
    ASSERT_EQ(f.activation.size(), Grid::kSize);
    if (k < expected.size()) {
      EXPECT_EQ(f.activation, expected[k]) << "sample " << k;
    }
    for (int i = 0; i < Grid::kSize; ++i) {
      EXPECT_GE(f.activation[i], 0.0);
      EXPECT_LE(f.activation[i], 1.0);
      if (f.activation[i] == 0.0) {  // parked: at its rest point, lowered by parkDepth
        ++parked;
        EXPECT_NEAR(f.positions(i, 2), -ctrl.activation().options().parkDepth, 1e-12);
        EXPECT_TRUE(f.parked(i));
      }
    }
  }
  EXPECT_GT(parked, 40 * static_cast<int>(r.fingertips.size()));  // a 9-cell plate on 64 cells

  Controller still = deltaarray::test::stillFingertips(grid);
  simbody::ArraySimulator<Controller> plain(still, worldOf(plate));
  rq.onTick = nullptr;
  const RolloutResult q = plain.rollout(rq);
  ASSERT_TRUE(q.ok()) << q.message;
  for (const FingertipFrame& f : q.fingertips)
    EXPECT_EQ(f.activation.size(), 0);
}

TEST(SimbodyRecord, NothingRecordedUnlessAsked) {
  const Grid grid(0.0375);
  const ObjectSpec plate = nineCellSquare(grid);
  Controller ctrl = still(grid);
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(plate));
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = 2;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.fingertips.empty());
}

TEST(SimbodyStopWhen, TheCallerStopsTheRolloutWithAStatusAndItsReason) {
  const Grid grid(0.0375);
  const ObjectSpec plate = nineCellSquare(grid);
  Controller ctrl = still(grid);
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(plate));
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = 10;
  int asked = 0, ticked = 0;
  rq.stopWhen = [&](int tick, const ObjectSample&) -> std::optional<std::string> {
    ++asked;
    if (tick == 3) return std::string("sensor gone");
    return std::nullopt;
  };
  rq.onTick = [&](int, const ObjectSample&) { ++ticked; };
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kStopped);
  EXPECT_STREQ(toString(r.status), "stopped");
  EXPECT_EQ(r.message, "sensor gone");
  EXPECT_EQ(r.failedTick, 3);
  EXPECT_EQ(r.ticksCompleted, 3);
  EXPECT_EQ(r.trajectory.size(), 4u);  // t = 0 and ticks 1-3
  EXPECT_EQ(asked, 3);
  EXPECT_EQ(ticked, 2);  // not after the tick that stopped it
  EXPECT_FALSE(r.metrics);
}

}  // namespace simbody_record_test
