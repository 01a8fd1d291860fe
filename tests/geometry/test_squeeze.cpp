// The squeeze and universal-field predictions of geometry/squeeze.hpp (issue 30) against
// answers known without them: a rectangle's torque in closed form and its stable side by
// aspect, the rest headings of regular polygons, the squeeze potential by grid integration,
// the quasi-static flow, the planner against exhaustive search, the areal Fermat-Weber point
// by grid integration.
#include <deltaarray/core/random.hpp>
#include <deltaarray/geometry/geometry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geometry_fixtures.hpp"
#include "test_support.hpp"

namespace squeeze_test {

namespace da = deltaarray;
using da::kDegPerRad;
using da::kPi;
using da::Vec2;

// A centred rectangle of half-sides a (along body x) and b.
da::PlanarShape rectangle(double a, double b) {
  return da::PlanarShape::polygon(da::test::polygonOf({{-a, -b}, {a, -b}, {a, b}, {-a, b}}), 0.01,
                                  0.1, 2);
}

// The angular distance of a and b modulo period, rad.
double apart(double a, double b, double period) {
  return std::abs(da::wrapAngle(a - b, period));
}

// The grid points (midpoint rule, n x n over the bounding box) inside shape, body frame.
std::vector<Vec2> gridInside(const da::PlanarShape& shape, int n, double& cell) {
  const da::Box2 box = da::test::boxOf(shape.vertices());
  const Vec2 h = box.sizes() / n;
  cell = h.x() * h.y();
  std::vector<Vec2> points;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 p = box.min() + Vec2((i + 0.5) * h.x(), (j + 0.5) * h.y());
      if (shape.contains(p)) points.push_back(p);
    }
  return points;
}

// The squeeze potential U(alpha) = min over y0 of the integral of |y - y0| dA (the mean
// absolute spread across the line, times the area) by grid integration: the median of the
// points' y at heading alpha, and their mean distance from it. Independent of the torque.
double gridSqueezePotential(const std::vector<Vec2>& points, double cell, double alpha) {
  std::vector<double> y;
  y.reserve(points.size());
  const double c = std::cos(alpha), s = std::sin(alpha);
  for (const Vec2& p : points)
    y.push_back(s * p.x() + c * p.y());
  std::nth_element(y.begin(), y.begin() + static_cast<long>(y.size() / 2), y.end());
  const double median = y[y.size() / 2];
  double sum = 0.0;
  for (const double v : y)
    sum += std::abs(v - median);
  return sum * cell;
}

// Whether the squeezes at angles leave every one of `starts` start headings in one heading
// modulo the squeeze function's period (within tolerance, rad); the common heading in `at`.
bool collapses(const da::SqueezeFunction& f, const std::vector<double>& angles, int starts,
               double tolerance, double* at = nullptr) {
  const double first = da::applySqueezes(f, angles, 0.0137);
  for (int i = 0; i < starts; ++i) {
    const double start = -kPi + 2.0 * kPi * (i + 0.37) / starts;
    if (apart(da::applySqueezes(f, angles, start), first, f.period) > tolerance) return false;
  }
  if (at) *at = first;
  return true;
}

// An irregular octagon (mm) whose squeeze function has three steps and needs three squeezes.
da::PlanarShape octagon() {
  return da::PlanarShape::polygon(1e-3 * da::test::polygonOf({{46, 29},
                                                              {15, 31},
                                                              {-2, 57},
                                                              {-30, 21},
                                                              {-43, 16},
                                                              {-23, -50},
                                                              {43, -33},
                                                              {53, -13}}),
                                  0.01, 0.1);
}

}  // namespace squeeze_test

using namespace squeeze_test;

TEST(SqueezeBalance, ARectanglesTorqueMatchesItsClosedForm) {
  // A centred rectangle (half-sides a > b) is bisected by every line through its centre. At
  // heading alpha with a tan(alpha) <= b the half above y = 0 is, in body coordinates (u, v),
  // v from -u tan(alpha) to b; its first moment of world x = u cos - v sin is
  //   sin(alpha) (2 a^3 / 3 - a b^2 + a^3 tan^2(alpha) / 3),
  // and the unit field's torque is -2 times it (the lower half's is its mirror).
  const double a = 0.06, b = 0.04;
  const da::PlanarShape r = rectangle(a, b);
  for (const double alpha : {0.05, 0.2, 0.4, std::atan(b / a) - 1e-3, -0.3}) {
    const double t = std::tan(alpha);
    const double expected =
        -2.0 * std::sin(alpha) * (2.0 * a * a * a / 3.0 - a * b * b + a * a * a * t * t / 3.0);
    const da::SqueezeBalance bal = da::squeezeBalance(r, alpha);
    EXPECT_NEAR(bal.torque, expected, 1e-12 * std::abs(expected) + 1e-18) << alpha;
    EXPECT_NEAR(bal.offset, 0.0, 1e-15);
    EXPECT_NEAR((bal.centroidAbove + bal.centroidBelow).norm(), 0.0, 1e-15);
  }
}

TEST(SqueezeFunction, ARectangleRestsLongSideAlongTheLineFromAspectSqrtThreeHalves) {
  // From the closed form above, d tau / d alpha at 0 is -2 (2 a^3 / 3 - a b^2): the side a
  // along the line is stable exactly when a / b > sqrt(3 / 2) = 1.2247; the side b along it
  // (the same with a, b swapped) never is for a > b. Below the threshold the two stable rest
  // headings lie between, mirror images (alpha and pi - alpha).
  for (const double aspect : {1.25, 1.5, 2.0, 4.0}) {
    const da::SqueezeFunction f = da::squeezeFunction(rectangle(0.03 * aspect, 0.03));
    EXPECT_DOUBLE_EQ(f.period, kPi) << aspect;
    ASSERT_EQ(f.steps(), 1) << aspect;
    EXPECT_LT(apart(f.stable[0], 0.0, kPi), 1e-9) << aspect;
    EXPECT_LT(apart(f.unstable[0], 0.5 * kPi, kPi), 1e-9) << aspect;
  }
  for (const double aspect : {1.05, 1.1, 1.2}) {
    const da::SqueezeFunction f = da::squeezeFunction(rectangle(0.03 * aspect, 0.03));
    ASSERT_EQ(f.steps(), 2) << aspect;
    EXPECT_LT(apart(f.unstable[0], 0.0, kPi), 1e-9) << aspect;
    EXPECT_LT(apart(f.unstable[1], 0.5 * kPi, kPi), 1e-9) << aspect;
    EXPECT_GT(f.stable[0], 1e-3) << aspect;
    EXPECT_LT(f.stable[0], 0.25 * kPi) << aspect;
    EXPECT_LT(apart(f.stable[0] + f.stable[1], kPi, kPi), 1e-9) << aspect;
  }
  // A square: period pi / 2, a corner along the line (45 deg) stable, a side along it not.
  const da::SqueezeFunction square = da::squeezeFunction(rectangle(0.03, 0.03));
  EXPECT_NEAR(square.period, 0.5 * kPi, 1e-15);
  ASSERT_EQ(square.steps(), 1);
  EXPECT_LT(apart(square.stable[0], 0.25 * kPi, 0.5 * kPi), 1e-9);
  EXPECT_LT(apart(square.unstable[0], 0.0, 0.5 * kPi), 1e-9);
}

TEST(SqueezeFunction, RegularPolygonsRestWithACornerAlongTheLine) {
  // Period pi / n for odd n, 2 pi / n for even n (pi and the symmetry); one stable heading
  // per period, a corner pointing along the line; each stable heading a minimum of the
  // squeeze potential by grid integration, below the unstable one.
  for (const int n : {3, 5, 6, 7, 8}) {
    const double start = 0.5 * kPi;  // a corner on +y, as the benchmark triangle
    const da::PlanarShape shape =
        da::PlanarShape::polygon(da::detail::regularOutline(n, 0.06, start), 0.01, 0.1, n);
    const da::SqueezeFunction f = da::squeezeFunction(shape);
    EXPECT_NEAR(f.period, n % 2 ? kPi / n : 2.0 * kPi / n, 1e-12) << n;
    ASSERT_EQ(f.steps(), 1) << n;
    const double s = f.stable[0], u = f.unstable[0];
    double corner = kPi;
    for (int k = 0; k < n; ++k)
      corner = std::min(corner, apart(start + s + 2.0 * kPi * k / n, 0.0, kPi));
    EXPECT_LT(corner, 1e-9) << n << ": stable at " << s * kDegPerRad << " deg";
    EXPECT_NEAR(apart(s, u, f.period), 0.5 * f.period, 1e-9) << n;
    double cell = 0.0;
    const std::vector<Vec2> points = gridInside(shape, 200, cell);
    EXPECT_LT(gridSqueezePotential(points, cell, s), gridSqueezePotential(points, cell, u)) << n;
  }
}

TEST(SqueezeFunction, TheEquilateralTriangleRestsWithASidePerpendicularToTheLine) {
  // The benchmark triangle (a corner on +y): stable at 30 deg mod 60 (a corner along the
  // line, the opposite side across it), unstable at 0 (a side along the line); the spread
  // across the line by hand: h (2/3 - t + 2 t^3 / 3), t = 1 / sqrt(2), with the side along it
  // (h the height), s / 6 with a side across it (s the side): 0.16910 s > 0.16667 s.
  const da::PlanarShape tri = da::benchmarkShape("triangle");
  const da::SqueezeFunction f = da::squeezeFunction(tri);
  EXPECT_NEAR(f.period, kPi / 3.0, 1e-12);
  ASSERT_EQ(f.steps(), 1);
  EXPECT_LT(apart(f.stable[0], kPi / 6.0, f.period), 1e-9);
  EXPECT_LT(apart(f.unstable[0], 0.0, f.period), 1e-9);
  const double side = std::sqrt(4.0 * da::kBenchmarkShapeArea / std::sqrt(3.0));
  const double height = 0.5 * std::sqrt(3.0) * side, t = 1.0 / std::sqrt(2.0);
  double cell = 0.0;
  const std::vector<Vec2> points = gridInside(tri, 400, cell);
  const double area = tri.area();
  EXPECT_NEAR(gridSqueezePotential(points, cell, 0.0) / area,
              height * (2.0 / 3.0 - t + 2.0 * t * t * t / 3.0), 2e-3 * side / 6.0);
  EXPECT_NEAR(gridSqueezePotential(points, cell, kPi / 6.0) / area, side / 6.0, 2e-3 * side / 6.0);
}

TEST(SqueezeFunction, BenchmarkShapesHaveThePeriodOfTheirSymmetryAndOneSqueezeOrientsEach) {
  for (const char* name : da::benchmarkShapeNames()) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    if (shape.isCircle()) continue;
    const int n = shape.symmetryOrder();
    const double period = n == 1 ? kPi : n % 2 ? kPi / n : 2.0 * kPi / n;
    const da::SqueezeFunction f = da::squeezeFunction(shape);
    EXPECT_NEAR(f.period, period, 1e-12) << name;
    // Every benchmark shape has a single step: one squeeze leaves one heading mod T.
    EXPECT_EQ(f.steps(), 1) << name;
    const da::SqueezePlan plan = da::planSqueezes(f);
    EXPECT_EQ(plan.angles.size(), 1u) << name;
    double at = 0.0;
    EXPECT_TRUE(collapses(f, plan.angles, 360, 1e-12, &at)) << name;
    EXPECT_LT(apart(at, plan.finalHeading, f.period), 1e-12) << name;
  }
}

TEST(SqueezeFunction, RestFollowsTheQuasiStaticFlowOfTheTorque) {
  // Integrate d alpha / dt = tau(alpha) (explicit Euler, steps small against the slope) from
  // starts around the circle: each ends where rest() says. The trapezium (one step), the
  // rectangle of two and the octagon of three.
  for (const da::PlanarShape& shape :
       {da::benchmarkShape("trapezium"), rectangle(0.033, 0.03), octagon()}) {
    const da::SqueezeFunction f = da::squeezeFunction(shape);
    double peak = 0.0;
    for (int i = 0; i < 90; ++i)
      peak = std::max(peak, std::abs(da::squeezeTorque(shape, i * kPi / 90)));
    for (int i = 0; i < 8; ++i) {
      double alpha = -kPi + 2.0 * kPi * (i + 0.29) / 8;
      const double expected = f.rest(alpha);
      const double dt = 0.01 / peak;  // at most 0.01 rad per step
      for (int k = 0; k < 2000; ++k)
        alpha += dt * da::squeezeTorque(shape, alpha);
      EXPECT_LT(std::abs(alpha - expected), 1e-4) << i;
    }
  }
}

TEST(SqueezePlan, TwoSqueezesOrientANearlySquareRectangleAndOneCannot) {
  // Aspect 1.1: two stable headings per pi (beta and pi - beta, beta = 34.7 deg), so one
  // squeeze leaves two; the second at 135 deg relative to the first puts both in one step.
  const da::SqueezeFunction f = da::squeezeFunction(rectangle(0.033, 0.03));
  ASSERT_EQ(f.steps(), 2);
  EXPECT_FALSE(collapses(f, {0.0}, 360, 1e-6));
  const da::SqueezePlan plan = da::planSqueezes(f);
  ASSERT_EQ(plan.angles.size(), 2u);
  EXPECT_EQ(plan.angles[0], 0.0);
  double at = 0.0;
  EXPECT_TRUE(collapses(f, plan.angles, 720, 1e-12, &at));
  EXPECT_LT(apart(at, plan.finalHeading, kPi), 1e-12);
  EXPECT_GT(plan.margin, 0.0);
  // Centred: the first squeeze's two headings (pi - beta and pi + beta, 2 beta apart) lie the
  // same margin inside the second's step (pi / 2 wide).
  EXPECT_NEAR(plan.margin, 0.5 * (0.5 * kPi - 2.0 * f.stable[0]), 1e-9);
}

TEST(SqueezePlan, GoldbergsPlanIsAsShortAsAnExhaustiveSearchFinds) {
  // The octagon's squeeze function has three steps; the planner's three squeezes collapse
  // every start, and no pair of squeezes on a 0.5 deg grid of relative angles does.
  const da::SqueezeFunction f = da::squeezeFunction(octagon());
  ASSERT_EQ(f.steps(), 3);
  const da::SqueezePlan plan = da::planSqueezes(f);
  ASSERT_EQ(plan.angles.size(), 3u);
  EXPECT_TRUE(collapses(f, plan.angles, 720, 1e-12));
  EXPECT_GT(plan.margin, 1e-3);
  for (int k = 0; k < 360; ++k)
    EXPECT_FALSE(collapses(f, {0.0, k * kPi / 360.0}, 180, 1e-6)) << k;
  // Headings strayed between squeezes by less than the margin still collapse.
  // (Stage k turned by 0.9 k margins: each stage 0.9 margins off the one before.)
  std::vector<double> angles = plan.angles;
  for (std::size_t k = 1; k < angles.size(); ++k)
    angles[k] += 0.9 * plan.margin * static_cast<double>(k);
  EXPECT_TRUE(collapses(f, angles, 720, 1e-12));
}

TEST(SqueezeFunction, ADiscHasNoneAndSaysSo) {
  const da::PlanarShape disc = da::benchmarkShape("disc");
  da::test::expectInvalid([&] { da::squeezeFunction(disc); }, "squeezeFunction");
  da::test::expectInvalid([&] { da::squeezeFunction(disc); }, "undefined");
  da::test::expectInvalid([&] { da::planSqueezes(disc); }, "squeezeFunction");
  da::test::expectInvalid([&] { da::squeezeBalance(disc, 0.0); }, "squeezeBalance");
  da::test::expectInvalid([&] { da::squeezeBalance(da::benchmarkShape("block"), da::test::kNaN); },
                          "squeezeBalance");
  da::test::expectInvalid([&] { da::squeezeFunction(da::benchmarkShape("block"), 4); },
                          "at least 8 samples");
  da::test::expectInvalid([&] { da::planSqueezes(da::SqueezeFunction{}); }, "planSqueezes");
  da::SqueezeFunction noPeriod;
  noPeriod.stable = {0.5};
  noPeriod.unstable = {0.0};
  noPeriod.period = 0.0;
  da::test::expectInvalid([&] { da::planSqueezes(noPeriod); },
                          "planSqueezes: squeeze function period");
  da::test::expectInvalid([&] { da::applySqueezes(da::SqueezeFunction{}, {0.0}, 0.0); },
                          "applySqueezes: expected a squeeze function with at least one step");
  da::test::expectInvalid(
      [&] { da::applySqueezes(da::squeezeFunction(rectangle(0.05, 0.03)), {da::test::kNaN}, 0.0); },
      "applySqueezes");
}

TEST(FermatWeber, TheExactDistanceIntegralsMatchGridIntegration) {
  da::Rng rng(11);
  for (const da::PlanarShape& shape :
       {da::benchmarkShape("semicircle"), da::benchmarkShape("trapezium"), octagon(),
        da::PlanarShape::polygon(da::test::unitL() * 0.03, 0.01, 0.1)}) {
    double cell = 0.0;
    const std::vector<Vec2> points = gridInside(shape, 300, cell);
    for (int trial = 0; trial < 3; ++trial) {
      // Inside, outside, and on a vertex (where an edge's line runs through the point).
      const Vec2 x = trial == 2 ? Vec2(shape.vertices().col(1))
                                : Vec2(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
      double grid = 0.0;
      for (const Vec2& p : points)
        grid += (p - x).norm() * cell;
      EXPECT_NEAR(da::areaDistanceIntegral(shape, x), grid, 2e-3 * grid) << trial;
    }
  }
}

TEST(FermatWeber, TheAreaMedianMinimisesTheDistanceIntegral) {
  // The semicircle's and the trapezium's lie on their mirror lines, off the centroid; no
  // nearby point has a smaller integral, and a grid's discrete median agrees.
  for (const char* name : {"semicircle", "trapezium"}) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    const Vec2 w = da::areaFermatWeberPoint(shape);
    EXPECT_NEAR(w.x(), 0.0, 1e-12) << name;  // on the mirror line x = 0
    EXPECT_GT(w.norm(), 1e-4) << name;       // not the centroid
    const double at = da::areaDistanceIntegral(shape, w);
    for (int k = 0; k < 8; ++k) {
      const double a = kPi * k / 4.0;
      for (const double r : {1e-5, 1e-4, 1e-3})
        EXPECT_GT(da::areaDistanceIntegral(shape, w + r * Vec2(std::cos(a), std::sin(a))), at)
            << name << " " << k << " " << r;
    }
    // A grid's discrete area median agrees to its resolution.
    double cell = 0.0;
    const std::vector<Vec2> points = gridInside(shape, 300, cell);
    Vec2 x = Vec2::Zero();
    for (int it = 0; it < 60; ++it) {  // discrete Weiszfeld
      Vec2 num = Vec2::Zero();
      double den = 0.0;
      for (const Vec2& p : points) {
        const double d = std::max((p - x).norm(), 1e-9);
        num += p / d;
        den += 1.0 / d;
      }
      x = num / den;
    }
    EXPECT_LT((x - w).norm(), 0.05 * w.norm()) << name << ": grid " << x.transpose();
  }
  // Rotationally symmetric parts: at the centroid.
  for (const char* name : {"block", "triangle", "star", "parallelogram"})
    EXPECT_LT(da::areaFermatWeberPoint(da::benchmarkShape(name)).norm(), 1e-12) << name;
}

TEST(UniversalRestPose, TheCentroidLiesDownstreamOfTheFermatWeberPointOnTheCentre) {
  const Vec2 center(0.15, 0.13);
  for (const char* name : {"semicircle", "trapezium"}) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    for (const Vec2& e : {Vec2(1.0, 0.0), Vec2(-0.3, 0.8)}) {
      const da::UniversalRestPose rest = da::universalRestPose(shape, center, e);
      const da::Mat2 R = Eigen::Rotation2Dd(rest.pose.yaw).toRotationMatrix();
      const Vec2 origin(rest.pose.x, rest.pose.y);
      EXPECT_LT((origin + R * rest.fermatWeber - center).norm(), 1e-15) << name;
      const Vec2 lever = origin - center;  // world centroid - Fermat-Weber point
      EXPECT_NEAR(lever.norm(), rest.lever, 1e-15);
      EXPECT_LT((lever.normalized() - e.normalized()).norm(), 1e-12) << name;
    }
  }
  // The semicircle's Fermat-Weber point lies on its mirror line towards the arc (+y in the
  // body frame), so with e along +x (g - w along body -y) the part turns by +90 deg.
  const da::UniversalRestPose semi =
      da::universalRestPose(da::benchmarkShape("semicircle"), center, Vec2(1.0, 0.0));
  EXPECT_GT(semi.fermatWeber.y(), 0.0);
  EXPECT_NEAR(semi.pose.yaw, 0.5 * kPi, 1e-12);
  // No unique pose without a lever: symmetric parts and the disc are refused, by name.
  for (const char* name : {"block", "triangle", "disc"})
    da::test::expectInvalid(
        [&] { da::universalRestPose(da::benchmarkShape(name), center, Vec2(1.0, 0.0)); },
        "no unique rest pose");
  da::test::expectInvalid(
      [&] { da::universalRestPose(da::benchmarkShape("semicircle"), center, Vec2::Zero()); },
      "universalRestPose");
}
