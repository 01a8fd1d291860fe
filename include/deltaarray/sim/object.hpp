#pragma once
/// @file
/// The carried object: a flat cuboid, a disk or any planar polygon extruded to a thickness
/// (geometry/shape.hpp's PlanarShape), described independently of any engine.

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/shape.hpp"

namespace deltaarray {

/// Shape of the carried object.
enum class ObjectShape {
  kCuboid,  ///< rectangular box, sides sizeX x sizeY x thickness
  kDisk,    ///< flat cylinder of the given radius and thickness, axis along body z
  kPolygon  ///< a simple polygon (convex or not) extruded along body z: ObjectSpec::planarShape
};

/// A rigid flat object lying on the array: shape, size, mass and where the mass centre lies
/// (SI units).
///
/// The body frame has its origin at the geometric centre of the shape and its z axis along
/// the thickness; the contact geometry is centred on it. The centre of mass sits at
/// comOffset in that frame (zero by default: uniform density). The point the library calls
/// "the object's position" (ObjectSample::position, ObjectStart::position, every task,
/// metric and controller) is the geometric centre, which is what a camera sees; the centre
/// of mass only enters the dynamics. Build one with cuboid() or disk(), which validate every
/// number, and move its mass centre with withComOffset().
///
/// **Polygons.** shaped() holds any PlanarShape: a polygon as ObjectShape::kPolygon with the
/// shape in planarShape (its body frame, at the outline's centroid, is the object's: the
/// geometric centre of a polygon is its centroid), a circle as a disk. The shape is shared and
/// immutable (a pointer to const): copying an ObjectSpec copies a pointer, never the vertices,
/// so a copy does not allocate and every copy answers from the same outline. sizeX and sizeY
/// of a polygon are 2 boundingRadius() (the square about the body origin that holds the
/// outline), so the code that bounds an object by its box (broad phases) stays conservative;
/// the outline itself is planarShape's. The cuboid and disk keep their own code paths.
struct ObjectSpec {
  ObjectShape shape = ObjectShape::kCuboid;
  double sizeX = 0.1;       ///< cuboid side along body x, m (disk: 2 * radius)
  double sizeY = 0.1;       ///< cuboid side along body y, m (disk: 2 * radius)
  double thickness = 0.01;  ///< along body z, m
  double mass = 0.1;        ///< kg
  /// From the geometric centre to the centre of mass, body frame, m; inside the object
  /// (footprint in x-y, |z| <= thickness / 2). Zero: uniform density.
  Vec3 comOffset = Vec3::Zero();
  /// The outline of a kPolygon object (its thickness and mass equal the spec's); null for a
  /// cuboid or a disk. Shared and const: see the class comment.
  std::shared_ptr<const PlanarShape> planarShape = nullptr;

  /// A cuboid of sides @p sx x @p sy x @p thickness (m) and @p mass (kg).
  /// @throws invalid_argument unless every value is finite and > 0.
  static ObjectSpec cuboid(double sx, double sy, double thickness, double mass) {
    ObjectSpec s{ObjectShape::kCuboid, sx, sy, thickness, mass, Vec3::Zero()};
    s.validate();
    return s;
  }

  /// A disk of @p radius and @p thickness (m) and @p mass (kg).
  /// @throws invalid_argument unless every value is finite and > 0.
  static ObjectSpec disk(double radius, double thickness, double mass) {
    ObjectSpec s{ObjectShape::kDisk, 2.0 * radius, 2.0 * radius, thickness, mass, Vec3::Zero()};
    s.validate();
    return s;
  }

  /// The object of @p shape (validated by its factory): a polygon as ObjectShape::kPolygon
  /// holding a shared copy of @p shape; a circle as disk(radius, thickness, mass), the same
  /// solid with the disk's code paths.
  /// @throws invalid_argument as validate() does (not for a shape PlanarShape built).
  static ObjectSpec shaped(const PlanarShape& shape) {
    if (shape.isCircle()) return disk(shape.radius(), shape.thickness(), shape.mass());
    const double side = 2.0 * shape.boundingRadius();
    ObjectSpec s{ObjectShape::kPolygon,
                 side,
                 side,
                 shape.thickness(),
                 shape.mass(),
                 Vec3::Zero(),
                 std::make_shared<const PlanarShape>(shape)};
    s.validate();
    return s;
  }

  /// This object with its centre of mass moved to @p offset (body frame, from the geometric
  /// centre, m); the shape, mass and principalInertia() stay.
  /// @throws invalid_argument as validate() does, for an offset that is not finite or lies
  ///   outside the object.
  ObjectSpec withComOffset(const Vec3& offset) const {
    ObjectSpec s = *this;
    s.comOffset = offset;
    s.validate();
    return s;
  }

  /// @throws invalid_argument unless sizes and mass are finite and > 0, a disk is round, a
  ///   polygon holds a polygon PlanarShape of the spec's thickness and mass (and only a polygon
  ///   holds one), and comOffset is finite and inside the object: within the footprint in x-y
  ///   (its edge included) and |z| <= thickness / 2.
  void validate() const {
    if (shape == ObjectShape::kPolygon) {
      DELTAARRAY_CHECK(planarShape != nullptr && !planarShape->isCircle(),
                       "ObjectSpec: a kPolygon object needs a polygon planarShape (build it with "
                       "ObjectSpec::shaped), got "
                           << (planarShape ? "a circle" : "none"));
      DELTAARRAY_CHECK(thickness == planarShape->thickness() && mass == planarShape->mass(),
                       "ObjectSpec: a polygon object's thickness and mass must be its "
                       "planarShape's ("
                           << planarShape->thickness() << " m, " << planarShape->mass()
                           << " kg), got " << thickness << " m, " << mass << " kg");
    } else {
      DELTAARRAY_CHECK(planarShape == nullptr,
                       "ObjectSpec: only a kPolygon object holds a planarShape, got one on a "
                           << (shape == ObjectShape::kCuboid ? "cuboid" : "disk"));
    }
    checkPositive(sizeX, "ObjectSpec", "sizeX (m)");
    checkPositive(sizeY, "ObjectSpec", "sizeY (m)");
    checkPositive(thickness, "ObjectSpec", "thickness (m)");
    checkPositive(mass, "ObjectSpec", "mass (kg)");
    DELTAARRAY_CHECK(
        shape != ObjectShape::kDisk || sizeX == sizeY,
        "ObjectSpec: a disk needs sizeX == sizeY (= 2 radius), got " << sizeX << " and " << sizeY);
    DELTAARRAY_CHECK(comOffset.allFinite(), "ObjectSpec: comOffset (m) must be finite, got ("
                                                << comOffset.x() << ", " << comOffset.y() << ", "
                                                << comOffset.z() << ")");
    DELTAARRAY_CHECK(footprintSignedDistanceLocal(comOffset.head<2>()) >= 0.0,
                     "ObjectSpec: comOffset (m) must lie inside the footprint (the centre of "
                     "mass is inside the object), got ("
                         << comOffset.x() << ", " << comOffset.y() << ") in x-y, "
                         << -footprintSignedDistanceLocal(comOffset.head<2>()) << " m outside the "
                         << footprintDescription());
    DELTAARRAY_CHECK(std::abs(comOffset.z()) <= 0.5 * thickness,
                     "ObjectSpec: comOffset (m) must lie inside the object, |z| <= thickness / 2 = "
                         << 0.5 * thickness << ", got z = " << comOffset.z());
  }

  /// True when the centre of mass is off the geometric centre (comOffset != 0).
  bool hasComOffset() const { return !(comOffset.array() == 0.0).all(); }

  /// Disk radius (m); for a cuboid, half its x side.
  double radius() const { return 0.5 * sizeX; }

  /// Area of the footprint (the face lying on the fingertips), m^2.
  double footprintArea() const {
    if (shape == ObjectShape::kPolygon) return planarShape->area();
    return shape == ObjectShape::kCuboid ? sizeX * sizeY : kPi * radius() * radius();
  }

  /// Radius of the smallest circle around the footprint, m (centred on the geometric centre,
  /// which is the object's position; comOffset does not change it).
  double footprintCircumradius() const {
    if (shape == ObjectShape::kPolygon) return planarShape->boundingRadius();
    return shape == ObjectShape::kCuboid ? 0.5 * std::hypot(sizeX, sizeY) : radius();
  }

  /// Radius of a sphere about the geometric centre that holds the whole solid, m: the engines'
  /// broad phase. A polygon's from its outline's bounding radius; a cuboid's and a disk's from
  /// sizeX and sizeY (a disk's is its bounding square's, looser).
  double boundingSphereRadius() const {
    const double hz = 0.5 * thickness;
    return shape == ObjectShape::kPolygon ? std::hypot(footprintCircumradius(), hz)
                                          : std::hypot(0.5 * sizeX, 0.5 * sizeY, hz);
  }

  /// The footprint's symmetry order n: a turn of 2 pi / n about the geometric centre maps it
  /// onto itself, so pose tasks and PoseFeedback take heading errors modulo 2 pi / n
  /// (PoseFeedbackOptions::symmetry, poseError). A polygon: its PlanarShape's declared order;
  /// a cuboid: 4 when square, else 2; a disk: PlanarShape::kContinuousSymmetry (0, every
  /// heading is equivalent). comOffset does not change it (the footprint is what is seen).
  int symmetryOrder() const {
    if (shape == ObjectShape::kPolygon) return planarShape->symmetryOrder();
    if (shape == ObjectShape::kDisk) return PlanarShape::kContinuousSymmetry;
    return sizeX == sizeY ? 4 : 2;
  }

  /// Principal moments of inertia about the centre of mass (body axes), kg m^2: those of the
  /// uniform shape about its centroid, whatever comOffset is.
  ///
  /// With a comOffset the mass distribution is not known, so this is a model: the inertia
  /// about the centre of mass is the uniform shape's, and about the geometric centre it
  /// follows by the parallel axis theorem (inertiaAboutGeometricCentre()). Unlike keeping
  /// the uniform inertia about the geometric centre and shifting it to the offset centre of
  /// mass, this stays a physical inertia for every offset inside the object.
  ///
  /// A polygon's body axes are those its vertices were given in, not in general principal:
  /// this is then the eigenvalues of inertia() (ascending; z is always one of them), and the
  /// dynamics take inertia().
  Vec3 principalInertia() const {
    if (shape == ObjectShape::kPolygon)
      return Eigen::SelfAdjointEigenSolver<Mat3>(inertia(), Eigen::EigenvaluesOnly).eigenvalues();
    const double h2 = thickness * thickness;
    if (shape == ObjectShape::kCuboid) {
      const double x2 = sizeX * sizeX, y2 = sizeY * sizeY;
      return mass / 12.0 * Vec3(y2 + h2, x2 + h2, x2 + y2);
    }
    const double r2 = radius() * radius();
    const double side = mass * (3.0 * r2 + h2) / 12.0;
    return Vec3(side, side, 0.5 * mass * r2);
  }

  /// Inertia matrix about the centre of mass, body axes, kg m^2 (the model of
  /// principalInertia()): a cuboid's and a disk's diagonal, principalInertia(); a polygon's
  /// its PlanarShape::inertia() (products of inertia where the body axes are not principal).
  Mat3 inertia() const {
    if (shape == ObjectShape::kPolygon) return planarShape->inertia();
    return Mat3(principalInertia().asDiagonal());
  }

  /// Inertia matrix about the geometric centre (body axes), kg m^2: inertia() shifted by the
  /// parallel axis theorem,
  ///   I_O = I_C + m (|c|^2 1 - c c^T),  c = comOffset.
  Mat3 inertiaAboutGeometricCentre() const {
    const Vec3& c = comOffset;
    return inertia() + mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  }

  /// "sx x sy m cuboid footprint", "disk footprint of radius r m" or "polygon footprint of n
  /// vertices (area a m^2, bounding radius r m)", for messages.
  std::string footprintDescription() const {
    std::ostringstream o;
    if (shape == ObjectShape::kPolygon)
      o << "polygon footprint of " << planarShape->vertexCount() << " vertices (area "
        << planarShape->area() << " m^2, bounding radius " << planarShape->boundingRadius()
        << " m)";
    else if (shape == ObjectShape::kCuboid)
      o << sizeX << " x " << sizeY << " m cuboid footprint";
    else
      o << "disk footprint of radius " << radius() << " m";
    return o.str();
  }

  /// True when world point @p p (x, y) lies inside the footprint of the object centred at
  /// @p center with heading @p yaw (rad), both in the world frame.
  bool footprintContains(const Vec2& center, double yaw, const Vec2& p) const {
    const Vec2 d = p - center;
    const double c = std::cos(yaw), s = std::sin(yaw);
    const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    if (shape == ObjectShape::kPolygon) return planarShape->contains(local);
    if (shape == ObjectShape::kCuboid)
      return std::abs(local.x()) <= 0.5 * sizeX && std::abs(local.y()) <= 0.5 * sizeY;
    return local.norm() <= radius();
  }

  /// Signed distance from world point @p p to the edge of the footprint centred at @p center
  /// with heading @p yaw (m): positive inside (how far in), negative outside (how far out).
  double footprintSignedDistance(const Vec2& center, double yaw, const Vec2& p) const {
    const Vec2 d = p - center;
    const double c = std::cos(yaw), s = std::sin(yaw);
    return footprintSignedDistanceLocal(Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y()));
  }

  /// footprintSignedDistance() of a point given in the body frame (@p local, m).
  double footprintSignedDistanceLocal(const Vec2& local) const {
    if (shape == ObjectShape::kPolygon) return planarShape->signedDistance(local);
    if (shape == ObjectShape::kDisk) return radius() - local.norm();
    const Vec2 q = local.cwiseAbs() - Vec2(0.5 * sizeX, 0.5 * sizeY);  // > 0: beyond that side
    if (q.maxCoeff() <= 0.0) return -q.maxCoeff();
    return -q.cwiseMax(0.0).norm();
  }

  /// The footprint as a PlanarShape, body frame at the geometric centre (its thickness and
  /// mass the spec's): a polygon's own outline, a cuboid as its rectangle (symmetryOrder(): 4
  /// when square, else 2), a disk as a circle. For the geometry of several parts
  /// (geometry/shape_gap.hpp, tasks/multi_part_plan.hpp); allocates.
  /// @throws invalid_argument as validate().
  PlanarShape footprintShape() const {
    validate();
    if (shape == ObjectShape::kPolygon) return *planarShape;
    if (shape == ObjectShape::kDisk) return PlanarShape::circle(radius(), thickness, mass);
    const double hx = 0.5 * sizeX, hy = 0.5 * sizeY;
    Polygon2 v(2, 4);
    v << -hx, hx, hx, -hx,  // x
        -hy, -hy, hy, hy;   // y
    return PlanarShape::polygon(v, thickness, mass, symmetryOrder());
  }

  /// The footprint's outline with centre @p center and heading @p yaw (rad), world frame,
  /// counter-clockwise: a cuboid's four corners, a polygon's vertices, a disk as a regular
  /// @p diskVertices-gon.
  /// @throws invalid_argument for a non-finite pose or fewer than 3 disk vertices.
  std::vector<Vec2> footprintOutline(const Vec2& center, double yaw, int diskVertices = 48) const {
    DELTAARRAY_CHECK(center.allFinite() && std::isfinite(yaw),
                     "ObjectSpec::footprintOutline: expected a finite pose, got ("
                         << center.x() << ", " << center.y() << ", " << yaw << ")");
    DELTAARRAY_CHECK(
        diskVertices >= 3,
        "ObjectSpec::footprintOutline: diskVertices must be >= 3, got " << diskVertices);
    const Eigen::Rotation2Dd R(yaw);
    std::vector<Vec2> out;
    if (shape == ObjectShape::kPolygon) {
      const Polygon2& v = planarShape->vertices();
      for (Eigen::Index k = 0; k < v.cols(); ++k)
        out.push_back(center + R * Vec2(v.col(k)));
      return out;
    }
    if (shape == ObjectShape::kCuboid) {
      for (const Vec2& d : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)})
        out.push_back(center + R * Vec2(0.5 * sizeX * d.x(), 0.5 * sizeY * d.y()));
      return out;
    }
    for (int k = 0; k < diskVertices; ++k) {
      const double a = kTwoPi * k / diskVertices;
      out.push_back(center + radius() * Vec2(std::cos(a), std::sin(a)));
    }
    return out;
  }
};

}  // namespace deltaarray
