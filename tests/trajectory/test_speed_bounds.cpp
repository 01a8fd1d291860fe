// Kinematic gait speed bounds (docs/gait_speed.md): closed forms for the ellipse.
#include <deltaarray/gait/phase_partition.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace da = deltaarray;

namespace {

// The ellipse upside down: its lowest group is its fastest.
struct InvertedEllipse {
  da::Ellipse e;
  double period() const { return e.period(); }
  double stroke() const { return e.stroke(); }
  da::CycleSample sample(double psi) const {
    da::CycleSample s = e.sample(psi);
    s.z = -s.z;
    return s;
  }
};

const da::Ellipse kEllipse({0.008, 0.004, 0.5});
const double kPeak = 0.008 * da::kTwoPi / 0.5;  // stroke * omega, m/s

template <int P>
void expectEllipse(double meanOverPeak) {
  const auto b = da::gaitSpeedBounds(kEllipse, da::PhasePartition<P>{});
  EXPECT_NEAR(b.peakSpeed, kPeak, 1e-6 * kPeak) << P;
  EXPECT_NEAR(b.fastestGroupMean, meanOverPeak * kPeak, 1e-6 * kPeak) << P;
  // The ellipse's highest group is its fastest: it attains bound (a).
  EXPECT_NEAR(b.highestGroupMean, b.fastestGroupMean, 1e-6 * kPeak) << P;
  EXPECT_GT(b.highestIsFastestFraction, 0.999) << P;
}

}  // namespace

TEST(GaitSpeedBounds, EllipseClosedForms) {
  // <max_g sin(psi + 2 pi g / P)> = (P / pi) sin(pi / P) for P >= 2.
  expectEllipse<2>(2.0 / da::kPi);
  expectEllipse<3>(3.0 * std::sqrt(3.0) / (2.0 * da::kPi));
  expectEllipse<4>(2.0 * std::sqrt(2.0) / da::kPi);
  // One phase: every fingertip moves together, forward and back: no net carry.
  const auto one = da::gaitSpeedBounds(kEllipse, da::PhasePartition<1>{});
  EXPECT_NEAR(one.fastestGroupMean, 0.0, 1e-9);
  EXPECT_NEAR(one.peakSpeed, kPeak, 1e-6 * kPeak);
}

TEST(GaitSpeedBounds, TwoPhasePeakIsHalfPiTimesMean) {
  const auto b = da::gaitSpeedBounds(kEllipse, da::TwoPhase{});
  EXPECT_NEAR(b.peakSpeed / b.fastestGroupMean, da::kPi / 2.0, 1e-6);
}

TEST(GaitSpeedBounds, HighestGroupFollowsZ) {
  // Same x/y: bound (a) is unchanged, but the highest group now moves backwards.
  const InvertedEllipse inv{kEllipse};
  const auto b = da::gaitSpeedBounds(inv, da::TwoPhase{});
  EXPECT_NEAR(b.fastestGroupMean, 2.0 / da::kPi * kPeak, 1e-6 * kPeak);
  EXPECT_NEAR(b.highestGroupMean, -2.0 / da::kPi * kPeak, 1e-6 * kPeak);
  EXPECT_LT(b.highestIsFastestFraction, 0.001);
}

TEST(GaitSpeedBounds, ScalesWithStrokeAndPeriod) {
  const auto half = da::gaitSpeedBounds(kEllipse, da::ThreePhase{}, 0.004);
  const auto full = da::gaitSpeedBounds(kEllipse, da::ThreePhase{});
  EXPECT_NEAR(half.fastestGroupMean, 0.5 * full.fastestGroupMean, 1e-12);
  const da::Ellipse slow({0.008, 0.004, 1.0});
  EXPECT_NEAR(da::gaitSpeedBounds(slow, da::ThreePhase{}).peakSpeed, 0.5 * full.peakSpeed, 1e-12);
}

TEST(GaitSpeedBounds, RejectsBadInput) {
  EXPECT_THROW(da::gaitSpeedBounds(kEllipse, da::TwoPhase{}, -0.001), da::invalid_argument);
  EXPECT_THROW(da::gaitSpeedBounds(kEllipse, da::TwoPhase{}, INFINITY), da::invalid_argument);
  // NaN is bad input, not "the trajectory's stroke" (it once was the default's sentinel).
  EXPECT_THROW(da::gaitSpeedBounds(kEllipse, da::TwoPhase{}, NAN), da::invalid_argument);
  EXPECT_THROW(da::gaitSpeedBounds(kEllipse, da::TwoPhase{}, 0.008, 8), da::invalid_argument);
}
