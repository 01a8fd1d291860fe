// A polygon object (the benchmark star) through the pose tasks: heading errors modulo its
// symmetry (ObjectSpec::symmetryOrder) and the whole outline kept on the array (issue 27).
#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/tasks/pose_task.hpp>
#include <deltaarray/tasks/translation_task.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "test_support.hpp"

namespace da = deltaarray;

namespace shaped_pose_test {

const da::ObjectSpec& star() {
  static const da::ObjectSpec s = da::ObjectSpec::shaped(da::benchmarkShape("star"));
  return s;
}

TEST(ShapedPose, TheStarsHeadingErrorIsTakenModuloAFifthOfATurn) {
  const int n = star().symmetryOrder();
  ASSERT_EQ(n, 5);
  const da::Pose2 goal(0.1, 0.2, -2.9);
  for (int k = -6; k <= 6; ++k) {
    const da::Pose2 pose(0.1, 0.2, goal.yaw + da::kTwoPi * k / 5.0);
    EXPECT_NEAR(da::poseError(pose, goal, n).heading, 0.0, 1e-12) << k;
    const da::Pose2 off(0.1, 0.2, pose.yaw + da::kPi / 5.0);
    EXPECT_NEAR(da::poseError(off, goal, n).heading, da::kPi / 5.0, 1e-12) << k;
    EXPECT_GT(da::poseError(off, goal, 1).heading, 0.1) << k;
  }
  // Continuous symmetry (a disk): no heading error at all; the position error stays.
  const da::ObjectSpec disk = da::ObjectSpec::disk(0.05, 0.01, 0.1);
  const da::PoseError e = da::poseError(da::Pose2(0.13, 0.24, 1.0), goal, disk.symmetryOrder());
  EXPECT_EQ(e.heading, 0.0);
  EXPECT_NEAR(e.position, 0.05, 1e-12);
  da::ObjectTrajectory one;
  one.push_back(da::ObjectSample{});
  EXPECT_EQ(da::poseOutcome(one, goal, {0.01, 0.01}, 0).headingError, 0.0);
}

TEST(ShapedPose, TheOnArrayCheckRefusesAStarWhoseTipOverhangs) {
  const da::HexGrid<8, 8> grid;
  const auto fits = [&](const da::Pose2& pose) {
    const bool on = !da::footprintOffArray(grid, star(), pose);
    bool accepted = true;  // the check refuses exactly the poses the query puts off the array
    try {
      da::checkFootprintOnArray(grid, star(), pose, "f", "goal");
    } catch (const da::invalid_argument&) {
      accepted = false;
    }
    EXPECT_EQ(on, accepted) << pose.x << ", " << pose.y << ", " << pose.yaw;
    return on;
  };
  // The highest centre (1 mm steps down the middle) at which the star fits turned half a
  // turn (its highest point an inner corner, 37.74 mm up); there the tip on +y (98.81 mm) at
  // heading 0 overhangs the top edge. A check over the circumradius would refuse both, one
  // over the inner radius accept both.
  const double top = grid.bounds().max().y();
  da::Vec2 c(grid.bounds().center().x(), top);
  while (!fits(da::Pose2(c, da::kPi)) && c.y() > grid.bounds().center().y())
    c.y() -= 0.001;
  ASSERT_TRUE(fits(da::Pose2(c, da::kPi)));
  ASSERT_LT(top - c.y(), star().footprintCircumradius() - 0.01);  // the tip is well beyond
  da::test::expectInvalid(
      [&] { da::checkFootprintOnArray(grid, star(), da::Pose2(c, 0.0), "f", "goal"); },
      "f: goal must keep the object's whole footprint on the array; at (");
  // The point it reports is off the array, at the tip's end of the outline (above the centre).
  const std::optional<da::Vec2> off = da::footprintOffArray(grid, star(), da::Pose2(c, 0.0));
  ASSERT_TRUE(off.has_value());
  EXPECT_FALSE(grid.cellContaining(*off).has_value());
  EXPECT_GT(off->y(), c.y());
  // A non-finite pose is off the array (the query is for drawing poses; the check names it).
  EXPECT_TRUE(da::footprintOffArray(grid, star(), da::Pose2(std::nan(""), c.y(), 0.0)));
}

}  // namespace shaped_pose_test
