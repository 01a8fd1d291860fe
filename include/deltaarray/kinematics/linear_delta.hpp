#pragma once
/// @file
/// The linear delta robot: three vertical prismatic actuators (Kossel style) 120 degrees
/// apart, each carriage joined by a parallelogram leg to an effector of fixed orientation.
///
/// Actuators are vertical, parallel to the robot's axis, as on the published 8x8 linear delta
/// arrays (one linear actuator per leg standing under the effector). Robot frame: origin on the
/// axis in the plane of the carriages' leg joints at carriage height 0; z along the axis
/// towards the effector; actuator k at azimuth phi_k = 2 pi k / 3, counter-clockwise from +x
/// seen from +z. Joint value s_k: height of carriage k's leg joint above that plane, m.
///
/// With e = R - r and u_k = (cos phi_k, sin phi_k, 0), the constraints are
/// F_k(p, s_k) = |p - e u_k - s_k e_z|^2 - l^2 = 0 (docs/kinematics.md).

#include <algorithm>
#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/kinematics/detail/delta_common.hpp"
#include "deltaarray/kinematics/detail/delta_robot_base.hpp"
#include "deltaarray/kinematics/reach.hpp"

namespace deltaarray {

/// Geometry of a linear delta. Lengths in m.
///
/// Defaults: the published 8x8 linear delta array's robot, base triangle side 43 mm, platform
/// triangle side 15 mm, leg 45 mm, with actuators and platform joints at the triangles'
/// vertices (radius side / sqrt(3)), as in that project's kinematics code. The 20 mm stroke
/// [0, 20 mm] and the home at mid-stroke are assumptions: set your actuator's numbers.
struct LinearDeltaGeometry {
  double baseRadius = 0.043 / 1.7320508075688772;      ///< R: axis to each actuator, m (> r)
  double platformRadius = 0.015 / 1.7320508075688772;  ///< r: axis to each leg joint, m (> 0)
  double leg = 0.045;           ///< l: carriage joint to platform joint, m (> R - r)
  double strokeMin = 0.0;       ///< lowest carriage height, m
  double strokeMax = 0.020;     ///< highest carriage height, m (> strokeMin)
  double homeStroke = 0.010;    ///< carriage height of the home pose (all three equal), m
  double maxLegTilt = kPi / 2;  ///< largest leg angle from the actuator axis, rad, in (0, pi/2]
                                ///< (flexure or ball-joint limit; pi/2 means none)

  /// Geometry from the equilateral triangles' side lengths (joints at the vertices).
  /// @throws invalid_argument when a side or the leg is not finite and > 0.
  static LinearDeltaGeometry fromSides(double baseSide, double platformSide, double leg) {
    checkPositive(baseSide, "LinearDeltaGeometry::fromSides", "baseSide (m)");
    checkPositive(platformSide, "LinearDeltaGeometry::fromSides", "platformSide (m)");
    checkPositive(leg, "LinearDeltaGeometry::fromSides", "leg (m)");
    LinearDeltaGeometry g;
    g.baseRadius = baseSide / 1.7320508075688772;
    g.platformRadius = platformSide / 1.7320508075688772;
    g.leg = leg;
    return g;
  }
};

/// Linear delta robot: inverse and forward kinematics, Jacobian, singularity measure.
///
/// Immutable after construction, cheap to copy, all queries const and allocation-free.
/// Every query returns a Reach status and writes its output only when the status is kOk.
/// Satisfies the DeltaRobot interface (deltaarray/kinematics/delta_robot_traits.hpp); the
/// Jacobians, singularity measure, limits and home pose come from detail::DeltaRobotBase,
/// with b_k = -(p - c_k) . e_z (a leg's height over its carriage).
class LinearDelta : public detail::DeltaRobotBase<LinearDelta> {
 public:
  /// The geometry type.
  using Geometry = LinearDeltaGeometry;
  /// Name used in messages.
  static constexpr const char* kName = "LinearDelta";

  /// @param geometry lengths and limits, see LinearDeltaGeometry.
  /// @throws invalid_argument when a length is not finite and > 0, R <= r (the legs would
  ///   all meet the axis), strokeMin >= strokeMax, homeStroke is outside the stroke,
  ///   maxLegTilt is not in (0, pi/2], or the leg cannot close: l <= R - r, or the home pose
  ///   exceeds maxLegTilt.
  explicit LinearDelta(const Geometry& geometry = {});

  /// The geometry this robot was built with.
  const Geometry& geometry() const { return g_; }

  /// Inverse kinematics: carriage heights @p q (m) that put the effector at @p p (m).
  /// Per leg: d_k^2 = |p_xy - e u_k|^2, s_k = z - sqrt(l^2 - d_k^2) (the effector above the
  /// carriages, legs pointing up).
  /// @return kOk (q written), kOutOfReach (d_k >= l), kJointLimit (stroke or leg tilt), or
  ///   kSingular (parallel singularity or the other assembly mode).
  /// @throws invalid_argument when @p p is not finite.
  Reach inverse(const Vec3& p, Vec3& q) const;

  /// Forward kinematics: effector position @p p (m) for carriage heights @p q (m), by the
  /// closed-form intersection of the spheres of radius l around e u_k + s_k e_z, keeping the
  /// solution above their plane (det[p - c_k] > 0) and with every leg above its carriage, so
  /// that inverse(forward(q)) == q for every q it accepts.
  /// @return kOk (p written), kJointLimit (stroke, or a leg at or past horizontal or beyond
  ///   maxLegTilt), kOutOfReach or kSingular.
  /// @throws invalid_argument when @p q is not finite.
  Reach forward(const Vec3& q, Vec3& p) const;

  /// Sphere centre c_k = e u_k + s e_z (carriage joint moved inwards by r), m.
  Vec3 sphereCentre(int k, double s) const {
    return Vec3(e_ * detail::kArmCos[k], e_ * detail::kArmSin[k], s);
  }

 private:
  friend class detail::DeltaRobotBase<LinearDelta>;
  // Constraint rows w_k = p - c_k and half-derivatives b_k = -w_k.z.
  void constraints(const Vec3& p, const Vec3& q, Mat3& w, Vec3& b) const {
    for (int k = 0; k < 3; ++k)
      w.row(k) = (p - sphereCentre(k, q(k))).transpose();
    b = -w.col(2);
  }
  double legLength() const { return g_.leg; }

  Geometry g_;
  double e_ = 0.0;  // R - r
  double minCosTilt_ = 0.0;
  double limitTol_ = 0.0;  // rounding slack at the stroke limits, m
};

// ---- definitions -------------------------------------------------------------------------

inline LinearDelta::LinearDelta(const Geometry& geometry) : g_(geometry) {
  checkPositive(g_.baseRadius, "LinearDelta", "baseRadius R (m)");
  checkPositive(g_.platformRadius, "LinearDelta", "platformRadius r (m)");
  checkPositive(g_.leg, "LinearDelta", "leg l (m)");
  checkFinite(g_.strokeMin, "LinearDelta", "strokeMin (m)");
  checkFinite(g_.strokeMax, "LinearDelta", "strokeMax (m)");
  DELTAARRAY_CHECK(g_.strokeMin < g_.strokeMax, "LinearDelta: strokeMin must be < strokeMax, got ["
                                                    << g_.strokeMin << ", " << g_.strokeMax
                                                    << "] m");
  checkInRange(g_.homeStroke, g_.strokeMin, g_.strokeMax, "LinearDelta",
               "homeStroke (m, within the stroke)");
  DELTAARRAY_CHECK(std::isfinite(g_.maxLegTilt) && g_.maxLegTilt > 0.0 && g_.maxLegTilt <= kPi / 2,
                   "LinearDelta: maxLegTilt must be in (0, pi/2] rad, got " << g_.maxLegTilt);
  setJointLimits(g_.strokeMin, g_.strokeMax);
  e_ = g_.baseRadius - g_.platformRadius;
  limitTol_ = 1e-12 * (g_.strokeMax - g_.strokeMin);
  DELTAARRAY_CHECK(e_ > 0.0, "LinearDelta: baseRadius R = "
                                 << g_.baseRadius
                                 << " m must be > platformRadius r = " << g_.platformRadius
                                 << " m (else the legs meet the axis and the platform is free)");
  DELTAARRAY_CHECK(g_.leg > e_, "LinearDelta: geometry cannot close: leg l = "
                                    << g_.leg << " m must be > R - r = " << e_
                                    << " m (the leg is too short to reach the platform)");
  minCosTilt_ = g_.maxLegTilt >= kPi / 2 ? 0.0 : std::cos(g_.maxLegTilt);
  DELTAARRAY_CHECK(std::sqrt(g_.leg * g_.leg - e_ * e_) >= minCosTilt_ * g_.leg,
                   "LinearDelta: the home pose tilts the legs by "
                       << std::asin(e_ / g_.leg) << " rad, more than maxLegTilt = " << g_.maxLegTilt
                       << " rad");
  setHome(Vec3::Constant(g_.homeStroke),
          Vec3(0.0, 0.0, g_.homeStroke + std::sqrt(g_.leg * g_.leg - e_ * e_)),
          e_ + g_.leg + (g_.strokeMax - g_.strokeMin) + g_.leg);
}

inline Reach LinearDelta::inverse(const Vec3& p, Vec3& q) const {
  checkAllFinite(p, "LinearDelta::inverse", "effector position p (m)");
  const double ll = g_.leg * g_.leg;
  Vec3 s;
  bool limit = false;
  for (int k = 0; k < 3; ++k) {
    const double dx = p.x() - e_ * detail::kArmCos[k];
    const double dy = p.y() - e_ * detail::kArmSin[k];
    const double h2 = ll - (dx * dx + dy * dy);
    if (!(h2 > 0.0)) return Reach::kOutOfReach;
    const double h = std::sqrt(h2);
    const double sk = p.z() - h;
    // A pose at a limit (e.g. forward() of q on the limit) must round-trip despite rounding.
    if (sk < g_.strokeMin - limitTol_ || sk > g_.strokeMax + limitTol_ || h < minCosTilt_ * g_.leg)
      limit = true;
    s(k) = std::min(std::max(sk, g_.strokeMin), g_.strokeMax);
  }
  if (limit) return Reach::kJointLimit;
  if (!(detail::assemblyDet(p, sphereCentre(0, s(0)), sphereCentre(1, s(1)),
                            sphereCentre(2, s(2))) > detail::kSingularTol * g_.leg * ll))
    return Reach::kSingular;
  q = s;
  return Reach::kOk;
}

inline Reach LinearDelta::forward(const Vec3& q, Vec3& p) const {
  checkAllFinite(q, "LinearDelta::forward", "carriage heights q (m)");
  if (!withinLimits(q)) return Reach::kJointLimit;
  Vec3 x;
  const Reach r = detail::intersectThreeSpheres(sphereCentre(0, q(0)), sphereCentre(1, q(1)),
                                                sphereCentre(2, q(2)), g_.leg, x);
  if (!ok(r)) return r;
  // Only the branch inverse() returns: every leg rises from its carriage (h_k = z - s_k > 0,
  // within the tilt limit) and the pose passes inverse()'s singularity test. The sphere
  // intersection alone also admits legs pointing down past a carriage when the stroke is long.
  for (int k = 0; k < 3; ++k) {
    const double h = x.z() - q(k);
    if (!(h > 0.0) || h < minCosTilt_ * g_.leg) return Reach::kJointLimit;
  }
  if (!(detail::assemblyDet(x, sphereCentre(0, q(0)), sphereCentre(1, q(1)),
                            sphereCentre(2, q(2))) >
        detail::kSingularTol * g_.leg * g_.leg * g_.leg))
    return Reach::kSingular;
  p = x;
  return Reach::kOk;
}

}  // namespace deltaarray
