// The physics-engine conformance suite (tests/sim/engine_conformance.hpp) on simbody::Engine
// at its default options: every case, the dynamic-only ones included.

#include "../sim/engine_conformance.hpp"
#include "test_support.hpp"

namespace deltaarray::test {

template <>
struct EngineUnderTest<simbody::Engine> {
  static constexpr bool kDynamic = true;
  static simbody::EngineOptions options() { return {}; }
};

INSTANTIATE_TYPED_TEST_SUITE_P(Simbody, EngineConformance, ::testing::Types<simbody::Engine>,
                               EngineName);

}  // namespace deltaarray::test
