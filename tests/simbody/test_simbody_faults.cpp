// Faulty deltas in the Simbody scene (World::faults, sim/faults.hpp): unknown to the
// controller, dead and stuck fingertips stand still, weak ones lag with a reduced stroke.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "test_support.hpp"

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace simbody_faults_test {

using namespace deltaarray;
using deltaarray::test::FakeController;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Grid = HexGrid<8, 8>;
using Controller = ArrayController<Grid, TwoPhase, Ellipse, UniformField>;

const Grid kGrid(0.0375);

// The message of the deltaarray::invalid_argument that f throws ("" if none).
template <typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const invalid_argument& e) {
    return e.what();
  }
  return "";
}

Controller gait() {
  ControllerOptions o;
  o.restHeight = 0.002;
  return Controller(kGrid, TwoPhase{}, Ellipse(EllipseParams{0.008, 0.004, 0.5}),
                    UniformField::fromAngle(0.0, 0.03), o);
}

TEST(SimbodyFaults, DeadAndStuckFingertipsStandStillWhileTheOthersRunTheGait) {
  Controller ctrl = gait();
  const int dead = kGrid.index(0, 0), stuck = kGrid.index(7, 7), healthy = kGrid.index(0, 7);
  World opts = worldOf(nineCellSquare(kGrid));
  opts.faults = FaultSet(Grid::kSize).setDead(dead, 0.012).setStuck(stuck, Vec3(0.002, 0, 0.012));
  opts.baseZOffsets = Eigen::VectorXd::Zero(Grid::kSize);
  opts.baseZOffsets[dead] = 0.0005;  // an unknown base defect moves a dead delta too
  simbody::ArraySimulator<Controller> sim(ctrl, opts);
  RolloutRequest rq;
  rq.start.position = kGrid.bounds().center();
  rq.ticks = 12;
  rq.recordFingertips = true;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.fingertips.size(), 13u);
  const Vec3 deadAt = ctrl.restPoint(dead) + Vec3(0.0, 0.0, -0.012 + 0.0005);
  const Vec3 stuckAt = ctrl.restPoint(stuck) + Vec3(0.002, 0.0, 0.012);
  PointMatrix P = ctrl.makeSetpointMatrix(), V = P;
  double zMin = 1.0, zMax = -1.0;
  for (const FingertipFrame& f : r.fingertips) {
    ASSERT_EQ(f.size(), Grid::kSize);
    EXPECT_EQ(f.positions.row(dead), deadAt.transpose()) << "t = " << f.t;
    EXPECT_EQ(f.positions.row(stuck), stuckAt.transpose()) << "t = " << f.t;
    // Every other fingertip is where the controller, which knows nothing of the faults, puts
    // it (the controller still drives the faulty ones).
    ctrl.setpoints(f.t, P, V);
    for (int i = 0; i < Grid::kSize; ++i)
      if (i != dead && i != stuck) {
        ASSERT_EQ(f.positions.row(i), P.row(i)) << i << " " << f.t;
      }
    EXPECT_GT((P.row(dead).transpose() - deadAt).norm(), 1e-3);
    zMin = std::min(zMin, f.positions(healthy, 2));
    zMax = std::max(zMax, f.positions(healthy, 2));
  }
  EXPECT_GT(zMax - zMin, 0.006);  // the healthy one runs its 4 mm ellipse (+-4 mm)
}

TEST(SimbodyFaults, AStuckRaisedFingertipCarriesTheObjectPlacedOverIt) {
  Controller ctrl = gait();
  const int stuck = kGrid.index(4, 3);
  World opts = worldOf(nineCellSquare(kGrid));
  opts.faults = FaultSet(Grid::kSize).set(stuck, DeltaFault::stuckRaised(0.012));
  simbody::ArraySimulator<Controller> sim(ctrl, opts);
  // The highest fingertip under the footprint is the stuck one, 12 mm above its rest point.
  EXPECT_NEAR(sim.restingBottomZ(kGrid.center(stuck), 0.0), 0.002 + 0.012 + 0.006, 1e-12);
  simbody::ArraySimulator<Controller> healthy(ctrl, worldOf(nineCellSquare(kGrid)));
  EXPECT_LT(healthy.restingBottomZ(kGrid.center(stuck), 0.0), 0.002 + 0.006 + 0.004 + 1e-12);
}

// A controller stand-in with rest points at z = 0: every fingertip rests, except one that
// steps from its rest point by kStep just after t = kStepTime.
class StepController : public FakeController<Grid> {
 public:
  static constexpr double kStepTime = 0.5;
  static inline const Vec3 kStep{0.008, 0.0, 0.004};
  explicit StepController(int stepping)
      : FakeController<Grid>(kGrid, [stepping](double t, PointMatrix& P, PointMatrix& V) {
          for (int i = 0; i < Grid::kSize; ++i) {
            P.row(i) << kGrid.center(i).x(), kGrid.center(i).y(), 0.0;
            V.row(i).setZero();
          }
          if (t > kStepTime + 1e-12) P.row(stepping) += kStep.transpose();
        }) {}
  Vec3 restPoint(int i) const { return Vec3(kGrid.center(i).x(), kGrid.center(i).y(), 0.0); }
};

TEST(SimbodyFaults, AWeakFingertipFollowsAStepWithItsTimeConstantAndReducedStroke) {
  const int weak = kGrid.index(0, 0), neighbour = kGrid.index(0, 1);
  const double tau = 0.2, stroke = 0.5;
  StepController ctrl(weak);
  World opts = worldOf(nineCellSquare(kGrid));
  opts.faults = FaultSet(Grid::kSize).setWeak(weak, tau, stroke);
  simbody::ArraySimulator<StepController> sim(ctrl, opts);
  RolloutRequest rq;
  rq.start.position = kGrid.bounds().center();
  rq.ticks = 30;  // 1.5 s: 5 tau after the step
  rq.recordFingertips = true;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.fingertips.size(), 31u);
  const Vec3 rest = ctrl.restPoint(weak), reach = stroke * StepController::kStep;
  double atTau = -1.0;
  for (const FingertipFrame& f : r.fingertips) {
    const Vec3 moved = f.positions.row(weak).transpose() - rest;
    // First order: 1 - exp(-(t - t_step) / tau) of the reduced stroke, exactly, along the
    // step (the lag is integrated exactly over every integrator step).
    const double dt = std::max(0.0, f.t - StepController::kStepTime);
    const double frac = 1.0 - std::exp(-dt / tau);
    EXPECT_NEAR((moved - frac * reach).norm(), 0.0, 1e-12) << "t = " << f.t;
    if (std::abs(f.t - StepController::kStepTime - tau) < 1e-9) atTau = moved.x() / reach.x();
    EXPECT_EQ(f.positions.row(neighbour), ctrl.restPoint(neighbour).transpose());
  }
  EXPECT_NEAR(atTau, 0.632, 1e-3);  // 63 % after one time constant
  const Vec3 last = r.fingertips.back().positions.row(weak).transpose() - rest;
  EXPECT_NEAR(last.x(), 0.004 * (1.0 - std::exp(-5.0)), 1e-12);  // half the 8 mm step

  // The lag restarts with every rollout: a second one repeats the first bit for bit.
  const RolloutResult again = sim.rollout(rq);
  ASSERT_EQ(again.fingertips.size(), r.fingertips.size());
  for (std::size_t k = 0; k < r.fingertips.size(); ++k) {
    ASSERT_EQ(again.fingertips[k].positions, r.fingertips[k].positions) << k;
    ASSERT_EQ(again.trajectory[k].position, r.trajectory[k].position) << k;
  }
}

TEST(SimbodyFaults, FaultsAreValidatedAgainstTheArrayAndNeedRestPoints) {
  Controller ctrl = gait();
  World opts = worldOf(nineCellSquare(kGrid));
  opts.faults = FaultSet(16).setDead(2);
  EXPECT_EQ(messageOf([&] { simbody::ArraySimulator<Controller> sim(ctrl, opts); }),
            "World: faults must be empty or have one entry per delta (64), got 16 (hint: "
            "FaultSet(n) for the grid's kSize deltas)");
  // A controller without rest points cannot place faulty fingertips.
  FakeController<Grid> fake(kGrid, [](double, PointMatrix& P, PointMatrix& V) {
    P.setZero();
    V.setZero();
  });
  opts.faults = FaultSet(Grid::kSize).setDead(2);
  const std::string what =
      messageOf([&] { simbody::ArraySimulator<FakeController<Grid>> sim(fake, opts); });
  EXPECT_NE(what.find("ArraySimulator: World::faults are relative to the deltas' rest "
                      "points, but this controller type has no restPoint(int)"),
            std::string::npos)
      << what;
  opts.faults = FaultSet(Grid::kSize);  // no faults: no rest points needed
  simbody::ArraySimulator<FakeController<Grid>> fine(fake, opts);
  EXPECT_EQ(fine.world().faults.count(), 0);
}

}  // namespace simbody_faults_test
