// The simulated camera (sim/camera.hpp): frames exactly 1 / rate apart and delivered a latency
// later, the truth interpolated between ticks, the noise's standard deviations and the dropout
// fraction over many frames, independence of the tick length and of the dropout draws,
// determinism for a seed, and every bad input. The one-part camera's frames are its documented
// draw sequence bit for bit (it shares MultiPartCamera's machinery since issue 28), and the
// N-part camera: a detection per visible part with its shape class, shuffled, dropouts per
// detection, empty frames, determinism and its bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "deltaarray/sim/camera.hpp"
#include "test_support.hpp"

namespace camera_test {

using namespace deltaarray;
using deltaarray::test::expectInvalid;
using deltaarray::test::kInf;
using deltaarray::test::kNaN;

// A straight line at constant speed and turn rate (interpolation between ticks is exact).
Pose2 linearTruth(double t) {
  return Pose2(0.10 + 0.04 * t, 0.12 - 0.03 * t, wrapAngle(0.3 + 0.5 * t));
}

// Every measurement of a camera fed linearTruth at ticks of @p tick up to @p end, with the
// time each was handed out.
struct Delivered {
  PoseMeasurement m;
  double at = 0.0;
};
std::vector<Delivered> runCamera(SimulatedCamera& camera, double tick, double end,
                                 Pose2 (*truth)(double) = linearTruth) {
  std::vector<Delivered> out;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * tick;
    if (t > end) break;
    camera.observe(t, truth(t));
    camera.deliver(t, [&](const PoseMeasurement& m) { out.push_back({m, t}); });
  }
  return out;
}

CameraOptions noiseless() {
  CameraOptions o;
  o.positionNoise = 0.0;
  o.headingNoise = 0.0;
  return o;
}

TEST(Camera, DefaultsAreTheIssuesCamera) {
  const CameraOptions o;
  EXPECT_EQ(o.rate, 30.0);
  EXPECT_EQ(o.latency, 0.05);
  EXPECT_EQ(o.positionNoise, 0.0005);
  EXPECT_DOUBLE_EQ(o.headingNoise, 0.5 * kPi / 180.0);
  EXPECT_EQ(o.dropoutProbability, 0.0);
  EXPECT_NO_THROW(o.validate());
}

TEST(Camera, FramesAtTheRateArriveALatencyLater) {
  SimulatedCamera camera(noiseless());
  const double tick = 0.001;
  const std::vector<Delivered> got = runCamera(camera, tick, 10.0 + 0.5 * tick);
  // Frames 0 .. 300 (t = 0 .. 10 s) were captured; those captured by 10 s - latency arrived.
  EXPECT_EQ(camera.framesCaptured(), 301);
  EXPECT_EQ(camera.framesDropped(), 0);
  ASSERT_EQ(got.size(), 299u);  // frames 0 .. 298: frame 299 arrives at 9.9667 + 0.05 s
  EXPECT_EQ(camera.pending(), 2u);
  EXPECT_EQ(camera.framesDelivered(), 299);
  for (std::size_t i = 0; i < got.size(); ++i) {
    const PoseMeasurement& m = got[i].m;
    EXPECT_EQ(m.frame, static_cast<std::int64_t>(i));
    EXPECT_DOUBLE_EQ(m.captureTime, static_cast<double>(i) / 30.0);
    EXPECT_NEAR(m.arrivalTime - m.captureTime, 0.05, 1e-12);
    // Handed out at the first tick at or after its arrival.
    EXPECT_GE(got[i].at, m.arrivalTime);
    EXPECT_LE(got[i].at, m.arrivalTime + tick + 1e-12);
    // Noiseless: the truth at the capture time, interpolated between ticks (exact on a line).
    const Pose2 truth = linearTruth(m.captureTime);
    EXPECT_NEAR(m.pose.x, truth.x, 1e-12);
    EXPECT_NEAR(m.pose.y, truth.y, 1e-12);
    EXPECT_NEAR(wrapAngle(m.pose.yaw - truth.yaw), 0.0, 1e-12);
  }
}

TEST(Camera, NoLatencyDeliversInTheSameTick) {
  CameraOptions o = noiseless();
  o.latency = 0.0;
  SimulatedCamera camera(o);
  const std::vector<Delivered> got = runCamera(camera, 0.002, 2.01);
  ASSERT_EQ(got.size(), 61u);
  for (const Delivered& d : got) {
    EXPECT_EQ(d.m.arrivalTime, d.m.captureTime);
    EXPECT_LT(d.at - d.m.captureTime, 0.002);
  }
}

TEST(Camera, TheFrameClockStartsAtStartTimeAndTheFirstObservation) {
  CameraOptions o = noiseless();
  o.startTime = 0.01;
  o.latency = 0.0;
  SimulatedCamera camera(o);
  // Watching from 0.5 s: frames before it are not captured; frame 15 (0.51 s) is the first.
  camera.observe(0.5, linearTruth(0.5));
  EXPECT_EQ(camera.framesCaptured(), 0);
  camera.observe(0.52, linearTruth(0.52));
  const std::vector<PoseMeasurement> got = camera.drain(0.52);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].frame, 15);
  EXPECT_DOUBLE_EQ(got[0].captureTime, 0.01 + 15.0 / 30.0);
  // A first observation exactly at a capture time captures that frame.
  SimulatedCamera exact(o);
  exact.observe(o.startTime, linearTruth(o.startTime));
  EXPECT_EQ(exact.framesCaptured(), 1);
  EXPECT_EQ(exact.drain(o.startTime).at(0).frame, 0);
}

TEST(Camera, HeadingIsInterpolatedAcrossPi) {
  CameraOptions o = noiseless();
  o.latency = 0.0;
  o.rate = 1000.0;  // a frame between every two ticks
  SimulatedCamera camera(o);
  // Ticks of 10 ms across +-pi at 2 rad/s: frames between them see the shorter turn.
  auto truth = [](double t) { return Pose2(0.0, 0.0, wrapAngle(kPi - 0.1 + 2.0 * t)); };
  for (int k = 0; k <= 10; ++k)
    camera.observe(0.01 * k, truth(0.01 * k));
  const std::vector<PoseMeasurement> got = camera.drain(0.1);
  ASSERT_EQ(got.size(), 101u);
  for (const PoseMeasurement& m : got) {
    EXPECT_NEAR(wrapAngle(m.pose.yaw - truth(m.captureTime).yaw), 0.0, 1e-9);
    EXPECT_GT(m.pose.yaw, -kPi);
    EXPECT_LE(m.pose.yaw, kPi);
  }
}

// Sample mean and standard deviation.
struct Moments {
  double mean = 0.0, std = 0.0;
};
Moments moments(const std::vector<double>& v) {
  Moments m;
  for (double x : v)
    m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (double x : v)
    m.std += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(m.std / static_cast<double>(v.size() - 1));
  return m;
}

TEST(Camera, NoiseHasTheStatedStandardDeviations) {
  CameraOptions o;  // 0.5 mm, 0.5 deg
  o.seed = 11;
  SimulatedCamera camera(o);
  // Heading near +pi so that the noise wraps: the error must still be the stated Gaussian.
  auto truth = [](double t) { return Pose2(0.1 + 0.01 * t, 0.2, kPi - 0.002); };
  std::vector<double> ex, ey, eh;
  for (long k = 0; k <= 100000; ++k) {  // 1000 s at 10 ms ticks: 30000 frames
    const double t = 0.01 * static_cast<double>(k);
    camera.observe(t, truth(t));
    camera.deliver(t, [&](const PoseMeasurement& m) {
      const Pose2 p = truth(m.captureTime);
      ex.push_back(m.pose.x - p.x);
      ey.push_back(m.pose.y - p.y);
      eh.push_back(wrapAngle(m.pose.yaw - p.yaw));
      EXPECT_GT(m.pose.yaw, -kPi);
      EXPECT_LE(m.pose.yaw, kPi);
    });
  }
  ASSERT_GT(ex.size(), 29900u);
  const double n = static_cast<double>(ex.size());
  const Moments mx = moments(ex), my = moments(ey), mh = moments(eh);
  // The standard error of a sample standard deviation is sigma / sqrt(2 n), 0.4 % here: 3 %
  // is 7 standard errors, and a noise off by a factor (a variance for a deviation, degrees for
  // radians) fails by far.
  EXPECT_NEAR(mx.std / o.positionNoise, 1.0, 0.03);
  EXPECT_NEAR(my.std / o.positionNoise, 1.0, 0.03);
  EXPECT_NEAR(mh.std / o.headingNoise, 1.0, 0.03);
  EXPECT_LT(std::abs(mx.mean), 4.0 * o.positionNoise / std::sqrt(n));
  EXPECT_LT(std::abs(my.mean), 4.0 * o.positionNoise / std::sqrt(n));
  EXPECT_LT(std::abs(mh.mean), 4.0 * o.headingNoise / std::sqrt(n));
  // x and y are independent.
  double cxy = 0.0;
  for (std::size_t i = 0; i < ex.size(); ++i)
    cxy += (ex[i] - mx.mean) * (ey[i] - my.mean);
  EXPECT_LT(std::abs(cxy / (n - 1.0) / (mx.std * my.std)), 0.03);
}

TEST(Camera, DropoutFractionIsTheProbability) {
  for (double p : {0.0, 0.2, 0.5, 1.0}) {
    CameraOptions o;
    o.dropoutProbability = p;
    o.seed = 3;
    SimulatedCamera camera(o);
    const std::vector<Delivered> got = runCamera(camera, 0.01, 1000.0);
    const double captured = static_cast<double>(camera.framesCaptured());
    EXPECT_EQ(camera.framesCaptured(), 30001);
    // Binomial standard deviation sqrt(p (1 - p) / n) <= 0.003: 0.012 is 4 of them.
    EXPECT_NEAR(static_cast<double>(camera.framesDropped()) / captured, p, 0.012) << "p " << p;
    EXPECT_EQ(static_cast<std::int64_t>(got.size()) + static_cast<std::int64_t>(camera.pending()),
              camera.framesCaptured() - camera.framesDropped());
    if (p == 0.0) {
      EXPECT_EQ(camera.framesDropped(), 0);
    }
    if (p == 1.0) {
      EXPECT_TRUE(got.empty());
    }
  }
}

TEST(Camera, DroppedFramesDoNotShiftTheNoiseOfOthers) {
  CameraOptions all;
  all.seed = 5;
  CameraOptions some = all;
  some.dropoutProbability = 0.3;
  SimulatedCamera a(all), b(some);
  const std::vector<Delivered> full = runCamera(a, 0.001, 5.0), thinned = runCamera(b, 0.001, 5.0);
  ASSERT_LT(thinned.size(), full.size());
  ASSERT_GT(thinned.size(), full.size() / 2);
  for (const Delivered& d : thinned) {
    const PoseMeasurement& m = full.at(static_cast<std::size_t>(d.m.frame)).m;
    EXPECT_EQ(m.frame, d.m.frame);
    EXPECT_EQ(m.pose.x, d.m.pose.x);
    EXPECT_EQ(m.pose.y, d.m.pose.y);
    EXPECT_EQ(m.pose.yaw, d.m.pose.yaw);
  }
}

TEST(Camera, FramesDoNotDependOnTheTickLength) {
  CameraOptions o;
  o.seed = 9;
  o.dropoutProbability = 0.1;
  SimulatedCamera fine(o), coarse(o);
  const std::vector<Delivered> a = runCamera(fine, 0.001, 3.0);
  const std::vector<Delivered> b = runCamera(coarse, 0.007, 3.0);
  ASSERT_GT(b.size(), 60u);
  for (const Delivered& d : b) {
    std::size_t i = 0;
    while (i < a.size() && a[i].m.frame != d.m.frame)
      ++i;
    ASSERT_LT(i, a.size()) << "frame " << d.m.frame;
    EXPECT_EQ(a[i].m.captureTime, d.m.captureTime);
    EXPECT_NEAR(a[i].m.pose.x, d.m.pose.x, 1e-12);  // the interpolation rounds differently
    EXPECT_NEAR(a[i].m.pose.y, d.m.pose.y, 1e-12);
    EXPECT_NEAR(wrapAngle(a[i].m.pose.yaw - d.m.pose.yaw), 0.0, 1e-12);
  }
}

TEST(Camera, DeterministicForASeed) {
  CameraOptions o;
  o.seed = 42;
  o.dropoutProbability = 0.25;
  SimulatedCamera a(o), b(o);
  const std::vector<Delivered> x = runCamera(a, 0.001, 3.0), y = runCamera(b, 0.001, 3.0);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].m.frame, y[i].m.frame);
    EXPECT_EQ(x[i].m.pose.x, y[i].m.pose.x);
    EXPECT_EQ(x[i].m.pose.y, y[i].m.pose.y);
    EXPECT_EQ(x[i].m.pose.yaw, y[i].m.pose.yaw);
  }
  o.seed = 43;
  SimulatedCamera c(o);
  const std::vector<Delivered> z = runCamera(c, 0.001, 3.0);
  ASSERT_FALSE(z.empty());
  EXPECT_NE(z[0].m.pose.x, x[0].m.pose.x);
}

TEST(Camera, FramesInFlightBeyondTheBufferKeepTheirOrder) {
  CameraOptions o = noiseless();
  o.rate = 100.0;
  o.latency = 1.0;
  SimulatedCamera camera(o);
  camera.observe(0.0, linearTruth(0.0));
  camera.observe(5.0, linearTruth(5.0));  // 500 frames in one call, 104 fit the first buffer
  EXPECT_EQ(camera.pending(), 501u);
  const std::vector<PoseMeasurement> got = camera.drain(5.0);
  ASSERT_EQ(got.size(), 401u);  // captured by 4 s
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].frame, static_cast<std::int64_t>(i));
    EXPECT_NEAR(got[i].pose.x, linearTruth(got[i].captureTime).x, 1e-12);
  }
  EXPECT_EQ(camera.pending(), 100u);
}

TEST(Camera, ObservingASample) {
  CameraOptions o = noiseless();
  o.latency = 0.0;
  SimulatedCamera camera(o);
  ObjectSample s;
  s.t = 0.0;
  s.position = Vec3(0.1, 0.2, 0.01);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3::UnitZ()));
  camera.observe(s);
  const std::optional<PoseMeasurement> m = camera.poll(0.0);
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ(m->pose.x, 0.1);
  EXPECT_DOUBLE_EQ(m->pose.y, 0.2);
  EXPECT_NEAR(m->pose.yaw, 0.7, 1e-12);
  EXPECT_FALSE(camera.poll(0.0));
}

TEST(Camera, BadInput) {
  auto with = [](auto change) {
    CameraOptions o;
    change(o);
    return o;
  };
  for (double bad : {-30.0, 0.0, kNaN, kInf}) {
    expectInvalid([&] { SimulatedCamera c(with([&](CameraOptions& o) { o.rate = bad; })); },
                  "CameraOptions: rate (frames/s) must be finite and > 0");
  }
  for (double bad : {-0.05, kNaN, kInf}) {
    expectInvalid([&] { with([&](CameraOptions& o) { o.latency = bad; }).validate(); },
                  "CameraOptions: latency (s) must be finite and >= 0, got");
    expectInvalid([&] { with([&](CameraOptions& o) { o.positionNoise = bad; }).validate(); },
                  "CameraOptions: positionNoise (m) must be finite and >= 0");
    expectInvalid([&] { with([&](CameraOptions& o) { o.headingNoise = bad; }).validate(); },
                  "CameraOptions: headingNoise (rad) must be finite and >= 0");
  }
  for (double bad : {-0.1, 1.1, kNaN}) {
    expectInvalid(
        [&] { SimulatedCamera c(with([&](CameraOptions& o) { o.dropoutProbability = bad; })); },
        "CameraOptions: dropoutProbability must be in [0, 1], got");
  }
  expectInvalid([&] { with([](CameraOptions& o) { o.startTime = kNaN; }).validate(); },
                "CameraOptions: startTime (s) must be finite");
  EXPECT_EQ(deltaarray::test::thrownMessage(
                [&] { with([](CameraOptions& o) { o.latency = -0.05; }).validate(); }),
            "CameraOptions: latency (s) must be finite and >= 0, got -0.05");

  SimulatedCamera camera{CameraOptions{}};
  expectInvalid([&] { camera.poll(0.0); }, "SimulatedCamera::poll: frames due by t = 0");
  expectInvalid([&] { camera.observe(kNaN, Pose2()); },
                "SimulatedCamera::observe: time t (s) must be finite");
  expectInvalid([&] { camera.observe(0.0, Pose2(kNaN, 0.0, 0.0)); },
                "SimulatedCamera::observe: true pose must be finite");
  expectInvalid([&] { camera.observe(0.0, Pose2(0.0, 0.0, kInf)); },
                "SimulatedCamera::observe: true pose must be finite");
  camera.observe(1.0, Pose2());
  camera.observe(1.0, Pose2());  // the same time again is fine
  expectInvalid([&] { camera.observe(0.999, Pose2()); },
                "SimulatedCamera::observe: time must not go backwards, got 0.999 after 1");
  expectInvalid([&] { camera.poll(kNaN); }, "SimulatedCamera::poll: time t (s) must be finite");
  // Frames due by 1.06 s were captured by 1.01 s, later than the truth observed (1 s).
  expectInvalid([&] { camera.poll(1.06); }, "call observe(t, truth) first");
  EXPECT_FALSE(camera.poll(1.04));  // frame 30 (1 s) arrives at 1.05 s
  expectInvalid([&] { camera.deliver(1.0, [](const PoseMeasurement&) {}); },
                "SimulatedCamera::poll: time must not go backwards, got 1 after 1.04");
  // The failed calls changed nothing: the stream goes on.
  camera.observe(1.2, Pose2());
  EXPECT_EQ(camera.drain(1.2).size(), 5u);  // frames 30 .. 34, captured 1 .. 1.1333 s
}

// The one-part camera, bit for bit, against its documented draws (the class comment): per
// frame one uniform (the dropout) and three normals from Rng(seed), the truth interpolated
// between the two observe() calls around the capture time. This pins the seeded outputs the
// experiments rely on; it passed on the camera before it was built on detail::CameraCore (and
// the frames of 72 configurations and of CameraLoop were compared byte for byte across that
// change).
TEST(Camera, OnePartFramesAreTheDocumentedDrawsBitForBit) {
  for (double dropout : {0.0, 0.3}) {
    for (double tick : {0.001, 0.007, 0.04}) {
      CameraOptions o;
      o.seed = 21;
      o.dropoutProbability = dropout;
      o.startTime = 0.013;
      SimulatedCamera camera(o);
      auto truth = [](double t) {
        return Pose2(0.1 + 0.04 * t, 0.12 - 0.03 * t, wrapAngle(3.0 + 1.5 * t));
      };
      Rng rng(o.seed);
      std::vector<PoseMeasurement> expected;
      std::int64_t k = 0;
      double prev = 0.0;
      for (long step = 0;; ++step) {
        const double t = 0.2 + static_cast<double>(step) * tick;
        if (t > 3.0) break;
        camera.observe(t, truth(t));
        if (step == 0) {
          while (camera.captureTime(k) < t)
            ++k;
        }
        for (double tk = camera.captureTime(k); tk <= t; tk = camera.captureTime(++k)) {
          const bool lost = rng.uniform01() < dropout;
          const double nx = rng.normal(), ny = rng.normal(), nh = rng.normal();
          if (lost) continue;
          const Pose2 seen =
              step == 0 ? truth(t) : interpolate(truth(prev), truth(t), (tk - prev) / (t - prev));
          PoseMeasurement m;
          m.captureTime = tk;
          m.arrivalTime = tk + o.latency;
          m.frame = k;
          m.pose = Pose2(seen.x + o.positionNoise * nx, seen.y + o.positionNoise * ny,
                         wrapAngle(seen.yaw + o.headingNoise * nh));
          expected.push_back(m);
        }
        prev = t;
      }
      const std::vector<PoseMeasurement> got = camera.drain(3.0);
      ASSERT_GT(got.size(), 40u);
      ASSERT_LE(got.size(), expected.size());
      EXPECT_EQ(got.size() + camera.pending(), expected.size());
      for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].frame, expected[i].frame);
        EXPECT_EQ(got[i].captureTime, expected[i].captureTime);
        EXPECT_EQ(got[i].arrivalTime, expected[i].arrivalTime);
        EXPECT_TRUE(deltaarray::test::sameUpToContraction(got[i].pose.x, expected[i].pose.x, 1.0));
        EXPECT_TRUE(deltaarray::test::sameUpToContraction(got[i].pose.y, expected[i].pose.y, 1.0));
        EXPECT_TRUE(
            deltaarray::test::sameUpToContraction(got[i].pose.yaw, expected[i].pose.yaw, 4.0));
      }
    }
  }
}

// N parts on lines of their own (part i at y = 0.05 i), headings turning.
Pose2 partTruth(double t, std::size_t i) {
  const double s = static_cast<double>(i);
  return Pose2(0.02 + 0.03 * t + 0.01 * s, 0.05 * s, wrapAngle(0.4 * s + (0.2 + 0.1 * s) * t));
}

// Every frame of an N-part camera fed partTruth at ticks of @p tick up to @p end (copied out of
// the views).
struct CopiedFrame {
  DetectionFrame header;
  std::vector<PartDetection> detections;
};
std::vector<CopiedFrame> runMultiCamera(MultiPartCamera& camera, double tick, double end) {
  std::vector<CopiedFrame> out;
  std::vector<Pose2> truths(camera.parts());
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * tick;
    if (t > end) break;
    for (std::size_t i = 0; i < truths.size(); ++i)
      truths[i] = partTruth(t, i);
    camera.observe(t, truths);
    camera.deliver(t, [&](const DetectionFrame& f) {
      out.push_back({f, std::vector<PartDetection>(f.begin(), f.end())});
      out.back().header.detections = nullptr;  // the view dies with the call
    });
  }
  return out;
}

TEST(MultiPartCamera, WithOnePartItIsTheOnePartCamera) {
  CameraOptions o;
  o.seed = 17;
  o.dropoutProbability = 0.2;
  SimulatedCamera one(o);
  MultiPartCamera multi(o, {3});
  std::vector<PoseMeasurement> a;
  std::vector<PartDetection> b;
  std::size_t emptyFrames = 0;
  for (long k = 0; k <= 1000; ++k) {
    const double t = 0.003 * static_cast<double>(k);
    one.observe(t, partTruth(t, 0));
    multi.observe(t, {partTruth(t, 0)});
    one.deliver(t, [&](const PoseMeasurement& m) { a.push_back(m); });
    multi.deliver(t, [&](const DetectionFrame& f) {
      ASSERT_LE(f.size(), 1u);
      emptyFrames += f.size() == 0 ? 1 : 0;
      for (const PartDetection& d : f)
        b.push_back(d);
    });
  }
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(emptyFrames, 0u);  // dropped frames are handed out empty
  EXPECT_EQ(static_cast<std::int64_t>(emptyFrames + b.size() + multi.pendingFrames()),
            multi.framesCaptured());
  EXPECT_EQ(one.framesDropped(), multi.detectionsDropped());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].frame, b[i].measurement.frame);
    EXPECT_EQ(a[i].arrivalTime, b[i].measurement.arrivalTime);
    EXPECT_EQ(a[i].pose.x, b[i].measurement.pose.x);
    EXPECT_EQ(a[i].pose.y, b[i].measurement.pose.y);
    EXPECT_EQ(a[i].pose.yaw, b[i].measurement.pose.yaw);
    EXPECT_EQ(b[i].shapeClass, 3);
    EXPECT_EQ(b[i].truePart, 0);
  }
}

TEST(MultiPartCamera, AFrameReportsEveryPartOnceWithItsClassInAShuffledOrder) {
  CameraOptions o = noiseless();
  o.seed = 4;
  MultiPartCamera camera(o, {0, 1, 1});
  EXPECT_EQ(camera.parts(), 3u);
  EXPECT_EQ(camera.shapeClass(2), 1);
  const std::vector<CopiedFrame> frames = runMultiCamera(camera, 0.002, 20.0);
  ASSERT_EQ(frames.size(), 599u);  // frames 0 .. 598 arrived by 20 s
  std::map<std::vector<int>, int> orders;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const CopiedFrame& f = frames[k];
    EXPECT_EQ(f.header.frame, static_cast<std::int64_t>(k));
    EXPECT_DOUBLE_EQ(f.header.captureTime, static_cast<double>(k) / 30.0);
    EXPECT_NEAR(f.header.arrivalTime - f.header.captureTime, 0.05, 1e-12);
    ASSERT_EQ(f.detections.size(), 3u);
    std::vector<int> order;
    for (const PartDetection& d : f.detections) {
      ASSERT_GE(d.truePart, 0);
      ASSERT_LT(d.truePart, 3);
      const auto i = static_cast<std::size_t>(d.truePart);
      order.push_back(d.truePart);
      EXPECT_EQ(d.shapeClass, camera.shapeClass(i));
      EXPECT_EQ(d.measurement.frame, f.header.frame);
      EXPECT_EQ(d.measurement.captureTime, f.header.captureTime);
      const Pose2 truth = partTruth(d.measurement.captureTime, i);
      EXPECT_NEAR(d.measurement.pose.x, truth.x, 1e-12);
      EXPECT_NEAR(d.measurement.pose.y, truth.y, 1e-12);
      EXPECT_NEAR(wrapAngle(d.measurement.pose.yaw - truth.yaw), 0.0, 1e-12);
    }
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, (std::vector<int>{0, 1, 2}));  // each part once
    ++orders[order];
  }
  // All 3! orders, each about a sixth of the time (binomial sd sqrt(599 / 6 * 5 / 6) = 9.1).
  ASSERT_EQ(orders.size(), 6u);
  for (const auto& [order, n] : orders)
    EXPECT_NEAR(n, 599.0 / 6.0, 40.0) << order[0] << order[1] << order[2];
}

TEST(MultiPartCamera, DetectionsAreDroppedIndependentlyAndEmptyFramesDelivered) {
  CameraOptions o;
  o.seed = 8;
  o.dropoutProbability = 0.5;
  MultiPartCamera camera(o, {0, 0});
  const std::vector<CopiedFrame> frames = runMultiCamera(camera, 0.01, 400.0);
  const double n = static_cast<double>(frames.size());
  ASSERT_GT(n, 11900.0);
  std::size_t counts[3] = {0, 0, 0};
  for (const CopiedFrame& f : frames)
    ++counts[f.detections.size()];
  // Independent halves: 0, 1 and 2 detections a quarter, a half, a quarter of the frames
  // (binomial sd <= 0.0046: 0.02 is more than 4).
  EXPECT_NEAR(static_cast<double>(counts[0]) / n, 0.25, 0.02);
  EXPECT_NEAR(static_cast<double>(counts[1]) / n, 0.50, 0.02);
  EXPECT_NEAR(static_cast<double>(counts[2]) / n, 0.25, 0.02);
  EXPECT_EQ(camera.framesDelivered(), static_cast<std::int64_t>(frames.size()));
  EXPECT_EQ(camera.framesCaptured(),
            camera.framesDelivered() + static_cast<std::int64_t>(camera.pendingFrames()));
  std::int64_t delivered = 0;
  for (const CopiedFrame& f : frames)
    delivered += static_cast<std::int64_t>(f.detections.size());
  EXPECT_EQ(camera.detectionsDelivered(), delivered);
}

TEST(MultiPartCamera, APartsNoiseDoesNotDependOnTheDropoutsAndIsSeeded) {
  CameraOptions all;
  all.seed = 12;
  CameraOptions some = all;
  some.dropoutProbability = 0.4;
  MultiPartCamera a(all, {0, 1, 2}), b(some, {0, 1, 2}), c(some, {0, 1, 2});
  const std::vector<CopiedFrame> full = runMultiCamera(a, 0.004, 3.0);
  const std::vector<CopiedFrame> thinned = runMultiCamera(b, 0.004, 3.0);
  const std::vector<CopiedFrame> again = runMultiCamera(c, 0.004, 3.0);
  ASSERT_EQ(full.size(), thinned.size());
  ASSERT_EQ(thinned.size(), again.size());
  std::size_t seen = 0;
  for (std::size_t k = 0; k < thinned.size(); ++k) {
    ASSERT_EQ(thinned[k].detections.size(), again[k].detections.size());
    for (std::size_t j = 0; j < thinned[k].detections.size(); ++j) {
      const PartDetection& d = thinned[k].detections[j];
      const PartDetection& e = again[k].detections[j];  // the same seed: the same frames
      EXPECT_EQ(d.truePart, e.truePart);
      EXPECT_EQ(d.measurement.pose.x, e.measurement.pose.x);
      EXPECT_EQ(d.measurement.pose.yaw, e.measurement.pose.yaw);
      for (const PartDetection& f : full[k].detections) {  // the same noise without dropouts
        if (f.truePart != d.truePart) continue;
        EXPECT_EQ(f.measurement.pose.x, d.measurement.pose.x);
        EXPECT_EQ(f.measurement.pose.y, d.measurement.pose.y);
        EXPECT_EQ(f.measurement.pose.yaw, d.measurement.pose.yaw);
        ++seen;
      }
    }
  }
  EXPECT_GT(seen, full.size());
  EXPECT_LT(seen, 3 * full.size());
  CameraOptions other = some;
  other.seed = 13;
  MultiPartCamera d(other, {0, 1, 2});
  const std::vector<CopiedFrame> z = runMultiCamera(d, 0.004, 3.0);
  bool differs = false;
  for (std::size_t k = 0; k < z.size() && !differs; ++k)
    differs = z[k].detections.size() != thinned[k].detections.size();
  EXPECT_TRUE(differs);
}

TEST(MultiPartCamera, FramesInFlightBeyondTheBufferKeepTheirOrderAndDetections) {
  CameraOptions o = noiseless();
  o.rate = 100.0;
  o.latency = 1.0;
  o.dropoutProbability = 0.3;
  o.seed = 6;
  MultiPartCamera camera(o, {0, 1, 0});
  camera.observe(0.0, {partTruth(0.0, 0), partTruth(0.0, 1), partTruth(0.0, 2)});
  camera.observe(5.0, {partTruth(5.0, 0), partTruth(5.0, 1), partTruth(5.0, 2)});  // 500 frames
  EXPECT_EQ(camera.pendingFrames(), 501u);
  std::int64_t next = 0;
  std::int64_t detections = 0;
  const int n = camera.deliver(5.0, [&](const DetectionFrame& f) {
    EXPECT_EQ(f.frame, next++);
    for (const PartDetection& d : f) {
      const Pose2 truth0 = partTruth(0.0, static_cast<std::size_t>(d.truePart));
      const Pose2 truth5 = partTruth(5.0, static_cast<std::size_t>(d.truePart));
      const Pose2 truth = interpolate(truth0, truth5, f.captureTime / 5.0);
      EXPECT_NEAR(d.measurement.pose.x, truth.x, 1e-12);
      EXPECT_NEAR(d.measurement.pose.y, truth.y, 1e-12);
      EXPECT_EQ(d.shapeClass, camera.shapeClass(static_cast<std::size_t>(d.truePart)));
      ++detections;
    }
  });
  EXPECT_EQ(n, 401);  // captured by 4 s
  EXPECT_EQ(camera.pendingFrames(), 100u);
  EXPECT_EQ(camera.detectionsDelivered(), detections);
  EXPECT_GT(detections, 401);
  EXPECT_LT(detections, 3 * 401);
}

TEST(MultiPartCamera, BadInput) {
  expectInvalid([] { MultiPartCamera c(CameraOptions{}, {}); },
                "MultiPartCamera: expected at least one part's shape class, got none");
  expectInvalid(
      [] {
        MultiPartCamera c(CameraOptions{}, {0, -2});
      },
      "MultiPartCamera: shape class of part 1 must be >= 0, got -2");
  CameraOptions bad;
  bad.rate = 0.0;
  expectInvalid([&] { MultiPartCamera c(bad, {0}); },
                "CameraOptions: rate (frames/s) must be finite and > 0");
  MultiPartCamera camera(CameraOptions{}, {0, 1});
  expectInvalid([&] { camera.shapeClass(2); },
                "MultiPartCamera::shapeClass: part index must be in [0, 2), got 2");
  expectInvalid([&] { camera.observe(0.0, {Pose2()}); },
                "MultiPartCamera::observe: expected one true pose per part, 2, got 1");
  expectInvalid(
      [&] {
        camera.observe(0.0, {Pose2(), Pose2(kNaN, 0.0, 0.0)});
      },
      "MultiPartCamera::observe: true pose must be finite");
  expectInvalid(
      [&] {
        camera.observe(kInf, {Pose2(), Pose2()});
      },
      "MultiPartCamera::observe: time t (s) must be finite");
  expectInvalid([&] { camera.deliver(0.0, [](const DetectionFrame&) {}); },
                "MultiPartCamera::deliver: frames due by t = 0");
  camera.observe(1.0, {Pose2(), Pose2()});
  expectInvalid(
      [&] {
        camera.observe(0.5, {Pose2(), Pose2()});
      },
      "MultiPartCamera::observe: time must not go backwards, got 0.5 after 1");
  EXPECT_EQ(camera.deliver(1.05, [](const DetectionFrame&) {}), 1);
  expectInvalid([&] { camera.deliver(1.0, [](const DetectionFrame&) {}); },
                "MultiPartCamera::deliver: time must not go backwards, got 1 after 1.05");
  // The failed calls changed nothing.
  camera.observe(1.2, {Pose2(), Pose2()});
  EXPECT_EQ(camera.deliver(1.2, [](const DetectionFrame&) {}), 4);  // frames 31 .. 34
}

}  // namespace camera_test
