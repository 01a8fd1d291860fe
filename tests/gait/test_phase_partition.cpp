// The geometric facts the paper's gaits rely on (Sec. IV, Fig. 2).
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "test_support.hpp"

namespace da = deltaarray;

namespace {
template <typename Grid, int P>
double minSameGroupDistance(const Grid& g) {
  const da::PhasePartition<P> part;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.size(); ++i)
    for (int j = i + 1; j < g.size(); ++j)
      if (part.group(g, i) == part.group(g, j))
        best = std::min(best, (g.center(i) - g.center(j)).norm());
  return best;
}

template <typename Grid, int P>
std::vector<int> groupCounts(const Grid& g) {
  const da::PhasePartition<P> part;
  std::vector<int> counts(P, 0);
  for (int i = 0; i < g.size(); ++i) {
    const int grp = part.group(g, i);
    EXPECT_GE(grp, 0);
    EXPECT_LT(grp, P);
    ++counts[static_cast<std::size_t>(grp)];
  }
  return counts;
}

// Every delta at least two cells from the border sees every group within two spacings.
template <typename Grid, int P>
void expectLocalCoverage(const Grid& g) {
  const da::PhasePartition<P> part;
  for (int i = 0; i < g.size(); ++i) {
    const auto rc = g.rowCol(i);
    if (rc.row < 2 || rc.col < 2 || rc.row >= Grid::kRows - 2 || rc.col >= Grid::kCols - 2)
      continue;
    std::vector<bool> seen(P, false);
    for (int j = 0; j < g.size(); ++j)
      if ((g.center(i) - g.center(j)).norm() <= 2.0 * g.spacing() + 1e-12)
        seen[static_cast<std::size_t>(part.group(g, j))] = true;
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](bool b) { return b; }))
        << "delta " << i << " lacks a group nearby";
  }
}
}  // namespace

TEST(PhasePartition, HexSameGroupSpacingGrowsOneSqrt3Two) {
  const da::HexGrid<8, 8> g(1.0);
  EXPECT_NEAR((minSameGroupDistance<da::HexGrid<8, 8>, 2>(g)), 1.0, 1e-12);
  EXPECT_NEAR((minSameGroupDistance<da::HexGrid<8, 8>, 3>(g)), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR((minSameGroupDistance<da::HexGrid<8, 8>, 4>(g)), 2.0, 1e-12);
}

TEST(PhasePartition, SquareSameGroupSpacingSqrt2AndTwo) {
  const da::SquareGrid<8, 8> g(1.0);
  EXPECT_NEAR((minSameGroupDistance<da::SquareGrid<8, 8>, 2>(g)), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR((minSameGroupDistance<da::SquareGrid<8, 8>, 4>(g)), 2.0, 1e-12);
}

TEST(PhasePartition, GroupsAreEqualInSizeOnA12x12Array) {
  const da::HexGrid<12, 12> hex;
  for (int c : groupCounts<da::HexGrid<12, 12>, 2>(hex))
    EXPECT_EQ(c, 72);
  for (int c : groupCounts<da::HexGrid<12, 12>, 3>(hex))
    EXPECT_EQ(c, 48);
  for (int c : groupCounts<da::HexGrid<12, 12>, 4>(hex))
    EXPECT_EQ(c, 36);
  const da::SquareGrid<12, 12> sq;
  for (int c : groupCounts<da::SquareGrid<12, 12>, 2>(sq))
    EXPECT_EQ(c, 72);
  for (int c : groupCounts<da::SquareGrid<12, 12>, 4>(sq))
    EXPECT_EQ(c, 36);
}

// On the paper's 8 x 8 array the 3-colouring cannot be exact: each row of 8 holds 3, 3 and
// 2 of the colours, and rows of equal parity repeat the same pattern, so the groups hold
// 24, 20 and 20 deltas. The imbalance is at most one delta per row.
TEST(PhasePartition, GroupsAreNearlyEqualOnThePapers8x8Array) {
  const da::HexGrid<8, 8> hex;
  const auto c3 = groupCounts<da::HexGrid<8, 8>, 3>(hex);
  EXPECT_LE(*std::max_element(c3.begin(), c3.end()) - *std::min_element(c3.begin(), c3.end()),
            (da::HexGrid<8, 8>::kRows / 2));
  for (int c : groupCounts<da::HexGrid<8, 8>, 2>(hex))
    EXPECT_EQ(c, 32);
  for (int c : groupCounts<da::HexGrid<8, 8>, 4>(hex))
    EXPECT_EQ(c, 16);
}

TEST(PhasePartition, EveryGroupCoversTheArrayLocally) {
  expectLocalCoverage<da::HexGrid<10, 10>, 2>(da::HexGrid<10, 10>{});
  expectLocalCoverage<da::HexGrid<10, 10>, 3>(da::HexGrid<10, 10>{});
  expectLocalCoverage<da::HexGrid<10, 10>, 4>(da::HexGrid<10, 10>{});
  expectLocalCoverage<da::SquareGrid<10, 10>, 2>(da::SquareGrid<10, 10>{});
  expectLocalCoverage<da::SquareGrid<10, 10>, 4>(da::SquareGrid<10, 10>{});
}

TEST(PhasePartition, ThreeAndFourPhaseHexHaveNoAlikeNeighbours) {
  const da::HexGrid<8, 8> g;
  const da::ThreePhase p3;
  const da::FourPhase p4;
  for (int i = 0; i < g.size(); ++i)
    for (int j : g.neighbours(i)) {
      EXPECT_NE(p3.group(g, i), p3.group(g, j));
      EXPECT_NE(p4.group(g, i), p4.group(g, j));
    }
}

TEST(PhasePartition, TwoPhaseHexAlternatesRows) {
  const da::HexGrid<8, 8> g;
  const da::TwoPhase p;
  for (int i = 0; i < g.size(); ++i)
    EXPECT_EQ(p.group(g, i), g.rowCol(i).row % 2);
}

TEST(PhasePartition, OffsetsAreEvenlySpacedOverTheCycle) {
  const da::FourPhase p;
  for (int g = 0; g < 4; ++g)
    EXPECT_NEAR(p.phaseOffset(g), g * da::kPi / 2, 1e-15);
  EXPECT_NEAR(da::ThreePhase{}.phaseOffset(2), 4 * da::kPi / 3, 1e-15);
  da::test::expectInvalid([&] { p.phaseOffset(4); }, "PhasePartition::phaseOffset: group");
  da::test::expectInvalid([&] { p.phaseOffset(-1); }, "got -1");
}

TEST(PhasePartition, TopologiesRejectPhaseCountsTheyDoNotDefine) {
  static_assert(!da::SquareGrid<4, 4>::supportsPhases(3));
  static_assert(da::HexGrid<4, 4>::supportsPhases(3));
  static_assert(!da::HexGrid<4, 4>::supportsPhases(5));
  da::test::expectInvalid([] { da::SquareGrid<4, 4>{}.phaseGroup(0, 0, 3); },
                          "SquareGrid::phaseGroup: phases must be 1, 2 or 4, got 3");
  da::test::expectInvalid([] { da::HexGrid<4, 4>{}.phaseGroup(0, 0, 0); }, "HexGrid::phaseGroup");
}
