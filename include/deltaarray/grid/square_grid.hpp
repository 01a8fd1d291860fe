#pragma once
/// @file
/// SquareGrid: deltas on a square lattice.

#include <array>
#include <cmath>

#include "deltaarray/grid/grid_base.hpp"

namespace deltaarray {

/// A Rows x Cols array of deltas on a square lattice.
///
/// Delta (row, col) stands at (s col, s row), s the spacing; its workspace cell is the
/// axis-aligned square of side s around it. Neighbours share an edge (four for an interior
/// delta), so a line of raised deltas has no diagonal gaps.
///
/// Phase colourings:
/// - 2 phases: checkerboard, (row + col) mod 2; same-group deltas sqrt(2) spacings apart.
/// - 4 phases: (row mod 2) + 2 (col mod 2); same-group deltas 2 spacings apart.
/// (1 phase is also supported; 3 phases has no sublattice colouring here.)
template <int Rows, int Cols>
class SquareGrid : public GridBase<SquareGrid<Rows, Cols>, Rows, Cols, 4, 4> {
  using Base = GridBase<SquareGrid<Rows, Cols>, Rows, Cols, 4, 4>;
  friend Base;

 public:
  /// @param spacing centre-to-centre distance of neighbouring deltas, m.
  /// @throws invalid_argument for a non-positive or non-finite spacing.
  explicit SquareGrid(double spacing = Base::kDefaultSpacing) : Base(spacing, "SquareGrid") {}

  /// True for the partitions this topology defines: 1, 2 and 4 phases.
  static constexpr bool supportsPhases(int phases) {
    return phases == 1 || phases == 2 || phases == 4;
  }

  /// Gait group of delta (@p row, @p col) when the array runs @p phases phases.
  /// @throws invalid_argument for an unsupported phase count.
  int phaseGroup(int row, int col, int phases) const {
    DELTAARRAY_CHECK(supportsPhases(phases),
                     "SquareGrid::phaseGroup: phases must be 1, 2 or 4, got " << phases);
    switch (phases) {
      case 1:
        return 0;
      case 2:
        return positiveMod(row + col, 2);
      default:
        return positiveMod(row, 2) + 2 * positiveMod(col, 2);
    }
  }

  /// Centre of lattice site (@p row, @p col), also outside the array, m.
  Vec2 latticeCenter(int row, int col) const {
    const double s = this->spacing();
    return {s * col, s * row};
  }

 private:
  RowCol nearestLattice(const Vec2& p) const {
    const double s = this->spacing();
    return {static_cast<int>(std::lround(p.y() / s)), static_cast<int>(std::lround(p.x() / s))};
  }

  static const std::array<std::array<int, 2>, 4>& neighbourOffsets(int /*row*/) {
    static const std::array<std::array<int, 2>, 4> o{{{0, 1}, {1, 0}, {0, -1}, {-1, 0}}};
    return o;
  }

  static const std::array<Vec2, 4>& unitVertices() {
    static const std::array<Vec2, 4> v{
        {Vec2(0.5, -0.5), Vec2(0.5, 0.5), Vec2(-0.5, 0.5), Vec2(-0.5, -0.5)}};
    return v;
  }

  static const std::array<Vec2, 4>& faceNormals() {
    static const std::array<Vec2, 4> n{{Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0), Vec2(0, -1)}};
    return n;
  }
};

/// 8 x 8 deltas on a square lattice.
using SquareGrid8x8 = SquareGrid<8, 8>;

}  // namespace deltaarray
