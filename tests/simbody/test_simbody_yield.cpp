// Force-limited fingertips in the Simbody scene (World::yield): a plate squeezed
// between a fixed fingertip and one driven into its side face, the jam that ended 2 % of
// hybrid_walls' dataset rollouts as `diverged` (docs/physics.md, "Jams against raised walls").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace simbody_yield_test {

using namespace deltaarray;
using deltaarray::test::FakeController;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Grid = HexGrid<8, 8>;
using Controller = FakeController<Grid>;

constexpr double kRadius = 0.006;
constexpr double kPushSpeed = 0.04;  // m/s, the driven fingertip's speed into the side face

// Every fingertip still at z = 0 under its delta, except two at the plate's mid-height on
// either side of it: one fixed just clear of the +x face (a wall), one starting just clear of
// the -x face and driven into it at kPushSpeed from t = 0.2 s.
Controller squeeze(const Grid& grid, const ObjectSpec& plate) {
  const Vec2 c = grid.bounds().center();
  const double half = 0.5 * plate.sizeX, zMid = kRadius + 0.5 * plate.thickness;
  const int wall = *grid.cellContaining(c + Vec2(half + kRadius, 0.0));
  const int pusher = *grid.cellContaining(c - Vec2(half + kRadius, 0.0));
  return Controller(grid, [=](double t, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << grid.center(i).x(), grid.center(i).y(), 0.0;
      V.row(i).setZero();
    }
    P.row(wall) << c.x() + half + kRadius + 1e-4, c.y(), zMid;
    const double drive = std::max(0.0, t - 0.2);
    P.row(pusher) << c.x() - half - kRadius - 1e-4 + kPushSpeed * drive, c.y(), zMid;
    if (t > 0.2) V(pusher, 0) = kPushSpeed;
  });
}

TEST(SimbodyYield, WithoutAForceLimitASqueezedPlateEndsAsDivergence) {
  const Grid grid(0.0375);
  const ObjectSpec plate = nineCellSquare(grid);
  Controller ctrl = squeeze(grid, plate);
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(plate));
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = 20;  // 1 s: the pusher drives 32 mm into a plate held by the wall
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kDiverged) << r.message;
  EXPECT_NE(r.message.find("penetration"), std::string::npos) << r.message;
  EXPECT_EQ(r.yieldedSteps, 0);
}

TEST(SimbodyYield, ForceLimitedFingertipsHoldTheSqueezeAtTheLimit) {
  const Grid grid(0.0375);
  const ObjectSpec plate = nineCellSquare(grid);
  Controller ctrl = squeeze(grid, plate);
  World opts = worldOf(plate);
  opts.yield.maxForce = 20.0;
  simbody::ArraySimulator<Controller> sim(ctrl, opts);
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = 20;
  double peak = 0.0;  // largest total normal force while squeezed, N
  rq.onTick = [&](int, const ObjectSample& s) { peak = std::max(peak, s.normalForce); };
  const RolloutResult r = sim.rollout(rq);
  ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
  EXPECT_GT(r.yieldedSteps, 0);
  // Squeezed from both sides at the limit, plus the plate's weight on the fingertips under it
  // (about 1 N) and the damping part of the force (not limited): well below what the
  // unlimited jam reaches (over 100 N in hybrid_walls).
  EXPECT_GT(peak, 2.0 * 20.0 * 0.9);
  EXPECT_LT(peak, 2.0 * 20.0 * 1.2);
  // Level throughout: held, not levered up between the two.
  for (const ObjectSample& s : r.trajectory)
    ASSERT_GT(s.orientation.toRotationMatrix()(2, 2), std::cos(0.05)) << "t = " << s.t << " s";
}

}  // namespace simbody_yield_test
