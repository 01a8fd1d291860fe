#pragma once
/// @file
/// Part-to-part contact for the Simbody engine (issue 28, several parts at once): the contact
/// forces between flat parts (ObjectSpec: cuboids, disks, extruded polygons) that touch side
/// to side or lie on one another, computed without Simbody types, for a force element to
/// apply.
///
/// **Why libccd.** Simbody 3.7 has no contact tracker for two boxes or two convex polytopes
/// (docs/design.md, "Several parts"). libccd's Minkowski Portal Refinement (MPR; G. Snethen,
/// "XenoCollide: complex collision made simple", Game Programming Gems 7, 2008) gives the
/// depth, normal and a point of two convex shapes from their support functions; MuJoCo
/// collides its convex pairs with the same function (libmujoco loads libccd.so.2).
///
/// **Pipeline**, per evaluate():
/// 1. Broad phase: a pair of parts is tested only when their bounding spheres (about the body
///    origins, radius hypot(footprintCircumradius, thickness / 2)) meet; then a pair of their
///    convex pieces only when the pieces' spheres meet.
/// 2. Narrow phase: ccdMPRPenetration on the two pieces, each an extruded convex polygon
///    (convexPartition() of a polygon part; a cuboid is one box piece) whose support point is
///    the farthest of its 2 n vertices, or a disk's cylinder. Not ccdGJKPenetration: its EPA
///    allocates its polytope on the heap in every call (measured: docs/physics.md).
/// 3. The law: the fingertips' (simbody/contact_law.hpp), f_n = k x^{3/2} (1 + 3/2 c xdot)
///    with the MPR depth x and the rate of approach xdot at the contact point, and the
///    regularized friction against the slip there; equal and opposite on the two parts at one
///    point, so the pair conserves linear and angular momentum.
/// Pairs run in a fixed order (parts a < b, then their pieces in order): the same poses give
/// the same bits.
///
/// **One point per piece pair.** MPR reports one point, a combination of the support points
/// of the portal it stopped on: for two faces pressed flat together (a face-to-face contact)
/// that is a vertex of the overlap, not the centre of the pressure. The yaw torque of such a
/// contact is then wrong by up to the force times half the overlap's length; the measured
/// error and what to do about it: docs/physics.md, "Part-to-part contact (Simbody)".

#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/convex_partition.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/world.hpp"
#include "deltaarray/simbody/contact_law.hpp"

namespace deltaarray::simbody {

/// Where a part is: its body frame (ObjectSpec: origin at the geometric centre, z along the
/// thickness) in the world frame.
struct PartPose {
  Mat3 world_R_body = Mat3::Identity();  ///< rotation of the body frame
  Vec3 origin = Vec3::Zero();            ///< body origin, world frame, m
};

/// How a part moves, world frame.
struct PartVelocity {
  Vec3 linear = Vec3::Zero();   ///< velocity of the body origin, m/s
  Vec3 angular = Vec3::Zero();  ///< angular velocity, rad/s
};

/// One contact between two convex pieces of two parts (PartContacts::evaluate()).
struct PartContact {
  int partA = 0;               ///< the part with the lower index
  int partB = 0;               ///< the other part (> partA)
  int pieceA = 0;              ///< convex piece of partA (PartContacts::pieceCount())
  int pieceB = 0;              ///< convex piece of partB
  double depth = 0.0;          ///< penetration, m (> 0)
  Vec3 normal = Vec3::Zero();  ///< unit, world frame, from partA towards partB
  Vec3 point = Vec3::Zero();   ///< where the force acts, world frame, m
  double normalForce = 0.0;    ///< Hunt-Crossley normal force, N (>= 0)
  Vec3 force = Vec3::Zero();   ///< the force on partA, N, world frame (partB takes -force)
};

/// What PartContacts::evaluate() fills: per part the net contact force and torque, and every
/// contact. Reused across calls, it does not allocate once sized (PartContacts::makeResult()).
struct PartContactResult {
  std::vector<Vec3> forces;   ///< per part, net force on it, N, world frame
  std::vector<Vec3> torques;  ///< per part, net torque about its body origin, N m, world frame
  std::vector<PartContact> contacts;  ///< every contact, in the fixed pair order
  double potentialEnergy = 0.0;       ///< elastic energy of the contacts, J (0.4 k x^{5/2} each)
  double maxPenetration = 0.0;        ///< largest depth, m (0 without contact)
};

/// The contact of N flat parts with one another (the file comment: broad phase, libccd MPR on
/// their convex pieces, the fingertips' Hunt-Crossley law with friction).
///
/// Immutable once built (Pinocchio's model/data split): evaluate() is const, keeps no state
/// and may run on several threads at once, each with its own PartContactResult; after the
/// result is sized (makeResult(), or one call) it allocates nothing.
class PartContacts {
 public:
  /// Piece-pair tolerance of MPR's portal refinement, m: exact for two polytopes (the portal
  /// stops on a face of their Minkowski difference), the depth's error for a disk's curve.
  static constexpr double kMprTolerance = 1e-10;
  /// Refinement steps before MPR reports the portal it has (a disk's curve; polytopes stop in
  /// a few).
  static constexpr unsigned long kMprMaxIterations = 100;
  /// Largest |R^T R - 1| accepted in a pose's rotation.
  static constexpr double kRotationTolerance = 1e-6;

  /// @param parts the parts, in the order of evaluate()'s poses (each validated; at least one).
  /// @param model the part-to-part contact law (validated): stiffness, dissipation, friction.
  /// @throws invalid_argument for no parts, an invalid part or an invalid model.
  PartContacts(std::vector<ObjectSpec> parts, const ContactModel& model)
      : parts_(std::move(parts)), model_(model) {
    DELTAARRAY_CHECK(!parts_.empty(), "PartContacts: expected at least one part, got none");
    model_.validate();
    firstPiece_.push_back(0);
    for (const ObjectSpec& part : parts_) {
      part.validate();
      addPieces(part);
      firstPiece_.push_back(static_cast<int>(pieces_.size()));
      partRadius_.push_back(std::hypot(part.footprintCircumradius(), 0.5 * part.thickness));
    }
    for (int a = 0; a < partCount(); ++a)
      for (int b = a + 1; b < partCount(); ++b)
        capacity_ +=
            static_cast<std::size_t>(pieceCount(a)) * static_cast<std::size_t>(pieceCount(b));
    CCD_INIT(&ccd_);
    ccd_.support1 = &support;
    ccd_.support2 = &support;
    ccd_.center1 = &center;
    ccd_.center2 = &center;
    ccd_.max_iterations = kMprMaxIterations;
    ccd_.mpr_tolerance = kMprTolerance;
  }

  /// Number of parts.
  int partCount() const { return static_cast<int>(parts_.size()); }
  /// The parts, in order.
  const std::vector<ObjectSpec>& parts() const { return parts_; }
  /// The contact law.
  const ContactModel& model() const { return model_; }
  /// Number of convex pieces of part @p part (a cuboid's and a disk's: 1).
  /// @throws invalid_argument for an index out of range.
  int pieceCount(int part) const {
    checkIndex(part, partCount(), "PartContacts::pieceCount", "part");
    return firstPiece_[static_cast<std::size_t>(part) + 1] -
           firstPiece_[static_cast<std::size_t>(part)];
  }
  /// The most contacts one evaluate() can report: a contact per pair of pieces of two parts.
  std::size_t contactCapacity() const { return capacity_; }

  /// A result sized for these parts, its contact list's capacity reserved: evaluate() into it
  /// allocates nothing.
  PartContactResult makeResult() const {
    PartContactResult out;
    out.forces.assign(parts_.size(), Vec3::Zero());
    out.torques.assign(parts_.size(), Vec3::Zero());
    out.contacts.reserve(capacity_);
    return out;
  }

  /// The contacts of the parts at @p poses moving at @p velocities (one each, in the parts'
  /// order), into @p out: per part the net force and the torque about its body origin (world
  /// frame), every contact, the elastic energy and the largest depth. Allocates nothing when
  /// @p out came from makeResult() (or from an earlier call).
  /// @throws invalid_argument naming PartContacts::evaluate for a size other than
  ///   partCount(), a non-finite pose or velocity, or a rotation that is not one (its
  ///   |R^T R - 1| above kRotationTolerance, or a reflection).
  void evaluate(const std::vector<PartPose>& poses, const std::vector<PartVelocity>& velocities,
                PartContactResult& out) const {
    checkInputs(poses, velocities);
    out.forces.resize(parts_.size());
    out.torques.resize(parts_.size());
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      out.forces[i].setZero();
      out.torques[i].setZero();
    }
    out.contacts.clear();
    out.contacts.reserve(capacity_);
    out.potentialEnergy = 0.0;
    out.maxPenetration = 0.0;
    for (int a = 0; a < partCount(); ++a) {
      for (int b = a + 1; b < partCount(); ++b) {
        const PartPose& pa = poses[static_cast<std::size_t>(a)];
        const PartPose& pb = poses[static_cast<std::size_t>(b)];
        const double reach =
            partRadius_[static_cast<std::size_t>(a)] + partRadius_[static_cast<std::size_t>(b)];
        if ((pa.origin - pb.origin).squaredNorm() >= reach * reach) continue;  // broad phase
        for (int i = firstPiece_[static_cast<std::size_t>(a)];
             i < firstPiece_[static_cast<std::size_t>(a) + 1]; ++i)
          for (int j = firstPiece_[static_cast<std::size_t>(b)];
               j < firstPiece_[static_cast<std::size_t>(b) + 1]; ++j)
            collide(a, b, i, j, poses, velocities, out);
      }
    }
  }

 private:
  /// A convex piece of a part in its body frame: a convex polygon (counter-clockwise) or, with
  /// no vertices, a disk of `radius`, extruded from -halfThickness to +halfThickness along z.
  struct Piece {
    Polygon2 vertices;    ///< body frame, m (empty: a disk)
    double radius = 0.0;  ///< a disk's, m
    double halfThickness = 0.0;
    Vec3 centre = Vec3::Zero();  ///< an inside point (the vertices' mean), body frame, m
    double boundRadius = 0.0;    ///< a sphere about centre holding the piece, m
  };

  /// A piece placed in the world, as libccd's support and centre functions see it.
  struct PlacedPiece {
    const Piece* piece;
    const Mat3* world_R_body;
    const Vec3* origin;
  };

  void addPieces(const ObjectSpec& part) {
    const double hz = 0.5 * part.thickness;
    if (part.shape == ObjectShape::kDisk) {
      Piece p;
      p.radius = part.radius();
      p.halfThickness = hz;
      p.boundRadius = std::hypot(p.radius, hz);
      pieces_.push_back(p);
      return;
    }
    std::vector<Polygon2> polygons;
    if (part.shape == ObjectShape::kCuboid) {
      Polygon2 box(2, 4);
      const double x = 0.5 * part.sizeX, y = 0.5 * part.sizeY;
      box << -x, x, x, -x,  //
          -y, -y, y, y;
      polygons.push_back(box);
    } else {
      polygons = convexPartition(*part.planarShape);
    }
    for (Polygon2& polygon : polygons) {
      Piece p;
      p.halfThickness = hz;
      const Vec2 mean = polygon.rowwise().mean();
      p.centre = Vec3(mean.x(), mean.y(), 0.0);
      p.boundRadius = std::hypot((polygon.colwise() - mean).colwise().norm().maxCoeff(), hz);
      p.vertices = std::move(polygon);
      pieces_.push_back(std::move(p));
    }
  }

  void checkInputs(const std::vector<PartPose>& poses,
                   const std::vector<PartVelocity>& velocities) const {
    constexpr const char* kWhere = "PartContacts::evaluate";
    DELTAARRAY_CHECK(poses.size() == parts_.size() && velocities.size() == parts_.size(),
                     kWhere << ": expected one pose and one velocity per part (" << parts_.size()
                            << "), got " << poses.size() << " poses and " << velocities.size()
                            << " velocities");
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const PartPose& p = poses[i];
      const PartVelocity& v = velocities[i];
      DELTAARRAY_CHECK(p.world_R_body.allFinite() && p.origin.allFinite(),
                       kWhere << ": poses[" << i << "] must be finite, got world_R_body =\n"
                              << p.world_R_body << "\nand origin (" << p.origin.transpose()
                              << ") m");
      const double orthogonality =
          (p.world_R_body.transpose() * p.world_R_body - Mat3::Identity()).cwiseAbs().maxCoeff();
      DELTAARRAY_CHECK(
          orthogonality <= kRotationTolerance && p.world_R_body.determinant() > 0.0,
          kWhere << ": poses[" << i << "].world_R_body must be a rotation (|R^T R - 1| <= "
                 << kRotationTolerance << ", det R = 1), got |R^T R - 1| = " << orthogonality
                 << ", det R = " << p.world_R_body.determinant());
      DELTAARRAY_CHECK(v.linear.allFinite() && v.angular.allFinite(),
                       kWhere << ": velocities[" << i << "] must be finite, got linear ("
                              << v.linear.transpose() << ") m/s, angular (" << v.angular.transpose()
                              << ") rad/s");
    }
  }

  /// MPR on pieces @p i (of part @p a) and @p j (of part @p b); a contact, when they
  /// penetrate, into @p out.
  void collide(int a, int b, int i, int j, const std::vector<PartPose>& poses,
               const std::vector<PartVelocity>& velocities, PartContactResult& out) const {
    const std::size_t ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    const Piece& qa = pieces_[static_cast<std::size_t>(i)];
    const Piece& qb = pieces_[static_cast<std::size_t>(j)];
    const PartPose& pa = poses[ua];
    const PartPose& pb = poses[ub];
    const Vec3 ca = pa.origin + pa.world_R_body * qa.centre;
    const Vec3 cb = pb.origin + pb.world_R_body * qb.centre;
    const double reach = qa.boundRadius + qb.boundRadius;
    if ((ca - cb).squaredNorm() >= reach * reach) return;  // broad phase, pieces
    const PlacedPiece placedA{&qa, &pa.world_R_body, &pa.origin};
    const PlacedPiece placedB{&qb, &pb.world_R_body, &pb.origin};
    ccd_real_t depth = 0.0;
    ccd_vec3_t dir, pos;
    // 0: they intersect. libccd's direction is the one to move the second shape along to
    // separate them: from a towards b.
    if (ccdMPRPenetration(&placedA, &placedB, &ccd_, &depth, &dir, &pos) != 0) return;
    if (!(depth > 0.0)) return;  // touching: no force
    PartContact c;
    c.partA = a;
    c.partB = b;
    c.pieceA = i - firstPiece_[ua];
    c.pieceB = j - firstPiece_[ub];
    c.depth = depth;
    c.normal = Vec3(dir.v[0], dir.v[1], dir.v[2]);
    c.point = Vec3(pos.v[0], pos.v[1], pos.v[2]);
    const Vec3 armA = c.point - pa.origin, armB = c.point - pb.origin;
    const PartVelocity& va = velocities[ua];
    const PartVelocity& vb = velocities[ub];
    // a's material point relative to b's: as the fingertips' object relative to the tip, with
    // a in the object's place and the normal from a towards b.
    const Vec3 vRel = (va.linear + va.angular.cross(armA)) - (vb.linear + vb.angular.cross(armB));
    const double xdot = vRel.dot(c.normal);  // > 0: the penetration grows
    const double fe = hertzForce(model_, c.depth);
    c.normalForce = huntCrossleyForce(model_, fe, xdot);
    c.force = -c.normalForce * c.normal;  // b pushes a back
    addFriction(model_, c.normalForce, vRel - xdot * c.normal, c.force);
    out.forces[ua] += c.force;
    out.torques[ua] += armA.cross(c.force);
    out.forces[ub] -= c.force;
    out.torques[ub] -= armB.cross(c.force);
    out.potentialEnergy += 0.4 * fe * c.depth;
    out.maxPenetration = std::max(out.maxPenetration, c.depth);
    out.contacts.push_back(c);
  }

  /// libccd's support function: the point of the placed piece @p obj farthest along @p dir
  /// (world frame) into @p out.
  static void support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
    const PlacedPiece& p = *static_cast<const PlacedPiece*>(obj);
    const Piece& q = *p.piece;
    const Vec3 d = p.world_R_body->transpose() * Vec3(dir->v[0], dir->v[1], dir->v[2]);
    Vec3 local(0.0, 0.0, d.z() >= 0.0 ? q.halfThickness : -q.halfThickness);
    if (q.vertices.cols() == 0) {  // a disk: the rim point along d's x-y part
      const double n = std::hypot(d.x(), d.y());
      if (n > 0.0) local.head<2>() = (q.radius / n) * d.head<2>();
    } else {  // the farthest vertex (the first of ties: deterministic)
      Eigen::Index best = 0;
      double bestDot = q.vertices.col(0).dot(d.head<2>());
      for (Eigen::Index k = 1; k < q.vertices.cols(); ++k) {
        const double dk = q.vertices.col(k).dot(d.head<2>());
        if (dk > bestDot) {
          bestDot = dk;
          best = k;
        }
      }
      local.head<2>() = q.vertices.col(best);
    }
    const Vec3 w = *p.origin + *p.world_R_body * local;
    out->v[0] = w.x();
    out->v[1] = w.y();
    out->v[2] = w.z();
  }

  /// libccd's centre function: an inside point of the placed piece @p obj (world frame).
  static void center(const void* obj, ccd_vec3_t* out) {
    const PlacedPiece& p = *static_cast<const PlacedPiece*>(obj);
    const Vec3 w = *p.origin + *p.world_R_body * p.piece->centre;
    out->v[0] = w.x();
    out->v[1] = w.y();
    out->v[2] = w.z();
  }

  std::vector<ObjectSpec> parts_;
  ContactModel model_;
  std::vector<Piece> pieces_;       // every part's pieces, part by part
  std::vector<int> firstPiece_;     // part k's pieces: [firstPiece_[k], firstPiece_[k + 1])
  std::vector<double> partRadius_;  // bounding sphere about each body origin, m
  std::size_t capacity_ = 0;
  ccd_t ccd_;
};

}  // namespace deltaarray::simbody
