#pragma once
/// @file
/// Convex pieces of a simple polygon, for engines whose colliders must be convex (MuJoCo takes
/// a mesh's convex hull): an ear-clipping triangulation, merged into convex pieces by
/// Hertel and Mehlhorn's rule (H. Hertel, K. Mehlhorn, "Fast triangulation of simple
/// polygons", FCT 1983, LNCS 158): remove a diagonal of the triangulation whenever the two
/// pieces it separates stay convex without it. The result has at most 4 times the fewest
/// convex pieces possible, and at most 2 r + 1 pieces for r reflex vertices (each diagonal
/// left is needed by one of the reflex vertices at its ends, each of which needs at most two).
///
/// Why not a library: CGAL's Partition_2 (optimal and approximate convex partitions) is
/// GPL-3.0-or-later, which an MIT header-only library cannot pass on to its users; it is not
/// installed (Debian's libcgal-dev brings 20 packages, Boost's headers among them); and a
/// translation unit partitioning a polygon with it (Epick kernel) took 7.6-8.6 CPU s to parse
/// and 12.1-13.2 s to compile at -O3, against 2.1-2.4 s and 2.9-3.1 s with this header
/// (g++ 12, three runs each, the project's shared 2-core VM, 2026-12-25). Boost.Geometry has
/// no convex partition. The parts carried here have tens of vertices, where the O(n^3) of
/// this code costs microseconds, once per part.

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/polygon.hpp"
#include "deltaarray/geometry/shape.hpp"

namespace deltaarray {

namespace detail {

/// Twice the signed area of the triangle (@p a, @p b, @p c): > 0 when it turns left at b.
inline double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(b - a, c - b);
}

/// True when @p p lies in the closed triangle (a, b, c) (counter-clockwise), within the
/// area tolerance @p tol (m^2) of each edge.
inline bool inClosedTriangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c,
                             double tol) {
  return cross2(b - a, p - a) >= -tol && cross2(c - b, p - b) >= -tol &&
         cross2(a - c, p - c) >= -tol;
}

/// Area tolerance of the partition's turn tests for @p polygon, m^2.
inline double partitionAreaTolerance(const Polygon2& polygon) {
  const double diagonal = boundingDiagonal(polygon);
  return kPolygonRelativeTolerance * diagonal * diagonal;
}

/// Merges piece @p b into piece @p a across their shared diagonal, a's edge from position
/// @p ia to @p ia + 1 being b's edge from @p jb to @p jb + 1 reversed, when the merged piece
/// stays convex (within @p tol, m^2) at both ends of the diagonal. Returns whether it did.
inline bool mergeIfConvex(const Polygon2& polygon, std::vector<int>& a, std::size_t ia,
                          const std::vector<int>& b, std::size_t jb, double tol) {
  const std::size_t na = a.size(), nb = b.size();
  const int u = a[ia], v = a[(ia + 1) % na];
  // At u the merged outline comes from a's vertex before u and goes on to b's after u; at v
  // it comes from b's vertex before v and goes on to a's after v.
  const int beforeU = a[(ia + na - 1) % na], afterU = b[(jb + 2) % nb];
  const int beforeV = b[(jb + nb - 1) % nb], afterV = a[(ia + 2) % na];
  if (orient(polygon.col(beforeU), polygon.col(u), polygon.col(afterU)) < -tol) return false;
  if (orient(polygon.col(beforeV), polygon.col(v), polygon.col(afterV)) < -tol) return false;
  std::vector<int> merged;
  merged.reserve(na + nb - 2);
  for (std::size_t k = 0; k < na; ++k)  // a from v round to u
    merged.push_back(a[(ia + 1 + k) % na]);
  for (std::size_t k = 2; k < nb; ++k)  // b after u up to before v
    merged.push_back(b[(jb + k) % nb]);
  a = std::move(merged);
  return true;
}

/// Finds a diagonal piece @p i shares with another piece whose removal keeps the merged piece
/// convex, merges the two and returns true; false when no such diagonal is left.
inline bool mergeOneDiagonal(const Polygon2& polygon, std::vector<std::vector<int>>& pieces,
                             std::size_t i, double tol) {
  std::vector<int>& a = pieces[i];
  for (std::size_t ia = 0; ia < a.size(); ++ia) {
    const int u = a[ia], v = a[(ia + 1) % a.size()];
    for (std::size_t j = 0; j < pieces.size(); ++j) {
      if (j == i) continue;
      const std::vector<int>& b = pieces[j];
      for (std::size_t jb = 0; jb < b.size(); ++jb) {
        if (b[jb] != v || b[(jb + 1) % b.size()] != u) continue;
        if (!mergeIfConvex(polygon, a, ia, b, jb, tol)) break;
        pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(j));
        return true;
      }
    }
  }
  return false;
}

}  // namespace detail

/// Triangulation of a simple counter-clockwise @p polygon by ear clipping (Meisters' two-ears
/// theorem: such a polygon of more than 3 vertices has an ear, a convex vertex whose triangle
/// with its neighbours holds no other vertex; cut it off and repeat). Each triangle is three
/// vertex indices, counter-clockwise. A vertex where the outline runs straight on (its
/// neighbours and it on one line) is an edge point, not a corner: it joins no triangle of its
/// own, so a polygon of n vertices, s of them straight, gives n - 2 - s triangles. O(n^3).
/// @throws invalid_argument naming earClippingTriangulation for an outline
///   checkSimplePolygon() refuses.
inline std::vector<std::array<int, 3>> earClippingTriangulation(const Polygon2& polygon) {
  checkSimplePolygon(polygon, "earClippingTriangulation");
  const double tol = detail::partitionAreaTolerance(polygon);
  std::vector<int> left(static_cast<std::size_t>(polygon.cols()));
  for (std::size_t k = 0; k < left.size(); ++k)
    left[k] = static_cast<int>(k);
  std::vector<std::array<int, 3>> triangles;
  auto at = [&](std::size_t k) { return Vec2(polygon.col(left[k % left.size()])); };
  while (left.size() >= 3) {
    const std::size_t n = left.size();
    std::size_t cut = n;  // the vertex to remove: a straight one first, else an ear
    bool isEar = false;
    for (std::size_t k = 0; k < n && cut == n; ++k)
      if (std::abs(detail::orient(at(k + n - 1), at(k), at(k + 1))) <= tol) cut = k;
    for (std::size_t k = 0; k < n && cut == n; ++k) {
      const Vec2 a = at(k + n - 1), b = at(k), c = at(k + 1);
      if (detail::orient(a, b, c) <= tol) continue;  // reflex: not an ear
      bool empty = true;
      for (std::size_t r = 0; r + 3 < n && empty; ++r)  // the other n - 3 vertices
        empty = !detail::inClosedTriangle(at(k + 2 + r), a, b, c, tol);
      if (empty) {
        cut = k;
        isEar = true;
      }
    }
    // Meisters' theorem guarantees an ear for a simple polygon; none means rounding broke it.
    DELTAARRAY_CHECK(cut < n,
                     "earClippingTriangulation: expected an ear in every simple outline, "
                     "got none among "
                         << n << " vertices left (a nearly degenerate outline)");
    if (isEar) triangles.push_back({left[(cut + n - 1) % n], left[cut], left[(cut + 1) % n]});
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(cut));
  }
  return triangles;
}

/// Convex pieces of a simple counter-clockwise @p polygon (Hertel-Mehlhorn over
/// earClippingTriangulation(), the file's comment): each piece a list of the polygon's
/// vertex indices, counter-clockwise, convex (no turn to the right beyond the tolerance); the
/// pieces cover the polygon and overlap only along their shared edges. A convex polygon is
/// its own single piece. Deterministic: the same outline gives the same pieces.
/// @throws invalid_argument naming earClippingTriangulation for an outline
///   checkSimplePolygon() refuses.
inline std::vector<std::vector<int>> convexPartitionIndices(const Polygon2& polygon) {
  const std::vector<std::array<int, 3>> triangles = earClippingTriangulation(polygon);
  std::vector<std::vector<int>> pieces;
  pieces.reserve(triangles.size());
  for (const auto& t : triangles)
    pieces.push_back({t[0], t[1], t[2]});
  const double tol = detail::partitionAreaTolerance(polygon);
  // One merge at a time, each time from the first piece again (a merge renumbers the pieces
  // after the one removed): O(n) merges of O(n^2) edge pairs each, for n of a few tens.
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < pieces.size() && !merged; ++i)
      merged = detail::mergeOneDiagonal(polygon, pieces, i, tol);
  }
  return pieces;
}

/// convexPartitionIndices() as polygons (2 x k vertex matrices, m, in @p polygon's frame).
/// @throws invalid_argument as convexPartitionIndices().
inline std::vector<Polygon2> convexPartition(const Polygon2& polygon) {
  std::vector<Polygon2> out;
  for (const std::vector<int>& piece : convexPartitionIndices(polygon)) {
    Polygon2 p(2, static_cast<Eigen::Index>(piece.size()));
    for (std::size_t k = 0; k < piece.size(); ++k)
      p.col(static_cast<Eigen::Index>(k)) = polygon.col(piece[k]);
    out.push_back(std::move(p));
  }
  return out;
}

/// The convex pieces of @p shape's polygon (convexPartition() of PlanarShape::vertices()),
/// body frame, m: what an engine with convex colliders extrudes to the shape's thickness.
/// @throws invalid_argument for a circle, which is convex already (an engine models its
///   extrusion as an exact cylinder).
inline std::vector<Polygon2> convexPartition(const PlanarShape& shape) {
  DELTAARRAY_CHECK(!shape.isCircle(), "convexPartition: expected a polygon, got a circle of radius "
                                          << shape.radius()
                                          << " m (convex already: an engine takes a cylinder)");
  return convexPartition(shape.vertices());
}

}  // namespace deltaarray
