// PartTracker (control/part_tracker.hpp): alike parts passing each other keep their identities
// with prediction-based association and swap with the naive nearest-to-last-measurement one;
// different shapes never swap; tracks coast through missing detections and recover; the
// assignment is the optimal one (against an enumeration) and does not depend on the report
// order; headings compared up to the symmetry; seeded; allocation-free per frame; bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "counting_new.hpp"
#include "deltaarray/control/part_tracker.hpp"
#include "deltaarray/core/random.hpp"
#include "test_support.hpp"

namespace part_tracker_test {

using namespace deltaarray;
using deltaarray::test::expectInvalid;
using deltaarray::test::kNaN;

constexpr double kSpacing = 0.0375;  // the array's delta spacing, m
constexpr double kTick = 0.0025;     // s

// Two parts that start at rest, speed up to @p speed (m/s) in 0.3 s and pass each other on
// parallel lines @p separation (m) apart at about 1.4 s, part 0 going +x, part 1 -x.
struct Crossing {
  double speed = 0.15;
  double separation = 0.5 * kSpacing;
  double distance(double t) const {
    const double ramp = 0.3;
    return t < ramp ? 0.5 * speed * t * t / ramp : speed * (t - 0.5 * ramp);
  }
  Pose2 truth(double t, std::size_t i) const {
    const double half = distance(1.4);
    return i == 0 ? Pose2(-half + distance(t), 0.5 * separation, 0.1)
                  : Pose2(half - distance(t), -0.5 * separation, 0.1);
  }
};

struct CrossingResult {
  std::int64_t swaps = 0;
  bool lost = false;
  double finalError = 0.0;  // m, the larger of the two tracks' at the end
};

CrossingResult runCrossing(const Crossing& c, const MultiPartCameraLoopOptions& o,
                           std::uint64_t seed, const std::vector<int>& classes = {0, 0}) {
  std::vector<TrackedPart> parts(2);
  for (std::size_t i = 0; i < 2; ++i) {
    parts[i].shapeClass = classes[i];
    parts[i].start = c.truth(0.0, i);
  }
  MultiPartCameraLoop loop(o, parts, kTick, 0.0, seed);
  std::vector<Pose2> truths(2);
  const double end = 2.8;
  for (long k = 0; static_cast<double>(k) * kTick <= end; ++k) {
    const double t = static_cast<double>(k) * kTick;
    truths[0] = c.truth(t, 0);
    truths[1] = c.truth(t, 1);
    loop.step(t, truths);
  }
  CrossingResult r;
  r.swaps = loop.identitySwaps();
  r.lost = loop.lostReason(end).has_value();
  for (std::size_t i = 0; i < 2; ++i) {
    const Pose2 e = loop.tracker().estimate(i, end);
    r.finalError = std::max(r.finalError, (e.position() - truths[i].position()).norm());
  }
  return r;
}

// The issue 14 camera (30 Hz, 50 ms late, 0.5 mm, 0.5 degree) with 30 % of the detections
// dropped, the default tracker with the robustness loop's process noise.
MultiPartCameraLoopOptions lossyLoop(AssociationReference reference) {
  MultiPartCameraLoopOptions o;
  o.camera.dropoutProbability = 0.3;
  o.tracker.estimator.accelerationDensity = 1e-3;
  o.tracker.reference = reference;
  o.hold = HoldPolicy::kPredict;
  return o;
}

TEST(PartTracker, AlikePartsPassingEachOtherKeepTheirIdentities) {
  for (double separation : {0.5 * kSpacing, 1.0 * kSpacing}) {
    for (double dropout : {0.0, 0.1, 0.3}) {
      MultiPartCameraLoopOptions o = lossyLoop(AssociationReference::kPredicted);
      o.camera.dropoutProbability = dropout;
      Crossing c;
      c.separation = separation;
      for (std::uint64_t seed = 0; seed < 20; ++seed) {
        const CrossingResult r = runCrossing(c, o, Rng::derive(7, seed));
        EXPECT_EQ(r.swaps, 0) << "separation " << separation << " dropout " << dropout << " seed "
                              << seed;
        EXPECT_FALSE(r.lost);
        // Each track ends on its own part: the other one is a separation away.
        EXPECT_LT(r.finalError, 0.25 * separation);
      }
    }
  }
}

TEST(PartTracker, TheNaiveAssociationSwapsWherePredictionDoesNot) {
  // 0.2 m/s with 30 % dropouts, 0.5 spacing apart: a part moves 6.7 mm a frame, and a track
  // that missed a few frames has its last measurement nearer the other part's new detection
  // than its own. Measured over 200 crossings (docs/design.md): prediction 0, the naive 45.
  Crossing c;
  c.speed = 0.2;
  int naiveSwapped = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const CrossingResult predicted =
        runCrossing(c, lossyLoop(AssociationReference::kPredicted), Rng::derive(7, seed));
    const CrossingResult naive =
        runCrossing(c, lossyLoop(AssociationReference::kLastMeasurement), Rng::derive(7, seed));
    EXPECT_EQ(predicted.swaps, 0) << "seed " << seed;
    EXPECT_FALSE(predicted.lost) << "seed " << seed;
    naiveSwapped += naive.swaps > 0 ? 1 : 0;
  }
  EXPECT_GE(naiveSwapped, 3);
  RecordProperty("naive_crossings_with_a_swap", naiveSwapped);
}

TEST(PartTracker, DifferentShapesNeverSwap) {
  Crossing c;
  c.separation = 0.0;  // through each other: only the class tells them apart
  for (AssociationReference ref :
       {AssociationReference::kPredicted, AssociationReference::kLastMeasurement}) {
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      const CrossingResult r = runCrossing(c, lossyLoop(ref), Rng::derive(3, seed), {0, 1});
      EXPECT_EQ(r.swaps, 0);
    }
  }
}

// A frame of hand-made detections (kept alive by the struct).
struct Frame {
  std::vector<PartDetection> detections;
  DetectionFrame view;
};
Frame frameOf(std::int64_t k, const std::vector<Pose2>& poses, const std::vector<int>& classes,
              const std::vector<int>& truePart) {
  Frame f;
  f.view.frame = k;
  f.view.captureTime = static_cast<double>(k) / 30.0;
  f.view.arrivalTime = f.view.captureTime + 0.05;
  for (std::size_t j = 0; j < poses.size(); ++j) {
    PartDetection d;
    d.measurement.pose = poses[j];
    d.measurement.captureTime = f.view.captureTime;
    d.measurement.arrivalTime = f.view.arrivalTime;
    d.measurement.frame = k;
    d.shapeClass = classes[j];
    d.truePart = truePart[j];
    f.detections.push_back(d);
  }
  f.view.detections = f.detections.data();
  f.view.count = f.detections.size();
  return f;
}

Pose2 line(double t, std::size_t i) {
  return Pose2(0.02 * t, 0.03 * static_cast<double>(i), 0.2);
}

TEST(PartTracker, TracksCoastThroughMissingDetectionsAndRecover) {
  const std::vector<TrackedPart> parts = {{0, 1, line(0.0, 0)}, {0, 1, line(0.0, 1)}};
  PartTracker tracker(PartTrackerOptions{}, parts, 0.0);
  EXPECT_EQ(tracker.size(), 2u);
  EXPECT_EQ(tracker.capacity(), 2u);
  for (std::int64_t k = 0; k < 60; ++k) {
    const double t = static_cast<double>(k) / 30.0;
    const bool hidden = k >= 20 && k < 32;  // part 1 unseen for 0.4 s, less than maxAge
    const Frame f = hidden ? frameOf(k, {line(t, 0)}, {0}, {0})
                           : frameOf(k, {line(t, 1), line(t, 0)}, {0, 0}, {1, 0});
    const FrameAssociation& a = tracker.update(f.view);
    EXPECT_EQ(a.frame, k);
    EXPECT_FALSE(a.skipped);
    EXPECT_EQ(countIdentitySwaps(a, f.view), 0u);
    EXPECT_EQ(a.unmatchedDetections, 0u);
    EXPECT_EQ(a.coasting, hidden ? 1u : 0u) << "frame " << k;
    EXPECT_EQ(a.matched, hidden ? 1u : 2u);
    EXPECT_EQ(a.detectionOfTrack[1], hidden ? -1 : 0);
    EXPECT_EQ(a.trackOfDetection[hidden ? 0 : 1], 0);
    if (k == 31) {  // coasting predicts on at the learned velocity
      EXPECT_LT((tracker.estimate(1, t).position() - line(t, 1).position()).norm(), 0.001);
      EXPECT_GT(tracker.estimator(1).age(t), 0.39);
      EXPECT_FALSE(tracker.lostReason(t));
    }
  }
  const double last = 59.0 / 30.0;
  EXPECT_LT((tracker.estimate(1, last).position() - line(last, 1).position()).norm(), 1e-4);
  // A part no longer seen: lost after maxAge, with a reason.
  for (std::int64_t k = 60; k < 80; ++k) {
    const double t = static_cast<double>(k) / 30.0;
    tracker.update(frameOf(k, {line(t, 0)}, {0}, {0}).view);
  }
  const double t = 79.0 / 30.0;
  EXPECT_FALSE(tracker.lost(0, t));
  EXPECT_TRUE(tracker.lost(1, t));
  const auto why = tracker.lostReason(t);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("part track 1 (shape class 0) lost: no detection for"), std::string::npos)
      << *why;
  // A lost track takes no detection any more, even its own part's.
  const double back = 80.0 / 30.0;
  const FrameAssociation& a =
      tracker.update(frameOf(80, {line(back, 0), line(back, 1)}, {0, 0}, {0, 1}).view);
  EXPECT_EQ(a.detectionOfTrack[1], -1);
  EXPECT_EQ(a.unmatchedDetections, 1u);
  EXPECT_EQ(a.trackOfDetection[0], 0);
}

// The documented cost of an association: (d / gate)^2 per matched pair, 1/2 per unmatched
// track or detection (one class, tracks at rest at their starts, gateGrowth 0).
double costOf(const std::vector<Pose2>& tracks, const std::vector<Pose2>& dets,
              const std::vector<int>& detectionOfTrack, const PartTrackerOptions& o) {
  double cost = 0.0;
  std::size_t matched = 0;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const int j = detectionOfTrack[i];
    if (j < 0) continue;
    const Pose2& z = dets[static_cast<std::size_t>(j)];
    const double dx = z.x - tracks[i].x, dy = z.y - tracks[i].y;
    const double dh = o.headingLength * wrapAngle(z.yaw - tracks[i].yaw);
    const double d2 = dx * dx + dy * dy + dh * dh;
    if (d2 > o.gate * o.gate) return std::numeric_limits<double>::infinity();
    cost += d2 / (o.gate * o.gate);
    ++matched;
  }
  return cost + 0.5 * static_cast<double>(tracks.size() + dets.size() - 2 * matched);
}

// The least cost over every assignment (each track: a free detection or none).
double bestCost(const std::vector<Pose2>& tracks, const std::vector<Pose2>& dets,
                const PartTrackerOptions& o, std::vector<int>& choice, std::size_t i,
                std::vector<char>& taken) {
  if (i == tracks.size()) return costOf(tracks, dets, choice, o);
  choice[i] = -1;
  double best = bestCost(tracks, dets, o, choice, i + 1, taken);
  for (std::size_t j = 0; j < dets.size(); ++j) {
    if (taken[j]) continue;
    taken[j] = 1;
    choice[i] = static_cast<int>(j);
    best = std::min(best, bestCost(tracks, dets, o, choice, i + 1, taken));
    taken[j] = 0;
  }
  choice[i] = -1;
  return best;
}

TEST(PartTracker, TheAssignmentIsOptimalAndIndependentOfTheReportOrder) {
  PartTrackerOptions o;
  o.gateGrowth = 0.0;
  Rng rng(5);
  int instances = 0, partial = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t nt = 1 + rng.below(6), nd = rng.below(7);
    std::vector<TrackedPart> parts(nt);
    std::vector<Pose2> tracks(nt), dets(nd);
    for (std::size_t i = 0; i < nt; ++i) {
      tracks[i] = Pose2(rng.uniform(0.0, 0.05), rng.uniform(0.0, 0.05), rng.uniform(-0.1, 0.1));
      parts[i].start = tracks[i];
    }
    for (Pose2& z : dets)
      z = Pose2(rng.uniform(0.0, 0.05), rng.uniform(0.0, 0.05), rng.uniform(-0.1, 0.1));
    PartTracker tracker(o, std::max(nt, std::size_t{6}));
    tracker.start(parts, 0.0);
    std::vector<int> truePart(nd);
    std::iota(truePart.begin(), truePart.end(), 0);
    const Frame f = frameOf(0, dets, std::vector<int>(nd, 0), truePart);
    const FrameAssociation got = tracker.update(f.view);
    std::vector<int> choice(nt, -1);
    std::vector<char> taken(nd, 0);
    const double best = bestCost(tracks, dets, o, choice, 0, taken);
    EXPECT_NEAR(costOf(tracks, dets, got.detectionOfTrack, o), best, 1e-12) << "trial " << trial;
    for (std::size_t j = 0; j < nd; ++j) {
      const int i = got.trackOfDetection[j];
      if (i >= 0) {
        EXPECT_EQ(got.detectionOfTrack[static_cast<std::size_t>(i)], static_cast<int>(j));
      }
    }
    partial += got.matched < std::min(nt, nd) ? 1 : 0;
    // The same detections reversed: the same part for every track, the same estimates.
    std::vector<Pose2> reversed(dets.rbegin(), dets.rend());
    std::vector<int> reversedPart(truePart.rbegin(), truePart.rend());
    PartTracker again(o, std::max(nt, std::size_t{6}));
    again.start(parts, 0.0);
    const Frame g = frameOf(0, reversed, std::vector<int>(nd, 0), reversedPart);
    const FrameAssociation& other = again.update(g.view);
    for (std::size_t i = 0; i < nt; ++i) {
      const int a = got.detectionOfTrack[i], b = other.detectionOfTrack[i];
      ASSERT_EQ(a < 0, b < 0);
      if (a < 0) continue;
      EXPECT_EQ(f.detections[static_cast<std::size_t>(a)].truePart,
                g.detections[static_cast<std::size_t>(b)].truePart);
      EXPECT_EQ(tracker.estimator(i).state(), again.estimator(i).state());
    }
    ++instances;
  }
  EXPECT_EQ(instances, 300);
  EXPECT_GT(partial, 20);  // the gate left pairs unmatched in many instances
}

TEST(PartTracker, TiesAreBrokenByTheCanonicalOrderNotTheReportOrder) {
  // One track halfway between two detections: taking either costs the same. The one with the
  // smaller x wins, whichever the camera reported first.
  for (bool reversed : {false, true}) {
    PartTracker tracker(PartTrackerOptions{}, 1, 2);
    tracker.start({{0, 1, Pose2(0.25, 0.125, 0.0)}}, 0.0);
    const Pose2 left(0.25 - 0.0078125, 0.125, 0.0), right(0.25 + 0.0078125, 0.125, 0.0);  // exact
    const Frame f = reversed ? frameOf(0, {left, right}, {0, 0}, {7, 8})
                             : frameOf(0, {right, left}, {0, 0}, {8, 7});
    const FrameAssociation& a = tracker.update(f.view);
    ASSERT_GE(a.detectionOfTrack[0], 0);
    EXPECT_EQ(f.detections[static_cast<std::size_t>(a.detectionOfTrack[0])].truePart, 7);
    EXPECT_EQ(a.unmatchedDetections, 1u);
  }
}

TEST(PartTracker, HeadingsAreComparedUpToTheSymmetry) {
  // A square (4-fold) seen a quarter turn off matches and keeps its continuous heading; a
  // 1-fold part seen a quarter turn off is 0.09 m away at the default heading length: no match.
  const Pose2 at(0.1, 0.1, 0.3);
  PartTracker tracker(PartTrackerOptions{}, {{2, 4, at}, {5, 1, at}}, 0.0);
  const Frame f = frameOf(1,
                          {Pose2(0.1, 0.1, wrapAngle(0.3 + 0.5 * kPi + 0.004)),
                           Pose2(0.1, 0.1, wrapAngle(0.3 + 0.5 * kPi))},
                          {2, 5}, {0, 1});
  const FrameAssociation& a = tracker.update(f.view);
  EXPECT_EQ(a.detectionOfTrack[0], 0);
  EXPECT_EQ(a.detectionOfTrack[1], -1);
  EXPECT_EQ(a.unmatchedDetections, 1u);
  EXPECT_NEAR(tracker.estimate(0, f.view.captureTime).yaw, 0.302, 0.002);
}

TEST(PartTracker, MultiPartCameraLoopIsSeeded) {
  Crossing c;
  const MultiPartCameraLoopOptions o = lossyLoop(AssociationReference::kPredicted);
  std::vector<TrackedPart> parts = {{0, 1, c.truth(0.0, 0)}, {0, 1, c.truth(0.0, 1)}};
  MultiPartCameraLoop a(o, parts, kTick, 0.0, 3), b(o, parts, kTick, 0.0, 3),
      d(o, parts, kTick, 0.0, 4);
  std::vector<Pose2> truths(2);
  std::vector<std::optional<Pose2>> pa, pb, pd;
  for (long k = 0; k <= 400; ++k) {
    const double t = static_cast<double>(k) * kTick;
    truths[0] = c.truth(t, 0);
    truths[1] = c.truth(t, 1);
    pa = a.step(t, truths);
    pb = b.step(t, truths);
    pd = d.step(t, truths);
  }
  ASSERT_TRUE(pa[0] && pa[1] && pb[0] && pd[0]);
  EXPECT_EQ(pa[0]->x, pb[0]->x);
  EXPECT_EQ(pa[1]->yaw, pb[1]->yaw);
  EXPECT_NE(pa[0]->x, pd[0]->x);
  EXPECT_EQ(a.camera().framesCaptured(), 31);  // 1 s at 30 Hz
}

TEST(PartTracker, NoAllocationPerFrame) {
  // Eight parts of three shapes on a 16 x 16 array's worth of floor, moving in circles.
  std::vector<TrackedPart> parts;
  auto truth = [](double t, std::size_t i) {
    const double s = static_cast<double>(i), w = 0.3 + 0.05 * s;
    return Pose2(0.1 * s + 0.02 * std::cos(w * t), 0.05 * s + 0.02 * std::sin(w * t),
                 wrapAngle(0.2 * s + w * t));
  };
  for (std::size_t i = 0; i < 8; ++i)
    parts.push_back({static_cast<int>(i % 3), static_cast<int>(1 + i % 4), truth(0.0, i)});
  MultiPartCameraLoopOptions o;
  o.camera.dropoutProbability = 0.2;
  o.hold = HoldPolicy::kPredict;
  MultiPartCameraLoop loop(o, parts, kTick, 0.0, 11);
  std::vector<Pose2> truths(parts.size());
  auto run = [&](long from, long to) {
    for (long k = from; k < to; ++k) {
      const double t = static_cast<double>(k) * kTick;
      for (std::size_t i = 0; i < parts.size(); ++i)
        truths[i] = truth(t, i);
      loop.step(t, truths);
    }
  };
  run(0, 10);
  const long news = deltaarray::test::allocationsDuring([&] { run(10, 1000); });
  EXPECT_EQ(news, 0);
  EXPECT_EQ(loop.identitySwaps(), 0);
  EXPECT_FALSE(loop.lostReason(999 * kTick));
  EXPECT_GT(loop.camera().framesDelivered(), 70);
  // Restarting a tracker within its capacity does not allocate either.
  PartTracker tracker(PartTrackerOptions{}, 8);
  const long restart = deltaarray::test::allocationsDuring([&] { tracker.start(parts, 1.0); });
  EXPECT_EQ(restart, 0);
}

TEST(PartTracker, CountIdentitySwaps) {
  const Frame f = frameOf(3, {Pose2(), Pose2(0.01, 0.0, 0.0)}, {0, 0}, {1, 0});
  FrameAssociation a;
  a.frame = 3;
  a.trackOfDetection = {0, 1};
  a.detectionOfTrack = {0, 1};  // track 0 took part 1's detection, track 1 part 0's
  EXPECT_EQ(countIdentitySwaps(a, f.view), 2u);
  a.detectionOfTrack = {1, -1};
  a.trackOfDetection = {-1, 0};
  EXPECT_EQ(countIdentitySwaps(a, f.view), 0u);
  a.frame = 4;
  expectInvalid([&] { countIdentitySwaps(a, f.view); },
                "countIdentitySwaps: expected the association of frame 3 (2 detections), got one "
                "of frame 4 (2 detections)");
}

TEST(PartTracker, BadInput) {
  PartTrackerOptions bad;
  bad.gate = 0.0;
  expectInvalid([&] { PartTracker t(bad, 2); },
                "PartTrackerOptions: gate (m) must be finite and > 0");
  bad = PartTrackerOptions{};
  bad.headingLength = kNaN;
  expectInvalid([&] { bad.validate(); },
                "PartTrackerOptions: headingLength (m/rad) must be finite");
  bad = PartTrackerOptions{};
  bad.gateGrowth = -1.0;
  expectInvalid([&] { bad.validate(); },
                "PartTrackerOptions: gateGrowth (m/s) must be finite and >= 0");
  expectInvalid([] { PartTracker t(PartTrackerOptions{}, 0); },
                "PartTracker: capacity must be >= 1 (parts), got 0");

  PartTracker tracker(PartTrackerOptions{}, 2);
  const Frame one = frameOf(0, {Pose2()}, {0}, {0});
  expectInvalid([&] { tracker.update(one.view); },
                "PartTracker::update: no tracks (call start() first)");
  const std::vector<TrackedPart> three(3);
  expectInvalid([&] { tracker.start(three, 0.0); },
                "PartTracker::start: expected 1 to 2 parts (the tracker's capacity), got 3");
  expectInvalid([&] { tracker.start(std::vector<TrackedPart>{}, 0.0); },
                "PartTracker::start: expected 1 to 2 parts (the tracker's capacity), got 0");
  expectInvalid(
      [&] {
        tracker.start({{-1, 1, Pose2()}}, 0.0);
      },
      "PartTracker::start: shape class of part 0 must be >= 0, got -1");
  expectInvalid(
      [&] {
        tracker.start({{0, 1, Pose2()}, {0, -4, Pose2()}}, 0.0);
      },
      "PartTracker::start: symmetry of part 1 must be >= 0 (0: continuous), got -4");
  expectInvalid(
      [&] {
        tracker.start({{0, 1, Pose2(kNaN, 0.0, 0.0)}}, 0.0);
      },
      "PartTracker::start: start pose must be finite");
  expectInvalid(
      [&] {
        tracker.start({{0, 1, Pose2()}}, kNaN);
      },
      "PartTracker::start: startTime (s) must be finite");

  tracker.start({{0, 1, Pose2()}, {1, 1, Pose2(0.05, 0.0, 0.0)}}, 0.0);
  const Frame many = frameOf(1, {Pose2(), Pose2(), Pose2()}, {0, 0, 1}, {0, 0, 1});
  expectInvalid(
      [&] { tracker.update(many.view); },
      "PartTracker::update: expected at most 2 detections per frame (the detection capacity), "
      "got 3");
  const Frame nan = frameOf(1, {Pose2(0.0, kNaN, 0.0)}, {0}, {0});
  expectInvalid([&] { tracker.update(nan.view); },
                "PartTracker::update: detected pose must be finite");
  const Frame unknown = frameOf(1, {Pose2()}, {7}, {0});
  expectInvalid([&] { tracker.update(unknown.view); },
                "PartTracker::update: expected a shape class of the tracked parts, got 7 (no track "
                "has it)");
  Frame late = frameOf(1, {Pose2()}, {0}, {0});
  late.view.arrivalTime = late.view.captureTime - 0.01;
  expectInvalid([&] { tracker.update(late.view); },
                "PartTracker::update: a frame arrives after its capture");
  Frame noStorage = frameOf(1, {Pose2()}, {0}, {0});
  noStorage.view.detections = nullptr;
  expectInvalid([&] { tracker.update(noStorage.view); },
                "a frame of 1 detections without their storage");
  tracker.update(frameOf(5, {Pose2()}, {0}, {0}).view);
  expectInvalid(
      [&] { tracker.update(frameOf(4, {Pose2()}, {0}, {0}).view); },
      "PartTracker::update: frames must come in capture order, got captureTime 0.133333 s "
      "after 0.166667 s");
  expectInvalid([&] { tracker.estimator(2); },
                "PartTracker::estimator: track index must be in [0, 2), got 2");
  expectInvalid([&] { tracker.lostReason(kNaN); },
                "PartTracker::lostReason: time t (s) must be finite");
  // The failed updates changed nothing: track 1 has had no detection.
  EXPECT_EQ(tracker.estimator(1).updates(), 0);
  EXPECT_EQ(tracker.estimator(0).updates(), 1);

  MultiPartCameraLoopOptions slow;
  slow.camera.rate = 10.0;
  expectInvalid(
      [&] {
        MultiPartCameraLoop l(slow, {{0, 1, Pose2()}}, 0.05, 0.0, 1);
      },
      "state a hold policy");
  MultiPartCameraLoopOptions o;
  o.hold = HoldPolicy::kHoldLast;
  MultiPartCameraLoop loop(o, {{0, 1, Pose2()}, {0, 1, Pose2(0.05, 0.0, 0.0)}}, 0.01, 0.0, 1);
  expectInvalid([&] { loop.step(0.0, {Pose2()}); },
                "MultiPartCamera::observe: expected one true pose per part, 2, got 1");
  expectInvalid(
      [&] {
        loop.step(0.0, {Pose2(), Pose2(kNaN, 0.0, 0.0)});
      },
      "MultiPartCamera::observe: true pose must be finite");
}

}  // namespace part_tracker_test
