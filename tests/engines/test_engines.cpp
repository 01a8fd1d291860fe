// The engine registry (deltaarray/engines/engines.hpp) in a program that links every engine the
// build found (deltaarray::engines): choosing an engine by name, the names a usage line offers,
// the presets programs ask of every engine, and checkEngineAccepts() on each.
#include <gtest/gtest.h>
#include <deltaarray/engines/engines.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

using namespace deltaarray;
using deltaarray::test::expectInvalid;
using deltaarray::test::kNaN;
using deltaarray::test::thrownMessage;

// The names of the engines this program was built with, in the registry's order.
std::vector<std::string> builtNames() {
  std::vector<std::string> names;
#if DELTAARRAY_HAVE_SIMBODY
  names.emplace_back("simbody");
#endif
#if DELTAARRAY_HAVE_MUJOCO
  names.emplace_back("mujoco");
#endif
  return names;
}

TEST(EngineRegistry, NamesEveryEngineAndDefaultsToTheFirstBuilt) {
  EXPECT_EQ(engineNames(), (std::vector<std::string>{"simbody", "mujoco"}));
  ASSERT_FALSE(builtNames().empty());
  EXPECT_EQ(std::string(defaultEngine()), builtNames().front());
}

TEST(EngineRegistry, WithEngineCallsTheNamedEngineOnce) {
  for (const std::string& name : builtNames()) {
    int calls = 0;
    const std::string got = withEngine(name, [&](auto tag) {
      ++calls;
      return std::string(decltype(tag)::Engine::kName);
    });
    EXPECT_EQ(got, name);
    EXPECT_EQ(calls, 1) << name;
  }
}

TEST(EngineRegistry, WithEngineRefusesAnUnknownNameNamingTheChoices) {
  int calls = 0;
  const auto count = [&](auto) { return ++calls; };
  const std::string message = thrownMessage([&] { withEngine("bullet", count); });
  EXPECT_NE(message.find("withEngine: unknown engine 'bullet', expected simbody or mujoco"),
            std::string::npos)
      << message;
  expectInvalid([&] { withEngine("", count); }, "unknown engine ''");
  expectInvalid([&] { withEngine("Simbody", count); }, "unknown engine 'Simbody'");
  EXPECT_EQ(calls, 0);
}

// What the function throws reaches the caller unchanged.
TEST(EngineRegistry, WithEnginePassesTheFunctionsExceptionOn) {
  for (const std::string& name : builtNames())
    expectInvalid([&] { withEngine(name, [](auto) -> int { throw invalid_argument("mine"); }); },
                  "mine");
}

TEST(EngineRegistry, PresetsAreValidOptionsAndCapTheSteps) {
  for (const std::string& name : builtNames()) {
    withEngine(name, [&](auto tag) {
      using Options = typename decltype(tag)::Engine::Options;
      Options::poseControl().validate();
      Options::stepsAtMost(0.0).validate();
      Options::stepsAtMost(1e-3).validate();
      const std::string where = std::string(name) + "::EngineOptions::stepsAtMost";
      expectInvalid([] { Options::stepsAtMost(-1e-3); }, where + ": maxStepSize (s)");
      expectInvalid([] { Options::stepsAtMost(kNaN); }, where + ": maxStepSize (s)");
    });
  }
#if DELTAARRAY_HAVE_SIMBODY
  // Pose control at the accuracy docs/physics.md measured for rotation scenes.
  EXPECT_EQ(simbody::EngineOptions::poseControl().accuracy, 1e-2);
  EXPECT_EQ(simbody::EngineOptions::stepsAtMost(0.0).maxStepSize, 0.0);  // automatic cap
  EXPECT_EQ(simbody::EngineOptions::stepsAtMost(2e-3).maxStepSize, 2e-3);
#endif
#if DELTAARRAY_HAVE_MUJOCO
  // A fixed timestep: a cap above it leaves it, one below it takes its place.
  const double timestep = mujoco::EngineOptions{}.timestep;
  EXPECT_EQ(mujoco::EngineOptions::stepsAtMost(0.0).timestep, timestep);
  EXPECT_EQ(mujoco::EngineOptions::stepsAtMost(4 * timestep).timestep, timestep);
  EXPECT_EQ(mujoco::EngineOptions::stepsAtMost(timestep / 4).timestep, timestep / 4);
#endif
}

TEST(EngineRegistry, CheckEngineAcceptsRefusesAWorldWithTheEnginesError) {
  constexpr int kFingertips = 64;
  for (const std::string& name : builtNames()) {
    withEngine(name, [&](auto tag) {
      using Engine = typename decltype(tag)::Engine;
      const typename Engine::Options options;
      World world;
      checkEngineAccepts<Engine>(world, kFingertips, options);  // the default world: accepted
      world.fingertipRadius = -1.0;
      expectInvalid([&] { checkEngineAccepts<Engine>(world, kFingertips, options); },
                    "fingertipRadius");
      world = World{};
      world.baseZOffsets = Eigen::VectorXd::Zero(kFingertips - 1);  // not one per fingertip
      expectInvalid([&] { checkEngineAccepts<Engine>(world, kFingertips, options); },
                    "baseZOffsets");
    });
  }
}

}  // namespace
