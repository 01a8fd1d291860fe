// shapeGap (issue 28): the gap between two placed parts and whether they overlap, against
// known answers and against brute force over sampled outlines and interiors.
#include <deltaarray/core/core.hpp>
#include <deltaarray/geometry/geometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "geometry_fixtures.hpp"
#include "test_support.hpp"

namespace da = deltaarray;
using da::Pose2;
using da::Vec2;

namespace shape_gap_test {

da::PlanarShape square(double side) {
  const double h = 0.5 * side;
  return da::PlanarShape::polygon(da::test::polygonOf({{-h, -h}, {h, -h}, {h, h}, {-h, h}}), 0.01,
                                  0.1);
}

/// @p count points evenly along @p shape's outline placed at @p pose (world frame).
std::vector<Vec2> outlinePoints(const da::PlanarShape& shape, const Pose2& pose, int count) {
  const da::Polygon2 v = shape.outline(256);
  double perimeter = 0.0;
  for (Eigen::Index j = v.cols() - 1, k = 0; k < v.cols(); j = k++)
    perimeter += (v.col(k) - v.col(j)).norm();
  std::vector<Vec2> out;
  const Eigen::Rotation2Dd r(pose.yaw);
  for (Eigen::Index j = v.cols() - 1, k = 0; k < v.cols(); j = k++) {
    const Vec2 a = v.col(j), b = v.col(k);
    const int n = std::max(1, static_cast<int>(std::lround(count * (b - a).norm() / perimeter)));
    for (int i = 0; i < n; ++i)
      out.push_back(r * (a + (b - a) * (double(i) / n)) + pose.position());
  }
  return out;
}

}  // namespace shape_gap_test

TEST(ShapeGap, KnownAnswers) {
  using shape_gap_test::square;
  const da::PlanarShape a = square(0.1), b = square(0.1);
  // Side by side, 30 mm apart; touching along an edge; overlapping by 10 mm.
  da::ShapeGap g = da::shapeGap(a, Pose2(0, 0, 0), b, Pose2(0.13, 0, 0));
  EXPECT_NEAR(g.distance, 0.03, 1e-12);
  EXPECT_FALSE(g.overlap);
  g = da::shapeGap(a, Pose2(0, 0, 0), b, Pose2(0.1, 0.02, 0));
  EXPECT_NEAR(g.distance, 0.0, 1e-12);
  EXPECT_FALSE(g.overlap);  // a touch, not an overlap
  g = da::shapeGap(a, Pose2(0, 0, 0), b, Pose2(0.09, 0, 0));
  EXPECT_EQ(g.distance, 0.0);
  EXPECT_TRUE(g.overlap);
  // Turned 45 degrees: its corner 0.05 sqrt(2) from its centre, facing a's side.
  g = da::shapeGap(a, Pose2(0, 0, 0), b, Pose2(0.2, 0, da::kPi / 4));
  EXPECT_NEAR(g.distance, 0.2 - 0.05 - 0.05 * std::sqrt(2.0), 1e-12);
  // The same pair placed anywhere else in the world: the same gap.
  const Pose2 moved(0.31, -0.12, 1.1);
  const Eigen::Rotation2Dd r(moved.yaw);
  const Vec2 c = r * Vec2(0.2, 0.0) + moved.position();
  EXPECT_NEAR(da::shapeGap(a, moved, b, Pose2(c.x(), c.y(), moved.yaw + da::kPi / 4)).distance,
              g.distance, 1e-12);
  // Nested: a small square wholly inside a large one (no edges cross).
  g = da::shapeGap(square(0.3), Pose2(0, 0, 0.3), square(0.05), Pose2(0.01, 0.02, 1.0));
  EXPECT_TRUE(g.overlap);
  g = da::shapeGap(square(0.05), Pose2(0.01, 0.02, 1.0), square(0.3), Pose2(0, 0, 0.3));
  EXPECT_TRUE(g.overlap);
  // Coincident outlines: every edge on the other's, the regions the same.
  EXPECT_TRUE(da::shapeGap(a, Pose2(0.01, 0.02, 0.3), b, Pose2(0.01, 0.02, 0.3)).overlap);
  // A square in an L's notch, along both of its inner edges: a touch, not an overlap; 1 mm
  // further in, an overlap.
  const da::PlanarShape ell = da::PlanarShape::polygon(da::test::unitL(), 0.01, 0.1);
  const Vec2 notch = Vec2(1.5, 1.5) - ell.inputCentroid();  // the notch's cell, body frame
  g = da::shapeGap(ell, Pose2(0, 0, 0), square(1.0), Pose2(notch.x(), notch.y(), 0));
  EXPECT_FALSE(g.overlap);
  EXPECT_NEAR(g.distance, 0.0, 1e-12);
  EXPECT_TRUE(da::shapeGap(ell, Pose2(0, 0, 0), square(1.0), Pose2(notch.x() - 0.001, notch.y(), 0))
                  .overlap);
  // A plus sign: two long bars crossing, no vertex of either inside the other.
  const da::PlanarShape bar = da::PlanarShape::polygon(
      da::test::polygonOf({{-0.1, -0.01}, {0.1, -0.01}, {0.1, 0.01}, {-0.1, 0.01}}), 0.01, 0.1);
  EXPECT_TRUE(da::shapeGap(bar, Pose2(0, 0, 0), bar, Pose2(0, 0, da::kPi / 2)).overlap);
  // Circles: with each other and with a square's side.
  const da::PlanarShape disc = da::PlanarShape::circle(0.04, 0.01, 0.1);
  g = da::shapeGap(disc, Pose2(0, 0, 0), disc, Pose2(0.1, 0, 2.0));
  EXPECT_NEAR(g.distance, 0.02, 1e-12);
  EXPECT_FALSE(g.overlap);
  EXPECT_TRUE(da::shapeGap(disc, Pose2(0, 0, 0), disc, Pose2(0.07, 0, 0)).overlap);
  g = da::shapeGap(a, Pose2(0, 0, 0), disc, Pose2(0.1, 0, 0.7));
  EXPECT_NEAR(g.distance, 0.01, 1e-12);
  g = da::shapeGap(disc, Pose2(0.1, 0, 0.7), a, Pose2(0, 0, 0));
  EXPECT_NEAR(g.distance, 0.01, 1e-12);
  EXPECT_TRUE(da::shapeGap(disc, Pose2(0.02, 0.01, 0), a, Pose2(0, 0, 0)).overlap);
}

// Random placements of the benchmark parts (non-convex ones among them): the gap against the
// smallest distance between densely sampled outline points (which exceeds the true gap by at
// most the sampling step), the overlap against sampled interior points found inside both.
TEST(ShapeGap, AgreesWithBruteForceOnTheBenchmarkShapes) {
  da::Rng rng(2812);
  const auto& names = da::benchmarkShapeNames();
  constexpr int kPoints = 500;
  int overlaps = 0, apart = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const da::PlanarShape a = da::benchmarkShape(names[rng.below(names.size())]);
    const da::PlanarShape b = da::benchmarkShape(names[rng.below(names.size())]);
    Pose2 pa(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-3.0, 3.0));
    Pose2 pb(rng.uniform(0.05, 0.25), rng.uniform(-0.1, 0.1), rng.uniform(-3.0, 3.0));
    if (trial % 2) {  // aligned, as parts on a grid: edges along edges, vertices on edges
      for (Pose2* q : {&pa, &pb}) {
        q->x = 0.005 * std::round(q->x / 0.005);
        q->y = 0.005 * std::round(q->y / 0.005);
        q->yaw = 0.5 * da::kPi * std::round(q->yaw / (0.5 * da::kPi));
      }
    }
    const da::ShapeGap g = da::shapeGap(a, pa, b, pb);
    const std::vector<Vec2> sa = shape_gap_test::outlinePoints(a, pa, kPoints);
    const std::vector<Vec2> sb = shape_gap_test::outlinePoints(b, pb, kPoints);
    double sampled = std::numeric_limits<double>::infinity();
    for (const Vec2& p : sa)
      for (const Vec2& q : sb)
        sampled = std::min(sampled, (p - q).norm());
    // Interior points of a (an n x n grid over its bounding disc) strictly inside both.
    const Eigen::Rotation2Dd ra(pa.yaw), rb(pb.yaw);
    const double reach = a.boundingRadius();
    auto sharedPoint = [&](int n) {
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const Vec2 local(reach * (2.0 * (i + 0.5) / n - 1), reach * (2.0 * (j + 0.5) / n - 1));
          const Vec2 w = ra * local + pa.position();
          if (a.signedDistance(local) > 1e-9 &&
              b.signedDistance(rb.inverse() * (w - pb.position())) > 1e-9)
            return true;
        }
      return false;
    };
    const bool shared = sharedPoint(60);
    const double step = (a.boundingRadius() + b.boundingRadius()) * da::kTwoPi / kPoints;
    if (shared) {
      EXPECT_TRUE(g.overlap) << "trial " << trial;
    }
    // And the other way: an overlap has a shared inside point (on a finer grid where the
    // coarse one found none): touching placements must not read as overlaps.
    if (g.overlap && !shared) {
      EXPECT_TRUE(sharedPoint(400)) << "trial " << trial;
    }
    if (g.overlap) {
      ++overlaps;
      EXPECT_EQ(g.distance, 0.0);
    } else {
      ++apart;
      EXPECT_LE(g.distance, sampled + 1e-12) << "trial " << trial;
      EXPECT_GE(g.distance, sampled - step) << "trial " << trial;
    }
    // shapeDistance: the same distance, 0 for an overlap.
    EXPECT_NEAR(da::shapeDistance(a, pa, b, pb), g.distance, 1e-12) << "trial " << trial;
    EXPECT_NEAR(da::shapeDistance(b, pb, a, pa), g.distance, 1e-12) << "trial " << trial;
    // Symmetric in its arguments.
    const da::ShapeGap h = da::shapeGap(b, pb, a, pa);
    EXPECT_EQ(h.overlap, g.overlap) << "trial " << trial;
    EXPECT_NEAR(h.distance, g.distance, 1e-12) << "trial " << trial;
  }
  EXPECT_GT(overlaps, 3);  // both kinds of placement were tried
  EXPECT_GT(apart, 3);
}

TEST(ShapeGap, AStarWhoseEdgesLieOnOneLineIsStillASimpleOutline) {
  // A pentagram's outline has its edges pairwise on five lines; turned and placed, the
  // orientations of one edge's ends against the other's line are rounding noise of either
  // sign, and segmentDistance took two such edges 44 mm apart for crossing (distance 0):
  // shapeGap then refused the star as self-intersecting (earClippingTriangulation threw) on
  // this placement, met by the multi-part planner.
  const da::PlanarShape star = da::benchmarkShape("star");
  const da::PlanarShape block = da::benchmarkShape("block");
  const Pose2 pose(0.022746899277115262, 0.010056397447839122, 1.8507032513878832);
  const da::Polygon2 v = (pose.rotation() * star.vertices()).colwise() + pose.position();
  const double apart = da::detail::segmentDistance(v.col(4), v.col(5), v.col(7), v.col(8));
  EXPECT_GT(apart, 0.03);
  EXPECT_NEAR(apart, (v.col(5) - v.col(7)).norm(), 1e-12);  // the near ends, on one line
  const da::ShapeGap g = da::shapeGap(block, Pose2(), star, pose);
  EXPECT_TRUE(g.overlap);
  EXPECT_EQ(g.distance, 0.0);
  // Segments that do cross still meet at distance 0.
  EXPECT_EQ(da::detail::segmentDistance(Vec2(0, 0), Vec2(1, 1), Vec2(0, 1), Vec2(1, 0)), 0.0);
}

TEST(ShapeGap, RejectsPosesOutsideTheRangeNamingThem) {
  const da::PlanarShape a = shape_gap_test::square(0.1);
  da::test::expectInvalid([&] { da::shapeGap(a, Pose2(da::test::kNaN, 0, 0), a, Pose2()); },
                          "shapeGap: poseA must be finite");
  da::test::expectInvalid([&] { da::shapeGap(a, Pose2(), a, Pose2(0, 1e9, 0)); },
                          "shapeGap: poseB must have x and y within");
  da::test::expectInvalid([&] { da::shapeDistance(a, Pose2(da::test::kNaN, 0, 0), a, Pose2()); },
                          "shapeDistance: poseA must be finite");
}
