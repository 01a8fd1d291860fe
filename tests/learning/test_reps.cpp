// Tests of episodic REPS: the dual, its solvers, the weighting and the search.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "deltaarray/learning/reps.hpp"

namespace {

using deltaarray::BisectionDual;
using deltaarray::CovarianceKind;
using deltaarray::GaussianPolicy;
using deltaarray::NewtonDual;
using deltaarray::Reps;
using deltaarray::repsDual;
using deltaarray::RepsDualStatus;
using deltaarray::RepsOptions;
using deltaarray::RepsType;
using deltaarray::repsWeighting;
using deltaarray::Rng;

using deltaarray::test::thrownMessage;

Eigen::VectorXd randomReturns(Rng& rng, Eigen::Index n, double scale, double offset) {
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n; ++i)
    r[i] = offset + scale * rng.normal();
  return r;
}

// KL(p || uniform) computed directly from normalised weights, independent of the library.
double klFromWeights(const Eigen::VectorXd& p) {
  double kl = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (p[i] > 0.0) kl += p[i] * std::log(static_cast<double>(p.size()) * p[i]);
  }
  return kl;
}

// The dual from its definition, without the max shift (fine for moderate returns / eta).
double naiveDual(const Eigen::VectorXd& r, double eps, double eta) {
  return eta * eps + eta * std::log((r / eta).array().exp().mean());
}

static_assert(deltaarray::is_reps_dual_solver_v<NewtonDual>);
static_assert(deltaarray::is_reps_dual_solver_v<BisectionDual>);
static_assert(!deltaarray::is_reps_dual_solver_v<int>);

TEST(RepsDual, StatusNames) {
  EXPECT_STREQ(toString(RepsDualStatus::kConverged), "converged");
  EXPECT_STREQ(toString(RepsDualStatus::kConstraintInactive), "constraint_inactive");
  EXPECT_STREQ(toString(RepsDualStatus::kNoInformation), "no_information");
  EXPECT_STREQ(toString(RepsDualStatus::kMaxIterations), "max_iterations");
}

TEST(RepsDual, MatchesDefinitionAndItsDerivatives) {
  Rng rng(1);
  const Eigen::VectorXd r = randomReturns(rng, 20, 2.0, 1.0);
  for (double eta : {0.3, 1.0, 4.0}) {
    const auto v = repsDual(r, 0.7, eta);
    EXPECT_NEAR(v.value, naiveDual(r, 0.7, eta), 1e-12);
    const double h = 1e-5 * eta;
    const double fd = (naiveDual(r, 0.7, eta + h) - naiveDual(r, 0.7, eta - h)) / (2 * h);
    EXPECT_NEAR(v.derivative, fd, 1e-7);
    const double fd2 =
        (repsDual(r, 0.7, eta + h).derivative - repsDual(r, 0.7, eta - h).derivative) / (2 * h);
    EXPECT_NEAR(v.second, fd2, 1e-6 * std::max(1.0, std::abs(fd2)));
    EXPECT_GE(v.second, 0.0);
  }
}

TEST(RepsDual, IsStableForHugeReturns) {
  Eigen::VectorXd r(4);
  r << 1e6, 1e6 + 3.0, 1e6 - 2.0, 1e6 + 1.0;
  const auto v = repsDual(r, 0.5, 0.01);  // exp(1e8) would overflow without the shift
  EXPECT_TRUE(std::isfinite(v.value));
  EXPECT_NEAR(v.value, 0.005 + 1e6 + 3.0 + 0.01 * std::log(0.25), 1e-6);
  Eigen::VectorXd big(3);
  big << 1e308, -1e308, 5e307;
  const auto w = repsWeighting(big, 0.5);
  EXPECT_TRUE(w.weights.allFinite());
  EXPECT_TRUE(std::isfinite(w.eta) && w.eta > 0.0);
  EXPECT_LE(w.kl, 0.5);
  EXPECT_NEAR(w.kl, 0.5, 1e-9);
}

TEST(RepsWeighting, AchievedKlIsEpsilonAcrossManyRandomReturnSets) {
  Rng rng(2024);
  int active = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const auto n = static_cast<Eigen::Index>(2 + rng.below(300));
    const double eps = std::exp(rng.uniform(std::log(1e-3), std::log(3.0)));
    const double scale = std::exp(rng.uniform(std::log(1e-6), std::log(1e6)));
    Eigen::VectorXd r = randomReturns(rng, n, scale, rng.uniform(-1e3, 1e3));
    if (trial % 5 == 0) r = scale * randomReturns(rng, n, 2.0, 0.0).array().exp();  // heavy tail
    const auto w = repsWeighting(r, eps);
    ASSERT_TRUE(w.weights.allFinite());
    EXPECT_NEAR(w.weights.sum(), 1.0, 1e-12);
    const double kl = klFromWeights(w.weights);
    if (eps < std::log(static_cast<double>(n))) {
      ++active;
      ASSERT_EQ(w.status, RepsDualStatus::kConverged) << "trial " << trial;
      // Never above the bound, and active: equal to it within the solver tolerance.
      EXPECT_LE(w.kl, eps) << "trial " << trial;
      EXPECT_GE(w.kl, eps * (1.0 - 1e-9)) << "trial " << trial;
      EXPECT_NEAR(kl, w.kl, 1e-9 * std::max(1.0, eps)) << "trial " << trial;
      EXPECT_LE(w.iterations, 15) << "trial " << trial;
    } else {
      EXPECT_EQ(w.status, RepsDualStatus::kConstraintInactive);
      EXPECT_LE(w.kl, eps);
    }
    EXPECT_GE(w.effectiveSampleSize, 1.0 - 1e-12);
    EXPECT_LE(w.effectiveSampleSize, static_cast<double>(n) * (1.0 + 1e-12));
  }
  EXPECT_GT(active, 500);
}

TEST(RepsWeighting, MinimiserMatchesBruteForceGridSearch) {
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd r = randomReturns(rng, 30, rng.uniform(0.1, 10.0), 0.0);
    const double eps = rng.uniform(0.05, 2.0);
    const auto w = repsWeighting(r, eps);
    // Grid over log(eta): 40001 points over 12 decades around the solution's scale.
    double bestEta = 0.0, bestG = std::numeric_limits<double>::infinity();
    const double lo = std::log(1e-4), hi = std::log(1e8);
    for (int i = 0; i <= 40000; ++i) {
      const double eta = std::exp(lo + (hi - lo) * i / 40000.0);
      const double g = repsDual(r, eps, eta).value;
      if (g < bestG) {
        bestG = g;
        bestEta = eta;
      }
    }
    const double step = (hi - lo) / 40000.0;  // grid spacing in log(eta)
    EXPECT_LT(std::abs(std::log(w.eta) - std::log(bestEta)), 2.0 * step) << "trial " << trial;
    EXPECT_LE(w.dual, bestG + 1e-12 * std::abs(bestG));
    EXPECT_NEAR(w.dual, repsDual(r, eps, w.eta).value, 1e-12 * std::max(1.0, std::abs(w.dual)));
  }
}

TEST(RepsWeighting, NewtonAgreesWithBisectionAndIsFaster) {
  Rng rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd r = randomReturns(rng, 50, 3.0, 1.0);
    const auto a = repsWeighting(r, 0.4);
    const auto b = repsWeighting(r, 0.4, BisectionDual{});
    EXPECT_NEAR(a.eta, b.eta, 1e-9 * b.eta);
    EXPECT_LT((a.weights - b.weights).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(a.iterations, b.iterations);
  }
}

TEST(RepsWeighting, WeightsAreExponentialsOfReturnsOverEta) {
  Eigen::VectorXd r(5);
  r << 1.0, 2.0, 3.0, 4.0, 5.5;
  const auto w = repsWeighting(r, 0.5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(w.weights[i] / w.weights[4], std::exp((r[i] - r[4]) / w.eta), 1e-14);
  }
  EXPECT_NEAR(w.effectiveSampleSize, 1.0 / w.weights.squaredNorm(), 1e-12);
  // Shifting all returns changes neither eta nor the weights.
  const auto s = repsWeighting((r.array() + 1234.5).matrix(), 0.5);
  EXPECT_NEAR(s.eta, w.eta, 1e-9 * w.eta);
  EXPECT_LT((s.weights - w.weights).cwiseAbs().maxCoeff(), 1e-10);
  // Scaling the returns scales eta.
  const auto t = repsWeighting((r * 1000.0).eval(), 0.5);
  EXPECT_NEAR(t.eta, 1000.0 * w.eta, 1e-6 * w.eta);
}

TEST(RepsWeighting, EqualReturnsGiveUniformWeights) {
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(7, 3.25);
  const auto w = repsWeighting(r, 0.5);
  EXPECT_EQ(w.status, RepsDualStatus::kNoInformation);
  for (int i = 0; i < 7; ++i)
    EXPECT_DOUBLE_EQ(w.weights[i], 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(w.kl, 0.0);
  EXPECT_DOUBLE_EQ(w.effectiveSampleSize, 7.0);
  EXPECT_DOUBLE_EQ(w.dual, 3.25);
}

TEST(RepsWeighting, InactiveConstraintSharesWeightAmongTheBest) {
  Eigen::VectorXd r(4);
  r << 1.0, 3.0, 3.0, 2.0;
  const auto w = repsWeighting(r, 1.0);  // log(4 / 2) < 1
  EXPECT_EQ(w.status, RepsDualStatus::kConstraintInactive);
  EXPECT_EQ(w.weights, Eigen::Vector4d(0.0, 0.5, 0.5, 0.0));
  EXPECT_DOUBLE_EQ(w.kl, std::log(2.0));
  EXPECT_DOUBLE_EQ(w.eta, 0.0);
}

// Ctrl-C (core/interrupt.hpp) during a search: the epoch running is told, no other is asked.
TEST(Reps, AnInterruptStopsTheRunWithinOneEpoch) {
  const deltaarray::test::ClearInterruptAtExit clear;
  Reps reps(GaussianPolicy::isotropic(Eigen::Vector2d::Zero(), 1.0), RepsOptions{}, 4);
  int episodes = 0;
  const auto objective = [&](const Eigen::VectorXd& w) {
    ++episodes;
    deltaarray::requestInterrupt();  // as the SIGINT handler does, in the first episode
    return -w.squaredNorm();
  };
  try {
    reps.run(objective, 10);
    ADD_FAILURE() << "expected interrupted_error";
  } catch (const deltaarray::interrupted_error& e) {
    EXPECT_EQ(std::string(e.what()), "RepsType::run: interrupted (Ctrl-C)");
  }
  EXPECT_EQ(episodes, RepsOptions{}.samplesPerEpoch);
  EXPECT_EQ(reps.epoch(), 1);
}

TEST(Reps, EqualReturnsLeaveTheDistributionUnchanged) {
  const GaussianPolicy init(Eigen::Vector3d(1.0, 2.0, 3.0), 0.5 * Eigen::MatrixXd::Identity(3, 3));
  Reps reps(init, RepsOptions{}, 4);
  reps.ask();
  const auto up = reps.tell(Eigen::VectorXd::Constant(5, -2.0));
  EXPECT_EQ(up.weighting.status, RepsDualStatus::kNoInformation);
  EXPECT_EQ(reps.policy().mean(), init.mean());
  EXPECT_EQ(reps.policy().covariance(), init.covariance());
  EXPECT_EQ(up.policyKl, 0.0);
}

TEST(Reps, UpdateIsTheWeightedMaximumLikelihoodFit) {
  Rng rng(3);
  for (auto kind : {CovarianceKind::kFull, CovarianceKind::kDiagonal}) {
    const GaussianPolicy init = GaussianPolicy::isotropic(Eigen::Vector3d::Zero(), 1.0, kind);
    RepsOptions o;
    o.epsilon = 0.3;
    Reps reps(init, o, 1);
    const Eigen::MatrixXd w = init.sample(40, rng);
    const Eigen::VectorXd r = -w.colwise().squaredNorm().transpose();
    const auto up = reps.tell(w, r);
    const Eigen::VectorXd& p = up.weighting.weights;
    Eigen::VectorXd m = Eigen::VectorXd::Zero(3);
    for (int i = 0; i < 40; ++i)
      m += p[i] * w.col(i);
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(3, 3);
    for (int i = 0; i < 40; ++i)
      c += p[i] * (w.col(i) - m) * (w.col(i) - m).transpose();
    if (kind == CovarianceKind::kDiagonal) c = Eigen::MatrixXd(c.diagonal().asDiagonal());
    EXPECT_LT((reps.policy().mean() - m).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((reps.policy().covariance() - c).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_FALSE(up.covarianceFloored);
    EXPECT_GT(up.policyKl, 0.0);
    EXPECT_NEAR(up.weighting.kl, 0.3, 1e-9);
    EXPECT_EQ(up.maxReturn, r.maxCoeff());
  }
}

TEST(Reps, CovarianceFloorKeepsTheSearchFromCollapsing) {
  for (auto kind : {CovarianceKind::kFull, CovarianceKind::kDiagonal}) {
    RepsOptions o;
    o.epsilon = 2.0;  // > log 5: all weight on the single best sample
    o.covarianceFloor = 1e-3;
    Reps reps(GaussianPolicy::isotropic(Eigen::Vector2d::Zero(), 1.0, kind), o, 2);
    reps.ask();
    const auto up = reps.tell((Eigen::VectorXd(5) << 1, 2, 5, 3, 4).finished());
    EXPECT_TRUE(up.covarianceFloored);
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(reps.policy().covariance()).eigenvalues();
    EXPECT_NEAR(ev.minCoeff(), 1e-3, 1e-12);
    EXPECT_NEAR(ev.maxCoeff(), 1e-3, 1e-12);
  }
}

TEST(Reps, FloorWithFewerSamplesThanDimensionsMatchesEigenClamp) {
  // n < d takes the Gram-matrix path; it must equal the d x d eigen-decomposition clamp.
  Rng rng(8);
  for (int trial = 0; trial < 5; ++trial) {
    const int d = 12, n = 5;
    const GaussianPolicy init = GaussianPolicy::isotropic(Eigen::VectorXd::Zero(d), 1.0);
    RepsOptions o;
    o.covarianceFloor = 0.05;
    Reps reps(init, o, 1);
    const Eigen::MatrixXd w = init.sample(n, rng);
    const Eigen::VectorXd r = -w.colwise().squaredNorm().transpose();
    const auto up = reps.tell(w, r);
    const Eigen::VectorXd& p = up.weighting.weights;
    const Eigen::VectorXd m = w * p;
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(d, d);
    for (int i = 0; i < n; ++i)
      c += p[i] * (w.col(i) - m) * (w.col(i) - m).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c);
    const Eigen::MatrixXd expected = es.eigenvectors() *
                                     es.eigenvalues().cwiseMax(0.05).asDiagonal() *
                                     es.eigenvectors().transpose();
    EXPECT_TRUE(up.covarianceFloored);
    EXPECT_LT((reps.policy().covariance() - expected).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(es.eigenvalues().maxCoeff(), 0.1);  // the clamp is not all there is
  }
}

double quadraticReturn(const Eigen::VectorXd& w, const Eigen::VectorXd& opt) {
  return -(w - opt).squaredNorm();
}

TEST(Reps, ConvergesOnAQuadraticIn2Dimensions) {
  const Eigen::Vector2d opt(0.7, -1.2);
  for (auto kind : {CovarianceKind::kFull, CovarianceKind::kDiagonal}) {
    RepsOptions o;
    o.samplesPerEpoch = 20;
    o.epsilon = 0.5;
    Reps reps(GaussianPolicy::isotropic(Eigen::Vector2d::Zero(), 1.0, kind), o, 10);
    reps.run([&](const Eigen::VectorXd& w) { return quadraticReturn(w, opt); }, 100);
    EXPECT_LT((reps.policy().mean() - opt).norm(), 1e-3);
  }
}

TEST(Reps, ConvergesOnAQuadraticIn10Dimensions) {
  const Eigen::VectorXd opt = Eigen::VectorXd::LinSpaced(10, -1.0, 1.0);
  RepsOptions o;
  o.samplesPerEpoch = 50;
  o.epsilon = 0.5;
  Reps reps(GaussianPolicy::isotropic(Eigen::VectorXd::Zero(10), 1.0, CovarianceKind::kDiagonal), o,
            11);
  reps.run([&](const Eigen::VectorXd& w) { return quadraticReturn(w, opt); }, 100);
  EXPECT_LT((reps.policy().mean() - opt).norm(), 1e-3);
  // Full covariance, more samples per epoch (55 parameters of covariance to fit).
  o.samplesPerEpoch = 100;
  Reps full(GaussianPolicy::isotropic(Eigen::VectorXd::Zero(10), 1.0), o, 12);
  full.run([&](const Eigen::VectorXd& w) { return quadraticReturn(w, opt); }, 150);
  EXPECT_LT((full.policy().mean() - opt).norm(), 1e-2);
}

TEST(Reps, FiveSamplesPerEpochStillImproves) {
  // The paper's setting: 5 episodes per epoch, 50 epochs. In 2 dimensions plain REPS
  // improves on average over seeds (single seeds can stall: the weighted ML covariance of 5
  // samples shrinks fast). In 10 dimensions 5 samples cannot even span the space, so plain
  // REPS collapses; reusing the last 5 epochs' samples makes every seed improve.
  struct Case {
    int dim, reuse;
    double maxRatio;  // mean final squared error / initial squared error
  };
  for (const Case& c : {Case{2, 0, 0.5}, Case{2, 5, 0.1}, Case{10, 5, 0.3}}) {
    const Eigen::VectorXd opt = Eigen::VectorXd::LinSpaced(c.dim, -1.0, 1.0);
    double total = 0.0;
    int improved = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      RepsOptions o;
      o.samplesPerEpoch = 5;
      o.reuseEpochs = c.reuse;
      Reps reps(
          GaussianPolicy::isotropic(Eigen::VectorXd::Zero(c.dim), 1.0, CovarianceKind::kDiagonal),
          o, seed);
      reps.run([&](const Eigen::VectorXd& w) { return quadraticReturn(w, opt); }, 50);
      const double err = (reps.policy().mean() - opt).squaredNorm();
      total += err / 20.0;
      improved += err < opt.squaredNorm();
    }
    EXPECT_LT(total, c.maxRatio * opt.squaredNorm()) << "dim " << c.dim << " reuse " << c.reuse;
    EXPECT_GE(improved, c.reuse > 0 ? 20 : 15) << "dim " << c.dim << " reuse " << c.reuse;
  }
}

TEST(Reps, SampleReuseHelpsWithFiveSamples) {
  const Eigen::VectorXd opt = Eigen::VectorXd::LinSpaced(10, -1.0, 1.0);
  double plain = 0.0, reuse = 0.0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    for (int k : {0, 10}) {
      RepsOptions o;
      o.reuseEpochs = k;
      Reps reps(
          GaussianPolicy::isotropic(Eigen::VectorXd::Zero(10), 1.0, CovarianceKind::kDiagonal), o,
          seed);
      reps.run([&](const Eigen::VectorXd& w) { return quadraticReturn(w, opt); }, 100);
      (k == 0 ? plain : reuse) += (reps.policy().mean() - opt).norm();
    }
  }
  EXPECT_LT(reuse, 0.5 * plain);
}

TEST(Reps, SameSeedSameResult) {
  const Eigen::VectorXd opt = Eigen::VectorXd::LinSpaced(4, -1.0, 1.0);
  auto runOnce = [&](std::uint64_t seed) {
    Reps reps(GaussianPolicy::isotropic(Eigen::VectorXd::Zero(4), 1.0), RepsOptions{}, seed);
    reps.run([&](const Eigen::VectorXd& w) { return quadraticReturn(w, opt); }, 30);
    return reps.policy();
  };
  const GaussianPolicy a = runOnce(42), b = runOnce(42), c = runOnce(43);
  EXPECT_EQ(a.mean(), b.mean());
  EXPECT_EQ(a.covariance(), b.covariance());
  EXPECT_NE(a.mean(), c.mean());
}

TEST(Reps, BisectionPolicyGivesTheSameSearch) {
  const Eigen::VectorXd opt = Eigen::VectorXd::LinSpaced(3, -1.0, 1.0);
  Reps a(GaussianPolicy::isotropic(Eigen::VectorXd::Zero(3), 1.0), RepsOptions{}, 5);
  RepsType<BisectionDual> b(GaussianPolicy::isotropic(Eigen::VectorXd::Zero(3), 1.0), RepsOptions{},
                            5);
  auto f = [&](const Eigen::VectorXd& w) { return quadraticReturn(w, opt); };
  a.run(f, 10);
  b.run(f, 10);
  EXPECT_LT((a.policy().mean() - b.policy().mean()).norm(), 1e-6);
}

TEST(Reps, RunCallsBackEveryEpochAndStopsEarly) {
  Reps reps(GaussianPolicy::isotropic(Eigen::Vector2d::Zero(), 1.0), RepsOptions{}, 1);
  std::vector<int> seen;
  const auto res = reps.run([](const Eigen::VectorXd& w) { return -w.squaredNorm(); }, 20,
                            [&](const deltaarray::RepsEpoch& e) {
                              seen.push_back(e.epoch);
                              EXPECT_LE(e.update->weighting.kl, 0.5);
                              EXPECT_EQ(e.policy, &reps.policy());
                              return e.epoch < 6;
                            });
  EXPECT_TRUE(res.stoppedEarly);
  EXPECT_EQ(res.epochs, 7);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(reps.epoch(), 7);
  EXPECT_EQ(res.bestReturn, reps.bestReturn());
  EXPECT_EQ(-res.bestSample.squaredNorm(), res.bestReturn);
  int calls = 0;
  const auto all = reps.run([](const Eigen::VectorXd& w) { return -w.squaredNorm(); }, 3,
                            [&](const deltaarray::RepsEpoch&) { ++calls; });
  EXPECT_EQ(calls, 3);
  EXPECT_FALSE(all.stoppedEarly);
}

TEST(Reps, RejectsBadInput) {
  const GaussianPolicy init = GaussianPolicy::isotropic(Eigen::Vector2d::Zero(), 1.0);
  Reps reps(init, RepsOptions{}, 1);
  EXPECT_NE(thrownMessage([&] { reps.tell(Eigen::VectorXd::Zero(5)); }).find("call ask() first"),
            std::string::npos);
  reps.ask();
  EXPECT_NE(thrownMessage([&] {
              reps.tell(Eigen::VectorXd::Zero(4));
            }).find("RepsType::tell: need one return per sample"),
            std::string::npos);
  reps.ask();
  EXPECT_NE(thrownMessage([&] {
              reps.tell((Eigen::VectorXd(5) << 1, 2, NAN, 4, 5).finished());
            }).find("RepsType::tell: return 2 must be finite, got nan"),
            std::string::npos);
  reps.ask();
  EXPECT_THROW(reps.tell((Eigen::VectorXd(5) << 1, 2, INFINITY, 4, 5).finished()),
               deltaarray::invalid_argument);
  reps.ask();
  EXPECT_THROW(reps.tell((Eigen::VectorXd(5) << 1, 2, -INFINITY, 4, 5).finished()),
               deltaarray::invalid_argument);
  EXPECT_NE(thrownMessage([&] {
              reps.tell(Eigen::MatrixXd(2, 0), Eigen::VectorXd());
            }).find("empty batch"),
            std::string::npos);
  EXPECT_THROW(reps.tell(Eigen::MatrixXd::Zero(3, 5), Eigen::VectorXd::Zero(5)),
               deltaarray::invalid_argument);
  Eigen::MatrixXd nanSamples = Eigen::MatrixXd::Zero(2, 5);
  nanSamples(1, 3) = NAN;
  EXPECT_THROW(reps.tell(nanSamples, Eigen::VectorXd::LinSpaced(5, 0, 1)),
               deltaarray::invalid_argument);
  EXPECT_THROW(reps.ask(1), deltaarray::invalid_argument);
  // The policy survived every rejected call.
  EXPECT_EQ(reps.policy().mean(), init.mean());

  RepsOptions o;
  o.epsilon = 0.0;
  EXPECT_NE(
      thrownMessage([&] { Reps(init, o, 1); }).find("RepsType: epsilon must be finite and > 0"),
      std::string::npos);
  o.epsilon = -1.0;
  EXPECT_THROW(Reps(init, o, 1), deltaarray::invalid_argument);
  o.epsilon = NAN;
  EXPECT_THROW(Reps(init, o, 1), deltaarray::invalid_argument);
  o = RepsOptions{};
  o.samplesPerEpoch = 1;
  EXPECT_THROW(Reps(init, o, 1), deltaarray::invalid_argument);
  o = RepsOptions{};
  o.covarianceFloor = 0.0;
  EXPECT_THROW(Reps(init, o, 1), deltaarray::invalid_argument);
  o = RepsOptions{};
  o.reuseEpochs = -1;
  EXPECT_THROW(Reps(init, o, 1), deltaarray::invalid_argument);

  EXPECT_NE(thrownMessage([] {
              repsWeighting(Eigen::VectorXd(), 0.5);
            }).find("repsWeighting: returns must not be empty"),
            std::string::npos);
  EXPECT_NE(thrownMessage([] {
              repsWeighting(Eigen::Vector2d(1.0, 2.0), 0.0);
            }).find("repsWeighting: epsilon must be finite and > 0"),
            std::string::npos);
  EXPECT_THROW(repsWeighting(Eigen::Vector2d(1.0, NAN), 0.5), deltaarray::invalid_argument);
  EXPECT_THROW(repsDual(Eigen::Vector2d(1.0, 2.0), 0.5, 0.0), deltaarray::invalid_argument);
  EXPECT_THROW(reps.run([](const Eigen::VectorXd&) { return NAN; }, 1),
               deltaarray::invalid_argument);
}

}  // namespace
