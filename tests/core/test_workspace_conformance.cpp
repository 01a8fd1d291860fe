// One conformance suite for every Workspace model (the contract in
// deltaarray/core/workspace_traits.hpp): clamp keeps inside points, clamped points are inside
// and on the boundary, clamp is idempotent, maxStroke is the boundary along its direction, and
// clampVelocity is the derivative of the clamp (finite differences of clamp(p + h v) as the
// oracle), on faces, at corners of two faces (a cell vertex, a wall and the ceiling) and
// outside.
#include <deltaarray/control/workspace.hpp>
#include <deltaarray/core/random.hpp>
#include <deltaarray/core/workspace_traits.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/kinematics/kinematics.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;
using da::Vec3;

namespace workspace_conformance {

using HexPrism = da::CellPrismWorkspace<da::HexGrid<4, 4>>;
using SquarePrism = da::CellPrismWorkspace<da::SquareGrid<3, 3>>;
using RotaryReach = da::RobotWorkspace<da::RotaryDelta>;
using LinearInPrism = da::RobotWorkspace<da::LinearDelta, HexPrism>;

// How to build each model, the length scale of its workspace (m) for sampling points, and the
// step and accuracy of its clamp's finite differences (m for |v| = 1; relative to |v|): the
// robot workspaces bisect to 1e-9 m, the prisms are exact.
template <typename W>
struct Case;
template <>
struct Case<HexPrism> {
  static HexPrism make() { return HexPrism(da::HexGrid<4, 4>(0.0375), -0.006, 0.009, 0.002); }
  static constexpr double kScale = 0.02, kFdStep = 2e-6, kFdTolerance = 1e-7;
};
template <>
struct Case<SquarePrism> {
  static SquarePrism make() { return SquarePrism(da::SquareGrid<3, 3>(0.03), -0.01, 0.0); }
  static constexpr double kScale = 0.02, kFdStep = 2e-6, kFdTolerance = 1e-7;
};
template <>
struct Case<da::UnboundedWorkspace> {
  static da::UnboundedWorkspace make() { return {}; }
  static constexpr double kScale = 0.02, kFdStep = 2e-6, kFdTolerance = 1e-12;
};
template <>
struct Case<RotaryReach> {
  static RotaryReach make() {
    const da::RotaryDelta robot;
    return RotaryReach(robot, 3, robot.homePosition());
  }
  static constexpr double kScale = 0.06, kFdStep = 3e-5, kFdTolerance = 2e-3;
};
template <>
struct Case<LinearInPrism> {
  static LinearInPrism make() {
    const da::LinearDelta robot;
    return LinearInPrism(robot, 3, robot.homePosition(),
                         HexPrism(da::HexGrid<4, 4>(0.0375), -0.002, 0.003));
  }
  static constexpr double kScale = 0.03, kFdStep = 3e-5, kFdTolerance = 2e-3;
};

// Horizontal unit directions every 15 degrees: they include the vertices of hexagonal (30 +
// 60 k degrees) and square (45 + 90 k degrees) cells, where two faces meet.
std::vector<Vec2> directions() {
  std::vector<Vec2> out;
  for (int k = 0; k < 24; ++k)
    out.emplace_back(std::cos(k * da::kPi / 12.0), std::sin(k * da::kPi / 12.0));
  return out;
}

template <typename W>
Vec3 clamped(const W& w, int i, Vec3 p) {
  w.clamp(i, p);
  return p;
}

// d/dh clamp(p + h v) at h = 0+ by Richardson extrapolation of one-sided differences.
template <typename W>
Vec3 clampDerivative(const W& w, int i, const Vec3& p, const Vec3& v, double h) {
  const Vec3 c = clamped(w, i, p);
  const Vec3 d1 = (clamped(w, i, Vec3(p + h * v)) - c) / h;
  const Vec3 d2 = (clamped(w, i, Vec3(p + 0.5 * h * v)) - c) / (0.5 * h);
  return 2.0 * d2 - d1;
}

// Points on the boundary: far points pulled in by the clamp, along every direction and at
// several heights, so that walls, vertices, the floor and the ceiling all appear, alone and
// together.
template <typename W>
std::vector<Vec3> boundaryPoints(const W& w, int i) {
  std::vector<Vec3> out;
  const double s = Case<W>::kScale;
  for (const Vec2& u : directions()) {
    for (double z : {0.0, 0.3, -0.3, 2.0, -2.0}) {
      Vec3 p(3.0 * s * u.x(), 3.0 * s * u.y(), z * s);
      if (w.clamp(i, p)) out.push_back(p);
    }
    for (double z : {2.0, -2.0}) {  // the floor and ceiling inside the walls
      Vec3 p(0.1 * s * u.x(), 0.1 * s * u.y(), z * s);
      if (w.clamp(i, p)) out.push_back(p);
    }
  }
  return out;
}

std::vector<Vec3> testVelocities(const Vec3& p) {
  std::vector<Vec3> out = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(),       -Vec3::UnitY(),
                           Vec3::UnitZ(), -Vec3::UnitZ(), Vec3(0.3, -0.8, 0.5)};
  if (p.norm() > 0.0) {
    out.push_back(p.normalized());   // straight out along the pull direction
    out.push_back(-p.normalized());  // straight back in
    // Along the wall: horizontal and perpendicular to the horizontal offset.
    out.push_back(Vec3(-p.y(), p.x(), 0.0).normalized() + 0.2 * Vec3::UnitZ());
  }
  da::Rng rng(static_cast<std::uint64_t>(1000 + out.size()));
  for (int k = 0; k < 4; ++k)
    out.push_back(Vec3(rng.normal(), rng.normal(), rng.normal()).normalized());
  return out;
}

}  // namespace workspace_conformance

template <typename W>
class WorkspaceConformance : public ::testing::Test {
 protected:
  using Case = workspace_conformance::Case<W>;
  W ws = Case::make();
  static constexpr int kDelta = 1;
};

using WorkspaceTypes =
    ::testing::Types<workspace_conformance::HexPrism, workspace_conformance::SquarePrism,
                     da::UnboundedWorkspace, workspace_conformance::RotaryReach,
                     workspace_conformance::LinearInPrism>;
TYPED_TEST_SUITE(WorkspaceConformance, WorkspaceTypes);

TYPED_TEST(WorkspaceConformance, SatisfiesTheWorkspaceTrait) {
  static_assert(da::is_workspace_v<TypeParam>);
  da::assertWorkspace<TypeParam>();
#ifdef __cpp_concepts
  static_assert(da::concepts::Workspace<TypeParam>);
#endif
  static_assert(!da::is_workspace_v<int>);
}

TYPED_TEST(WorkspaceConformance, ClampOfAnInsidePointIsThePoint) {
  const auto& w = this->ws;
  const int i = this->kDelta;
  Vec3 rest = Vec3::Zero();
  EXPECT_FALSE(w.clamp(i, rest));
  EXPECT_EQ(rest, Vec3::Zero());
  for (const Vec2& u : workspace_conformance::directions()) {
    const double s = std::min(w.maxStroke(i, u), TestFixture::Case::kScale);
    for (double f : {0.25, 0.5, 0.999}) {
      Vec3 p(f * s * u.x(), f * s * u.y(), 0.0);
      const Vec3 before = p;
      EXPECT_FALSE(w.clamp(i, p)) << "u " << u.transpose() << " f " << f;
      EXPECT_EQ(p, before);
    }
  }
}

TYPED_TEST(WorkspaceConformance, ClampIsIdempotentAndItsPointsLieOnTheBoundary) {
  const auto& w = this->ws;
  const int i = this->kDelta;
  da::Rng rng(7);
  int moved = 0;
  for (int n = 0; n < 300; ++n) {
    const double s = TestFixture::Case::kScale * (n % 3 == 0 ? 0.3 : 2.0);
    const Vec3 p(s * rng.normal(), s * rng.normal(), s * rng.normal());
    Vec3 c = p;
    const bool changed = w.clamp(i, c);
    EXPECT_EQ(changed, c != p);
    Vec3 again = c;
    EXPECT_FALSE(w.clamp(i, again)) << "clamp(" << p.transpose() << ") = " << c.transpose();
    EXPECT_EQ(again, c);
    if (!changed) continue;
    ++moved;
    // On the boundary, not inside: a point next to it is outside.
    const double e = 1e-7 * TestFixture::Case::kScale;
    bool boundary = false;
    for (const Vec3& step :
         {Vec3(e * c.normalized()), Vec3(e * (p - c).normalized()), Vec3(e * Vec3::UnitX()),
          Vec3(-e * Vec3::UnitX()), Vec3(e * Vec3::UnitY()), Vec3(-e * Vec3::UnitY()),
          Vec3(e * Vec3::UnitZ()), Vec3(-e * Vec3::UnitZ())}) {
      Vec3 next = c + step;
      boundary = boundary || w.clamp(i, next);
    }
    EXPECT_TRUE(boundary) << "clamp(" << p.transpose() << ") = " << c.transpose()
                          << " lies strictly inside";
  }
  if (!std::is_same_v<TypeParam, da::UnboundedWorkspace>) {
    EXPECT_GT(moved, 100);
  }
}

TYPED_TEST(WorkspaceConformance, MaxStrokeIsTheBoundaryAlongItsDirection) {
  const auto& w = this->ws;
  const int i = this->kDelta;
  for (const Vec2& u : workspace_conformance::directions()) {
    const double s = w.maxStroke(i, u);
    EXPECT_GT(s, 0.0);
    if (!std::isfinite(s)) continue;
    Vec3 in(u.x() * s * (1 - 1e-6), u.y() * s * (1 - 1e-6), 0.0);
    Vec3 out(u.x() * s * (1 + 1e-6), u.y() * s * (1 + 1e-6), 0.0);
    EXPECT_FALSE(w.clamp(i, in)) << "u " << u.transpose();
    EXPECT_TRUE(w.clamp(i, out)) << "u " << u.transpose();
    if constexpr (da::has_min_reach_v<TypeParam>) {
      EXPECT_LE(w.minReach(i), s * (1 + 1e-12));
    }
  }
}

TYPED_TEST(WorkspaceConformance, ClampVelocityInsideIsTheVelocity) {
  const auto& w = this->ws;
  const int i = this->kDelta;
  int checked = 0;
  for (const Vec2& u : workspace_conformance::directions()) {
    const double s = std::min(w.maxStroke(i, u), TestFixture::Case::kScale);
    for (double z : {0.0, -0.1 * s, 0.1 * s}) {
      const Vec3 p(0.5 * s * u.x(), 0.5 * s * u.y(), z);
      // Strictly inside: a ball around p is (a rest point on the ceiling is not).
      bool interior = true;
      for (int k = 0; k < 6; ++k) {
        Vec3 q = p + (k % 2 ? -1e-6 : 1e-6) * Vec3::Unit(k / 2);
        interior = interior && !w.clamp(i, q);
      }
      if (!interior) continue;
      ++checked;
      for (const Vec3& v : workspace_conformance::testVelocities(p))
        EXPECT_EQ(w.clampVelocity(i, p, v), v) << "p " << p.transpose() << " v " << v.transpose();
    }
  }
  EXPECT_GE(checked, 24);
}

// The branch the controller takes for a clamped setpoint: on the boundary (faces, cell
// vertices, a wall together with the floor or ceiling) and outside.
TYPED_TEST(WorkspaceConformance, ClampVelocityIsTheDerivativeOfTheClamp) {
  const auto& w = this->ws;
  const int i = this->kDelta;
  const double tol = TestFixture::Case::kFdTolerance;
  const double h = TestFixture::Case::kFdStep;
  std::vector<Vec3> points = workspace_conformance::boundaryPoints(w, i);
  const std::size_t onBoundary = points.size();
  for (std::size_t k = 0; k < onBoundary; k += 3)  // and outside, beyond boundary points
    points.push_back(1.3 * points[k] + Vec3(0.0, 0.0, 0.1 * TestFixture::Case::kScale));
  int checked = 0, changed = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec3& p = points[k];
    for (const Vec3& v : workspace_conformance::testVelocities(p)) {
      const Vec3 got = w.clampVelocity(i, p, v);
      const Vec3 fd = workspace_conformance::clampDerivative(w, i, p, v, h);
      EXPECT_LT((got - fd).norm(), tol * v.norm())
          << (k < onBoundary ? "boundary" : "outside") << " point " << p.transpose() << " v "
          << v.transpose() << ": clampVelocity " << got.transpose() << ", finite differences "
          << fd.transpose();
      ++checked;
      changed += (got - v).norm() > 1e-3;
    }
  }
  if (!std::is_same_v<TypeParam, da::UnboundedWorkspace>) {
    EXPECT_GT(checked, 300);
    EXPECT_GT(changed, checked / 3);  // the boundary branch is reached, not only inside
  }
}

TYPED_TEST(WorkspaceConformance, ClampVelocityKeepsAClampedPointInside) {
  // Moving a boundary point with its clamp velocity stays (to first order) on the workspace:
  // clamp(p + h w) = p + h w + O(h^2), where w = clampVelocity(p, v).
  const auto& w = this->ws;
  const int i = this->kDelta;
  const double h = 0.1 * TestFixture::Case::kFdStep;
  for (const Vec3& p : workspace_conformance::boundaryPoints(w, i)) {
    for (const Vec3& v : workspace_conformance::testVelocities(p)) {
      const Vec3 step = h * w.clampVelocity(i, p, v);
      const Vec3 moved = workspace_conformance::clamped(w, i, Vec3(p + step));
      EXPECT_LT((moved - p - step).norm(), 20.0 * TestFixture::Case::kFdTolerance * h)
          << "p " << p.transpose() << " v " << v.transpose();
    }
  }
}

TEST(WorkspaceConformanceInput, NonFiniteInputIsRejectedNamingTheFunction) {
  const auto prism = workspace_conformance::Case<workspace_conformance::HexPrism>::make();
  const auto robot = workspace_conformance::Case<workspace_conformance::RotaryReach>::make();
  const Vec3 bad(da::test::kNaN, 0, 0), ok(0.001, 0, 0);
  da::test::expectInvalid([&] { prism.clampVelocity(0, bad, ok); },
                          "CellPrismWorkspace::clampVelocity: offset p (m) must be finite");
  da::test::expectInvalid([&] { prism.clampVelocity(0, ok, bad); },
                          "CellPrismWorkspace::clampVelocity: velocity v (m/s)");
  da::test::expectInvalid([&] { robot.clampVelocity(0, bad, ok); },
                          "RobotWorkspace::clampVelocity: offset p (m)");
  da::test::expectInvalid([&] { robot.clampVelocity(3, ok, ok); },
                          "RobotWorkspace::clampVelocity: delta index i");
}

namespace workspace_conformance {

// Rows for the batched clamp: inside, exactly on the boundary (clamped points), within the
// clamp's edge tolerance outside it, just beyond the tolerance, far outside, at the floor and
// ceiling and just past them.
template <typename W>
std::vector<Vec3> batchRows(const W& w, int i) {
  std::vector<Vec3> out;
  da::Rng rng(17);
  const double s = Case<W>::kScale;
  for (int k = 0; k < 40; ++k)
    out.emplace_back(0.2 * s * rng.uniform(-1.0, 1.0), 0.2 * s * rng.uniform(-1.0, 1.0),
                     0.1 * s * rng.uniform(-1.0, 1.0));
  for (const Vec3& b : boundaryPoints(w, i)) {
    out.push_back(b);
    for (double f : {1.0 - 1e-9, 1.0 + 1e-13, 1.0 + 1e-9, 3.0}) {
      out.emplace_back(f * b.x(), f * b.y(), b.z());
      out.emplace_back(b.x(), b.y(), f * b.z());
    }
  }
  return out;
}

}  // namespace workspace_conformance

TYPED_TEST(WorkspaceConformance, BatchedClampEqualsClampRowByRow) {
  // The workspace's batched clamp where it has one (CellPrismWorkspace: one SIMD pass, then
  // the rows one by one), clamp() row by row otherwise: the same points, the same flags.
  const std::vector<Vec3> rows = workspace_conformance::batchRows(this->ws, this->kDelta);
  const bool bounded = rows.size() > 40;  // the unbounded workspace has no boundary points
  // Prisms ignore the delta index; the robot workspaces have three deltas.
  const int maxBlock = da::has_batch_clamp_v<TypeParam> ? 67 : 1;
  int blocks = 0, movedRows = 0, insideBlocks = 0;
  for (int n : {1, 2, 3, 5, 8, 13, 64, maxBlock}) {
    if (n > maxBlock) continue;
    for (std::size_t start = 0; start + static_cast<std::size_t>(n) <= rows.size();
         start += static_cast<std::size_t>(n)) {
      Eigen::ArrayX3d p(n, 3);
      for (int k = 0; k < n; ++k)
        p.row(k) = rows[start + static_cast<std::size_t>(k)].transpose().array();
      da::FlagArray moved = da::FlagArray::Constant(n, true);
      const int first = da::has_batch_clamp_v<TypeParam> ? 2 * n : this->kDelta;
      const int count = da::workspaceClamp(this->ws, first, p, moved);
      int expected = 0;
      for (int k = 0; k < n; ++k) {
        Vec3 q = rows[start + static_cast<std::size_t>(k)];
        const bool m = this->ws.clamp(da::has_batch_clamp_v<TypeParam> ? first + k : first, q);
        expected += m;
        EXPECT_EQ(moved(k), m) << "row " << start + static_cast<std::size_t>(k) << ", block " << n;
        for (int c = 0; c < 3; ++c)
          EXPECT_EQ(p(k, c), q(c)) << "row " << start + static_cast<std::size_t>(k);
      }
      EXPECT_EQ(count, expected);
      ++blocks;
      movedRows += expected;
      insideBlocks += expected == 0;
    }
  }
  EXPECT_GT(blocks, bounded ? 100 : 30);
  if (bounded) {
    EXPECT_GT(movedRows, 50);  // the row-by-row path ran
  }
  EXPECT_GT(insideBlocks, 20);  // and the all-inside one
}

TEST(BatchedClamp, PrismsFindTheOneOutsideRowOfABlockWhereverItIs) {
  // Every lane of a SIMD packet and of the scalar tail: one row beyond a face (inside the
  // inscribed disk's test but not the face's), the floor or the ceiling, the rest inside.
  const workspace_conformance::HexPrism ws =
      workspace_conformance::Case<workspace_conformance::HexPrism>::make();
  const Vec2 vertex = ws.inradius() / std::cos(da::kPi / 6.0) *
                      Vec2(std::cos(da::kPi / 6.0), std::sin(da::kPi / 6.0));
  for (int n : {1, 7, 16, 33}) {
    for (int at = 0; at < n; ++at) {
      for (const Vec3& bad :
           {Vec3(vertex.x() * 0.999, vertex.y() * 0.999, 0.0),
            Vec3(0.0, 0.0, ws.zMax() * (1 + 1e-12)), Vec3(0.001, 0.0, ws.zMin() - 1e-9),
            Vec3(ws.inradius() * (1 + 1e-9), 0.0, ws.zMax())}) {
        Eigen::ArrayX3d p = Eigen::ArrayX3d::Zero(n, 3);
        p.col(2).setConstant(ws.zMin());  // on the floor: inside
        p.row(at) = bad.transpose().array();
        Vec3 q = bad;
        const bool outside = ws.clamp(0, q);
        da::FlagArray moved(n);
        EXPECT_EQ(ws.clamp(0, p, moved), outside ? 1 : 0)
            << n << " " << at << " " << bad.transpose();
        EXPECT_EQ(moved(at), outside);
        EXPECT_EQ(moved.count(), outside ? 1 : 0);
        EXPECT_EQ(Vec3(p.row(at).transpose()), q);
      }
    }
  }
  // The vertex direction: inside the face test up to the tolerance, outside the disk.
  Vec3 nearVertex(vertex.x() * 0.999, vertex.y() * 0.999, 0.0);
  EXPECT_FALSE(ws.clamp(0, nearVertex));
  EXPECT_GT(nearVertex.head<2>().norm(), ws.inradius());
}

TEST(BatchedClamp, BadBlocksAreRejected) {
  const workspace_conformance::HexPrism ws =
      workspace_conformance::Case<workspace_conformance::HexPrism>::make();
  Eigen::ArrayX3d p = Eigen::ArrayX3d::Zero(4, 3);
  da::FlagArray moved(3);
  da::test::expectInvalid([&] { ws.clamp(0, p, moved); }, "CellPrismWorkspace::clamp");
  moved.resize(4);
  da::test::expectInvalid([&] { ws.clamp(-1, p, moved); }, "first >= 0");
  const da::UnboundedWorkspace unbounded;
  moved.resize(2);
  da::test::expectInvalid([&] { da::workspaceClamp(unbounded, 0, p, moved); }, "workspaceClamp");
}
