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
/// 3. The point (ContactPoint::kPressureCentre, the default): MPR's own point is a vertex of
///    the overlap when two faces press flat together, so the force is moved to the centre of
///    the pressure over the contact patch: the face of one piece that faces the normal best
///    (the reference face) bounds the other's (the incident face) sideways and from above
///    (Sutherland-Hodgman), and the pressure is taken proportional to the local depth, so two
///    faces pressed flat push at their overlap's centroid and a tilted face nearer its deep end.
/// 4. The law: the fingertips' (simbody/contact_law.hpp), f_n = k x^{3/2} (1 + 3/2 c xdot)
///    with the MPR depth x and the rate of approach xdot at the point, and the regularized
///    friction against the slip there; equal and opposite on the two parts at one point, so
///    each pair conserves linear and angular momentum. Piece pairs of two parts that press
///    along one normal are one face cut by the partition (a part lying across two pieces of
///    another) and share one law by their patches' depth integrals (PartContact::share):
///    otherwise such a part would feel twice the force when it straddles a cut.
/// Pairs run in a fixed order (parts a < b, then their pieces in order): the same poses give
/// the same bits.
///
/// **Measured** (tests/simbody/test_simbody_part_contact.cpp; docs/physics.md, "Part-to-part
/// contact (Simbody)"): with MPR's point, two boxes face to face put the yaw lever off by up
/// to 27 % of the overlap's length (50 %, a corner, when aligned head-on) and the pitch lever
/// by up to half the thickness; with the pressure centre both are exact to rounding.
///
/// **Limits.** The force law is a point law: a face contact's force depends on its depth,
/// not on its area (as the fingertips'). A disk's cap in the clipping is a 24-gon. Several
/// line contacts along one normal (a disk's side on two pieces) each take the whole law.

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
  /// The fraction of the Hunt-Crossley law this piece pair carries, in [0, 1]: 1 unless other
  /// piece pairs of the same two parts press along the same normal (one face contact cut by
  /// the convex partition, a part lying across two pieces of another), which share the law
  /// by the integrals of their depths over their patches (ContactPoint::kPressureCentre; a
  /// patch without area among them gets 0; with kMprPoint every share is 1).
  double share = 1.0;
  double normalForce = 0.0;   ///< Hunt-Crossley normal force, N (>= 0), times share
  Vec3 force = Vec3::Zero();  ///< the force on partA, N, world frame (partB takes -force)
};

/// What PartContacts::evaluate() fills: per part the net contact force and torque, and every
/// contact. Reused across calls, it does not allocate once sized (PartContacts::makeResult()).
struct PartContactResult {
  std::vector<Vec3> forces;   ///< per part, net force on it, N, world frame
  std::vector<Vec3> torques;  ///< per part, net torque about its body origin, N m, world frame
  std::vector<PartContact> contacts;  ///< every contact, in the fixed pair order
  double potentialEnergy = 0.0;  ///< elastic energy of the contacts, J (0.4 share k x^{5/2} each)
  double maxPenetration = 0.0;   ///< largest depth, m (0 without contact)

  /// evaluate()'s working memory for the pressure centres (ContactPoint::kPressureCentre):
  /// the clipping planes and polygons, reserved by makeResult(); no meaning to a caller.
  struct Scratch {
    std::vector<Vec3> planeNormals;
    std::vector<double> planeOffsets;
    std::vector<Vec3> polygon, clipped;
    std::vector<double> weights;  // per contact, the depth's integral over its patch (m^3)
  } scratch;
};

/// Where PartContacts applies the force of a piece pair.
enum class ContactPoint {
  /// The centre of the pressure over the contact patch (the default): the incident face of
  /// one piece clipped to the reference face of the other and to the half-space below it
  /// (Sutherland-Hodgman), the pressure taken proportional to the local depth (a Winkler
  /// foundation), so that two faces pressed flat together push at their overlap's centroid.
  kPressureCentre,
  /// libccd's MPR point: a combination of the support points of the last portal, for two faces
  /// pressed flat anywhere from the overlap's centre to its corner (docs/physics.md measures
  /// the torque it gets wrong).
  kMprPoint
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
  /// Two piece pairs of one pair of parts whose normals agree within this (1 - cos) press on
  /// one face: they share one law (PartContact::share).
  static constexpr double kSameNormalTolerance = 1e-9;
  /// Largest |R^T R - 1| accepted in a pose's rotation.
  static constexpr double kRotationTolerance = 1e-6;
  /// Sides of the regular polygon standing for a disk's cap in a pressure centre's clipping
  /// (circumscribed as a reference face, inscribed as an incident one).
  static constexpr int kDiskCapSides = 24;
  /// A point this close to a clipping plane lies on it, m.
  static constexpr double kClipTolerance = 1e-12;

  /// @param parts the parts, in the order of evaluate()'s poses (each validated; at least one).
  /// @param model the part-to-part contact law (validated): stiffness, dissipation, friction.
  /// @param point where each piece pair's force acts (ContactPoint).
  /// @throws invalid_argument for no parts, an invalid part or an invalid model.
  PartContacts(std::vector<ObjectSpec> parts, const ContactModel& model,
               ContactPoint point = ContactPoint::kPressureCentre)
      : parts_(std::move(parts)), model_(model), point_(point) {
    DELTAARRAY_CHECK(!parts_.empty(), "PartContacts: expected at least one part, got none");
    model_.validate();
    firstPiece_.push_back(0);
    for (const ObjectSpec& part : parts_) {
      part.validate();
      addPieces(part);
      firstPiece_.push_back(static_cast<int>(pieces_.size()));
      partRadius_.push_back(std::hypot(part.footprintCircumradius(), 0.5 * part.thickness));
    }
    for (const Piece& q : pieces_)
      maxSides_ = std::max(maxSides_, std::max(static_cast<std::size_t>(q.vertices.cols()),
                                               static_cast<std::size_t>(kDiskCapSides)));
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
  /// Where each piece pair's force acts.
  ContactPoint contactPoint() const { return point_; }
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
    reserveScratch(out.scratch);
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
    out.scratch.weights.clear();
    reserveScratch(out.scratch);
    out.potentialEnergy = 0.0;
    out.maxPenetration = 0.0;
    for (int a = 0; a < partCount(); ++a) {
      for (int b = a + 1; b < partCount(); ++b) {
        const PartPose& pa = poses[static_cast<std::size_t>(a)];
        const PartPose& pb = poses[static_cast<std::size_t>(b)];
        const double reach =
            partRadius_[static_cast<std::size_t>(a)] + partRadius_[static_cast<std::size_t>(b)];
        if ((pa.origin - pb.origin).squaredNorm() >= reach * reach) continue;  // broad phase
        const std::size_t first = out.contacts.size();
        for (int i = firstPiece_[static_cast<std::size_t>(a)];
             i < firstPiece_[static_cast<std::size_t>(a) + 1]; ++i)
          for (int j = firstPiece_[static_cast<std::size_t>(b)];
               j < firstPiece_[static_cast<std::size_t>(b) + 1]; ++j)
            collide(a, b, i, j, poses, out);
        applyLaw(first, poses, velocities, out);
      }
    }
  }

 private:
  /// A convex piece of a part in its body frame: a convex polygon (counter-clockwise) or, with
  /// no vertices, a disk of `radius`, extruded from -halfThickness to +halfThickness along z.
  struct Piece {
    Polygon2 vertices;    ///< body frame, m (empty: a disk)
    Polygon2 normals;     ///< outward unit normal of the edge from vertex k to k + 1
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
      p.normals.resize(2, polygon.cols());
      for (Eigen::Index k = 0; k < polygon.cols(); ++k) {
        const Vec2 e = polygon.col((k + 1) % polygon.cols()) - polygon.col(k);
        p.normals.col(k) = Vec2(e.y(), -e.x()).normalized();
      }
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
               PartContactResult& out) const {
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
    double weight = 0.0;  // the depth's integral over the patch, m^3 (0: no area known)
    if (point_ == ContactPoint::kPressureCentre)
      weight = pressureCentre(placedA, placedB, c.normal, out.scratch, c.point);
    out.contacts.push_back(c);
    out.scratch.weights.push_back(weight);
  }

  /// The law on the contacts of one pair of parts, out.contacts from @p first on: each piece
  /// pair's share of the face it lies on (PartContact::share), its Hunt-Crossley force with
  /// friction at its point, added to both parts.
  void applyLaw(std::size_t first, const std::vector<PartPose>& poses,
                const std::vector<PartVelocity>& velocities, PartContactResult& out) const {
    const std::size_t end = out.contacts.size();
    const std::vector<double>& w = out.scratch.weights;
    for (std::size_t n = first; n < end; ++n) {
      PartContact& c = out.contacts[n];
      // Piece pairs pressing along one normal are one face contact cut by the partition:
      // they share one law by their pressures' integrals, so that a part lying across two
      // pieces feels the force of one contact, not two.
      double total = 0.0;
      for (std::size_t m = first; m < end; ++m)
        if (out.contacts[m].normal.dot(c.normal) >= 1.0 - kSameNormalTolerance) total += w[m];
      c.share = total > 0.0 ? w[n] / total : 1.0;
      const std::size_t ua = static_cast<std::size_t>(c.partA);
      const std::size_t ub = static_cast<std::size_t>(c.partB);
      const PartPose& pa = poses[ua];
      const PartPose& pb = poses[ub];
      const Vec3 armA = c.point - pa.origin, armB = c.point - pb.origin;
      const PartVelocity& va = velocities[ua];
      const PartVelocity& vb = velocities[ub];
      // a's material point relative to b's: as the fingertips' object relative to the tip, with
      // a in the object's place and the normal from a towards b.
      const Vec3 vRel = (va.linear + va.angular.cross(armA)) - (vb.linear + vb.angular.cross(armB));
      const double xdot = vRel.dot(c.normal);  // > 0: the penetration grows
      const double fe = c.share * hertzForce(model_, c.depth);
      c.normalForce = huntCrossleyForce(model_, fe, xdot);
      c.force = -c.normalForce * c.normal;  // b pushes a back
      addFriction(model_, c.normalForce, vRel - xdot * c.normal, c.force);
      out.forces[ua] += c.force;
      out.torques[ua] += armA.cross(c.force);
      out.forces[ub] -= c.force;
      out.torques[ub] -= armB.cross(c.force);
      out.potentialEnergy += 0.4 * fe * c.depth;
      out.maxPenetration = std::max(out.maxPenetration, c.depth);
    }
  }

  /// A face of a piece: its top (body +z), its bottom, side k of a polygon (the edge from
  /// vertex k to k + 1), or a disk's curved side.
  enum class FaceKind { kTop, kBottom, kSide, kCurvedSide };
  struct Face {
    FaceKind kind = FaceKind::kTop;
    int side = 0;        // kSide: the edge
    double score = 0.0;  // how well its outward normal follows the direction asked for
  };

  void reserveScratch(PartContactResult::Scratch& s) const {
    s.planeNormals.reserve(maxSides_);
    s.planeOffsets.reserve(maxSides_);
    s.polygon.reserve(2 * maxSides_ + 4);
    s.clipped.reserve(2 * maxSides_ + 4);
    s.weights.reserve(capacity_);
  }

  /// The face of placed piece @p p whose outward normal follows the world direction @p dir
  /// best (the first of ties, in the order top, bottom, sides).
  static Face bestFace(const PlacedPiece& p, const Vec3& dir) {
    const Piece& q = *p.piece;
    const Vec3 d = p.world_R_body->transpose() * dir;
    Face best{FaceKind::kTop, 0, d.z()};
    if (-d.z() > best.score) best = Face{FaceKind::kBottom, 0, -d.z()};
    if (q.vertices.cols() == 0) {
      const double s = d.head<2>().norm();
      if (s > best.score) best = Face{FaceKind::kCurvedSide, 0, s};
      return best;
    }
    for (Eigen::Index k = 0; k < q.normals.cols(); ++k) {
      const double s = q.normals.col(k).dot(d.head<2>());
      if (s > best.score) best = Face{FaceKind::kSide, static_cast<int>(k), s};
    }
    return best;
  }

  /// Body point (@p xy, @p z) of placed piece @p p in the world frame.
  static Vec3 toWorld(const PlacedPiece& p, const Vec2& xy, double z) {
    return *p.origin + *p.world_R_body * Vec3(xy.x(), xy.y(), z);
  }

  /// The unit radial direction, body frame, of world direction @p dir's part across the axis
  /// of placed piece @p p (x when @p dir runs along the axis).
  static Vec2 radial(const PlacedPiece& p, const Vec3& dir) {
    const Vec2 d = (p.world_R_body->transpose() * dir).head<2>();
    const double n = d.norm();
    return n > 0.0 ? Vec2(d / n) : Vec2(1.0, 0.0);
  }

  /// Vertex @p k of the regular kDiskCapSides-gon of radius @p r, body x-y.
  static Vec2 capVertex(double r, int k) {
    const double a = kTwoPi * k / kDiskCapSides;
    return Vec2(r * std::cos(a), r * std::sin(a));
  }

  /// The reference face @p f of placed piece @p p as the half-spaces n . x <= offset that bound
  /// it sideways (the planes through its edges, square to it) into @p s, and its own plane
  /// (outward normal @p normal through @p point); @p dir is the contact direction it faces.
  static void referencePlanes(const PlacedPiece& p, const Face& f, const Vec3& dir,
                              PartContactResult::Scratch& s, Vec3& normal, Vec3& point) {
    const Piece& q = *p.piece;
    const Mat3& R = *p.world_R_body;
    const Vec3 axis = R.col(2);
    const double h = q.halfThickness;
    s.planeNormals.clear();
    s.planeOffsets.clear();
    const auto addPlane = [&](const Vec3& n, const Vec3& through) {
      s.planeNormals.push_back(n);
      s.planeOffsets.push_back(n.dot(through));
    };
    if (f.kind == FaceKind::kTop || f.kind == FaceKind::kBottom) {
      const double z = f.kind == FaceKind::kTop ? h : -h;
      normal = f.kind == FaceKind::kTop ? axis : Vec3(-axis);
      point = toWorld(p, q.centre.head<2>(), z);
      if (q.vertices.cols() == 0) {  // the cap as a circumscribed polygon: its side planes
        for (int k = 0; k < kDiskCapSides; ++k) {
          const Vec2 u = capVertex(1.0, k);
          addPlane(R * Vec3(u.x(), u.y(), 0.0), toWorld(p, q.radius * u, 0.0));
        }
      } else {
        for (Eigen::Index k = 0; k < q.vertices.cols(); ++k)
          addPlane(R * Vec3(q.normals(0, k), q.normals(1, k), 0.0),
                   toWorld(p, q.vertices.col(k), 0.0));
      }
      return;
    }
    // A side: bounded by the top and bottom planes, and a polygon's side by its end edges.
    addPlane(axis, toWorld(p, Vec2::Zero(), h));
    addPlane(-axis, toWorld(p, Vec2::Zero(), -h));
    if (f.kind == FaceKind::kCurvedSide) {
      const Vec2 u = radial(p, dir);
      normal = R * Vec3(u.x(), u.y(), 0.0);
      point = toWorld(p, q.radius * u, 0.0);
      return;
    }
    const Eigen::Index k = f.side, k1 = (k + 1) % q.vertices.cols();
    const Vec2 m = q.normals.col(k);
    normal = R * Vec3(m.x(), m.y(), 0.0);
    point = toWorld(p, q.vertices.col(k), 0.0);
    const Vec3 along = R * Vec3(-m.y(), m.x(), 0.0);  // from vertex k towards k + 1
    addPlane(-along, point);
    addPlane(along, toWorld(p, q.vertices.col(k1), 0.0));
  }

  /// The incident face @p f of placed piece @p p as a polygon (world frame, in order) into
  /// @p out: a cap's vertices (a disk's as an inscribed polygon), a side's rectangle, a disk's
  /// side as its segment facing @p dir.
  static void incidentPolygon(const PlacedPiece& p, const Face& f, const Vec3& dir,
                              std::vector<Vec3>& out) {
    const Piece& q = *p.piece;
    const double h = q.halfThickness;
    out.clear();
    if (f.kind == FaceKind::kTop || f.kind == FaceKind::kBottom) {
      const double z = f.kind == FaceKind::kTop ? h : -h;
      if (q.vertices.cols() == 0) {
        for (int k = 0; k < kDiskCapSides; ++k)
          out.push_back(toWorld(p, capVertex(q.radius, k), z));
      } else {
        for (Eigen::Index k = 0; k < q.vertices.cols(); ++k)
          out.push_back(toWorld(p, q.vertices.col(k), z));
      }
      return;
    }
    if (f.kind == FaceKind::kCurvedSide) {
      const Vec2 rim = q.radius * radial(p, dir);
      out.push_back(toWorld(p, rim, -h));
      out.push_back(toWorld(p, rim, h));
      return;
    }
    const Vec2 v0 = q.vertices.col(f.side);
    const Vec2 v1 = q.vertices.col((f.side + 1) % q.vertices.cols());
    out.push_back(toWorld(p, v0, -h));
    out.push_back(toWorld(p, v1, -h));
    out.push_back(toWorld(p, v1, h));
    out.push_back(toWorld(p, v0, h));
  }

  /// Sutherland-Hodgman: the part of polygon @p in (in order) with n . x <= offset, into
  /// @p out. A vertex within kClipTolerance of the plane counts as on it (inside, and no
  /// crossing next to it): a face whose edge lies in a clipping plane (two boxes aligned
  /// edge to edge) has its vertices there only up to rounding, and signs drawn from that
  /// noise could add crossings a convex polygon does not have.
  static void clipPolygon(const std::vector<Vec3>& in, const Vec3& n, double offset,
                          std::vector<Vec3>& out) {
    out.clear();
    const std::size_t m = in.size();
    const auto distance = [&](const Vec3& x) {
      const double d = n.dot(x) - offset;
      return std::abs(d) <= kClipTolerance ? 0.0 : d;
    };
    for (std::size_t k = 0; k < m; ++k) {
      const Vec3& a = in[k];
      const Vec3& b = in[(k + 1) % m];
      const double da = distance(a), db = distance(b);
      if (da <= 0.0) out.push_back(a);
      if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))
        out.push_back(a + (da / (da - db)) * (b - a));
      if (m == 2) break;  // a segment: one pass over its one edge
    }
    if (m == 2 && out.size() == 1 && distance(in[1]) <= 0.0) out.push_back(in[1]);
    DELTAARRAY_ASSERT(out.size() <= m + 1);  // convex in, convex out: within the reserve
  }

  /// Replaces @p point by the centre of the pressure between placed pieces @p a and @p b in
  /// contact along @p normal (a -> b), and returns the depth's integral over the contact
  /// patch (m^3; 0 for a patch without area, a line or a point); leaves @p point (MPR's) when
  /// the patch has no extent.
  double pressureCentre(const PlacedPiece& a, const PlacedPiece& b, const Vec3& normal,
                        PartContactResult::Scratch& s, Vec3& point) const {
    // The reference face is the better aligned of a's face along the normal and b's against
    // it; a disk's side is no face to clip against sideways, so it is the reference only when
    // both pieces offer one.
    const Face fa = bestFace(a, normal), fb = bestFace(b, -normal);
    const bool aCurved = fa.kind == FaceKind::kCurvedSide,
               bCurved = fb.kind == FaceKind::kCurvedSide;
    const bool aRefers = aCurved == bCurved ? fa.score >= fb.score : bCurved;
    const PlacedPiece& ref = aRefers ? a : b;
    const PlacedPiece& inc = aRefers ? b : a;
    const Vec3 towardsInc = aRefers ? normal : Vec3(-normal);
    Vec3 refNormal, refPoint;
    referencePlanes(ref, aRefers ? fa : fb, towardsInc, s, refNormal, refPoint);
    incidentPolygon(inc, aRefers ? fb : fa, -towardsInc, s.polygon);
    for (std::size_t k = 0; k < s.planeNormals.size() && !s.polygon.empty(); ++k) {
      clipPolygon(s.polygon, s.planeNormals[k], s.planeOffsets[k], s.clipped);
      s.polygon.swap(s.clipped);
    }
    clipPolygon(s.polygon, refNormal, refNormal.dot(refPoint), s.clipped);  // below the face
    const std::vector<Vec3>& patch = s.clipped;
    if (patch.empty()) return 0.0;
    // Pressure d(x) = (refPoint - x) . refNormal, linear over the patch: its centre
    // int x d dA / int d dA by triangles of a fan, each int f g dA = A / 12 (sum f_i g_i +
    // sum f_i sum g_i) for linear f and g; a patch without area (a disk's segment, an edge)
    // by the same integrals along its outline.
    Vec3 moment = Vec3::Zero();
    double weight = 0.0;
    const auto depth = [&](const Vec3& x) { return std::max(0.0, (refPoint - x).dot(refNormal)); };
    const double d0 = depth(patch[0]);
    for (std::size_t k = 1; k + 1 < patch.size(); ++k) {
      const Vec3& x1 = patch[k];
      const Vec3& x2 = patch[k + 1];
      const double area = 0.5 * (x1 - patch[0]).cross(x2 - patch[0]).norm();
      const double d1 = depth(x1), d2 = depth(x2);
      const double sumD = d0 + d1 + d2;
      weight += area * sumD / 3.0;
      moment += (area / 12.0) * (d0 * patch[0] + d1 * x1 + d2 * x2 + sumD * (patch[0] + x1 + x2));
    }
    // A sliver (area below 1e-9 of its perimeter squared, at its deepest) has no area to
    // speak of: its outline's integral instead.
    double perimeter = 0.0, deepest = 0.0;
    for (std::size_t k = 0; k < patch.size(); ++k) {
      perimeter += (patch[(k + 1) % patch.size()] - patch[k]).norm();
      deepest = std::max(deepest, depth(patch[k]));
    }
    const double areaWeight = weight;
    if (!(weight > 1e-9 * perimeter * perimeter * deepest)) {
      moment.setZero();
      weight = 0.0;
      for (std::size_t k = 0; k < patch.size(); ++k) {  // int over each edge of the outline
        const Vec3& x0 = patch[k];
        const Vec3& x1 = patch[(k + 1) % patch.size()];
        const double len = (x1 - x0).norm(), e0 = depth(x0), e1 = depth(x1);
        weight += 0.5 * len * (e0 + e1);
        moment += (len / 6.0) * ((2.0 * e0 + e1) * x0 + (e0 + 2.0 * e1) * x1);
      }
      if (!(weight > 0.0)) return 0.0;
    }
    const Vec3 centre = moment / weight;
    // Halfway between the two surfaces there, as MPR's point is.
    point = centre + 0.5 * depth(centre) * refNormal;
    return areaWeight > 0.0 ? areaWeight : 0.0;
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
  ContactPoint point_;
  std::size_t capacity_ = 0;
  std::size_t maxSides_ = 0;  // the most vertices of a piece's face, a disk cap's included
  ccd_t ccd_;
};

}  // namespace deltaarray::simbody
