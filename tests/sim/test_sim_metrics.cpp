// Tests of the engine-agnostic sim/ layer: trajectory record, metrics, statuses.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "deltaarray/sim/sim.hpp"

namespace {

using deltaarray::ObjectMetrics;
using deltaarray::ObjectSample;
using deltaarray::ObjectTrajectory;
using deltaarray::Vec2;
using deltaarray::Vec3;

// Samples of a known analytic motion at dt spacing.
template <typename F>
ObjectTrajectory sampled(int n, double dt, F motion) {
  ObjectTrajectory traj;
  for (int i = 0; i < n; ++i) {
    ObjectSample s;
    s.t = i * dt;
    motion(s);
    traj.push_back(s);
  }
  return traj;
}

TEST(SimMetrics, ConstantVelocityGivesSpeedAlongDirection) {
  const Vec2 v(0.03, 0.04);  // 0.05 m/s at atan2(4, 3)
  const auto traj = sampled(101, 0.05, [&](ObjectSample& s) {
    s.position = Vec3(0.1 + v.x() * s.t, 0.2 + v.y() * s.t, 0.01);
    s.linearVelocity = Vec3(v.x(), v.y(), 0.0);
  });
  deltaarray::MetricsOptions opts;
  opts.direction = Vec2(1.0, 0.0);
  const ObjectMetrics m = deltaarray::computeMetrics(traj, opts);
  EXPECT_NEAR(m.duration, 5.0, 1e-12);
  EXPECT_NEAR(m.averageSpeed, 0.05, 1e-12);
  EXPECT_NEAR(m.averageSpeedAlong, 0.03, 1e-12);  // projection, not the magnitude
  EXPECT_NEAR(m.headingError, std::atan2(4.0, 3.0), 1e-12);
  EXPECT_NEAR(m.pathLength, 0.25, 1e-12);
  EXPECT_NEAR(m.maxAcceleration, 0.0, 1e-12);
  EXPECT_NEAR(m.maxVerticalDeviation, 0.0, 1e-15);
  EXPECT_FALSE(m.finalError.has_value());
}

TEST(SimMetrics, VerticalDeviationAndAccelerationOfASinusoid) {
  // z = z0 + A sin(w t): deviation from the mean is A; |dv/dt| peaks at A w^2.
  const double A = 0.002, w = 2.0 * deltaarray::kPi;
  const auto traj = sampled(2001, 0.0005, [&](ObjectSample& s) {
    s.position = Vec3(0.0, 0.0, 0.01 + A * std::sin(w * s.t));
    s.linearVelocity = Vec3(0.0, 0.0, A * w * std::cos(w * s.t));
  });
  const ObjectMetrics m = deltaarray::computeMetrics(traj);
  EXPECT_NEAR(m.maxVerticalDeviation, A, 1e-5);
  EXPECT_NEAR(m.maxAcceleration, A * w * w, 1e-4);
  EXPECT_NEAR(m.averageAcceleration, A * w * w * 2.0 / deltaarray::kPi, 1e-3);
}

TEST(SimMetrics, RollPitchYawDeviationsAreSeparatedAndYawUnwraps) {
  // Yaw turns 1.5 turns (unwrapped 3 pi), with a small constant roll tilt added at the end.
  const auto traj = sampled(301, 0.01, [&](ObjectSample& s) {
    const double yaw = deltaarray::kPi * s.t;  // 3 pi at t = 3
    s.orientation = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) *
                    Eigen::AngleAxisd(s.t > 2.9 ? 0.1 : 0.0, Vec3::UnitX());
  });
  const ObjectMetrics m = deltaarray::computeMetrics(traj);
  EXPECT_NEAR(m.maxYawDeviation, 3.0 * deltaarray::kPi, 1e-9);
  EXPECT_NEAR(m.maxTilt, 0.1, 1e-9);
  EXPECT_NEAR(std::max(m.maxRollDeviation, m.maxPitchDeviation), 0.1, 1e-9);
}

TEST(SimMetrics, MaxTiltCoversEverySampleAlsoBeforeTheMetricsSpan) {
  // Tilted 0.3 rad about an axis in the plane early on, then flat: computeMetrics skips the
  // settling time, maxTiltOf() does not.
  const auto traj = sampled(101, 0.01, [&](ObjectSample& s) {
    s.orientation = Eigen::AngleAxisd(s.t < 0.2 ? 0.3 : 0.0, Vec3(1, 1, 0).normalized());
  });
  deltaarray::MetricsOptions skip;
  skip.skipTime = 0.5;
  EXPECT_NEAR(deltaarray::computeMetrics(traj, skip).maxTilt, 0.0, 1e-12);
  EXPECT_NEAR(deltaarray::maxTiltOf(traj), 0.3, 1e-12);
  EXPECT_NEAR(
      deltaarray::tiltAngle(Eigen::AngleAxisd(deltaarray::kPi, Vec3::UnitX()).toRotationMatrix()),
      deltaarray::kPi, 1e-12);
  EXPECT_EQ(deltaarray::maxTiltOf(ObjectTrajectory{}), 0.0);
  // A sample's own tilt: the same angle, whatever the heading.
  deltaarray::ObjectSample tilted;
  tilted.orientation =
      Eigen::AngleAxisd(1.1, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitY());
  EXPECT_NEAR(tilted.tilt(), 0.2, 1e-12);
  EXPECT_EQ(deltaarray::ObjectSample{}.tilt(), 0.0);
}

TEST(SimMetrics, FinalErrorInMetresAndSpacings) {
  const auto traj =
      sampled(11, 0.1, [&](ObjectSample& s) { s.position = Vec3(s.t * 0.1, 0.0, 0.0); });
  deltaarray::MetricsOptions opts;
  opts.goal = Vec2(0.1, 0.04);
  opts.spacing = 0.02;
  const ObjectMetrics m = deltaarray::computeMetrics(traj, opts);
  ASSERT_TRUE(m.finalError.has_value());
  EXPECT_NEAR(*m.finalError, 0.04, 1e-12);
  EXPECT_NEAR(*m.finalErrorSpacings, 2.0, 1e-12);
}

TEST(SimMetrics, SkipTimeIgnoresTheSettlingTransient) {
  const auto traj = sampled(21, 0.1, [&](ObjectSample& s) {
    s.position = Vec3(0.0, 0.0, s.t < 0.5 ? 0.05 : 0.01);  // drops, then rests
  });
  deltaarray::MetricsOptions opts;
  EXPECT_GT(deltaarray::computeMetrics(traj, opts).maxVerticalDeviation, 0.01);
  opts.skipTime = 0.5;
  EXPECT_EQ(deltaarray::computeMetrics(traj, opts).maxVerticalDeviation, 0.0);
}

TEST(SimMetrics, RejectsWhatItCannotMeasure) {
  ObjectTrajectory one;
  one.push_back(ObjectSample{});
  EXPECT_THROW(deltaarray::computeMetrics(ObjectTrajectory{}), deltaarray::invalid_argument);
  EXPECT_THROW(deltaarray::computeMetrics(one), deltaarray::invalid_argument);
  const auto traj = sampled(3, 0.1, [](ObjectSample&) {});
  deltaarray::MetricsOptions bad;
  bad.direction = Vec2(0.0, 0.0);
  EXPECT_THROW(deltaarray::computeMetrics(traj, bad), deltaarray::invalid_argument);
  bad = {};
  bad.spacing = std::nan("");
  EXPECT_THROW(deltaarray::computeMetrics(traj, bad), deltaarray::invalid_argument);
  bad = {};
  bad.goal = Vec2(std::nan(""), 0.0);
  EXPECT_THROW(deltaarray::computeMetrics(traj, bad), deltaarray::invalid_argument);
  bad = {};
  bad.skipTime = 1.0;  // leaves no samples
  EXPECT_THROW(deltaarray::computeMetrics(traj, bad), deltaarray::invalid_argument);
}

TEST(SimTrajectory, RefusesNonFiniteAndOutOfOrderSamples) {
  ObjectTrajectory traj;
  ObjectSample s;
  s.t = 1.0;
  traj.push_back(s);
  ObjectSample earlier;
  earlier.t = 0.5;
  EXPECT_THROW(traj.push_back(earlier), deltaarray::invalid_argument);
  ObjectSample nan;
  nan.t = 2.0;
  nan.position.x() = std::nan("");
  EXPECT_THROW(traj.push_back(nan), deltaarray::invalid_argument);
  EXPECT_EQ(traj.size(), 1u);
}

TEST(SimTrajectory, CsvHasHeaderAndOneLinePerSample) {
  const auto traj = sampled(4, 0.05, [](ObjectSample& s) { s.position.x() = s.t; });
  std::ostringstream os;
  traj.writeCsv(os);
  const std::string csv = os.str();
  EXPECT_EQ(csv.rfind("t,x,y,z,qw", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
}

TEST(SimRollout, StatusNames) {
  EXPECT_STREQ(deltaarray::toString(deltaarray::RolloutStatus::kOk), "ok");
  EXPECT_STREQ(deltaarray::toString(deltaarray::RolloutStatus::kLeftArray), "left_array");
  EXPECT_STREQ(deltaarray::toString(deltaarray::RolloutStatus::kTipped), "tipped");
  EXPECT_STREQ(deltaarray::toString(deltaarray::RolloutStatus::kDiverged), "diverged");
  EXPECT_STREQ(deltaarray::toString(deltaarray::RolloutStatus::kTunnelled), "tunnelled");
  deltaarray::RolloutRequest rq;
  rq.ticks = 0;
  EXPECT_THROW(rq.validate(), deltaarray::invalid_argument);
  rq.ticks = 1;
  rq.start.yaw = std::nan("");
  EXPECT_THROW(rq.validate(), deltaarray::invalid_argument);
}

}  // namespace
