// A polygon object (the benchmark star) through the control layer: the heading goal modulo
// the outline's symmetry, the speed budget over its circumradius, and footprint activation
// of the deltas under its outline only (issue 27).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace da = deltaarray;

namespace shaped_object_control_test {

const da::ObjectSpec& star() {
  static const da::ObjectSpec s = da::ObjectSpec::shaped(da::benchmarkShape("star"));
  return s;
}

TEST(ShapedObjectControl, TheStarsGoalHeadingIsMetAtAnyOfItsFiveEquivalentHeadings) {
  ASSERT_EQ(star().symmetryOrder(), 5);
  da::PoseFeedbackOptions options;
  options.symmetry = star().symmetryOrder();
  const da::Pose2 goal(0.1, 0.1, 0.4);
  const da::PoseFeedback f(goal, 0.05, star().footprintCircumradius(), options);
  for (int k = -7; k <= 7; ++k) {
    const double yaw = goal.yaw + da::kTwoPi * k / 5.0;
    EXPECT_NEAR(f.headingError(yaw), 0.0, 1e-12) << k;
    EXPECT_NEAR(f.commandFor(da::Pose2(goal.position(), yaw)).omega, 0.0, 1e-12) << k;
    // Half a symmetry turn off is the farthest from every equivalent heading.
    EXPECT_NEAR(std::abs(f.headingError(yaw + da::kPi / 5.0)), da::kPi / 5.0, 1e-12) << k;
  }
  // The square and the disk: 4-fold, and continuous (every heading meets the goal).
  EXPECT_EQ(da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1).symmetryOrder(), 4);
  EXPECT_EQ(da::ObjectSpec::cuboid(0.1, 0.05, 0.01, 0.1).symmetryOrder(), 2);
  const da::ObjectSpec disk = da::ObjectSpec::shaped(da::benchmarkShape("disc"));
  ASSERT_EQ(disk.symmetryOrder(), da::PlanarShape::kContinuousSymmetry);
  options.symmetry = disk.symmetryOrder();
  const da::PoseFeedback round(goal, 0.05, disk.footprintCircumradius(), options);
  EXPECT_EQ(round.headingError(goal.yaw + 1.3), 0.0);
  EXPECT_EQ(round.commandFor(da::Pose2(goal.position(), -2.0)).omega, 0.0);
}

TEST(ShapedObjectControl, TheSpeedBudgetHoldsAtTheStarsTips) {
  // The budget is taken over footprintCircumradius(), which must reach the tips (98.81 mm),
  // not a radius of the same area (59 mm): the tips would be asked to go faster.
  const double r = star().footprintCircumradius();
  EXPECT_NEAR(r, 0.09881, 1e-5);
  const double maxSpeed = 0.05;
  da::PoseFeedback f(da::Pose2(0.3, 0.3, 0.0), maxSpeed, r);
  const da::Pose2 at(0.1, 0.1, 1.4);  // far in position and heading: both caps bind
  f.measure(at);
  ASSERT_NEAR(std::abs(f.command().omega), f.maxAngularSpeed(), 1e-12);
  for (const da::Vec2& p : star().footprintOutline(at.position(), at.yaw))
    EXPECT_LE(f.velocity(0, p).norm(), maxSpeed * (1.0 + 1e-12));
}

TEST(ShapedObjectControl, DeltasUnderTheStarsNotchAreNotActivated) {
  const da::HexGrid<8, 8> grid;
  const int inNotch = 27;
  // The notch between the tip on +y and the next one counter-clockwise is centred on 126
  // deg; its inner corner is at 37.74 mm: a point 60 mm along it is outside the outline but
  // well inside the circumradius (a disk-shaped activation would take it).
  const double notch = 126.0 * da::kRadPerDeg;
  const da::Vec2 center = grid.center(inNotch) - 0.06 * da::Vec2(std::cos(notch), std::sin(notch));
  ASSERT_LT(star().footprintSignedDistance(center, 0.0, grid.center(inNotch)), 0.0);
  Eigen::Matrix<double, Eigen::Dynamic, 2> centers(grid.size(), 2);
  for (int i = 0; i < grid.size(); ++i)
    centers.row(i) = grid.center(i).transpose();
  da::FootprintActivation activation(star());
  activation.resize(grid.size());
  activation.observe(0.0, centers, center, 0.0, true);
  EXPECT_FALSE(activation.targetActive(inNotch));
  int active = 0, activeBeyondInnerCorners = 0;
  for (int i = 0; i < grid.size(); ++i) {
    const bool inside = star().footprintSignedDistance(center, 0.0, grid.center(i)) >= 0.0;
    EXPECT_EQ(activation.targetActive(i), inside) << i;
    active += inside;
    activeBeyondInnerCorners += inside && (grid.center(i) - center).norm() > 0.0378;
  }
  EXPECT_GE(active, 4);
  EXPECT_GE(activeBeyondInnerCorners, 1);  // the tips carry too
}

}  // namespace shaped_object_control_test
