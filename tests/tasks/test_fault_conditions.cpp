// tasks/fault_conditions.hpp: the named fault conditions of the robustness experiments and
// the pose tasks run under them; control/camera_loop.hpp's robustnessCameraLoop() with them.
#include <deltaarray/control/camera_loop.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/faults.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/tasks/fault_conditions.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fault_conditions_test {

namespace da = deltaarray;
using da::Vec2;

int countOfKind(const da::FaultSet& f, da::FaultKind kind, int deltas) {
  int n = 0;
  for (int i = 0; i < deltas; ++i)
    n += f.kind(i) == kind ? 1 : 0;
  return n;
}

TEST(FaultConditions, EachNameDrawsItsFaultsFromTheSeed) {
  const da::HexGrid8x8 grid;
  constexpr int kN = da::HexGrid8x8::kSize;
  EXPECT_TRUE(da::faultCondition(grid, "none", 1).faultyDeltas().empty());
  const da::FaultSet dead = da::faultCondition(grid, "3_dead", 1);
  EXPECT_EQ(countOfKind(dead, da::FaultKind::kDead, kN), 3);
  EXPECT_EQ(dead.faultyDeltas().size(), 3u);
  EXPECT_EQ(countOfKind(da::faultCondition(grid, "6_dead", 1), da::FaultKind::kDead, kN), 6);
  const da::FaultSet weak = da::faultCondition(grid, "3_weak", 1);
  EXPECT_EQ(countOfKind(weak, da::FaultKind::kWeak, kN), 3);
  // The same seed, the same faults; another seed, others.
  EXPECT_EQ(da::faultCondition(grid, "6_dead", 7).faultyDeltas(),
            da::faultCondition(grid, "6_dead", 7).faultyDeltas());
  EXPECT_NE(da::faultCondition(grid, "6_dead", 7).faultyDeltas(),
            da::faultCondition(grid, "6_dead", 8).faultyDeltas());
  // The stuck delta lies within one spacing of the array's centre, for any seed.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const da::FaultSet stuck = da::faultCondition(grid, "1_stuck_raised", seed);
    ASSERT_EQ(stuck.faultyDeltas().size(), 1u);
    const int i = stuck.faultyDeltas().front();
    EXPECT_EQ(stuck.kind(i), da::FaultKind::kStuck);
    EXPECT_LT((grid.center(i) - grid.bounds().center()).norm(), grid.spacing()) << seed;
  }
  da::test::expectInvalid([&] { da::faultCondition(grid, "3_deads", 1); },
                          "faultCondition: expected one of none, 3_dead, 6_dead, 1_stuck_raised, "
                          "3_weak, got '3_deads'");
}

TEST(FaultConditions, TasksUnderAStuckDeltaCrossItAndOthersAreAsDrawn) {
  const da::HexGrid8x8 grid;
  const da::ObjectSpec object;
  const da::FaultSet none = da::faultCondition(grid, "none", 3);
  const std::vector<da::PoseTask> free = da::faultConditionTasks(grid, object, none, 6, 3);
  ASSERT_EQ(free.size(), 6u);
  // Without a stuck delta: the first n of the draw (samplePoseTasks, as documented).
  const da::TaskRegion region(grid, object.footprintCircumradius() + 0.005,
                              da::TaskRegion::Shape::kDisc);
  const auto drawn = da::samplePoseTasks(region, 120, da::Rng::derive(3, 1), 2 * grid.spacing());
  for (std::size_t k = 0; k < free.size(); ++k) {
    EXPECT_EQ(free[k].start.position(), drawn[k].start.position()) << k;
    EXPECT_EQ(free[k].goal.yaw, drawn[k].goal.yaw) << k;
  }
  const da::FaultSet stuck = da::faultCondition(grid, "1_stuck_raised", 3);
  const Vec2 p = grid.center(stuck.faultyDeltas().front());
  const double half = 0.5 * std::sqrt(object.footprintArea());
  // The straight path's closest point to the stuck delta lies within half the footprint.
  const auto crosses = [&](const da::PoseTask& t) {
    const Vec2 a = t.start.position();
    const Vec2 d = t.goal.position() - a;
    const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (a + s * d - p).norm() < half;
  };
  std::vector<da::PoseTask> expected;
  for (const da::PoseTask& t : drawn)
    if (crosses(t) && expected.size() < 6) expected.push_back(t);
  ASSERT_FALSE(expected.empty());
  ASSERT_LT(std::count_if(drawn.begin(), drawn.end(), crosses), long(drawn.size()));  // a filter
  const std::vector<da::PoseTask> crossing = da::faultConditionTasks(grid, object, stuck, 6, 3);
  ASSERT_EQ(crossing.size(), expected.size());
  for (std::size_t k = 0; k < crossing.size(); ++k) {
    EXPECT_EQ(crossing[k].start.position(), expected[k].start.position()) << k;
    EXPECT_EQ(crossing[k].goal.position(), expected[k].goal.position()) << k;
  }
  da::test::expectInvalid([&] { da::faultConditionTasks(grid, object, da::FaultSet(3), 6, 3); },
                          "faultConditionTasks");
}

TEST(FaultConditions, TheCameraLoopIsTheDocumentedOne) {
  const da::CameraLoopOptions o = da::robustnessCameraLoop();
  EXPECT_EQ(o.camera.dropoutProbability, 0.1);
  EXPECT_EQ(o.estimator.accelerationDensity, 1e-3);
  EXPECT_EQ(o.estimator.angularAccelerationDensity, 0.3);
  EXPECT_EQ(o.hold, da::HoldPolicy::kPredict);
  EXPECT_NO_THROW(o.validate(0.05));  // slower than a 50 ms tick: the hold is stated
}

}  // namespace fault_conditions_test
