// The MuJoCo engine's hot path never touches the heap: step() (the fingertip source, the
// prescribed joints, MuJoCo's own preallocated stack), body(), contacts() without a frame and
// fingertipsChanged(). A count of every global operator new in test_mujoco
// (tests/common/counting_new.hpp: program-wide, included by this source only) and Eigen's
// allocation guard (tests/common/eigen_no_malloc.hpp, force-included by CMake in every TU of
// test_mujoco). MuJoCo allocates with malloc only when its model and data are made.

#include <gtest/gtest.h>

#include <deltaarray/geometry/geometry.hpp>

#include "counting_new.hpp"
#include "mujoco_support.hpp"
#include "test_support.hpp"

// One namespace for the whole file, as in the unity-built test_mujoco.
namespace mujoco_nomalloc_test {

using namespace deltaarray;

// Steps a carried @p object for 0.3 s counting the heap allocations of step(), body(),
// contacts() and fingertipsChanged().
void expectCarryAllocationFree(const ObjectSpec& object) {
  const HexGrid<8, 8> grid(0.0375);
  using Ctrl = ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, UniformField>;
  Ctrl ctrl(grid, TwoPhase{}, Ellipse(EllipseParams{}), UniformField::fromAngle(0.5, 0.05));
  test::ControllerSource<Ctrl> source(ctrl);
  World w;
  w.object = object;
  mujoco::Engine e(w, 64, source);
  e.reset(test::levelStart(w.object, source, w.fingertipRadius, grid.bounds().center(), 0.0),
          FingertipMotion{test::peakSpeed(source, 0.5), 0.5});
  int touching = 0;
  bool ok = true;
  const long n = test::allocationsDuring([&] {
    for (int tick = 1; tick <= 6; ++tick) {
      while (e.time() < 0.05 * tick) {
        ok = ok && e.step(0.05 * tick).ok;
        const BodyState b = e.body();
        const ContactSummary c = e.contacts();
        touching += c.contacts > 0 && b.position.allFinite();
      }
      e.fingertipsChanged();
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(ok);
  EXPECT_GT(touching, 300);  // the loop saw real contacts
}

TEST(MujocoNoAllocation, StepsBodyAndContactsOfACarriedPlate) {
  expectCarryAllocationFree(test::nineCells(HexGrid<8, 8>(0.0375)));
}

// A polygon: one mesh geom per convex piece, several contacts per fingertip at most.
TEST(MujocoNoAllocation, StepsBodyAndContactsOfACarriedStar) {
  expectCarryAllocationFree(ObjectSpec::shaped(benchmarkShape("star")));
}

// Several parts (issue 28): a plate and a star carried side by side, their contacts asked for
// with the multi-part members (perPart sized once, before the count), and the part-to-part
// contacts.
TEST(MujocoNoAllocation, StepsBodiesAndContactsOfTwoCarriedParts) {
  const HexGrid<8, 8> grid(0.0375);
  using Ctrl = ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, UniformField>;
  Ctrl ctrl(grid, TwoPhase{}, Ellipse(EllipseParams{}), UniformField::fromAngle(0.5, 0.05));
  test::ControllerSource<Ctrl> source(ctrl);
  World w;
  w.object = ObjectSpec::cuboid(0.08, 0.08, 0.01, 0.1);
  w.otherParts = {ObjectSpec::shaped(benchmarkShape("star"))};
  mujoco::Engine e(w, 64, source);
  const Vec2 c = grid.bounds().center();
  e.reset({test::levelStart(w.object, source, w.fingertipRadius, c - Vec2(0.075, 0.0), 0.0),
           test::levelStart(w.otherParts[0], source, w.fingertipRadius, c + Vec2(0.085, 0.0), 0.0)},
          FingertipMotion{test::peakSpeed(source, 0.5), 0.5});
  std::vector<ContactSummary> perPart(2);
  int touching = 0;
  bool ok = true;
  const long n = test::allocationsDuring([&] {
    for (int tick = 1; tick <= 6; ++tick) {
      while (e.time() < 0.05 * tick) {
        ok = ok && e.step(0.05 * tick).ok;
        e.contacts(perPart);
        const PartContactSummary pc = e.partContacts();
        touching += perPart[0].contacts > 0 && perPart[1].contacts > 0 && pc.contacts == 0 &&
                    e.body(0).position.allFinite() && e.body(1).position.allFinite();
      }
      e.fingertipsChanged();
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(ok);
  EXPECT_GT(touching, 300);  // the loop saw both parts carried, apart
}

}  // namespace mujoco_nomalloc_test
