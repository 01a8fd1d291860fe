#pragma once
/// @file
/// Simple polygons in the plane: their exact area moments (the shoelace formulas), the closest
/// point of the outline with the signed distance to it, and the checks that make an outline
/// usable (at least 3 distinct finite vertices, positive area, no self-intersection,
/// counter-clockwise).
///
/// A polygon is the 2 x n matrix of its vertices, one column each, in order along the
/// outline; the last vertex joins the first. Edge k runs from vertex k to vertex k + 1 (mod n).

#include <algorithm>
#include <cmath>
#include <limits>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// A polygon's vertices, one column (x; y) each, m, in order along the outline.
using Polygon2 = Eigen::Matrix2Xd;

/// Zeroth, first and second area moments of a planar region.
struct AreaMoments {
  double area = 0.0;             ///< m^2
  Vec2 centroid = Vec2::Zero();  ///< m, in the frame the region was given in
  /// Second moments about the centroid along the frame's axes, m^4:
  /// [[Jxx, Jxy], [Jxy, Jyy]] with Jxx = integral of x^2 dA, Jxy = integral of x y dA,
  /// Jyy = integral of y^2 dA, x and y measured from the centroid.
  Mat2 secondMoments = Mat2::Zero();
  /// 12 secondMoments / area, m^2: the squared sides of the centred rectangle with the same
  /// area and second moments (a centred rectangle's own sides squared, [[sx^2, 0], [0, sy^2]],
  /// bit for bit: polygonAreaMoments()). What the inertia is computed from, in the cuboid's
  /// form m / 12 (s^2 + h^2).
  Mat2 sidesSquared = Mat2::Zero();
};

/// The point of an outline closest to a query point, and how far the query point lies inside.
struct OutlinePoint {
  Vec2 point = Vec2::Zero();    ///< the closest point of the outline, m
  double signedDistance = 0.0;  ///< distance from the query point to it, m: > 0 inside, < 0 outside
  int edge = -1;  ///< the edge it lies on (edge k: vertex k to k + 1); -1 for a circle
};

/// Twice the signed area of @p polygon, m^2: positive when its vertices run counter-clockwise
/// (the shoelace sum of x_k y_{k+1} - x_{k+1} y_k).
inline double twiceSignedArea(const Polygon2& polygon) {
  double sum = 0.0;
  const Eigen::Index n = polygon.cols();
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++)
    sum += polygon(0, j) * polygon(1, k) - polygon(0, k) * polygon(1, j);
  return sum;
}

/// Area, centroid and second moments about the centroid of the region @p polygon bounds, by
/// the exact polygon formulas (Green's theorem over each edge; Steger, "On the calculation of
/// arbitrary moments of polygons", 1996):
///   A = 1/2 sum c_k,  c_k = x_k y_{k+1} - x_{k+1} y_k,
///   centroid = 1/(6 A) sum (p_k + p_{k+1}) c_k,
///   Jxy = 1/24 sum (x_k (2 y_k + y_{k+1}) + x_{k+1} (y_k + 2 y_{k+1})) c_k,
/// and Jxx, Jyy as area-weighted means over the trapezoids between each edge and an axis:
///   12 Jyy / A = sum (A_k / A) 2 (y_k^2 + y_{k+1}^2),  A_k = (x_k - x_{k+1}) (y_k + y_{k+1}) / 2
/// (A_k: the signed area between edge k and the x axis, y^2 averaging (y_k^2 + y_{k+1}^2) / 6
/// over it; 12 Jxx / A alike with x and y swapped and A_k = (y_{k+1} - y_k) (x_k + x_{k+1}) / 2),
/// the second moments taken with the vertices relative to the centroid (which keeps them
/// accurate far from the origin). Written so, a centred rectangle's are exact: its edges along
/// x have weights 1/2 (exact), those along y weight 0, and 2 (y_k^2 + y_{k+1}^2) = sy^2 bit for
/// bit, so AreaMoments::sidesSquared is [[sx^2, 0], [0, sy^2]] as the cuboid's inertia computes
/// it (the products of inertia are exact zeros: each edge's Jxy term is).
/// @param polygon a simple counter-clockwise polygon, m (checkSimplePolygon()).
/// @throws invalid_argument for fewer than 3 vertices or a signed area that is not > 0.
inline AreaMoments polygonAreaMoments(const Polygon2& polygon) {
  const Eigen::Index n = polygon.cols();
  DELTAARRAY_CHECK(n >= 3, "polygonAreaMoments: expected at least 3 vertices, got " << n);
  AreaMoments m;
  const double twiceArea = twiceSignedArea(polygon);
  DELTAARRAY_CHECK(twiceArea > 0.0,
                   "polygonAreaMoments: expected a counter-clockwise polygon of positive area, "
                   "got signed area "
                       << 0.5 * twiceArea << " m^2");
  m.area = 0.5 * twiceArea;
  Vec2 first = Vec2::Zero();
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const Vec2 a = polygon.col(j), b = polygon.col(k);
    first += (a + b) * (a.x() * b.y() - b.x() * a.y());
  }
  m.centroid = first / (3.0 * twiceArea);
  // The trapezoids' areas first (their weights need the totals), then the weighted means.
  double besideY = 0.0, besideX = 0.0;  // sums of the trapezoids against the y and x axes
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const Vec2 a = polygon.col(j) - m.centroid, b = polygon.col(k) - m.centroid;
    besideY += 0.5 * (b.y() - a.y()) * (a.x() + b.x());
    besideX += 0.5 * (a.x() - b.x()) * (a.y() + b.y());
  }
  double sxx = 0.0, syy = 0.0, jxy = 0.0;
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const Vec2 a = polygon.col(j) - m.centroid, b = polygon.col(k) - m.centroid;
    const double wx = 0.5 * (b.y() - a.y()) * (a.x() + b.x()) / besideY;
    const double wy = 0.5 * (a.x() - b.x()) * (a.y() + b.y()) / besideX;
    sxx += wx * (2.0 * (a.x() * a.x() + b.x() * b.x()));
    syy += wy * (2.0 * (a.y() * a.y() + b.y() * b.y()));
    const double c = a.x() * b.y() - b.x() * a.y();
    // x_k (2 y_k + y_{k+1}) + x_{k+1} (y_k + 2 y_{k+1}): the same sum, grouped so that an
    // edge along an axis and centred on the other adds an exact 0 (x_{k+1} = -x_k with equal
    // y, or equal x with y_{k+1} = -y_k), as a centred rectangle's products of inertia are.
    jxy += (a.x() * (2.0 * a.y() + b.y()) + b.x() * (a.y() + 2.0 * b.y())) * c;
  }
  const double sxy = jxy / (2.0 * m.area);  // 12 (jxy / 24) / A
  m.sidesSquared << sxx, sxy, sxy, syy;
  m.secondMoments = m.sidesSquared * (m.area / 12.0);
  return m;
}

namespace detail {

/// The unit normal of the edge from @p a to @p b (on its right: outward for a
/// counter-clockwise outline).
inline Vec2 edgeNormal(const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  return Vec2(ab.y(), -ab.x()) / ab.norm();
}

/// closestOutlinePoint() with the edges' unit normals (edgeNormal(), one column per edge)
/// precomputed in @p normals, or computed for the nearest edge when @p normals is null: the
/// same result either way, bit for bit.
inline OutlinePoint closestOutlinePoint(const Polygon2& polygon, const Polygon2* normals,
                                        const Vec2& p) {
  DELTAARRAY_ASSERT(polygon.cols() >= 3 && p.allFinite());
  OutlinePoint out;
  double best = std::numeric_limits<double>::infinity();
  int bestEnd = 0;  // where on the nearest edge: -1 its first vertex, 1 its last, 0 between
  bool inside = false;
  const Eigen::Index n = polygon.cols();
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const Vec2 a = polygon.col(j), b = polygon.col(k);
    const Vec2 ab = b - a;
    // ab x (p - a): |ab| times p's distance from the edge's line, > 0 on its left.
    const double left = ab.x() * (p.y() - a.y()) - ab.y() * (p.x() - a.x());
    const double along = (p - a).dot(ab), length2 = ab.squaredNorm();
    const int end = along <= 0.0 ? -1 : along >= length2 ? 1 : 0;
    const double d2 = end < 0   ? (p - a).squaredNorm()
                      : end > 0 ? (p - b).squaredNorm()
                                : left * left / length2;
    if (d2 < best) {
      best = d2;
      bestEnd = end;
      out.edge = static_cast<int>(j);
    }
    // The ray crosses the edge when the edge straddles p's y and p lies on its left as it
    // runs up (on its right as it runs down): a sign, no division.
    if ((a.y() > p.y()) != (b.y() > p.y()) && (ab.y() > 0.0 ? left > 0.0 : left < 0.0))
      inside = !inside;
  }
  // A non-finite p (a diverged state in a release build) is nearer no edge: it has no
  // closest point, and the answer says so rather than read edge -1.
  if (out.edge < 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return OutlinePoint{Vec2::Constant(nan), nan, -1};
  }
  const Vec2 a = polygon.col(out.edge), b = polygon.col((out.edge + 1) % n);
  double d = std::sqrt(best);
  if (bestEnd != 0) {
    out.point = bestEnd < 0 ? a : b;
  } else {
    const Vec2 normal = normals ? Vec2(normals->col(out.edge)) : edgeNormal(a, b);
    const double offset = (p - a).dot(normal);
    out.point = p - offset * normal;
    d = std::abs(offset);
  }
  out.signedDistance = inside ? d : -d;
  return out;
}

}  // namespace detail

/// The point of @p polygon's outline closest to @p p, the edge it lies on, and the signed
/// distance from @p p to it (> 0 inside, < 0 outside, 0 on the outline), m. One pass over the
/// edges: each edge's squared distance to @p p (to its line where the foot falls inside the
/// edge, else to the nearer end), and the parity of the edges a ray from @p p towards +x
/// crosses (half-open in y, so a ray through a vertex counts it once); then the nearest edge's
/// point. Allocation-free.
///
/// A foot inside an edge is p - d n, with n the edge's unit normal and d = (p - a) . n the
/// signed distance to its line (a: the edge's first vertex), not a + t (b - a): for an edge
/// along an axis n is exact, so the foot keeps p's coordinate along the edge bit for bit and
/// the distance is one rounded difference, as a box's clamp gives them (a rectangle's contacts
/// equal the cuboid code's exactly, tests/geometry).
/// @param polygon a simple polygon (either orientation), m; @param p a finite point, m, same
///   frame (neither is checked: a hot path).
inline OutlinePoint closestOutlinePoint(const Polygon2& polygon, const Vec2& p) {
  return detail::closestOutlinePoint(polygon, nullptr, p);
}

namespace detail {

/// The z component of the cross product of @p a and @p b (twice the signed area of the
/// triangle they span).
inline double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Distance from @p p to the segment from @p a to @p b, m.
inline double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Distance between the segments ab and cd, m: 0 when they cross; otherwise the closest pair
/// of points has an endpoint in it. A crossing is the orientations' strict signs, except for
/// segments on one line (both endpoints of one within rounding, 1e-12 of the squared length
/// scale, of the other's line): there the orientations are rounding noise of either sign (a
/// pentagram's edges, placed and turned, lie pairwise on five lines, 44 mm apart) and an
/// endpoint that does lie on the other segment is found by the endpoint distances anyway. A
/// segment through a vertex (one endpoint of an edge on it, within rounding) still crosses by
/// the strict signs: of the two edges at the vertex, the one whose far ends lie on opposite
/// sides (a segment through a star's tip and inner corner meets no edge inside).
inline double segmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = cross2(b - a, c - a), o2 = cross2(b - a, d - a);
  const double o3 = cross2(d - c, a - c), o4 = cross2(d - c, b - c);
  const double scale = (b - a).norm() + (d - c).norm();
  const double noise = 1e-12 * scale * scale;
  const bool oneLine = (std::abs(o1) <= noise && std::abs(o2) <= noise) ||
                       (std::abs(o3) <= noise && std::abs(o4) <= noise);
  auto apart = [](double p, double q) { return (p > 0.0 && q < 0.0) || (p < 0.0 && q > 0.0); };
  if (!oneLine && apart(o1, o2) && apart(o3, o4)) return 0.0;
  return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d),
                   pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)});
}

/// The largest distance from a vertex or an edge midpoint of @p a to the outline of @p b, m
/// (0 when each lies on it).
inline double outlineGap(const Polygon2& a, const Polygon2& b) {
  double gap = 0.0;
  const Eigen::Index n = a.cols();
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const Vec2 vertex = a.col(k), midpoint = 0.5 * (a.col(j) + a.col(k));
    gap = std::max({gap, std::abs(deltaarray::closestOutlinePoint(b, vertex).signedDistance),
                    std::abs(deltaarray::closestOutlinePoint(b, midpoint).signedDistance)});
  }
  return gap;
}

/// The diagonal of @p polygon's bounding box, m: the length scale its tolerances are relative to.
inline double boundingDiagonal(const Polygon2& polygon) {
  return (polygon.rowwise().maxCoeff() - polygon.rowwise().minCoeff()).norm();
}

}  // namespace detail

/// Relative tolerance of the polygon checks: two vertices closer than this times the bounding
/// box's diagonal coincide, edges that close meet, and an area below it times the diagonal
/// squared is zero. (1e-9: far above rounding, far below any part's size.)
inline constexpr double kPolygonRelativeTolerance = 1e-9;

/// Checks that @p polygon is a usable outline, else throws naming @p where: at least 3
/// vertices, all finite and distinct, positive area, no two edges meeting but neighbours at
/// their shared vertex (no self-intersection, no edge folding back on the one before), and
/// counter-clockwise. A clockwise outline is refused, not reversed: reversing would hide a
/// mirrored or mistyped outline and renumber the edges the queries report.
/// Tolerances: kPolygonRelativeTolerance. Checks every pair of edges: O(n^2).
/// @throws invalid_argument naming @p where, what was expected and what came.
inline void checkSimplePolygon(const Polygon2& polygon, const char* where) {
  const Eigen::Index n = polygon.cols();
  DELTAARRAY_CHECK(n >= 3, where << ": expected an outline of at least 3 vertices, got " << n);
  checkAllFinite(polygon, where, "vertices (m)");
  const double length = kPolygonRelativeTolerance * detail::boundingDiagonal(polygon);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      DELTAARRAY_CHECK((polygon.col(i) - polygon.col(j)).norm() > length,
                       where << ": expected distinct vertices, got vertices " << i << " and " << j
                             << " both at (" << polygon(0, i) << ", " << polygon(1, i) << ") m");
  const double area = 0.5 * twiceSignedArea(polygon);
  DELTAARRAY_CHECK(
      std::abs(area) > length * detail::boundingDiagonal(polygon),
      where << ": expected an outline of positive area, got area " << area
            << " m^2 (collinear vertices, or lobes of a crossing outline that cancel)");
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 a = polygon.col(i), b = polygon.col((i + 1) % n), c = polygon.col((i + 2) % n);
    DELTAARRAY_CHECK(detail::pointSegmentDistance(c, a, b) > length &&
                         detail::pointSegmentDistance(a, b, c) > length,
                     where << ": expected a simple outline, got edges " << i << " and "
                           << (i + 1) % n << " folding back on each other at vertex " << (i + 1) % n
                           << " (" << b.x() << ", " << b.y() << ") m");
  }
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through vertex 0
      DELTAARRAY_CHECK(detail::segmentDistance(polygon.col(i), polygon.col((i + 1) % n),
                                               polygon.col(j), polygon.col((j + 1) % n)) > length,
                       where << ": expected a simple outline (no self-intersection), got edges "
                             << i << " and " << j << " meeting (edge k joins vertex k to k + 1)");
    }
  DELTAARRAY_CHECK(area > 0.0, where << ": expected a counter-clockwise outline (positive signed "
                                        "area), got a clockwise one (signed area "
                                     << area << " m^2): reverse the vertex order");
}

}  // namespace deltaarray
