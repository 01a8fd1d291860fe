#pragma once
/// @file
/// Internals shared by the rotary and the linear delta: arm directions, the three-sphere
/// intersection of the forward kinematics, the assembly-mode test and the Jacobian from the
/// constraint equations. Not API.

#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "deltaarray/core/types.hpp"
#include "deltaarray/kinematics/reach.hpp"

namespace deltaarray::detail {

/// cos and sin of the arm azimuths phi_k = 2 pi k / 3, k = 0, 1, 2 (exact to the last bit).
inline constexpr double kArmCos[3] = {1.0, -0.5, -0.5};
inline constexpr double kArmSin[3] = {0.0, 0.86602540378443864676, -0.86602540378443864676};

/// Relative tolerance below which det(W) / l^3 counts as a parallel singularity.
inline constexpr double kSingularTol = 1e-10;

/// Unit radial direction u_k of arm @p k in the robot frame.
inline Vec3 armDirection(int k) {
  return Vec3(kArmCos[k], kArmSin[k], 0.0);
}

/// Assembly-mode determinant det[w_0; w_1; w_2] with w_k = p - c_k. Equals
/// (p - c_0) . ((c_1 - c_0) x (c_2 - c_0)): positive on the working side of the plane through
/// the three sphere centres, zero at a parallel singularity.
inline double assemblyDet(const Vec3& p, const Vec3& c0, const Vec3& c1, const Vec3& c2) {
  return (p - c0).dot((c1 - c0).cross(c2 - c0));
}

/// The point at distance @p radius from all three centres on the side of their plane along
/// N = (c1 - c0) x (c2 - c0), which must point to +z (the working side). Writes @p p only on
/// success. Closed form: the circumcentre o of the centres plus h N / |N|, h^2 = r^2 - |o|^2.
inline Reach intersectThreeSpheres(const Vec3& c0, const Vec3& c1, const Vec3& c2, double radius,
                                   Vec3& p) {
  const Vec3 a = c1 - c0;
  const Vec3 b = c2 - c0;
  const Vec3 n = a.cross(b);
  const double n2 = n.squaredNorm();
  const double scale2 = a.squaredNorm() + b.squaredNorm();
  // Collinear centres, or centres ordered clockwise seen from +z (elbows past the axis):
  // no working-side solution is defined.
  if (!(n2 > 1e-24 * scale2 * scale2) || !(n.z() > 0.0)) return Reach::kSingular;
  const Vec3 o = (a.squaredNorm() * b.cross(n) + b.squaredNorm() * n.cross(a)) / (2.0 * n2);
  const double h2 = radius * radius - o.squaredNorm();
  if (!(h2 > 0.0)) return Reach::kOutOfReach;
  p = c0 + o + std::sqrt(h2 / n2) * n;
  return Reach::kOk;
}

/// Forward Jacobian J = dp/dq = -W^-1 diag(b) from the constraint equations
/// F_k = |w_k|^2 - l^2 = 0, where the rows of @p w are w_k^T (half of dF_k/dp) and b_k is half
/// of dF_k/dq_k. Writes @p jac only when W is not singular.
inline Reach jacobianFromConstraints(const Mat3& w, const Vec3& b, double leg, Mat3& jac) {
  const double det = w.determinant();
  if (!(std::abs(det) > kSingularTol * leg * leg * leg)) return Reach::kSingular;
  jac.noalias() = -(w.inverse() * b.asDiagonal());
  return Reach::kOk;
}

/// Inverse condition number sigma_min / sigma_max of J = -W^-1 diag(b), in [0, 1]; computed
/// from J^-1 = -diag(b)^-1 W so that both kinds of singularity give 0 without dividing by 0.
inline double inverseConditionFromConstraints(const Mat3& w, const Vec3& b) {
  const double bmax = b.cwiseAbs().maxCoeff();
  if (!(b.cwiseAbs().minCoeff() > 1e-12 * bmax)) return 0.0;  // serial (type I) singularity
  const Mat3 jinv = b.cwiseInverse().asDiagonal() * w;
  const Eigen::JacobiSVD<Mat3> svd(jinv);
  const Vec3& s = svd.singularValues();  // sorted, largest first
  return s(0) > 0.0 ? s(2) / s(0) : 0.0;
}

}  // namespace deltaarray::detail
