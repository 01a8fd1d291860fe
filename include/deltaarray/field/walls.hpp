#pragma once
/// @file
/// Raised "wall" deltas for hybrid control (paper Sec. VI-B).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// Which deltas are raised to form walls, and where inside its cell each wall delta stands.
///
/// A raised delta leaves the gait: it holds its fingertip still at the controller's wall
/// height, at its cell centre plus an optional horizontal offset. The offset lets a wall
/// shift continuously within its deltas' workspaces (the paper's variant that uses the
/// object's size) instead of only in whole cells.
class WallMask {
 public:
  /// A mask of @p size deltas, none raised. @throws invalid_argument if size < 0.
  explicit WallMask(int size = 0) {
    DELTAARRAY_CHECK(size >= 0, "WallMask: size must be >= 0, got " << size);
    raised_.assign(static_cast<std::size_t>(size), 0);
    offset_ = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(size, 2);
  }

  /// Raises the deltas in @p cells of a grid, e.g. the result of Grid::lineOfCells.
  /// @throws invalid_argument for an index out of range.
  template <typename Grid>
  static WallMask fromCells(const Grid& /*grid*/, const std::vector<int>& cells) {
    WallMask m(Grid::kSize);
    for (int c : cells)
      m.raise(c);
    return m;
  }

  /// Raises every delta whose score in @p scores (one per delta, e.g. a learned model's wall
  /// outputs) exceeds @p threshold. @throws invalid_argument for non-finite scores or threshold.
  static WallMask fromScores(const Eigen::Ref<const Eigen::VectorXd>& scores, double threshold) {
    checkAllFinite(scores, "WallMask::fromScores", "scores");
    checkFinite(threshold, "WallMask::fromScores", "threshold");
    WallMask m(static_cast<int>(scores.size()));
    for (Eigen::Index i = 0; i < scores.size(); ++i)
      if (scores[i] > threshold) m.raise(static_cast<int>(i));
    return m;
  }

  int size() const { return static_cast<int>(raised_.size()); }

  /// Raises delta @p index, its fingertip offset from the cell centre by @p offset (m).
  /// @throws invalid_argument for a bad index or a non-finite offset.
  void raise(int index, const Vec2& offset = Vec2::Zero()) {
    checkIndex(index, size(), "WallMask::raise", "index");
    DELTAARRAY_CHECK(offset.allFinite(),
                     "WallMask::raise: offset must be finite, got (" << offset.transpose() << ")");
    raised_[static_cast<std::size_t>(index)] = 1;
    offset_.row(index) = offset.transpose();
  }

  /// Lowers delta @p index back into the gait. @throws invalid_argument for a bad index.
  void lower(int index) {
    checkIndex(index, size(), "WallMask::lower", "index");
    raised_[static_cast<std::size_t>(index)] = 0;
    offset_.row(index).setZero();
  }

  /// Lowers every delta.
  void clear() {
    std::fill(raised_.begin(), raised_.end(), std::uint8_t{0});
    offset_.setZero();
  }

  bool raised(int index) const {
    DELTAARRAY_ASSERT(index >= 0 && index < size());
    return raised_[static_cast<std::size_t>(index)] != 0;
  }
  Vec2 offset(int index) const {
    DELTAARRAY_ASSERT(index >= 0 && index < size());
    return offset_.row(index).transpose();
  }
  /// Number of raised deltas.
  int count() const {
    int n = 0;
    for (auto r : raised_)
      n += r;
    return n;
  }

 private:
  std::vector<std::uint8_t> raised_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> offset_;
};

/// A field with wall deltas: every other delta follows @p F, raised ones stand still.
template <typename F>
class WithWalls {
  static_assert(is_velocity_field_v<F>, "deltaarray: WithWalls needs a VelocityField type");
  static_assert(!has_walls_v<F>, "deltaarray: WithWalls of a field that already has walls");

 public:
  WithWalls(F field, WallMask mask) : f_(std::move(field)), mask_(std::move(mask)) {}

  Vec2 velocity(int index, const Vec2& p) const { return f_.velocity(index, p); }
  /// Batched velocity() (field_traits.hpp): the wrapped field's, batched when it is.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    fieldVelocities(f_, first, world_p, out);
  }
  bool raised(int index) const { return mask_.raised(index); }
  Vec2 wallOffset(int index) const { return mask_.offset(index); }

  F& inner() { return f_; }
  const F& inner() const { return f_; }
  WallMask& mask() { return mask_; }
  const WallMask& mask() const { return mask_; }

 private:
  F f_;
  WallMask mask_;
};

/// @p field with the walls of @p mask.
template <typename F>
WithWalls<F> withWalls(F field, WallMask mask) {
  return WithWalls<F>(std::move(field), std::move(mask));
}

}  // namespace deltaarray
