// One naming contract for every toString of the library: an enumerator's name is a snake_case
// token ("left_array", "out_of_reach"), the same in a summary file, a CSV column and a message,
// and distinct from its enum's other names (so it can be parsed back).

#include <gtest/gtest.h>

#include <deltaarray/kinematics/reach.hpp>
#include <deltaarray/learning/nn/activation.hpp>
#include <deltaarray/learning/nn/train.hpp>
#include <deltaarray/learning/reps_dual.hpp>
#include <deltaarray/sim/faults.hpp>
#include <deltaarray/sim/rollout.hpp>
#include <deltaarray/tasks/multi_part_plan.hpp>
#include <deltaarray/tasks/wall_contacts.hpp>

#include <initializer_list>
#include <regex>
#include <set>
#include <string>

namespace {

template <typename Enum>
void expectSnakeTokens(std::initializer_list<Enum> values) {
  const std::regex token("[a-z][a-z0-9]*(_[a-z0-9]+)*");
  std::set<std::string> seen;
  for (Enum v : values) {
    const std::string name = toString(v);  // found by argument-dependent lookup
    EXPECT_TRUE(std::regex_match(name, token)) << "'" << name << "' is not a snake_case token";
    EXPECT_TRUE(seen.insert(name).second) << "'" << name << "' names two enumerators";
  }
}

}  // namespace

TEST(EnumNames, EveryToStringIsADistinctSnakeToken) {
  using namespace deltaarray;
  expectSnakeTokens({Reach::kOk, Reach::kOutOfReach, Reach::kJointLimit, Reach::kSingular});
  expectSnakeTokens({nn::TrainStatus::kCompleted, nn::TrainStatus::kTargetReached,
                     nn::TrainStatus::kDiverged, nn::TrainStatus::kStoppedByCallback});
  expectSnakeTokens(
      {nn::ActivationKind::kIdentity, nn::ActivationKind::kRelu, nn::ActivationKind::kTanh});
  expectSnakeTokens({RepsDualStatus::kConverged, RepsDualStatus::kConstraintInactive,
                     RepsDualStatus::kNoInformation, RepsDualStatus::kMaxIterations});
  expectSnakeTokens({FaultKind::kNone, FaultKind::kDead, FaultKind::kStuck, FaultKind::kWeak});
  expectSnakeTokens({RolloutStatus::kOk, RolloutStatus::kLeftArray, RolloutStatus::kTipped,
                     RolloutStatus::kDiverged, RolloutStatus::kTunnelled, RolloutStatus::kStopped});
  expectSnakeTokens({ContactSite::kSide, ContactSite::kTop, ContactSite::kBottom});
  expectSnakeTokens({PlanStatus::kSolved, PlanStatus::kInfeasibleStart, PlanStatus::kInfeasibleGoal,
                     PlanStatus::kBudget, PlanStatus::kDeadlock, PlanStatus::kInfeasiblePair,
                     PlanStatus::kInfeasibleGroup});
  expectSnakeTokens({PlanOrder::kLongestFirst, PlanOrder::kShortestFirst, PlanOrder::kGiven,
                     PlanOrder::kDependencies});
}
