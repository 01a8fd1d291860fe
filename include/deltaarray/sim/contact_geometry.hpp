#pragma once
/// @file
/// Sphere-versus-object contact geometry (cuboid, disk and polygon), engine-agnostic: the rollout
/// protocol's start and tunnelling checks, and the narrow phase an engine with its own
/// contact force (simbody::FingertipContactForce) may use for every fingertip. Its result,
/// SphereContact, is geometry/sphere_contact.hpp's, which gives the same contact for any
/// PlanarShape (sphereShapeContact).

#include <algorithm>
#include <cmath>
#include <utility>

#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/sphere_contact.hpp"
#include "deltaarray/sim/object.hpp"

namespace deltaarray {

/// Overlap of a sphere of @p radius centred at @p center (object body frame, m) with the
/// object @p spec (a box of half sides sizeX/2, sizeY/2, thickness/2, a disk, or a polygon:
/// sphereShapeContact() of its planarShape).
///
/// Outside the solid the normal joins the closest surface point to the centre and the depth
/// is radius - distance. A centre inside the solid (deep penetration) is pushed out through
/// the nearest face, with depth radius + distance to that face.
inline SphereContact sphereObjectContact(const ObjectSpec& spec, const Vec3& center,
                                         double radius) {
  if (spec.shape == ObjectShape::kPolygon)
    return sphereShapeContact(*spec.planarShape, center, radius);
  SphereContact c;
  const double hz = 0.5 * spec.thickness;
  if (spec.shape == ObjectShape::kCuboid) {
    const Vec3 half(0.5 * spec.sizeX, 0.5 * spec.sizeY, hz);
    const Vec3 q = center.cwiseMax(-half).cwiseMin(half);
    if ((center - q).squaredNorm() > 0.0) return detail::outsideContact(center, q, radius);
    // Centre inside the box: leave through the nearest face.
    int axis = 0;
    double best = half.x() - std::abs(center.x());
    for (int k = 1; k < 3; ++k) {
      const double s = half[k] - std::abs(center[k]);
      if (s < best) {
        best = s;
        axis = k;
      }
    }
    c.touching = true;
    c.depth = radius + best;
    c.normal = Vec3::Zero();
    c.normal[axis] = center[axis] >= 0.0 ? 1.0 : -1.0;
    c.point = center;
    c.point[axis] = c.normal[axis] * half[axis];
    return c;
  }
  // Disk: a cylinder of radius R along body z.
  const double R = spec.radius();
  const double rho = std::hypot(center.x(), center.y());
  const Vec2 radial = rho > 0.0 ? Vec2(center.x() / rho, center.y() / rho) : Vec2(1.0, 0.0);
  const double qr = std::min(rho, R);
  const double qz = std::clamp(center.z(), -hz, hz);
  const Vec3 q(radial.x() * qr, radial.y() * qr, qz);
  // Outside is decided on the centre, not by q == centre: radial * rho can round a centre
  // inside the solid 1 ulp away from itself, which took it for a contact from outside with
  // depth ~ radius and a normal of rounding noise.
  if (rho > R || std::abs(center.z()) > hz) return detail::outsideContact(center, q, radius);
  const double side = R - rho, cap = hz - std::abs(center.z());
  c.touching = true;
  if (cap <= side) {
    c.depth = radius + cap;
    c.normal = Vec3(0.0, 0.0, center.z() >= 0.0 ? 1.0 : -1.0);
    c.point = Vec3(center.x(), center.y(), c.normal.z() * hz);
  } else {
    c.depth = radius + side;
    c.normal = Vec3(radial.x(), radial.y(), 0.0);
    c.point = Vec3(radial.x() * R, radial.y() * R, center.z());
  }
  return c;
}

/// True when the segment from @p a to @p b (object body frame, m) meets the object @p spec
/// grown by @p margin on every side (m; negative shrinks it): the swept test that catches a
/// fingertip centre passing into or through the solid between two engine steps.
///
/// The grown solid has sharp edges (a box of half sides size/2 + margin; a cylinder of radius
/// R + margin and half height thickness/2 + margin), so near an edge it reaches up to
/// (sqrt(3) - 1) margin further than the exact rounded offset: conservative for detection.
/// A solid shrunk to nothing is never met. A polygon is grown exactly in the plane (its outline
/// offset by @p margin, rounded at the vertices) and by @p margin in z; with a negative margin
/// only the clipped segment's ends are tested against the shrunk outline (a segment crossing
/// it with both ends outside is missed; the simulator passes margins >= 0).
inline bool segmentMeetsGrownObject(const ObjectSpec& spec, const Vec3& a, const Vec3& b,
                                    double margin) {
  const double hz = 0.5 * spec.thickness + margin;
  if (hz <= 0.0) return false;
  const Vec3 d = b - a;
  double lo = 0.0, hi = 1.0;  // the part of the segment a + s d, s in [lo, hi], still inside
  // Clips [lo, hi] to the slab |a_k + s d_k| <= h; false when nothing is left.
  auto slab = [&](double ak, double dk, double h) {
    if (dk == 0.0) return std::abs(ak) <= h;
    double s0 = (-h - ak) / dk, s1 = (h - ak) / dk;
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0);
    hi = std::min(hi, s1);
    return lo <= hi;
  };
  if (!slab(a.z(), d.z(), hz)) return false;
  if (spec.shape == ObjectShape::kPolygon) {
    // The part of the segment between the faces meets the grown prism when one of its ends
    // is within margin of the outline's inside, or it passes within margin of an edge.
    const PlanarShape& shape = *spec.planarShape;
    const Vec2 p0 = (a + lo * d).head<2>(), p1 = (a + hi * d).head<2>();
    if (shape.signedDistance(p0) >= -margin || shape.signedDistance(p1) >= -margin) return true;
    if (margin < 0.0) return false;
    const Polygon2& v = shape.vertices();
    for (Eigen::Index j = v.cols() - 1, k = 0; k < v.cols(); j = k++)
      if (detail::segmentDistance(p0, p1, v.col(j), v.col(k)) <= margin) return true;
    return false;
  }
  if (spec.shape == ObjectShape::kCuboid) {
    const double hx = 0.5 * spec.sizeX + margin, hy = 0.5 * spec.sizeY + margin;
    if (hx <= 0.0 || hy <= 0.0) return false;
    return slab(a.x(), d.x(), hx) && slab(a.y(), d.y(), hy);
  }
  // Disk: the smallest horizontal distance from the axis over s in [lo, hi] (a quadratic).
  const double R = spec.radius() + margin;
  if (R <= 0.0) return false;
  const Vec2 a2(a.x(), a.y()), d2(d.x(), d.y());
  const double dd = d2.squaredNorm();
  const double s = dd > 0.0 ? std::clamp(-a2.dot(d2) / dd, lo, hi) : lo;
  return (a2 + s * d2).squaredNorm() <= R * R;
}

}  // namespace deltaarray
