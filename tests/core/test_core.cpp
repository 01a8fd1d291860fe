#include <deltaarray/core/core.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace da = deltaarray;

using deltaarray::test::expectInvalid;
using deltaarray::test::kInf;
using deltaarray::test::kNaN;

TEST(Error, CheckMessageNamesFunctionValueAndExpectation) {
  expectInvalid([] { da::checkPositive(-1.0, "RadialAttractor", "gain kx"); },
                "RadialAttractor: gain kx must be finite and > 0, got -1");
  expectInvalid([] { da::checkFinite(kNaN, "F", "x"); }, "F: x must be finite, got nan");
  expectInvalid([] { da::checkNonNegative(kInf, "F", "x"); }, "got inf");
  expectInvalid([] { da::checkIndex(5, 5, "G", "index"); }, "G: index must be in [0, 5), got 5");
  expectInvalid([] { da::checkInRange(2.0, 0.0, 1.0, "H", "w"); }, "H: w must be in [0, 1], got 2");
}

TEST(Error, InvalidArgumentIsAStdInvalidArgument) {
  EXPECT_THROW(da::checkPositive(0.0, "F", "x"), std::invalid_argument);
  EXPECT_NO_THROW(da::checkPositive(1e-300, "F", "x"));
  EXPECT_NO_THROW(da::checkNonNegative(0.0, "F", "x"));
}

TEST(Error, ShapeAndFiniteChecksOnEigenObjects) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  EXPECT_NO_THROW(da::checkShape(m, 3, 3, "F", "m"));
  expectInvalid([&] { da::checkShape(m, 2, 3, "F", "m"); }, "m must be 2 x 3, got 3 x 3");
  m(1, 2) = kNaN;
  expectInvalid([&] { da::checkAllFinite(m, "F", "m"); }, "at (1, 2)");
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  da::Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    (void)c;
  }
  da::Rng d(42), e(43);
  int same = 0;
  for (int i = 0; i < 100; ++i)
    same += d.uniform01() == e.uniform01();
  EXPECT_EQ(same, 0);
}

TEST(Rng, UniformAndNormalMomentsMatch) {
  da::Rng rng(7);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(-1.0, 3.0);
    ASSERT_GE(u, -1.0);
    ASSERT_LT(u, 3.0);
    su += u;
    su2 += u * u;
    const double z = rng.normal(2.0, 0.5);
    sn += z;
    sn2 += z * z;
  }
  const double mu = su / n, vu = su2 / n - mu * mu;
  EXPECT_NEAR(mu, 1.0, 0.01);
  EXPECT_NEAR(vu, 16.0 / 12.0, 0.01);
  const double mn = sn / n, vn = sn2 / n - mn * mn;
  EXPECT_NEAR(mn, 2.0, 0.005);
  EXPECT_NEAR(vn, 0.25, 0.005);
}

TEST(Rng, BelowIsUnbiasedAndInRange) {
  da::Rng rng(1);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i)
    ++counts[rng.below(3)];
  for (int c : counts)
    EXPECT_NEAR(c, 10000, 400);
}

TEST(Rng, DerivedSeedsAreDistinctAndStable) {
  EXPECT_EQ(da::Rng::derive(5, 0), da::Rng::derive(5, 0));
  EXPECT_NE(da::Rng::derive(5, 0), da::Rng::derive(5, 1));
  EXPECT_NE(da::Rng::derive(5, 0), da::Rng::derive(6, 0));
}

TEST(Rng, RejectsBadArguments) {
  da::Rng rng(1);
  expectInvalid([&] { rng.uniform(1.0, 0.0); }, "Rng::uniform");
  expectInvalid([&] { rng.uniform(kNaN, 1.0); }, "Rng::uniform");
  expectInvalid([&] { rng.normal(0.0, -1.0); }, "Rng::normal");
  expectInvalid([&] { rng.below(0); }, "Rng::below");
}

TEST(FixedList, HoldsUpToCapacityAndRejectsMore) {
  da::FixedList<int, 2> l;
  EXPECT_TRUE(l.empty());
  l.push_back(3);
  l.push_back(4);
  EXPECT_EQ(l.size(), 2u);
  EXPECT_TRUE(l.contains(4));
  EXPECT_FALSE(l.contains(5));
  expectInvalid([&] { l.push_back(5); }, "capacity 2");
}

TEST(Stopwatch, CountsUpFromItsStartAndRestarts) {
  deltaarray::Stopwatch watch;
  const double a = watch.seconds();
  volatile double sink = 0.0;
  for (int k = 0; k < 200000; ++k)
    sink = sink + 1e-9 * k;
  const double b = watch.seconds();
  EXPECT_GE(a, 0.0);
  EXPECT_GT(b, a);  // steady clock: strictly later after real work
  watch.restart();
  EXPECT_LT(watch.seconds(), b);  // restarted: less time than the loop alone took
  EXPECT_GE(watch.seconds(), 0.0);
}
