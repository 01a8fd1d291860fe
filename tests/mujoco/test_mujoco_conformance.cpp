// The physics-engine conformance suite (tests/sim/engine_conformance.hpp) on mujoco::Engine
// through the rollout protocol (mujoco::ArraySimulator), at its default options: every case,
// the dynamic-only ones included, with the suite's tolerances.

#include "../sim/engine_conformance.hpp"
#include "mujoco_support.hpp"

#include <string>
#include <string_view>
#include <type_traits>

namespace deltaarray::test {

template <>
struct EngineUnderTest<mujoco::Engine> {
  static constexpr bool kDynamic = true;
  static mujoco::EngineOptions options() { return {}; }
  // Measured shortfalls (tests/mujoco; the numbers: issue 26 item 4's report), not passes.
  static const char* knownGap(const char* name) {
    const std::string_view n(name);
    if (n == "ForceLimitedFingertipsHoldBack")
      // The protocol yields a fingertip at the Hunt-Crossley depth of the limit,
      // (F / k)^{2/3} = 2.15 mm for 20 N; MuJoCo's contact is the linear K = 1484 N/m matched at
      // the resting load (0.1 N per contact), which gives K x = 3.2 N there, not 20 N
      // (the ratio (f0 / F)^{1/3}): the squeeze holds at 7.4 N total (needs > 36 N).
      // So mujoco::Engine refuses a force-limited world (test_mujoco_engine.cpp).
      return "the force limit is a Hunt-Crossley depth; the linear contact carries 3.2 N, not "
             "20 N, at it (the engine refuses a force-limited world)";
    return nullptr;
  }
};

INSTANTIATE_TYPED_TEST_SUITE_P(Mujoco, EngineConformance, ::testing::Types<mujoco::Engine>);

// The alias and the deduction guide name the same simulator.
static_assert(std::is_same_v<mujoco::ArraySimulator<conformance::GaitController>,
                             ArraySimulator<conformance::GaitController, mujoco::Engine>>);

}  // namespace deltaarray::test
