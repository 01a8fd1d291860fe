// Fingertip trajectories (paper Sec. IV-A and V): shapes, analytic derivatives against finite
// differences, the smooth loop of the Gaussian profile, and bad input.
#include <deltaarray/core/random.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;
using da::Vec3;
using da::test::centralDifference;

namespace {
// Checks a trajectory's analytic velocity and acceleration against central differences of
// tipState at many times, for a few directions and phase offsets.
template <typename Traj>
void expectDerivativesMatchFiniteDifferences(const Traj& traj) {
  const double h = 1e-6 * traj.period();
  for (double theta : {0.0, 0.7, 2.5, -1.9}) {
    const Vec2 u(std::cos(theta), std::sin(theta));
    for (double phi : {0.0, 1.3, da::kPi}) {
      for (int k = 0; k < 50; ++k) {
        const double t = traj.period() * (k / 37.0 - 0.3);
        const auto s = da::tipState(traj, t, phi, u, 0.008);
        for (int c = 0; c < 3; ++c) {
          const double fdv = centralDifference(
              [&](double x) { return da::tipState(traj, x, phi, u, 0.008).p[c]; }, t, h);
          const double fda = centralDifference(
              [&](double x) { return da::tipState(traj, x, phi, u, 0.008).v[c]; }, t, h);
          EXPECT_NEAR(s.v[c], fdv, 1e-7 + 1e-6 * std::abs(fdv)) << "t " << t << " c " << c;
          EXPECT_NEAR(s.a[c], fda, 1e-5 + 1e-5 * std::abs(fda)) << "t " << t << " c " << c;
        }
      }
    }
  }
}
}  // namespace

TEST(Ellipse, IsThePapersEllipseWithTheContactHalfPushingAlongTheta) {
  const da::Ellipse e({0.01, 0.004, 0.5});
  const double theta = 0.6;
  const Vec2 u(std::cos(theta), std::sin(theta));
  for (int k = 0; k < 40; ++k) {
    const double t = k * 0.0173, phi = 0.4;
    const double arg = phi + t * da::kTwoPi / 0.5;  // = phi + t pi / f with f = period / 2
    const auto s = da::tipState(e, t, phi, u, e.stroke());
    // The paper's x, y with theta + pi; its z unchanged.
    EXPECT_NEAR(s.p.x(), 0.01 * std::cos(theta + da::kPi) * std::cos(arg), 1e-15);
    EXPECT_NEAR(s.p.y(), 0.01 * std::sin(theta + da::kPi) * std::cos(arg), 1e-15);
    EXPECT_NEAR(s.p.z(), 0.004 * std::sin(arg), 1e-15);
    if (s.p.z() > 1e-6) {
      EXPECT_GT(s.v.head<2>().dot(u), 0.0) << "up but moving backwards";
    }
    if (s.p.z() < -1e-6) {
      EXPECT_LT(s.v.head<2>().dot(u), 0.0);
    }
  }
}

TEST(Ellipse, VelocityAndAccelerationMatchFiniteDifferences) {
  expectDerivativesMatchFiniteDifferences(da::Ellipse({0.012, 0.005, 0.4}));
}

TEST(Ellipse, RejectsBadParameters) {
  da::test::expectInvalid([] { da::Ellipse({-0.01, 0.004, 0.5}); }, "Ellipse: d1");
  da::test::expectInvalid([] { da::Ellipse({0.01, da::test::kNaN, 0.5}); }, "Ellipse: d2");
  da::test::expectInvalid(
      [] {
        da::Ellipse({0.01, 0.004, 0.0});
      },
      "Ellipse: period (s) must be finite and > 0, got 0");
  da::test::expectInvalid([] { da::Ellipse({0.01, 0.004, da::test::kInf}); }, "period");
}

TEST(GaussianZProfile, DerivativesMatchFiniteDifferences) {
  da::Rng rng(5);
  da::GaussianZProfile<8>::Weights w;
  for (int i = 0; i < 8; ++i)
    w[i] = rng.uniform(-0.005, 0.006);
  for (double width : {0.03, 0.0625, 0.2, 0.9}) {
    const da::GaussianZProfile<8> p(w, width);
    for (int k = 0; k < 200; ++k) {
      const double psi = -7.0 + 14.0 * k / 199.0;
      const Eigen::Vector3d z = p.evaluate(psi);
      const double h = 1e-5;
      const double fd1 = centralDifference([&](double x) { return p.evaluate(x)[0]; }, psi, h);
      const double fd2 = centralDifference([&](double x) { return p.evaluate(x)[1]; }, psi, h);
      EXPECT_NEAR(z[1], fd1, 1e-8 + 1e-6 * std::abs(fd1)) << "width " << width << " psi " << psi;
      EXPECT_NEAR(z[2], fd2, 1e-7 + 1e-5 * std::abs(fd2)) << "width " << width << " psi " << psi;
    }
  }
}

// Time loops at the end of each cycle: the profile must be smooth there, not only periodic.
// Without the images of neighbouring cycles, z' jumps at the loop point; this test sees it.
TEST(GaussianZProfile, LoopsSmoothlyAcrossTheEndOfTheCycle) {
  da::GaussianZProfile<6>::Weights w;
  w << 0.004, -0.001, 0.0, 0.002, -0.003, 0.005;  // heavy weights next to the loop point
  const da::GaussianZProfile<6> p(w, 0.15);
  for (double eps : {1e-9, 1e-6}) {
    const Eigen::Vector3d before = p.evaluate(da::kTwoPi - eps), after = p.evaluate(eps);
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(before[d], after[d], 1e-6 * (1 + std::abs(after[d])));
  }
  // The derivative at the loop point equals the slope measured across it.
  const double fd = centralDifference([&](double x) { return p.evaluate(x)[0]; }, 0.0, 1e-5);
  EXPECT_NEAR(p.evaluate(0.0)[1], fd, 1e-9);
  for (int k = -3; k <= 3; ++k)
    EXPECT_NEAR(p.evaluate(1.234 + k * da::kTwoPi)[0], p.evaluate(1.234)[0], 1e-15);
}

TEST(GaussianZProfile, IsAPartitionOfUnityWeighting) {
  const da::GaussianZProfile<10> flat(da::GaussianZProfile<10>::Weights::Constant(0.003));
  da::Rng rng(9);
  da::GaussianZProfile<10>::Weights w;
  for (int i = 0; i < 10; ++i)
    w[i] = rng.uniform(-1.0, 1.0);
  const da::GaussianZProfile<10> p(w);
  for (int k = 0; k < 100; ++k) {
    const double psi = k * 0.0631;
    EXPECT_NEAR(flat.evaluate(psi)[0], 0.003, 1e-15);
    EXPECT_NEAR(flat.evaluate(psi)[1], 0.0, 1e-12);
    EXPECT_NEAR(p.basis(psi).sum(), 1.0, 1e-14);
    EXPECT_NEAR(p.basis(psi).dot(w), p.evaluate(psi)[0], 1e-14);
    EXPECT_LE(p.evaluate(psi)[0], w.maxCoeff());
    EXPECT_GE(p.evaluate(psi)[0], w.minCoeff());
  }
}

// Weights sampled from the ellipse's z at the centres reproduce the ellipse: the learning
// starts from the paper's ellipse. The error shrinks as N grows (measured: 5.5% of d2 for
// N = 10, 2.2% for N = 16, 1.5% for N = 20 with the default width 1 / (2N)).
TEST(GaussianZProfile, EllipseSampledWeightsReproduceTheEllipse) {
  const double d2 = 0.004;
  auto maxError = [&](const auto& p) {
    double e = 0;
    for (int k = 0; k < 2000; ++k) {
      const double psi = da::kTwoPi * k / 2000;
      e = std::max(e, std::abs(p.evaluate(psi)[0] - d2 * std::sin(psi)));
    }
    return e;
  };
  using P10 = da::GaussianZProfile<10>;
  using P16 = da::GaussianZProfile<16>;
  using P20 = da::GaussianZProfile<20>;
  const double e10 = maxError(P10(P10::ellipseWeights(d2)));
  const double e16 = maxError(P16(P16::ellipseWeights(d2)));
  const double e20 = maxError(P20(P20::ellipseWeights(d2)));
  EXPECT_LT(e10, 0.06 * d2);
  EXPECT_LT(e16, 0.025 * d2);
  EXPECT_LT(e20, 0.016 * d2);
  EXPECT_LT(e20, e16);
  EXPECT_LT(e16, e10);
  // A least-squares fit does better than sampling.
  Eigen::VectorXd psi(400), z(400);
  for (int k = 0; k < 400; ++k) {
    psi[k] = da::kTwoPi * k / 400;
    z[k] = d2 * std::sin(psi[k]);
  }
  const double fit10 = maxError(P10(P10::fit(psi, z)));
  EXPECT_LT(fit10, 0.02 * d2);
  EXPECT_LT(fit10, 0.5 * e10);
}

TEST(GaussianZTrajectory, KeepsTheEllipsesHorizontalMotion) {
  const da::Ellipse e({0.01, 0.004, 0.5});
  const auto g = da::GaussianZTrajectory<12>::fromEllipse(e);
  EXPECT_EQ(g.period(), e.period());
  EXPECT_EQ(g.stroke(), e.stroke());
  for (int k = 0; k < 30; ++k) {
    const double psi = 0.21 * k;
    EXPECT_DOUBLE_EQ(g.sample(psi).h, e.sample(psi).h);
    EXPECT_DOUBLE_EQ(g.sample(psi).dh, e.sample(psi).dh);
    EXPECT_DOUBLE_EQ(g.sample(psi).z, g.profile().evaluate(psi)[0]);
  }
  expectDerivativesMatchFiniteDifferences(g);
}

namespace {
// Brute-force reference of z, dz/dpsi, d2z/dpsi2: every Gaussian summed over many images, in
// long double, with every exponent shifted by the largest one (so nothing underflows).
template <int N>
Eigen::Vector3d bruteForceProfile(const typename da::GaussianZProfile<N>::Weights& w, double width,
                                  double psi) {
  using Real = long double;
  const Real sigma = width, s = Real(psi) / Real(da::kTwoPi);
  const int images = 4 + static_cast<int>(std::ceil(10.0 * width));
  std::vector<Real> x, exponent;
  std::vector<int> owner;
  for (int i = 0; i < N; ++i)
    for (int k = -images; k <= images; ++k) {
      const Real d = s - Real(i) / N - std::floor(s) + k;
      x.push_back(d);
      exponent.push_back(-d * d / (2 * sigma * sigma));
      owner.push_back(i);
    }
  const Real top = *std::max_element(exponent.begin(), exponent.end());
  Real A[3] = {0, 0, 0}, B[3] = {0, 0, 0};
  for (std::size_t j = 0; j < x.size(); ++j) {
    const Real e = std::exp(exponent[j] - top), is2 = 1 / (sigma * sigma);
    const Real g[3] = {e, -x[j] * is2 * e, (x[j] * x[j] * is2 - 1) * is2 * e};
    for (int c = 0; c < 3; ++c) {
      A[c] += Real(w[owner[j]]) * g[c];
      B[c] += g[c];
    }
  }
  const Real z = A[0] / B[0], dz = (A[1] - z * B[1]) / B[0];
  const Real ddz = (A[2] - z * B[2] - 2 * dz * B[1]) / B[0];
  const Real k1 = 1 / Real(da::kTwoPi);
  return {double(z), double(dz * k1), double(ddz * k1 * k1)};
}

// The profile against the brute force over the accepted widths, down to the smallest, at
// phases on a fine grid and just either side of every centre and every midpoint.
template <int N>
void expectProfileMatchesBruteForce(std::uint64_t seed) {
  using P = da::GaussianZProfile<N>;
  da::Rng rng(seed);
  typename P::Weights w;
  for (int i = 0; i < N; ++i)
    w[i] = rng.uniform(-0.005, 0.005);
  std::vector<double> phases;
  for (int k = 0; k <= 400; ++k)
    phases.push_back(da::kTwoPi * (k / 400.0) - 0.01);
  for (int i = 0; i < 2 * N; ++i)
    for (double eps : {-1e-9, 1e-9, -1e-4, 1e-4})
      phases.push_back(da::kTwoPi * (i / (2.0 * N)) + eps);
  for (double width :
       {1.0, 0.3, 0.1, 0.0562, 0.056, 0.05, 0.02, 0.005, 0.0013, 0.001, 0.0005, P::kMinWidth}) {
    const P p(w, width);
    const double wmax = w.cwiseAbs().maxCoeff();
    // Exact up to rounding: the result lies within z's scale (times 1e-12) of the brute force
    // at a phase at most a few ulps away (narrow profiles are steep between the centres).
    const double scale[3] = {1e-12 * wmax, 1e-9 * wmax / (width * da::kTwoPi),
                             1e-7 * wmax / std::pow(width * da::kTwoPi, 2)};
    int bad = 0;
    for (double psi : phases) {
      const Eigen::Vector3d got = p.evaluate(psi), want = bruteForceProfile<N>(w, width, psi);
      if (((got - want).cwiseAbs().array() <= Eigen::Array3d(scale[0], scale[1], scale[2])).all())
        continue;
      const double ulps = 16 * std::numeric_limits<double>::epsilon() * (std::abs(psi) + 1);
      const Eigen::Vector3d below = bruteForceProfile<N>(w, width, psi - ulps);
      const Eigen::Vector3d above = bruteForceProfile<N>(w, width, psi + ulps);
      for (int c = 0; c < 3; ++c)
        if (!(got[c] >= std::min({below[c], want[c], above[c]}) - scale[c] &&
              got[c] <= std::max({below[c], want[c], above[c]}) + scale[c]) &&
            bad++ < 3)
          ADD_FAILURE() << "N " << N << " width " << width << " psi " << psi << " derivative " << c
                        << ": got " << got[c] << ", brute force " << want[c];
    }
    EXPECT_EQ(bad, 0) << "N " << N << " width " << width;
  }
}
}  // namespace

TEST(GaussianZProfile, MatchesBruteForceImageSumsDownToTheNarrowestWidth) {
  expectProfileMatchesBruteForce<2>(1);
  expectProfileMatchesBruteForce<3>(2);
  expectProfileMatchesBruteForce<4>(3);
  expectProfileMatchesBruteForce<10>(4);
  expectProfileMatchesBruteForce<20>(5);
}

TEST(GaussianZProfile, NarrowWidthsTakeTheNearestImageOfEveryCentre) {
  // N = 2, weights (0, 4 mm), width 0.05: just past a quarter cycle the nearest centre is the
  // one at s = 0.5 and the other is 0.25 behind, not 0.75: z stays near the 2 mm midpoint.
  const da::GaussianZProfile<2> p(da::GaussianZProfile<2>::Weights(0.0, 0.004), 0.05);
  EXPECT_NEAR(p.evaluate(da::kTwoPi * 0.25)[0], 0.002, 1e-15);
  EXPECT_NEAR(p.evaluate(da::kTwoPi * 0.2501)[0], 0.002, 1e-4);
  EXPECT_NEAR(p.evaluate(da::kTwoPi * 0.2499)[0], 0.002, 1e-4);
  // N = 10 at width 0.0013: midway between centres 4 (4 mm) and 5 (5 mm) z is 4.5 mm.
  da::GaussianZProfile<10>::Weights w;
  for (int i = 0; i < 10; ++i)
    w[i] = 0.001 * i;
  for (double width : {0.0013, 0.001, 0.0005}) {
    const da::GaussianZProfile<10> narrow(w, width);
    const Eigen::Vector3d z = narrow.evaluate(da::kTwoPi * 0.45);
    EXPECT_NEAR(z[0], 0.0045, 1e-12) << width;
    EXPECT_TRUE(z.allFinite()) << width;
  }
}

TEST(GaussianZProfile, RejectsBadInput) {
  using P = da::GaussianZProfile<4>;
  P::Weights w = P::Weights::Zero();
  da::test::expectInvalid([&] { P(w, 0.0); },
                          "GaussianZProfile: width (cycle fraction) must be in [0.0001, 1], got 0");
  da::test::expectInvalid([&] { P(w, 0.5 * P::kMinWidth); }, "got 5e-05");
  da::test::expectInvalid([&] { P(w, 1.5); }, "got 1.5");
  w[2] = da::test::kNaN;
  da::test::expectInvalid([&] { P p(w); }, "GaussianZProfile: weights must be finite");
  P ok;
  da::test::expectInvalid([&] { ok.setWeights(w); }, "setWeights");
  da::test::expectInvalid([] { P::fit(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)); },
                          "at least 4");
  da::test::expectInvalid([] { P::fit(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(6)); },
                          "GaussianZProfile::fit");
}
