// The physics-engine conformance suite (tests/sim/engine_conformance.hpp) on mujoco::Engine
// through the rollout protocol (mujoco::ArraySimulator), at its default options: every case,
// the dynamic-only ones included, with the suite's tolerances.

#include "../sim/engine_conformance.hpp"
#include "mujoco_support.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

namespace deltaarray::test {

template <>
struct EngineUnderTest<mujoco::Engine> {
  static constexpr bool kDynamic = true;
  static mujoco::EngineOptions options() { return {}; }
  // Measured shortfall, cause not isolated (docs/physics.md, "Polygon objects": a polygon
  // collides through its convex pieces' meshes, libccd's MPR giving the portal's depth and
  // normal, not the closest points'; the likely one): at equal depths its fingertips do not
  // carry equal forces, and the mapped law (depthAtForce) does not give its resting depth.
  static const char* knownGap(const char* name) {
    if (std::string(name) == "ANonConvexPlateRestsLevelAtItsContactDepth")
      return "the cross rests level at equal depths (within 0.03 um), but at 91.2 um, 7.6 % "
             "short of depthAtForce(m g / 5) = 98.7 um: the two fingertips in its y arm carry "
             "0.219 N, the centre and the x arm's two 0.181 N (+11 / -8 % of the share)";
    return nullptr;
  }
};

INSTANTIATE_TYPED_TEST_SUITE_P(Mujoco, EngineConformance, ::testing::Types<mujoco::Engine>,
                               EngineName);

// The alias and the deduction guide name the same simulator.
static_assert(std::is_same_v<mujoco::ArraySimulator<conformance::GaitController>,
                             ArraySimulator<conformance::GaitController, mujoco::Engine>>);

}  // namespace deltaarray::test

namespace deltaarray::test {
namespace {

// Fingertips that go non-finite mid-rollout end it as diverged at that tick through the
// protocol on MuJoCo: no exception, no NaN in the results (issue 26's bad input).
TEST(MujocoThroughTheProtocol, ANonFiniteStepEndsAsDiverged) {
  namespace c = conformance;
  auto ctrl = c::stillController(
      [](double, double t) { return t > 0.2 ? std::numeric_limits<double>::quiet_NaN() : 0.0; });
  mujoco::ArraySimulator<decltype(ctrl)> sim(ctrl, c::plateWorld(), mujoco::EngineOptions{});
  RolloutRequest rq;
  rq.start.position = c::kGrid.bounds().center();
  rq.ticks = 10;
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kDiverged) << r.message;
  EXPECT_FALSE(r.message.empty());
  ASSERT_TRUE(r.failedTick.has_value());
  EXPECT_EQ(*r.failedTick, 5);  // the tick (0.2, 0.25] s
  EXPECT_FALSE(r.metrics.has_value());
  for (const ObjectSample& s : r.trajectory) {
    EXPECT_TRUE(s.position.allFinite()) << "t = " << s.t;
    EXPECT_TRUE(std::isfinite(s.normalForce)) << "t = " << s.t;
  }
}

}  // namespace
}  // namespace deltaarray::test
