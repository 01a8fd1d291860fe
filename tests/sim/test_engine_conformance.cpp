// The physics-engine conformance suite (engine_conformance.hpp) on the kinematic test engine
// (tests/common/kinematic_engine.hpp): the cases of the rollout protocol that need no
// dynamics run here without Simbody; the dynamic-only cases report as skipped.

#include "engine_conformance.hpp"
#include "kinematic_engine.hpp"

namespace deltaarray::test {

template <>
struct EngineUnderTest<KinematicEngine> {
  static constexpr bool kDynamic = false;
  static KinematicEngine::Options options() { return {}; }
};

INSTANTIATE_TYPED_TEST_SUITE_P(Kinematic, EngineConformance, ::testing::Types<KinematicEngine>,
                               EngineName);

}  // namespace deltaarray::test
