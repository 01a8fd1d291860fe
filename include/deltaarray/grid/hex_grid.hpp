#pragma once
/// @file
/// HexGrid: deltas in hexagonal packing, the arrangement of the paper (Sec. III, Fig. 1).

#include <array>
#include <cmath>

#include "deltaarray/grid/grid_base.hpp"

namespace deltaarray {

/// A Rows x Cols array of deltas in hexagonal packing ("odd-r" offset rows).
///
/// Delta (row, col) stands at x = s (col + (row odd ? 1/2 : 0)), y = s (sqrt(3)/2) row,
/// with s the spacing; delta (0, 0) is at the origin and the array extends towards +x, +y.
/// Each delta's workspace cell is the regular hexagon of inradius s/2 around it (its Voronoi
/// cell: vertices point along +-y), so neighbouring workspaces touch without overlap, as in
/// the paper. Every interior delta has six neighbours.
///
/// Phase colourings (paper Fig. 2), in axial coordinates q = col - floor(row / 2), r = row:
/// - 2 phases: rows alternate (r mod 2); nearest same-group deltas 1 spacing apart. Each group
///   is a set of rows 2 row pitches (sqrt(3) spacings) apart: a part narrower than 3 row pitches
///   lying along the rows between two of them rests on one row of each group, a line that
///   cannot carry it alone: its weight stays on both groups and it barely moves (measured for
///   the parallelogram on z-defects, docs/results.md). With 3 phases every row holds every group.
/// - 3 phases: (q - r) mod 3, no two neighbours alike; same-group deltas sqrt(3) spacings apart.
/// - 4 phases: (q mod 2) + 2 (r mod 2); same-group deltas 2 spacings apart.
/// (1 phase, every delta together, is also supported.)
template <int Rows, int Cols>
class HexGrid : public GridBase<HexGrid<Rows, Cols>, Rows, Cols, 6, 6> {
  using Base = GridBase<HexGrid<Rows, Cols>, Rows, Cols, 6, 6>;
  friend Base;

 public:
  /// Row pitch as a fraction of the spacing.
  static constexpr double kRowPitch = 0.86602540378443864676;  // sqrt(3) / 2

  /// @param spacing centre-to-centre distance of neighbouring deltas, m.
  /// @throws invalid_argument for a non-positive or non-finite spacing.
  explicit HexGrid(double spacing = Base::kDefaultSpacing) : Base(spacing, "HexGrid") {}

  /// True for the partitions this topology defines: 1, 2, 3 and 4 phases.
  static constexpr bool supportsPhases(int phases) { return phases >= 1 && phases <= 4; }

  /// Gait group of delta (@p row, @p col) when the array runs @p phases phases.
  /// @throws invalid_argument for an unsupported phase count.
  int phaseGroup(int row, int col, int phases) const {
    DELTAARRAY_CHECK(supportsPhases(phases),
                     "HexGrid::phaseGroup: phases must be 1, 2, 3 or 4, got " << phases);
    const int q = col - (row >> 1);
    switch (phases) {
      case 1:
        return 0;
      case 2:
        return positiveMod(row, 2);
      case 3:
        return positiveMod(q - row, 3);
      default:
        return positiveMod(q, 2) + 2 * positiveMod(row, 2);
    }
  }

  /// Centre of lattice site (@p row, @p col), also outside the array, m.
  Vec2 latticeCenter(int row, int col) const {
    const double s = this->spacing();
    return {s * (col + 0.5 * (row & 1)), s * kRowPitch * row};
  }

 private:
  RowCol nearestLattice(const Vec2& p) const {
    const double s = this->spacing();
    const int r0 = static_cast<int>(std::lround(p.y() / (s * kRowPitch)));
    RowCol best{r0, 0};
    double bestD2 = std::numeric_limits<double>::infinity();
    for (int r = r0 - 1; r <= r0 + 1; ++r) {
      const int c = static_cast<int>(std::lround(p.x() / s - 0.5 * (r & 1)));
      const double d2 = (latticeCenter(r, c) - p).squaredNorm();
      if (d2 < bestD2) {
        bestD2 = d2;
        best = {r, c};
      }
    }
    return best;
  }

  static const std::array<std::array<int, 2>, 6>& neighbourOffsets(int row) {
    static const std::array<std::array<int, 2>, 6> even{
        {{0, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}}};
    static const std::array<std::array<int, 2>, 6> odd{
        {{0, 1}, {1, 1}, {1, 0}, {0, -1}, {-1, 0}, {-1, 1}}};
    return (row & 1) ? odd : even;
  }

  // Unit-spacing hexagon: circumradius 1/sqrt(3), vertices at 30 + 60k degrees.
  static const std::array<Vec2, 6>& unitVertices() {
    static const std::array<Vec2, 6> v = [] {
      std::array<Vec2, 6> out;
      for (int k = 0; k < 6; ++k) {
        const double a = kPi / 6 + k * kPi / 3;
        out[static_cast<std::size_t>(k)] = Vec2(std::cos(a), std::sin(a)) / std::sqrt(3.0);
      }
      return out;
    }();
    return v;
  }

  // Edge normals point at the six neighbours: 0 + 60k degrees.
  static const std::array<Vec2, 6>& faceNormals() {
    static const std::array<Vec2, 6> n = [] {
      std::array<Vec2, 6> out;
      for (int k = 0; k < 6; ++k) {
        const double a = k * kPi / 3;
        out[static_cast<std::size_t>(k)] = Vec2(std::cos(a), std::sin(a));
      }
      return out;
    }();
    return n;
  }
};

/// The paper's array: 8 x 8 deltas in hexagonal packing.
using HexGrid8x8 = HexGrid<8, 8>;

}  // namespace deltaarray
