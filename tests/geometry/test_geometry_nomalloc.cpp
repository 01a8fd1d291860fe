// Proof that PlanarShape's per-tick queries (contains, signedDistance, signedDistanceBound,
// projectOntoOutline, and sphereShapeContact over them) never touch the heap, for every benchmark
// shape (polygons convex and not, and the circle): Eigen's allocation guard
// (EIGEN_RUNTIME_NO_MALLOC, kept on in Release by tests/common/eigen_no_malloc.hpp, force-included
// into this program) and a count of every global operator new.
#include <deltaarray/core/random.hpp>
#include <deltaarray/geometry/geometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "counting_new.hpp"

namespace da = deltaarray;

TEST(GeometryNoAllocation, OutlineQueriesOfEveryBenchmarkShape) {
  for (const char* name : da::benchmarkShapeNames()) {
    SCOPED_TRACE(name);
    const da::PlanarShape shape = da::benchmarkShape(name);
    std::vector<da::Vec2> points;
    da::Rng rng(3);
    const double r = 1.5 * shape.boundingRadius();
    for (int k = 0; k < 200; ++k) {
      const double x = rng.uniform(-r, r);
      points.emplace_back(x, rng.uniform(-r, r));
    }
    points.emplace_back(da::Vec2::Zero());  // a circle's centre: the special case
    double sum = 0.0;
    int inside = 0;
    const long news = da::test::allocationsDuring([&] {
      for (const da::Vec2& p : points) {
        inside += shape.contains(p);
        sum += shape.signedDistance(p) + shape.signedDistanceBound(p);
        const da::OutlinePoint q = shape.projectOntoOutline(p);
        sum += q.point.x() + q.point.y() + q.signedDistance;
        const da::SphereContact c =
            da::sphereShapeContact(shape, da::Vec3(p.x(), p.y(), 0.004), 0.008);
        sum += c.depth + c.normal.sum() + c.point.sum();
      }
    });
    EXPECT_EQ(news, 0);
    EXPECT_GT(inside, 0);  // the queries ran (and were not optimised away)
    EXPECT_TRUE(std::isfinite(sum));
  }
}
