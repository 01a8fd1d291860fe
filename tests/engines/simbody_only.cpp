// The engine registry in a program that links Simbody alone (not deltaarray::engines), as one
// built without MuJoCo: asking it for MuJoCo says so and how to build it in, not "unknown".
#include <gtest/gtest.h>
#include <deltaarray/engines/engines.hpp>

#include <string>
#include <vector>

#include "test_support.hpp"

#if DELTAARRAY_HAVE_MUJOCO
#error "test_engines_simbody_only must be built without MuJoCo"
#endif

namespace {

using namespace deltaarray;
using deltaarray::test::expectInvalid;

TEST(EngineRegistryWithoutMujoco, OffersBothNamesRunsSimbodyAndSaysMujocoIsMissing) {
  EXPECT_EQ(engineNames(), (std::vector<std::string>{"simbody", "mujoco"}));
  EXPECT_EQ(std::string(defaultEngine()), "simbody");
  int calls = 0;
  const auto name = [&](auto tag) {
    ++calls;
    return std::string(decltype(tag)::Engine::kName);
  };
  EXPECT_EQ(withEngine("simbody", name), "simbody");
  EXPECT_EQ(calls, 1);
  expectInvalid([&] { withEngine("mujoco", name); },
                "withEngine: engine 'mujoco' was requested, but this program was built without "
                "MuJoCo (hint: install libmujoco-dev and reconfigure with "
                "DELTAARRAY_WITH_MUJOCO=ON, or use simbody)");
  expectInvalid([&] { withEngine("bullet", name); },
                "withEngine: unknown engine 'bullet', expected simbody or mujoco");
  EXPECT_EQ(calls, 1);
}

}  // namespace
