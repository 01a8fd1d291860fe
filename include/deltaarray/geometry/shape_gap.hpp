#pragma once
/// @file
/// How two placed parts lie to each other: the gap between their outlines and whether they
/// overlap (issue 28, several parts at once: parts that overlap at the start, and the clearance
/// between footprints that a plan must keep).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/convex_partition.hpp"
#include "deltaarray/geometry/polygon.hpp"
#include "deltaarray/geometry/shape.hpp"

namespace deltaarray {

/// Two placed outlines' relation (shapeGap()).
struct ShapeGap {
  /// The smallest distance between a point of one region (outline and inside) and a point of
  /// the other, m: 0 when they touch or overlap.
  double distance = 0.0;
  /// The regions share inside points. Outlines that only touch (an edge along an edge, a
  /// vertex on an edge) do not overlap.
  bool overlap = false;
};

namespace detail {

/// A circle of @p radius centred at @p center (in @p shape's body frame) against @p shape.
inline ShapeGap circleGap(const PlanarShape& shape, const Vec2& center, double radius) {
  // The centre's distance to the region: 0 inside, -signedDistance outside.
  const double out = std::max(0.0, -shape.signedDistance(center));
  ShapeGap g;
  g.overlap = out < radius;
  g.distance = std::max(0.0, out - radius);
  return g;
}

/// The interval [min, max] of @p polygon's vertices projected on @p n.
inline Vec2 projection(const Polygon2& polygon, const Vec2& n) {
  Vec2 range(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  for (Eigen::Index k = 0; k < polygon.cols(); ++k) {
    const double x = n.dot(polygon.col(k));
    range = Vec2(std::min(range.x(), x), std::max(range.y(), x));
  }
  return range;
}

/// Whether convex polygons @p p and @p q (counter-clockwise, one frame) share inside points:
/// no edge normal of either separates their projections by more than @p touch (m; a gap or
/// overlap within it is a touch). The separating axis theorem: exact for convex polygons.
inline bool convexInteriorsMeet(const Polygon2& p, const Polygon2& q, double touch) {
  auto separates = [&](const Polygon2& edges) {
    for (Eigen::Index j = edges.cols() - 1, k = 0; k < edges.cols(); j = k++) {
      const Vec2 n = edgeNormal(edges.col(j), edges.col(k));
      const Vec2 onP = projection(p, n), onQ = projection(q, n);
      if (onP.y() <= onQ.x() + touch || onQ.y() <= onP.x() + touch) return true;
    }
    return false;
  };
  return !separates(p) && !separates(q);
}

/// The smallest distance between the edges of polygons @p va and @p vb (one frame), m.
inline double edgeDistance(const Polygon2& va, const Polygon2& vb) {
  const Eigen::Index na = va.cols(), nb = vb.cols();
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = nb - 1, k = 0; k < nb; j = k++)
    for (Eigen::Index u = na - 1, w = 0; w < na; u = w++)
      d = std::min(d, segmentDistance(va.col(u), va.col(w), vb.col(j), vb.col(k)));
  return d;
}

/// Two polygons, @p aTb the pose of @p b's body frame in @p a's (between()): the gap between
/// their edges; the overlap from their convex pieces (convexPartition()), pair by pair.
inline ShapeGap polygonGap(const PlanarShape& a, const PlanarShape& b, const Pose2& aTb) {
  const Polygon2& va = a.vertices();
  const Polygon2 vb = (aTb.rotation() * b.vertices()).colwise() + aTb.position();  // a's frame
  ShapeGap g;
  g.distance = edgeDistance(va, vb);
  // A touch: within rounding of the placement (1e-12 of the parts' size).
  const double touch = 1e-12 * (a.boundingRadius() + b.boundingRadius());
  if (g.distance > touch) {  // the outlines apart: disjoint, or one inside the other
    g.overlap = a.signedDistance(vb.col(0)) > 0.0 ||
                b.signedDistance(inverse(aTb).transform(va.col(0))) > 0.0;
    if (g.overlap) g.distance = 0.0;
    return g;
  }
  const std::vector<Polygon2> piecesA = convexPartition(va);
  const std::vector<Polygon2> piecesB = convexPartition(vb);  // b's outline in a's frame
  for (const Polygon2& pa : piecesA)
    for (const Polygon2& pb : piecesB)
      if (convexInteriorsMeet(pa, pb, touch)) {
        g.overlap = true;
        g.distance = 0.0;
        return g;
      }
  return g;
}

}  // namespace detail

/// The gap between part @p a placed at @p poseA and part @p b at @p poseB (each pose the body
/// frame's, the centroid and heading, world frame), and whether they overlap. Polygons
/// (convex or not): the smallest distance between their edges, and, where the edges meet, the
/// overlap by the separating axis theorem on each pair of their convex pieces
/// (convexPartition()), so edges lying along each other (parts aligned on a grid) and
/// coincident outlines are told apart exactly; placements within 1e-12 of the parts' size of
/// touching count as touching. Circles: from the centre's distance to the other outline. For
/// planning and input checks, not for the tick: O(n m) for n and m vertices, and where the
/// edges meet it partitions both outlines (allocates).
/// @throws invalid_argument naming shapeGap for a pose outside the position range or with a
///   non-finite heading (core/ranges.hpp).
inline ShapeGap shapeGap(const PlanarShape& a, const Pose2& poseA, const PlanarShape& b,
                         const Pose2& poseB) {
  checkPose(poseA, "shapeGap", "poseA");
  checkPose(poseB, "shapeGap", "poseB");
  // A circle against either kind from its centre (PlanarShape::signedDistance is exact for
  // both): the other's body frame holds the centre.
  if (b.isCircle()) return detail::circleGap(a, between(poseA, poseB).position(), b.radius());
  if (a.isCircle()) return detail::circleGap(b, between(poseB, poseA).position(), a.radius());
  return detail::polygonGap(a, b, between(poseA, poseB));
}

/// shapeGap()'s distance alone, m, where telling an overlap from a touch does not matter
/// (both 0): the polygons' edges without the convex partition shapeGap() needs to tell them
/// apart when the edges meet (the cost of a plan's sweeps, where most candidate placements
/// that meet another part do overlap it). 0 also when one outline lies inside the other.
/// @throws invalid_argument as shapeGap().
inline double shapeDistance(const PlanarShape& a, const Pose2& poseA, const PlanarShape& b,
                            const Pose2& poseB) {
  checkPose(poseA, "shapeDistance", "poseA");
  checkPose(poseB, "shapeDistance", "poseB");
  if (b.isCircle())
    return detail::circleGap(a, between(poseA, poseB).position(), b.radius()).distance;
  if (a.isCircle())
    return detail::circleGap(b, between(poseB, poseA).position(), a.radius()).distance;
  const Pose2 aTb = between(poseA, poseB);
  const Polygon2 vb = (aTb.rotation() * b.vertices()).colwise() + aTb.position();  // a's frame
  const double d = detail::edgeDistance(a.vertices(), vb);
  // Edges apart: disjoint, or one inside the other (then a vertex of it inside the other).
  if (d > 0.0 && (a.signedDistance(vb.col(0)) > 0.0 ||
                  b.signedDistance(inverse(aTb).transform(a.vertices().col(0))) > 0.0))
    return 0.0;
  return d;
}

}  // namespace deltaarray
