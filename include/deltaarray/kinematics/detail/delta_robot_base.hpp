#pragma once
/// @file
/// What every delta robot derives from its leg constraints alone (CRTP base of RotaryDelta and
/// LinearDelta).

#include <Eigen/Core>

#include "deltaarray/core/types.hpp"
#include "deltaarray/kinematics/detail/delta_common.hpp"
#include "deltaarray/kinematics/reach.hpp"

namespace deltaarray::detail {

/// Both robots are three legs of fixed length l from a joint-driven sphere centre c_k(q_k) to
/// the effector: F_k(p, q_k) = |p - c_k(q_k)|^2 - l^2 = 0. @p Derived supplies forward(),
/// inverse(), `constraints(p, q, w, b)` (rows w_k = p - c_k, half-derivatives
/// b_k = dF_k/dq_k / 2) and `legLength()`; this base derives from them the Jacobian, the
/// inverse Jacobian and the singularity measure, and holds the joint box and the home pose.
template <typename Derived>
class DeltaRobotBase {
 public:
  /// Jacobian J = dp/dq = -(dF/dp)^-1 dF/dq at joints @p q, analytic from the constraints
  /// (m/rad for revolute joints, dimensionless for prismatic ones).
  /// @return the status of forward(), or kSingular when dF/dp is singular (a parallel
  ///   singularity). @throws invalid_argument when @p q is not finite.
  Reach jacobian(const Vec3& q, Mat3& jac) const {
    Mat3 w;
    Vec3 b;
    const Reach r = constraintsAtJoints(q, w, b);
    return ok(r) ? jacobianFromConstraints(w, b, self().legLength(), jac) : r;
  }

  /// Inverse Jacobian dq/dp = -(dF/dq)^-1 dF/dp at effector position @p p, for joint
  /// velocity commands qdot = Jinv pdot.
  /// @return the status of inverse(), or kSingular at a serial singularity (dF_k/dq_k = 0:
  ///   an arm stretched or folded, a leg perpendicular to its actuator).
  /// @throws invalid_argument when @p p is not finite.
  Reach inverseJacobian(const Vec3& p, Mat3& jacInv) const {
    Vec3 q;
    const Reach r = self().inverse(p, q);
    if (!ok(r)) return r;
    Mat3 w;
    Vec3 b;
    self().constraints(p, q, w, b);
    const Vec3 a = b.cwiseAbs();
    if (!(a.minCoeff() > 1e-12 * a.maxCoeff())) return Reach::kSingular;
    jacInv.noalias() = -(b.cwiseInverse().asDiagonal() * w);
    return Reach::kOk;
  }

  /// Singularity measure at joints @p q: the inverse condition number
  /// sigma_min(J) / sigma_max(J) in [0, 1]; 1 is isotropic, 0 a singularity of either kind.
  /// @return the status of forward(); @p measure is written when it is kOk.
  /// @throws invalid_argument when @p q is not finite.
  Reach singularityMeasure(const Vec3& q, double& measure) const {
    Mat3 w;
    Vec3 b;
    const Reach r = constraintsAtJoints(q, w, b);
    if (ok(r)) measure = inverseConditionFromConstraints(w, b);
    return r;
  }

  /// True when every joint is within [lowerLimits(), upperLimits()].
  bool withinLimits(const Vec3& q) const {
    return (q.array() >= jointMin_).all() && (q.array() <= jointMax_).all();
  }
  /// Lower joint limits (rad for revolute joints, m for prismatic ones), all three equal.
  Vec3 lowerLimits() const { return Vec3::Constant(jointMin_); }
  /// Upper joint limits, all three equal.
  Vec3 upperLimits() const { return Vec3::Constant(jointMax_); }
  /// Home joints (all three equal).
  const Vec3& homeJoints() const { return homeJoints_; }
  /// Effector position at the home joints, m; on the axis (x = y = 0) by symmetry.
  const Vec3& homePosition() const { return homePosition_; }
  /// Radius of a ball around homePosition() that holds every reachable point, m (for
  /// searches).
  double reachRadius() const { return reachRadius_; }

 protected:
  DeltaRobotBase() = default;

  void setJointLimits(double lo, double hi) {
    jointMin_ = lo;
    jointMax_ = hi;
  }
  void setHome(const Vec3& q, const Vec3& p, double reachRadius) {
    homeJoints_ = q;
    homePosition_ = p;
    reachRadius_ = reachRadius;
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  // The constraint rows at joints q, at the pose forward() finds for them.
  Reach constraintsAtJoints(const Vec3& q, Mat3& w, Vec3& b) const {
    Vec3 p;
    const Reach r = self().forward(q, p);
    if (ok(r)) self().constraints(p, q, w, b);
    return r;
  }

  double jointMin_ = 0.0, jointMax_ = 0.0;
  Vec3 homeJoints_ = Vec3::Zero();
  Vec3 homePosition_ = Vec3::Zero();
  double reachRadius_ = 0.0;
};

}  // namespace deltaarray::detail
