#pragma once
/// @file
/// Phase partitions: which deltas move together in a finger gait (paper Sec. IV, Fig. 2).

#include <type_traits>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/gait/phase_partition_traits.hpp"
#include "deltaarray/grid/grid_traits.hpp"

namespace deltaarray {

/// A finger gait of @p Phases groups: the grid's sublattice colouring assigns each delta a
/// group g in [0, Phases), and group g runs its cycle with phase offset 2 pi g / Phases, so the
/// groups are evenly spaced over the cycle.
///
/// The colouring itself belongs to the topology (HexGrid, SquareGrid document theirs); a
/// topology that has no colouring for @p Phases fails to compile with a message saying so.
///
/// PhasePartition API (the PhasePartition interface, see docs/extending.md):
/// @code
/// static constexpr int kPhases;
/// template <class Grid> int group(const Grid&, int index) const;  // in [0, kPhases)
/// double phaseOffset(int group) const;                            // rad
/// @endcode
template <int Phases>
class PhasePartition {
  static_assert(Phases >= 1, "deltaarray: PhasePartition needs at least one phase");

 public:
  static constexpr int kPhases = Phases;

  /// Group of delta @p index of @p grid. @throws invalid_argument for a bad index.
  template <typename Grid>
  int group(const Grid& grid, int index) const {
    assertGridTopology<Grid>();
    static_assert(Grid::supportsPhases(Phases),
                  "deltaarray: this grid topology has no phase colouring for this number of "
                  "phases (HexGrid: 1-4, SquareGrid: 1, 2, 4)");
    const auto rc = grid.rowCol(index);
    return grid.phaseGroup(rc.row, rc.col, Phases);
  }

  /// Phase offset of group @p g, rad: 2 pi g / Phases.
  /// @throws invalid_argument for g outside [0, Phases).
  double phaseOffset(int g) const {
    checkIndex(g, Phases, "PhasePartition::phaseOffset", "group");
    return kTwoPi * g / Phases;
  }
};

using TwoPhase = PhasePartition<2>;
using ThreePhase = PhasePartition<3>;
using FourPhase = PhasePartition<4>;

}  // namespace deltaarray
