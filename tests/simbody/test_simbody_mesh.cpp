// Cross-check of the fingertip force element against Simbody's own compliant contact
// (CompliantContactSubsystem, elastic foundation on a fine triangle mesh) in a simple case:
// a flat block settles on four motionless fingertips, is kicked to 0.3 m/s, and friction
// brakes it. Both models must give the block's speed within 0.01 m/s of each other (3 % of
// the initial speed; measured: within 0.006 m/s) and within 0.025 m/s of the Coulomb
// solution v0 - mu g t.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"

namespace {

using namespace deltaarray;
using deltaarray::test::FakeController;
using deltaarray::test::worldOf;

constexpr double kMu = 0.3, kG = 9.81, kV0 = 0.3, kMass = 0.1, kRadius = 0.006;
constexpr double kTick = 0.01;
constexpr int kTicks = 9;  // 0.09 s; the block stops at v0 / (mu g) = 0.102 s
const Vec3 kHalf(0.02, 0.02, 0.005);

// Lets the block settle for kSettle s, kicks it to kV0 along x, and records its x speed at
// every tick from the kick on.
std::vector<double> settleKickAndRecord(const SimTK::MultibodySystem& system,
                                        const SimTK::MobilizedBody& block, SimTK::State state) {
  constexpr double kSettle = 0.3;
  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-5);
  integ.setMaximumStepSize(kTick);
  SimTK::TimeStepper settle(system, integ);
  settle.initialize(state);
  settle.stepTo(kSettle);
  SimTK::State kicked = integ.getState();
  block.setUToFitLinearVelocity(kicked, SimTK::Vec3(kV0, 0, 0));
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(kicked);
  std::vector<double> v{block.getBodyOriginVelocity(integ.getState())[0]};
  for (int k = 1; k <= kTicks; ++k) {
    ts.stepTo(kSettle + k * kTick);
    v.push_back(block.getBodyOriginVelocity(integ.getState())[0]);
  }
  return v;
}

std::vector<Vec2> tipPositions(const Vec2& c) {
  const double d = 0.012;
  return {c + Vec2(-d, -d), c + Vec2(d, -d), c + Vec2(-d, d), c + Vec2(d, d)};
}

// Our model: the four fingertips of a fake controller, the rest parked far below.
std::vector<double> oursSpeeds(const HexGrid<8, 8>& grid, const Vec2& c) {
  const std::vector<Vec2> tips = tipPositions(c);
  FakeController<HexGrid<8, 8>> ctrl(grid, [&](double, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < 64; ++i)
      P.row(i) << grid.center(i).x(), grid.center(i).y(), -1.0;
    for (int k = 0; k < 4; ++k)
      P.row(k) << tips[static_cast<std::size_t>(k)].x(), tips[static_cast<std::size_t>(k)].y(), 0.0;
    V.setZero();
  });
  World world = worldOf(ObjectSpec::cuboid(2 * kHalf.x(), 2 * kHalf.y(), 2 * kHalf.z(), kMass));
  world.fingertipRadius = kRadius;
  world.contact.staticFriction = kMu;
  world.contact.dynamicFriction = kMu;
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, world);
  ObjectStart start;
  start.position = c;
  return settleKickAndRecord(sim.engine().system(), sim.engine().objectBody(),
                             sim.engine().makeState(sim.startState(start)));
}

// Simbody's model: sphere contact surfaces on Ground, a brick mesh with an elastic layer.
std::vector<double> simbodyMeshSpeeds(const deltaarray::Vec2& c) {
  using namespace SimTK;
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Force::UniformGravity(forces, matter, SimTK::Vec3(0, 0, -kG));
  ContactTrackerSubsystem tracker(system);
  CompliantContactSubsystem contact(system, tracker);
  contact.setTransitionVelocity(0.01);
  // Elastic foundation: pressure = E * depth / h. E/h chosen so that the block sinks about
  // as far as with the Hertz force element (a few tenths of a millimetre).
  const Real h = 0.001, E = 1.0e5;
  const ContactMaterial material(E, 1.0, kMu, kMu, 0.0);
  for (const deltaarray::Vec2& p : tipPositions(c))
    matter.Ground().updBody().addContactSurface(
        Transform(SimTK::Vec3(p.x(), p.y(), 0.0)),
        ContactSurface(ContactGeometry::Sphere(kRadius), material));
  const double edge = 0.0005;  // 0.5 mm triangles: the contact patch spans several
  const int resolution = static_cast<int>(kHalf.maxCoeff() / edge + 0.5);
  Body::Rigid body(
      MassProperties(kMass, SimTK::Vec3(0), UnitInertia::brick(kHalf.x(), kHalf.y(), kHalf.z())));
  body.addContactSurface(
      Transform(), ContactSurface(ContactGeometry::TriangleMesh(PolygonalMesh::createBrickMesh(
                                      SimTK::Vec3(kHalf.x(), kHalf.y(), kHalf.z()), resolution)),
                                  material, h));
  MobilizedBody::Free block(matter.Ground(), Transform(), body, Transform());
  State state = system.realizeTopology();
  block.setQToFitTranslation(state, SimTK::Vec3(c.x(), c.y(), kRadius + kHalf.z()));
  return settleKickAndRecord(system, block, state);
}

TEST(SimbodyMeshCrossCheck, SlidingBlockBrakesLikeSimbodyElasticFoundation) {
  const HexGrid<8, 8> grid(0.0375);
  const Vec2 c = grid.bounds().center();
  const std::vector<double> ours = oursSpeeds(grid, c);
  const std::vector<double> mesh = simbodyMeshSpeeds(c);
  ASSERT_EQ(ours.size(), mesh.size());
  for (std::size_t k = 1; k < ours.size(); ++k) {
    const double t = static_cast<double>(k) * kTick;
    const double coulomb = std::max(0.0, kV0 - kMu * kG * t);
    EXPECT_NEAR(ours[k], mesh[k], 0.01) << "t = " << t;
    // Both drift from the ideal Coulomb line by up to ~0.02 m/s just before stopping
    // (the block pitches on its front fingertips while braking).
    EXPECT_NEAR(ours[k], coulomb, 0.025) << "t = " << t;
    EXPECT_NEAR(mesh[k], coulomb, 0.025) << "t = " << t;
  }
  // And the check has teeth: the block really was braked (not merely coasting).
  EXPECT_LT(ours.back(), 0.2 * kV0);
  EXPECT_NEAR(ours[0], kV0, 1e-9);
}

}  // namespace
