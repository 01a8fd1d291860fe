#pragma once
// Outlines and numerical integration shared by the geometry tests.

#include <cmath>
#include <initializer_list>

#include <deltaarray/core/random.hpp>
#include <deltaarray/core/types.hpp>
#include <deltaarray/geometry/geometry.hpp>

namespace deltaarray::test {

/// The polygon through @p points, in order.
inline Polygon2 polygonOf(std::initializer_list<Vec2> points) {
  Polygon2 v(2, static_cast<Eigen::Index>(points.size()));
  Eigen::Index k = 0;
  for (const Vec2& p : points)
    v.col(k++) = p;
  return v;
}

/// An L of unit-wide arms, 3 long along x and 2 up along y, its corner at the origin: one
/// reflex vertex (vertex 3, at (1, 1)).
inline Polygon2 unitL() {
  return polygonOf({{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 2}, {0, 2}});
}

/// A star-shaped simple polygon about the origin: @p count vertices at increasing angles
/// (evenly spaced, jittered by up to a third of the step) and radii in [0.3, 1] x @p radius.
inline Polygon2 randomStarShaped(Rng& rng, int count, double radius) {
  Polygon2 v(2, count);
  const double step = kTwoPi / count;
  for (int k = 0; k < count; ++k) {
    const double a = step * (k + rng.uniform(-1.0 / 3.0, 1.0 / 3.0));
    v.col(k) = rng.uniform(0.3, 1.0) * radius * Vec2(std::cos(a), std::sin(a));
  }
  return v;
}

/// Area moments of the region where @p inside(p) holds, by the midpoint rule on an
/// @p n x @p n grid over @p box (m; an independent check of the exact formulas).
template <typename Inside>
AreaMoments gridAreaMoments(const Box2& box, int n, Inside&& inside) {
  const Vec2 h = box.sizes() / n;
  double area = 0.0;
  Vec2 first = Vec2::Zero();
  Mat2 second = Mat2::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 p = box.min() + Vec2((i + 0.5) * h.x(), (j + 0.5) * h.y());
      if (!inside(p)) continue;
      area += 1.0;
      first += p;
      second += p * p.transpose();
    }
  const double cell = h.x() * h.y();
  AreaMoments m;
  m.area = area * cell;
  m.centroid = first / area;
  m.secondMoments = second * cell - m.area * m.centroid * m.centroid.transpose();
  return m;
}

/// The bounding box of @p polygon's vertices.
inline Box2 boxOf(const Polygon2& polygon) {
  return Box2(polygon.rowwise().minCoeff(), polygon.rowwise().maxCoeff());
}

}  // namespace deltaarray::test
