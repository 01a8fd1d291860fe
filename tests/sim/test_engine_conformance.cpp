// The physics-engine conformance suite (engine_conformance.hpp) on the kinematic test engine
// (tests/common/kinematic_engine.hpp): the cases of the rollout protocol that need no
// dynamics run here without Simbody; the dynamic-only cases report as skipped.

#include <string_view>

#include "engine_conformance.hpp"
#include "kinematic_engine.hpp"

namespace deltaarray::test {

template <>
struct EngineUnderTest<KinematicEngine> {
  static constexpr bool kDynamic = false;
  static KinematicEngine::Options options() { return {}; }
  // Measured shortfalls of the kinematic engine (not of the protocol): it lets a plate fall
  // as soon as its support sinks more than supportTolerance below it, so on the descending
  // half of every hand-off it hops (in flight 28 %, 21 %, 16 % of the time for 2, 3, 4
  // phases), keeping its horizontal velocity and not turning in flight: speeds +4.3, +1.8,
  // +0.9 % and yaw rates -21, -19, -14 % of the no-slip prediction.
  static const char* knownGap(const char* name) {
    const std::string_view n(name);
    if (n == "UniformFieldCarriesAtTheNoSlipSpeed")
      return "the plate hops off every descending group and keeps its speed in flight "
             "(+4.3 % at 2 phases)";
    if (n == "RotationFieldTurnsAtTheNoSlipYawRate")
      return "the plate hops off every descending group and does not turn in flight (-21 % "
             "at 2 phases)";
    return nullptr;
  }
};

INSTANTIATE_TYPED_TEST_SUITE_P(Kinematic, EngineConformance, ::testing::Types<KinematicEngine>,
                               EngineName);

}  // namespace deltaarray::test
