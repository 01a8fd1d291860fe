// One conformance suite for every grid topology: each property a user relies on, checked
// on several sizes of both grids (including the degenerate 1 x 1 array).
#include <deltaarray/core/random.hpp>
#include <deltaarray/grid/grid.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;

template <typename Grid>
class GridConformance : public ::testing::Test {
 protected:
  Grid grid{0.03};
};

using GridTypes =
    ::testing::Types<da::HexGrid<1, 1>, da::HexGrid<4, 4>, da::HexGrid<8, 8>, da::HexGrid<3, 7>,
                     da::SquareGrid<1, 1>, da::SquareGrid<8, 8>, da::SquareGrid<5, 2>>;
TYPED_TEST_SUITE(GridConformance, GridTypes);

TYPED_TEST(GridConformance, SatisfiesTheTopologyTrait) {
  static_assert(da::is_grid_topology_v<TypeParam>);
  EXPECT_EQ(TypeParam::kSize, TypeParam::kRows * TypeParam::kCols);
  EXPECT_EQ(this->grid.size(), TypeParam::kSize);
  EXPECT_DOUBLE_EQ(this->grid.spacing(), 0.03);
}

TYPED_TEST(GridConformance, IndexAndRowColAreInverse) {
  const auto& g = this->grid;
  for (int i = 0; i < g.size(); ++i) {
    const da::RowCol rc = g.rowCol(i);
    EXPECT_EQ(g.index(rc.row, rc.col), i);
  }
  da::test::expectInvalid([&] { g.rowCol(g.size()); }, "Grid::rowCol: index");
  da::test::expectInvalid([&] { g.rowCol(-1); }, "got -1");
  da::test::expectInvalid([&] { g.index(TypeParam::kRows, 0); }, "Grid::index");
  da::test::expectInvalid([&] { g.index(0, -1); }, "Grid::index");
}

TYPED_TEST(GridConformance, EveryCentreLiesInItsOwnCell) {
  const auto& g = this->grid;
  for (int i = 0; i < g.size(); ++i) {
    const auto cell = g.cellContaining(g.center(i));
    ASSERT_TRUE(cell.has_value());
    EXPECT_EQ(*cell, i);
  }
}

TYPED_TEST(GridConformance, CellPolygonIsConvexCounterClockwiseWithTheStatedArea) {
  const auto& g = this->grid;
  for (int i = 0; i < g.size(); ++i) {
    const auto poly = g.cellPolygon(i);
    double twiceArea = 0.0;
    for (int k = 0; k < TypeParam::kCellVertices; ++k) {
      const Vec2 a = poly.col(k), b = poly.col((k + 1) % TypeParam::kCellVertices),
                 c = poly.col((k + 2) % TypeParam::kCellVertices);
      const Vec2 e1 = b - a, e2 = c - b;
      EXPECT_GT(e1.x() * e2.y() - e1.y() * e2.x(), 0.0);  // left turn everywhere: convex, CCW
      twiceArea += a.x() * b.y() - a.y() * b.x();
      EXPECT_NEAR((a - g.center(i)).norm(), g.circumradius(), 1e-12);
    }
    EXPECT_NEAR(0.5 * twiceArea, g.cellArea(), 1e-15);
  }
}

// The cells tile the plane: a random point over the array lies in the cell that
// cellContaining names, and in no other cell's interior.
TYPED_TEST(GridConformance, CellsTileTheArrayWithoutOverlap) {
  const auto& g = this->grid;
  const da::Box2 box = g.bounds();
  da::Rng rng(11);
  int onArray = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec2 p(rng.uniform(box.min().x() - 0.01, box.max().x() + 0.01),
                 rng.uniform(box.min().y() - 0.01, box.max().y() + 0.01));
    const auto cell = g.cellContaining(p);
    int containing = 0;
    for (int i = 0; i < g.size(); ++i)
      containing += g.cellContainsLocal(p - g.center(i));
    if (cell) {
      ++onArray;
      EXPECT_TRUE(g.cellContainsLocal(p - g.center(*cell)));
      EXPECT_EQ(containing, 1) << "point " << p.transpose();
    } else {
      EXPECT_EQ(containing, 0) << "point " << p.transpose() << " is in a cell but not found";
    }
  }
  EXPECT_GT(onArray, 0);
  da::test::expectInvalid([&] { g.cellContaining(Vec2(da::test::kNaN, 0)); },
                          "Grid::cellContaining");
}

// Points far off the array are off it, however far: no rounding to a lattice index that
// wraps around an int (1.6e8 m is about 2^32 spacings of 37.5 mm).
TYPED_TEST(GridConformance, FarAwayPointsAreOffTheArray) {
  const TypeParam g;
  const double s = g.spacing();
  for (double far : {1e300, -1e300, 1.6e8, -1.6e8, 4294967296.0 * s, 2147483648.0 * s,
                     -2147483649.0 * s, 1e19, 1e10, 3.0e3, std::numeric_limits<double>::max()})
    for (const Vec2& p : {Vec2(far, 0.0), Vec2(0.0, far), Vec2(far, far), Vec2(far, -far),
                          Vec2(g.center(0).x() + far, g.center(0).y()),
                          Vec2(g.center(0).x(), g.center(0).y() + far)})
      EXPECT_FALSE(g.cellContaining(p).has_value()) << "(" << p.x() << ", " << p.y() << ")";
}

TYPED_TEST(GridConformance, BoundsEncloseEveryCellTightly) {
  const auto& g = this->grid;
  const da::Box2 box = g.bounds();
  da::Box2 hull;
  for (int i = 0; i < g.size(); ++i) {
    const auto poly = g.cellPolygon(i);
    for (int k = 0; k < TypeParam::kCellVertices; ++k)
      hull.extend(Vec2(poly.col(k)));
  }
  EXPECT_TRUE(box.min().isApprox(hull.min(), 1e-12));
  EXPECT_TRUE(box.max().isApprox(hull.max(), 1e-12));
}

TYPED_TEST(GridConformance, NeighboursAreSymmetricOneSpacingApartAndShareAnEdge) {
  const auto& g = this->grid;
  for (int i = 0; i < g.size(); ++i) {
    const auto nb = g.neighbours(i);
    EXPECT_LE(nb.size(), static_cast<std::size_t>(TypeParam::kMaxNeighbours));
    std::set<int> unique(nb.begin(), nb.end());
    EXPECT_EQ(unique.size(), nb.size());
    for (int j : nb) {
      EXPECT_TRUE(g.areNeighbours(j, i));
      EXPECT_NEAR((g.center(i) - g.center(j)).norm(), g.spacing(), 1e-12);
      // The shared edge's midpoint is on the boundary of both cells.
      const Vec2 mid = 0.5 * (g.center(i) + g.center(j));
      EXPECT_TRUE(g.cellContainsLocal(mid - g.center(i)));
      EXPECT_TRUE(g.cellContainsLocal(mid - g.center(j)));
    }
    for (int j = 0; j < g.size(); ++j)
      if (j != i && !unique.count(j)) {
        EXPECT_GT((g.center(i) - g.center(j)).norm(), g.spacing() * 1.01);
      }
  }
}

TYPED_TEST(GridConformance, CellReachIsTheBoundaryAlongADirection) {
  const auto& g = this->grid;
  for (int k = 0; k < 64; ++k) {
    const double a = k * da::kTwoPi / 64;
    const Vec2 u(std::cos(a), std::sin(a));
    const double r = g.cellReach(u);
    EXPECT_GE(r, g.cellInradius() - 1e-15);
    EXPECT_LE(r, g.circumradius() + 1e-15);
    EXPECT_TRUE(g.cellContainsLocal(r * (1 - 1e-9) * u));
    EXPECT_FALSE(g.cellContainsLocal(r * (1 + 1e-6) * u));
  }
}

// A line of cells is what a wall is made of: it must be contiguous and cover the segment.
TYPED_TEST(GridConformance, LineOfCellsIsContiguousAndCoversTheSegment) {
  const auto& g = this->grid;
  da::Rng rng(3);
  int checkedContiguous = 0;
  for (int n = 0; n < 60; ++n) {
    const Vec2 a = g.center(static_cast<int>(rng.below(static_cast<std::uint64_t>(g.size())))) +
                   Vec2(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)) * g.spacing();
    const Vec2 b = g.center(static_cast<int>(rng.below(static_cast<std::uint64_t>(g.size())))) +
                   Vec2(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)) * g.spacing();
    const auto ca = g.cellContaining(a), cb = g.cellContaining(b);
    if (!ca || !cb) continue;
    const std::vector<int> line = g.lineOfCells(a, b);
    ASSERT_FALSE(line.empty());
    EXPECT_EQ(line.front(), *ca);
    EXPECT_EQ(line.back(), *cb);
    std::set<int> cells(line.begin(), line.end());
    EXPECT_EQ(cells.size(), line.size()) << "a cell repeats";
    bool staysOnArray = true;
    for (int s = 0; s <= 400; ++s) {
      const Vec2 p = a + (b - a) * (s / 400.0);
      const auto c = g.cellContaining(p);
      staysOnArray = staysOnArray && c.has_value();
      if (c) {
        EXPECT_TRUE(cells.count(*c)) << "segment point " << p.transpose() << " uncovered";
      }
    }
    // Contiguity is promised where the segment stays over the array (a hex array's ragged
    // edges let a segment leave it and come back).
    if (!staysOnArray) continue;
    ++checkedContiguous;
    for (std::size_t k = 1; k < line.size(); ++k)
      EXPECT_TRUE(g.areNeighbours(line[k - 1], line[k])) << line[k - 1] << " -> " << line[k];
  }
  EXPECT_GT(checkedContiguous, 10);
  da::test::expectInvalid([&] { g.lineOfCells(Vec2(da::test::kInf, 0), Vec2::Zero()); },
                          "Grid::lineOfCells");
}

TYPED_TEST(GridConformance, RejectsBadSpacing) {
  da::test::expectInvalid([] { TypeParam g(0.0); }, "spacing must be finite and > 0 m, got 0");
  da::test::expectInvalid([] { TypeParam g(-0.01); }, "got -0.01");
  da::test::expectInvalid([] { TypeParam g(da::test::kNaN); }, "got nan");
}
