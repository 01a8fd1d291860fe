// Facts specific to each topology: positions, cell shape and area, neighbour counts.
#include <deltaarray/grid/grid.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;

TEST(HexGrid, OffsetRowsWithSqrt3Over2Pitch) {
  const da::HexGrid<8, 8> g;  // default: the published array's 37.5 mm spacing
  const double s = 0.0375;
  EXPECT_DOUBLE_EQ(g.spacing(), s);
  EXPECT_TRUE(g.center(0).isApprox(Vec2(0, 0)));
  EXPECT_TRUE(g.center(g.index(0, 1)).isApprox(Vec2(s, 0)));
  EXPECT_TRUE(g.center(g.index(1, 0)).isApprox(Vec2(s / 2, s * std::sqrt(3.0) / 2)));
  EXPECT_TRUE(g.center(g.index(2, 3)).isApprox(Vec2(3 * s, s * std::sqrt(3.0))));
}

TEST(HexGrid, CellIsTheRegularHexagonOfInradiusHalfSpacing) {
  const da::HexGrid<4, 4> g(1.0);
  EXPECT_NEAR(g.cellArea(), std::sqrt(3.0) / 2, 1e-14);
  EXPECT_NEAR(g.cellInradius(), 0.5, 1e-15);
  EXPECT_NEAR(g.circumradius(), 1 / std::sqrt(3.0), 1e-15);
  // The vertices point along +-y, so the flat edges face the row neighbours.
  EXPECT_NEAR(g.cellReach(Vec2(1, 0)), 0.5, 1e-15);
  EXPECT_NEAR(g.cellReach(Vec2(0, 1)), 1 / std::sqrt(3.0), 1e-15);
}

TEST(HexGrid, InteriorDeltasHaveSixNeighboursCornersFewer) {
  const da::HexGrid<8, 8> g;
  EXPECT_EQ(g.neighbours(g.index(3, 3)).size(), 6u);
  EXPECT_EQ(g.neighbours(g.index(4, 4)).size(), 6u);
  EXPECT_EQ(g.neighbours(g.index(0, 0)).size(), 2u);  // even row, left edge
  EXPECT_EQ(g.neighbours(g.index(1, 7)).size(), 3u);  // odd row, right edge
  EXPECT_EQ(g.neighbours(g.index(7, 7)).size(), 2u);  // odd row, right edge, top
}

TEST(SquareGrid, SquareCellsAndFourNeighbours) {
  const da::SquareGrid<8, 8> g(0.02);
  EXPECT_NEAR(g.cellArea(), 0.02 * 0.02, 1e-18);
  EXPECT_TRUE(g.center(g.index(2, 5)).isApprox(Vec2(0.1, 0.04)));
  EXPECT_EQ(g.neighbours(g.index(3, 3)).size(), 4u);
  EXPECT_EQ(g.neighbours(0).size(), 2u);
  EXPECT_NEAR(g.cellReach(Vec2(1, 1).normalized()), 0.01 * std::sqrt(2.0), 1e-15);
}

TEST(SquareGrid, LineThroughACornerStaysEdgeConnected) {
  const da::SquareGrid<4, 4> g(1.0);
  // The diagonal passes exactly through the shared corners of cells.
  const auto line = g.lineOfCells(Vec2(0, 0), Vec2(3, 3));
  ASSERT_GE(line.size(), 7u);
  EXPECT_EQ(line.front(), 0);
  EXPECT_EQ(line.back(), g.index(3, 3));
  for (std::size_t k = 1; k < line.size(); ++k)
    EXPECT_TRUE(g.areNeighbours(line[k - 1], line[k]));
}

TEST(HexGrid, StraightRowLineIsTheRow) {
  const da::HexGrid<8, 8> g(1.0);
  const auto line = g.lineOfCells(g.center(g.index(2, 1)), g.center(g.index(2, 6)));
  ASSERT_EQ(line.size(), 6u);
  for (int k = 0; k < 6; ++k)
    EXPECT_EQ(line[static_cast<std::size_t>(k)], g.index(2, 1 + k));
}

TEST(Grid, LargeGridsWork) {
  const da::HexGrid<100, 100> g;
  EXPECT_EQ(g.size(), 10000);
  EXPECT_EQ(*g.cellContaining(g.center(9999)), 9999);
  const da::SquareGrid<100, 100> sq;
  EXPECT_EQ(*sq.cellContaining(sq.center(5050)), 5050);
}

TEST(Grid, PointsOffTheArrayAreInNoCell) {
  const da::HexGrid<8, 8> g;
  EXPECT_FALSE(g.cellContaining(Vec2(-0.05, 0.0)).has_value());
  EXPECT_FALSE(g.cellContaining(Vec2(0.1, -0.03)).has_value());
  EXPECT_FALSE(g.cellContaining(Vec2(1.0, 1.0)).has_value());
  EXPECT_TRUE(g.lineOfCells(Vec2(-1, -1), Vec2(-0.5, -1)).empty());
}
