#pragma once
/// @file
/// Planar rigid motion: the pose of the carried object in the array's plane (SE(2)) and its
/// velocity (a planar twist).
///
/// A Pose2 `world_T_object` maps object-frame points to the world frame:
/// world_p = R(yaw) object_p + (x, y). Headings are kept in (-pi, pi] by the helpers that
/// produce them (wrapAngle). The helpers are pure arithmetic: they do not validate (a NaN in
/// gives a NaN out); the classes that take poses from users (PoseFeedback, PosePath) do.

#include <cmath>
#include <ostream>

#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// @p angle (rad) wrapped to (-pi, pi]: the representative of angle + 2 pi k in that interval.
///
/// Exact for every finite input (std::remainder is exact), so angles that are already in
/// (-pi, pi] come back unchanged; -pi maps to pi. NaN and infinity give NaN.
inline double wrapAngle(double angle) {
  double r = std::remainder(angle, kTwoPi);  // in [-pi, pi]
  if (r <= -kPi) r += kTwoPi;
  return r;
}

/// @p angle (rad) wrapped to (-period / 2, period / 2]: wrapAngle for a shape that looks the
/// same every @p period rad (a square: pi / 2). @p period must be > 0 (not checked).
inline double wrapAngle(double angle, double period) {
  double r = std::remainder(angle, period);  // in [-period / 2, period / 2]
  if (r <= -0.5 * period) r += period;
  return r;
}

/// The heading error @p angle (rad) to the nearest equivalent heading of a footprint of
/// @p symmetry-fold symmetry (it looks the same after a turn of 2 pi / symmetry): wrapped to
/// (-pi / symmetry, pi / symmetry]. @p symmetry 0 is continuous symmetry (a disk; as
/// PlanarShape::kContinuousSymmetry): every heading is equivalent, the error is 0. @p symmetry
/// must be >= 0 (not checked).
inline double symmetricHeadingError(double angle, int symmetry) {
  if (symmetry == 0) return 0.0 * angle;  // NaN stays NaN
  return symmetry == 1 ? wrapAngle(angle) : wrapAngle(angle, kTwoPi / symmetry);
}

/// The planar vector omega x r for omega about +z: omega (-r_y, r_x).
inline Vec2 crossZ(double omega, const Vec2& r) {
  return Vec2(-omega * r.y(), omega * r.x());
}

/// A pose in the plane (an element of SE(2)): position (x, y), m, and heading yaw, rad, about
/// +z from the world x axis.
struct Pose2 {
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double yaw = 0.0;  ///< rad (kept in (-pi, pi] by the helpers below; any value is accepted)

  /// The identity.
  Pose2() = default;
  /// At (@p x_, @p y_), m, heading @p yaw_, rad.
  Pose2(double x_, double y_, double yaw_) : x(x_), y(y_), yaw(yaw_) {}
  /// At @p position, m, heading @p yaw_, rad.
  Pose2(const Vec2& position, double yaw_) : x(position.x()), y(position.y()), yaw(yaw_) {}

  /// The identity pose.
  static Pose2 identity() { return Pose2(); }

  /// (x, y), m.
  Vec2 position() const { return Vec2(x, y); }
  /// The rotation matrix R(yaw).
  Mat2 rotation() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    Mat2 r;
    r << c, -s, s, c;
    return r;
  }
  /// Maps a point of this pose's frame into the parent frame: R(yaw) p + (x, y).
  Vec2 transform(const Vec2& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return Vec2(c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y);
  }
  /// True when x, y and yaw are all finite.
  bool isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(yaw); }
};

/// a_T_c = a_T_b * b_T_c: the pose @p b_T_c expressed in the frame of which @p a_T_b is the
/// pose of b. The heading is wrapped to (-pi, pi].
inline Pose2 compose(const Pose2& a_T_b, const Pose2& b_T_c) {
  return Pose2(a_T_b.transform(b_T_c.position()), wrapAngle(a_T_b.yaw + b_T_c.yaw));
}

/// b_T_a from a_T_b: R^T (-t), heading -yaw (wrapped).
inline Pose2 inverse(const Pose2& a_T_b) {
  const double c = std::cos(a_T_b.yaw), s = std::sin(a_T_b.yaw);
  return Pose2(-(c * a_T_b.x + s * a_T_b.y), -(-s * a_T_b.x + c * a_T_b.y), wrapAngle(-a_T_b.yaw));
}

/// a_T_b = inverse(world_T_a) * world_T_b: pose @p world_T_b seen from pose @p world_T_a
/// (the relative pose, e.g. the error of a measured pose in the goal's frame).
inline Pose2 between(const Pose2& world_T_a, const Pose2& world_T_b) {
  return compose(inverse(world_T_a), world_T_b);
}

/// a_T_b * b_T_c.
inline Pose2 operator*(const Pose2& a_T_b, const Pose2& b_T_c) {
  return compose(a_T_b, b_T_c);
}

/// The pose a fraction @p s of the way from @p a to @p b: position linear along the segment,
/// heading a.yaw + s wrapAngle(b.yaw - a.yaw) (the shortest turn; wrapped). s = 0 gives a
/// (heading wrapped), s = 1 gives b (heading wrapped); s outside [0, 1] extrapolates. Turns
/// of more than pi between two poses need intermediate poses.
inline Pose2 interpolate(const Pose2& a, const Pose2& b, double s) {
  return Pose2(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y),
               wrapAngle(a.yaw + s * wrapAngle(b.yaw - a.yaw)));
}

/// Writes "(x, y, yaw)".
inline std::ostream& operator<<(std::ostream& os, const Pose2& p) {
  return os << "(" << p.x << ", " << p.y << ", " << p.yaw << ")";
}

/// A rigid planar velocity (a twist): the velocity v (m/s) of a reference point and the
/// angular velocity omega (rad/s) about +z. A point at offset r (m) from the reference point
/// moves at v + omega x r.
struct Twist2 {
  Vec2 v = Vec2::Zero();  ///< linear velocity of the reference point, m/s
  double omega = 0.0;     ///< angular velocity about +z, rad/s

  /// Zero.
  Twist2() = default;
  /// @p v_ (m/s) and @p omega_ (rad/s).
  Twist2(const Vec2& v_, double omega_) : v(v_), omega(omega_) {}

  /// Velocity of the point at offset @p r (m) from the reference point: v + omega x r, m/s.
  Vec2 velocityAt(const Vec2& r) const { return v + crossZ(omega, r); }

  /// The largest speed of any point within @p radius (m) of the reference point:
  /// max over |r| <= radius of |v + omega x r| = |v| + |omega| radius (omega x r sweeps the
  /// whole disk of radius |omega| radius, so the maximum is attained where it is parallel to
  /// v), m/s.
  double maxSpeedWithin(double radius) const { return v.norm() + std::abs(omega) * radius; }

  /// True when v and omega are finite.
  bool isFinite() const { return v.allFinite() && std::isfinite(omega); }
};

/// Writes "(vx, vy; omega)".
inline std::ostream& operator<<(std::ostream& os, const Twist2& t) {
  return os << "(" << t.v.x() << ", " << t.v.y() << "; " << t.omega << ")";
}

}  // namespace deltaarray
