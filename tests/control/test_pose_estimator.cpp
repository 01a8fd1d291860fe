// The pose estimator (control/pose_estimator.hpp) on synthetic camera streams with known
// truth: below the camera's noise at constant velocity, the latency compensated (a filter that
// takes arrivals for captures lags by v x latency and fails the same tolerance), bounded
// through 50 % dropouts, smooth across +-pi, lost() once the stream stops, deterministic for a
// seed; the Kalman algebra against hand values, out-of-order measurements, the hold policy
// check, allocation-free updates, and every bad input.
#include <deltaarray/control/pose_estimator.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/sim/camera.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "test_support.hpp"

namespace pose_estimator_test {

using namespace deltaarray;
using deltaarray::test::expectInvalid;
using deltaarray::test::kInf;
using deltaarray::test::kNaN;

constexpr double kDeg = kPi / 180.0;

// A synthetic run: truth at constant velocity and turn rate, the camera fed at every tick,
// the estimator updated with what it delivers, errors of the estimate at the tick's time.
struct Stream {
  CameraOptions camera;
  PoseEstimatorOptions estimator;
  Pose2 start = Pose2(0.10, 0.12, 0.3);
  Vec2 velocity = Vec2(0.04, -0.03);  // m/s
  double omega = 0.5;                 // rad/s
  double tick = 0.001;                // s
  double duration = 30.0;             // s
  double settle = 2.0;                // errors are taken from here on, s
  double stopAt = kInf;               // measurements are no longer delivered from here on, s

  Pose2 truth(double t) const {
    return Pose2(start.position() + t * velocity, wrapAngle(start.yaw + omega * t));
  }
};

struct StreamResult {
  double rmsPosition = 0.0;          // per axis, m
  double rmsHeading = 0.0;           // rad
  double maxPosition = 0.0;          // m
  double biasAlong = 0.0;            // mean error along the velocity, m (a lag is negative)
  double biasHeading = 0.0;          // mean heading error, rad (a lag is negative for omega > 0)
  double rmsVelocity = 0.0;          // per axis, m/s
  double rmsOmega = 0.0;             // rad/s
  double meanNees = 0.0;             // mean of e^T P^-1 e over (x, y, heading): 3 if consistent
  double rmsMeasured = 0.0;          // per axis, the raw measurements at their capture times, m
  double rmsHoldLast = 0.0;          // per axis, the last measurement held as the pose at t, m
  double biasHoldLast = 0.0;         // its mean error along the velocity, m
  double rmsIgnoringLatency = 0.0;   // per axis, a filter fed arrivals as captures, m
  double biasIgnoringLatency = 0.0;  // its mean error along the velocity, m
  double biasHeadingIgnoringLatency = 0.0;
  double maxHeadingStep = 0.0;   // largest change of the estimated heading between ticks, rad
  bool everLost = false;         // lost() at any tick from settle until stopAt
  double lastCapture = 0.0;      // capture time of the last measurement used, s
  std::vector<Pose2> estimates;  // at every tick from settle on
};

StreamResult run(const Stream& s) {
  SimulatedCamera camera(s.camera);
  PoseEstimator estimator(s.estimator), naive(s.estimator);
  StreamResult r;
  const Vec2 along = s.velocity.norm() > 0 ? Vec2(s.velocity.normalized()) : Vec2(1.0, 0.0);
  long n = 0, nm = 0;
  double previousHeading = kNaN;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * s.tick;
    if (t > s.duration) break;
    camera.observe(t, s.truth(t));
    camera.deliver(t, [&](const PoseMeasurement& m) {
      if (t >= s.stopAt) return;
      estimator.update(m);
      PoseMeasurement late = m;  // the wrong model: the pose taken as the present one
      late.captureTime = m.arrivalTime;
      naive.update(late);
      if (m.captureTime >= s.settle) {
        r.rmsMeasured += (m.pose.position() - s.truth(m.captureTime).position()).squaredNorm();
        ++nm;
      }
    });
    if (t < s.settle || !estimator.initialized()) continue;
    if (t < s.stopAt) r.everLost = r.everLost || estimator.lost(t);
    const Pose2 e = estimator.estimate(t), truth = s.truth(t);
    const Vec2 d = e.position() - truth.position();
    const double dh = wrapAngle(e.yaw - truth.yaw);
    r.rmsPosition += d.squaredNorm();
    r.rmsHeading += dh * dh;
    r.maxPosition = std::max(r.maxPosition, d.norm());
    r.biasAlong += d.dot(along);
    r.biasHeading += dh;
    const Twist2 v = estimator.velocity(t);
    r.rmsVelocity += (v.v - s.velocity).squaredNorm();
    r.rmsOmega += (v.omega - s.omega) * (v.omega - s.omega);
    const Vec3 e3(d.x(), d.y(), dh);
    r.meanNees += e3.dot(estimator.covariance(t).topLeftCorner<3, 3>().llt().solve(e3));
    const Vec2 held = estimator.poseFor(t, HoldPolicy::kHoldLast).position() - truth.position();
    r.rmsHoldLast += held.squaredNorm();
    r.biasHoldLast += held.dot(along);
    const Pose2 wrong = naive.estimate(t);
    r.rmsIgnoringLatency += (wrong.position() - truth.position()).squaredNorm();
    r.biasIgnoringLatency += (wrong.position() - truth.position()).dot(along);
    r.biasHeadingIgnoringLatency += wrapAngle(wrong.yaw - truth.yaw);
    if (!std::isnan(previousHeading))
      r.maxHeadingStep = std::max(r.maxHeadingStep, std::abs(wrapAngle(e.yaw - previousHeading)));
    previousHeading = e.yaw;
    r.estimates.push_back(e);
    ++n;
  }
  const double dn = static_cast<double>(n);
  r.rmsPosition = std::sqrt(r.rmsPosition / (2.0 * dn));
  r.rmsHeading = std::sqrt(r.rmsHeading / dn);
  r.biasAlong /= dn;
  r.biasHeading /= dn;
  r.rmsVelocity = std::sqrt(r.rmsVelocity / (2.0 * dn));
  r.rmsOmega = std::sqrt(r.rmsOmega / dn);
  r.meanNees /= dn;
  r.rmsMeasured = std::sqrt(r.rmsMeasured / (2.0 * static_cast<double>(nm)));
  r.rmsHoldLast = std::sqrt(r.rmsHoldLast / (2.0 * dn));
  r.biasHoldLast /= dn;
  r.rmsIgnoringLatency = std::sqrt(r.rmsIgnoringLatency / (2.0 * dn));
  r.biasIgnoringLatency /= dn;
  r.biasHeadingIgnoringLatency /= dn;
  r.lastCapture = estimator.time();
  return r;
}

TEST(PoseEstimator, AtConstantVelocityItBeatsTheCamerasNoise) {
  Stream s;  // the camera: 30 Hz, 50 ms, 0.5 mm, 0.5 deg; the default filter
  s.camera.seed = 1;
  const StreamResult r = run(s);
  EXPECT_NEAR(r.rmsMeasured, 0.0005, 0.00003);  // the camera is as stated
  // Measured 0.41 mm and 0.39 deg (at the present time, through the latency): below the raw
  // noise of a measurement, which is moreover 50 ms old.
  EXPECT_LT(r.rmsPosition, 0.85 * s.camera.positionNoise) << r.rmsPosition;
  EXPECT_LT(r.rmsHeading, 0.85 * s.camera.headingNoise) << r.rmsHeading;
  EXPECT_LT(r.maxPosition, 0.0025);  // measured 2.0 mm over 28 000 ticks
  // The velocity is estimated too: measured 1.9 mm/s and 0.03 rad/s.
  EXPECT_LT(r.rmsVelocity, 0.003);
  EXPECT_LT(r.rmsOmega, 0.05);
  // The covariance describes the error: the normalised estimation error squared (3 degrees of
  // freedom) would be 3 for a truth that accelerates as the process noise assumes; this one
  // does not, so the filter is conservative (measured 1.9). A standard deviation off by a
  // factor 2 would give 0.5 or 8.
  EXPECT_GT(r.meanNees, 1.0);
  EXPECT_LT(r.meanNees, 3.5);
  EXPECT_FALSE(r.everLost);
}

TEST(PoseEstimator, TheEstimateAtTIsTheTruthAtTNotAtTMinusTheLatency) {
  Stream s;
  s.camera.seed = 2;
  s.velocity = Vec2(0.05, 0.0);
  s.omega = 0.5;
  const StreamResult r = run(s);
  // What lagging by the latency costs: 2.5 mm and 1.4 deg.
  const double lag = s.velocity.norm() * s.camera.latency;
  const double lagHeading = s.omega * s.camera.latency;
  const double tolerance = 0.1e-3, toleranceHeading = 0.1 * kDeg;
  ASSERT_GT(lag, 10.0 * tolerance);
  ASSERT_GT(lagHeading, 10.0 * toleranceHeading);
  // Ours: no lag (measured biases 0.015 mm and -0.04 deg, within the noise of a mean over
  // 28 s) ...
  EXPECT_LT(std::abs(r.biasAlong), tolerance) << r.biasAlong;
  EXPECT_LT(std::abs(r.biasHeading), toleranceHeading) << r.biasHeading;
  EXPECT_LT(r.rmsPosition, 0.0005);
  // ... while the same filter fed the arrival times as capture times lags by v x latency
  // (measured -2.49 mm, -1.47 deg): it fails the tolerance by far.
  EXPECT_NEAR(r.biasIgnoringLatency, -lag, 0.2e-3);
  EXPECT_NEAR(r.biasHeadingIgnoringLatency, -lagHeading, 0.1 * kDeg);
  EXPECT_GT(std::abs(r.biasIgnoringLatency), 10.0 * tolerance);
  EXPECT_GT(r.rmsIgnoringLatency, 4.0 * r.rmsPosition);
  // Holding the last measurement lags by the latency and half a frame on average (3.3 mm
  // here): kPredict is the policy to run on.
  EXPECT_NEAR(r.biasHoldLast, -(s.camera.latency + 0.5 * s.camera.framePeriod()) * 0.05, 0.2e-3);
  EXPECT_GT(r.rmsHoldLast, 4.0 * r.rmsPosition);
}

TEST(PoseEstimator, HalfTheFramesDroppedKeepsTheErrorBounded) {
  Stream s;
  s.camera.seed = 3;
  s.camera.dropoutProbability = 0.5;
  const StreamResult r = run(s);
  // Measured 0.49 mm RMS, 2.1 mm at worst, 0.48 deg; the default maxAge is not reached.
  EXPECT_LT(r.rmsPosition, 1.2 * s.camera.positionNoise) << r.rmsPosition;
  EXPECT_LT(r.rmsHeading, 1.2 * s.camera.headingNoise) << r.rmsHeading;
  EXPECT_LT(r.maxPosition, 0.0025) << r.maxPosition;
  EXPECT_LT(std::abs(r.biasAlong), 0.1e-3);
  EXPECT_FALSE(r.everLost);
}

TEST(PoseEstimator, HeadingAcrossPlusMinusPiDoesNotJump) {
  for (double omega : {1.0, -1.0}) {
    Stream s;
    s.camera.seed = 4;
    s.start.yaw = omega > 0 ? 3.0 : -3.0;  // crosses +-pi at 0.14 s, 6.42 s and 12.7 s
    s.omega = omega;
    s.duration = 15.0;
    // From the first crossing on, while the turn rate is still being learnt (it starts at
    // zero): corrections of a few hundredths of a radian (measured up to 0.04), no jump
    // through the wrap (2 pi), no heading averaged the long way round (pi).
    s.settle = 0.1;
    const StreamResult early = run(s);
    EXPECT_LT(early.maxHeadingStep, 0.1) << "omega " << omega;
    for (const Pose2& e : early.estimates) {
      ASSERT_GT(e.yaw, -kPi);
      ASSERT_LE(e.yaw, kPi);
    }
    // Converged: between ticks of 1 ms the heading turns by 1 mrad and a correction moves it
    // by about the heading noise at most (measured up to 0.017 rad: a 2-sigma innovation).
    s.settle = 2.0;
    const StreamResult r = run(s);
    EXPECT_LT(r.maxHeadingStep, 0.03) << "omega " << omega;
    EXPECT_LT(r.rmsHeading, 0.85 * s.camera.headingNoise);
    EXPECT_LT(std::abs(r.biasHeading), 0.2 * kDeg);  // measured 0.07; lagging: 2.9 deg
    EXPECT_LT(r.rmsOmega, 0.05);
  }
}

TEST(PoseEstimator, LostOnceTheStreamStops) {
  Stream s;
  s.camera.seed = 5;
  s.duration = 6.0;
  s.stopAt = 5.0;  // the camera goes on, nothing reaches the estimator from 5 s on
  SimulatedCamera camera(s.camera);
  PoseEstimator estimator(s.estimator);
  double lostAt = kNaN;
  for (long k = 0; k <= 6000; ++k) {
    const double t = 0.001 * static_cast<double>(k);
    camera.observe(t, s.truth(t));
    camera.deliver(t, [&](const PoseMeasurement& m) {
      if (t < s.stopAt) estimator.update(m);
    });
    if (std::isnan(lostAt) && estimator.lost(t)) lostAt = t;
    if (t < s.stopAt) {
      ASSERT_FALSE(estimator.lost(t)) << t;
    }
  }
  // The last capture used arrived by 5 s: captured by 4.95 s.
  const double last = estimator.time();
  EXPECT_LE(last, 4.95);
  EXPECT_GT(last, 4.95 - s.camera.framePeriod());
  EXPECT_DOUBLE_EQ(estimator.age(6.0), 6.0 - last);
  // lost() at the first tick more than maxAge after the last capture, not before.
  EXPECT_GT(lostAt, last + s.estimator.maxAge);
  EXPECT_LE(lostAt, last + s.estimator.maxAge + 0.001 + 1e-12);
  EXPECT_FALSE(estimator.lost(last + s.estimator.maxAge));
  // The prediction is still there (for a status report), it is just not to be steered on.
  EXPECT_NEAR((estimator.estimate(6.0).position() - s.truth(6.0).position()).norm(), 0.0, 0.005);
}

TEST(PoseEstimator, AStreamThatNeverStartsIsLostToo) {
  PoseEstimatorOptions o;
  o.maxAge = 0.3;
  PoseEstimator estimator(o, 1.0);  // frames expected from 1 s on
  EXPECT_FALSE(estimator.initialized());
  EXPECT_DOUBLE_EQ(estimator.age(1.2), 0.2);
  EXPECT_FALSE(estimator.lost(1.29));
  EXPECT_TRUE(estimator.lost(1.31));
  // A camera that drops every frame.
  CameraOptions c;
  c.dropoutProbability = 1.0;
  SimulatedCamera camera(c);
  PoseEstimator other(o);
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.001 * k;
    camera.observe(t, Pose2());
    camera.deliver(t, [&](const PoseMeasurement& m) { other.update(m); });
  }
  EXPECT_TRUE(other.lost(0.4));
  EXPECT_FALSE(other.initialized());
  estimator.reset(5.0);
  EXPECT_FALSE(estimator.lost(5.29));
  EXPECT_TRUE(estimator.lost(5.31));
}

TEST(PoseEstimator, DeterministicForASeed) {
  Stream s;
  s.camera.seed = 77;
  s.camera.dropoutProbability = 0.2;
  s.duration = 4.0;
  const StreamResult a = run(s), b = run(s);
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (std::size_t i = 0; i < a.estimates.size(); ++i) {
    ASSERT_EQ(a.estimates[i].x, b.estimates[i].x);
    ASSERT_EQ(a.estimates[i].y, b.estimates[i].y);
    ASSERT_EQ(a.estimates[i].yaw, b.estimates[i].yaw);
  }
  s.camera.seed = 78;
  const StreamResult c = run(s);
  EXPECT_NE(a.estimates.back().x, c.estimates.back().x);
}

PoseMeasurement measured(double capture, const Pose2& pose, double latency = 0.05) {
  PoseMeasurement m;
  m.captureTime = capture;
  m.arrivalTime = capture + latency;
  m.pose = pose;
  return m;
}

TEST(PoseEstimator, StartsAtTheFirstMeasurementAtRest) {
  PoseEstimatorOptions o;
  PoseEstimator e(o);
  EXPECT_EQ(e.update(measured(1.0, Pose2(0.1, 0.2, 4.0))), EstimatorUpdate::kInitialized);
  EXPECT_TRUE(e.initialized());
  EXPECT_EQ(e.time(), 1.0);
  EXPECT_EQ(e.updates(), 0);
  const Pose2 p = e.estimate(1.5);
  EXPECT_EQ(p.x, 0.1);
  EXPECT_EQ(p.y, 0.2);
  EXPECT_DOUBLE_EQ(p.yaw, 4.0 - kTwoPi);  // wrapped
  EXPECT_EQ(e.velocity(1.5).v, Vec2::Zero());
  // The covariance predicted by dt: sigma_p^2 + sigma_v^2 dt^2 + q_a dt^3 / 3 (Bar-Shalom's
  // white-noise acceleration model), and the cross term sigma_v^2 dt + q_a dt^2 / 2.
  const double dt = 0.5, sp = o.positionNoise, sv = o.initialVelocityStd;
  const PoseCovariance c = e.covariance(1.0 + dt);
  EXPECT_NEAR(c(0, 0), sp * sp + sv * sv * dt * dt + o.accelerationDensity * dt * dt * dt / 3,
              1e-15);
  EXPECT_NEAR(c(0, 3), sv * sv * dt + o.accelerationDensity * dt * dt / 2, 1e-15);
  EXPECT_NEAR(c(3, 3), sv * sv + o.accelerationDensity * dt, 1e-15);
  const double sh = o.headingNoise, sw = o.initialAngularVelocityStd;
  EXPECT_NEAR(c(2, 2),
              sh * sh + sw * sw * dt * dt + o.angularAccelerationDensity * dt * dt * dt / 3, 1e-15);
  EXPECT_EQ(c(0, 1), 0.0);
  EXPECT_EQ(c, c.transpose());
  EXPECT_EQ(e.covariance(), e.covariance(1.0));
}

TEST(PoseEstimator, TwoMeasurementsAtOneTimeAverage) {
  // Prior variance equal to the measurement variance: the gain is 1/2, the variance halves.
  PoseEstimator e;
  e.update(measured(1.0, Pose2(0.100, 0.200, 3.1)));
  // The heading across the wrap: -3.1 is 2 pi - 6.2 rad away the long way, 0.083 rad the short.
  EXPECT_EQ(e.update(measured(1.0, Pose2(0.102, 0.196, -3.1))), EstimatorUpdate::kUpdated);
  const Pose2 p = e.estimate(1.0);
  EXPECT_NEAR(p.x, 0.101, 1e-12);
  EXPECT_NEAR(p.y, 0.198, 1e-12);
  EXPECT_NEAR(wrapAngle(p.yaw - kPi), 0.0, 1e-12);  // halfway along the shorter turn
  const double sp = e.options().positionNoise;
  EXPECT_NEAR(e.covariance()(0, 0), 0.5 * sp * sp, 1e-18);
  EXPECT_EQ(e.updates(), 1);
}

TEST(PoseEstimator, AMeasurementCapturedBeforeTheLastIsRejected) {
  PoseEstimator e;
  e.update(measured(1.0, Pose2(0.1, 0.1, 0.0)));
  e.update(measured(1.1, Pose2(0.101, 0.1, 0.0)));
  const PoseState state = e.state();
  const PoseCovariance covariance = e.covariance();
  EXPECT_EQ(e.update(measured(1.05, Pose2(0.5, 0.5, 1.0))), EstimatorUpdate::kRejectedOutOfOrder);
  EXPECT_EQ(e.state(), state);
  EXPECT_EQ(e.covariance(), covariance);
  EXPECT_EQ(e.time(), 1.1);
  EXPECT_EQ(e.rejected(), 1);
  EXPECT_EQ(e.updates(), 1);
  EXPECT_EQ(e.lastMeasurement().captureTime, 1.1);
}

TEST(PoseEstimator, HoldPolicies) {
  PoseEstimator e;
  e.update(measured(1.0, Pose2(0.1, 0.1, 0.0)));
  e.update(measured(1.1, Pose2(0.102, 0.1, 0.0)));
  const Pose2 held = e.poseFor(1.2, HoldPolicy::kHoldLast);
  EXPECT_EQ(held.x, 0.102);  // as it arrived
  const Pose2 predicted = e.poseFor(1.2, HoldPolicy::kPredict);
  EXPECT_EQ(predicted.x, e.estimate(1.2).x);
  EXPECT_GT(predicted.x, e.estimate(1.1).x);  // moving on along +x
  expectInvalid([&] { e.poseFor(1.2, HoldPolicy::kUnset); },
                "PoseEstimator::poseFor: a hold policy must be stated");
}

TEST(PoseEstimator, ACameraSlowerThanTheTickNeedsAHoldPolicy) {
  const CameraOptions camera;  // 30 Hz
  EXPECT_EQ(
      deltaarray::test::thrownMessage([&] { checkCameraLoop(camera, HoldPolicy::kUnset, 0.001); })
          .rfind("checkCameraLoop: the camera's frame period 1 / rate = 0.0333333 s (rate "
                 "30 /s) is longer than the control tick 0.001 s",
                 0),
      0u);
  expectInvalid([&] { checkCameraLoop(camera, HoldPolicy::kUnset, 0.001); },
                "state a hold policy (HoldPolicy::kHoldLast or HoldPolicy::kPredict), got kUnset");
  EXPECT_NO_THROW(checkCameraLoop(camera, HoldPolicy::kHoldLast, 0.001));
  EXPECT_NO_THROW(checkCameraLoop(camera, HoldPolicy::kPredict, 0.001));
  // A frame every tick or faster needs none.
  CameraOptions fast;
  fast.rate = 1000.0;
  EXPECT_NO_THROW(checkCameraLoop(fast, HoldPolicy::kUnset, 0.001));
  fast.rate = 2000.0;
  EXPECT_NO_THROW(checkCameraLoop(fast, HoldPolicy::kUnset, 0.001));
  EXPECT_NO_THROW(checkCameraLoop(camera, HoldPolicy::kUnset, 0.05));
  for (double bad : {0.0, -0.001, kNaN, kInf})
    expectInvalid([&] { checkCameraLoop(camera, HoldPolicy::kPredict, bad); },
                  "checkCameraLoop: tickLength (s) must be finite and > 0");
  CameraOptions broken;
  broken.rate = -30.0;
  expectInvalid([&] { checkCameraLoop(broken, HoldPolicy::kPredict, 0.001); },
                "CameraOptions: rate (frames/s) must be finite and > 0, got -30");
}

TEST(PoseEstimator, UpdateAndEstimateDoNotAllocate) {
  // test_control is built with Eigen's allocation guard live (tests/common/eigen_no_malloc.hpp):
  // an Eigen heap allocation below throws.
  PoseEstimator e;
  PoseMeasurement m = measured(0.0, Pose2(0.1, 0.1, 0.0));
  e.update(m);
  double sum = 0.0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 1; k <= 100; ++k) {
    m.captureTime = k / 30.0;
    m.arrivalTime = m.captureTime + 0.05;
    m.pose = Pose2(0.1 + 0.001 * k, 0.1, wrapAngle(0.05 * k));
    e.update(m);
    const double t = m.arrivalTime;
    sum += e.estimate(t).x + e.velocity(t).omega + e.covariance(t)(0, 0) + e.age(t) +
           e.poseFor(t, HoldPolicy::kPredict).y;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(PoseEstimator, BadInput) {
  auto with = [](auto change) {
    PoseEstimatorOptions o;
    change(o);
    return o;
  };
  for (double bad : {0.0, -1.0, kNaN, kInf}) {
    expectInvalid(
        [&] {
          PoseEstimator e(with([&](PoseEstimatorOptions& o) { o.accelerationDensity = bad; }));
        },
        "PoseEstimatorOptions: accelerationDensity (m^2/s^3) must be finite and > 0");
    expectInvalid(
        [&] {
          with([&](PoseEstimatorOptions& o) { o.angularAccelerationDensity = bad; }).validate();
        },
        "PoseEstimatorOptions: angularAccelerationDensity (rad^2/s^3) must be finite and > 0");
    expectInvalid([&] { with([&](PoseEstimatorOptions& o) { o.positionNoise = bad; }).validate(); },
                  "PoseEstimatorOptions: positionNoise (m) must be finite and > 0");
    expectInvalid([&] { with([&](PoseEstimatorOptions& o) { o.headingNoise = bad; }).validate(); },
                  "PoseEstimatorOptions: headingNoise (rad) must be finite and > 0");
    expectInvalid(
        [&] { with([&](PoseEstimatorOptions& o) { o.initialVelocityStd = bad; }).validate(); },
        "PoseEstimatorOptions: initialVelocityStd (m/s) must be finite and > 0");
    expectInvalid(
        [&] {
          with([&](PoseEstimatorOptions& o) { o.initialAngularVelocityStd = bad; }).validate();
        },
        "PoseEstimatorOptions: initialAngularVelocityStd (rad/s) must be finite and > 0");
    expectInvalid([&] { with([&](PoseEstimatorOptions& o) { o.maxAge = bad; }).validate(); },
                  "PoseEstimatorOptions: maxAge (s) must be finite and > 0");
  }
  EXPECT_EQ(deltaarray::test::thrownMessage(
                [&] { with([](PoseEstimatorOptions& o) { o.maxAge = -1.0; }).validate(); }),
            "PoseEstimatorOptions: maxAge (s) must be finite and > 0, got -1");
  expectInvalid([&] { PoseEstimator e({}, kNaN); }, "PoseEstimator: startTime (s) must be finite");

  PoseEstimator e;
  // Nothing to predict before the first measurement.
  expectInvalid([&] { e.estimate(0.1); }, "PoseEstimator::estimate: no measurement yet");
  expectInvalid([&] { e.velocity(0.1); }, "PoseEstimator::velocity: no measurement yet");
  expectInvalid([&] { e.covariance(0.1); }, "PoseEstimator::covariance: no measurement yet");
  expectInvalid([&] { e.poseFor(0.1, HoldPolicy::kHoldLast); },
                "PoseEstimator::estimate: no measurement yet");
  // Bad measurements leave the estimator as it was.
  expectInvalid([&] { e.update(measured(kNaN, Pose2())); },
                "PoseEstimator::update: measurement captureTime (s) must be finite");
  PoseMeasurement m = measured(0.0, Pose2());
  m.arrivalTime = kInf;
  expectInvalid([&] { e.update(m); },
                "PoseEstimator::update: measurement arrivalTime (s) must be finite");
  expectInvalid([&] { e.update(measured(0.0, Pose2(0.0, kNaN, 0.0))); },
                "PoseEstimator::update: measured pose must be finite");
  expectInvalid([&] { e.update(measured(1.0, Pose2(), -0.01)); },
                "PoseEstimator::update: a measurement arrives after its capture, got arrivalTime "
                "0.99 s before captureTime 1 s");
  EXPECT_FALSE(e.initialized());
  e.update(measured(1.0, Pose2()));
  expectInvalid([&] { e.estimate(kNaN); }, "PoseEstimator::estimate: time t (s) must be finite");
  expectInvalid([&] { e.estimate(0.99); },
                "PoseEstimator::estimate: time t must be >= time() = 1 s");
  expectInvalid([&] { e.velocity(0.5); }, "PoseEstimator::velocity: time t must be >= time()");
  expectInvalid([&] { e.covariance(kInf); },
                "PoseEstimator::covariance: time t (s) must be finite");
  expectInvalid([&] { e.age(kNaN); }, "PoseEstimator::age: time t (s) must be finite");
  expectInvalid([&] { e.lost(kNaN); }, "PoseEstimator::age: time t (s) must be finite");
  expectInvalid([&] { e.reset(kInf); }, "PoseEstimator::reset: startTime (s) must be finite");
  EXPECT_TRUE(e.initialized());
}

}  // namespace pose_estimator_test
