// The batched tick (blocks of deltas in SIMD packets, issue 16) against the per-delta
// definition of the tick it replaced, operation for operation: the same setpoints, velocities
// and reports, bit for bit (but for multiply-adds a build may contract: test_support.hpp's
// sameUpToContraction), over grids whose size leaves partial blocks and packet tails, 2, 3
// and 4 phases, both trajectories, every field type (batched and per-point), strokes limited
// by the workspace, clamps in z and in the cell, walls, faults and base offsets.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/kinematics/kinematics.hpp>
#include <deltaarray/sim/faults.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;
using da::Vec3;

namespace batched_tick {

// The tick of one delta as the controller computed it before it was batched (one delta at a
// time; footprint activation aside, which still runs that way): offset and velocity from the
// rest point, and the report's counts.
template <typename C>
void referenceDelta(const C& c, int i, double t, Vec3& p, Vec3& v, da::TickReport& report) {
  const auto& opt = c.options();
  const double omega = da::kTwoPi / c.trajectory().period();
  const double cycles = t / c.trajectory().period();
  const double phase = da::kTwoPi * (cycles - std::floor(cycles));
  const da::CycleSample s = c.trajectory().sample(phase + c.partition().phaseOffset(c.group(i)));
  if (c.knownFaulty(i)) {
    p = Vec3(0.0, 0.0, -c.faultParkDepth());
    v.setZero();
    ++report.faulty;
    return;
  }
  if constexpr (da::has_walls_v<typename C::FieldType>) {
    if (c.field().raised(i)) {
      p << c.field().wallOffset(i), opt.wallHeight;
      v.setZero();
      if (c.workspace().clamp(i, p)) ++report.clamped;
      ++report.raised;
      return;
    }
  }
  const Vec2 vel = c.field().velocity(i, c.center(i));
  double speed = std::sqrt(vel.x() * vel.x() + vel.y() * vel.y());
  Vec2 u(1.0, 0.0);
  if (speed > 0.0 && speed <= std::numeric_limits<double>::max()) {
    u = vel * (1.0 / speed);
  } else if (!(speed == 0.0)) {
    const Vec2 scaled = vel / vel.cwiseAbs().maxCoeff();
    u = scaled / scaled.norm();
    speed = std::numeric_limits<double>::infinity();
  }
  double stroke = 0.0;
  if (speed > 0.0) {
    stroke = std::min(speed * (1.0 / omega), c.trajectory().stroke());
    if (stroke > da::detail::minReach(c.workspace(), i))
      stroke = std::min(stroke, c.workspace().maxStroke(i, u));
  }
  p << stroke * s.h * u, s.z + opt.carryHeight;
  v << (stroke * s.dh * omega) * u, s.dz * omega;
  const Vec3 before = p;
  if (c.workspace().clamp(i, p)) {
    ++report.clamped;
    v = c.workspace().clampVelocity(i, before, v);
  }
}

// Every setpoint, velocity and count of the controller's tick at t equals the reference's.
// Returns how many deltas the tick clamped (to check that a case exercises the clamp).
// clampVelocityIllConditioned: the workspace's clampVelocity moves by much more than its
// input's rounding (RobotWorkspace: normals bisected to 1e-13 m on rays 3e-6 rad apart, so an
// ulp of the clamped point moves them by about 1e-11 relative; 8e-11 measured with
// -march=native): its velocities are compared only where the build does not contract.
template <typename C>
int expectTickEqualsReference(const C& c, double t, const std::string& what,
                              bool clampVelocityIllConditioned) {
  constexpr int n = C::kSize;
  da::PointMatrix p = c.makeSetpointMatrix(), v = p, ponly = p;
  const da::TickReport r = c.setpoints(t, p, v);
  const da::TickReport ronly = c.setpoints(t, ponly);
  da::TickReport expected;
  const double omega = da::kTwoPi / c.trajectory().period();
  for (int i = 0; i < n; ++i) {
    Vec3 pi, vi;
    referenceDelta(c, i, t, pi, vi, expected);
    const Vec3 world = c.restPoint(i) + pi;
    // Bit for bit, but where the build contracts multiply-adds (test_support.hpp): then the
    // trajectory's sample, compiled here and in the controller, may differ too, to a few ulp
    // of its terms: the rest point plus the trajectory's amplitude (its stroke and the
    // offset), times omega for velocities.
    for (int k = 0; k < 3; ++k) {
      const double amplitude = c.trajectory().stroke() + pi.norm();
      const double scale = std::abs(c.restPoint(i)(k)) + amplitude;
      const double vscale = vi.norm() + omega * amplitude;
      EXPECT_TRUE(da::test::sameUpToContraction(p(i, k), world(k), scale))
          << what << ": delta " << i << " coordinate " << k << " t " << t;
      EXPECT_TRUE(da::test::sameUpToContraction(ponly(i, k), world(k), scale))
          << what << ": delta " << i << " coordinate " << k;
      if (!(da::test::kMayContractFma && clampVelocityIllConditioned)) {
        EXPECT_TRUE(da::test::sameUpToContraction(v(i, k), vi(k), vscale))
            << what << ": delta " << i << " velocity " << k << " t " << t;
      }
      // The sign of a zero velocity too (== does not see it), where the field pushes: a
      // field's -0 (an attractor's component on its centre's axis) reaches the velocity
      // through u (issue 25: +0 with AVX, where Eigen's pnegate is 0 - x). Not where the
      // field is zero: there the reference takes u = (1, 0) and the batched tick u = V (1 /
      // DBL_MIN), and the zero velocity's sign may differ.
      if (!da::test::kMayContractFma && v(i, k) == 0.0 && vi(k) == 0.0 &&
          !(c.field().velocity(i, c.center(i)).array() == 0.0).all()) {
        EXPECT_EQ(std::signbit(v(i, k)), std::signbit(vi(k)))
            << what << ": delta " << i << " velocity " << k << " t " << t << " (sign of zero)";
      }
    }
  }
  for (const da::TickReport& got : {r, ronly}) {
    EXPECT_EQ(got.clamped, expected.clamped) << what << " t " << t;
    EXPECT_EQ(got.raised, expected.raised) << what;
    EXPECT_EQ(got.faulty, expected.faulty) << what;
    EXPECT_EQ(got.parked, 0) << what;
    EXPECT_EQ(got.blending, 0) << what;
  }
  // A block of rows of a larger matrix (still direct columns) and a row-major matrix (the
  // per-element stores) get the same setpoints.
  da::PointMatrix big = da::PointMatrix::Zero(n + 5, 3);
  c.setpoints(t, big.middleRows(2, n));
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> rowMajor(n, 3);
  c.setpoints(t, rowMajor);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double scale =
          std::abs(c.restPoint(i)(k)) + (p.row(i) - c.restPoint(i).transpose()).norm();
      EXPECT_TRUE(da::test::sameUpToContraction(big(2 + i, k), p(i, k), scale)) << what << " " << i;
      EXPECT_TRUE(da::test::sameUpToContraction(rowMajor(i, k), p(i, k), scale))
          << what << " " << i;
    }
  }
  EXPECT_EQ(big.topRows(2), da::PointMatrix::Zero(2, 3)) << what;  // nothing outside the block
  EXPECT_EQ(big.bottomRows(3), da::PointMatrix::Zero(3, 3)) << what;
  return expected.clamped;
}

template <typename C>
int expectTicksEqualReference(const C& c, const std::string& what,
                              bool clampVelocityIllConditioned = false) {
  int clamped = 0;
  for (double t : {0.0, 0.013, 0.1251, 0.26, 0.37, 1.7, 123.456})
    clamped += expectTickEqualsReference(c, t, what, clampVelocityIllConditioned);
  return clamped;
}

// A field of table entries that include zeros (no push: stroke 0), tiny and huge values (the
// stroke saturates), one delta per case.
template <typename Grid>
da::GridTableField<Grid> awkwardTable(const Grid& grid) {
  auto table =
      da::GridTableField<Grid>::sample(grid, da::RadialAttractor(grid.bounds().center(), 1.3, 0.6));
  if constexpr (Grid::kSize >= 4) {
    table.set(0, Vec2::Zero());
    table.set(Grid::kSize / 2, Vec2(1e-300, -1e-300));
    table.set(Grid::kSize - 1, Vec2(1e300, -3e299));
    table.set(1, Vec2(-1e-3, 0.0));
  }
  return table;
}

template <typename Grid>
da::WallMask wallLine(const Grid& grid) {
  da::WallMask mask(Grid::kSize);
  for (int cell : grid.lineOfCells(grid.center(0), grid.center(Grid::kSize - 1)))
    mask.raise(cell, Vec2(0.001, -0.002));
  mask.raise(Grid::kSize - 1, Vec2(0.05, 0.0));  // outside its cell: the wall is clamped
  return mask;
}

}  // namespace batched_tick

// The block loop on every kind of array size: 64 (one block), 35 (a partial block with a
// packet tail), 144 (two blocks and a tail), 1; hex and square.
template <typename Grid>
class BatchedTickSizes : public ::testing::Test {};
using BatchedTickSizeGrids =
    ::testing::Types<da::HexGrid<8, 8>, da::SquareGrid<8, 8>, da::HexGrid<5, 7>,
                     da::SquareGrid<12, 12>, da::HexGrid<1, 1>>;
TYPED_TEST_SUITE(BatchedTickSizes, BatchedTickSizeGrids);
// Every field, trajectory, workspace and option on the sizes that reach every part of a block
// (a full block, a partial one with a packet tail, a lone delta); each controller type is
// compiled once per grid, so this set is kept to three (all five grids here too cost 91
// against 67 CPU s to compile with g++ -O3, for two 64-delta arrays whose single full block
// the 144-delta array's first two blocks already are).
template <typename Grid>
class BatchedTick : public ::testing::Test {};
using BatchedTickGrids =
    ::testing::Types<da::HexGrid<5, 7>, da::SquareGrid<12, 12>, da::HexGrid<1, 1>>;
TYPED_TEST_SUITE(BatchedTick, BatchedTickGrids);

TYPED_TEST(BatchedTickSizes, AttractorAndUniformOnEveryPartition) {
  using Grid = TypeParam;
  const Grid grid;
  // The attractor's centre on a delta: a zero field there.
  const da::RadialAttractor attractor(grid.center(Grid::kSize / 2), 2.0, 1.5);
  batched_tick::expectTicksEqualReference(
      da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor>(
          grid, da::TwoPhase{}, da::Ellipse{}, attractor),
      "2-phase attractor");
  if constexpr (Grid::supportsPhases(3)) {
    batched_tick::expectTicksEqualReference(
        da::ArrayController<Grid, da::ThreePhase, da::Ellipse, da::RadialAttractor>(
            grid, da::ThreePhase{}, da::Ellipse{}, attractor),
        "3-phase attractor");
  }
  batched_tick::expectTicksEqualReference(
      da::ArrayController<Grid, da::FourPhase, da::GaussianZTrajectory<10>, da::UniformField>(
          grid, da::FourPhase{}, da::GaussianZTrajectory<10>::fromEllipse(da::Ellipse{}),
          da::UniformField::fromAngle(0.7, 0.04)),
      "4-phase uniform, Gaussian z");
}

TYPED_TEST(BatchedTick, StrokesLimitedByTheCellAndClampsInZ) {
  using Grid = TypeParam;
  const Grid grid;
  // A 5 cm stroke in a 3.75 cm cell: the workspace's reach limits the strokes; a 2 cm lift
  // beyond the 1.5 cm ceiling and floor: z clamps on both; carry height and base offsets.
  da::ControllerOptions opt;
  opt.restHeight = 0.03;
  opt.cellMargin = 0.002;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::TwistField> c(
      grid, da::TwoPhase{}, da::Ellipse({0.05, 0.02, 0.4}),
      da::TwistField(Vec2(0.02, -0.01), 1.5, grid.bounds().center()), opt);
  da::PointMatrix offsets = da::PointMatrix::Zero(Grid::kSize, 3);
  for (int i = 0; i < Grid::kSize; ++i)
    offsets.row(i) << 1e-4 * (i % 3), -2e-4 * (i % 2), 1e-3 * (i % 5);
  c.setBaseOffsets(offsets);
  EXPECT_GT(batched_tick::expectTicksEqualReference(c, "reach-limited twist"), 0);
  if constexpr (Grid::supportsPhases(3)) {
    opt.carryHeight = 0.004;
    da::ArrayController<Grid, da::ThreePhase, da::GaussianZTrajectory<10>, da::GridTableField<Grid>>
        t(grid, da::ThreePhase{},
          da::GaussianZTrajectory<10>::fromEllipse(da::Ellipse({0.02, 0.008, 0.5})),
          batched_tick::awkwardTable(grid), opt);
    batched_tick::expectTicksEqualReference(t, "3-phase table with zeros and huge entries");
  }
}

TYPED_TEST(BatchedTick, WallsFaultsAndPerPointFields) {
  using Grid = TypeParam;
  const Grid grid;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::WithWalls<da::RadialAttractor>> w(
      grid, da::TwoPhase{}, da::Ellipse({0.03, 0.02, 0.5}),
      da::withWalls(da::RadialAttractor(grid.bounds().center()), batched_tick::wallLine(grid)));
  da::FaultSet faults(Grid::kSize);
  faults.set(Grid::kSize - 1, da::DeltaFault::dead());
  if (Grid::kSize > 3) faults.set(2, da::DeltaFault::stuck(Vec3(0.0, 0.0, 0.01)));
  w.setFaultMask(faults);
  batched_tick::expectTicksEqualReference(w, "walls and faults");
  // A field without a batched velocities(): the per-point fallback.
  da::PoseFeedback pose(da::Pose2(grid.bounds().center().x(), grid.bounds().center().y(), 1.0),
                        0.05, 0.07);
  pose.measure(da::Pose2(0.01, 0.02, -0.5));
  static_assert(!da::has_batch_velocities_v<da::PoseFeedback>);
  batched_tick::expectTicksEqualReference(
      da::ArrayController<Grid, da::FourPhase, da::Ellipse, da::PoseFeedback>(grid, da::FourPhase{},
                                                                              da::Ellipse{}, pose),
      "pose feedback (per point)");
  // A sum of a batched and a per-point field, probed.
  da::ProbeOptions probe;
  probe.seed = 9;
  const auto field =
      da::probed(da::sum(da::TwistField::rotation(Vec2(0.1, 0.1), 0.4), pose), probe);
  batched_tick::expectTicksEqualReference(
      da::ArrayController<Grid, da::TwoPhase, da::GaussianZTrajectory<10>,
                          std::decay_t<decltype(field)>>(
          grid, da::TwoPhase{}, da::GaussianZTrajectory<10>::fromEllipse(da::Ellipse{}), field),
      "probed sum");
}

TYPED_TEST(BatchedTick, ARobotWorkspaceWithoutBatchedClamp) {
  using Grid = TypeParam;
  if constexpr (Grid::kSize <= 64) {
    const Grid grid;
    const da::LinearDelta robot;
    using W = da::RobotWorkspace<da::LinearDelta, da::CellPrismWorkspace<Grid>>;
    static_assert(!da::has_batch_clamp_v<W>);
    W ws(robot, Grid::kSize, robot.homePosition(),
         da::CellPrismWorkspace<Grid>(grid, -0.004, 0.006));
    da::ControllerOptions opt;
    opt.wallHeight = 0.005;  // under the prism's 6 mm ceiling
    da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor, W> c(
        grid, da::TwoPhase{}, da::Ellipse({0.02, 0.008, 0.5}),
        da::RadialAttractor(grid.bounds().center()), ws, opt);
    EXPECT_GT(batched_tick::expectTicksEqualReference(c, "robot workspace", true), 0);
  }
}

TEST(BatchedTickErrors, ANonFiniteFieldStillNamesItsDelta) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  // A user's field that gives NaN at one delta: its block goes one delta at a time and the
  // error names the delta, as before.
  struct NanAt {
    int bad;
    Vec2 velocity(int i, const Vec2&) const {
      return i == bad ? Vec2(da::test::kNaN, 0.0) : Vec2(0.01, 0.0);
    }
  };
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, NanAt> n(grid, da::TwoPhase{}, da::Ellipse{},
                                                                NanAt{37});
  da::PointMatrix p = n.makeSetpointMatrix();
  da::test::expectInvalid([&] { n.setpoints(0.1, p); }, "field velocity at delta 37");
}
