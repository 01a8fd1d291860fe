// Multi-part plans (issue 28, item 3): conflict-free paths, the statuses, the bad input.

#include <gtest/gtest.h>

#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/geometry/shape_gap.hpp>
#include <deltaarray/grid/hex_grid.hpp>
#include <deltaarray/tasks/multi_part_plan.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using deltaarray::HexGrid;
using deltaarray::MultiPartPlan;
using deltaarray::MultiPartPlanOptions;
using deltaarray::PlanarShape;
using deltaarray::PlanPart;
using deltaarray::PlanStatus;
using deltaarray::Pose2;
using deltaarray::TaskRegion;

using PlanGrid16 = HexGrid<16, 16>;

/// The region where @p shape lies wholly on the 16 x 16 array at any heading.
TaskRegion planRegion16(const PlanarShape& shape) {
  return deltaarray::anyHeadingRegion(PlanGrid16(), deltaarray::ObjectSpec::shaped(shape), 0.0,
                                      "test_multi_part_plan");
}

PlanPart planPart16(const std::string& shape, const Pose2& start, const Pose2& goal) {
  const PlanarShape s = deltaarray::benchmarkShape(shape);
  return PlanPart{s, start, goal, planRegion16(s)};
}

/// Every 0.01 s until all parts rest, every pair keeps the clearance (within the swept
/// tolerance the plan promises) and never overlaps; every path ends at its goal.
void expectConflictFree(const std::vector<PlanPart>& parts, const MultiPartPlan& plan,
                        const MultiPartPlanOptions& o) {
  ASSERT_EQ(plan.paths.size(), parts.size());
  double end = 0.0;
  for (const auto& p : plan.paths)
    end = std::max(end, p.endTime());
  double smallest = std::numeric_limits<double>::infinity();
  for (double t = o.startTime; t <= end + 0.5; t += 0.01)
    for (std::size_t a = 0; a < parts.size(); ++a)
      for (std::size_t b = 0; b < a; ++b) {
        const deltaarray::ShapeGap g = deltaarray::shapeGap(
            parts[a].footprint, plan.paths[a].pose(t), parts[b].footprint, plan.paths[b].pose(t));
        ASSERT_FALSE(g.overlap) << "parts " << a << " and " << b << " overlap at t = " << t;
        smallest = std::min(smallest, g.distance);
        ASSERT_GE(g.distance, o.clearance - o.sweptTolerance - 1e-9)
            << "parts " << a << " and " << b << " at t = " << t;
      }
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Pose2 last = plan.paths[k].waypoints().back();
    EXPECT_LT((last.position() - parts[k].goal.position()).norm(), 1e-12) << "part " << k;
    EXPECT_LT(std::abs(deltaarray::symmetricHeadingError(parts[k].goal.yaw - last.yaw,
                                                         parts[k].footprint.symmetryOrder())),
              1e-9)
        << "part " << k;
    EXPECT_LE(plan.paths[k].maxLinearSpeed(), o.maxLinearSpeed) << "part " << k;
    EXPECT_LE(plan.paths[k].maxAngularSpeed(), o.maxAngularSpeed) << "part " << k;
    EXPECT_DOUBLE_EQ(plan.paths[k].startTime(), o.startTime);
  }
  EXPECT_GE(smallest, o.clearance - o.sweptTolerance - 1e-9);
}

/// Two blocks in one row of the 16 x 16 array, trading places.
std::vector<PlanPart> planSwapTask() {
  const PlanGrid16 grid;
  const double y = grid.bounds().center().y();
  return {planPart16("block", Pose2(0.16, y, 0.0), Pose2(0.44, y, 0.0)),
          planPart16("block", Pose2(0.44, y, 0.0), Pose2(0.16, y, 0.0))};
}

/// Four parts on the 16 x 16 array: two along rows in opposite directions, two along
/// columns across both rows' lanes.
std::vector<PlanPart> planLanesTask() {
  const PlanGrid16 grid;
  const deltaarray::Vec2 c = grid.bounds().center();
  return {planPart16("block", Pose2(c.x() - 0.2, c.y() - 0.1, 0.0),
                     Pose2(c.x() + 0.2, c.y() - 0.1, 0.0)),
          planPart16("hexagon", Pose2(c.x() + 0.2, c.y() + 0.1, 0.0),
                     Pose2(c.x() - 0.2, c.y() + 0.1, 0.0)),
          planPart16("disc", Pose2(c.x() - 0.06, c.y() + 0.14, 0.0),
                     Pose2(c.x() - 0.06, c.y() - 0.14, 0.0)),
          planPart16("triangle", Pose2(c.x() + 0.08, c.y() - 0.14, 0.0),
                     Pose2(c.x() + 0.08, c.y() + 0.14, 1.0))};
}

TEST(MultiPartPlan, TwoPartsSwappingAlongARowNeverCollide) {
  const std::vector<PlanPart> parts = planSwapTask();
  const MultiPartPlanOptions o;
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
  expectConflictFree(parts, plan, o);
  // Alone each goes straight: 0.28 m at 0.0375 m/s (two time steps of 0.25 s a half spacing).
  EXPECT_NEAR(plan.aloneTimes[0], 7.5, 1e-9);
  // The first in the order goes straight, the other round it (prioritized planning: a swap
  // in a row costs the second part a detour of a footprint and the clearance each way).
  const auto first = static_cast<std::size_t>(plan.order[0]);
  const auto second = static_cast<std::size_t>(plan.order[1]);
  EXPECT_DOUBLE_EQ(plan.paths[first].endTime(), plan.aloneTimes[first]);
  EXPECT_GT(plan.paths[second].endTime(), plan.aloneTimes[second] + 1.0);
  EXPECT_DOUBLE_EQ(plan.makespan, plan.paths[second].endTime());
}

TEST(MultiPartPlan, APartWhoseGoalIsAnothersStartWaitsForIt) {
  const PlanGrid16 grid;
  const double y = grid.bounds().center().y() - 0.08;
  // Part 0, a block, goes to part 1's start; part 1, a diamond standing on a corner (its
  // 195 mm diagonal along y), leaves upwards. Part 0 is 4 s from its goal alone, part 1 needs
  // 5 s to clear it (0.0523 + 0.0974 + 0.0375 m up): part 0 has to wait.
  const double x0 = 0.20;
  const double x1 = x0 + 0.5 * std::sqrt(deltaarray::kBenchmarkShapeArea) + 0.05625 + 0.0385;
  const std::vector<PlanPart> parts = {planPart16("block", Pose2(x0, y, 0.0), Pose2(x1, y, 0.0)),
                                       planPart16("diamond", Pose2(x1, y, 0.5 * deltaarray::kPi),
                                                  Pose2(x1, y + 0.2, 0.5 * deltaarray::kPi))};
  for (const auto order : {deltaarray::PlanOrder::kLongestFirst, deltaarray::PlanOrder::kGiven,
                           deltaarray::PlanOrder::kDependencies}) {
    MultiPartPlanOptions o;
    o.order = order;
    const MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
    ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
    expectConflictFree(parts, plan, o);
    // Longest first puts part 1 first (5.5 s against 4 s alone); so do the dependencies (part
    // 0's way alone ends at part 1's start: part 1 leaves first).
    if (order != deltaarray::PlanOrder::kGiven) {
      EXPECT_EQ(plan.order, (std::vector<int>{1, 0}));
      EXPECT_GT(plan.paths[0].endTime(), plan.aloneTimes[0] + 0.5);   // it waited
      EXPECT_DOUBLE_EQ(plan.paths[1].endTime(), plan.aloneTimes[1]);  // first: unhindered
    }
  }
}

TEST(MultiPartPlan, OverlappingStartsAreInfeasible) {
  std::vector<PlanPart> parts = planSwapTask();
  parts[1].start = Pose2(parts[0].start.x + 0.05, parts[0].start.y, 0.0);
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, MultiPartPlanOptions());
  EXPECT_EQ(plan.status, PlanStatus::kInfeasibleStart);
  EXPECT_EQ(plan.part, 1);
  EXPECT_NE(plan.message.find("part 1"), std::string::npos) << plan.message;
  EXPECT_NE(plan.message.find("overlap"), std::string::npos) << plan.message;
  EXPECT_TRUE(plan.paths.empty());
}

TEST(MultiPartPlan, GoalsCloserThanTheClearanceAreInfeasible) {
  std::vector<PlanPart> parts = planSwapTask();
  // Blocks side by side, 20 mm apart: no overlap, but less than the 37.5 mm clearance.
  const double side = std::sqrt(deltaarray::kBenchmarkShapeArea);
  parts[1].goal = Pose2(parts[0].goal.x - side - 0.02, parts[0].goal.y, 0.0);
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, MultiPartPlanOptions());
  EXPECT_EQ(plan.status, PlanStatus::kInfeasibleGoal);
  EXPECT_EQ(plan.part, 1);
  EXPECT_NE(plan.message.find("clearance"), std::string::npos) << plan.message;
  // And a goal off its region.
  parts = planSwapTask();
  parts[0].goal = Pose2(0.01, parts[0].goal.y, 0.0);
  EXPECT_EQ(deltaarray::planMultiPart(parts, MultiPartPlanOptions()).status,
            PlanStatus::kInfeasibleGoal);
}

TEST(MultiPartPlan, AnImpossibleLayoutIsANamedErrorBeforeAnythingRuns) {
  auto expectRefused = [](const std::vector<PlanPart>& parts, const std::string& what) {
    try {
      deltaarray::checkMultiPartTask(parts, PlanGrid16().spacing());
      ADD_FAILURE() << "accepted: " << what;
    } catch (const deltaarray::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("checkMultiPartTask"), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  EXPECT_NO_THROW(deltaarray::checkMultiPartTask(planSwapTask(), PlanGrid16().spacing()));
  std::vector<PlanPart> parts = planSwapTask();
  parts[1].goal = parts[0].goal;  // two parts given the same goal
  expectRefused(parts, "part 1: its goal");
  parts = planSwapTask();
  const double side = std::sqrt(deltaarray::kBenchmarkShapeArea);
  parts[1].goal = Pose2(parts[0].goal.x - side - 0.02, parts[0].goal.y, 0.0);
  expectRefused(parts, "closer than the clearance");
  parts = planSwapTask();
  parts[1].start = Pose2(parts[0].start.x + 0.05, parts[0].start.y, 0.0);
  expectRefused(parts, "overlap");
  parts = planSwapTask();
  parts[0].start = Pose2(0.01, parts[0].start.y, 0.0);
  expectRefused(parts, "outside its region");
  EXPECT_THROW(deltaarray::checkMultiPartTask({}, 0.01), deltaarray::invalid_argument);
  EXPECT_THROW(deltaarray::checkMultiPartTask(planSwapTask(), -0.01), deltaarray::invalid_argument);
}

TEST(MultiPartPlan, AGoalAtItsRegionsEdgeIsReached) {
  // A disc whose centre may come within half its radius of the array's outline, sent to the
  // top left corner (a random task of the measurement): the lattice nodes within one step of
  // the goal all lie outside its region, so the last move needs to come from further.
  const PlanarShape disc = deltaarray::benchmarkShape("disc");
  const TaskRegion region(PlanGrid16(), 0.5 * disc.boundingRadius(), TaskRegion::Shape::kDisc);
  const std::vector<PlanPart> parts = {PlanPart{disc, Pose2(0.495146, 0.0891906, 1.58297),
                                                Pose2(0.0242523, 0.452768, -0.373812), region}};
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, MultiPartPlanOptions());
  ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
  EXPECT_LT((plan.paths[0].waypoints().back().position() - parts[0].goal.position()).norm(), 1e-12);
}

TEST(MultiPartPlan, ATinyBudgetIsAStatusNamingThePart) {
  const std::vector<PlanPart> parts = planSwapTask();
  MultiPartPlanOptions o;
  o.maxExpansionsPerPart = 5;
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
  EXPECT_EQ(plan.status, PlanStatus::kBudget);
  EXPECT_EQ(plan.part, 0);
  EXPECT_NE(plan.message.find("part 0"), std::string::npos) << plan.message;
  EXPECT_LE(plan.expansions, 5);
  // The total budget too: enough for both parts alone, not for the plan together.
  o.maxExpansionsPerPart = 100000;
  o.maxExpansionsTotal = 2 * deltaarray::planMultiPart({parts[0]}, o).expansions + 10;
  const MultiPartPlan total = deltaarray::planMultiPart(parts, o);
  EXPECT_EQ(total.status, PlanStatus::kBudget);
  EXPECT_NE(total.message.find("total"), std::string::npos) << total.message;
  EXPECT_LE(total.expansions, o.maxExpansionsTotal);
}

TEST(MultiPartPlan, PartsThatCannotPassInACorridorAreProvenInfeasible) {
  // An array two rows high: the centres of discs kept 25 mm inside its outline lie on one
  // line (one lattice row), and two discs cannot trade places in any order.
  const HexGrid<2, 16> corridor;
  const TaskRegion strip(corridor, 0.025, TaskRegion::Shape::kDisc);
  const double y = strip.box().center().y();
  const PlanarShape disc = PlanarShape::circle(0.03, 0.01, 0.1);
  const std::vector<PlanPart> parts = {
      PlanPart{disc, Pose2(0.2, y, 0.0), Pose2(0.4, y, 0.0), strip},
      PlanPart{disc, Pose2(0.4, y, 0.0), Pose2(0.2, y, 0.0), strip}};
  ASSERT_FALSE(strip.contains(deltaarray::Vec2(0.3, y + 0.01875)));  // no second row
  // Without the joint repair: prioritized planning and the step-aside, a deadlock.
  MultiPartPlanOptions prioritized;
  prioritized.maxJointExpansions = 0;
  prioritized.orderSamples = 0;  // the first attempt's re-prioritizations alone
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, prioritized);
  EXPECT_EQ(plan.status, PlanStatus::kDeadlock) << plan.message;
  EXPECT_GE(plan.part, 0);
  EXPECT_NE(plan.message.find("part " + std::to_string(plan.part)), std::string::npos);
  EXPECT_EQ(plan.restarts, 2);  // each part was put first once, then the tries ran out
  // Alone each has its way along the line: 0.2 m in steps of 18.75 mm every 0.5 s.
  EXPECT_NEAR(plan.aloneTimes[0], 5.5, 1e-9);
  EXPECT_NEAR(plan.aloneTimes[1], 5.5, 1e-9);
  // The joint search of the pair exhausts its state space: a proof (on the lattice) that no
  // plan exists, not a deadlock; no re-prioritization after it.
  const MultiPartPlan proof = deltaarray::planMultiPart(parts, MultiPartPlanOptions());
  EXPECT_EQ(proof.status, PlanStatus::kInfeasiblePair) << proof.message;
  EXPECT_EQ(proof.part, 1);
  EXPECT_NE(proof.message.find("part 1 and part 0"), std::string::npos) << proof.message;
  EXPECT_EQ(proof.restarts, 0);
  EXPECT_TRUE(proof.paths.empty());
}

/// A random task of examples/many_parts (hex8_2parts, seed 1, task 5): a cross and a star on
/// the 8x8 array, the example's regions (the centre up to half its bounding radius off the
/// array), clearance and caps (60 % of simulatedPoseControl's 0.04 m/s for the largest
/// bounding radius).
std::vector<PlanPart> planTradeTask8(MultiPartPlanOptions& o) {
  using PlanGrid8 = HexGrid<8, 8>;
  auto part = [](const std::string& shape, const Pose2& start, const Pose2& goal) {
    const PlanarShape s = deltaarray::benchmarkShape(shape);
    return PlanPart{s, start, goal,
                    TaskRegion(PlanGrid8(), 0.5 * s.boundingRadius(), TaskRegion::Shape::kDisc)};
  };
  const std::vector<PlanPart> parts = {
      part("cross", Pose2(0.067386486647159016, 0.041900404441308103, -1.7096023615682632),
           Pose2(0.062363775235180371, 0.1431372062238464, 0.72933281053038845)),
      part("star", Pose2(0.23407129800702395, 0.095835045495969884, 0.11292881013360567),
           Pose2(0.21790833611490285, 0.042515373458351866, -1.9092178294352804))};
  o.clearance = PlanGrid8().spacing();
  double radius = 0.0;
  for (const PlanPart& p : parts)
    radius = std::max(radius, p.footprint.boundingRadius());
  o.maxLinearSpeed = 0.6 * 0.04;
  o.maxAngularSpeed = 0.6 * 0.04 / radius;
  return parts;
}

TEST(MultiPartPlan, TwoPartsInEachOthersWayAreSolvedJointly) {
  MultiPartPlanOptions o;
  const std::vector<PlanPart> parts = planTradeTask8(o);
  // Prioritized planning with the step-aside, in both orders: a deadlock (the example's
  // status for this task before the joint repair).
  MultiPartPlanOptions prioritized = o;
  prioritized.maxJointExpansions = 0;
  const MultiPartPlan before = deltaarray::planMultiPart(parts, prioritized);
  EXPECT_EQ(before.status, PlanStatus::kDeadlock) << before.message;
  // Searched jointly, the pair moves at once, around each other.
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
  EXPECT_EQ(plan.jointRepairs, 1);
  expectConflictFree(parts, plan, o);
  // The sweep's guarantee, between the whole paths: every instant keeps clearance - eta.
  long gaps = 0;
  EXPECT_TRUE(deltaarray::detail::pathsKeepClearance(parts[0].footprint, plan.paths[0],
                                                     parts[1].footprint, plan.paths[1], o, gaps));
  EXPECT_GE(plan.makespan, plan.longestAloneTime() - 1e-9);
  // Deterministic.
  const MultiPartPlan again = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(again.paths.size(), plan.paths.size());
  for (std::size_t k = 0; k < plan.paths.size(); ++k)
    EXPECT_EQ(again.paths[k].times(), plan.paths[k].times()) << "part " << k;
  EXPECT_EQ(again.expansions, plan.expansions);
}

TEST(MultiPartPlan, AJointSearchOutOfBudgetIsAStatusNamingThePart) {
  MultiPartPlanOptions o;
  const std::vector<PlanPart> parts = planTradeTask8(o);
  o.maxJointExpansions = 20;
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
  EXPECT_EQ(plan.status, PlanStatus::kBudget) << plan.message;
  ASSERT_GE(plan.part, 0);
  EXPECT_NE(plan.message.find("part " + std::to_string(plan.part)), std::string::npos)
      << plan.message;
  EXPECT_NE(plan.message.find("its joint search with part"), std::string::npos) << plan.message;
  EXPECT_EQ(plan.jointRepairs, 0);
  // Two parts: one joint search is the whole answer, not repeated in the other order.
  EXPECT_EQ(plan.restarts, 0);
  // The plan's total budget bounds the joint search too: one expansion short of the plan's.
  o.maxJointExpansions = MultiPartPlanOptions().maxJointExpansions;
  o.maxExpansionsTotal = deltaarray::planMultiPart(parts, o).expansions - 1;
  const MultiPartPlan total = deltaarray::planMultiPart(parts, o);
  EXPECT_EQ(total.status, PlanStatus::kBudget) << total.message;
  EXPECT_LE(total.expansions, o.maxExpansionsTotal);
}

TEST(MultiPartPlan, APartInTheWayStepsAsideWherePrioritizedPlanningDeadlocks) {
  // A random task of examples/many_parts (hex8_3parts, seed 1, task 17), the example's
  // regions (the centre up to half its bounding radius off the array) and clearance.
  using PlanGrid8 = HexGrid<8, 8>;
  auto part = [](const std::string& shape, const Pose2& start, const Pose2& goal) {
    const PlanarShape s = deltaarray::benchmarkShape(shape);
    return PlanPart{s, start, goal,
                    TaskRegion(PlanGrid8(), 0.5 * s.boundingRadius(), TaskRegion::Shape::kDisc)};
  };
  const std::vector<PlanPart> parts = {
      part("disc", Pose2(0.19454565462961512, 0.071614092352961151, -2.9006465968233037),
           Pose2(0.18865236935444879, 0.19393321232293204, -1.4845593623702269)),
      part("hexagon", Pose2(0.027306180377400367, 0.06218715939349323, 0.18382938410478422),
           Pose2(0.2246646304512489, 0.024664344934606772, -2.3175425067057334)),
      part("hexagon", Pose2(0.11023098049398272, 0.20017545374496065, -0.38492576786301713),
           Pose2(0.050528562181279969, 0.030028377855069763, -0.35528581474829268))};
  MultiPartPlanOptions o;
  o.clearance = PlanGrid8().spacing();
  // The example's caps: 60 % of simulatedPoseControl's (0.08 m/s, half for turning) for the
  // slowest-turning part (the largest bounding radius).
  double radius = 0.0;
  for (const PlanPart& p : parts)
    radius = std::max(radius, p.footprint.boundingRadius());
  o.maxLinearSpeed = 0.6 * 0.04;
  o.maxAngularSpeed = 0.6 * 0.04 / radius;
  o.maxJointExpansions = 0;  // the step-aside alone (the joint repair solves it too)
  o.maxGroupExpansions = 0;  // nor the group repair (it solves it too)
  o.orderSamples = 0;        // and no other first order (one of them solves it too)
  // The straight-line heuristic the case was found with (the lattice one's searches take
  // other paths of the same arrivals, on which prioritized planning solves it alone).
  o.heuristic = deltaarray::PlanHeuristic::kStraightLine;
  o.orderSamples = 0;  // and no other first order (one of them solves it too)
  // The straight-line heuristic the case was found with (the lattice one's searches take
  // other paths of the same arrivals, on which prioritized planning solves it alone).
  o.heuristic = deltaarray::PlanHeuristic::kStraightLine;
  // Prioritized planning alone, in every order it tries: a deadlock.
  MultiPartPlanOptions prioritized = o;
  prioritized.maxParkings = 0;
  const MultiPartPlan before = deltaarray::planMultiPart(parts, prioritized);
  EXPECT_EQ(before.status, PlanStatus::kDeadlock) << before.message;
  // With the step-aside repair a part parks out of another's way, then goes on.
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
  EXPECT_GE(plan.stepAsides, 1);
  expectConflictFree(parts, plan, o);
  EXPECT_GE(plan.makespan, plan.longestAloneTime() - 1e-9);
  // Deterministic, the repair too.
  const MultiPartPlan again = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(again.paths.size(), plan.paths.size());
  for (std::size_t k = 0; k < plan.paths.size(); ++k)
    EXPECT_EQ(again.paths[k].times(), plan.paths[k].times()) << "part " << k;
  EXPECT_EQ(again.expansions, plan.expansions);
}

TEST(MultiPartPlan, TheSameTaskGivesTheSamePaths) {
  const std::vector<PlanPart> parts = planLanesTask();
  const MultiPartPlanOptions o;
  const MultiPartPlan a = deltaarray::planMultiPart(parts, o);
  const MultiPartPlan b = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(a.status, PlanStatus::kSolved) << a.message;
  ASSERT_EQ(a.paths.size(), b.paths.size());
  for (std::size_t k = 0; k < a.paths.size(); ++k) {
    EXPECT_EQ(a.paths[k].times(), b.paths[k].times());
    ASSERT_EQ(a.paths[k].size(), b.paths[k].size());
    for (int w = 0; w < a.paths[k].size(); ++w) {
      EXPECT_EQ(a.paths[k].waypoint(w).x, b.paths[k].waypoint(w).x);
      EXPECT_EQ(a.paths[k].waypoint(w).y, b.paths[k].waypoint(w).y);
      EXPECT_EQ(a.paths[k].waypoint(w).yaw, b.paths[k].waypoint(w).yaw);
    }
  }
  EXPECT_EQ(a.expansions, b.expansions);
}

TEST(MultiPartPlan, FourPartsCrossingLanesOnA16x16Array) {
  const std::vector<PlanPart> parts = planLanesTask();
  MultiPartPlanOptions o;
  o.maxExpansionsTotal = 400000;  // the budget of the test: well under a second
  const MultiPartPlan plan = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
  expectConflictFree(parts, plan, o);
  EXPECT_GE(plan.makespan, plan.longestAloneTime() - 1e-9);
  // The column movers cross the row movers' lanes: some part has to give way.
  bool gaveWay = false;
  for (std::size_t k = 0; k < parts.size(); ++k)
    gaveWay = gaveWay || plan.paths[k].endTime() > plan.aloneTimes[k] + 0.5;
  EXPECT_TRUE(gaveWay);
  // Merged moves: a path is a few straight segments, not one per lattice step.
  for (const auto& p : plan.paths)
    EXPECT_LT(p.size(), 20);
}

TEST(MultiPartPlan, ReplanningFromMeasuredPosesStartsThere) {
  const std::vector<PlanPart> parts = planSwapTask();
  const MultiPartPlanOptions o;
  const MultiPartPlan first = deltaarray::planMultiPart(parts, o);
  ASSERT_TRUE(first.solved()) << first.message;
  // At t = 3 s part 0 lags 20 mm behind its plan; part 1 is on it.
  const double t = 3.0;
  const Pose2 lagging = first.paths[0].pose(t);
  const std::vector<Pose2> measured = {Pose2(lagging.x - 0.02, lagging.y, lagging.yaw),
                                       first.paths[1].pose(t)};
  const MultiPartPlan again = deltaarray::replanMultiPart(parts, measured, t, o);
  ASSERT_TRUE(again.solved()) << again.message;
  std::vector<PlanPart> from = parts;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    from[k].start = measured[k];
    EXPECT_EQ(again.paths[k].waypoint(0).x, measured[k].x);
    EXPECT_EQ(again.paths[k].waypoint(0).y, measured[k].y);
  }
  MultiPartPlanOptions at = o;
  at.startTime = t;
  expectConflictFree(from, again, at);
}

TEST(MultiPartPlan, BadInputThrowsNamingTheFunction) {
  const std::vector<PlanPart> parts = planSwapTask();
  auto throwsWith = [&](const std::vector<PlanPart>& p, const MultiPartPlanOptions& o,
                        const std::string& what) {
    try {
      deltaarray::planMultiPart(p, o);
      ADD_FAILURE() << "no throw for " << what;
    } catch (const deltaarray::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("planMultiPart"), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  MultiPartPlanOptions o;
  throwsWith({}, o, "at least one part");
  std::vector<PlanPart> nan = parts;
  nan[1].goal.yaw = std::nan("");
  throwsWith(nan, o, "finite");
  o.clearance = -0.01;
  throwsWith(parts, o, "clearance");
  o = MultiPartPlanOptions();
  o.maxLinearSpeed = 0.0;
  throwsWith(parts, o, "maxLinearSpeed");
  o = MultiPartPlanOptions();
  o.maxAngularSpeed = 0.0;
  throwsWith(parts, o, "maxAngularSpeed");
  o = MultiPartPlanOptions();
  o.positionStep = 0.0;
  throwsWith(parts, o, "positionStep");
  o = MultiPartPlanOptions();
  o.timeStep = 0.0;
  throwsWith(parts, o, "timeStep");
  o = MultiPartPlanOptions();
  o.headingStep = 0.0;
  throwsWith(parts, o, "headingStep");
  o = MultiPartPlanOptions();
  o.maxExpansionsPerPart = 0;
  throwsWith(parts, o, "maxExpansionsPerPart");
  o = MultiPartPlanOptions();
  o.maxParkings = -1;
  throwsWith(parts, o, "maxParkings");
  o = MultiPartPlanOptions();
  o.maxJointExpansions = -1;
  throwsWith(parts, o, "maxJointExpansions");
  EXPECT_THROW(deltaarray::replanMultiPart(parts, {Pose2()}, 1.0, MultiPartPlanOptions()),
               deltaarray::invalid_argument);
}

TEST(MultiPartPlan, FootprintShapeOfASpec) {
  const PlanarShape plate = deltaarray::ObjectSpec::cuboid(0.1, 0.06, 0.01, 0.1).footprintShape();
  EXPECT_EQ(plate.symmetryOrder(), 2);
  EXPECT_NEAR(plate.area(), 0.006, 1e-15);
  EXPECT_TRUE(deltaarray::ObjectSpec::disk(0.05, 0.01, 0.1).footprintShape().isCircle());
  EXPECT_EQ(deltaarray::ObjectSpec::shaped(deltaarray::benchmarkShape("star"))
                .footprintShape()
                .symmetryOrder(),
            5);
}

}  // namespace
