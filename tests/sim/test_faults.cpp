// Faulty deltas (sim/faults.hpp): the fault set, its validation, seeded random fault sets, and
// how FaultedFingertips moves dead, stuck and weak fingertips, engine-agnostic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "deltaarray/sim/sim.hpp"
#include "test_support.hpp"

namespace faults_test {

using namespace deltaarray;

// The one table of fault kinds: every kind but kNone has exactly one entry, in the enum's
// order, whose name is toString's; colours are CSS hex colours and marks are the replay
// page's glyphs (tests/io/test_replay.cpp checks that the page draws each of them).
TEST(Faults, EveryKindHasOneEntryInTheTableThatToStringAndFiguresRead) {
  const FaultKind kinds[] = {FaultKind::kDead, FaultKind::kStuck, FaultKind::kWeak};
  ASSERT_EQ(std::size(kFaultKinds), std::size(kinds));
  for (std::size_t k = 0; k < std::size(kinds); ++k) {
    const FaultKindInfo* info = faultKindInfo(kinds[k]);
    ASSERT_NE(info, nullptr) << toString(kinds[k]);
    EXPECT_EQ(info, &kFaultKinds[k]);
    EXPECT_STREQ(toString(kinds[k]), info->name);
    for (const char* colour : {info->colour, info->fill}) {
      const std::string c(colour);
      EXPECT_EQ(c.size(), 7u) << c;
      EXPECT_EQ(c[0], '#') << c;
      EXPECT_EQ(c.find_first_not_of("0123456789abcdef", 1), std::string::npos) << c;
    }
    const std::set<std::string> marks{"cross", "square", "dashed_ring"};
    EXPECT_EQ(marks.count(info->mark), 1u) << info->mark;
  }
  EXPECT_EQ(faultKindInfo(FaultKind::kNone), nullptr);
  EXPECT_STREQ(toString(FaultKind::kNone), "none");
}

TEST(Faults, NamedConstructorsBuildTheFaultTheySay) {
  const DeltaFault dead = DeltaFault::dead(0.012);
  EXPECT_EQ(dead.kind, FaultKind::kDead);
  EXPECT_EQ(dead.offset, Vec3(0.0, 0.0, -0.012));
  EXPECT_TRUE(dead.fixed());
  EXPECT_EQ(DeltaFault::dead().offset.z(), -DeltaFault::kDefaultParkDepth);
  const DeltaFault raised = DeltaFault::stuckRaised(0.012);
  EXPECT_EQ(raised.kind, FaultKind::kStuck);
  EXPECT_EQ(raised.offset, Vec3(0.0, 0.0, 0.012));
  EXPECT_EQ(DeltaFault::stuck(Vec3(0.001, -0.002, 0.003)).offset, Vec3(0.001, -0.002, 0.003));
  const DeltaFault weak = DeltaFault::weak(0.2, 0.5);
  EXPECT_EQ(weak.kind, FaultKind::kWeak);
  EXPECT_FALSE(weak.fixed());
  EXPECT_EQ(weak.tau, 0.2);
  EXPECT_EQ(weak.strokeFactor, 0.5);
  EXPECT_EQ(DeltaFault::weak(0.2, 1.0).strokeFactor, 1.0);  // full stroke, lag only
  EXPECT_EQ(DeltaFault::none().kind, FaultKind::kNone);
  EXPECT_STREQ(toString(FaultKind::kStuck), "stuck");
  EXPECT_STREQ(toString(FaultKind::kWeak), "weak");
}

TEST(Faults, BadFaultsAreRejectedNamingTheFunctionAndTheValue) {
  for (const double bad : {-0.001, test::kNaN, test::kInf})
    test::expectInvalid([&] { DeltaFault::dead(bad); },
                        "DeltaFault::dead: parkDepth (m) must be finite and >= 0");
  EXPECT_EQ(test::thrownMessage([] { DeltaFault::dead(-0.5); }),
            "DeltaFault::dead: parkDepth (m) must be finite and >= 0, got -0.5");
  test::expectInvalid([] { DeltaFault::stuck(Vec3(0.0, test::kNaN, 0.0)); },
                      "DeltaFault::stuck: offset must be finite, got (0, nan, 0) m");
  test::expectInvalid([] { DeltaFault::stuckRaised(test::kInf); },
                      "DeltaFault::stuckRaised: height (m) must be finite");
  for (const double bad : {0.0, -0.1, test::kNaN, test::kInf})
    test::expectInvalid([&] { DeltaFault::weak(bad, 0.5); },
                        "DeltaFault::weak: tau (s) must be finite and > 0");
  for (const double bad : {0.0, -0.5, 1.5, test::kNaN})
    test::expectInvalid([&] { DeltaFault::weak(0.1, bad); },
                        "DeltaFault::weak: strokeFactor must be in (0, 1]");
  EXPECT_EQ(test::thrownMessage([] { DeltaFault::weak(0.1, -0.25); }),
            "DeltaFault::weak: strokeFactor must be in (0, 1], got -0.25");
}

TEST(Faults, SetHoldsOneFaultPerDeltaAndValidatesIndicesAndFaults) {
  FaultSet f(64);
  EXPECT_EQ(f.size(), 64);
  EXPECT_FALSE(f.any());
  f.setDead(3).setStuck(10, Vec3(0.0, 0.0, 0.012)).setWeak(63, 0.1, 0.5);
  EXPECT_EQ(f.count(), 3);
  EXPECT_EQ(f.count(FaultKind::kDead), 1);
  EXPECT_EQ(f.count(FaultKind::kStuck), 1);
  EXPECT_EQ(f.count(FaultKind::kWeak), 1);
  EXPECT_EQ(f.kind(3), FaultKind::kDead);
  EXPECT_TRUE(f.faulty(10));
  EXPECT_FALSE(f.faulty(4));
  EXPECT_EQ(f.faultyDeltas(), (std::vector<int>{3, 10, 63}));
  f.set(3, DeltaFault::none());
  EXPECT_EQ(f.faultyDeltas(), (std::vector<int>{10, 63}));
  f.validate(64, "Here");

  EXPECT_EQ(test::thrownMessage([&] { f.setDead(64); }),
            "FaultSet::setDead: delta index must be in [0, 64), got 64");
  test::expectInvalid([&] { f.setWeak(-1, 0.1, 0.5); },
                      "FaultSet::setWeak: delta index must be in [0, 64), got -1");
  test::expectInvalid([&] { f.setStuck(70, Vec3::Zero()); }, "got 70");
  test::expectInvalid([&] { f.set(64, DeltaFault::dead()); }, "FaultSet::set: delta index");
  test::expectInvalid([&] { f[64]; }, "FaultSet: delta index must be in [0, 64), got 64");
  test::expectInvalid([&] { f.setWeak(5, -0.1, 0.5); }, "tau (s) must be finite and > 0, got -0.1");
  // A fault built field by field is checked when it enters the set.
  DeltaFault bad = DeltaFault::weak(0.1, 0.5);
  bad.strokeFactor = 2.0;
  EXPECT_EQ(test::thrownMessage([&] { f.set(5, bad); }),
            "FaultSet::set: weak fault strokeFactor must be in (0, 1], got 2");
  bad = DeltaFault::stuck(Vec3::Zero());
  bad.offset.x() = test::kInf;
  test::expectInvalid([&] { f.set(5, bad); }, "FaultSet::set: fault offset (m) must be finite");
  EXPECT_FALSE(f.faulty(5));  // nothing changed
  test::expectInvalid([] { FaultSet(-1); }, "FaultSet: number of deltas must be >= 0, got -1");

  // Against the array it is meant for: empty (no faults) or one entry per delta.
  FaultSet().validate(64, "World");
  EXPECT_FALSE(FaultSet().faulty(12));  // an empty set knows no fault on any delta
  EXPECT_EQ(test::thrownMessage([&] { f.validate(16, "World"); }),
            "World: faults must be empty or have one entry per delta (16), got 64 (hint: "
            "FaultSet(n) for the grid's kSize deltas)");
}

TEST(Faults, RandomSetsHaveTheCountsOnDistinctDeltasAndRepeatForASeed) {
  const FaultCounts counts{3, 1, 2};
  RandomFaultOptions o;
  o.weakTauMin = 0.05;
  o.weakTauMax = 0.2;
  o.weakStrokeMin = 0.3;
  o.weakStrokeMax = 0.8;
  std::set<std::vector<int>> draws;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const FaultSet f = randomFaults(64, counts, seed, o);
    ASSERT_EQ(f.size(), 64);
    EXPECT_EQ(f.count(), 6);  // six faults on six distinct deltas
    EXPECT_EQ(f.count(FaultKind::kDead), 3);
    EXPECT_EQ(f.count(FaultKind::kStuck), 1);
    EXPECT_EQ(f.count(FaultKind::kWeak), 2);
    for (int i : f.faultyDeltas()) {
      if (f.kind(i) == FaultKind::kDead) {
        EXPECT_EQ(f[i].offset, Vec3(0, 0, -o.parkDepth));
      }
      if (f.kind(i) == FaultKind::kStuck) {
        EXPECT_EQ(f[i].offset, Vec3(0, 0, o.raisedHeight));
      }
      if (f.kind(i) == FaultKind::kWeak) {
        EXPECT_GE(f[i].tau, 0.05);
        EXPECT_LE(f[i].tau, 0.2);
        EXPECT_GE(f[i].strokeFactor, 0.3);
        EXPECT_LE(f[i].strokeFactor, 0.8);
      }
    }
    // The same seed gives the same set, fault for fault.
    const FaultSet again = randomFaults(64, counts, seed, o);
    for (int i = 0; i < 64; ++i) {
      ASSERT_EQ(again.kind(i), f.kind(i));
      ASSERT_EQ(again[i].tau, f[i].tau);
      ASSERT_EQ(again[i].strokeFactor, f[i].strokeFactor);
    }
    std::vector<int> key = f.faultyDeltas();
    key.push_back(f.faultyDeltas().empty() ? -1 : static_cast<int>(f.kind(key.front())));
    draws.insert(key);
  }
  EXPECT_GE(draws.size(), 18u);  // different seeds, different sets (C(64, 6) of them)

  // Every delta can fail, and with counts equal to the deltas every one does.
  const FaultSet all = randomFaults(5, {2, 1, 2}, 7);
  EXPECT_EQ(all.count(), 5);
  EXPECT_EQ(randomFaults(64, {}, 3).count(), 0);
}

TEST(Faults, RandomSetsStayOnTheCandidatesAndDrawThemUniformly) {
  RandomFaultOptions o;
  o.candidates = {9, 10, 11, 17, 18, 19};
  std::vector<int> hits(64, 0);
  for (std::uint64_t seed = 0; seed < 600; ++seed) {
    const FaultSet f = randomFaults(64, {1, 1, 0}, seed, o);
    for (int i : f.faultyDeltas())
      ++hits[static_cast<std::size_t>(i)];
  }
  for (int i = 0; i < 64; ++i) {
    const bool candidate =
        std::find(o.candidates.begin(), o.candidates.end(), i) != o.candidates.end();
    if (!candidate) {
      EXPECT_EQ(hits[static_cast<std::size_t>(i)], 0) << i;
    } else {
      // 1200 faults over 6 candidates: 200 each expected, binomial sd about 13.
      EXPECT_GT(hits[static_cast<std::size_t>(i)], 150) << i;
      EXPECT_LT(hits[static_cast<std::size_t>(i)], 250) << i;
    }
  }
}

TEST(Faults, RandomSetsRejectImpossibleRequests) {
  EXPECT_EQ(test::thrownMessage([] {
              randomFaults(8, {5, 2, 2}, 1);
            }),
            "randomFaults: 9 faults need as many distinct deltas, but only 8 deltas are given");
  RandomFaultOptions o;
  o.candidates = {1, 2, 3};
  test::expectInvalid(
      [&] {
        randomFaults(64, {2, 2, 0}, 1, o);
      },
      "4 faults need as many distinct deltas, but only 3 candidates are given");
  o.candidates = {1, 64};
  EXPECT_EQ(test::thrownMessage([&] {
              randomFaults(64, {1, 0, 0}, 1, o);
            }),
            "randomFaults: candidate delta index must be in [0, 64), got 64");
  o.candidates = {1, 5, 1};
  test::expectInvalid(
      [&] {
        randomFaults(64, {1, 0, 0}, 1, o);
      },
      "randomFaults: candidates must be distinct, got delta 1 twice");
  test::expectInvalid(
      [] {
        randomFaults(64, {-1, 0, 0}, 1);
      },
      "randomFaults: fault counts must be >= 0, got dead -1");
  test::expectInvalid([] { randomFaults(-2, {}, 1); }, "randomFaults: number of deltas");
  RandomFaultOptions bad;
  bad.weakTauMin = -0.1;
  test::expectInvalid(
      [&] {
        randomFaults(64, {0, 0, 1}, 1, bad);
      },
      "randomFaults: options.weakTauMin (s) must be finite and > 0, got -0.1");
  bad = {};
  bad.weakStrokeMax = 1.5;
  test::expectInvalid(
      [&] {
        randomFaults(64, {0, 0, 1}, 1, bad);
      },
      "0 < options.weakStrokeMin <= weakStrokeMax <= 1, got 0.5 and 1.5");
  bad = {};
  bad.parkDepth = test::kNaN;
  test::expectInvalid([&] { randomFaults(64, {1, 0, 0}, 1, bad); }, "options.parkDepth (m)");
}

// Three deltas at rest points (0.1 k, 0, 0.05): 0 dead, 1 stuck, 2 weak; 3 healthy.
struct Bench {
  FaultSet set =
      FaultSet(4).setDead(0, 0.015).setStuck(1, Vec3(0.001, 0.0, 0.012)).setWeak(2, 0.2, 0.5);
  FaultedFingertips tips{set};
  static Vec3 rest(int i) { return Vec3(0.1 * i, 0.0, 0.05); }
  Bench() { tips.setRest(&Bench::rest); }
  // Commanded setpoints: every delta `offset` from its rest point, moving at `speed`.
  static void command(const Vec3& offset, const Vec3& speed, PointMatrix& P, PointMatrix& V) {
    P.resize(4, 3);
    V.resize(4, 3);
    for (int i = 0; i < 4; ++i) {
      P.row(i) = (rest(i) + offset).transpose();
      V.row(i) = speed.transpose();
    }
  }
};

TEST(Faults, DeadAndStuckTipsStandStillHealthyOnesFollowTheirSetpoints) {
  Bench b;
  EXPECT_TRUE(b.tips.any());
  EXPECT_TRUE(b.tips.anyWeak());
  PointMatrix P, V;
  for (double t : {0.0, 0.3}) {
    const Vec3 offset(0.004 * std::cos(10 * t), 0.0, 0.003), speed(0.01, 0.0, 0.02);
    Bench::command(offset, speed, P, V);
    b.tips.apply(t, P, V);
    EXPECT_EQ(P.row(0), Vec3(0.0, 0.0, 0.035).transpose());
    EXPECT_EQ(V.row(0).norm(), 0.0);
    EXPECT_EQ(P.row(1), Vec3(0.101, 0.0, 0.062).transpose());
    EXPECT_EQ(V.row(1).norm(), 0.0);
    EXPECT_EQ(P.row(3), (Bench::rest(3) + offset).transpose());  // healthy: untouched
    EXPECT_EQ(V.row(3), speed.transpose());
    // Weak, outside a rollout (no lag): on its target, half the stroke.
    EXPECT_NEAR((P.row(2).transpose() - (Bench::rest(2) + 0.5 * offset)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((V.row(2).transpose() - 0.5 * speed).norm(), 0.0, 1e-15);
  }
  EXPECT_FALSE(FaultedFingertips(FaultSet(4)).any());
  EXPECT_FALSE(FaultedFingertips().any());
}

TEST(Faults, AWeakTipFollowsAStepWithItsTimeConstantAndHalfTheStroke) {
  Bench b;
  PointMatrix P, V;
  Bench::command(Vec3::Zero(), Vec3::Zero(), P, V);
  b.tips.start(0.0, P);
  EXPECT_TRUE(b.tips.lagging());
  // A step of 8 mm in x at t = 0, integrated in uneven steps: 63.2 % after tau, 86.5 % after
  // 2 tau, of the reduced stroke (4 mm); the velocity is the lag's rate.
  const double step = 0.008, tau = 0.2, reach = 0.5 * step;
  double t = 0.0;
  for (const double dt : {0.004, 0.026, 0.07, 0.1, 0.013, 0.037, 0.15}) {
    t += dt;
    Bench::command(Vec3(step, 0, 0), Vec3::Zero(), P, V);
    PointMatrix Pc = P;
    b.tips.apply(t, P, V);
    const double x = P(2, 0) - Bench::rest(2).x();
    EXPECT_NEAR(x, reach * (1.0 - std::exp(-t / tau)), 1e-12) << t;
    EXPECT_NEAR(V(2, 0), (reach - x) / tau, 1e-10) << t;
    EXPECT_EQ(V(2, 2), 0.0);
    if (std::abs(t - tau) < 1e-12) {
      EXPECT_NEAR(x / reach, 0.632, 1e-3);
    }
    if (std::abs(t - 2.0 * tau) < 1e-12) {
      EXPECT_NEAR(x / reach, 0.865, 1e-3);
    }
    // advance() commits the state at t without moving the tip there.
    const PointMatrix before = P, vbefore = V;
    b.tips.advance(t, Pc);
    b.tips.apply(t, Pc, V);
    EXPECT_EQ(Pc.row(2), before.row(2));
    EXPECT_EQ(V.row(2), vbefore.row(2));
  }
  EXPECT_NEAR(t, 0.4, 1e-12);
  PointMatrix Q, W;
  Bench::command(Vec3(step, 0, 0), Vec3::Zero(), Q, W);
  b.tips.apply(0.2, Q, W);  // a time before the last advance holds its value
  EXPECT_NEAR(Q(2, 0) - Bench::rest(2).x(), reach * (1.0 - std::exp(-2.0)), 1e-12);
  b.tips.stop();
  EXPECT_FALSE(b.tips.lagging());
  Bench::command(Vec3(step, 0, 0), Vec3::Zero(), Q, W);
  b.tips.apply(0.5, Q, W);
  EXPECT_DOUBLE_EQ(Q(2, 0) - Bench::rest(2).x(), reach);  // no lag outside a rollout
}

TEST(Faults, RestPointsMustBeFinite) {
  FaultedFingertips tips(FaultSet(3).setDead(1));
  test::expectInvalid([&] { tips.setRest([](int) { return Vec3(0.0, test::kNaN, 0.0); }); },
                      "FaultedFingertips::setRest: rest point of delta 1 must be finite");
}

}  // namespace faults_test
