// The multi-part planner's searches (issue 28, item 3): the lattice heuristic against plain
// Dijkstra, the order samples.

#include <gtest/gtest.h>

#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/grid/hex_grid.hpp>
#include <deltaarray/tasks/multi_part_plan.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace {

using deltaarray::MultiPartPlan;
using deltaarray::MultiPartPlanOptions;
using deltaarray::PlanarShape;
using deltaarray::PlanHeuristic;
using deltaarray::PlanPart;
using deltaarray::PlanStatus;
using deltaarray::Pose2;
using deltaarray::PosePath;
using deltaarray::ReservedPart;
using deltaarray::TaskRegion;

using SearchGrid8 = deltaarray::HexGrid<8, 8>;

/// @p shape on the 8x8 array, its centre up to half its bounding radius off it (many_parts'
/// regions).
PlanPart searchPart8(const std::string& shape, const Pose2& start, const Pose2& goal) {
  const PlanarShape s = deltaarray::benchmarkShape(shape);
  return PlanPart{s, start, goal,
                  TaskRegion(SearchGrid8(), 0.5 * s.boundingRadius(), TaskRegion::Shape::kDisc)};
}

/// many_parts' clearance and caps on the 8x8 array for @p parts (60 % of simulatedPoseControl's
/// 0.04 m/s, and of 0.04 m/s over the largest bounding radius).
MultiPartPlanOptions searchOptions8(const std::vector<PlanPart>& parts) {
  MultiPartPlanOptions o;
  o.clearance = SearchGrid8().spacing();
  double radius = 0.0;
  for (const PlanPart& p : parts)
    radius = std::max(radius, p.footprint.boundingRadius());
  o.maxLinearSpeed = 0.6 * 0.04;
  o.maxAngularSpeed = 0.6 * 0.04 / radius;
  return o;
}

TEST(PlanSearch, TheLatticeHeuristicFindsDijkstrasEarliestArrival) {
  // A hexagon crossing the array along x, between its region's ends, while a small disc
  // crosses its way upwards, at the middle row at 5 s, when the hexagon alone would pass
  // there: the hexagon has to wait or go round. Every heuristic is admissible, so each A* returns
  // the earliest arrival Dijkstra (no heuristic) finds; an overestimate or a wrong table index
  // would return a later one, or none.
  const deltaarray::Vec2 c = SearchGrid8().bounds().center();
  const TaskRegion region = searchPart8("hexagon", Pose2(), Pose2()).region;
  double x0 = c.x();  // the region's ends along the middle row, 1 cm inside
  while (region.contains(deltaarray::Vec2(x0 - 0.011, c.y())))
    x0 -= 0.001;
  double x1 = c.x();
  while (region.contains(deltaarray::Vec2(x1 + 0.011, c.y())))
    x1 += 0.001;
  const double xd = x0 + 0.7 * (x1 - x0);  // the disc's way: clear of the hexagon's start
  const std::vector<ReservedPart> reserved = {ReservedPart{
      PlanarShape::circle(0.005, 0.01, 0.1),
      PosePath({Pose2(xd, c.y() - 0.2, 0.0), Pose2(xd, c.y() + 0.2, 0.0)}, {0.0, 10.0})}};
  const PlanPart part = searchPart8("hexagon", Pose2(x0, c.y(), 0.3), Pose2(x1, c.y(), -0.4));
  ASSERT_GT(x1 - x0, 0.15);  // far enough apart to meet the disc on the way
  MultiPartPlanOptions o = searchOptions8({part});
  o.maxExpansionsPerPart = 1000000;  // Dijkstra expands every state earlier than the arrival
  long expansions[3] = {0, 0, 0};
  double arrival[3] = {0.0, 0.0, 0.0};
  double alone[3] = {0.0, 0.0, 0.0};
  const PlanHeuristic heuristics[3] = {PlanHeuristic::kLattice, PlanHeuristic::kStraightLine,
                                       PlanHeuristic::kNone};
  for (int h = 0; h < 3; ++h) {
    o.heuristic = heuristics[h];
    const MultiPartPlan around = deltaarray::planPartAround(part, reserved, o);
    ASSERT_EQ(around.status, PlanStatus::kSolved) << around.message;
    arrival[h] = around.makespan;
    expansions[h] = around.expansions;
    const MultiPartPlan free = deltaarray::planPartAround(part, {}, o);
    ASSERT_EQ(free.status, PlanStatus::kSolved) << free.message;
    alone[h] = free.makespan;
  }
  EXPECT_DOUBLE_EQ(arrival[0], arrival[2]);
  EXPECT_DOUBLE_EQ(arrival[1], arrival[2]);
  EXPECT_GT(arrival[0], alone[0] + 0.5);  // the block was in the way
  // Alone, the lattice table's time from the start is the arrival itself (exact).
  EXPECT_DOUBLE_EQ(alone[0], alone[2]);
  EXPECT_DOUBLE_EQ(alone[1], alone[2]);
  o.heuristic = PlanHeuristic::kLattice;
  const std::vector<deltaarray::detail::PlanReservation> none;
  const deltaarray::detail::PartSearch table(part, o, none);
  const auto& d = table.distances();
  const long startSteps = d.toGo[static_cast<std::size_t>((0 - d.j0) * d.ni + (0 - d.i0)) *
                                 static_cast<std::size_t>(d.period)];
  EXPECT_DOUBLE_EQ(static_cast<double>(startSteps) * o.timeStep, alone[2]);
  // The better the bound, the fewer states expanded on the way.
  EXPECT_LT(expansions[0], expansions[1]);
  EXPECT_LT(expansions[1], expansions[2]);
}

/// Three parts on the 8x8 array (many_parts hex8_3parts, seed 1, task 17): a disc and two
/// hexagons, whose first order's plan makes one wait longer than another order's.
std::vector<PlanPart> sampleTask8() {
  return {
      searchPart8("disc", Pose2(0.19454565462961512, 0.071614092352961151, -2.9006465968233037),
                  Pose2(0.18865236935444879, 0.19393321232293204, -1.4845593623702269)),
      searchPart8("hexagon", Pose2(0.027306180377400367, 0.06218715939349323, 0.18382938410478422),
                  Pose2(0.2246646304512489, 0.024664344934606772, -2.3175425067057334)),
      searchPart8("hexagon", Pose2(0.11023098049398272, 0.20017545374496065, -0.38492576786301713),
                  Pose2(0.050528562181279969, 0.030028377855069763, -0.35528581474829268))};
}

TEST(PlanSearch, OrderSamplesKeepTheSmallestMakespanDeterministically) {
  const std::vector<PlanPart> parts = sampleTask8();
  MultiPartPlanOptions first = searchOptions8(parts);
  first.orderSamples = 0;
  const MultiPartPlan one = deltaarray::planMultiPart(parts, first);
  ASSERT_EQ(one.status, PlanStatus::kSolved) << one.message;
  EXPECT_EQ(one.orderSamples, 0);
  EXPECT_EQ(one.bestSample, -1);
  const MultiPartPlanOptions o = searchOptions8(parts);
  const MultiPartPlan best = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(best.status, PlanStatus::kSolved) << best.message;
  EXPECT_GE(best.orderSamples, 1);
  EXPECT_GE(best.bestSample, 0);                              // a sample's plan was kept
  EXPECT_LT(best.makespan, one.makespan - 0.5 * o.timeStep);  // at least a time step sooner
  EXPECT_GE(best.makespan, best.longestAloneTime() - 1e-9);
  EXPECT_GT(best.expansions, one.expansions);  // the samples' searches are counted
  // Conflict-free as every plan: every pair at least the clearance apart (within eta).
  for (std::size_t a = 0; a < parts.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) {
      long gaps = 0;
      EXPECT_TRUE(deltaarray::detail::pathsKeepClearance(
          parts[a].footprint, best.paths[a], parts[b].footprint, best.paths[b], o, gaps))
          << a << " " << b;
    }
  // Seeded: the same seed gives the same plan.
  const MultiPartPlan again = deltaarray::planMultiPart(parts, o);
  ASSERT_EQ(again.paths.size(), best.paths.size());
  for (std::size_t k = 0; k < best.paths.size(); ++k)
    EXPECT_EQ(again.paths[k].times(), best.paths[k].times()) << "part " << k;
  EXPECT_EQ(again.expansions, best.expansions);
  EXPECT_EQ(again.order, best.order);
  // No sample budget: the first attempt's plan.
  MultiPartPlanOptions starved = o;
  starved.maxSampleExpansions = 0;
  const MultiPartPlan noSamples = deltaarray::planMultiPart(parts, starved);
  EXPECT_EQ(noSamples.orderSamples, 0);
  EXPECT_DOUBLE_EQ(noSamples.makespan, one.makespan);
}

TEST(PlanSearch, RefusesBadSampleOptionsNamingItself) {
  const std::vector<PlanPart> parts = sampleTask8();
  MultiPartPlanOptions o = searchOptions8(parts);
  o.orderSamples = -1;
  EXPECT_THROW(deltaarray::planMultiPart(parts, o), deltaarray::invalid_argument);
  o = searchOptions8(parts);
  o.sampleAboveRatio = 0.5;
  EXPECT_THROW(deltaarray::planMultiPart(parts, o), deltaarray::invalid_argument);
  o = searchOptions8(parts);
  o.maxExpansionsPerSample = 0;
  EXPECT_THROW(deltaarray::planMultiPart(parts, o), deltaarray::invalid_argument);
  o = searchOptions8(parts);
  o.heuristic = static_cast<deltaarray::PlanHeuristic>(7);  // no such heuristic
  EXPECT_THROW(deltaarray::planMultiPart(parts, o), deltaarray::invalid_argument);
  o = searchOptions8(parts);
  o.maxSampleExpansions = -1;
  try {
    deltaarray::planMultiPart(parts, o);
    ADD_FAILURE() << "no throw";
  } catch (const deltaarray::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planMultiPart"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("maxSampleExpansions"), std::string::npos) << e.what();
  }
}

}  // namespace
