// One conformance suite for every CyclicTrajectory model (the contract in
// deltaarray/trajectory/cyclic_trajectory_traits.hpp): finite samples, periodic in the phase,
// h within [-1, 1], the sample's derivatives equal to finite differences of its values, and
// the fingertip velocity of tipState equal to the time derivative of its position.
#include <deltaarray/core/random.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;

namespace trajectory_conformance {

using Wide = da::GaussianZTrajectory<3>;     // a width of half a cycle: images summed
using Learned = da::GaussianZTrajectory<8>;  // the paper's size, random weights
using Narrow = da::GaussianZTrajectory<16>;  // nearest images only (the recurrence)

template <typename T>
struct Case;
template <>
struct Case<da::Ellipse> {
  static da::Ellipse make() { return da::Ellipse({0.009, 0.004, 0.7}); }
};
template <typename T>
typename T::Profile::Weights randomWeights(std::uint64_t seed) {
  da::Rng rng(seed);
  typename T::Profile::Weights w;
  for (int i = 0; i < T::Profile::kSize; ++i)
    w[i] = 0.004 * rng.normal();
  return w;
}
template <>
struct Case<Wide> {
  static Wide make() { return Wide(da::Ellipse(), Wide::Profile(randomWeights<Wide>(1), 0.5)); }
};
template <>
struct Case<Learned> {
  static Learned make() {
    return Learned(da::Ellipse(), Learned::Profile(randomWeights<Learned>(2)));
  }
};
template <>
struct Case<Narrow> {
  static Narrow make() {
    return Narrow(da::Ellipse(), Narrow::Profile(randomWeights<Narrow>(3), 0.02));
  }
};

// Height scale of a trajectory's samples, m (for relative tolerances).
template <typename T>
double heightScale(const T& traj) {
  double m = 1e-6;
  for (int k = 0; k < 256; ++k)
    m = std::max(m, std::abs(traj.sample(da::kTwoPi * k / 256).z));
  return m;
}

}  // namespace trajectory_conformance

template <typename T>
class TrajectoryConformance : public ::testing::Test {
 protected:
  const T traj = trajectory_conformance::Case<T>::make();
};

using TrajectoryTypes =
    ::testing::Types<da::Ellipse, trajectory_conformance::Wide, trajectory_conformance::Learned,
                     trajectory_conformance::Narrow>;
TYPED_TEST_SUITE(TrajectoryConformance, TrajectoryTypes);

TYPED_TEST(TrajectoryConformance, SatisfiesTheTrajectoryTrait) {
  static_assert(da::is_cyclic_trajectory_v<TypeParam>);
  da::assertCyclicTrajectory<TypeParam>();
#ifdef __cpp_concepts
  static_assert(da::concepts::CyclicTrajectory<TypeParam>);
#endif
  static_assert(!da::is_cyclic_trajectory_v<int>);
  EXPECT_GT(this->traj.period(), 0.0);
  EXPECT_GE(this->traj.stroke(), 0.0);
}

TYPED_TEST(TrajectoryConformance, SamplesAreFiniteWithHInItsRange) {
  for (int k = -500; k <= 500; ++k) {
    const double psi = 0.0137 * k * k * (k < 0 ? -1 : 1);  // out to about +-3400 rad
    const da::CycleSample s = this->traj.sample(psi);
    ASSERT_TRUE(std::isfinite(s.h) && std::isfinite(s.dh) && std::isfinite(s.ddh) &&
                std::isfinite(s.z) && std::isfinite(s.dz) && std::isfinite(s.ddz))
        << "psi " << psi;
    EXPECT_LE(std::abs(s.h), 1.0) << "psi " << psi;
  }
}

TYPED_TEST(TrajectoryConformance, PeriodicInThePhase) {
  const double zs = trajectory_conformance::heightScale(this->traj);
  for (int k = 0; k < 64; ++k) {
    const double psi = 0.1 + da::kTwoPi * k / 64;
    const da::CycleSample a = this->traj.sample(psi);
    for (int n : {-3, 1, 2, 50}) {
      const da::CycleSample b = this->traj.sample(psi + da::kTwoPi * n);
      const double tol = 1e-12 * (1 + std::abs(n));
      EXPECT_NEAR(a.h, b.h, tol) << "psi " << psi << " n " << n;
      EXPECT_NEAR(a.dh, b.dh, tol);
      EXPECT_NEAR(a.z, b.z, tol * zs);
      EXPECT_NEAR(a.dz, b.dz, 1e3 * tol * zs);
    }
  }
}

TYPED_TEST(TrajectoryConformance, DerivativesMatchFiniteDifferencesInThePhase) {
  const double zs = trajectory_conformance::heightScale(this->traj);
  const double h = 1e-5;
  auto at = [&](double psi) { return this->traj.sample(psi); };
  double ddzScale = 1e-12;
  for (int k = 0; k < 400; ++k)
    ddzScale = std::max(ddzScale, std::abs(at(da::kTwoPi * k / 400).ddz));
  for (int k = 0; k < 400; ++k) {
    const double psi = da::kTwoPi * (k + 0.31) / 400;
    const da::CycleSample s = at(psi), p = at(psi + h), m = at(psi - h);
    EXPECT_NEAR(s.dh, (p.h - m.h) / (2 * h), 1e-8) << "psi " << psi;
    EXPECT_NEAR(s.ddh, (p.dh - m.dh) / (2 * h), 1e-8) << "psi " << psi;
    EXPECT_NEAR(s.dz, (p.z - m.z) / (2 * h), 1e-6 * std::max(zs, std::abs(s.dz))) << "psi " << psi;
    EXPECT_NEAR(s.ddz, (p.dz - m.dz) / (2 * h), 1e-5 * ddzScale) << "psi " << psi;
  }
}

TYPED_TEST(TrajectoryConformance, TipVelocityIsTheTimeDerivativeOfTheTipPosition) {
  const double T = this->traj.period(), dt = 1e-6 * T;
  const Vec2 u(std::cos(0.8), std::sin(0.8));
  const double stroke = 0.5 * this->traj.stroke() + 0.001;
  for (int k = 0; k < 100; ++k) {
    const double t = T * (k / 37.0 - 0.5), phi = 0.7 * k;
    const da::TipState s = da::tipState(this->traj, t, phi, u, stroke);
    const da::Vec3 fd = (da::tipState(this->traj, t + dt, phi, u, stroke).p -
                         da::tipState(this->traj, t - dt, phi, u, stroke).p) /
                        (2 * dt);
    EXPECT_LT((s.v - fd).norm(), 1e-6 * (1 + s.v.norm())) << "t " << t;
    // The horizontal motion is along u only.
    EXPECT_NEAR(s.p.head<2>().dot(Vec2(-u.y(), u.x())), 0.0, 1e-15);
  }
}
