// The probe (field/probe.hpp): the wrapped field plus a seeded per-delta unit vector of a
// fixed speed, one draw per interval, zero-mean, off after `until`, measure() forwarded.
#include <deltaarray/control/pose_feedback.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/field/probe.hpp>
#include <deltaarray/grid/grid.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace probe_field_test {

namespace da = deltaarray;
using da::Vec2;
using Grid = da::HexGrid<8, 8>;

da::ProbeOptions options(double amplitude = 0.02, double until = da::test::kInf) {
  da::ProbeOptions o;
  o.amplitude = amplitude;
  o.interval = 0.5;
  o.until = until;
  o.seed = 7;
  return o;
}

TEST(ProbedField, AddsAUnitVectorOfTheAmplitudeToTheWrappedField) {
  const Grid grid;
  const da::UniformField inner(Vec2(0.03, -0.01));
  const auto f = da::probed(inner, options());
  for (int i = 0; i < Grid::kSize; ++i) {
    const Vec2 p = grid.center(i);
    EXPECT_NEAR(f.offset(i).norm(), 0.02, 1e-15) << i;
    EXPECT_EQ(f.velocity(i, p), inner.velocity(i, p) + f.offset(i)) << i;
  }
  static_assert(da::is_velocity_field_v<da::ProbedField<da::UniformField>>);
  static_assert(!da::has_walls_v<da::ProbedField<da::UniformField>>);
}

TEST(ProbedField, OneDrawPerIntervalSeededAndReproducible) {
  auto f = da::probed(da::UniformField(), options());
  auto g = f;
  const Vec2 first = f.offset(5);
  f.setTime(0.45);  // same interval
  EXPECT_EQ(f.draw(), 0);
  EXPECT_EQ(f.offset(5), first);
  f.setTime(0.5 - 1e-12);  // a sum of tick lengths that falls just short of the boundary
  EXPECT_EQ(f.draw(), 1);
  f.setTime(0.55);
  EXPECT_EQ(f.draw(), 1);
  EXPECT_GT((f.offset(5) - first).norm(), 1e-6);
  g.setTime(0.55);
  EXPECT_EQ(g.offset(5), f.offset(5));  // the same seed, the same probe
  EXPECT_NE(f.offset(5), f.offset(6));  // each delta its own
  da::ProbeOptions other = options();
  other.seed = 8;
  auto h = da::probed(da::UniformField(), other);
  h.setTime(0.55);
  EXPECT_GT((h.offset(5) - f.offset(5)).norm(), 1e-6);
}

TEST(ProbedField, ZeroMeanAndUniformInDirection) {
  // 64 deltas x 400 draws of unit vectors: the mean's standard error is 1 / sqrt(2 n).
  auto f = da::probed(da::UniformField(), options(1.0));
  Vec2 mean = Vec2::Zero();
  double cos2 = 0.0;
  const int draws = 400;
  for (int k = 0; k < draws; ++k) {
    f.setTime(0.5 * k);
    for (int i = 0; i < Grid::kSize; ++i) {
      const Vec2 o = f.offset(i);
      mean += o;
      cos2 += o.x() * o.x();
    }
  }
  const double n = draws * Grid::kSize;
  EXPECT_LT(mean.norm() / n, 4.0 / std::sqrt(2.0 * n));
  EXPECT_NEAR(cos2 / n, 0.5, 4.0 / std::sqrt(8.0 * n));  // var(cos^2) = 1/8
}

TEST(ProbedField, OffFromUntilOnAndAtZeroAmplitude) {
  auto f = da::probed(da::UniformField(Vec2(0.01, 0.0)), options(0.02, 2.0));
  f.setTime(1.95);
  EXPECT_TRUE(f.active());
  f.setTime(2.0);
  EXPECT_FALSE(f.active());
  EXPECT_EQ(f.offset(3), Vec2::Zero());
  EXPECT_EQ(f.velocity(3, Vec2(0.1, 0.1)), Vec2(0.01, 0.0));
  const auto off = da::probed(da::UniformField(Vec2(0.01, 0.0)), options(0.0));
  EXPECT_FALSE(off.active());
  EXPECT_EQ(off.velocity(3, Vec2(0.1, 0.1)), Vec2(0.01, 0.0));
}

TEST(ProbedField, ForwardsMeasureToTheWrappedLaw) {
  da::PoseFeedback law(da::Pose2(0.15, 0.12, 0.0), 0.05, 0.07);
  auto f = da::probed(law, options(0.0));
  const da::Pose2 seen(0.1, 0.1, 0.3);
  f.measure(seen);
  law.measure(seen);
  EXPECT_EQ(f.inner().command().v, law.command().v);
  EXPECT_EQ(f.velocity(0, Vec2(0.12, 0.1)), law.velocity(0, Vec2(0.12, 0.1)));
  f.measure(seen, da::Twist2(Vec2(0.01, 0.0), 0.1));  // and its other overloads
  law.measure(seen, da::Twist2(Vec2(0.01, 0.0), 0.1));
  EXPECT_EQ(f.inner().command().omega, law.command().omega);
}

TEST(ProbedField, BadOptionsAndTimesAreRejected) {
  using da::test::expectInvalid;
  da::ProbeOptions o = options(-0.01);
  expectInvalid([&] { da::probed(da::UniformField(), o); },
                "ProbedField: probe amplitude (m/s) must be finite and >= 0, got -0.01");
  o = options();
  o.interval = 0.0;
  expectInvalid([&] { da::probed(da::UniformField(), o); },
                "ProbedField: probe interval (s) must be finite and > 0, got 0");
  o = options(0.02, da::test::kNaN);
  expectInvalid([&] { da::probed(da::UniformField(), o); },
                "ProbedField: probe 'until' must be >= 0 s (infinity: always on), got nan");
  auto f = da::probed(da::UniformField(), options());
  f.setTime(0.7);
  expectInvalid([&] { f.setTime(da::test::kInf); },
                "ProbedField::setTime: time t (s) must be finite, got inf");
  EXPECT_EQ(f.draw(), 1);  // kept
}

}  // namespace probe_field_test
