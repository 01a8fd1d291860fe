// The group repair of multi-part plans (issue 28, item 3): three parts that must move at once,
// searched jointly (detail::JointSearch over three parts' joint lattice state).

#include <gtest/gtest.h>

#include <deltaarray/grid/hex_grid.hpp>
#include <deltaarray/tasks/multi_part_plan.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace {

/// Three discs (20 mm) at the corners of a triangle (30 mm from its centre: 12 mm apart, the
/// clearance 10 mm) in the middle of a 4 x 4 array whose centres keep 25 mm inside the outline,
/// each going to the next one's start: a rotation. Any part planned around a fixed path of
/// another finds its goal held or its way shut, and so does any pair around the third: only
/// the three moving at once get round.
std::vector<deltaarray::PlanPart> groupRotationTask() {
  const deltaarray::HexGrid<4, 4> grid;
  const deltaarray::TaskRegion region(grid, 0.025, deltaarray::TaskRegion::Shape::kDisc);
  const deltaarray::Vec2 c = region.box().center();
  const deltaarray::PlanarShape disc = deltaarray::PlanarShape::circle(0.02, 0.01, 0.1);
  const double rho = 0.03;
  std::vector<deltaarray::PlanPart> parts;
  for (int k = 0; k < 3; ++k) {
    const double a = deltaarray::kTwoPi * k / 3.0 + 0.3;
    const double b = deltaarray::kTwoPi * (k + 1) / 3.0 + 0.3;
    parts.push_back(deltaarray::PlanPart{
        disc, deltaarray::Pose2(c.x() + rho * std::cos(a), c.y() + rho * std::sin(a), 0.0),
        deltaarray::Pose2(c.x() + rho * std::cos(b), c.y() + rho * std::sin(b), 0.0), region});
  }
  return parts;
}

deltaarray::MultiPartPlanOptions groupRotationOptions() {
  deltaarray::MultiPartPlanOptions o;
  o.clearance = 0.01;
  return o;
}

TEST(GroupRepair, ThreePartsThatMustMoveAtOnceAreSolvedAsAGroup) {
  const std::vector<deltaarray::PlanPart> parts = groupRotationTask();
  const deltaarray::MultiPartPlanOptions o = groupRotationOptions();
  // Without the group repair: every order, step-aside and pair repair fails.
  deltaarray::MultiPartPlanOptions pairs = o;
  pairs.maxGroupExpansions = 0;
  const deltaarray::MultiPartPlan before = deltaarray::planMultiPart(parts, pairs);
  EXPECT_FALSE(before.solved());
  EXPECT_EQ(before.status, deltaarray::PlanStatus::kDeadlock) << before.message;
  EXPECT_EQ(before.groupRepairs, 0);
  // The three searched jointly.
  const deltaarray::MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(plan.status, deltaarray::PlanStatus::kSolved) << plan.message;
  EXPECT_GE(plan.groupRepairs, 1);
  ASSERT_EQ(plan.paths.size(), 3u);
  // The sweep's guarantee between every pair of whole paths (clearance - sweptTolerance at
  // every instant), each ending at its goal within the caps.
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      long gaps = 0;
      EXPECT_TRUE(deltaarray::detail::pathsKeepClearance(
          parts[a].footprint, plan.paths[a], parts[b].footprint, plan.paths[b], o, gaps))
          << "parts " << a << " and " << b;
    }
    const deltaarray::Pose2 last = plan.paths[a].waypoints().back();
    EXPECT_LT((last.position() - parts[a].goal.position()).norm(), 1e-12) << "part " << a;
    EXPECT_LE(plan.paths[a].maxLinearSpeed(), o.maxLinearSpeed) << "part " << a;
    EXPECT_LE(plan.paths[a].maxAngularSpeed(), o.maxAngularSpeed) << "part " << a;
  }
  EXPECT_GE(plan.makespan, plan.longestAloneTime() - 1e-9);
  // Deterministic.
  const deltaarray::MultiPartPlan again = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(again.paths.size(), plan.paths.size());
  for (std::size_t k = 0; k < plan.paths.size(); ++k) {
    EXPECT_EQ(again.paths[k].times(), plan.paths[k].times()) << "part " << k;
    for (std::size_t w = 0; w < plan.paths[k].waypoints().size(); ++w)
      EXPECT_EQ(again.paths[k].waypoints()[w].x, plan.paths[k].waypoints()[w].x) << "part " << k;
  }
  EXPECT_EQ(again.expansions, plan.expansions);
  EXPECT_EQ(again.order, plan.order);
}

TEST(GroupRepair, AGroupSearchOutOfBudgetIsAStatusNamingTheGroup) {
  const std::vector<deltaarray::PlanPart> parts = groupRotationTask();
  deltaarray::MultiPartPlanOptions o = groupRotationOptions();
  o.maxGroupExpansions = 1;
  const deltaarray::MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
  EXPECT_EQ(plan.status, deltaarray::PlanStatus::kBudget) << plan.message;
  EXPECT_NE(plan.message.find("its group search with parts 0, 1 and 2"), std::string::npos)
      << plan.message;
  EXPECT_NE(plan.message.find("maxGroupExpansions"), std::string::npos) << plan.message;
  EXPECT_TRUE(plan.paths.empty());
}

TEST(GroupRepair, ANegativeGroupBudgetIsRefused) {
  deltaarray::MultiPartPlanOptions o = groupRotationOptions();
  o.maxGroupExpansions = -1;
  try {
    deltaarray::planMultiPart(groupRotationTask(), o);
    FAIL() << "expected invalid_argument";
  } catch (const deltaarray::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planMultiPart"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("maxGroupExpansions"), std::string::npos) << e.what();
  }
}

}  // namespace
