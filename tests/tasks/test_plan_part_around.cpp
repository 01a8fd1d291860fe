// planPartAround (issue 28, item 5(c)'s stream): a part planned around fixed reservations.

#include <gtest/gtest.h>

#include <deltaarray/core/error.hpp>
#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/geometry/shape_gap.hpp>
#include <deltaarray/grid/hex_grid.hpp>
#include <deltaarray/tasks/multi_part_plan.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

using deltaarray::MultiPartPlan;
using deltaarray::MultiPartPlanOptions;
using deltaarray::PlanarShape;
using deltaarray::PlanPart;
using deltaarray::PlanStatus;
using deltaarray::Pose2;
using deltaarray::PosePath;
using deltaarray::ReservedPart;

using AroundGrid = deltaarray::HexGrid<16, 16>;

PlanPart aroundPart(const std::string& shape, const Pose2& start, const Pose2& goal) {
  const PlanarShape s = deltaarray::benchmarkShape(shape);
  return PlanPart{s, start, goal,
                  deltaarray::anyHeadingRegion(AroundGrid(), deltaarray::ObjectSpec::shaped(s), 0.0,
                                               "test_plan_part_around")};
}

/// The smallest gap between @p part along @p path and each reserved part, every 0.01 s until
/// all rest (a negative value: an overlap).
double smallestGapAround(const PlanarShape& shape, const PosePath& path,
                         const std::vector<ReservedPart>& reserved) {
  double end = path.endTime();
  for (const ReservedPart& r : reserved)
    end = std::max(end, r.path.endTime());
  double smallest = 1e9;
  for (double t = path.startTime(); t <= end + 0.5; t += 0.01)
    for (const ReservedPart& r : reserved) {
      const deltaarray::ShapeGap g =
          deltaarray::shapeGap(shape, path.pose(t), r.footprint, r.path.pose(t));
      smallest = std::min(smallest, g.overlap ? -1.0 : g.distance);
    }
  return smallest;
}

/// A block crossing the array's middle along x; the new part crosses its way along y.
struct Crossing {
  std::vector<ReservedPart> reserved;
  PlanPart part;
};

Crossing crossing() {
  const deltaarray::Vec2 c = AroundGrid().bounds().center();
  const PlanarShape block = deltaarray::benchmarkShape("block");
  // The block passes the middle at t = 5 s (0.4 m in 10 s), the new part would reach it alone
  // after 0.15 / 0.04 = 3.75 s and stay there 2.6 s in its footprints' way.
  PosePath path({Pose2(c.x() - 0.2, c.y(), 0.0), Pose2(c.x() + 0.2, c.y(), 0.0)}, {0.0, 10.0});
  return {{ReservedPart{block, path}},
          aroundPart("triangle", Pose2(c.x(), c.y() - 0.15, 0.0), Pose2(c.x(), c.y() + 0.15, 0.0))};
}

TEST(PlanPartAround, APartCrossingAReservedWayKeepsTheClearance) {
  const Crossing x = crossing();
  MultiPartPlanOptions o;
  // Alone, the straight path runs into the block: the test means something.
  const MultiPartPlan alone = deltaarray::planPartAround(x.part, {}, o);
  ASSERT_EQ(alone.status, PlanStatus::kSolved) << alone.message;
  ASSERT_LT(smallestGapAround(x.part.footprint, alone.paths[0], x.reserved), 0.0);

  const MultiPartPlan plan = deltaarray::planPartAround(x.part, x.reserved, o);
  ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
  ASSERT_EQ(plan.paths.size(), 1u);
  EXPECT_GE(smallestGapAround(x.part.footprint, plan.paths[0], x.reserved),
            o.clearance - o.sweptTolerance - 1e-9);
  EXPECT_LT((plan.paths[0].waypoints().back().position() - x.part.goal.position()).norm(), 1e-12);
  EXPECT_GT(plan.paths[0].endTime(), alone.paths[0].endTime());  // it waited or went round
  EXPECT_DOUBLE_EQ(plan.makespan, plan.paths[0].endTime());
  EXPECT_LE(plan.paths[0].maxLinearSpeed(), o.maxLinearSpeed);
}

TEST(PlanPartAround, PlansFromTheStartTimeAroundAPathBegunBefore) {
  Crossing x = crossing();
  MultiPartPlanOptions o;
  o.startTime = 2.0;  // the block has been moving 2 s: it is 0.08 m on its way
  const MultiPartPlan plan = deltaarray::planPartAround(x.part, x.reserved, o);
  ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
  EXPECT_DOUBLE_EQ(plan.paths[0].startTime(), 2.0);
  EXPECT_GE(smallestGapAround(x.part.footprint, plan.paths[0], x.reserved),
            o.clearance - o.sweptTolerance - 1e-9);
}

TEST(PlanPartAround, AGoalTakenForEverIsADeadlockAndAStartTooCloseIsInfeasible) {
  Crossing x = crossing();
  MultiPartPlanOptions o;
  // The block rests at the new part's goal for ever after its path.
  x.reserved[0].path = PosePath({Pose2(x.part.goal.position(), 0.0), x.part.goal}, {0.0, 1.0});
  const MultiPartPlan taken = deltaarray::planPartAround(x.part, x.reserved, o);
  EXPECT_EQ(taken.status, PlanStatus::kDeadlock);
  EXPECT_EQ(taken.part, 0);
  EXPECT_TRUE(taken.paths.empty());
  EXPECT_NE(taken.message.find("reserved"), std::string::npos) << taken.message;

  // A start within the clearance of the reserved part at the start time.
  x.reserved[0].path = PosePath({Pose2(x.part.start.x + 0.1, x.part.start.y, 0.0),
                                 Pose2(x.part.start.x + 0.3, x.part.start.y, 0.0)},
                                {0.0, 10.0});
  const MultiPartPlan close = deltaarray::planPartAround(x.part, x.reserved, o);
  EXPECT_EQ(close.status, PlanStatus::kInfeasibleStart);
  EXPECT_NE(close.message.find("reserved part 0"), std::string::npos) << close.message;
  // Later, the part has gone by: the start is clear.
  o.startTime = 9.0;
  EXPECT_EQ(deltaarray::planPartAround(x.part, x.reserved, o).status, PlanStatus::kSolved);
}

TEST(PlanPartAround, RefusesBadOptionsNamingItself) {
  const Crossing x = crossing();
  MultiPartPlanOptions o;
  o.clearance = -1.0;
  try {
    (void)deltaarray::planPartAround(x.part, x.reserved, o);
    FAIL() << "expected invalid_argument";
  } catch (const deltaarray::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planPartAround"), std::string::npos) << e.what();
  }
}

}  // namespace
