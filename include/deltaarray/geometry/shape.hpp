#pragma once
/// @file
/// PlanarShape: a planar outline (a simple polygon, convex or not, or an exact circle)
/// extruded to a thickness, of uniform density: the carried part as the contact geometry,
/// the mass model, the footprint and the pose errors up to symmetry see it.

#include <algorithm>
#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/polygon.hpp"

namespace deltaarray {

/// What a PlanarShape's outline is.
enum class OutlineKind {
  kPolygon,  ///< a simple polygon, counter-clockwise (convex or not)
  kCircle    ///< an exact circle (a disc: the extrusion is a cylinder)
};

/// A planar outline extruded along body z to a thickness, of uniform density.
///
/// **Body frame.** The origin is the outline's centroid (the centre of mass), the x and y axes
/// are those the vertices were given in (not the principal axes: the caller's x axis is the
/// part's heading 0), z is along the thickness with the faces at z = +-thickness / 2. A
/// vertex v given to polygon() sits at v - inputCentroid() in the body frame; vertices() holds
/// them there.
///
/// **Symmetry.** symmetryOrder() n says a turn of 2 pi / n about the centroid maps the part
/// onto itself (a square: 4; no symmetry: 1); polygon() checks the declared order against the
/// outline. A circle has every turn as a symmetry: symmetryOrder() is kContinuousSymmetry
/// and symmetryAngle() 0.
///
/// **Queries.** contains(), signedDistance() and projectOntoOutline() take body-frame points,
/// run once per fingertip per tick, and never allocate (O(vertices) arithmetic over the stored
/// matrix; a test proves it with Eigen's heap guard and a count of operator new).
/// Build one with polygon() or circle(), which validate every number.
class PlanarShape {
 public:
  /// symmetryOrder() of a circle: every rotation about its centre maps it onto itself.
  static constexpr int kContinuousSymmetry = 0;
  /// Default of polygon()'s symmetry tolerance, m (1 um: above rounding and typed-in
  /// coordinates' last digits, below any part's tolerance).
  static constexpr double kDefaultSymmetryTolerance = 1e-6;

  /// The extrusion of a simple polygon.
  /// @param vertices the outline, counter-clockwise, any frame (m): a simple polygon, convex
  ///   or not (checkSimplePolygon(): at least 3 distinct finite vertices, positive area, no
  ///   self-intersection; a clockwise outline is refused, not reversed).
  /// @param thickness along body z, m (> 0). @param mass kg (> 0).
  /// @param symmetryOrder n >= 1: a turn of 2 pi / n about the centroid maps the outline onto
  ///   itself. A lower true order (2 for a square) is accepted: pose errors are then taken
  ///   modulo the larger angle.
  /// @param symmetryTolerance how far, m (> 0), the turned outline may lie from the outline:
  ///   every vertex and edge midpoint of each within this distance of the other.
  /// @throws invalid_argument naming PlanarShape::polygon for an outline checkSimplePolygon()
  ///   refuses, a thickness or mass that is not finite and > 0, a symmetry order < 1, or a
  ///   declared symmetry the outline does not have.
  static PlanarShape polygon(const Polygon2& vertices, double thickness, double mass,
                             int symmetryOrder = 1,
                             double symmetryTolerance = kDefaultSymmetryTolerance) {
    const char* where = "PlanarShape::polygon";
    checkSimplePolygon(vertices, where);
    checkPositive(thickness, where, "thickness (m)");
    checkPositive(mass, where, "mass (kg)");
    DELTAARRAY_CHECK(symmetryOrder >= 1,
                     where << ": expected a symmetry order >= 1, got " << symmetryOrder);
    checkPositive(symmetryTolerance, where, "symmetryTolerance (m)");
    PlanarShape s(OutlineKind::kPolygon, thickness, mass, symmetryOrder);
    const AreaMoments m = polygonAreaMoments(vertices);
    s.area_ = m.area;
    s.inputCentroid_ = m.centroid;
    s.secondMoments_ = m.secondMoments;
    s.sidesSquared_ = m.sidesSquared;
    s.vertices_ = vertices.colwise() - m.centroid;
    s.boundingRadius_ = s.vertices_.colwise().norm().maxCoeff();
    s.normals_.resize(2, s.vertices_.cols());
    for (Eigen::Index j = 0; j < s.vertices_.cols(); ++j)
      s.normals_.col(j) =
          detail::edgeNormal(s.vertices_.col(j), s.vertices_.col((j + 1) % s.vertices_.cols()));
    s.buildBoundGrid();
    const double gap = s.symmetryGap(kTwoPi / symmetryOrder);
    DELTAARRAY_CHECK(gap <= symmetryTolerance,
                     where << ": expected the declared symmetry order " << symmetryOrder
                           << " (a turn of " << 360.0 / symmetryOrder
                           << " deg about the centroid maps the outline onto itself), got a "
                              "turned outline up to "
                           << gap << " m from the outline (tolerance " << symmetryTolerance
                           << " m)");
    return s;
  }

  /// The extrusion of an exact circle (a cylinder along body z) centred on the body origin.
  /// @param radius m; @param thickness m; @param mass kg: each finite and > 0.
  /// @throws invalid_argument naming PlanarShape::circle otherwise.
  static PlanarShape circle(double radius, double thickness, double mass) {
    const char* where = "PlanarShape::circle";
    checkPositive(radius, where, "radius (m)");
    checkPositive(thickness, where, "thickness (m)");
    checkPositive(mass, where, "mass (kg)");
    PlanarShape s(OutlineKind::kCircle, thickness, mass, kContinuousSymmetry);
    s.radius_ = radius;
    s.area_ = kPi * radius * radius;
    const double j = 0.25 * kPi * radius * radius * radius * radius;  // integral of x^2 dA
    s.secondMoments_ = j * Mat2::Identity();
    s.sidesSquared_ = 3.0 * radius * radius * Mat2::Identity();  // 12 j / area
    s.boundingRadius_ = radius;
    return s;
  }

  OutlineKind kind() const { return kind_; }
  bool isCircle() const { return kind_ == OutlineKind::kCircle; }

  /// The polygon's vertices in the body frame, counter-clockwise, m (2 x n); empty for a circle.
  const Polygon2& vertices() const { return vertices_; }
  /// Number of the polygon's vertices (0 for a circle).
  int vertexCount() const { return static_cast<int>(vertices_.cols()); }
  /// The circle's radius, m. @throws invalid_argument for a polygon (boundingRadius()).
  double radius() const {
    DELTAARRAY_CHECK(isCircle(), "PlanarShape::radius: expected a circle, got a polygon of "
                                     << vertexCount() << " vertices (see boundingRadius())");
    return radius_;
  }

  double thickness() const { return thickness_; }  ///< along body z, m
  double mass() const { return mass_; }            ///< kg
  double area() const { return area_; }            ///< of the outline, m^2

  /// Where the body origin (the centroid) lies in the frame polygon()'s vertices were given
  /// in, m; zero for a circle. A given point v is at v - inputCentroid() in the body frame.
  const Vec2& inputCentroid() const { return inputCentroid_; }

  /// Second area moments of the outline about the centroid, body axes, m^4 (AreaMoments).
  const Mat2& secondMoments() const { return secondMoments_; }

  /// Inertia of the extruded solid about its centre of mass (the body origin), body axes,
  /// kg m^2. With the faces at z = +-h/2 and S = 12 J / A (AreaMoments::sidesSquared; J:
  /// secondMoments()):
  ///   Ixx = m / 12 (Syy + h^2),  Iyy = m / 12 (Sxx + h^2),  Izz = m / 12 (Sxx + Syy),
  ///   Ixy = -m / 12 Sxy,         Ixz = Iyz = 0,
  /// the cuboid's formula (ObjectSpec::principalInertia()) with the rectangle's squared sides
  /// replaced by S, and rounded as it is: a centred rectangle's inertia equals the cuboid's bit
  /// for bit (so the engines carry the two alike, tests/simbody test_simbody_polygon.cpp).
  Mat3 inertia() const {
    const double k = mass_ / 12.0, h2 = thickness_ * thickness_;
    const Mat2& S = sidesSquared_;
    Mat3 I = Mat3::Zero();
    I(0, 0) = k * (S(1, 1) + h2);
    I(1, 1) = k * (S(0, 0) + h2);
    I(2, 2) = k * (S(0, 0) + S(1, 1));
    I(0, 1) = I(1, 0) = -k * S(0, 1);
    return I;
  }

  /// Radius of the smallest circle about the centroid that holds the outline, m.
  double boundingRadius() const { return boundingRadius_; }

  /// The declared symmetry order n (a turn of 2 pi / n maps the part onto itself);
  /// kContinuousSymmetry for a circle.
  int symmetryOrder() const { return symmetryOrder_; }
  /// True for a circle: every turn about its centre is a symmetry.
  bool hasContinuousSymmetry() const { return symmetryOrder_ == kContinuousSymmetry; }
  /// The smallest turn that maps the part onto itself, rad: 2 pi / symmetryOrder(); 0 for a
  /// circle (any turn does).
  double symmetryAngle() const { return hasContinuousSymmetry() ? 0.0 : kTwoPi / symmetryOrder_; }

  /// The outward unit normal of a polygon's edge @p k (vertex k to k + 1; 0 <= k < the vertex
  /// count), as the outline queries use it (detail::edgeNormal, stored at construction).
  /// @pre a polygon (not isCircle()), k in range (asserted).
  Vec2 edgeNormal(Eigen::Index k) const {
    DELTAARRAY_ASSERT(!isCircle() && k >= 0 && k < normals_.cols());
    return normals_.col(k);
  }

  /// The point of the outline closest to body-frame point @p p (m), the edge it lies on
  /// (-1 for a circle) and the signed distance to it (> 0 inside, m). At a circle's centre,
  /// where every outline point is closest, the one on +x. Allocation-free.
  /// @param p finite (not checked: a hot path).
  OutlinePoint projectOntoOutline(const Vec2& p) const {
    if (!isCircle()) return detail::closestOutlinePoint(vertices_, &normals_, p);
    const double rho = p.norm();
    OutlinePoint out;
    out.point = rho > 0.0 ? Vec2(p * (radius_ / rho)) : Vec2(radius_, 0.0);
    out.signedDistance = radius_ - rho;
    return out;
  }

  /// Signed distance from body-frame point @p p to the outline, m: positive inside (how far
  /// in), negative outside (how far out), the sign convention of
  /// ObjectSpec::footprintSignedDistanceLocal. Allocation-free.
  double signedDistance(const Vec2& p) const {
    if (isCircle()) return radius_ - p.norm();
    return detail::closestOutlinePoint(vertices_, &normals_, p).signedDistance;
  }

  /// A bound on signedDistance(@p p) from a coarse grid built with the shape (O(1), for the
  /// narrow phase's early outs, sphereShapeContact): a value b > 0 says @p p is inside with
  /// signedDistance(p) > b, b < 0 that it is outside with signedDistance(p) < b (at least -b
  /// from the outline's region), 0 that the grid cannot tell (near the outline). Strict with
  /// a margin of kPolygonRelativeTolerance times the bounding box's diagonal, far above the
  /// rounding of signedDistance(). Always 0 for a circle. Allocation-free.
  /// @param p body frame, m, finite (not checked: a hot path).
  double signedDistanceBound(const Vec2& p) const {
    if (boundCells_.size() == 0) return 0.0;
    const Vec2 u = (p - boundOrigin_) * boundInvCell_;
    const double fx = std::floor(u.x()), fy = std::floor(u.y());
    if (fx >= 0.0 && fy >= 0.0 && fx < boundColumns_ && fy < boundRows_)
      return boundCells_(static_cast<Eigen::Index>(fx), static_cast<Eigen::Index>(fy));
    // Off the grid: outside the outline's bounding box, as far from the region as from the box.
    const Vec2 lo = boundOrigin_, hi = boundOrigin_ + boundExtent_;
    const double off = (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
    return off > boundMargin_ ? boundMargin_ - off : 0.0;
  }

  /// True when body-frame point @p p lies inside the outline or on it. Allocation-free.
  bool contains(const Vec2& p) const { return signedDistance(p) >= 0.0; }

  /// The outline for drawing and export, body frame, counter-clockwise, m: the polygon's
  /// vertices, or a circle as the regular @p circleVertices-gon inscribed in it (vertex 0 on +x).
  /// @throws invalid_argument for fewer than 3 circle vertices.
  Polygon2 outline(int circleVertices = 64) const {
    if (!isCircle()) return vertices_;
    DELTAARRAY_CHECK(circleVertices >= 3,
                     "PlanarShape::outline: expected circleVertices >= 3, got " << circleVertices);
    Polygon2 out(2, circleVertices);
    for (int k = 0; k < circleVertices; ++k) {
      const double a = kTwoPi * k / circleVertices;
      out.col(k) = radius_ * Vec2(std::cos(a), std::sin(a));
    }
    return out;
  }

 private:
  PlanarShape(OutlineKind kind, double thickness, double mass, int symmetryOrder)
      : kind_(kind), thickness_(thickness), mass_(mass), symmetryOrder_(symmetryOrder) {}

  /// Cells per side of the longer side of the bound grid (signedDistanceBound()): 32 x up to
  /// 32 doubles, 8 kB; a cell of the benchmark star is 6 mm, below a fingertip's radius.
  static constexpr int kBoundGridCells = 32;

  /// Fills the bound grid over the outline's bounding box: each cell holds the signed distance
  /// of its centre less half its diagonal (towards 0) and the margin, so that every point of
  /// the cell is at least that far inside (> 0) or outside (< 0); 0 where the cell may meet
  /// the outline.
  void buildBoundGrid() {
    const Vec2 lo = vertices_.rowwise().minCoeff(), hi = vertices_.rowwise().maxCoeff();
    const Vec2 size = hi - lo;
    const double cell = size.maxCoeff() / kBoundGridCells;
    boundMargin_ = kPolygonRelativeTolerance * size.norm();
    boundOrigin_ = lo;
    boundInvCell_ = 1.0 / cell;
    boundColumns_ = std::max(1.0, std::ceil(size.x() / cell));
    boundRows_ = std::max(1.0, std::ceil(size.y() / cell));
    boundExtent_ = Vec2(boundColumns_ * cell, boundRows_ * cell);
    const auto nx = static_cast<Eigen::Index>(boundColumns_);
    const auto ny = static_cast<Eigen::Index>(boundRows_);
    boundCells_.resize(nx, ny);
    const double slack = 0.5 * std::sqrt(2.0) * cell + boundMargin_;
    for (Eigen::Index i = 0; i < nx; ++i)
      for (Eigen::Index j = 0; j < ny; ++j) {
        const Vec2 c = lo + cell * Vec2(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5);
        const double d = closestOutlinePoint(vertices_, c).signedDistance;
        boundCells_(i, j) = d > slack ? d - slack : d < -slack ? d + slack : 0.0;
      }
  }

  /// How far the outline turned by @p angle (rad) about the centroid lies from itself, m: the
  /// largest distance of a vertex or edge midpoint of either to the other outline.
  double symmetryGap(double angle) const {
    const Polygon2 turned = Eigen::Rotation2Dd(angle).toRotationMatrix() * vertices_;
    return std::max(detail::outlineGap(turned, vertices_), detail::outlineGap(vertices_, turned));
  }

  OutlineKind kind_;
  Polygon2 vertices_;
  Polygon2 normals_;  // edge k's outward unit normal (detail::edgeNormal), for the queries
  double radius_ = 0.0;
  double thickness_;
  double mass_;
  int symmetryOrder_;
  double area_ = 0.0;
  Vec2 inputCentroid_ = Vec2::Zero();
  Mat2 secondMoments_ = Mat2::Zero();
  Mat2 sidesSquared_ = Mat2::Zero();  // 12 secondMoments_ / area_ (AreaMoments)
  double boundingRadius_ = 0.0;
  // The bound grid (buildBoundGrid(); empty for a circle): cell (i, j) covers
  // boundOrigin_ + [i, i + 1) x [j, j + 1) cells of 1 / boundInvCell_.
  Eigen::MatrixXd boundCells_;
  Vec2 boundOrigin_ = Vec2::Zero();
  Vec2 boundExtent_ = Vec2::Zero();
  double boundInvCell_ = 0.0;
  double boundColumns_ = 0.0, boundRows_ = 0.0;
  double boundMargin_ = 0.0;
};

}  // namespace deltaarray
