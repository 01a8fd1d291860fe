// ArrayController: every setpoint against the formula it implements, for both topologies.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/kinematics/kinematics.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;
using da::Vec3;

namespace {
const da::Ellipse kEllipse({0.008, 0.004, 0.5});

// The setpoint of delta i, computed independently from the documented formula.
template <typename Controller>
Vec3 expectedSetpoint(const Controller& c, int i, double t) {
  const Vec2 center = c.grid().center(i);
  const Vec2 v = c.field().velocity(i, center);
  const double omega = da::kTwoPi / c.period();
  const double speed = v.norm();
  Vec2 u(1, 0);
  double stroke = 0;
  if (speed > 0) {
    u = v / speed;
    stroke = std::min({speed / omega, c.trajectory().stroke(), c.grid().cellReach(u)});
  }
  const double phi = c.partition().phaseOffset(c.group(i));
  const auto s = da::tipState(c.trajectory(), t, phi, u, stroke);
  return Vec3(center.x(), center.y(), c.options().restHeight) + s.p;
}
}  // namespace

template <typename Grid>
class ControllerOnGrid : public ::testing::Test {};
using Grids = ::testing::Types<da::HexGrid<8, 8>, da::SquareGrid<8, 8>, da::HexGrid<1, 1>,
                               da::SquareGrid<3, 5>>;
TYPED_TEST_SUITE(ControllerOnGrid, Grids);

TYPED_TEST(ControllerOnGrid, AttractorSetpointsFollowTheFormula) {
  const TypeParam grid;
  da::ControllerOptions opt;
  opt.restHeight = 0.02;
  da::ArrayController<TypeParam, da::TwoPhase, da::Ellipse, da::RadialAttractor> c(
      grid, da::TwoPhase{}, kEllipse, da::RadialAttractor(Vec2(0.11, 0.09), 1.2, 0.8), opt);
  da::PointMatrix p = c.makeSetpointMatrix();
  for (double t : {0.0, 0.013, 0.26, 1.7}) {
    const auto report = c.setpoints(t, p);
    EXPECT_EQ(report.clamped, 0);
    for (int i = 0; i < TypeParam::kSize; ++i)
      EXPECT_TRUE(p.row(i).transpose().isApprox(expectedSetpoint(c, i, t), 1e-12))
          << "delta " << i << " t " << t << ": " << p.row(i) << " vs "
          << expectedSetpoint(c, i, t).transpose();
  }
}

TYPED_TEST(ControllerOnGrid, VelocitiesAreTheTimeDerivativeOfTheSetpoints) {
  const TypeParam grid;
  da::ArrayController<TypeParam, da::PhasePartition<4>, da::Ellipse, da::RadialAttractor> c(
      grid, da::PhasePartition<4>{}, kEllipse, da::RadialAttractor(Vec2(0.05, 0.2), 3.0, 1.0));
  da::PointMatrix p = c.makeSetpointMatrix(), v = p, pp = p, pm = p;
  const double h = 1e-6;
  for (double t : {0.04, 0.31, 0.77}) {
    c.setpoints(t, p, v);
    c.setpoints(t + h, pp);
    c.setpoints(t - h, pm);
    const da::PointMatrix fd = (pp - pm) / (2 * h);
    EXPECT_LT((fd - v).cwiseAbs().maxCoeff(), 1e-6);
    da::PointMatrix p2 = p;
    c.setpoints(t, p2);
    EXPECT_EQ(p, p2);  // the velocity overload writes the same positions
  }
}

TYPED_TEST(ControllerOnGrid, UniformFieldMovesEachGroupAsOne) {
  const TypeParam grid;
  da::ArrayController<TypeParam, da::TwoPhase, da::Ellipse, da::UniformField> c(
      grid, da::TwoPhase{}, kEllipse, da::UniformField::fromAngle(0.4, 1.0));
  da::PointMatrix p = c.makeSetpointMatrix();
  c.setpoints(0.1, p);
  for (int i = 0; i < TypeParam::kSize; ++i) {
    const Vec3 local = p.row(i).transpose() - c.restPoint(i);
    const Vec3 first = p.row(0).transpose() - c.restPoint(0);
    if (c.group(i) == c.group(0)) {
      EXPECT_TRUE(local.isApprox(first, 1e-12));
    }
    // A saturated uniform field moves every delta the full stroke along 0.4 rad.
    const double along = local.head<2>().dot(Vec2(std::cos(0.4), std::sin(0.4)));
    EXPECT_NEAR(local.head<2>().norm(), std::abs(along), 1e-12);
  }
}

TEST(ArrayController, ClassTemplateArgumentDeductionGivesTheSpelledOutType) {
  const da::HexGrid<8, 8> grid;
  da::ArrayController controller(grid, da::TwoPhase{}, da::Ellipse{},
                                 da::RadialAttractor(Vec2(0.1, 0.1), 2, 2));
  static_assert(
      std::is_same_v<
          decltype(controller),
          da::ArrayController<da::HexGrid<8, 8>, da::TwoPhase, da::Ellipse, da::RadialAttractor,
                              da::CellPrismWorkspace<da::HexGrid<8, 8>>>>);
  EXPECT_EQ(controller.grid().spacing(), grid.spacing());
}

TEST(ArrayController, StrokeSaturatesAtTheCellAndEverythingStaysInItsPrism) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  // A stroke far beyond the cell: the workspace must limit it, direction by direction.
  const da::Ellipse big({0.05, 0.004, 0.5});
  da::ArrayController<Grid, da::ThreePhase, da::Ellipse, da::RadialAttractor> c(
      grid, da::ThreePhase{}, big, da::RadialAttractor(Vec2(0.13, 0.12), 50.0, 50.0));
  da::PointMatrix p = c.makeSetpointMatrix();
  double largest = 0;
  for (int k = 0; k < 40; ++k) {
    const auto report = c.setpoints(k * 0.0127, p);
    EXPECT_EQ(report.clamped, 0);  // saturation, not clamping, keeps the stroke inside
    for (int i = 0; i < Grid::kSize; ++i) {
      const Vec3 local = p.row(i).transpose() - c.restPoint(i);
      EXPECT_TRUE(grid.cellContainsLocal(local.head<2>()));
      EXPECT_LE(std::abs(local.z()), 0.004 + 1e-15);
      largest = std::max(largest, local.head<2>().norm());
    }
  }
  EXPECT_GT(largest, 0.95 * grid.cellInradius());  // it does use the whole cell
}

TEST(ArrayController, StrokeGrowsWithDistanceFromTheAttractorUntilItSaturates) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  const Vec2 goal = grid.center(grid.index(4, 4));
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> c(
      grid, da::TwoPhase{}, kEllipse, da::RadialAttractor(goal, 1.0, 1.0));
  da::PointMatrix p = c.makeSetpointMatrix();
  // At phase 0 the horizontal offset is -stroke along u: its length is the stroke.
  c.setpoints(0.0, p);
  const double omega = da::kTwoPi / kEllipse.period();
  for (int i = 0; i < Grid::kSize; ++i) {
    const double dist = (grid.center(i) - goal).norm();
    const double stroke = (p.row(i).head<2>().transpose() - grid.center(i)).norm();
    const double phaseH = std::abs(kEllipse.sample(c.partition().phaseOffset(c.group(i))).h);
    EXPECT_NEAR(stroke, std::min(dist / omega, kEllipse.stroke()) * phaseH, 1e-12);
  }
}

TEST(ArrayController, WallDeltasStandStillAtTheWallHeight) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  const auto line = grid.lineOfCells(grid.center(grid.index(0, 3)), grid.center(grid.index(7, 3)));
  da::WallMask mask = da::WallMask::fromCells(grid, line);
  mask.raise(grid.index(0, 0), Vec2(0.003, 0.001));
  da::ControllerOptions opt;
  opt.wallHeight = 0.01;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::WithWalls<da::RadialAttractor>> c(
      grid, da::TwoPhase{}, kEllipse,
      da::withWalls(da::RadialAttractor(grid.center(grid.index(3, 6))), mask), opt);
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  for (double t : {0.0, 0.1, 0.33}) {
    const auto report = c.setpoints(t, p, v);
    EXPECT_EQ(report.raised, static_cast<int>(line.size()) + 1);
    for (int i : line) {
      EXPECT_TRUE(
          p.row(i).transpose().isApprox(Vec3(grid.center(i).x(), grid.center(i).y(), 0.01)));
      EXPECT_TRUE(v.row(i).isZero());
    }
    EXPECT_TRUE(p.row(0).transpose().isApprox(Vec3(0.003, 0.001, 0.01)));
  }
  // A wall height outside the workspace is refused.
  opt.wallHeight = 0.5;
  da::test::expectInvalid(
      [&] {
        da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::WithWalls<da::RadialAttractor>>(
            grid, da::TwoPhase{}, kEllipse, da::withWalls(da::RadialAttractor(), mask), opt);
      },
      "options.wallHeight must lie inside the workspace, got 0.5");
  // Replacing the mask by one of the wrong size is caught at the next tick.
  c.field().mask() = da::WallMask(10);
  da::test::expectInvalid([&] { c.setpoints(0.0, p); }, "wall mask has 10 deltas, grid has 64");
}

TEST(ArrayController, BaseOffsetsShiftTheWholeWorkspace) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> c(
      grid, da::TwoPhase{}, kEllipse, da::RadialAttractor(Vec2(0.1, 0.1)));
  da::PointMatrix before = c.makeSetpointMatrix(), after = before;
  c.setpoints(0.2, before);
  const da::PointMatrix defects = da::drawBaseZOffsets(Grid::kSize, 0.004, 17);
  EXPECT_LE(defects.col(2).cwiseAbs().maxCoeff(), 0.001);
  EXPECT_GT(defects.col(2).cwiseAbs().maxCoeff(), 0.0008);
  EXPECT_TRUE(defects.leftCols<2>().isZero());
  EXPECT_EQ(defects, da::drawBaseZOffsets(Grid::kSize, 0.004, 17));
  EXPECT_NE(defects, da::drawBaseZOffsets(Grid::kSize, 0.004, 18));
  c.setBaseOffsets(defects);
  c.setpoints(0.2, after);
  EXPECT_LT((after - before - defects).cwiseAbs().maxCoeff(), 1e-15);
  da::test::expectInvalid([&] { c.setBaseOffsets(da::PointMatrix::Zero(3, 3)); },
                          "ArrayController::setBaseOffsets: offsets must be 64 x 3, got 3 x 3");
  da::PointMatrix nan = defects;
  nan(5, 2) = da::test::kNaN;
  da::test::expectInvalid([&] { c.setBaseOffsets(nan); }, "offsets must be finite");
}

TEST(ArrayController, ProfilesBeyondTheWorkspaceAreClampedAndCounted) {
  using Grid = da::SquareGrid<4, 4>;
  using Traj = da::GaussianZTrajectory<6>;
  Traj::Profile::Weights w;
  w << 0.0, 0.03, 0.0, -0.001, 0.0, 0.0;  // 3 cm lift: above the default 1.5 cm ceiling
  const Traj traj(kEllipse, Traj::Profile(w));
  da::ArrayController<Grid, da::FourPhase, Traj, da::UniformField> c(
      Grid{}, da::FourPhase{}, traj, da::UniformField(Vec2(1.0, 0.0)));
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  // Group 0 at psi = 2 pi / 6 sits on the tall weight.
  const auto report = c.setpoints(c.period() / 6.0, p, v);
  EXPECT_GT(report.clamped, 0);
  for (int i = 0; i < Grid::kSize; ++i) {
    EXPECT_LE(p(i, 2), c.options().zMax + 1e-15);
    if (std::abs(p(i, 2) - c.options().zMax) < 1e-15) {
      EXPECT_EQ(v(i, 2), 0.0);
    }
  }
}

TEST(ArrayController, LargeTimesKeepTheirPrecision) {
  using Grid = da::HexGrid<4, 4>;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> c(
      Grid{}, da::TwoPhase{}, kEllipse, da::RadialAttractor(Vec2(0.05, 0.05)));
  da::PointMatrix a = c.makeSetpointMatrix(), b = a;
  c.setpoints(0.1234, a);
  c.setpoints(0.1234 + 1e6 * c.period(), b);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ArrayController, WorksOnAHundredByHundredArray) {
  using Grid = da::HexGrid<100, 100>;
  const Grid grid;
  da::ArrayController<Grid, da::FourPhase, da::Ellipse, da::RadialAttractor> c(
      grid, da::FourPhase{}, kEllipse, da::RadialAttractor(grid.center(5050)));
  da::PointMatrix p = c.makeSetpointMatrix();
  c.setpoints(0.3, p);
  EXPECT_TRUE(p.allFinite());
  for (int i : {0, 4999, 9999})
    EXPECT_TRUE(p.row(i).transpose().isApprox(expectedSetpoint(c, i, 0.3), 1e-12));
}

namespace {
struct NaNField {
  Vec2 velocity(int i, const Vec2&) const {
    return i == 3 ? Vec2(da::test::kNaN, 0.0) : Vec2(0.1, 0.0);
  }
};
// Finite but huge: 1e200 m/s along (3, 4), whose squares overflow a double.
struct HugeField {
  Vec2 velocity(int, const Vec2&) const { return Vec2(3e200, 4e200); }
};
struct InfiniteField {
  Vec2 velocity(int i, const Vec2&) const {
    return i == 2 ? Vec2(0.0, -da::test::kInf) : Vec2(0.1, 0.0);
  }
};
// An ellipse whose z turns NaN in the second half of the cycle (a broken user trajectory).
struct NaNTrajectory {
  da::Ellipse e = kEllipse;
  da::CycleSample sample(double psi) const {
    da::CycleSample s = e.sample(psi);
    if (std::sin(psi) < 0.0) s.z = da::test::kNaN;
    return s;
  }
  double period() const { return e.period(); }
  double stroke() const { return e.stroke(); }
};
}  // namespace

TEST(ArrayController, FiniteHugeFieldVelocitiesSaturateTheStrokeAlongTheirDirection) {
  using Grid = da::HexGrid<4, 4>;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, HugeField> huge(Grid{}, da::TwoPhase{},
                                                                       kEllipse, HugeField{});
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField> unit(
      Grid{}, da::TwoPhase{}, kEllipse, da::UniformField(Vec2(0.3, 0.4)));
  da::PointMatrix p = huge.makeSetpointMatrix(), q = unit.makeSetpointMatrix();
  // 0.5 m/s saturates the stroke too, along the same direction: the same setpoints.
  for (double t : {0.0, 0.07, 0.19}) {
    ASSERT_NO_THROW(huge.setpoints(t, p));
    unit.setpoints(t, q);
    EXPECT_TRUE(p.allFinite());
    EXPECT_LT((p - q).cwiseAbs().maxCoeff(), 1e-15) << "t " << t;
  }
}

TEST(ArrayController, RejectsBadInput) {
  using Grid = da::HexGrid<4, 4>;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> c(
      Grid{}, da::TwoPhase{}, kEllipse, da::RadialAttractor());
  da::PointMatrix p = c.makeSetpointMatrix();
  da::test::expectInvalid([&] { c.setpoints(da::test::kNaN, p); },
                          "ArrayController::setpoints: time t (s) must be finite");
  da::PointMatrix small(3, 3);
  da::test::expectInvalid([&] { c.setpoints(0.0, small); }, "positions must be 16 x 3, got 3 x 3");
  Eigen::MatrixXd badV(16, 2);
  da::test::expectInvalid([&] { c.setpoints(0.0, p, badV); }, "velocities must be 16 x 3");
  da::test::expectInvalid([&] { c.group(16); }, "ArrayController::group: index");

  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, NaNField> n(Grid{}, da::TwoPhase{}, kEllipse,
                                                                   NaNField{});
  da::test::expectInvalid([&] { n.setpoints(0.0, p); }, "field velocity at delta 3 is not finite");
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, InfiniteField> inf(
      Grid{}, da::TwoPhase{}, kEllipse, InfiniteField{});
  da::test::expectInvalid([&] { inf.setpoints(0.0, p); },
                          "field velocity at delta 2 is not finite: (   0 -inf) m/s");
  da::ArrayController<Grid, da::TwoPhase, NaNTrajectory, da::UniformField> broken(
      Grid{}, da::TwoPhase{}, NaNTrajectory{}, da::UniformField(Vec2(0.01, 0.0)));
  da::test::expectInvalid([&] { broken.setpoints(0.125, p); },
                          "ArrayController::setpoints: the trajectory's sample for phase group 1");

  da::ControllerOptions opt;
  opt.zMin = 0.01;
  da::test::expectInvalid(
      [&] {
        da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField>(
            Grid{}, da::TwoPhase{}, kEllipse, da::UniformField{}, opt);
      },
      "CellPrismWorkspace: expected zMin <= 0 <= zMax");
  opt = {};
  opt.cellMargin = 1.0;
  da::test::expectInvalid(
      [&] {
        da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField>(
            Grid{}, da::TwoPhase{}, kEllipse, da::UniformField{}, opt);
      },
      "CellPrismWorkspace: margin");
  opt = {};
  opt.restHeight = da::test::kInf;
  da::test::expectInvalid(
      [&] {
        da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField>(
            Grid{}, da::TwoPhase{}, kEllipse, da::UniformField{}, opt);
      },
      "options.restHeight");
}

TEST(ArrayController, WritesIntoAnyMatrixOfTheRightShape) {
  using Grid = da::SquareGrid<2, 2>;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField> c(
      Grid{}, da::TwoPhase{}, kEllipse, da::UniformField{});
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> fixedRowMajor;
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(10, 3);
  da::PointMatrix ref = c.makeSetpointMatrix();
  c.setpoints(0.2, ref);
  c.setpoints(0.2, fixedRowMajor);
  c.setpoints(0.2, big.middleRows(3, 4));
  EXPECT_TRUE(fixedRowMajor.isApprox(ref));
  EXPECT_TRUE(big.middleRows(3, 4).isApprox(ref));
  EXPECT_TRUE(big.topRows(3).isZero());
}

namespace controller_clamp_velocity {
// d/dh clamp(p + h v) at h = 0+ by Richardson extrapolation of one-sided differences.
template <typename W>
Vec3 clampDerivative(const W& w, int i, const Vec3& p, const Vec3& v, double h) {
  auto clamped = [&](Vec3 q) {
    w.clamp(i, q);
    return q;
  };
  const Vec3 c = clamped(p);
  return 2.0 * (clamped(Vec3(p + 0.5 * h * v)) - c) / (0.5 * h) -
         (clamped(Vec3(p + h * v)) - c) / h;
}
}  // namespace controller_clamp_velocity

// The clamped branch of a tick: a robot's reachable set intersected with a low prism, so that
// setpoints are pulled in by the robot and clipped by the ceiling, alone and at once. The
// velocity of a clamped setpoint must be the derivative of the clamped path, that is of
// clamp(p + h v) for the unclamped offset p and its velocity v.
TEST(ArrayController, ClampedVelocitiesAreTheDerivativeOfTheClampedPath) {
  using Grid = da::HexGrid<4, 4>;
  using Prism = da::CellPrismWorkspace<Grid>;
  using Real = da::RobotWorkspace<da::RotaryDelta, Prism>;
  const Grid grid;
  const da::RotaryDelta robot;
  da::ControllerOptions options;
  options.zMax = 0.006;
  options.wallHeight = 0.005;
  const da::Ellipse big({0.030, 0.012, 0.5});
  const auto field = da::UniformField::fromAngle(0.3, 1.0);
  const Real ws(robot, Grid::kSize, robot.homePosition(), Prism(grid, options.zMin, options.zMax));
  const da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField, Real> c(
      grid, da::TwoPhase{}, big, field, ws, options);
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  const double omega = da::kTwoPi / c.period();
  const Vec2 u(std::cos(0.3), std::sin(0.3));
  int clamped = 0, ceiling = 0, pulled = 0;
  for (int k = 0; k < 24; ++k) {
    const double t = c.period() * (k + 0.37) / 24;
    c.setpoints(t, p, v);
    for (int i = 0; i < Grid::kSize; ++i) {
      const double stroke = std::min({1.0 / omega, big.stroke(), ws.maxStroke(i, u)});
      const auto s = da::tipState(big, t, c.partition().phaseOffset(c.group(i)), u, stroke);
      Vec3 q = s.p;
      if (!ws.clamp(i, q)) continue;
      ++clamped;
      ceiling += s.p.z() > options.zMax;
      pulled += q.z() < std::min(s.p.z(), options.zMax);  // the robot moved it further
      const Vec3 got = v.row(i).transpose();
      EXPECT_LT((p.row(i).transpose() - c.restPoint(i) - q).norm(), 1e-15);
      const Vec3 fd =
          controller_clamp_velocity::clampDerivative(ws, i, s.p, s.v, 3e-5 / s.v.norm());
      EXPECT_LT((got - fd).norm(), 2e-3 * s.v.norm())
          << "delta " << i << " t " << t << ": offset " << s.p.transpose() << " velocity "
          << s.v.transpose() << ", controller " << got.transpose() << ", finite differences "
          << fd.transpose();
    }
  }
  EXPECT_GT(clamped, 50);
  EXPECT_GT(ceiling, 10);
  EXPECT_GT(pulled, 10);
}
