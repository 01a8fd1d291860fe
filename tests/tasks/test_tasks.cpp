// Task sampling, parallel execution, summaries and wall sampling (engine-agnostic parts).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/tasks/tasks.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;

TEST(Summarize, MeanStdAndFailuresCountedApart) {
  const auto s = da::summarize({1.0, 2.0, 3.0, 4.0, da::test::kNaN}, 2);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.failed, 2);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.stddev, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  const auto single = da::summarize({3.0});
  EXPECT_TRUE(std::isnan(single.stddev));  // unknown, not zero
  EXPECT_TRUE(std::isnan(da::summarize({}).mean));
}

TEST(Summarize, MeanStdFormatsScaledValues) {
  const auto s = da::summarize({1.0, 3.0});
  EXPECT_EQ(da::meanStd(s, 0.5), "1.000 ± 0.707");
  EXPECT_EQ(da::meanStd(s, 1.0, 1), "2.0 ± 1.4");
  EXPECT_EQ(da::meanStd(da::summarize({}, 3)), "nan ± nan");
}

TEST(TranslationTasks, SampledInsideTheRegionDeterministicAndApart) {
  const da::HexGrid<8, 8> grid;
  const da::TaskRegion region(grid, 0.06);
  const auto tasks = da::sampleTasks(region, 50, 7, 0.05);
  ASSERT_EQ(tasks.size(), 50u);
  for (const auto& t : tasks) {
    EXPECT_TRUE(region.contains(t.start));
    EXPECT_TRUE(region.contains(t.goal));
    EXPECT_GE((t.goal - t.start).norm(), 0.05);
    EXPECT_TRUE(grid.cellContaining(t.goal).has_value());
  }
  const auto again = da::sampleTasks(region, 50, 7, 0.05);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    EXPECT_EQ(tasks[k].start, again[k].start);
    EXPECT_EQ(tasks[k].seed, again[k].seed);
  }
  // The first tasks do not change when more are drawn.
  const auto more = da::sampleTasks(region, 80, 7, 0.05);
  EXPECT_EQ(more[49].goal, tasks[49].goal);
  EXPECT_NE(da::sampleTasks(region, 1, 8)[0].start, tasks[0].start);
}

TEST(TranslationTasks, RejectsBadInput) {
  const da::HexGrid<8, 8> grid;
  da::test::expectInvalid([&] { da::TaskRegion(grid, 0.5); },
                          "TaskRegion: margin 0.5 m leaves no room");
  da::test::expectInvalid([&] { da::TaskRegion(grid, -0.01); }, "TaskRegion: margin");
  const da::TaskRegion region(grid, 0.05);
  da::test::expectInvalid([&] { da::sampleTasks(region, -3, 1); }, "sampleTasks: n");
  da::test::expectInvalid([&] { da::sampleTasks(region, 3, 1, 10.0); }, "too large");
  da::test::expectInvalid([&] { da::checkOnArray(grid, Vec2(1.0, 1.0), "Task", "goal"); },
                          "Task: goal must lie on the array, got (1, 1) m; the array spans (");
  EXPECT_NO_THROW(da::checkOnArray(grid, grid.center(10), "Task", "goal"));
}

namespace {
// The translate example's draw for seeds 0-199 on @p Grid: a cuboid of nine cells' area,
// start and goal at least two spacings apart in the region of its circumradius + 5 mm. Every
// start and goal must keep the whole footprint on the array at any heading (the check
// translate applies to --start and --goal), and the same seed must give the same task; in the
// region of its half-side + 5 mm, at heading 0.
template <typename Grid>
void expectDrawnFootprintsOnTheArray() {
  const Grid grid(Grid::kDefaultSpacing);
  const double side = std::sqrt(9.0 * grid.cellArea());
  const da::ObjectSpec obj = da::ObjectSpec::cuboid(side, side, 0.010, 0.10);
  const da::TaskRegion region(grid, obj.footprintCircumradius() + 0.005,
                              da::TaskRegion::Shape::kDisc);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto task = da::sampleTasks(region, 1, seed, 2.0 * grid.spacing())[0];
    for (int h = 0; h < 16; ++h) {
      const double yaw = h * da::kPi / 8.0;
      EXPECT_NO_THROW(
          da::checkFootprintOnArray(grid, obj, da::Pose2(task.start, yaw), "test", "start"))
          << "seed " << seed;
      EXPECT_NO_THROW(
          da::checkFootprintOnArray(grid, obj, da::Pose2(task.goal, yaw), "test", "goal"))
          << "seed " << seed;
    }
    const auto again = da::sampleTasks(region, 1, seed, 2.0 * grid.spacing())[0];
    EXPECT_EQ(again.start, task.start);
    EXPECT_EQ(again.goal, task.goal);
    EXPECT_EQ(again.seed, task.seed);
  }
  // The experiments that keep the object axis-aligned (attractor_accuracy, hybrid_walls) take
  // its half-side plus 5 mm.
  const da::TaskRegion aligned(grid, 0.5 * side + 0.005);
  for (const auto& t : da::sampleTasks(aligned, 200, 1, 2.0 * grid.spacing())) {
    EXPECT_NO_THROW(da::checkFootprintOnArray(grid, obj, da::Pose2(t.start, 0.0), "test", "start"));
    EXPECT_NO_THROW(da::checkFootprintOnArray(grid, obj, da::Pose2(t.goal, 0.0), "test", "goal"));
  }
}
}  // namespace

TEST(TaskRegion, EveryDrawnTaskKeepsTheFootprintOnAHexOrSquareArray) {
  expectDrawnFootprintsOnTheArray<da::HexGrid<8, 8>>();
  expectDrawnFootprintsOnTheArray<da::SquareGrid<8, 8>>();
}

// Where an object first meets the array (translate, faultConditionTasks): one that fits at
// every heading gets the region its disc keeps on the array; one that does not is refused
// by name, with its footprint and the array, before anything is drawn or run.
TEST(AnyHeadingRegion, TheRegionOfAnObjectThatFitsAndANamedErrorForOneThatDoesNot) {
  const da::HexGrid<8, 8> grid;
  const da::ObjectSpec star = da::ObjectSpec::shaped(da::benchmarkShape("star"));
  const da::TaskRegion region = da::anyHeadingRegion(grid, star, 0.005, "here");
  EXPECT_EQ(region.margin(), star.footprintCircumradius() + 0.005);
  EXPECT_EQ(region.shape(), da::TaskRegion::Shape::kDisc);
  EXPECT_TRUE(region.contains(grid.bounds().center()));
  // Larger than the array: TaskRegion refused only its margin, naming neither the object nor
  // the caller.
  da::Polygon2 square(2, 4);
  square << -0.3, 0.3, 0.3, -0.3, -0.3, -0.3, 0.3, 0.3;
  const da::ObjectSpec large = da::ObjectSpec::shaped(da::PlanarShape::polygon(square, 0.01, 0.1));
  const std::string m =
      da::test::thrownMessage([&] { da::anyHeadingRegion(grid, large, 0.005, "translate"); });
  EXPECT_EQ(m.rfind("translate: the object's polygon footprint of 4 vertices (area 0.36 m^2, "
                    "bounding radius 0.424264 m) does not fit on the array of 64 deltas (spacing "
                    "0.0375 m, spanning",
                    0),
            0u)
      << m;
  EXPECT_NE(
      m.find("at every heading: expected a point of the array with the disc of its "
             "bounding radius 0.424264 m + clearance 0.005 m about it on the array, got none"),
      std::string::npos)
      << m;
  // Inside the bounding box, not on the array: the hex rows' zigzag leaves no point with this
  // disc on it. TaskRegion took it and every draw failed; now it is refused where it is built.
  const double r = 0.5 * grid.bounds().sizes().minCoeff() - 1e-4;
  const da::ObjectSpec disk = da::ObjectSpec::disk(r, 0.01, 0.1);
  const da::TaskRegion empty(grid, r, da::TaskRegion::Shape::kDisc);
  da::Rng rng(1);
  da::test::expectInvalid([&] { empty.sample(rng); }, "got none in 10000 draws");
  da::test::expectInvalid([&] { da::anyHeadingRegion(grid, disk, 0.0, "here"); },
                          "here: the object's disk footprint of radius");
  da::test::expectInvalid([&] { da::anyHeadingRegion(grid, star, -0.001, "here"); },
                          "here: clearance (m) must be finite and >= 0, got -0.001");
  // The fault-condition tasks draw from it.
  da::test::expectInvalid([&] { da::faultConditionTasks(grid, large, da::FaultSet(64), 3, 1); },
                          "faultConditionTasks: the object's polygon footprint of 4 vertices");
}

TEST(TaskRegion, ExcludesTheBoxCornersAHexArraysZigzagLeavesOff) {
  const da::HexGrid<8, 8> grid;
  const double margin = 0.02;
  const da::TaskRegion region(grid, margin);
  EXPECT_EQ(region.margin(), margin);
  const da::TaskRegion disc(grid, margin, da::TaskRegion::Shape::kDisc);
  // A point is in the region exactly when its square (disc) is on the array: probe a lattice
  // of points against 64 points of the rim.
  int inside = 0, outside = 0, insideDisc = 0;
  const da::Box2 box = region.box();
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const Vec2 p = box.min() + (box.max() - box.min()).cwiseProduct(Vec2(i, j) / 40.0);
      bool rimOn = true;
      for (int k = 0; k < 64; ++k) {
        const double u = -1.0 + (k % 16) / 8.0;  // each side from one corner to the next
        const Vec2 side[4] = {Vec2(u, -1), Vec2(1, u), Vec2(-u, 1), Vec2(-1, -u)};
        rimOn = rimOn && grid.cellContaining(p + margin * side[k / 16]);
      }
      if (region.contains(p)) {
        ++inside;
        EXPECT_TRUE(rimOn) << p.transpose();
      } else {
        ++outside;
      }
      bool discOn = true;
      for (int k = 0; k < 64; ++k) {
        const double a = k * da::kTwoPi / 64.0;
        discOn = discOn && grid.cellContaining(p + margin * Vec2(std::cos(a), std::sin(a)));
      }
      if (disc.contains(p)) {
        ++insideDisc;
        EXPECT_TRUE(discOn) << p.transpose();
      }
      // The square holds the disc: a point of the square region is one of the disc region.
      if (region.contains(p)) {
        EXPECT_TRUE(disc.contains(p)) << p.transpose();
      }
    }
  EXPECT_GT(inside, 0);
  EXPECT_GT(insideDisc, inside);
  EXPECT_GT(outside, 0);  // the box's corners: over the zigzag, off the region
  EXPECT_FALSE(region.contains(box.min()));
  EXPECT_FALSE(region.contains(Vec2(da::test::kNaN, 0.0)));
  // Two cells in offset rows: a margin of 0.6 spacings leaves room in their bounding box but
  // no square on them (the widest fits in one cell, half-side under 0.5 spacings): a named
  // error.
  const da::HexGrid<2, 1> pair;
  const da::TaskRegion none(pair, 0.6 * pair.spacing());
  da::Rng rng(3);
  da::test::expectInvalid([&] { none.sample(rng); },
                          "TaskRegion::sample: expected a point whose square of half-side 0.0225 m "
                          "lies on the array, got none in 10000 draws");
}

namespace {
// True when segments p0-p1 and q0-q1 cross.
bool segmentsCross(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
  const Vec2 r = p1 - p0, s = q1 - q0;
  const double den = cross(r, s);
  if (std::abs(den) < 1e-15) return false;
  const double t = cross(q0 - p0, s) / den, u = cross(q0 - p0, r) / den;
  return t >= 0 && t <= 1 && u >= 0 && u <= 1;
}
}  // namespace

TEST(WallSampling, WallsSeparateStartFromCentreAreContiguousAndClearTheStart) {
  const da::HexGrid<8, 8> grid;
  const da::TaskRegion region(grid, 0.05);
  da::WallSamplingOptions opt;
  opt.startClearance = 0.05;
  int found = 0, considered = 0;
  for (int k = 0; k < 100; ++k) {
    da::Rng rng(da::Rng::derive(3, static_cast<std::uint64_t>(k)));
    const Vec2 s = region.sample(rng), c = region.sample(rng);
    if ((s - c).norm() < 0.12) continue;
    ++considered;
    const auto wall = da::sampleWall(grid, s, c, rng, opt);
    if (!wall) continue;
    ++found;
    EXPECT_TRUE(segmentsCross(s, c, wall->a, wall->b));
    EXPECT_GT(wall->normal.dot(c - s), 0.0);
    for (std::size_t i = 1; i < wall->cells.size(); ++i)
      EXPECT_TRUE(grid.areNeighbours(wall->cells[i - 1], wall->cells[i]));
    for (int cell : wall->cells)
      EXPECT_GE((grid.center(cell) - s).norm(), opt.startClearance);
    // Continuous placement: every wall fingertip on the ideal line when within reach.
    const double reach = 0.45 * grid.spacing();
    const da::WallMask mask = da::wallMask(grid, *wall, true, 0.0, reach);
    const Vec2 along = (wall->b - wall->a).normalized();
    for (int cell : wall->cells) {
      EXPECT_TRUE(mask.raised(cell));
      const Vec2 tip = grid.center(cell) + mask.offset(cell);
      EXPECT_LE(mask.offset(cell).norm(), reach + 1e-12);
      const double distToLine = std::abs((tip - wall->a).dot(Vec2(-along.y(), along.x())));
      if (mask.offset(cell).norm() < reach - 1e-9) {
        EXPECT_LT(distToLine, 1e-12);
      }
    }
    EXPECT_EQ(mask.count(), static_cast<int>(wall->cells.size()));
  }
  EXPECT_GT(considered, 20);
  EXPECT_GE(found, 0.7 * considered);
}

TEST(WallSampling, ImpossibleClearanceFindsNoWall) {
  const da::HexGrid<8, 8> grid;
  da::Rng rng(1);
  da::WallSamplingOptions opt;
  opt.startClearance = 1.0;  // no cell of the array is that far from the start
  opt.maxTries = 20;
  EXPECT_FALSE(da::sampleWall(grid, grid.center(0), grid.center(63), rng, opt).has_value());
  opt = {};
  opt.minHalfLength = -1;
  da::test::expectInvalid([&] { da::sampleWall(grid, grid.center(0), grid.center(63), rng, opt); },
                          "sampleWall: inconsistent");
}

TEST(WallSampling, WallTasksAreTheRejectionLoopOverStartCentreAndWall) {
  const da::HexGrid<8, 8> grid;
  const da::TaskRegion region(grid, 0.05);
  da::WallSamplingOptions opt;
  opt.startClearance = 0.05;
  int found = 0;
  for (int k = 0; k < 30; ++k) {
    da::Rng rng(da::Rng::derive(5, static_cast<std::uint64_t>(k)));
    const auto task = da::sampleWallTask(grid, region, rng, 0.1, opt);
    // The same draws by hand: start, centre, (distance check), wall, until a wall is found.
    da::Rng ref(da::Rng::derive(5, static_cast<std::uint64_t>(k)));
    std::optional<da::WallTask> expected;
    for (int tries = 0; tries < 100 && !expected; ++tries) {
      da::WallTask t;
      t.start = region.sample(ref);
      t.center = region.sample(ref);
      if ((t.center - t.start).norm() < 0.1) continue;
      const auto wall = da::sampleWall(grid, t.start, t.center, ref, opt);
      if (!wall) continue;
      t.wall = *wall;
      expected = t;
    }
    ASSERT_EQ(task.has_value(), expected.has_value());
    if (!task) continue;
    ++found;
    EXPECT_EQ(task->start, expected->start);
    EXPECT_EQ(task->center, expected->center);
    EXPECT_EQ(task->wall.cells, expected->wall.cells);
    EXPECT_TRUE(region.contains(task->start) && region.contains(task->center));
    EXPECT_GE((task->center - task->start).norm(), 0.1);
    for (int cell : task->wall.cells)
      EXPECT_GE((grid.center(cell) - task->start).norm(), opt.startClearance);
  }
  EXPECT_GT(found, 20);
  da::Rng rng(1);
  opt.startClearance = 1.0;  // no wall can clear the start
  EXPECT_FALSE(da::sampleWallTask(grid, region, rng, 0.0, opt, 3).has_value());
  da::test::expectInvalid([&] { da::sampleWallTask(grid, region, rng, -0.1); },
                          "sampleWallTask: minDistance (m) must be");
  da::test::expectInvalid([&] { da::sampleWallTask(grid, region, rng, 0.1, {}, 0); },
                          "sampleWallTask: maxTries must be >= 1, got 0");
}

TEST(WallSampling, StopWallStandsPerpendicularBeyondTheGoal) {
  const da::HexGrid<8, 8> grid;
  const Vec2 start = grid.center(grid.index(2, 1)), goal = grid.center(grid.index(2, 5));
  const double standoff = 0.03, half = 2.0 * grid.spacing();
  const da::Wall w = da::stopWall(grid, start, goal, standoff, half);
  const Vec2 n = (goal - start).normalized();
  EXPECT_TRUE(w.normal.isApprox(n));
  EXPECT_NEAR((0.5 * (w.a + w.b) - goal).dot(n), standoff, 1e-15);  // its middle: beyond
  EXPECT_NEAR((0.5 * (w.a + w.b) - goal).dot(Vec2(-n.y(), n.x())), 0.0, 1e-15);
  EXPECT_NEAR((w.b - w.a).norm(), 2 * half, 1e-15);
  EXPECT_NEAR((w.b - w.a).dot(n), 0.0, 1e-15);  // perpendicular to the approach
  EXPECT_EQ(w.cells, grid.lineOfCells(w.a, w.b));
  EXPECT_GE(w.cells.size(), 3u);
  da::test::expectInvalid([&] { da::stopWall(grid, start, start, standoff, half); },
                          "stopWall: start and goal must be finite and apart");
  da::test::expectInvalid([&] { da::stopWall(grid, start, goal, -1.0, half); },
                          "stopWall: standoff (m)");
  da::test::expectInvalid([&] { da::stopWall(grid, start, goal, standoff, 0.0); },
                          "stopWall: halfLength (m)");
}

TEST(WallSampling, RaisedNearFindsAWallDeltaUnderAPoint) {
  const da::HexGrid<4, 4> grid;
  da::WallMask mask(grid.kSize);
  const Vec2 p = grid.center(5);
  EXPECT_FALSE(da::raisedNear(grid, mask, p, 1.0));  // nothing raised
  mask.raise(6);                                     // the neighbour, one spacing away
  EXPECT_FALSE(da::raisedNear(grid, mask, p, 0.999 * grid.spacing()));
  EXPECT_TRUE(da::raisedNear(grid, mask, p, 1.001 * grid.spacing()));
  EXPECT_TRUE(da::raisedNear(grid, da::withWalls(da::UniformField(), mask), p, 0.05));
}
