#pragma once
/// @file
/// Rigid planar motion as a velocity field: translation plus rotation about a point (an
/// extension of the paper's translation fields, Sec. IV).

#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// The velocity field of a rigid planar twist: V(p) = v + omega x (p - c), the velocity of
/// the point p of a body whose point c moves at v (m/s) while it turns at omega (rad/s) about
/// +z. A pure rotation about c is the case v = 0 (rotation()); a translation the case
/// omega = 0 (the same as UniformField).
///
/// Like the other open-loop fields (UniformField, RadialAttractor) it does not cap its speed,
/// which grows as |omega| |p - c| away from c: the ArrayController saturates each delta's
/// stroke at min(|V| / omega_gait, d1, workspace reach), keeping the direction, so a delta
/// far from c pushes tangentially at the gait's largest stroke. To keep every delta under an
/// object unsaturated (all fingertips in contact then agree on one rigid motion), keep
/// |v| + |omega| R <= omega_gait min(d1, reach) for the object's circumradius R about c
/// (Twist2::maxSpeedWithin); PoseFeedback chooses its twist that way.
/// Composes with the other fields (sum(), scaled()).
class TwistField {
 public:
  /// @param velocity v, velocity of the point @p center, m/s (finite).
  /// @param omega angular velocity about +z, rad/s (finite; > 0 turns counter-clockwise).
  /// @param center c, world x, y, m (finite, within +-kMaxPositionM, core/ranges.hpp).
  /// @throws invalid_argument for a non-finite value or a centre outside the position range.
  explicit TwistField(const Vec2& velocity = Vec2::Zero(), double omega = 0.0,
                      const Vec2& center = Vec2::Zero()) {
    setVelocity(velocity);
    setOmega(omega);
    setCenter(center);
  }

  /// From a twist whose reference point is @p center.
  /// @throws invalid_argument for a non-finite value.
  TwistField(const Twist2& twist, const Vec2& center) : TwistField(twist.v, twist.omega, center) {}

  /// A pure rotation at @p omega (rad/s) about @p center (m): V(p) = omega x (p - c).
  /// @throws invalid_argument for a non-finite value.
  static TwistField rotation(const Vec2& center, double omega) {
    checkPositions(center, "TwistField::rotation", "center (m)");
    checkFinite(omega, "TwistField::rotation", "omega (rad/s)");
    return TwistField(Vec2::Zero(), omega, center);
  }

  /// @throws invalid_argument for a non-finite velocity (the field is kept).
  void setVelocity(const Vec2& velocity) {
    checkAllFinite(velocity, "TwistField::setVelocity", "velocity (m/s)");
    v_ = velocity;
  }
  /// @throws invalid_argument for a non-finite omega (the field is kept).
  void setOmega(double omega) {
    checkFinite(omega, "TwistField::setOmega", "omega (rad/s)");
    omega_ = omega;
  }
  /// @throws invalid_argument for a centre that is not finite or outside the position range
  ///   (core/ranges.hpp; the field is kept).
  void setCenter(const Vec2& center) {
    checkPositions(center, "TwistField::setCenter", "center (m)");
    c_ = center;
  }
  /// Sets v and omega from @p twist (its reference point is the centre).
  /// @throws invalid_argument for a non-finite value (the field is kept).
  void setTwist(const Twist2& twist) {
    checkAllFinite(twist.v, "TwistField::setTwist", "twist velocity (m/s)");
    checkFinite(twist.omega, "TwistField::setTwist", "twist omega (rad/s)");
    v_ = twist.v;
    omega_ = twist.omega;
  }

  const Vec2& velocity() const { return v_; }
  double omega() const { return omega_; }
  const Vec2& center() const { return c_; }
  /// (v, omega) about the centre.
  Twist2 twist() const { return Twist2(v_, omega_); }

  /// VelocityField: v + omega x (p - c), m/s.
  Vec2 velocity(int /*index*/, const Vec2& world_p) const {
    return v_ + crossZ(omega_, world_p - c_);
  }

  /// Batched velocity() of deltas first .. first + n - 1 (field_traits.hpp): the same bits.
  /// @throws invalid_argument for blocks of different sizes or a negative @p first.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    checkVelocityBlock(first, world_p.rows(), out.rows(), -1, "TwistField::velocities");
    out.col(0) = v_.x() + (-omega_) * (world_p.col(1) - c_.y());
    out.col(1) = v_.y() + omega_ * (world_p.col(0) - c_.x());
  }

 private:
  Vec2 v_ = Vec2::Zero();
  double omega_ = 0.0;
  Vec2 c_ = Vec2::Zero();
};

static_assert(is_velocity_field_v<TwistField>, "deltaarray: TwistField must be a VelocityField");

}  // namespace deltaarray
