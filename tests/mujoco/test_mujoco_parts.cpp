// The MuJoCo engine with several parts (issue 28): one free body per part, each part's
// fingertip contact mapped at its own weight, a pair per two pieces of two parts, and the
// named errors of the multi-part interface and of the protocol's several starts. The
// conformance cases (two parts pressed at 1 N, a collision's momentum) are the suite's
// (tests/sim/engine_conformance.hpp).

#include <gtest/gtest.h>

#include <deltaarray/geometry/geometry.hpp>

#include "../sim/engine_conformance.hpp"
#include "mujoco_support.hpp"
#include "test_support.hpp"

// One namespace for the whole file, as in the unity-built test_mujoco.
namespace mujoco_parts_test {

using namespace deltaarray;
namespace c = deltaarray::test::conformance;

/// A 100 g plate left of the centre and @p other right of it, on level still fingertips.
struct Scene {
  World world;
  RolloutRequest request;
  explicit Scene(const ObjectSpec& other) {
    world.object = ObjectSpec::cuboid(0.085, 0.085, 0.01, 0.1);
    world.otherParts = {other};
    request.start.position = c::kGrid.bounds().center() - Vec2(0.075, 0.0);
    request.otherStarts.resize(1);
    request.otherStarts[0].position = c::kGrid.bounds().center() + Vec2(0.08, 0.0);
  }
};

// A plate and a heavier star apart on level fingertips: each rests on its own weight (its
// fingertips' normal force m g within 1 % over the last 0.5 s of 1 s), and each part's contact
// is mapped at its own weight over its own fingertips (ContactMapping::referenceLoad).
TEST(MujocoParts, EachPartRestsOnItsOwnWeightWithItsOwnMapping) {
  const ObjectSpec star = ObjectSpec::shaped(PlanarShape::polygon(
      benchmarkShape("star").vertices(), 0.01, 0.3, benchmarkShape("star").symmetryOrder()));
  Scene scene(star);
  auto ctrl = c::levelController();
  ArraySimulator<decltype(ctrl), mujoco::Engine> sim(ctrl, scene.world);
  RolloutRequest rq = scene.request;
  rq.ticks = 20;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.otherTrajectories.size(), 1u);
  ASSERT_EQ(r.otherTrajectories[0].size(), r.trajectory.size());
  for (int k = 0; k < 2; ++k) {
    const ObjectTrajectory& traj = k == 0 ? r.trajectory : r.otherTrajectories[0];
    const double weight = scene.world.part(k).mass * scene.world.gravity;
    double normal = 0.0;
    for (std::size_t s = 10; s < traj.size(); ++s)
      normal += traj[s].normalForce;
    normal /= static_cast<double>(traj.size() - 10);
    EXPECT_NEAR(normal / weight, 1.0, 0.01) << "part " << k;
    const mujoco::ContactMapping& m = sim.engine().mapping(k);
    EXPECT_NEAR(m.referenceLoad * traj.back().contacts, weight, 1e-9 * weight) << "part " << k;
  }
  EXPECT_EQ(r.maxPartPenetration, 0.0);
  EXPECT_EQ(sim.engine().partContacts().contacts, 0);
}

// One body per part; a pair for every piece of one part with every piece of the other, no
// more; part geoms take precedence over the fingertips' (priority 1).
TEST(MujocoParts, TheModelHasABodyPerPartAndAPairPerTwoPieces) {
  const PlanarShape& starShape = benchmarkShape("star");
  const int pieces = static_cast<int>(convexPartition(starShape).size());
  ASSERT_GT(pieces, 1);
  Scene scene(ObjectSpec::shaped(starShape));
  scene.world.otherParts.push_back(ObjectSpec::disk(0.03, 0.01, 0.05));
  const test::FunctionSource source = test::stillSource(c::kGrid);
  const mujoco::Engine e(scene.world, c::Grid::kSize, source);
  EXPECT_EQ(e.partCount(), 3);
  const mjModel* m = e.model();
  // box-star, box-disc, star-disc
  EXPECT_EQ(m->npair, pieces + 1 + pieces);
  for (const char* body : {"object", "part1", "part2"})
    EXPECT_GE(mj_name2id(m, mjOBJ_BODY, body), 0) << body;
  int priority = 0;
  for (int g = 0; g < m->ngeom; ++g)
    priority += m->geom_priority[g];
  EXPECT_EQ(priority, 1 + pieces + 1);  // the part geoms', not the 64 fingertips'
}

TEST(MujocoParts, BadInputIsNamed) {
  Scene scene(ObjectSpec::cuboid(0.05, 0.05, 0.01, 0.1));
  const test::FunctionSource source = test::stillSource(c::kGrid);
  mujoco::Engine e(scene.world, c::Grid::kSize, source);
  test::expectInvalid([&] { e.reset(BodyState{}, FingertipMotion{}); }, "give one start per part");
  test::expectInvalid([&] { e.reset(std::vector<BodyState>(3), FingertipMotion{}); },
                      "expected one start per part (2), got 3");
  test::expectInvalid([&] { (void)e.body(2); }, "mujoco::Engine::body");
  test::expectInvalid([&] { (void)e.mapping(-1); }, "mujoco::Engine::mapping");
  World w = scene.world;
  w.partContact.staticFriction = 0.8;
  test::expectInvalid([&] { mujoco::Engine(w, c::Grid::kSize, source); },
                      "part-to-part static friction (0.8)");
  mujoco::EngineOptions o;
  o.partReferenceLoad = 0.0;
  test::expectInvalid([&] { mujoco::Engine(scene.world, c::Grid::kSize, source, o); },
                      "partReferenceLoad");
  w = scene.world;
  w.appliedForces = {Vec3::Zero()};
  test::expectInvalid([&] { mujoco::Engine(w, c::Grid::kSize, source); },
                      "appliedForces must be empty or have one entry per part (2), got 1");
  w.appliedForces = {Vec3::Zero(), Vec3(test::kNaN, 0.0, 0.0)};
  test::expectInvalid([&] { mujoco::Engine(w, c::Grid::kSize, source); }, "appliedForces (N)");
  w = scene.world;
  w.otherParts[0].mass = -1.0;
  test::expectInvalid([&] { mujoco::Engine(w, c::Grid::kSize, source); }, "mass");
}

// The protocol's several starts: one per part, each placed and on the array, no two
// overlapping; and no force limit with several parts.
TEST(MujocoParts, TheProtocolRefusesBadStartsByPart) {
  Scene scene(ObjectSpec::cuboid(0.05, 0.05, 0.01, 0.1));
  auto ctrl = c::levelController();
  ArraySimulator<decltype(ctrl), mujoco::Engine> sim(ctrl, scene.world);
  RolloutRequest rq = scene.request;
  rq.ticks = 1;
  rq.otherStarts.clear();
  test::expectInvalid([&] { (void)sim.rollout(rq); },
                      "expected one start per part beside the object (1, "
                      "RolloutRequest::otherStarts), got 0");
  rq = scene.request;
  rq.ticks = 1;
  rq.otherStarts[0].position = rq.start.position + Vec2(0.06, 0.01);  // 0.0425 + 0.025 apart
  test::expectInvalid([&] { (void)sim.rollout(rq); }, "parts 0 and 1 overlap at the start");
  // Sides that exactly touch: MuJoCo 2.2's box-box test would give them a bogus 46 mm contact
  // (the engine's reset() refuses them); 1 um apart they rest.
  rq.otherStarts[0].position = rq.start.position + Vec2(0.0675, 0.0);
  test::expectInvalid([&] { (void)sim.rollout(rq); }, "start them at least 1 um apart");
  rq.otherStarts[0].position = rq.start.position + Vec2(0.0675 + 1e-6, 0.0);
  const RolloutResult apart = sim.rollout(rq);
  EXPECT_TRUE(apart.ok()) << toString(apart.status) << ": " << apart.message;
  rq.otherStarts[0].position = Vec2(5.0, 0.0);
  test::expectInvalid([&] { (void)sim.rollout(rq); }, "part 1's centre (5, 0) m is off the array");
  rq = scene.request;
  rq.otherStarts[0].yaw = test::kNaN;
  test::expectInvalid([&] { (void)sim.rollout(rq); }, "otherStarts[0].yaw");
  World limited = scene.world;
  limited.yield.maxForce = 5.0;
  test::expectInvalid([&] { ArraySimulator<decltype(ctrl), mujoco::Engine> s(ctrl, limited); },
                      "force-limited fingertips (World::yield) yield against one part");
}

}  // namespace mujoco_parts_test
