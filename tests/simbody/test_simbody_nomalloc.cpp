// Proof that our part of a Simbody force evaluation never touches the heap (issue 16 part 2):
// the fingertip setpoints (ArrayController::setpoints through the scene's per-time cache),
// the contact loop of FingertipContactForce and the reuse of its last summary. A count of
// every global operator new in test_simbody (tests/common/counting_new.hpp: program-wide,
// included by this source only) and Eigen's allocation guard (tests/common/eigen_no_malloc.hpp,
// force-included by CMake in every TU of test_simbody).
//
// Simbody itself allocates inside every integrator step (temporary Vector_ copies and views:
// about 150 per step in a 1 s rollout of the benchmark scene, setup included; docs/physics.md
// "Speed"); that is not ours and is only reported here, never asserted.

#include <Eigen/Core>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <vector>

#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/simbody/part_contact.hpp>

#include "counting_new.hpp"
#include "test_support.hpp"

// One namespace for the whole file, as in the unity-built test_simbody.
namespace simbody_nomalloc_test {

using namespace deltaarray;
using deltaarray::test::gNews;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Grid = HexGrid<8, 8>;
using Controller = ArrayController<Grid, TwoPhase, Ellipse, RadialAttractor>;

using deltaarray::test::allocationsDuring;

// Contact evaluations of @p object at 50 new times allocate nothing, and see real contacts.
void expectContactEvaluationAllocationFree(const ObjectSpec& object) {
  const Grid grid(Grid::kDefaultSpacing);
  const Vec2 c = grid.bounds().center();
  Controller ctrl(grid, TwoPhase{}, Ellipse{}, RadialAttractor(c + Vec2(0.06, 0.04), 2.0, 2.0));
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(object));
  ObjectStart start;
  start.position = c - Vec2(0.05, 0.03);
  SimTK::State state = sim.engine().makeState(sim.startState(start));
  int touching = 0;
  for (int k = 1; k <= 50; ++k) {
    // A new time: Simbody realizes it (its business, outside the count), then our part runs
    // uncached (setpoints, contact loop) and once more from the reused summary.
    state.setTime(0.0037 * k);
    sim.engine().system().realize(state, SimTK::Stage::Velocity);
    ContactSummary first, again;
    const long n = allocationsDuring([&] {
      first = sim.engine().contactSummary(state);
      again = sim.engine().contactSummary(state);
    });
    EXPECT_EQ(n, 0) << "at t = " << state.getTime() << " s";
    EXPECT_EQ(first.normalForce, again.normalForce);
    touching += first.contacts > 0;
  }
  EXPECT_GT(touching, 0);  // the loop saw real contacts, not only broad-phase misses
}

TEST(SimbodyNoAllocation, ContactEvaluationAtNewTimesAndItsReuse) {
  expectContactEvaluationAllocationFree(nineCellSquare(Grid(Grid::kDefaultSpacing)));
}

// A polygon object (not convex: the star's concave corners) keeps the tick allocation-free:
// its outline is shared, never copied, and its queries run over the stored vertices.
TEST(SimbodyNoAllocation, ContactEvaluationOfAPolygonObject) {
  expectContactEvaluationAllocationFree(ObjectSpec::shaped(benchmarkShape("star")));
}

// Part-to-part contact (simbody/part_contact.hpp) on four parts pressed together, polygons
// with several convex pieces among them: no operator new and no Eigen allocation once the
// result is sized. libccd is C and allocates with malloc, which this count cannot see:
// part_contact_malloc.cpp counts malloc itself.
TEST(SimbodyNoAllocation, PartContactEvaluation) {
  const simbody::PartContacts contacts(
      {ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1), ObjectSpec::shaped(benchmarkShape("cross")),
       ObjectSpec::disk(0.04, 0.01, 0.1), ObjectSpec::shaped(benchmarkShape("star"))},
      ContactModel{});
  std::vector<simbody::PartPose> poses(4);
  const Vec3 origins[] = {Vec3(0.0, 0.0, 0.0), Vec3(0.118, 0.01, 0.0), Vec3(0.0, -0.088, 0.0),
                          Vec3(-0.143, 0.0, 0.0)};
  for (std::size_t i = 0; i < poses.size(); ++i)
    poses[i].origin = origins[i];
  std::vector<simbody::PartVelocity> velocities(4);
  velocities[1].linear = Vec3(-0.05, 0.02, 0.0);
  velocities[3].angular = Vec3(0.0, 0.0, 1.0);
  simbody::PartContactResult out = contacts.makeResult();
  std::size_t seen = 0;
  const long n = allocationsDuring([&] {
    for (int k = 0; k < 20; ++k) {
      poses[1].origin.x() = 0.118 - 0.0001 * k;  // new poses, deeper contacts
      contacts.evaluate(poses, velocities, out);
      seen += out.contacts.size();
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_GE(seen, 20u * 3u);  // the cross, the disk and the star each touch the box
}

TEST(SimbodyNoAllocation, ReportsSimbodysOwnAllocationsPerStep) {
  const Grid grid(Grid::kDefaultSpacing);
  const Vec2 c = grid.bounds().center();
  Controller ctrl(grid, TwoPhase{}, Ellipse{}, RadialAttractor(c + Vec2(0.06, 0.04), 2.0, 2.0));
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(nineCellSquare(grid)));
  RolloutRequest rq;
  rq.start.position = c - Vec2(0.05, 0.03);
  rq.ticks = 20;
  const long before = gNews.load();
  const RolloutResult r = sim.rollout(rq);
  const long n = gNews.load() - before;
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GT(r.steps, 0);
  const double perStep = static_cast<double>(n) / static_cast<double>(r.steps);
  RecordProperty("allocations_per_step", std::to_string(perStep));
  std::printf("[ info ] %ld allocations in %ld integrator steps: %.1f per step (Simbody's)\n", n,
              static_cast<long>(r.steps), perStep);
}

}  // namespace simbody_nomalloc_test
