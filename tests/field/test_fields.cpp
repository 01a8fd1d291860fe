// Velocity fields (paper Sec. IV, VI): values, composition, walls, bad input.
#include <deltaarray/field/field.hpp>
#include <deltaarray/grid/grid.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;

TEST(UniformField, SameVelocityEverywhere) {
  const auto f = da::UniformField::fromAngle(da::kPi / 3, 0.04);
  for (int i = 0; i < 5; ++i) {
    const Vec2 v = f.velocity(i, Vec2(0.1 * i, -0.2 * i));
    EXPECT_NEAR(v.x(), 0.02, 1e-15);
    EXPECT_NEAR(v.y(), 0.04 * std::sqrt(3.0) / 2, 1e-15);
  }
  static_assert(da::is_velocity_field_v<da::UniformField>);
  static_assert(!da::has_walls_v<da::UniformField>);
}

TEST(RadialAttractor, PointsAtTheCentreWithSeparateGains) {
  const da::RadialAttractor f(Vec2(0.1, 0.05), 2.0, 3.0);
  EXPECT_TRUE(f.velocity(0, Vec2(0.1, 0.05)).isZero());
  const Vec2 v = f.velocity(0, Vec2(0.2, 0.0));
  EXPECT_NEAR(v.x(), -2.0 * 0.1, 1e-15);
  EXPECT_NEAR(v.y(), -3.0 * -0.05, 1e-15);
  // Every velocity points towards the centre (positive gains make it an attractor).
  for (int k = 0; k < 36; ++k) {
    const Vec2 p = Vec2(0.1, 0.05) + 0.07 * Vec2(std::cos(k * 0.17), std::sin(k * 0.17));
    EXPECT_LT(f.velocity(0, p).dot(p - Vec2(0.1, 0.05)), 0.0);
  }
}

TEST(RadialAttractor, RejectsNonPositiveGainsAndNonFiniteCentres) {
  da::test::expectInvalid([] { da::RadialAttractor(Vec2::Zero(), -1.0, 1.0); },
                          "RadialAttractor: gain kx (1/s) must be finite and > 0, got -1");
  da::test::expectInvalid([] { da::RadialAttractor(Vec2::Zero(), 1.0, 0.0); }, "gain ky");
  da::test::expectInvalid([] { da::RadialAttractor(Vec2(da::test::kNaN, 0.0)); },
                          "RadialAttractor: center must be finite");
  da::test::expectInvalid([] { da::UniformField(Vec2(0.0, da::test::kInf)); },
                          "UniformField: velocity must be finite");
  da::test::expectInvalid([] { da::UniformField::fromAngle(0.0, -1.0); }, "speed");
}

TEST(GridTableField, IndexesRowMajorAndReproducesASampledField) {
  using Grid = da::HexGrid<4, 6>;
  const Grid grid;
  Eigen::MatrixXd vx(4, 6), vy(4, 6);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 6; ++c) {
      vx(r, c) = r + 0.1 * c;
      vy(r, c) = -r * c;
    }
  const da::GridTableField<Grid> table(vx, vy);
  EXPECT_TRUE(table.velocity(grid.index(2, 3), Vec2::Zero()).isApprox(Vec2(2.3, -6.0)));
  EXPECT_TRUE(table.component(0).isApprox(vx));
  EXPECT_TRUE(table.component(1).isApprox(vy));

  const da::RadialAttractor attractor(Vec2(0.05, 0.04), 1.5, 2.5);
  const auto sampled = da::GridTableField<Grid>::sample(grid, attractor);
  for (int i = 0; i < Grid::kSize; ++i)
    EXPECT_TRUE(
        sampled.velocity(i, grid.center(i)).isApprox(attractor.velocity(i, grid.center(i))));
}

TEST(GridTableField, RejectsWrongShapesAndNonFiniteEntries) {
  using Grid = da::SquareGrid<3, 3>;
  Eigen::MatrixXd ok = Eigen::MatrixXd::Zero(3, 3), bad = Eigen::MatrixXd::Zero(3, 4);
  da::test::expectInvalid([&] { da::GridTableField<Grid>(bad, ok); },
                          "GridTableField::set: vx must be 3 x 3, got 3 x 4");
  ok(1, 1) = da::test::kNaN;
  da::test::expectInvalid([&] { da::GridTableField<Grid>(Eigen::MatrixXd::Zero(3, 3), ok); },
                          "vy must be finite");
  da::GridTableField<Grid> t;
  da::test::expectInvalid([&] { t.set(9, Vec2::Zero()); }, "GridTableField::set: index");
}

TEST(FieldComposition, SumsAndScalesPointwise) {
  const da::RadialAttractor a(Vec2(0.1, 0.1), 2.0, 2.0);
  const da::UniformField u(Vec2(0.01, -0.02));
  const auto f = da::scaled(da::sum(a, u), 0.5);
  static_assert(da::is_velocity_field_v<decltype(f)>);
  const Vec2 p(0.03, 0.2);
  EXPECT_TRUE(f.velocity(3, p).isApprox(0.5 * (a.velocity(3, p) + u.velocity(3, p))));
  da::test::expectInvalid([&] { da::scaled(u, da::test::kNaN); }, "ScaledField: factor");
}

TEST(Walls, MaskRaisesALineOfCellsAndTheFieldReportsIt) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  const auto line = grid.lineOfCells(grid.center(grid.index(1, 4)), grid.center(grid.index(6, 4)));
  auto field = da::withWalls(da::RadialAttractor(grid.center(grid.index(4, 6))),
                             da::WallMask::fromCells(grid, line));
  static_assert(da::has_walls_v<decltype(field)>);
  EXPECT_EQ(field.mask().count(), static_cast<int>(line.size()));
  for (int i = 0; i < Grid::kSize; ++i) {
    const bool inLine = std::find(line.begin(), line.end(), i) != line.end();
    EXPECT_EQ(field.raised(i), inLine);
  }
  field.mask().raise(0, Vec2(0.002, -0.001));
  EXPECT_TRUE(field.wallOffset(0).isApprox(Vec2(0.002, -0.001)));
  field.mask().lower(0);
  EXPECT_FALSE(field.raised(0));
  field.mask().clear();
  EXPECT_EQ(field.mask().count(), 0);
  da::test::expectInvalid([&] { field.mask().raise(64); }, "WallMask::raise: index");
  da::test::expectInvalid([&] { field.mask().raise(1, Vec2(da::test::kNaN, 0)); },
                          "offset must be finite");
  da::test::expectInvalid([] { da::WallMask(-1); }, "WallMask: size");
}

TEST(WallTable, TheWallPolicyVectorRoundTripsAndItsLayoutIsVxVyWall) {
  using Grid = da::HexGrid<3, 4>;
  const Grid grid;
  da::WallMask mask(Grid::kSize);
  mask.raise(5), mask.raise(11, Vec2(0.001, 0.0));
  const auto field = da::withWalls(
      da::GridTableField<Grid>::sample(grid, da::RadialAttractor(grid.center(6), 2.0, 3.0)), mask);
  const Eigen::VectorXd y = da::encodeWallTable(field);
  ASSERT_EQ(y.size(), 36);
  for (int i = 0; i < Grid::kSize; ++i) {
    const Vec2 v = field.velocity(i, grid.center(i));
    EXPECT_EQ(y[i], v.x());
    EXPECT_EQ(y[12 + i], v.y());
    EXPECT_EQ(y[24 + i], i == 5 || i == 11 ? 1.0 : 0.0);
  }
  Eigen::VectorXd scores = y;
  scores[24 + 5] = 0.6, scores[24 + 11] = 0.5, scores[24 + 2] = 0.51;  // above 0.5: raised
  const auto back = da::decodeWallTable<Grid>(scores);
  EXPECT_EQ(back.inner().table(), field.inner().table());
  for (int i = 0; i < Grid::kSize; ++i)
    EXPECT_EQ(back.raised(i), i == 5 || i == 2) << i;
  EXPECT_EQ(da::decodeWallTable<Grid>(scores, 0.55).mask().count(), 1);
  da::test::expectInvalid([&] { da::decodeWallTable<Grid>(y.head(24)); },
                          "decodeWallTable: the vector must hold 3 values per delta (36), got 24");
  scores[3] = da::test::kNaN;
  da::test::expectInvalid([&] { da::decodeWallTable<Grid>(scores); }, "decodeWallTable: y");
  da::test::expectInvalid([&] { da::decodeWallTable<Grid>(y, da::test::kNaN); },
                          "decodeWallTable: threshold must be finite");
  const auto small = da::withWalls(da::GridTableField<Grid>(), da::WallMask(3));
  da::test::expectInvalid(
      [&] { da::encodeWallTable(small); },
      "encodeWallTable: the wall mask must hold one entry per delta (12), got 3");
}
