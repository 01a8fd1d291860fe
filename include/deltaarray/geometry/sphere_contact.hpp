#pragma once
/// @file
/// Sphere-versus-extruded-outline contact (a fingertip against a PlanarShape): the closest
/// point of the solid to the sphere's centre, through its faces, side walls, edges, vertices
/// and concave corners alike; allocation-free, for the narrow phase of every engine.

#include <algorithm>
#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/polygon.hpp"
#include "deltaarray/geometry/shape.hpp"

namespace deltaarray {

/// Contact between a sphere and the object, in the object's body frame.
struct SphereContact {
  bool touching = false;        ///< true when the sphere overlaps the object (depth > 0)
  double depth = 0.0;           ///< overlap along the normal, m (> 0 when touching)
  Vec3 normal = Vec3::UnitZ();  ///< unit, from the object's surface towards the sphere centre
  Vec3 point = Vec3::Zero();    ///< contact point on the object's surface, body frame, m
};

namespace detail {
/// Contact of a sphere at @p center with a solid whose closest surface point is @p q
/// (q != center: the centre is outside): along q -> centre, depth radius - distance; none
/// when they are a radius or more apart.
inline SphereContact outsideContact(const Vec3& center, const Vec3& q, double radius) {
  SphereContact c;
  const Vec3 d = center - q;
  const double dist2 = d.squaredNorm();
  if (dist2 >= radius * radius) return c;
  const double dist = std::sqrt(dist2);
  c.touching = true;
  c.depth = radius - dist;
  c.normal = d / dist;
  c.point = q;
  return c;
}

/// The outward unit normal of @p shape's outline at its closest point @p q to an inside point
/// @p p (body frame, m): from p towards q, or, with p on the outline, the normal of q's edge
/// (a circle's: radial, +x at its centre).
inline Vec2 outwardNormal(const PlanarShape& shape, const Vec2& p, const OutlinePoint& q) {
  const Vec2 d = q.point - p;
  const double length = d.norm();
  if (length > 0.0) return d / length;
  if (shape.isCircle()) return q.point / shape.radius();
  return shape.edgeNormal(q.edge);  // counter-clockwise: outside on the right
}

/// The contact through the face nearer to @p center (a centre inside the solid, the face
/// nearer than the side wall), faces at z = +-@p hz: depth radius + the face's distance.
inline SphereContact faceContact(const Vec3& center, double hz, double radius) {
  SphereContact c;
  c.touching = true;
  c.depth = radius + (hz - std::abs(center.z()));
  c.normal = Vec3(0.0, 0.0, center.z() >= 0.0 ? 1.0 : -1.0);
  c.point = Vec3(center.x(), center.y(), c.normal.z() * hz);
  return c;
}

/// sphereShapeContact() without its broad phase and early outs, the same result for any
/// centre: the contact from the outline's closest point (O(vertices)).
inline SphereContact sphereOutlineContact(const PlanarShape& shape, const Vec3& center,
                                          double radius) {
  const double hz = 0.5 * shape.thickness();
  const Vec2 p = center.head<2>();
  const OutlinePoint q = shape.projectOntoOutline(p);
  const bool inPlane = q.signedDistance >= 0.0;
  const double qz = std::clamp(center.z(), -hz, hz);
  if (!inPlane || std::abs(center.z()) > hz) {
    const Vec2 qxy = inPlane ? p : q.point;
    return outsideContact(center, Vec3(qxy.x(), qxy.y(), qz), radius);
  }
  const double side = q.signedDistance, cap = hz - std::abs(center.z());
  if (cap <= side) return faceContact(center, hz, radius);
  SphereContact c;
  c.touching = true;
  const Vec2 n = outwardNormal(shape, p, q);
  c.depth = radius + side;
  c.normal = Vec3(n.x(), n.y(), 0.0);
  c.point = Vec3(q.point.x(), q.point.y(), center.z());
  return c;
}
}  // namespace detail

/// Overlap of a sphere of @p radius (m) centred at @p center (body frame, m) with @p shape's
/// solid: its outline extruded over |z| <= thickness / 2.
///
/// The solid is a product (region x interval), so its closest point to a centre outside it is
/// (the region's closest point to the centre's x-y, z clamped to the faces): that covers the
/// faces, the side walls, their edges and the outline's vertices. Outside the solid the normal
/// joins that point to the centre and the depth is radius - distance. A centre inside the
/// solid (deep penetration) is pushed out through the nearer of the faces and the side wall
/// (a tie goes to the face), with depth radius + the distance to it.
///
/// In a concave corner the sphere can overlap two side walls at once; this is the contact
/// with the nearer (the closest point of the solid), as a cuboid's corner gives one contact.
/// Allocation-free: O(1) for a centre the shape's bound grid places farther than @p radius
/// outside the outline or deep inside it (PlanarShape::signedDistanceBound()), O(vertices)
/// near the outline. @p center must be finite and @p radius > 0 (asserted, not checked: a hot
/// path; a non-finite centre gives no contact or a non-finite one, never a read out of bounds).
inline SphereContact sphereShapeContact(const PlanarShape& shape, const Vec3& center,
                                        double radius) {
  DELTAARRAY_ASSERT(radius > 0.0);
  const double hz = 0.5 * shape.thickness();
  // Out of reach beyond the faces or the bounding circle: no contact, without the outline
  // (the fingertips away from the part, most of an array's).
  const double reach = shape.boundingRadius() + radius;
  if (std::abs(center.z()) >= hz + radius || center.head<2>().squaredNorm() >= reach * reach)
    return SphereContact{};
  // The early outs of the shape's bound grid, each the exact result of the full computation
  // (tests/geometry compares them bit for bit): a centre over the outline's region farther
  // than the radius from it meets nothing (between a star's arms), one deep enough inside
  // meets a face or, beyond the faces, is an outside contact through its own x-y.
  const Vec2 p = center.head<2>();
  const double bound = shape.signedDistanceBound(p);
  if (bound <= -radius) return SphereContact{};  // radius > 0; 0: the grid cannot tell
  if (bound > 0.0) {
    if (std::abs(center.z()) > hz)
      return detail::outsideContact(center, Vec3(p.x(), p.y(), std::clamp(center.z(), -hz, hz)),
                                    radius);
    if (hz - std::abs(center.z()) <= bound) return detail::faceContact(center, hz, radius);
  }
  return detail::sphereOutlineContact(shape, center, radius);
}

}  // namespace deltaarray
