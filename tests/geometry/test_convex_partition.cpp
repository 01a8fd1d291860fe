// Ear-clipping triangulation and the Hertel-Mehlhorn convex partition: pieces convex, made of
// the polygon's vertices, covering it without overlap, within the 2 r + 1 bound.
#include <deltaarray/geometry/geometry.hpp>

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <string>
#include <vector>

#include "geometry_fixtures.hpp"
#include "test_support.hpp"

namespace da = deltaarray;
using da::Polygon2;
using da::Vec2;
using da::test::polygonOf;

namespace {

// Vertices of @p polygon where it turns right (reflex), beyond the partition's tolerance.
int reflexCount(const Polygon2& polygon) {
  const Eigen::Index n = polygon.cols();
  int r = 0;
  for (Eigen::Index k = 0; k < n; ++k)
    if (da::detail::orient(polygon.col((k + n - 1) % n), polygon.col(k), polygon.col((k + 1) % n)) <
        0.0)
      ++r;
  return r;
}

// Checks the partition of @p polygon: each piece convex and counter-clockwise, its vertices
// the polygon's, the areas summing to the polygon's, at most 2 r + 1 pieces, and on a grid
// every point well inside the polygon inside one piece (and strictly inside at most one),
// every point well outside in none.
void expectValidPartition(const Polygon2& polygon) {
  const std::vector<std::vector<int>> pieces = da::convexPartitionIndices(polygon);
  const double size = da::detail::boundingDiagonal(polygon);
  const double tol = 1e-12 * size * size;
  ASSERT_FALSE(pieces.empty());
  EXPECT_LE(static_cast<int>(pieces.size()), 2 * reflexCount(polygon) + 1);
  std::vector<Polygon2> shapes;
  double area = 0.0;
  for (const std::vector<int>& piece : pieces) {
    ASSERT_GE(piece.size(), 3u);
    Polygon2 p(2, static_cast<Eigen::Index>(piece.size()));
    for (std::size_t k = 0; k < piece.size(); ++k) {
      ASSERT_GE(piece[k], 0);
      ASSERT_LT(piece[k], polygon.cols());
      p.col(static_cast<Eigen::Index>(k)) = polygon.col(piece[k]);
    }
    const Eigen::Index n = p.cols();
    for (Eigen::Index k = 0; k < n; ++k)
      EXPECT_GE(da::detail::orient(p.col((k + n - 1) % n), p.col(k), p.col((k + 1) % n)), -tol)
          << "piece turns right at its vertex " << k;
    area += 0.5 * da::twiceSignedArea(p);
    shapes.push_back(p);
  }
  EXPECT_NEAR(area, 0.5 * da::twiceSignedArea(polygon), 1e-12 * std::abs(area));
  const da::Box2 box = da::test::boxOf(polygon);
  const double margin = 1e-9 * size;
  constexpr int kGrid = 80;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      const Vec2 p = box.min() +
                     Vec2((i + 0.5) * box.sizes().x() / kGrid, (j + 0.5) * box.sizes().y() / kGrid);
      const double inPolygon = da::closestOutlinePoint(polygon, p).signedDistance;
      if (std::abs(inPolygon) <= margin) continue;
      int holding = 0, strictly = 0;
      for (const Polygon2& piece : shapes) {
        const double d = da::closestOutlinePoint(piece, p).signedDistance;
        holding += d >= -margin;
        strictly += d > margin;
      }
      if (inPolygon > 0.0) {
        EXPECT_GE(holding, 1) << "a point of the polygon in no piece: " << p.transpose();
        EXPECT_LE(strictly, 1) << "pieces overlap at " << p.transpose();
      } else {
        EXPECT_EQ(holding, 0) << "a piece reaches outside the polygon at " << p.transpose();
      }
    }
}

}  // namespace

TEST(EarClipping, TrianglesCoverThePolygonAndSkipStraightVertices) {
  const Polygon2 l = da::test::unitL();
  const auto triangles = da::earClippingTriangulation(l);
  ASSERT_EQ(triangles.size(), 4u);  // n - 2
  double area = 0.0;
  for (const auto& t : triangles) {
    const double twice =
        da::detail::orient(l.col(t[0]), l.col(t[1]), l.col(t[2]));  // > 0: counter-clockwise
    EXPECT_GT(twice, 0.0);
    area += 0.5 * twice;
  }
  EXPECT_NEAR(area, 4.0, 1e-14);
  // A square with a vertex in the middle of an edge: that vertex is no corner.
  const auto square =
      da::earClippingTriangulation(polygonOf({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}));
  EXPECT_EQ(square.size(), 2u);
  for (const auto& t : square)
    for (int k : t)
      EXPECT_NE(k, 1);
}

TEST(ConvexPartition, ConvexPolygonIsOnePieceAndAnLTwo) {
  const Polygon2 hexagon = da::benchmarkShape("hexagon").vertices();
  const auto whole = da::convexPartitionIndices(hexagon);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(std::set<int>(whole[0].begin(), whole[0].end()), (std::set<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(da::convexPartition(da::test::unitL()).size(), 2u);
  expectValidPartition(da::test::unitL());
}

// Every benchmark polygon, convex or not (the cross: 4 reflex corners; the star: 5), and
// random star-shaped polygons (seed 5).
TEST(ConvexPartition, PiecesAreConvexCoverAndStayWithinTheBound) {
  for (const char* name : da::benchmarkShapeNames()) {
    if (std::string(name) == "disc") continue;
    SCOPED_TRACE(name);
    expectValidPartition(da::benchmarkShape(name).vertices());
  }
  da::Rng rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE(testing::Message() << "random polygon " << trial);
    expectValidPartition(da::test::randomStarShaped(rng, 5 + trial % 12, 0.1));
  }
}

// The shape's pieces are its body-frame polygon's; a circle has none to give.
TEST(ConvexPartition, OfAShapeIsOfItsBodyFrameOutline) {
  const da::PlanarShape star = da::benchmarkShape("star");
  const std::vector<Polygon2> pieces = da::convexPartition(star);
  const std::vector<Polygon2> direct = da::convexPartition(star.vertices());
  ASSERT_EQ(pieces.size(), direct.size());
  for (std::size_t k = 0; k < pieces.size(); ++k)
    EXPECT_TRUE(pieces[k] == direct[k]);
  da::test::expectInvalid([] { da::convexPartition(da::benchmarkShape("disc")); },
                          "convexPartition: expected a polygon, got a circle");
  da::test::expectInvalid(
      [] {
        da::earClippingTriangulation(polygonOf({{0, 0}, {0, 1}, {1, 1}, {1, 0}}));
      },
      "earClippingTriangulation: expected a counter-clockwise outline");
  da::test::expectInvalid(
      [] {
        da::convexPartition(polygonOf({{0, 0}, {1, 0}}));
      },
      "earClippingTriangulation: expected an outline of at least 3 vertices");
}
