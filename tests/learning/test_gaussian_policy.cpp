// Tests of the Gaussian search distribution.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <string>

#include "deltaarray/core/types.hpp"
#include "deltaarray/learning/gaussian_policy.hpp"

namespace {

using deltaarray::CovarianceKind;
using deltaarray::GaussianPolicy;
using deltaarray::Rng;

using deltaarray::test::thrownMessage;

Eigen::MatrixXd spd3() {
  Eigen::MatrixXd c(3, 3);
  c << 2.0, 0.6, -0.3, 0.6, 1.0, 0.2, -0.3, 0.2, 0.5;
  return c;
}

TEST(GaussianPolicy, SampleMomentsMatchMeanAndCovariance) {
  const Eigen::Vector3d mean(1.0, -2.0, 0.5);
  const GaussianPolicy p(mean, spd3());
  Rng rng(7);
  const Eigen::MatrixXd s = p.sample(200000, rng);
  const Eigen::VectorXd m = s.rowwise().mean();
  const Eigen::MatrixXd c = (s.colwise() - m) * (s.colwise() - m).transpose() / 200000.0;
  // Standard error of the mean is sqrt(2 / 2e5) ~ 3e-3; of a covariance entry ~ 6e-3.
  EXPECT_LT((m - mean).cwiseAbs().maxCoeff(), 0.015);
  EXPECT_LT((c - spd3()).cwiseAbs().maxCoeff(), 0.03);
}

TEST(GaussianPolicy, DiagonalSamplesHaveTheGivenVariances) {
  const GaussianPolicy p =
      GaussianPolicy::diagonal(Eigen::Vector2d(0.0, 3.0), Eigen::Vector2d(4.0, 0.25));
  EXPECT_TRUE(p.isDiagonal());
  Rng rng(3);
  const Eigen::MatrixXd s = p.sample(100000, rng);
  const Eigen::VectorXd m = s.rowwise().mean();
  const Eigen::VectorXd var = (s.colwise() - m).array().square().rowwise().mean();
  EXPECT_NEAR(m[0], 0.0, 0.03);
  EXPECT_NEAR(m[1], 3.0, 0.01);
  EXPECT_NEAR(var[0], 4.0, 0.06);
  EXPECT_NEAR(var[1], 0.25, 0.004);
  EXPECT_DOUBLE_EQ(p.stddevs()[0], 2.0);
}

TEST(GaussianPolicy, SameSeedSameSamples) {
  const GaussianPolicy p(Eigen::Vector3d::Zero(), spd3());
  Rng a(11), b(11), c(12);
  const Eigen::MatrixXd sa = p.sample(5, a);
  EXPECT_EQ(sa, p.sample(5, b));
  EXPECT_NE(sa, p.sample(5, c));
}

TEST(GaussianPolicy, LogDensityMatchesClosedForm) {
  const GaussianPolicy p =
      GaussianPolicy::diagonal(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(4.0, 9.0));
  const Eigen::Vector2d x(2.0, -1.0);
  const double expected = -0.5 * (0.25 + 1.0) - std::log(2.0 * deltaarray::kPi * 2.0 * 3.0);
  EXPECT_NEAR(p.logDensity(x), expected, 1e-13);
  const GaussianPolicy f(Eigen::Vector3d::Zero(), spd3());
  const Eigen::Vector3d y(0.3, -0.2, 0.1);
  const double quad = y.dot(spd3().inverse() * y);
  EXPECT_NEAR(
      f.logDensity(y),
      -0.5 * (quad + std::log(spd3().determinant()) + 3.0 * std::log(2.0 * deltaarray::kPi)),
      1e-12);
}

TEST(GaussianPolicy, KlDivergenceMatchesClosedForm) {
  const GaussianPolicy p = GaussianPolicy::diagonal(Eigen::VectorXd::Constant(1, 1.0),
                                                    Eigen::VectorXd::Constant(1, 4.0));
  const GaussianPolicy q = GaussianPolicy::diagonal(Eigen::VectorXd::Constant(1, 0.0),
                                                    Eigen::VectorXd::Constant(1, 1.0));
  // KL(N(1, 4) || N(0, 1)) = log(1/2) + (4 + 1) / 2 - 1/2.
  EXPECT_NEAR(GaussianPolicy::klDivergence(p, q), std::log(0.5) + 2.5 - 0.5, 1e-14);
  const GaussianPolicy f(Eigen::Vector3d(0.1, 0.2, 0.3), spd3());
  EXPECT_NEAR(GaussianPolicy::klDivergence(f, f), 0.0, 1e-14);
  // The O(d) diagonal path agrees with the general (Cholesky) path.
  const Eigen::Vector3d va(0.5, 2.0, 1.5), vb(1.0, 0.3, 4.0);
  const Eigen::Vector3d ma(0.1, -0.4, 2.0), mb(-1.0, 0.2, 0.0);
  const double diag = GaussianPolicy::klDivergence(GaussianPolicy::diagonal(ma, va),
                                                   GaussianPolicy::diagonal(mb, vb));
  const double full =
      GaussianPolicy::klDivergence(GaussianPolicy(ma, Eigen::MatrixXd(va.asDiagonal())),
                                   GaussianPolicy(mb, Eigen::MatrixXd(vb.asDiagonal())));
  EXPECT_NEAR(diag, full, 1e-13);
  EXPECT_GT(diag, 0.5);
}

TEST(GaussianPolicy, RejectsBadInput) {
  Eigen::MatrixXd singular(2, 2);
  singular << 1.0, 1.0, 1.0, 1.0;
  EXPECT_NE(thrownMessage([&] {
              GaussianPolicy(Eigen::Vector2d::Zero(), singular);
            }).find("GaussianPolicy::setCovariance: covariance must be positive definite"),
            std::string::npos);
  Eigen::MatrixXd asym(2, 2);
  asym << 1.0, 0.5, 0.0, 1.0;
  EXPECT_NE(thrownMessage([&] { GaussianPolicy(Eigen::Vector2d::Zero(), asym); }).find("symmetric"),
            std::string::npos);
  EXPECT_NE(thrownMessage([&] {
              GaussianPolicy::diagonal(Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 0.0));
            }).find("singular covariance"),
            std::string::npos);
  EXPECT_THROW(GaussianPolicy(Eigen::Vector3d::Zero(), Eigen::MatrixXd::Identity(2, 2)),
               deltaarray::invalid_argument);
  EXPECT_THROW(GaussianPolicy(Eigen::Vector2d(NAN, 0.0), Eigen::MatrixXd::Identity(2, 2)),
               deltaarray::invalid_argument);
  EXPECT_THROW(GaussianPolicy(Eigen::VectorXd(), Eigen::MatrixXd()), deltaarray::invalid_argument);
  EXPECT_THROW(GaussianPolicy::isotropic(Eigen::Vector2d::Zero(), 0.0),
               deltaarray::invalid_argument);
  GaussianPolicy d =
      GaussianPolicy::isotropic(Eigen::Vector2d::Zero(), 1.0, CovarianceKind::kDiagonal);
  EXPECT_THROW(d.setCovariance(spd3().topLeftCorner(2, 2)), deltaarray::invalid_argument);
  Rng rng(1);
  EXPECT_THROW(d.sample(0, rng), deltaarray::invalid_argument);
  EXPECT_THROW(d.logDensity(Eigen::Vector3d::Zero()), deltaarray::invalid_argument);
}

}  // namespace
