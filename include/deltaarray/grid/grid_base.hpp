#pragma once
/// @file
/// GridBase: the part of the GridTopology API that follows from a topology's lattice.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fixed_list.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// Row and column of a delta in its grid.
struct RowCol {
  int row = 0;
  int col = 0;
  friend bool operator==(const RowCol& a, const RowCol& b) {
    return a.row == b.row && a.col == b.col;
  }
};

/// Common grid machinery, shared by every topology through CRTP.
///
/// A derived topology provides the lattice: `latticeCenter(row, col)` (valid for any integer
/// row and col, also outside the array), `nearestLattice(p)` (the lattice site whose Voronoi
/// cell contains p), `neighbourOffsets(row)`, the cell's unit vertex and face-normal tables,
/// and its phase colouring. Cells are the Voronoi cells of the lattice, so they tile the plane
/// and a point belongs to exactly one cell (ties broken by the lattice rounding).
///
/// @tparam Derived the topology (HexGrid, SquareGrid, or a user's own).
/// @tparam Rows, Cols array size, >= 1 each.
/// @tparam CellVertices vertices of a cell polygon (6 for hexagons, 4 for squares).
/// @tparam MaxNeighbours most neighbours a cell can have.
template <typename Derived, int Rows, int Cols, int CellVertices, int MaxNeighbours>
class GridBase {
  static_assert(Rows >= 1 && Cols >= 1, "deltaarray: a grid needs Rows >= 1 and Cols >= 1");
  static_assert(static_cast<long long>(Rows) * Cols <= 100'000'000,
                "deltaarray: grid too large (Rows * Cols must fit the index type comfortably)");

 public:
  static constexpr int kRows = Rows;
  static constexpr int kCols = Cols;
  static constexpr int kSize = Rows * Cols;
  static constexpr int kCellVertices = CellVertices;
  static constexpr int kMaxNeighbours = MaxNeighbours;

  /// Spacing of the published 8x8 hardware delta array, m.
  static constexpr double kDefaultSpacing = 0.0375;

  /// Cell polygon: one vertex per column, counter-clockwise, world frame (m).
  using CellPolygon = Eigen::Matrix<double, 2, CellVertices>;
  /// Neighbour indices of one cell.
  using Neighbours = FixedList<int, static_cast<std::size_t>(MaxNeighbours)>;

  /// @param spacing centre-to-centre distance of neighbouring deltas, m (> 0, finite).
  /// @throws invalid_argument for a non-positive or non-finite spacing.
  explicit GridBase(double spacing, const char* name) : spacing_(spacing) {
    DELTAARRAY_CHECK(std::isfinite(spacing) && spacing > 0.0,
                     name << ": spacing must be finite and > 0 m, got " << spacing);
  }

  /// Number of deltas.
  static constexpr int size() { return kSize; }
  static constexpr int rows() { return kRows; }
  static constexpr int cols() { return kCols; }

  /// Centre-to-centre distance of neighbouring deltas, m.
  double spacing() const { return spacing_; }

  /// Index of the delta at (@p row, @p col): row * kCols + col.
  /// @throws invalid_argument if row or col is out of range.
  int index(int row, int col) const {
    DELTAARRAY_CHECK(row >= 0 && row < kRows && col >= 0 && col < kCols,
                     "Grid::index: expected row in [0, " << kRows << ") and col in [0, " << kCols
                                                         << "), got (" << row << ", " << col
                                                         << ")");
    return row * kCols + col;
  }

  /// Row and column of delta @p index. @throws invalid_argument if out of range.
  RowCol rowCol(int index) const {
    checkIndex(index, kSize, "Grid::rowCol", "index");
    return {index / kCols, index % kCols};
  }

  /// World x, y of the centre of delta @p index's base, m.
  /// @throws invalid_argument if out of range.
  Vec2 center(int index) const {
    const RowCol rc = rowCol(index);
    return self().latticeCenter(rc.row, rc.col);
  }

  /// Inradius of a cell (distance from its centre to each edge), m.
  double cellInradius() const { return 0.5 * spacing_; }

  /// Area of one cell's workspace polygon, m^2.
  double cellArea() const {
    const CellPolygon poly = cellPolygon(0);
    double twiceArea = 0.0;
    for (int k = 0; k < CellVertices; ++k) {
      const Vec2 a = poly.col(k), b = poly.col((k + 1) % CellVertices);
      twiceArea += a.x() * b.y() - a.y() * b.x();
    }
    return 0.5 * twiceArea;
  }

  /// Outward unit normals of the cell's edges (the same for every cell).
  const std::array<Vec2, CellVertices>& cellFaceNormals() const { return Derived::faceNormals(); }

  /// Vertices of delta @p index's workspace cell, counter-clockwise, world frame (m).
  CellPolygon cellPolygon(int index) const {
    const Vec2 c = center(index);
    CellPolygon poly;
    const auto& unit = Derived::unitVertices();
    for (int k = 0; k < CellVertices; ++k)
      poly.col(k) = c + spacing_ * unit[static_cast<std::size_t>(k)];
    return poly;
  }

  /// Largest s >= 0 with s * @p u inside the cell (u a unit vector, offset from the centre), m.
  /// Equals inradius / max_k(n_k . u): the cell's support in direction u.
  double cellReach(const Vec2& u) const {
    double m = 0.0;
    for (const Vec2& n : cellFaceNormals())
      m = std::max(m, n.dot(u));
    return cellInradius() / m;
  }

  /// True when @p local (an offset from a cell's centre, m) lies inside or on the cell.
  bool cellContainsLocal(const Vec2& local) const {
    const double tol = 1e-12 * spacing_;
    for (const Vec2& n : cellFaceNormals())
      if (n.dot(local) > cellInradius() + tol) return false;
    return true;
  }

  /// Indices of the cells sharing an edge with cell @p index.
  /// @throws invalid_argument if out of range.
  Neighbours neighbours(int index) const {
    const RowCol rc = rowCol(index);
    Neighbours out;
    for (const auto& d : Derived::neighbourOffsets(rc.row)) {
      const int r = rc.row + d[0], c = rc.col + d[1];
      if (r >= 0 && r < kRows && c >= 0 && c < kCols) out.push_back(r * kCols + c);
    }
    return out;
  }

  /// True when cells @p a and @p b share an edge.
  bool areNeighbours(int a, int b) const { return neighbours(a).contains(b); }

  /// The delta whose cell contains world point @p p, or nothing when p is off the array.
  /// @throws invalid_argument if p is not finite.
  std::optional<int> cellContaining(const Vec2& p) const {
    DELTAARRAY_CHECK(p.allFinite(), "Grid::cellContaining: point must be finite, got ("
                                        << p.x() << ", " << p.y() << ")");
    // Far points are off the array before any rounding to a lattice index, which would
    // overflow an int (and wrap onto the array) beyond about 2^31 spacings.
    const Vec2 first = self().latticeCenter(0, 0),
               last = self().latticeCenter(kRows - 1, kCols - 1);
    const double margin = 2.0 * spacing();
    if (!(p.x() >= std::min(first.x(), last.x()) - margin &&
          p.x() <= std::max(first.x(), last.x()) + margin &&
          p.y() >= std::min(first.y(), last.y()) - margin &&
          p.y() <= std::max(first.y(), last.y()) + margin))
      return std::nullopt;
    const RowCol rc = self().nearestLattice(p);
    if (rc.row < 0 || rc.row >= kRows || rc.col < 0 || rc.col >= kCols) return std::nullopt;
    return rc.row * kCols + rc.col;
  }

  /// Axis-aligned box around every cell of the array (world frame, m).
  Box2 bounds() const {
    Box2 box;
    for (int r = 0; r < kRows; ++r) {
      // Only the first and last cell of a row can extend the box sideways; every cell of
      // the first and last row can extend it vertically.
      for (int c = 0; c < kCols; ++c) {
        if (r != 0 && r != kRows - 1 && c > 1 && c < kCols - 2) continue;
        const CellPolygon poly = cellPolygon(r * kCols + c);
        for (int k = 0; k < CellVertices; ++k)
          box.extend(poly.col(k));
      }
    }
    return box;
  }

  /// The cells that the segment from @p a to @p b passes through, in order from a to b.
  ///
  /// Consecutive cells share an edge (the line is contiguous, as a wall must be) whenever the
  /// segment stays over the array; where the segment passes exactly through a vertex, one of
  /// the cells that touch it is kept so that contiguity holds. Portions of the segment off the
  /// array contribute no cells. Not a hot path: allocates its result.
  /// @throws invalid_argument if a or b is not finite.
  std::vector<int> lineOfCells(const Vec2& a, const Vec2& b) const {
    DELTAARRAY_CHECK(a.allFinite() && b.allFinite(),
                     "Grid::lineOfCells: end points must be finite, got ("
                         << a.transpose() << ") and (" << b.transpose() << ")");
    struct Hit {
      int cell;
      double enter, exit;
    };
    std::vector<Hit> hits;
    const Vec2 d = b - a;
    const double circum = circumradius();
    const double len = d.norm();
    for (int i = 0; i < kSize; ++i) {
      const Vec2 c = center(i);
      // Cheap reject: distance from the centre to the segment exceeds the circumradius.
      const double t = len > 0 ? std::clamp((c - a).dot(d) / (len * len), 0.0, 1.0) : 0.0;
      if ((a + t * d - c).norm() > circum * (1 + 1e-9)) continue;
      // Cyrus-Beck clip of the segment against the cell's half-planes.
      double t0 = 0.0, t1 = 1.0;
      bool inside = true;
      for (const Vec2& n : cellFaceNormals()) {
        const double num = cellInradius() - n.dot(a - c);  // >= 0 when a is inside this plane
        const double den = n.dot(d);
        if (std::abs(den) < 1e-15) {
          if (num < -1e-12 * spacing_) inside = false;
          continue;
        }
        const double tt = num / den;
        if (den > 0)
          t1 = std::min(t1, tt);
        else
          t0 = std::max(t0, tt);
      }
      if (inside && t0 <= t1 + 1e-12) hits.push_back({i, t0, t1});
    }
    std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) {
      return x.enter < y.enter || (x.enter == y.enter && x.exit < y.exit);
    });
    // Chain the cells so that each next one is a neighbour of the last, taking the earliest
    // entry. Cells touched only at a vertex are skipped when a neighbour continues the line.
    std::vector<int> line;
    std::vector<bool> used(hits.size(), false);
    for (std::size_t start = 0; start < hits.size();) {
      if (used[start]) {
        ++start;
        continue;
      }
      used[start] = true;
      line.push_back(hits[start].cell);
      for (;;) {
        std::size_t next = hits.size();
        for (std::size_t j = 0; j < hits.size(); ++j) {
          if (used[j] || !areNeighbours(line.back(), hits[j].cell)) continue;
          if (next == hits.size() || hits[j].enter < hits[next].enter ||
              (hits[j].enter == hits[next].enter && hits[j].exit > hits[next].exit))
            next = j;
        }
        if (next == hits.size()) break;
        // Anything entered before the chosen neighbour is a vertex touch: drop it.
        for (std::size_t j = 0; j < hits.size(); ++j)
          if (!used[j] && hits[j].exit <= hits[next].enter + 1e-12 &&
              hits[j].enter <= hits[next].enter)
            used[j] = true;
        used[next] = true;
        line.push_back(hits[next].cell);
      }
    }
    return line;
  }

  /// Distance from a cell's centre to its farthest vertex, m.
  double circumradius() const { return spacing_ * Derived::unitVertices()[0].norm(); }

 protected:
  const Derived& self() const { return static_cast<const Derived&>(*this); }

 private:
  double spacing_;
};

/// Euclidean-style modulo: result in [0, m) also for negative @p a.
constexpr int positiveMod(int a, int m) {
  return ((a % m) + m) % m;
}

}  // namespace deltaarray
