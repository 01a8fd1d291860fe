// mujoco::Engine against the plug-in contract of sim/physics_engine.hpp: what it refuses,
// where its steps end, what body() and contacts() report, divergence, repeats.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <deltaarray/geometry/geometry.hpp>

#include "mujoco_support.hpp"
#include "test_support.hpp"

namespace {

using namespace deltaarray;
using deltaarray::test::BareRollout;
using deltaarray::test::expectInvalid;
using deltaarray::test::FunctionSource;
using deltaarray::test::levelStart;
using deltaarray::test::nineCells;
using deltaarray::test::runTicks;
using deltaarray::test::stillSource;

static_assert(is_physics_engine_v<mujoco::Engine>);
static_assert(std::string_view(mujoco::Engine::kName) == "mujoco");

// The resting scene: the paper's plate on 8x8 motionless fingertips at z = 0.
struct RestScene {
  HexGrid<8, 8> grid{0.0375};
  World world;
  FunctionSource source = deltaarray::test::stillSource(grid);
  RestScene() { world.object = nineCells(grid); }
  BodyState start(double lift = 0.0) const {
    return levelStart(world.object, source, world.fingertipRadius,
                      grid.bounds().center() + Vec2(0.004, -0.003), 0.3, lift);
  }
};

TEST(MujocoEngine, RefusesWhatItCannotRepresentAndBadInputByName) {
  RestScene s;
  World w = s.world;
  w.contact.staticFriction = 0.8;  // > dynamic 0.6: MuJoCo has one coefficient
  expectInvalid([&] { mujoco::Engine e(w, 64, s.source); }, "one Coulomb friction coefficient");
  w = s.world;
  w.gravity = 0.0;
  expectInvalid([&] { mujoco::Engine e(w, 64, s.source); }, "referenceLoad");
  mujoco::EngineOptions o;
  o.referenceLoad = 0.1;  // ... which makes zero gravity representable
  EXPECT_NO_THROW(mujoco::Engine(w, 64, s.source, o));
  expectInvalid([&] { mujoco::Engine e(s.world, 63, s.source); }, "the source has 64 fingertips");
  w = s.world;
  w.fingertipRadius = -1.0;
  expectInvalid([&] { mujoco::Engine e(w, 64, s.source); }, "fingertipRadius");
  o = {};
  o.timestep = 0.0;
  expectInvalid([&] { mujoco::Engine e(s.world, 64, s.source, o); }, "timestep");
  o = {};
  o.impedance = 1.0;
  expectInvalid([&] { mujoco::Engine e(s.world, 64, s.source, o); }, "impedance");
  o = {};
  o.solver = static_cast<mujoco::Solver>(7);
  expectInvalid([&] { mujoco::Engine e(s.world, 64, s.source, o); }, "solver");
  o = {};
  o.iterations = 0;
  expectInvalid([&] { mujoco::Engine e(s.world, 64, s.source, o); }, "iterations");
}

TEST(MujocoEngine, RefusesStepsBeforeResetAndMotionsItsStepCannotResolve) {
  RestScene s;
  mujoco::Engine e(s.world, 64, s.source);
  expectInvalid([&] { e.step(0.05); }, "call reset()");
  BodyState start = s.start();
  // 0.25 fingertip radii (1.5 mm) per 0.5 ms step: 3 m/s is the most it resolves.
  expectInvalid([&] { e.reset(start, FingertipMotion{3.1, std::nullopt}); }, "fingertip radii");
  expectInvalid([&] { e.reset(start, FingertipMotion{0.1, 0.009}); }, "fingertip cycle");
  start.linearVelocity = Vec3(3.1, 0.0, 0.0);
  expectInvalid([&] { e.reset(start, FingertipMotion{}); }, "object's start");
  start = s.start();
  start.position.x() = std::numeric_limits<double>::quiet_NaN();
  expectInvalid([&] { e.reset(start, FingertipMotion{}); }, "start.position");
  e.reset(s.start(), FingertipMotion{2.9, 0.5});
  expectInvalid([&] { e.step(0.0); }, "tEnd must be finite and after time()");
}

TEST(MujocoEngine, StepsEndOnTheTickExactlyInEqualSteps) {
  RestScene s;
  mujoco::EngineOptions o;
  o.timestep = 7e-4;  // does not divide the tick: 0.05 / 7e-4 = 71.4
  mujoco::Engine e(s.world, 64, s.source, o);
  e.reset(s.start(), FingertipMotion{});
  EXPECT_EQ(e.time(), 0.0);
  EXPECT_EQ(e.lastStepSize(), 0.0);
  for (int k = 1; k <= 3; ++k) {
    const double tEnd = 0.05 * k;
    while (e.time() < tEnd) {
      const double before = e.time();
      ASSERT_TRUE(e.step(tEnd).ok);
      EXPECT_LE(e.time(), tEnd);  // never after
      EXPECT_LE(e.lastStepSize(), o.timestep);
      EXPECT_NEAR(e.time() - before, e.lastStepSize(), 1e-15);
      // 72 equal steps of 0.05 / 72 s: no sliver step at the end of a tick.
      EXPECT_NEAR(e.lastStepSize(), 0.05 / 72.0, 1e-15);
    }
    EXPECT_EQ(e.time(), tEnd);  // lands on it, bit for bit
  }
  EXPECT_EQ(e.steps(), 3 * 72);
  EXPECT_EQ(e.data()->time, e.time());
}

TEST(MujocoEngine, ContactFrameDescribesEveryFingertipUnderThePlate) {
  RestScene s;
  mujoco::Engine e(s.world, 64, s.source);
  e.reset(s.start(), FingertipMotion{});
  const BareRollout r = runTicks(e, 10, 0.05);  // 0.5 s: settled
  ASSERT_FALSE(r.failure) << *r.failure;
  FingertipFrame f;
  const ContactSummary cs = e.contacts(&f);
  ASSERT_EQ(f.size(), 64);
  EXPECT_EQ(f.t, e.time());
  EXPECT_EQ(f.contacts(), cs.contacts);
  EXPECT_GE(cs.contacts, 7);
  const BodyState b = e.body();
  const Mat3 R = b.orientation.toRotationMatrix();
  PointMatrix P(64, 3), V(64, 3);
  s.source.fingertips(e.time(), P, V);
  EXPECT_TRUE(f.positions.isApprox(P));
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  double normal = 0.0, maxDepth = 0.0;
  for (int i = 0; i < 64; ++i) {
    if (!f.touching(i)) {
      EXPECT_TRUE(f.forces.row(i).isZero());
      continue;
    }
    // Every contact as the library's own narrow phase (sim/contact_geometry.hpp, the one
    // the Simbody engine uses) has it: normal from the object to the fingertip, the point on
    // the object's surface, the depth; under the plate most are its bottom face's (body -z,
    // tilted by about 1e-4 rad), one meets its edge. The force pushes the plate up, inside
    // the friction cone.
    const Vec3 tip = P.row(i).transpose();
    const SphereContact sc = sphereObjectContact(s.world.object, R.transpose() * (tip - b.position),
                                                 s.world.fingertipRadius);
    ASSERT_TRUE(sc.touching) << i;
    const Vec3 n = R * sc.normal;
    EXPECT_LT((f.normals.row(i).transpose() - n).norm(), 1e-9) << i;
    EXPECT_NEAR(f.depths[i], sc.depth, 1e-9) << i;
    EXPECT_LT((f.points.row(i).transpose() - (b.position + R * sc.point)).norm(), 1e-9) << i;
    EXPECT_GT(f.forces(i, 2), 0.0) << i;
    const Vec3 fi = f.forces.row(i).transpose();
    const double fn = -fi.dot(n);
    EXPECT_LE((fi + fn * n).norm(), s.world.contact.dynamicFriction * fn * (1.0 + 1e-9)) << i;
    force += f.forces.row(i).transpose();
    torque += (f.points.row(i).transpose() - b.position).cross(f.forces.row(i).transpose());
    normal += f.normalForce(i);
    maxDepth = std::max(maxDepth, f.depths[i]);
  }
  EXPECT_TRUE(force.isApprox(cs.force, 1e-12));
  // The summary's torque uses MuJoCo's application point, midway between the surfaces
  // (depth / 2 ~ 40 um below the face): the same to 1e-4 of the arm's lever.
  EXPECT_LT((torque - cs.torque).norm(), 1e-4 * cs.force.norm() * 0.05 + 1e-12);
  EXPECT_NEAR(normal, cs.normalForce, 1e-12);
  EXPECT_EQ(maxDepth, cs.maxPenetration);
  EXPECT_NEAR(cs.potentialEnergy, 0.5 * e.mapping().stiffness * f.depths.squaredNorm(), 1e-15);
}

TEST(MujocoEngine, AccelerationIsTheOriginsAndBalancesTheContactForce) {
  // A plate carried by a 2-phase gait: mid-stride the contact force is far from the weight.
  const HexGrid<8, 8> grid(0.0375);
  using Ctrl = ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, UniformField>;
  Ctrl ctrl(grid, TwoPhase{}, Ellipse(EllipseParams{}), UniformField::fromAngle(0.4, 0.05));
  deltaarray::test::ControllerSource<Ctrl> source(ctrl);
  World w;
  w.object = nineCells(grid);
  mujoco::Engine e(w, 64, source);
  e.reset(levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.0),
          FingertipMotion{deltaarray::test::peakSpeed(source, 0.5), 0.5});
  int checked = 0;
  while (e.time() < 0.6) {
    ASSERT_TRUE(e.step(0.6).ok);
    const BodyState b = e.body();
    const ContactSummary cs = e.contacts();
    // No comOffset: origin = centre of mass, so m a = F_contact + m g.
    const Vec3 expected = cs.force / w.object.mass - Vec3(0.0, 0.0, w.gravity);
    ASSERT_LT((b.linearAcceleration - expected).norm(), 1e-6 * (1.0 + expected.norm()))
        << "t = " << e.time();
    // Semi-implicit Euler: the next step changes the velocity by exactly h a.
    const Vec3 v0 = b.linearVelocity;
    ASSERT_TRUE(e.step(0.6).ok);
    EXPECT_LT((e.body().linearVelocity - v0 - e.lastStepSize() * b.linearAcceleration).norm(),
              1e-12);
    if (cs.contacts > 0 && std::abs(cs.force.z() - w.object.mass * w.gravity) > 0.2) ++checked;
  }
  EXPECT_GT(checked, 10);  // the check saw real contact transients, not only rest
}

TEST(MujocoEngine, RepeatsBitForBitAfterReset) {
  const HexGrid<8, 8> grid(0.0375);
  using Ctrl = ArrayController<HexGrid<8, 8>, ThreePhase, Ellipse, UniformField>;
  Ctrl ctrl(grid, ThreePhase{}, Ellipse(EllipseParams{}), UniformField::fromAngle(-1.0, 0.05));
  deltaarray::test::ControllerSource<Ctrl> source(ctrl);
  World w;
  w.object = nineCells(grid);
  mujoco::Engine e(w, 64, source);
  const BodyState start =
      levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.2);
  const FingertipMotion motion{deltaarray::test::peakSpeed(source, 0.5), 0.5};
  e.reset(start, motion);
  const BareRollout a = runTicks(e, 12, 0.05);
  e.reset(start, motion);
  const BareRollout b = runTicks(e, 12, 0.05);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].position, b.trajectory[k].position) << k;
    EXPECT_EQ(a.trajectory[k].orientation.coeffs(), b.trajectory[k].orientation.coeffs()) << k;
    EXPECT_EQ(a.trajectory[k].linearAcceleration, b.trajectory[k].linearAcceleration) << k;
  }
  EXPECT_GT((a.trajectory.back().position - start.position).norm(), 0.005);  // it moved
}

TEST(MujocoEngine, NonFiniteFingertipsEndTheStepWithAMessageNotNaN) {
  const HexGrid<8, 8> grid(0.0375);
  FunctionSource source(64, [grid](double t, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < 64; ++i) {
      P.row(i) << grid.center(i).x(), grid.center(i).y(), 0.0;
      V.row(i).setZero();
    }
    if (t > 0.1) P(5, 2) = std::numeric_limits<double>::quiet_NaN();
  });
  World w;
  w.object = nineCells(grid);
  mujoco::Engine e(w, 64, source);
  e.reset(levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.0),
          FingertipMotion{});
  const BareRollout r = runTicks(e, 4, 0.05);
  ASSERT_TRUE(r.failure);
  EXPECT_NE(r.failure->find("non-finite position or velocity"), std::string::npos) << *r.failure;
  // Nothing non-finite reached MuJoCo: the object's state is still a number.
  const BodyState b = e.body();
  EXPECT_TRUE(b.position.allFinite() && b.linearVelocity.allFinite());
  EXPECT_TRUE(b.linearAcceleration.allFinite());
}

TEST(MujocoEngine, FingertipsChangedReevaluatesTheContactsNow) {
  const HexGrid<8, 8> grid(0.0375);
  double raise = 0.0;  // what a yield would change: the fingertips at the same time
  FunctionSource source(64, [grid, &raise](double, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < 64; ++i) {
      P.row(i) << grid.center(i).x(), grid.center(i).y(), raise;
      V.row(i).setZero();
    }
  });
  World w;
  w.object = nineCells(grid);
  mujoco::Engine e(w, 64, source);
  e.reset(levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.0),
          FingertipMotion{});
  ASSERT_FALSE(runTicks(e, 6, 0.05).failure);
  const ContactSummary before = e.contacts();
  raise = 1e-4;
  EXPECT_EQ(e.contacts().maxPenetration, before.maxPenetration);  // not yet told
  e.fingertipsChanged();
  const ContactSummary after = e.contacts();
  EXPECT_NEAR(after.maxPenetration, before.maxPenetration + 1e-4, 1e-7);
  EXPECT_GT(after.normalForce, 1.5 * before.normalForce);
  FingertipFrame f;
  e.contacts(&f);
  EXPECT_EQ(f.positions(0, 2), 1e-4);
}

}  // namespace
