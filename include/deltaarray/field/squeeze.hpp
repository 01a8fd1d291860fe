#pragma once
/// @file
/// The fields of sensorless part orienting (issue 30): the squeeze field about a line, the
/// unit radial field, and their "universal feeder" sum with a small uniform field (Böhringer,
/// Donald, Kavraki and Lamiraux). Each is open loop: nothing in it knows where the part is,
/// so every delta of the array runs it. What a part does on them is predicted from its
/// outline by geometry/squeeze.hpp.

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/compose.hpp"
#include "deltaarray/field/field_traits.hpp"
#include "deltaarray/field/fields.hpp"
#include "deltaarray/field/schedule.hpp"

namespace deltaarray {

/// The squeeze field about a line: every point moves at @p speed towards the line, along its
/// normal. With n the line's unit normal (its direction turned +90 deg) and d = n . (p - q)
/// the signed distance of p from the line through q,
///   V(p) = -speed s(d) n,   s(d) = sign(d)                      (linearZone w = 0),
///                           s(d) = clamp(2 d / w, -1, 1)        (w > 0),
/// the ideal squeeze field of Böhringer, Donald and MacDonald ("Programmable vector fields
/// for distributed manipulation, with applications to MEMS actuator arrays and vibratory
/// parts feeders", IJRR 18(2), 1999): a part on it comes to rest straddling the
/// line with the line bisecting its area, in one of finitely many orientations
/// (squeezeFunction(), geometry/squeeze.hpp). On the line itself (d = 0) the velocity is 0.
///
/// The linear zone (the band |d| < w / 2, where the speed grows linearly from 0 on the line)
/// keeps the deltas near the line from reversing their push every tick on the discrete array
/// (chatter): with w of about a delta spacing the deltas that straddle the line slow down
/// instead. w = 0 is the ideal sign field the prediction assumes.
///
/// Like the other fields it does not saturate itself: |V| <= speed everywhere, and the
/// ArrayController caps each delta's stroke at min(|V| / omega_gait, d1, reach), keeping the
/// direction; keep speed within the gait's unsaturated range (omega_gait min(d1, reach)) so
/// every delta under the part pushes as hard. Batched (velocities()) with the same bits as
/// velocity(); composes with sum() and scaled().
class SqueezeField {
 public:
  /// The squeeze about the line through @p point along @p direction.
  /// @param point a point of the line, world x, y, m (within the position range).
  /// @param direction the line's direction (any finite non-zero vector; normalised here).
  /// @param speed the push towards the line, m/s (within [0, kMaxSpeedMps]).
  /// @param linearZone w, the width of the band about the line where the speed grows
  ///   linearly, m (finite, >= 0; 0: the ideal sign field).
  /// @throws invalid_argument naming SqueezeField for a zero or non-finite direction, a point
  ///   outside the position range, a speed outside the speed range or a negative or
  ///   non-finite linear zone.
  SqueezeField(const Vec2& point, const Vec2& direction, double speed, double linearZone = 0.0) {
    setLine(point, direction);
    setSpeed(speed, linearZone);
  }

  /// The squeeze about the line of direction angle @p angle (rad, from world +x) at signed
  /// offset @p offset (m) from the world origin along its normal n = (-sin, cos): the points p
  /// with n . p = offset.
  /// @throws invalid_argument naming SqueezeField::fromAngle for a non-finite angle, an offset
  ///   outside the position range, or a bad speed or linear zone (as the constructor).
  static SqueezeField fromAngle(double angle, double offset, double speed,
                                double linearZone = 0.0) {
    checkFinite(angle, "SqueezeField::fromAngle", "line angle (rad)");
    checkPosition(offset, "SqueezeField::fromAngle", "line offset (m)");
    const Vec2 direction(std::cos(angle), std::sin(angle));
    const Vec2 normal(-direction.y(), direction.x());
    return SqueezeField(offset * normal, direction, speed, linearZone);
  }

  /// Moves the line. @throws invalid_argument as the constructor (the field is kept).
  void setLine(const Vec2& point, const Vec2& direction) {
    const char* where = "SqueezeField";
    checkPositions(point, where, "line point (m)");
    checkAllFinite(direction, where, "line direction");
    const double norm = direction.norm();
    DELTAARRAY_CHECK(norm > 0.0 && std::isfinite(norm),
                     where << ": expected a non-zero line direction, got (" << direction.transpose()
                           << ") (a degenerate line)");
    point_ = point;
    direction_ = direction / norm;
    normal_ = Vec2(-direction_.y(), direction_.x());
  }

  /// Sets the speed (m/s) and the linear zone's width (m).
  /// @throws invalid_argument as the constructor (the field is kept).
  void setSpeed(double speed, double linearZone = 0.0) {
    checkSpeed(speed, "SqueezeField", "speed (m/s)");
    checkNonNegative(linearZone, "SqueezeField", "linear zone width (m)");
    DELTAARRAY_CHECK(linearZone <= kMaxPositionM, "SqueezeField: linear zone width must be <= "
                                                      << kMaxPositionM << " m, got " << linearZone);
    speed_ = speed;
    zone_ = linearZone;
    inverseHalfZone_ = linearZone > 0.0 ? 2.0 / linearZone : 0.0;
  }

  const Vec2& point() const { return point_; }          ///< a point of the line, m
  const Vec2& direction() const { return direction_; }  ///< the line's unit direction
  const Vec2& normal() const { return normal_; }        ///< its unit normal (direction + 90 deg)
  double speed() const { return speed_; }               ///< m/s
  double linearZone() const { return zone_; }           ///< the linear band's width, m
  /// The line's direction angle, rad, in (-pi, pi].
  double angle() const { return std::atan2(direction_.y(), direction_.x()); }

  /// Signed distance of @p world_p from the line, m (> 0 on the normal's side).
  double signedDistance(const Vec2& world_p) const {
    return normal_.x() * (world_p.x() - point_.x()) + normal_.y() * (world_p.y() - point_.y());
  }

  /// VelocityField: -speed s(d) n, m/s (the class comment).
  Vec2 velocity(int /*index*/, const Vec2& world_p) const { return push(world_p.x(), world_p.y()); }

  /// Batched velocity() of deltas first .. first + n - 1 (field_traits.hpp): the same bits.
  /// @throws invalid_argument for blocks of different sizes or a negative @p first.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    checkVelocityBlock(first, world_p.rows(), out.rows(), -1, "SqueezeField::velocities");
    for (Eigen::Index k = 0; k < world_p.rows(); ++k) {
      const Vec2 v = push(world_p(k, 0), world_p(k, 1));
      out(k, 0) = v.x();
      out(k, 1) = v.y();
    }
  }

 private:
  Vec2 push(double x, double y) const {
    const double d = normal_.x() * (x - point_.x()) + normal_.y() * (y - point_.y());
    const double s = zone_ > 0.0 ? std::min(std::max(d * inverseHalfZone_, -1.0), 1.0)
                                 : static_cast<double>(d > 0.0) - static_cast<double>(d < 0.0);
    const double m = -speed_ * s;
    return Vec2(m * normal_.x(), m * normal_.y());
  }

  Vec2 point_ = Vec2::Zero();
  Vec2 direction_ = Vec2::UnitX();
  Vec2 normal_ = Vec2::UnitY();
  double speed_ = 0.0;
  double zone_ = 0.0;
  double inverseHalfZone_ = 0.0;
};

/// The unit radial field: every point moves at @p speed towards a centre c,
///   V(p) = -speed (p - c) / max(|p - c|, r0),
/// the radial part of the universal feeder field (universalField()). Its potential is
/// speed |p - c|, so a part comes to rest with its areal Fermat-Weber point on c, in any
/// orientation (universalRestPose(), geometry/squeeze.hpp). Within the core radius r0 the
/// speed falls linearly to 0 at c (so the deltas about c do not chatter on the discrete
/// array); r0 = 0 is the ideal field (V(c) = 0). |V| <= speed; batched with the same bits as
/// velocity(); saturated by the controller as SqueezeField is.
class UnitRadialField {
 public:
  /// @param center c, world x, y, m (within the position range).
  /// @param speed m/s (within [0, kMaxSpeedMps]).
  /// @param coreRadius r0, m (finite, >= 0).
  /// @throws invalid_argument naming UnitRadialField for a value outside those ranges.
  explicit UnitRadialField(const Vec2& center = Vec2::Zero(), double speed = 0.02,
                           double coreRadius = 0.0) {
    checkPositions(center, "UnitRadialField", "center (m)");
    checkSpeed(speed, "UnitRadialField", "speed (m/s)");
    checkNonNegative(coreRadius, "UnitRadialField", "core radius (m)");
    DELTAARRAY_CHECK(coreRadius <= kMaxPositionM, "UnitRadialField: core radius must be <= "
                                                      << kMaxPositionM << " m, got " << coreRadius);
    c_ = center;
    speed_ = speed;
    r0_ = coreRadius;
  }

  const Vec2& center() const { return c_; }  ///< m
  double speed() const { return speed_; }    ///< m/s
  double coreRadius() const { return r0_; }  ///< m

  /// VelocityField: -speed (p - c) / max(|p - c|, r0), m/s (0 at c).
  Vec2 velocity(int /*index*/, const Vec2& world_p) const { return pull(world_p.x(), world_p.y()); }

  /// Batched velocity() of deltas first .. first + n - 1 (field_traits.hpp): the same bits.
  /// @throws invalid_argument for blocks of different sizes or a negative @p first.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    checkVelocityBlock(first, world_p.rows(), out.rows(), -1, "UnitRadialField::velocities");
    for (Eigen::Index k = 0; k < world_p.rows(); ++k) {
      const Vec2 v = pull(world_p(k, 0), world_p(k, 1));
      out(k, 0) = v.x();
      out(k, 1) = v.y();
    }
  }

 private:
  Vec2 pull(double x, double y) const {
    const double dx = x - c_.x(), dy = y - c_.y();
    const double r = std::max(std::sqrt(dx * dx + dy * dy), r0_);
    const double m = r > 0.0 ? -speed_ / r : 0.0;
    return Vec2(m * dx, m * dy);
  }

  Vec2 c_ = Vec2::Zero();
  double speed_ = 0.0;
  double r0_ = 0.0;
};

/// The universal feeder field: a unit radial field plus a small uniform one (UnitRadialField
/// + UniformField, by sum()).
using UniversalField = SumField<UnitRadialField, UniformField>;

/// The universal feeder field of Böhringer, Donald, Kavraki and Lamiraux ("Part orientation
/// with one or two stable equilibria using programmable force fields", IEEE Trans. Robotics
/// and Automation 16(2), 2000): V(p) = -speed (p - c) / |p - c| + delta e, with a small
/// uniform part delta e. On it every part without rotational symmetry whose areal
/// Fermat-Weber point differs from its centroid has one stable rest pose
/// (universalRestPose(), geometry/squeeze.hpp); @p uniform should be small against @p speed
/// (the prediction is first order in |uniform| / speed).
/// @param center c, m; @param speed the radial speed, m/s; @param uniform delta e, m/s
///   (finite); @param coreRadius the radial field's linear core, m (UnitRadialField).
/// @throws invalid_argument naming the field that refuses its argument.
inline UniversalField universalField(const Vec2& center, double speed, const Vec2& uniform,
                                     double coreRadius = 0.0) {
  return sum(UnitRadialField(center, speed, coreRadius), UniformField(uniform));
}

/// An open-loop sequence of squeezes: stage k the squeeze about the line through @p point at
/// direction angle @p angles[k] (rad, from world +x) for @p stageDuration seconds, each with
/// the same speed and linear zone (SqueezeField). What a squeeze plan (planSqueezes(),
/// geometry/squeeze.hpp) runs as.
/// @throws invalid_argument naming squeezeSchedule for no angles, a non-finite angle or a bad
///   duration, and as SqueezeField for a bad point, speed or zone.
inline FieldSchedule<SqueezeField> squeezeSchedule(const std::vector<double>& angles,
                                                   double stageDuration, const Vec2& point,
                                                   double speed, double linearZone = 0.0) {
  DELTAARRAY_CHECK(!angles.empty(),
                   "squeezeSchedule: expected at least one squeeze angle, got none "
                   "(an empty schedule)");
  std::vector<FieldSchedule<SqueezeField>::Stage> stages;
  stages.reserve(angles.size());
  for (const double a : angles) {
    checkFinite(a, "squeezeSchedule", "squeeze angle (rad)");
    stages.push_back(
        {SqueezeField(point, Vec2(std::cos(a), std::sin(a)), speed, linearZone), stageDuration});
  }
  return FieldSchedule<SqueezeField>(std::move(stages));
}

static_assert(is_velocity_field_v<SqueezeField> && has_batch_velocities_v<SqueezeField>,
              "deltaarray: SqueezeField must be a batched VelocityField");
static_assert(is_velocity_field_v<UnitRadialField> && has_batch_velocities_v<UnitRadialField>,
              "deltaarray: UnitRadialField must be a batched VelocityField");

}  // namespace deltaarray
