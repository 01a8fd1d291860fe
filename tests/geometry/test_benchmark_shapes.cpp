// The ten benchmark shapes: names, areas (the 9-cell plate's), thickness, mass, the symmetry
// orders the issue lists, the dimensions the header states, and the block being today's plate.
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/grid/hex_grid.hpp>
#include <deltaarray/sim/object.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geometry_fixtures.hpp"
#include "test_support.hpp"

namespace da = deltaarray;
using da::PlanarShape;
using da::Vec2;

namespace {

// What the issue and benchmark_shapes.hpp's list state for each shape: its symmetry order
// (0: continuous) and its bounding box's width and height, mm (to the list's 0.01 mm).
struct StatedShape {
  const char* name;
  int symmetry;
  double widthMm, heightMm;
};
constexpr StatedShape kStated[] = {
    {"block", 4, 104.69, 104.69},
    {"cross", 4, 140.46, 140.46},
    {"diamond", 2, 194.86, 112.50},
    {"hexagon", 6, 2 * 64.95, 112.50},
    // Tips at 98.81 mm: one on +y, the lowest two at sin(-54 deg) of it; width 2 cos(18 deg).
    {"star", 5, 2 * 98.81 * 0.95105651629515357, 98.81 * (1 + 0.80901699437494742)},
    {"triangle", 3, 159.10, 159.10 * 0.86602540378443865},
    {"parallelogram", 2, 148.06 + 74.03, 74.03},
    {"semicircle", 1, 2 * 83.60, 83.60},
    {"trapezium", 1, 156.07, 93.64},
    {"disc", 0, 2 * 59.07, 2 * 59.07},
};

}  // namespace

TEST(BenchmarkShapes, TenNamesInTheIssuesOrder) {
  const auto& names = da::benchmarkShapeNames();
  ASSERT_EQ(names.size(), 10u);
  for (std::size_t k = 0; k < names.size(); ++k)
    EXPECT_EQ(std::string(names[k]), kStated[k].name);
}

// Each has the area of 9 cells of the 8 x 8 hex array at 37.5 mm spacing (the conformance
// suite's plateWorld()), 10 mm thickness, 0.1 kg, and its stated symmetry and size.
TEST(BenchmarkShapes, AreaThicknessMassSymmetryAndStatedSize) {
  const double plateArea = 9.0 * da::HexGrid<8, 8>(0.0375).cellArea();
  EXPECT_NEAR(da::kBenchmarkShapeArea, plateArea, 1e-16);
  for (const StatedShape& stated : kStated) {
    SCOPED_TRACE(stated.name);
    const PlanarShape s = da::benchmarkShape(stated.name);
    EXPECT_NEAR(s.area(), plateArea, 1e-12 * plateArea);
    EXPECT_EQ(s.thickness(), 0.01);
    EXPECT_EQ(s.mass(), 0.1);
    EXPECT_EQ(s.symmetryOrder(), stated.symmetry);
    EXPECT_EQ(s.isCircle(), std::string(stated.name) == "disc");
    const da::Box2 box = da::test::boxOf(s.outline(4096));
    EXPECT_NEAR(1000.0 * box.sizes().x(), stated.widthMm, 0.011);
    EXPECT_NEAR(1000.0 * box.sizes().y(), stated.heightMm, 0.011);
    // The body origin is the centroid.
    if (!s.isCircle()) {
      EXPECT_NEAR(da::polygonAreaMoments(s.vertices()).centroid.norm(), 0.0, 1e-15);
    }
  }
}

// The block is today's plate: the cuboid of plateWorld(), with its inertia.
TEST(BenchmarkShapes, BlockIsTodaysPlate) {
  const double side = std::sqrt(9.0 * da::HexGrid<8, 8>(0.0375).cellArea());
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(side, side, 0.01, 0.1);
  const PlanarShape block = da::benchmarkShape("block");
  EXPECT_TRUE(block.inertia().isApprox(da::Mat3(plate.principalInertia().asDiagonal()), 1e-13));
  EXPECT_NEAR(block.boundingRadius(), plate.footprintCircumradius(), 1e-15);
  for (const Vec2& p : {Vec2(0.01, 0.02), Vec2(0.06, -0.01), Vec2(-0.052, 0.052)})
    EXPECT_NEAR(block.signedDistance(p), plate.footprintSignedDistanceLocal(p), 1e-15);
}

// Known centroids: the semicircle's 4 R / (3 pi) from its flat side (the 32-chord polygon's
// within 0.1 mm), the trapezium's h (b1 + 2 b2) / (3 (b1 + b2)) from its long base.
TEST(BenchmarkShapes, OffCentreCentroidsWhereTheyShouldBe) {
  const PlanarShape semi = da::benchmarkShape("semicircle");
  const double radius =
      0.5 * (semi.vertices().row(0).maxCoeff() - semi.vertices().row(0).minCoeff());
  const double flatSideY = semi.vertices()(1, 0);  // vertex 0 ends the flat side
  EXPECT_NEAR(-flatSideY, 4.0 * radius / (3.0 * da::kPi), 1e-4);
  const PlanarShape trap = da::benchmarkShape("trapezium");
  const double b1 = std::sqrt(da::kBenchmarkShapeArea / 0.45), b2 = 0.5 * b1, h = 0.6 * b1;
  EXPECT_NEAR(-trap.vertices()(1, 0), h * (b1 + 2 * b2) / (3 * (b1 + b2)), 1e-15);
}

// Each shape placed at the array's centre lies within the array's cells' bounds.
TEST(BenchmarkShapes, EachFitsOnTheArrayAtItsCentre) {
  const da::HexGrid<8, 8> grid(0.0375);
  const da::Box2 array = grid.bounds();
  for (const char* name : da::benchmarkShapeNames()) {
    SCOPED_TRACE(name);
    const da::Polygon2 placed = da::benchmarkShape(name).outline().colwise() + array.center();
    EXPECT_TRUE(array.contains(da::test::boxOf(placed)));
  }
}

TEST(BenchmarkShapes, UnknownNameListsTheNames) {
  da::test::expectInvalid(
      [] { da::benchmarkShape("pentagon"); },
      "benchmarkShape: expected one of block, cross, diamond, hexagon, star, triangle, "
      "parallelogram, semicircle, trapezium, disc, got 'pentagon'");
}
