// Tests of k-nearest-neighbour regression (the learnable-bias bar of the inverse models).
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "deltaarray/core/random.hpp"
#include "deltaarray/learning/knn.hpp"

namespace {

using deltaarray::KnnFoldScore;
using deltaarray::KnnRegressor;
using deltaarray::test::expectInvalid;

// A 1-D line of samples x = 0..n-1 with target 2 x.
void lineSamples(int n, Eigen::MatrixXd& in, Eigen::MatrixXd& out) {
  in.resize(1, n);
  out.resize(1, n);
  for (int j = 0; j < n; ++j) {
    in(0, j) = j;
    out(0, j) = 2.0 * j;
  }
}

TEST(KnnRegressor, AveragesTheKNearestTargets) {
  Eigen::MatrixXd in;
  Eigen::MatrixXd out;
  lineSamples(10, in, out);
  const KnnRegressor one(in, out, 1);
  EXPECT_DOUBLE_EQ(one.predict(Eigen::VectorXd::Constant(1, 3.2)).value(0), 6.0);
  const KnnRegressor three(in, out, 3);
  // Nearest to 3.2: 3, 4, 2 -> mean target 6.
  EXPECT_DOUBLE_EQ(three.predict(Eigen::VectorXd::Constant(1, 3.2)).value(0), 6.0);
  // Nearest to 3.6: 4, 3, 5 -> 8.
  EXPECT_DOUBLE_EQ(three.predict(Eigen::VectorXd::Constant(1, 3.6)).value(0), 8.0);
}

TEST(KnnRegressor, FlagsQueriesBeyondTheDataAsExtrapolated) {
  Eigen::MatrixXd in;
  Eigen::MatrixXd out;
  lineSamples(10, in, out);
  const KnnRegressor m(in, out, 2);
  EXPECT_DOUBLE_EQ(m.coverageRadius(), 1.0);
  const auto inside = m.predict(Eigen::VectorXd::Constant(1, 9.5));
  EXPECT_FALSE(inside.extrapolated);
  EXPECT_DOUBLE_EQ(inside.nearestDistance, 0.5);
  const auto outside = m.predict(Eigen::VectorXd::Constant(1, 11.5));
  EXPECT_TRUE(outside.extrapolated);
  EXPECT_DOUBLE_EQ(outside.nearestDistance, 2.5);
}

TEST(KnnRegressor, CrossValidationPicksLargeKForNoiseAndSmallKForAStep) {
  // A constant plus noise: averaging more neighbours only helps, the largest k wins.
  deltaarray::Rng rng(3);
  const int n = 200;
  Eigen::MatrixXd in(2, n);
  Eigen::MatrixXd noisy(1, n);
  Eigen::MatrixXd step(1, n);
  for (int j = 0; j < n; ++j) {
    in(0, j) = rng.uniform(0.0, 1.0);
    in(1, j) = rng.uniform(0.0, 1.0);
    noisy(0, j) = rng.normal(0.0, 1.0);
    step(0, j) = in(0, j) < 0.5 ? 0.0 : 10.0;  // noiseless: the nearest sample is best
  }
  std::vector<KnnFoldScore> scores;
  const std::vector<int> ks = {1, 4, 32};
  EXPECT_EQ(KnnRegressor::crossValidate(in, noisy, ks, 5, &scores).k(), 32);
  ASSERT_EQ(scores.size(), 3u);
  EXPECT_GT(scores[0].meanError, scores[2].meanError);
  EXPECT_EQ(KnnRegressor::crossValidate(in, step, ks, 5).k(), 1);
}

TEST(KnnRegressor, RefusesNonFiniteAndDuplicateSamples) {
  Eigen::MatrixXd in;
  Eigen::MatrixXd out;
  lineSamples(5, in, out);
  Eigen::MatrixXd bad = in;
  bad(0, 2) = std::numeric_limits<double>::quiet_NaN();
  expectInvalid([&] { KnnRegressor(bad, out, 1); }, "KnnRegressor: inputs must be finite");
  Eigen::MatrixXd badOut = out;
  badOut(0, 4) = std::numeric_limits<double>::infinity();
  expectInvalid([&] { KnnRegressor(in, badOut, 1); }, "KnnRegressor: targets must be finite");
  Eigen::MatrixXd dup = in;
  dup(0, 3) = dup(0, 1);
  expectInvalid([&] { KnnRegressor(dup, out, 1); },
                "KnnRegressor: duplicate sample: columns 1 and 3 have the same input");
  expectInvalid([&] { KnnRegressor::crossValidate(dup, out, {1}, 2); },
                "KnnRegressor::crossValidate: duplicate sample");
  expectInvalid([&] { KnnRegressor(in, out, 6); }, "k must be in [1, 5], got 6");
  expectInvalid([&] { KnnRegressor::crossValidate(in, out, {5}, 5); },
                "candidate k must be in [1, 4]");
  expectInvalid([&] { KnnRegressor(in, out, 1).predict(Eigen::VectorXd::Zero(2)); },
                "query must have 1 coordinates, got 2");
  expectInvalid([&] { KnnRegressor().predict(Eigen::VectorXd::Zero(1)); }, "holds no samples");
}

}  // namespace
