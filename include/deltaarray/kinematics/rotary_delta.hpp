#pragma once
/// @file
/// The rotary (Clavel) delta robot: three revolute base joints 120 degrees apart, each driving
/// an upper arm that carries a parallelogram forearm to an effector of fixed orientation.
///
/// Robot frame (see docs/kinematics.md): origin at the centre of the base, in the plane of the
/// three joint axes; z along the robot's axis, pointing from the base into the workspace (the
/// fingertip side, "up" in an array whose fingers point up); arm k (k = 0, 1, 2) at azimuth
/// phi_k = 2 pi k / 3, counter-clockwise from +x seen from +z. This is Clavel's usual
/// ceiling-mounted frame turned upside down, so the classic "solution below the base" is here
/// the solution with z > 0 on the working side.
///
/// Joint angle theta_k: zero when upper arm k lies in the base plane pointing radially
/// outwards, positive when it turns towards the workspace (+z).
///
/// Equations (derived in docs/kinematics.md, standard since Clavel 1988; see also
/// R. L. Williams II, "The Delta Parallel Robot: Kinematics Solutions", 2016): with
/// e = R - r, u_k = (cos phi_k, sin phi_k, 0) and the sphere centre
/// c_k(theta) = (e + L cos theta) u_k + L sin theta e_z, the three constraints are
/// F_k(p, theta_k) = |p - c_k(theta_k)|^2 - l^2 = 0.

#include <algorithm>
#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/kinematics/detail/delta_common.hpp"
#include "deltaarray/kinematics/detail/delta_robot_base.hpp"
#include "deltaarray/kinematics/reach.hpp"

namespace deltaarray {

/// Geometry of a rotary delta. Lengths in m, angles in rad.
///
/// The defaults are a small delta sized for the 37.5 mm cell of deltaarray's grids: the
/// elbows stay within R + L = 21 mm of the axis, and around homePosition() (z = 29.3 mm) the
/// default gait ellipse d1 = 10 mm, d2 = 4 mm is reachable in every direction with margin (the
/// largest ellipse of that aspect is d1 = 18.6 mm). They are a design choice of this library,
/// not a published robot: set your hardware's numbers.
struct RotaryDeltaGeometry {
  double baseRadius = 0.009;      ///< R: base centre to each revolute joint axis, m (> 0)
  double effectorRadius = 0.004;  ///< r: effector centre to each forearm's effector joint, m (> 0)
  double upperArm = 0.012;        ///< L: revolute axis to elbow, m (> 0)
  double forearm = 0.030;         ///< l: elbow to effector joint (parallelogram length), m (> 0)
  double jointMin = -kPi / 4;     ///< lower joint limit, rad, in [-pi, pi)
  double jointMax = kPi / 2;      ///< upper joint limit, rad, in (jointMin, pi]
  double homeAngle = kPi / 9;     ///< joint angle of the home pose (all three equal), rad
};

/// Rotary delta robot: inverse and forward kinematics, Jacobian, singularity measure.
///
/// Immutable after construction, cheap to copy, all queries const and allocation-free.
/// Every query returns a Reach status and writes its output only when the status is kOk.
/// Satisfies the DeltaRobot interface (deltaarray/kinematics/delta_robot_traits.hpp); the
/// Jacobians, singularity measure, limits and home pose come from detail::DeltaRobotBase,
/// with b_k = -L (p - c_k) . t_k, t_k = -sin theta_k u_k + cos theta_k e_z.
class RotaryDelta : public detail::DeltaRobotBase<RotaryDelta> {
 public:
  /// The geometry type.
  using Geometry = RotaryDeltaGeometry;
  /// Name used in messages.
  static constexpr const char* kName = "RotaryDelta";

  /// @param geometry lengths and limits, see RotaryDeltaGeometry.
  /// @throws invalid_argument when a length is not finite and > 0, the limits are not
  ///   -pi <= jointMin < jointMax <= pi, homeAngle is outside them, or the legs cannot close:
  ///   |R - r| >= L + l, or at the home angle the forearm cannot reach the effector
  ///   (l <= |R - r + L cos homeAngle|), or the home pose is not on the elbow-out branch.
  explicit RotaryDelta(const Geometry& geometry = {});

  /// The geometry this robot was built with.
  const Geometry& geometry() const { return g_; }

  /// Inverse kinematics: joint angles @p q (rad) that put the effector at @p p (m, robot frame).
  ///
  /// Per arm, F_k = 0 reads A cos theta + B sin theta = C with, in arm k's plane (x' radial,
  /// y' tangential), u = x' - e: A = 2 L u, B = 2 L z, C = u^2 + y'^2 + z^2 + L^2 - l^2.
  /// With t = tan(theta / 2): (C + A) t^2 - 2 B t + (C - A) = 0, so
  /// t = (B - sqrt(D)) / (C + A) = (C - A) / (B + sqrt(D)), D = A^2 + B^2 - C^2; the
  /// numerically better of the two equal forms is used. This root is the elbow-out branch:
  /// theta = atan2(B, A) - acos(C / sqrt(A^2 + B^2)), the elbow on the far side of the line
  /// (base joint -> effector joint) from the robot's axis, as in normal operation.
  /// @return kOk (q written), kOutOfReach (D < 0 for an arm), kJointLimit, or kSingular (the
  ///   pose is at a parallel singularity or in the other assembly mode, which forward()
  ///   would not return; see forward()).
  /// @throws invalid_argument when @p p is not finite.
  Reach inverse(const Vec3& p, Vec3& q) const;

  /// Forward kinematics: effector position @p p (m) for joint angles @p q (rad).
  ///
  /// Intersects the three spheres of radius l around c_k(theta_k) in closed form (circumcentre
  /// of the centres plus the height along their plane's normal) and keeps the solution on the
  /// working side of that plane (det[p - c_k] > 0, the larger z; Clavel's "below the base").
  /// Every arm must be on the elbow-out branch inverse() returns, so that
  /// inverse(forward(q)) == q for every q it accepts.
  /// @return kOk (p written), kJointLimit, kOutOfReach (the spheres do not meet), or kSingular
  ///   (centres collinear, elbows past the axis, an elbow folded in past its serial
  ///   singularity, or a pose inverse() would call singular).
  /// @throws invalid_argument when @p q is not finite.
  Reach forward(const Vec3& q, Vec3& p) const;

  /// Sphere centre c_k(theta) = elbow of arm k moved inwards by r, robot frame, m.
  Vec3 sphereCentre(int k, double theta) const {
    const double rho = e_ + g_.upperArm * std::cos(theta);
    return Vec3(rho * detail::kArmCos[k], rho * detail::kArmSin[k], g_.upperArm * std::sin(theta));
  }
  /// Elbow of arm k at angle @p theta, robot frame, m (for drawing).
  Vec3 elbow(int k, double theta) const {
    const double rho = g_.baseRadius + g_.upperArm * std::cos(theta);
    return Vec3(rho * detail::kArmCos[k], rho * detail::kArmSin[k], g_.upperArm * std::sin(theta));
  }

 private:
  friend class detail::DeltaRobotBase<RotaryDelta>;
  // Constraint rows w_k = p - c_k and half-derivatives b_k = -L w_k . t_k.
  void constraints(const Vec3& p, const Vec3& q, Mat3& w, Vec3& b) const;
  double legLength() const { return g_.forearm; }

  Geometry g_;
  double e_ = 0.0;         // R - r
  double limitTol_ = 0.0;  // rounding slack at the joint limits, rad
};

// ---- definitions -------------------------------------------------------------------------

inline RotaryDelta::RotaryDelta(const Geometry& geometry) : g_(geometry) {
  checkPositive(g_.baseRadius, "RotaryDelta", "baseRadius R (m)");
  checkPositive(g_.effectorRadius, "RotaryDelta", "effectorRadius r (m)");
  checkPositive(g_.upperArm, "RotaryDelta", "upperArm L (m)");
  checkPositive(g_.forearm, "RotaryDelta", "forearm l (m)");
  checkInRange(g_.jointMin, -kPi, kPi, "RotaryDelta", "jointMin (rad)");
  checkInRange(g_.jointMax, -kPi, kPi, "RotaryDelta", "jointMax (rad)");
  DELTAARRAY_CHECK(g_.jointMin < g_.jointMax, "RotaryDelta: jointMin must be < jointMax, got ["
                                                  << g_.jointMin << ", " << g_.jointMax << "] rad");
  checkInRange(g_.homeAngle, g_.jointMin, g_.jointMax, "RotaryDelta",
               "homeAngle (rad, within the joint limits)");
  setJointLimits(g_.jointMin, g_.jointMax);
  e_ = g_.baseRadius - g_.effectorRadius;
  limitTol_ = 1e-12 * (g_.jointMax - g_.jointMin);
  const double span = g_.upperArm + g_.forearm;
  DELTAARRAY_CHECK(std::abs(e_) < span,
                   "RotaryDelta: geometry cannot close: |baseRadius - effectorRadius| = "
                       << std::abs(e_) << " m must be < upperArm + forearm = " << span
                       << " m (the arms are too short to reach the effector)");
  const double rho = e_ + g_.upperArm * std::cos(g_.homeAngle);
  DELTAARRAY_CHECK(rho > 0.0 && rho < g_.forearm,
                   "RotaryDelta: geometry cannot close at homeAngle "
                       << g_.homeAngle << " rad: the radial distance elbow -> effector joint "
                       << "R - r + L cos(homeAngle) = " << rho << " m must be in (0, forearm = "
                       << g_.forearm << " m) (forearm too short, or elbows past the axis)");
  const Vec3 homeJoints = Vec3::Constant(g_.homeAngle);
  Vec3 homePosition = Vec3::Zero();
  const Reach fk = forward(homeJoints, homePosition);
  DELTAARRAY_CHECK(ok(fk), "RotaryDelta: the home pose (all joints at "
                               << g_.homeAngle << " rad) does not assemble: " << fk);
  Vec3 q = Vec3::Zero();
  const Reach ik = inverse(homePosition, q);
  DELTAARRAY_CHECK(ok(ik) && (q - homeJoints).cwiseAbs().maxCoeff() < 1e-9,
                   "RotaryDelta: the home pose (all joints at "
                       << g_.homeAngle
                       << " rad) is not on the elbow-out branch or is singular (inverse: " << ik
                       << "); choose another homeAngle");
  setHome(homeJoints, homePosition, homePosition.norm() + std::abs(e_) + span);
}

inline Reach RotaryDelta::inverse(const Vec3& p, Vec3& q) const {
  checkAllFinite(p, "RotaryDelta::inverse", "effector position p (m)");
  const double L = g_.upperArm;
  const double ll = g_.forearm * g_.forearm;
  Vec3 theta;
  Vec3 c[3];
  bool limit = false;
  for (int k = 0; k < 3; ++k) {
    const double ck = detail::kArmCos[k], sk = detail::kArmSin[k];
    const double xr = ck * p.x() + sk * p.y();   // radial, arm k's plane
    const double yt = -sk * p.x() + ck * p.y();  // tangential
    const double u = xr - e_;
    const double A = 2.0 * L * u;
    const double B = 2.0 * L * p.z();
    const double C = u * u + yt * yt + p.z() * p.z() + L * L - ll;
    const double D = A * A + B * B - C * C;
    if (!(D >= 0.0)) return Reach::kOutOfReach;
    const double sq = std::sqrt(D);
    // tan(theta / 2) = num / den; both forms are equal where both are defined.
    double num = C - A, den = B + sq;
    const double num2 = B - sq, den2 = C + A;
    if (num2 * num2 + den2 * den2 > num * num + den * den) {
      num = num2;
      den = den2;
    }
    if (den < 0.0) {
      num = -num;
      den = -den;
    }
    double th = 2.0 * std::atan2(num, den);
    // A pose at a limit (e.g. forward() of q on the limit) must round-trip despite rounding.
    if (th < g_.jointMin - limitTol_ || th > g_.jointMax + limitTol_) limit = true;
    th = std::min(std::max(th, g_.jointMin), g_.jointMax);
    const double n2 = num * num + den * den;
    const double cth = (den * den - num * num) / n2;
    const double sth = 2.0 * num * den / n2;
    const double rho = e_ + L * cth;
    c[k] = Vec3(rho * ck, rho * sk, L * sth);
    theta(k) = th;
  }
  if (limit) return Reach::kJointLimit;
  if (!(detail::assemblyDet(p, c[0], c[1], c[2]) > detail::kSingularTol * g_.forearm * ll))
    return Reach::kSingular;
  q = theta;
  return Reach::kOk;
}

inline Reach RotaryDelta::forward(const Vec3& q, Vec3& p) const {
  checkAllFinite(q, "RotaryDelta::forward", "joint angles q (rad)");
  if (!withinLimits(q)) return Reach::kJointLimit;
  const Vec3 c0 = sphereCentre(0, q(0)), c1 = sphereCentre(1, q(1)), c2 = sphereCentre(2, q(2));
  Vec3 x;
  const Reach r = detail::intersectThreeSpheres(c0, c1, c2, g_.forearm, x);
  if (!ok(r)) return r;
  // Only the branch inverse() returns. Per arm, inverse() takes the elbow-out root
  // theta = atan2(B, A) - acos(C / sqrt(A^2 + B^2)), i.e. sin(theta - atan2(B, A)) <= 0, which
  // is b_k = -L (p - c_k) . t_k < 0 (t_k: the elbow's direction of motion); with a wide joint
  // range the sphere intersection also admits elbows folded in past that serial singularity.
  Mat3 w;
  Vec3 b;
  constraints(x, q, w, b);
  if (!(b.maxCoeff() < 0.0)) return Reach::kSingular;
  const double ll = g_.forearm * g_.forearm;
  if (!(detail::assemblyDet(x, c0, c1, c2) > detail::kSingularTol * g_.forearm * ll))
    return Reach::kSingular;
  p = x;
  return Reach::kOk;
}

inline void RotaryDelta::constraints(const Vec3& p, const Vec3& q, Mat3& w, Vec3& b) const {
  for (int k = 0; k < 3; ++k) {
    const Vec3 wk = p - sphereCentre(k, q(k));
    const double s = std::sin(q(k)), c = std::cos(q(k));
    const Vec3 t(-s * detail::kArmCos[k], -s * detail::kArmSin[k], c);
    w.row(k) = wk.transpose();
    b(k) = -g_.upperArm * wk.dot(t);
  }
}

}  // namespace deltaarray
