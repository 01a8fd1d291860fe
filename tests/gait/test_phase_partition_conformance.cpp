// One conformance suite for every PhasePartition model (the contract in
// deltaarray/gait/phase_partition_traits.hpp), on every grid topology that has a colouring
// for its number of phases: every delta is in exactly one group in [0, kPhases), every group
// is used, the group does not depend on the spacing, and the offsets are distinct, in
// [0, 2 pi), start at 0 and are evenly spaced (docs/design.md, "Conventions").
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"

namespace da = deltaarray;

namespace partition_conformance {

template <typename Partition, typename Grid>
void expectGroupsPartitionTheGrid(const Partition& partition) {
  if constexpr (Grid::supportsPhases(Partition::kPhases)) {
    const Grid grid(0.03), other(0.05);
    std::vector<int> count(static_cast<std::size_t>(Partition::kPhases), 0);
    for (int i = 0; i < Grid::kSize; ++i) {
      const int g = partition.group(grid, i);
      ASSERT_GE(g, 0) << "delta " << i;
      ASSERT_LT(g, Partition::kPhases) << "delta " << i;
      EXPECT_EQ(partition.group(grid, i), g);   // one group, every time
      EXPECT_EQ(partition.group(other, i), g);  // a property of the lattice, not the spacing
      ++count[static_cast<std::size_t>(g)];
    }
    int total = 0;
    for (int c : count) {
      EXPECT_GT(c, 0);  // every group is used on a 12 x 12 array
      total += c;
    }
    EXPECT_EQ(total, Grid::kSize);
    da::test::expectInvalid([&] { partition.group(grid, Grid::kSize); }, "index");
  }
}

}  // namespace partition_conformance

template <typename P>
class PhasePartitionConformance : public ::testing::Test {
 protected:
  const P partition{};
};

using PartitionTypes =
    ::testing::Types<da::PhasePartition<1>, da::TwoPhase, da::ThreePhase, da::FourPhase>;
TYPED_TEST_SUITE(PhasePartitionConformance, PartitionTypes);

TYPED_TEST(PhasePartitionConformance, SatisfiesThePartitionTrait) {
  static_assert(da::is_phase_partition_v<TypeParam>);
  da::assertPhasePartition<TypeParam>();
#ifdef __cpp_concepts
  static_assert(da::concepts::PhasePartition<TypeParam>);
#endif
  static_assert(!da::is_phase_partition_v<int>);
  static_assert(TypeParam::kPhases >= 1);
}

TYPED_TEST(PhasePartitionConformance, EveryDeltaIsInExactlyOneGroupOnEveryTopology) {
  partition_conformance::expectGroupsPartitionTheGrid<TypeParam, da::HexGrid<12, 12>>(
      this->partition);
  partition_conformance::expectGroupsPartitionTheGrid<TypeParam, da::SquareGrid<12, 12>>(
      this->partition);
  partition_conformance::expectGroupsPartitionTheGrid<TypeParam, da::HexGrid<5, 3>>(
      this->partition);
}

TYPED_TEST(PhasePartitionConformance, OffsetsAreDistinctEvenlySpacedAndInOneCycle) {
  constexpr int kP = TypeParam::kPhases;
  EXPECT_EQ(this->partition.phaseOffset(0), 0.0);
  for (int g = 0; g < kP; ++g) {
    const double a = this->partition.phaseOffset(g);
    EXPECT_GE(a, 0.0);
    EXPECT_LT(a, da::kTwoPi);
    EXPECT_NEAR(a, da::kTwoPi * g / kP, 1e-15) << "group " << g;
    for (int k = 0; k < g; ++k)
      EXPECT_NE(this->partition.phaseOffset(k), a);
  }
  da::test::expectInvalid([&] { this->partition.phaseOffset(kP); }, "group");
  da::test::expectInvalid([&] { this->partition.phaseOffset(-1); }, "group");
}
