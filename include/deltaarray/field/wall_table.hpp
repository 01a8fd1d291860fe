#pragma once
/// @file
/// The paper's hybrid-control policy (Sec. VI-B) as one vector: what its wall MLP learns.

#include <Eigen/Core>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/fields.hpp"
#include "deltaarray/field/walls.hpp"

namespace deltaarray {

/// A velocity table with walls, the policy the paper's hybrid controller outputs per delta:
/// Vx, Vy and whether the delta is raised.
template <typename Grid>
using WallTableField = WithWalls<GridTableField<Grid>>;

/// @p field as the vector [Vx(0 .. N-1); Vy(0 .. N-1); wall(0 .. N-1)], N = Grid::kSize, with
/// wall 1 for a raised delta and 0 for the others: the target of the paper's wall MLP (three
/// outputs per delta). The walls' in-cell offsets are not part of it (the paper's walls stand
/// at their cell centres).
/// @throws invalid_argument for a mask that is not one entry per delta.
template <typename Grid>
Eigen::VectorXd encodeWallTable(const WallTableField<Grid>& field) {
  constexpr int n = Grid::kSize;
  DELTAARRAY_CHECK(field.mask().size() == n,
                   "encodeWallTable: the wall mask must hold one entry "
                   "per delta ("
                       << n << "), got " << field.mask().size());
  Eigen::VectorXd y(3 * n);
  y << field.inner().table().col(0), field.inner().table().col(1), Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i)
    if (field.raised(i)) y[2 * n + i] = 1.0;
  return y;
}

/// The policy a vector of encodeWallTable()'s layout stands for, e.g. a learned model's
/// output: the velocity table from its first 2N values, raised every delta whose wall value
/// exceeds @p threshold (0.5: the nearer of 0 and 1).
/// @throws invalid_argument for a vector that is not 3N long, non-finite values or threshold.
template <typename Grid>
WallTableField<Grid> decodeWallTable(const Eigen::Ref<const Eigen::VectorXd>& y,
                                     double threshold = 0.5) {
  constexpr int n = Grid::kSize;
  DELTAARRAY_CHECK(y.size() == 3 * n, "decodeWallTable: the vector must hold 3 values per delta ("
                                          << 3 * n << "), got " << y.size());
  checkAllFinite(y, "decodeWallTable", "y");
  checkFinite(threshold, "decodeWallTable", "threshold");
  GridTableField<Grid> table;
  for (int i = 0; i < n; ++i)
    table.set(i, Vec2(y[i], y[n + i]));
  return withWalls(std::move(table), WallMask::fromScores(y.tail(n), threshold));
}

}  // namespace deltaarray
