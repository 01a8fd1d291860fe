#pragma once
/// @file
/// Scalar and vector types. SI units throughout (m, s, kg, rad).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace deltaarray {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Box2 = Eigen::AlignedBox2d;

/// Caller-owned matrix of per-delta 3-vectors (one row per delta: x, y, z).
/// Column-major so each coordinate is contiguous.
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// Pi, as a constant usable in constexpr contexts.
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
/// Degrees in a radian: `angleRad * kDegPerRad` is the angle in degrees. (The one name for
/// each direction of the conversion: a bare `kDeg` meant 180 / pi in some files, pi / 180 in
/// others.)
inline constexpr double kDegPerRad = 180.0 / kPi;
/// Radians in a degree: `angleDeg * kRadPerDeg` is the angle in radians.
inline constexpr double kRadPerDeg = kPi / 180.0;

}  // namespace deltaarray
