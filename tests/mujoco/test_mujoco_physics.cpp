// The MuJoCo engine's physics: the contact mapping (mapContact) and what it buys, measured
// against the world's Hunt-Crossley contact and against the Simbody engine on the same
// scenes (docs/physics.md, "MuJoCo engine").
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "mujoco_support.hpp"
#include "test_support.hpp"

#if DELTAARRAY_HAVE_SIMBODY
#include <deltaarray/simbody/simbody.hpp>
#endif

namespace {

using namespace deltaarray;
using deltaarray::test::BareRollout;
using deltaarray::test::ControllerSource;
using deltaarray::test::FunctionSource;
using deltaarray::test::levelStart;
using deltaarray::test::nineCells;
using deltaarray::test::Rested;
using deltaarray::test::runTicks;

using UniformHex = ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, UniformField>;

TEST(MujocoContactMapping, MatchesHuntCrossleysRestingDepthAndRestitution) {
  const ContactModel hc;
  const double f0 = 0.1 * 9.81 / 9.0, mass = 0.1 / 9.0, v = 0.31321;
  const mujoco::ContactMapping m = mujoco::mapContact(hc, f0, mass, v);
  EXPECT_NEAR(m.referencePenetration, std::pow(f0 / hc.stiffness, 2.0 / 3.0), 1e-15);
  EXPECT_NEAR(m.stiffness * m.referencePenetration, f0, 1e-12);  // same depth at f0
  EXPECT_NEAR(mujoco::linearRestitution(m.stiffness, m.damping, mass), m.restitution, 1e-6);
  EXPECT_NEAR(m.frictionSlope, 2.0 * 0.6 * f0 / 0.01, 1e-12);
  // Hunt-Crossley: no dissipation, no loss; restitution falls with the impact speed
  // (e ~ 1 - c v at small c v; the damping term grows with the penetration).
  ContactModel elastic = hc;
  elastic.dissipation = 0.0;
  EXPECT_NEAR(mujoco::huntCrossleyRestitution(elastic, mass, v), 1.0, 1e-6);
  const double slow = mujoco::huntCrossleyRestitution(hc, mass, 0.01);
  EXPECT_NEAR(slow, 1.0 - hc.dissipation * 0.01, 0.005);
  EXPECT_LT(m.restitution, slow);
  EXPECT_GT(m.restitution, 0.4);
  // The linear clamped contact: elastic without damping, e(zeta) falls with the damping.
  EXPECT_NEAR(mujoco::linearRestitution(1000.0, 0.0, 0.01), 1.0, 1e-6);
  EXPECT_LT(mujoco::linearRestitution(1000.0, 2.0, 0.01),
            mujoco::linearRestitution(1000.0, 1.0, 0.01));
  deltaarray::test::expectInvalid([&] { mujoco::mapContact(hc, 0.0, mass, v); }, "referenceLoad");
}

TEST(MujocoPhysics, RestingPlateWeighsItsWeightAtTheMappedDepth) {
  Rested r(nineCells(HexGrid<8, 8>(0.0375)), 4.0);
  ASSERT_FALSE(r.run.failure) << *r.run.failure;
  const mujoco::Engine& e = *r.engine;
  FingertipFrame f;
  const ContactSummary cs = e.contacts(&f);
  const double weight = 0.1 * 9.81;
  EXPECT_NEAR(cs.normalForce, weight, 0.01 * weight);
  EXPECT_NEAR(cs.force.z(), weight, 1e-4 * weight);
  EXPECT_LT(cs.force.head<2>().norm(), 1e-4 * weight);
  // Each contact is the mapped linear spring (force = K depth, to 1 %), so the mean depth is
  // Hunt-Crossley's at the mean load, x0 = (m g / N / k)^{2/3}: the mapping's promise.
  const double K = e.mapping().stiffness;
  double depthSum = 0.0;
  for (int i = 0; i < 64; ++i) {
    if (!f.touching(i)) continue;
    EXPECT_NEAR(f.normalForce(i), K * f.depths[i], 0.01 * K * f.depths[i]) << i;
    depthSum += f.depths[i];
  }
  ASSERT_EQ(cs.contacts, 9);
  const double meanLoad = weight / cs.contacts;
  EXPECT_NEAR(depthSum / cs.contacts, std::pow(meanLoad / ContactModel{}.stiffness, 2.0 / 3.0),
              0.01 * e.mapping().referencePenetration);
  // Drift over the last 3.5 s: the viscous friction below the cone creeps like the
  // regularized Coulomb friction of the Simbody engine (docs/physics.md; Simbody drifts
  // 0.08 mm in this pose at accuracy 1e-2, 0.6 mm at its default 0.1): < 0.2 mm.
  const deltaarray::test::RestDrift drift = deltaarray::test::restDrift(r.run);
  EXPECT_LT(drift.horizontal, 2e-4);
  EXPECT_LT(drift.vertical, 1e-6);
  EXPECT_LT(drift.yaw, 0.005);
}

TEST(MujocoPhysics, OffsetCentreOfMassIsHeldAtItsTorqueAboutTheGeometricCentre) {
  // The body frame is the geometric centre: with the centre of mass 2 cm off it, the
  // contacts must hold the weight's torque about that origin, (R c) x (m g z).
  const ObjectSpec obj = nineCells(HexGrid<8, 8>(0.0375)).withComOffset(Vec3(0.02, -0.01, 0.0));
  Rested r(obj, 1.0);
  ASSERT_FALSE(r.run.failure) << *r.run.failure;
  const ContactSummary cs = r.engine->contacts();
  const BodyState b = r.engine->body();
  const Vec3 com = b.orientation * obj.comOffset;
  const Vec3 weightTorque = com.cross(Vec3(0.0, 0.0, obj.mass * 9.81));
  EXPECT_LT((cs.torque - weightTorque).norm(), 1e-3 * weightTorque.norm());
  EXPECT_NEAR(cs.force.z(), obj.mass * 9.81, 1e-3);
  // Still level (the springs are stiff: x0 ~ 70 um over 10 cm) and where it started.
  EXPECT_LT(std::acos(std::min(1.0, (b.orientation * Vec3::UnitZ()).z())), 0.005);
  EXPECT_LT((b.position - r.run.trajectory.front().position).head<2>().norm(), 1e-4);
}

TEST(MujocoPhysics, DiskRestsOnItsCylinderFace) {
  const ObjectSpec disk = ObjectSpec::disk(0.06, 0.01, 0.1);
  Rested r(disk, 1.0);
  ASSERT_FALSE(r.run.failure) << *r.run.failure;
  FingertipFrame f;
  const ContactSummary cs = r.engine->contacts(&f);
  EXPECT_NEAR(cs.normalForce, 0.981, 0.01 * 0.981);
  const BodyState b = r.engine->body();
  for (int i = 0; i < 64; ++i) {
    if (!f.touching(i)) continue;
    EXPECT_NEAR(f.normals(i, 2), -1.0, 1e-4) << i;
    EXPECT_LE((f.points.row(i).head<2>().transpose() - b.position.head<2>()).norm(), 0.06 + 1e-6);
  }
  EXPECT_GE(cs.contacts, 7);
}

// The plate dropped flat from @p lift above the fingertips: the time its first contact
// starts and how high (m) its bottom rebounds above the point it first touched, within
// 0.2 s of that.
struct DropResult {
  double firstContact = -1.0;
  double rebound = -1.0;
  int restingContacts = 0;  ///< at the end (0.4 s), settled
};

DropResult mujocoDrop(double lift, const mujoco::EngineOptions& options = {}) {
  const HexGrid<8, 8> grid(0.0375);
  World w;
  w.object = nineCells(grid);
  FunctionSource source = deltaarray::test::stillSource(grid);
  mujoco::Engine e(w, 64, source, options);
  const BodyState start =
      levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.0, lift);
  const double touchZ = start.position.z() - lift;
  e.reset(start, FingertipMotion{});
  DropResult out;
  bool left = false;
  std::function<void(const mujoco::Engine&)> watch = [&](const mujoco::Engine& en) {
    const int contacts = en.contacts().contacts;
    if (out.firstContact < 0.0 && contacts > 0) out.firstContact = en.time();
    if (out.firstContact >= 0.0 && contacts == 0) left = true;
    if (left && en.time() < out.firstContact + 0.2)
      out.rebound = std::max(out.rebound, en.body().position.z() - touchZ);
  };
  EXPECT_FALSE(runTicks(e, 8, 0.05, watch).failure);
  out.restingContacts = e.contacts().contacts;
  return out;
}

// Rebound height (m) of a flat plate of mass @p mass dropped from @p lift onto @p n equal
// Hunt-Crossley contacts under gravity: the world's own model, integrated in one dimension.
double huntCrossleyDropRebound(const ContactModel& c, double mass, int n, double lift) {
  const double g = 9.81, dt = 1e-7;
  double x = -lift, v = 0.0;  // x: penetration (m), v: its rate (m/s)
  bool touched = false;
  for (long k = 0; k < 2000000; ++k) {
    const double pen = std::max(0.0, x);
    const double f =
        n * std::max(0.0, c.stiffness * pen * std::sqrt(pen) * (1.0 + 1.5 * c.dissipation * v));
    v += dt * (g - f / mass);
    x += dt * v;
    if (x > 0.0) touched = true;
    if (touched && x < 0.0 && v < 0.0) return v * v / (2.0 * g);  // leaves at speed |v|
  }
  return 0.0;
}

TEST(MujocoPhysics, DroppedPlateFallsFreelyAndReboundsAsHuntCrossleyPredicts) {
  const double lift = 0.005, g = 9.81;
  const DropResult d = mujocoDrop(lift);
  // Free fall until the first contact, to within one step.
  EXPECT_NEAR(d.firstContact, std::sqrt(2.0 * lift / g), mujoco::EngineOptions{}.timestep);
  // The rebound of the world's own Hunt-Crossley plate on as many fingertips (the mapping
  // matched the restitution at this impact speed): within 5 %.
  EXPECT_GE(d.restingContacts, 7);
  const double hc = huntCrossleyDropRebound(ContactModel{}, 0.1, d.restingContacts, lift);
  EXPECT_GT(hc, 0.2 * lift);
  EXPECT_NEAR(d.rebound, hc, 0.05 * hc);
}

TEST(MujocoPhysics, MocapFingertipsDoNotCarryPrescribedJointsDo) {
  // Why the fingertips are prescribed joints: MuJoCo's contacts see a mocap body as
  // motionless, so the moving fingertips' friction cannot carry the plate.
  const HexGrid<8, 8> grid(0.0375);
  UniformHex ctrl(grid, TwoPhase{}, Ellipse(EllipseParams{}), UniformField::fromAngle(0.0, 0.05));
  ControllerSource<UniformHex> source(ctrl);
  World w;
  w.object = nineCells(grid);
  auto speed = [&](mujoco::FingertipModel model) {
    mujoco::EngineOptions o;
    o.fingertips = model;
    mujoco::Engine e(w, 64, source, o);
    e.reset(levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.0),
            FingertipMotion{deltaarray::test::peakSpeed(source, 0.5), 0.5});
    const BareRollout r = runTicks(e, 20, 0.05);
    EXPECT_FALSE(r.failure);
    return (r.trajectory.back().position - r.trajectory.front().position).x() / 1.0;
  };
  const double joints = speed(mujoco::FingertipModel::kPrescribedJoints);
  const double mocap = speed(mujoco::FingertipModel::kMocap);
  EXPECT_GT(joints, 0.02);
  EXPECT_LT(std::abs(mocap), 0.05 * joints);
}

// Average speed along theta of the plate carried by a uniform field with gait Partition
// for 3 s.
template <typename Partition = TwoPhase>
double mujocoCarrySpeed(double theta, const mujoco::EngineOptions& options = {}) {
  const HexGrid<8, 8> grid(0.0375);
  using Ctrl = ArrayController<HexGrid<8, 8>, Partition, Ellipse, UniformField>;
  Ctrl ctrl(grid, Partition{}, Ellipse(EllipseParams{}), UniformField::fromAngle(theta, 0.05));
  ControllerSource<Ctrl> source(ctrl);
  World w;
  w.object = nineCells(grid);
  mujoco::Engine e(w, 64, source, options);
  e.reset(levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.0),
          FingertipMotion{deltaarray::test::peakSpeed(source, 0.5), 0.5});
  const BareRollout r = runTicks(e, 60, 0.05);
  EXPECT_FALSE(r.failure);
  MetricsOptions mo;
  mo.direction = Vec2(std::cos(theta), std::sin(theta));
  return computeMetrics(r.trajectory, mo).averageSpeedAlong;
}

#if DELTAARRAY_HAVE_SIMBODY
// The Simbody engine's average speed along theta on the same scene (its defaults, whose
// speeds agree with accuracy 1e-2 to 0.4 %).
template <typename Partition = TwoPhase>
double simbodyCarrySpeed(double theta) {
  const HexGrid<8, 8> grid(0.0375);
  using Ctrl = ArrayController<HexGrid<8, 8>, Partition, Ellipse, UniformField>;
  Ctrl ctrl(grid, Partition{}, Ellipse(EllipseParams{}), UniformField::fromAngle(theta, 0.05));
  World world;
  world.object = nineCells(grid);
  simbody::ArraySimulator<Ctrl> sim(ctrl, world, simbody::EngineOptions{});
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  rq.ticks = 60;
  rq.metrics.direction = Vec2(std::cos(theta), std::sin(theta));
  const RolloutResult ref = sim.rollout(rq);
  EXPECT_EQ(ref.status, RolloutStatus::kOk) << ref.message;
  return ref.metrics ? ref.metrics->averageSpeedAlong : 0.0;
}

TEST(MujocoPhysics, CarriesThePlateAtSimbodysSpeed) {
  // The same controller, plate and start on both engines; the goal is 2.5 %
  // (measured: 0.1-0.9 %).
  for (double theta : {0.0, 2.2}) {
    const double simbodySpeed = simbodyCarrySpeed(theta);
    EXPECT_GT(simbodySpeed, 0.02);
    EXPECT_NEAR(mujocoCarrySpeed(theta), simbodySpeed, 0.025 * simbodySpeed) << theta;
  }
  const double three = simbodyCarrySpeed<ThreePhase>(0.0);
  EXPECT_NEAR(mujocoCarrySpeed<ThreePhase>(0.0), three, 0.025 * three);
  const double four = simbodyCarrySpeed<FourPhase>(0.0);
  EXPECT_NEAR(mujocoCarrySpeed<FourPhase>(0.0), four, 0.025 * four);
}

// Unwrapped heading change over the trajectory per second, rad/s.
double meanYawRate(const ObjectTrajectory& traj) {
  double yaw = 0.0, previous = traj.front().heading();
  for (const ObjectSample& s : traj) {
    yaw += std::remainder(s.heading() - previous, kTwoPi);
    previous = s.heading();
  }
  return yaw / (traj.back().t - traj.front().t);
}

// The plate at the array's centre turned by TwistField::rotation(centre, 0.3 rad/s) for 5 s
// on both engines: {MuJoCo's, Simbody's} yaw rate (rad/s). Simbody at accuracy 1e-2, the
// setting measured to match its tight references on rotation scenes
// (simbody::EngineOptions::poseControl()).
template <typename Grid>
std::pair<double, double> yawRates() {
  using Ctrl = ArrayController<Grid, TwoPhase, Ellipse, TwistField>;
  const Grid grid(Grid::kDefaultSpacing);
  const Vec2 c = grid.bounds().center();
  Ctrl ctrl(grid, TwoPhase{}, Ellipse{}, TwistField::rotation(c, 0.3));
  World world;
  world.object = nineCells(grid);
  simbody::ArraySimulator<Ctrl> sim(ctrl, world, simbody::EngineOptions::poseControl());
  RolloutRequest rq;
  rq.start.position = c;
  rq.ticks = 100;
  const RolloutResult ref = sim.rollout(rq);
  EXPECT_EQ(ref.status, RolloutStatus::kOk) << ref.message;
  ControllerSource<Ctrl> source(ctrl);
  World w;
  w.object = nineCells(grid);
  mujoco::Engine e(w, Grid::kSize, source);
  e.reset(levelStart(w.object, source, w.fingertipRadius, c, 0.0),
          FingertipMotion{deltaarray::test::peakSpeed(source, 0.5), 0.5});
  const BareRollout r = runTicks(e, 100, 0.05);
  EXPECT_FALSE(r.failure);
  return {meanYawRate(r.trajectory), meanYawRate(ref.trajectory)};
}

TEST(MujocoPhysics, TurnsThePlateAtSimbodysYawRate) {
  // The friction torque of every fingertip about the plate's centre: the goal is
  // 2.5 % (measured: +1.0 % hex, +1.7 % square).
  const auto [hexMujoco, hexSimbody] = yawRates<HexGrid<8, 8>>();
  EXPECT_GT(hexSimbody, 0.15);
  EXPECT_NEAR(hexMujoco, hexSimbody, 0.025 * hexSimbody);
  const auto [squareMujoco, squareSimbody] = yawRates<SquareGrid<8, 8>>();
  EXPECT_GT(squareSimbody, 0.15);
  EXPECT_NEAR(squareMujoco, squareSimbody, 0.025 * squareSimbody);
}

TEST(MujocoPhysics, DropReboundsAsHighAsOnSimbody) {
  const HexGrid<8, 8> grid(0.0375);
  UniformHex ctrl(grid, TwoPhase{}, Ellipse(EllipseParams{0.01, 0.0, 0.5}),
                  UniformField(Vec2::Zero()));
  World world;
  world.object = nineCells(grid);
  world.tickLength = 5e-4;  // samples fine enough to see the rebound's top
  simbody::ArraySimulator<UniformHex> sim(ctrl, world, simbody::EngineOptions{});
  RolloutRequest rq;
  rq.start.position = grid.bounds().center();
  const double touchBottom = sim.restingBottomZ(rq.start.position, 0.0);
  rq.start.bottomZ = touchBottom + 0.005;
  rq.ticks = 400;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
  double first = -1.0, rebound = -1.0;
  bool left = false;
  for (const ObjectSample& s : r.trajectory) {
    if (first < 0.0 && s.contacts > 0) first = s.t;
    if (first >= 0.0 && s.contacts == 0) left = true;
    if (left && s.t < first + 0.2)
      rebound = std::max(rebound, s.position.z() - 0.005 - touchBottom);
  }
  const DropResult d = mujocoDrop(0.005);
  EXPECT_NEAR(d.firstContact, first, 1e-3);
  EXPECT_GT(rebound, 5e-4);
  EXPECT_NEAR(d.rebound, rebound, 0.05 * rebound);
}
#endif

}  // namespace
