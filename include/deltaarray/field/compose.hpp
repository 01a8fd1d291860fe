#pragma once
/// @file
/// Field composition: sums and scalings of fields.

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
