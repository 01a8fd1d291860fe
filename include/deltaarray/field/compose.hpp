#pragma once
/// @file
/// Field composition: sums and scalings of fields.

#include <algorithm>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// The pointwise sum of two fields.
template <typename A, typename B>
class SumField {
  static_assert(is_velocity_field_v<A> && is_velocity_field_v<B>,
                "deltaarray: SumField needs two VelocityField types");
  static_assert(!has_walls_v<A> && !has_walls_v<B>,
                "deltaarray: apply withWalls() last: a sum of fields would drop their walls");

 public:
  SumField(A a, B b) : a_(std::move(a)), b_(std::move(b)) {}
  Vec2 velocity(int index, const Vec2& p) const {
    return a_.velocity(index, p) + b_.velocity(index, p);
  }
  /// Batched velocity() (field_traits.hpp): each term batched when it is; allocation-free.
  /// @throws invalid_argument for blocks of different sizes or a negative @p first.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    checkVelocityBlock(first, world_p.rows(), out.rows(), -1, "SumField::velocities");
    constexpr Eigen::Index kChunk = 64;  // the second term's scratch lives on the stack
    Eigen::Array<double, Eigen::Dynamic, 2, Eigen::ColMajor, kChunk, 2> b;
    for (Eigen::Index k = 0; k < world_p.rows(); k += kChunk) {
      const Eigen::Index n = std::min(kChunk, world_p.rows() - k);
      const int at = first + static_cast<int>(k);
      b.resize(n, 2);
      fieldVelocities(a_, at, world_p.middleRows(k, n), out.middleRows(k, n));
      fieldVelocities(b_, at, world_p.middleRows(k, n), b);
      out.middleRows(k, n) += b;
    }
  }
  A& first() { return a_; }
  B& second() { return b_; }
  const A& first() const { return a_; }
  const B& second() const { return b_; }

 private:
  A a_;
  B b_;
};

/// A field multiplied by a constant factor.
template <typename F>
class ScaledField {
  static_assert(is_velocity_field_v<F>, "deltaarray: ScaledField needs a VelocityField type");
  static_assert(!has_walls_v<F>, "deltaarray: apply withWalls() last: scaling drops walls");

 public:
  /// @throws invalid_argument for a non-finite factor.
  ScaledField(F f, double factor) : f_(std::move(f)), k_(factor) {
    checkFinite(factor, "ScaledField", "factor");
  }
  Vec2 velocity(int index, const Vec2& p) const { return k_ * f_.velocity(index, p); }
  /// Batched velocity() (field_traits.hpp): the wrapped field's, batched when it is.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    fieldVelocities(f_, first, world_p, out);
    out *= k_;
  }
  F& inner() { return f_; }
  const F& inner() const { return f_; }
  double factor() const { return k_; }

 private:
  F f_;
  double k_;
};

/// a + b.
template <typename A, typename B>
SumField<A, B> sum(A a, B b) {
  return SumField<A, B>(std::move(a), std::move(b));
}

/// factor * f.
template <typename F>
ScaledField<F> scaled(F f, double factor) {
  return ScaledField<F>(std::move(f), factor);
}

}  // namespace deltaarray
