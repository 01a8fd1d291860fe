// Part-to-part contact (deltaarray/simbody/part_contact.hpp, issue 28): libccd's MPR on the
// parts' convex pieces and the fingertips' Hunt-Crossley law, checked against the geometry
// (shapeGap, known depths) and the mechanics (momentum, k x^{3/2}, friction against the slip).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <deltaarray/core/pose.hpp>
#include <deltaarray/core/random.hpp>
#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/geometry/convex_partition.hpp>
#include <deltaarray/geometry/shape_gap.hpp>
#include <deltaarray/simbody/part_contact.hpp>

// One namespace for the whole file, as in the unity-built test_simbody.
namespace simbody_part_contact_test {

using namespace deltaarray;
using simbody::PartContact;
using simbody::PartContactResult;
using simbody::PartContacts;
using simbody::PartPose;
using simbody::PartVelocity;

constexpr double kSide = 0.1;        // box side, m
constexpr double kThickness = 0.01;  // m

ObjectSpec box(double side = kSide) {
  return ObjectSpec::cuboid(side, side, kThickness, 0.1);
}

// A level pose: at (x, y) turned by yaw about z.
PartPose levelPose(double x, double y, double yaw = 0.0) {
  PartPose p;
  p.world_R_body = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  p.origin = Vec3(x, y, 0.0);
  return p;
}

PartContactResult evaluateAtRest(const PartContacts& contacts, const std::vector<PartPose>& poses) {
  PartContactResult out = contacts.makeResult();
  contacts.evaluate(poses, std::vector<PartVelocity>(poses.size()), out);
  return out;
}

// The sum of the forces and of the torques about the world origin: zero when every contact
// pushes its two parts equally and oppositely at one point.
void expectMomentumConserved(const std::vector<PartPose>& poses, const PartContactResult& r,
                             double scaleN) {
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    force += r.forces[i];
    torque += r.torques[i] + poses[i].origin.cross(r.forces[i]);
  }
  EXPECT_LT(force.norm(), 1e-12 * scaleN);
  EXPECT_LT(torque.norm(), 1e-12 * scaleN * kSide);
}

TEST(PartContacts, BoxesSideBySideMeetInOneContactOfTheOverlapDepth) {
  const double d = 0.4e-3;
  const PartContacts contacts({box(), box()}, ContactModel{});
  const std::vector<PartPose> poses{levelPose(0.0, 0.0), levelPose(kSide - d, 0.01)};
  const PartContactResult r = evaluateAtRest(contacts, poses);
  ASSERT_EQ(r.contacts.size(), 1u);
  const PartContact& c = r.contacts[0];
  EXPECT_EQ(c.partA, 0);
  EXPECT_EQ(c.partB, 1);
  EXPECT_NEAR(c.depth, d, 1e-9 * d);
  EXPECT_LT((c.normal - Vec3::UnitX()).norm(), 1e-9);  // from a towards b
  // Inside the overlap slab, between the two faces.
  EXPECT_GE(c.point.x(), 0.5 * kSide - d - 1e-12);
  EXPECT_LE(c.point.x(), 0.5 * kSide + 1e-12);
  EXPECT_LE(std::abs(c.point.z()), 0.5 * kThickness + 1e-12);
  const double k = ContactModel{}.stiffness;
  EXPECT_NEAR(c.normalForce, k * std::pow(d, 1.5), 1e-9 * c.normalForce);
  EXPECT_LT((r.forces[0] + c.normalForce * Vec3::UnitX()).norm(), 1e-9 * c.normalForce);
  EXPECT_LT((r.forces[0] + r.forces[1]).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(r.maxPenetration, c.depth);
  EXPECT_NEAR(r.potentialEnergy, 0.4 * k * std::pow(d, 2.5), 1e-9 * r.potentialEnergy);
  expectMomentumConserved(poses, r, c.normalForce);
}

TEST(PartContacts, TurnedPairFindsTheTurnedNormal) {
  // Both boxes turned by 30 degrees, b along a's turned x axis: the same contact, turned.
  const double d = 0.25e-3, yaw = kPi / 6.0;
  const Vec3 ex = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Vec3::UnitX();
  const Vec3 ey = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Vec3::UnitY();
  const Vec3 at = (kSide - d) * ex - 0.02 * ey;
  const PartContacts contacts({box(), box()}, ContactModel{});
  const std::vector<PartPose> poses{levelPose(0.0, 0.0, yaw), levelPose(at.x(), at.y(), yaw)};
  const PartContactResult r = evaluateAtRest(contacts, poses);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_NEAR(r.contacts[0].depth, d, 1e-9 * d);
  EXPECT_LT((r.contacts[0].normal - ex).norm(), 1e-9);
  const double along = r.contacts[0].point.dot(ex);
  EXPECT_GE(along, 0.5 * kSide - d - 1e-12);
  EXPECT_LE(along, 0.5 * kSide + 1e-12);
  expectMomentumConserved(poses, r, r.contacts[0].normalForce);
}

TEST(PartContacts, NotchOfACrossHoldsABoxWithoutContactAndItsArmMeetsIt) {
  // A 20 mm box in the notch between the cross's +x and +y arms: inside the cross's convex
  // hull (which a convex collider of the whole outline would take), clear of both arms.
  const PlanarShape cross = benchmarkShape("cross");
  const double halfArm = cross.vertices()(1, 1);  // the +x arm's top edge, y (m)
  const double u = 2.0 * halfArm;                 // the notch's middle, x and y (m)
  const PartContacts contacts({ObjectSpec::shaped(cross), box(0.02)}, ContactModel{});
  const PartContactResult clear = evaluateAtRest(contacts, {levelPose(0, 0), levelPose(u, u)});
  EXPECT_TRUE(clear.contacts.empty());
  // Lowered onto the +x arm's top edge by d: one contact, on the piece holding that arm.
  const double d = 0.3e-3;
  const PartContactResult r =
      evaluateAtRest(contacts, {levelPose(0, 0), levelPose(u, halfArm + 0.01 - d)});
  ASSERT_EQ(r.contacts.size(), 1u);
  const PartContact& c = r.contacts[0];
  EXPECT_NEAR(c.depth, d, 1e-9 * d);
  EXPECT_LT((c.normal - Vec3::UnitY()).norm(), 1e-9);
  const std::vector<Polygon2> pieces = convexPartition(cross);
  ASSERT_EQ(static_cast<int>(pieces.size()), contacts.pieceCount(0));
  ASSERT_LT(c.pieceA, contacts.pieceCount(0));
  const Polygon2& piece = pieces[static_cast<std::size_t>(c.pieceA)];
  // The piece holds the arm's edge under the box: x from u - 10 mm to u + 10 mm at halfArm.
  for (const double x : {u - 0.01, u + 0.01}) {
    const Vec2 q(x, halfArm - 1e-6);
    bool inside = true;  // left of every edge (counter-clockwise)
    for (Eigen::Index k = 0; k < piece.cols(); ++k) {
      const Vec2 edge = piece.col((k + 1) % piece.cols()) - piece.col(k);
      const Vec2 toQ = q - piece.col(k);
      inside = inside && edge.x() * toQ.y() - edge.y() * toQ.x() >= 0.0;
    }
    EXPECT_TRUE(inside) << "piece " << c.pieceA << " does not hold (" << x << ", " << halfArm
                        << ")";
  }
}

TEST(PartContacts, SeparatedPartsHaveNoContact) {
  const PlanarShape star = benchmarkShape("star");
  const PartContacts contacts({ObjectSpec::shaped(star), box(), ObjectSpec::disk(0.03, 0.01, 0.1)},
                              ContactModel{});
  const std::vector<PartPose> poses{levelPose(0, 0, 0.3), levelPose(0.16, 0.0, 0.2),
                                    levelPose(0.0, -0.135, 0.0)};
  Polygon2 square(2, 4);
  square << -0.5, 0.5, 0.5, -0.5,  //
      -0.5, -0.5, 0.5, 0.5;
  const PlanarShape boxShape = PlanarShape::polygon(kSide * square, kThickness, 0.1);
  EXPECT_GT(shapeGap(star, Pose2(0, 0, 0.3), boxShape, Pose2(0.16, 0.0, 0.2)).distance, 0.0);
  const PartContactResult r = evaluateAtRest(contacts, poses);
  EXPECT_TRUE(r.contacts.empty());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.forces[static_cast<std::size_t>(i)], Vec3::Zero());
    EXPECT_EQ(r.torques[static_cast<std::size_t>(i)], Vec3::Zero());
  }
  EXPECT_EQ(r.potentialEnergy, 0.0);
}

TEST(PartContacts, RandomPlacementsTouchExactlyWhenTheirOutlinesOverlap) {
  // Level parts at one height overlap in space exactly when their outlines do: contact must
  // exist iff shapeGap says they overlap, except where a nudge of 1 um changes its answer.
  const std::vector<std::string> names{"cross", "star", "block", "semicircle", "disc", "triangle"};
  Rng rng(20261225);
  int overlapping = 0, apart = 0;
  for (std::size_t ia = 0; ia < names.size(); ++ia) {
    for (std::size_t ib = ia; ib < names.size(); ++ib) {
      const PlanarShape sa = benchmarkShape(names[ia]), sb = benchmarkShape(names[ib]);
      const PartContacts contacts({ObjectSpec::shaped(sa), ObjectSpec::shaped(sb)}, ContactModel{});
      PartContactResult out = contacts.makeResult();
      const double reach = sa.boundingRadius() + sb.boundingRadius();
      for (int trial = 0; trial < 40; ++trial) {
        const Pose2 a(0.0, 0.0, rng.uniform(-kPi, kPi));
        const Pose2 b(rng.uniform(-reach, reach), rng.uniform(-reach, reach),
                      rng.uniform(-kPi, kPi));
        const bool overlap = shapeGap(sa, a, sb, b).overlap;
        bool nearBand = false;
        for (const Vec2& nudge : {Vec2(1e-6, 0), Vec2(-1e-6, 0), Vec2(0, 1e-6), Vec2(0, -1e-6)})
          nearBand = nearBand ||
                     shapeGap(sa, a, sb, Pose2(b.position() + nudge, b.yaw)).overlap != overlap;
        if (nearBand) continue;
        contacts.evaluate({levelPose(a.x, a.y, a.yaw), levelPose(b.x, b.y, b.yaw)},
                          std::vector<PartVelocity>(2), out);
        EXPECT_EQ(!out.contacts.empty(), overlap)
            << names[ia] << " at (0, 0, " << a.yaw << ") and " << names[ib] << " at (" << b.x
            << ", " << b.y << ", " << b.yaw << ")";
        // Each force acts within both outlines' bounding circles, give or take the depth (a
        // pressure centre gone astray would not).
        for (const PartContact& c : out.contacts) {
          EXPECT_LE(c.point.head<2>().norm(), sa.boundingRadius() + c.depth);
          EXPECT_LE((c.point.head<2>() - b.position()).norm(), sb.boundingRadius() + c.depth);
        }
        (overlap ? overlapping : apart) += 1;
      }
    }
  }
  // Both answers drawn often enough to mean something.
  EXPECT_GT(overlapping, 150);
  EXPECT_GT(apart, 150);
}

TEST(PartContacts, ForcesAreEqualAndOppositeAndConserveAngularMomentum) {
  // Four parts pressed together, moving and turning: every contact is an action-reaction pair.
  const PartContacts contacts(
      {box(), ObjectSpec::shaped(benchmarkShape("cross")), ObjectSpec::disk(0.04, 0.01, 0.1),
       ObjectSpec::shaped(benchmarkShape("triangle"))},
      ContactModel{});
  const std::vector<PartPose> poses{levelPose(0.0, 0.0, 0.1), levelPose(0.118, 0.01, 0.05),
                                    levelPose(0.0, -0.088, 0.0), levelPose(0.13, -0.11, 0.4)};
  std::vector<PartVelocity> velocities(4);
  Rng rng(7);
  for (PartVelocity& v : velocities) {
    v.linear = Vec3(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0.0);
    v.angular = Vec3(0.0, 0.0, rng.uniform(-1.0, 1.0));
  }
  PartContactResult r = contacts.makeResult();
  contacts.evaluate(poses, velocities, r);
  ASSERT_GE(r.contacts.size(), 3u) << "the scene lost its contacts";
  double total = 0.0;
  for (const PartContact& c : r.contacts) {
    EXPECT_LT(c.partA, c.partB);
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-12);
    total += c.normalForce;
  }
  expectMomentumConserved(poses, r, total);
  // The same bits from the same input: a fixed pair order, no state kept.
  PartContactResult again = contacts.makeResult();
  contacts.evaluate(poses, velocities, again);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(again.forces[i], r.forces[i]);
    EXPECT_EQ(again.torques[i], r.torques[i]);
  }
}

TEST(PartContacts, ForceAtRestFollowsTheHertzLawAndOneNewtonSitsAtAThirdOfAMillimetre) {
  const ContactModel model;  // k = 2e5 N / m^1.5
  const PartContacts contacts({box(), box()}, model);
  for (const double d : {0.05e-3, 0.1e-3, 0.2e-3, 0.4e-3, 0.8e-3}) {
    const PartContactResult r =
        evaluateAtRest(contacts, {levelPose(0, 0), levelPose(kSide - d, 0.003)});
    ASSERT_EQ(r.contacts.size(), 1u) << d;
    EXPECT_NEAR(r.contacts[0].normalForce, model.stiffness * std::pow(d, 1.5),
                1e-8 * r.contacts[0].normalForce)
        << d;
  }
  // 1 N at rest: depth (1 / k)^{2/3} = 0.292 mm, inside issue 28's 0.5 mm.
  const double d1 = std::pow(1.0 / model.stiffness, 2.0 / 3.0);
  EXPECT_NEAR(d1, 0.292e-3, 0.001e-3);
  const PartContactResult r =
      evaluateAtRest(contacts, {levelPose(0, 0), levelPose(kSide - d1, 0.0)});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_NEAR(r.contacts[0].normalForce, 1.0, 1e-9);
}

TEST(PartContacts, FrictionOpposesTheSlipAndDampingTheApproach) {
  ContactModel model;
  model.staticFriction = model.dynamicFriction = 0.4;
  const PartContacts contacts({box(), box()}, model);
  const double d = 0.3e-3;
  const std::vector<PartPose> poses{levelPose(0, 0), levelPose(kSide - d, 0.0)};
  const double fn0 = model.stiffness * std::pow(d, 1.5);
  // b slides along +y (well past the transition velocity): a's point slips along -y relative
  // to b, so friction pushes a along +y (and b along -y) with mu f_n.
  std::vector<PartVelocity> v(2);
  v[1].linear = Vec3(0.0, 0.2, 0.0);
  PartContactResult r = contacts.makeResult();
  contacts.evaluate(poses, v, r);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_NEAR(r.contacts[0].normalForce, fn0, 1e-9 * fn0);
  EXPECT_NEAR(r.forces[0].y(), 0.4 * fn0, 1e-9 * fn0);
  EXPECT_NEAR(r.forces[1].y(), -0.4 * fn0, 1e-9 * fn0);
  // Spun instead: a turning counter-clockwise drags its +x face along +y, so friction on a
  // points along -y and its torque about z opposes the spin.
  v[1].linear.setZero();
  v[0].angular = Vec3(0.0, 0.0, 5.0);
  contacts.evaluate(poses, v, r);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_LT(r.forces[0].y(), 0.0);
  EXPECT_LT(r.torques[0].z(), 0.0);
  // b approaching at 0.1 m/s: f_n = k x^{3/2} (1 + 3/2 c xdot).
  v[0].angular.setZero();
  v[1].linear = Vec3(-0.1, 0.0, 0.0);
  contacts.evaluate(poses, v, r);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_NEAR(r.contacts[0].normalForce, fn0 * (1.0 + 1.5 * model.dissipation * 0.1), 1e-9 * fn0);
}

TEST(PartContacts, DisksMeetAtTheirCentresDistanceShortfall) {
  const PartContacts contacts(
      {ObjectSpec::disk(0.05, 0.01, 0.1), ObjectSpec::disk(0.03, 0.01, 0.1)}, ContactModel{});
  const double d = 0.5e-3, angle = 0.7;
  const Vec3 dir(std::cos(angle), std::sin(angle), 0.0);
  const Vec3 at = (0.08 - d) * dir;
  const PartContactResult r =
      evaluateAtRest(contacts, {levelPose(0, 0), levelPose(at.x(), at.y(), 1.0)});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_NEAR(r.contacts[0].depth, d, 1e-9 * d);
  EXPECT_LT((r.contacts[0].normal - dir).norm(), 1e-6);
  // On the line of centres (a disk pushes through its centre: no torque about z).
  EXPECT_LT(std::abs(r.contacts[0].point.head<2>().dot(Vec2(-dir.y(), dir.x()))), 1e-6);
  EXPECT_LT(std::abs(r.torques[0].z()), 1e-9 * r.contacts[0].normalForce);
}

// Two boxes face to face, b (side sb) offset sideways by `offset`: the yaw lever of the force
// on a (torque about z over the normal force) against the overlap face's centre, and the
// pitch lever against the mid-plane z = 0 (m; the yaw one as a fraction of the overlap's length).
struct FaceLeverError {
  double yaw = 0.0;
  double pitch = 0.0;  // m
};
FaceLeverError faceLeverError(const PartContacts& contacts, double sb, double offset) {
  const double d = 0.3e-3;
  const PartContactResult r =
      evaluateAtRest(contacts, {levelPose(0, 0), levelPose(0.5 * (kSide + sb) - d, offset)});
  EXPECT_EQ(r.contacts.size(), 1u);
  if (r.contacts.size() != 1) return {};
  const double lo = std::max(-0.5 * kSide, offset - 0.5 * sb);
  const double hi = std::min(0.5 * kSide, offset + 0.5 * sb);
  const double fn = r.contacts[0].normalForce;  // on a along -x: torque z = r_y fn
  FaceLeverError e;
  e.yaw = (r.torques[0].z() / fn - 0.5 * (lo + hi)) / (hi - lo);
  e.pitch = r.torques[0].y() / fn;
  return e;
}

TEST(PartContacts, FaceToFaceContactPushesAtTheOverlapCentre) {
  // The pressure of two faces pressed flat together is uniform over their overlap: its centre
  // is the overlap's, for every offset and size (aligned head-on, half the side, nearly off).
  for (const double sb : {0.1, 0.05, 0.03}) {
    const PartContacts contacts({box(), box(sb)}, ContactModel{});
    for (const double offset : {0.0, 0.5 * sb, -0.013, 0.031, 0.5 * (kSide + sb) - 0.004}) {
      const FaceLeverError e = faceLeverError(contacts, sb, offset);
      EXPECT_NEAR(e.yaw, 0.0, 1e-9) << "sb " << sb << ", offset " << offset;
      EXPECT_NEAR(e.pitch, 0.0, 1e-12) << "sb " << sb << ", offset " << offset;
    }
  }
  // Aligned head-on and turned: the faces' edges lie in each other's clipping planes up to
  // rounding.
  const PartContacts equal({box(), box()}, ContactModel{});
  for (const double yaw : {0.1, 0.7, 1.3, 2.9}) {
    const Mat3 R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    std::vector<PartPose> poses{levelPose(0, 0, yaw), levelPose(0, 0, yaw)};
    poses[1].origin = R * Vec3(kSide - 0.3e-3, 0.0, 0.0);
    const PartContactResult r = evaluateAtRest(equal, poses);
    ASSERT_EQ(r.contacts.size(), 1u) << yaw;
    EXPECT_LT(r.torques[0].norm(), 1e-9 * r.contacts[0].normalForce * kSide) << yaw;
  }
  // What MPR's one point gets wrong (docs/physics.md): reported, not asserted.
  double worstYaw = 0.0, worstPitch = 0.0, aligned = 0.0;
  for (const double sb : {0.1, 0.05, 0.03}) {
    const PartContacts mpr({box(), box(sb)}, ContactModel{}, simbody::ContactPoint::kMprPoint);
    for (double offset = -0.5 * (kSide + sb) + 0.002; offset < 0.5 * (kSide + sb) - 0.002;
         offset += 0.001) {
      const FaceLeverError e = faceLeverError(mpr, sb, offset);
      worstYaw = std::max(worstYaw, std::abs(e.yaw));
      worstPitch = std::max(worstPitch, std::abs(e.pitch));
    }
    aligned = std::max(aligned, std::abs(faceLeverError(mpr, sb, 0.0).yaw));
  }
  std::printf(
      "[ info ] MPR's point, face to face: yaw lever off by up to %.0f %% of the overlap "
      "(%.0f %% aligned head-on), pitch lever by up to %.2f mm (thickness %.0f mm)\n",
      100 * worstYaw, 100 * aligned, 1e3 * worstPitch, 1e3 * kThickness);
}

TEST(PartContacts, TiltedFacePushesAtItsDepthWeightedCentre) {
  // b turned by 0.1 deg: the depth along the overlap grows linearly, d(y) = dm + y tan(theta),
  // and so does the pressure; its centre lies at y = tan(theta) L^2 / (12 dm), 4.8 mm here.
  const double theta = 0.1 * kPi / 180.0, dm = 0.3e-3;
  const double cx = 0.05 + 0.5 * kSide * std::cos(theta) - dm;
  const PartContacts contacts({box(), box()}, ContactModel{});
  const PartContactResult r = evaluateAtRest(
      contacts, {levelPose(0, 0), levelPose(cx, 0.5 * kSide * std::sin(theta), theta)});
  ASSERT_EQ(r.contacts.size(), 1u);
  const double L = kSide * std::cos(theta);
  const double yStar = std::tan(theta) * L * L / (12.0 * dm);
  EXPECT_NEAR(r.contacts[0].point.y(), yStar, 1e-5);
  EXPECT_NEAR(r.contacts[0].point.z(), 0.0, 1e-9);
}

TEST(PartContacts, PartLyingOnAnotherPushesAtTheFootprintsOverlap) {
  // A 60 mm box lying 0.3 mm into a 100 mm one, off its centre: the pressure is uniform over
  // the footprints' overlap, x in [10, 50] mm and y in [-50, 0] mm.
  const double d = 0.3e-3;
  const PartContacts contacts({box(), box(0.06)}, ContactModel{});
  std::vector<PartPose> poses{levelPose(0, 0), levelPose(0.04, -0.03)};
  poses[1].origin.z() = kThickness - d;
  const PartContactResult r = evaluateAtRest(contacts, poses);
  ASSERT_EQ(r.contacts.size(), 1u);
  const PartContact& c = r.contacts[0];
  EXPECT_NEAR(c.depth, d, 1e-9 * d);
  EXPECT_LT((c.normal - Vec3::UnitZ()).norm(), 1e-9);
  EXPECT_NEAR(c.point.x(), 0.03, 1e-12);
  EXPECT_NEAR(c.point.y(), -0.025, 1e-12);
  EXPECT_NEAR(c.point.z(), 0.5 * kThickness - 0.5 * d, 1e-12);
  expectMomentumConserved(poses, r, c.normalForce);
}

TEST(PartContacts, PartLyingAcrossTwoPiecesOfAnotherFeelsOneContact) {
  // A 30 mm box lying 0.3 mm into a cross, slid from its middle over the cut between the
  // centre piece and the +x arm's (x = 23.4 mm) onto the arm: one face contact throughout,
  // f = k d^{3/2} whether one piece pair or two carry it, centred under the box.
  const double d = 0.3e-3;
  const PlanarShape cross = benchmarkShape("cross");
  const PartContacts contacts({ObjectSpec::shaped(cross), box(0.03)}, ContactModel{});
  const double k = ContactModel{}.stiffness;
  int straddling = 0;
  for (const double x : {0.0, 0.015, 0.02, 0.0234, 0.03, 0.045}) {
    std::vector<PartPose> poses{levelPose(0, 0), levelPose(x, 0.0)};
    poses[1].origin.z() = kThickness - d;
    const PartContactResult r = evaluateAtRest(contacts, poses);
    ASSERT_FALSE(r.contacts.empty()) << x;
    straddling += r.contacts.size() > 1;
    double fn = 0.0, share = 0.0;
    for (const PartContact& c : r.contacts) {
      fn += c.normalForce;
      share += c.share;
    }
    EXPECT_NEAR(fn, k * std::pow(d, 1.5), 1e-9 * fn) << x;
    EXPECT_NEAR(share, 1.0, 1e-12) << x;
    EXPECT_LT(r.torques[1].norm(), 1e-9 * fn * kSide) << x;  // pushed at its own centre
    expectMomentumConserved(poses, r, fn);
  }
  EXPECT_GE(straddling, 2);  // the cut was crossed, by two piece pairs at once
}

TEST(PartContacts, DiskPushesABoxSideOnItsLineOfContact) {
  // A disk's side on a box's face touches along a vertical line: the force acts at its middle.
  const double d = 0.3e-3;
  const PartContacts contacts({box(), ObjectSpec::disk(0.03, kThickness, 0.1)}, ContactModel{});
  const PartContactResult r =
      evaluateAtRest(contacts, {levelPose(0, 0), levelPose(0.08 - d, 0.02, 0.4)});
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_NEAR(r.contacts[0].depth, d, 1e-9);
  EXPECT_LT((r.contacts[0].point - Vec3(0.05 - 0.5 * d, 0.02, 0.0)).norm(), 1e-9);
}

TEST(PartContacts, BadInputIsANamedError) {
  const ContactModel model;
  EXPECT_THROW(PartContacts({}, model), invalid_argument);
  ContactModel bad;
  bad.stiffness = -1.0;
  EXPECT_THROW(PartContacts({box(), box()}, bad), invalid_argument);
  const PartContacts contacts({box(), box()}, model);
  PartContactResult out = contacts.makeResult();
  const std::vector<PartVelocity> still(2);
  const auto message = [&](const std::vector<PartPose>& poses,
                           const std::vector<PartVelocity>& velocities) {
    try {
      contacts.evaluate(poses, velocities, out);
    } catch (const invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({levelPose(0, 0)}, still).find("PartContacts::evaluate: expected one pose"),
            std::string::npos);
  EXPECT_NE(message({levelPose(0, 0), levelPose(1, 0)}, std::vector<PartVelocity>(3))
                .find("got 2 poses and 3 velocities"),
            std::string::npos);
  PartPose nan = levelPose(0.05, 0.0);
  nan.origin.y() = std::nan("");
  EXPECT_NE(message({levelPose(0, 0), nan}, still).find("poses[1] must be finite"),
            std::string::npos);
  PartPose sheared = levelPose(0.05, 0.0);
  sheared.world_R_body(0, 1) = 0.1;
  EXPECT_NE(
      message({sheared, levelPose(0, 0)}, still).find("poses[0].world_R_body must be a rotation"),
      std::string::npos);
  PartPose mirrored = levelPose(0.05, 0.0);
  mirrored.world_R_body(2, 2) = -1.0;
  EXPECT_NE(message({levelPose(0, 0), mirrored}, still).find("must be a rotation"),
            std::string::npos);
  std::vector<PartVelocity> fast(2);
  fast[0].angular.z() = std::numeric_limits<double>::infinity();
  EXPECT_NE(
      message({levelPose(0, 0), levelPose(0.05, 0)}, fast).find("velocities[0] must be finite"),
      std::string::npos);
  EXPECT_THROW(contacts.pieceCount(2), invalid_argument);
}

}  // namespace simbody_part_contact_test
