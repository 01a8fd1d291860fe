// Gait episodes (tasks/gait_episode.hpp) through the rollout protocol on the kinematic test
// engine (tests/common): the carrier controller's fingertips move at the field's velocity
// (1 m/s, saturated) and the engine's slip keeps a known fraction of it, so speed, flight and
// the left-array rule have known values.
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "carrier_controller.hpp"
#include "kinematic_engine.hpp"
#include "test_support.hpp"

namespace gait_episode_test {

namespace da = deltaarray;
using da::Vec2;

using Grid = da::HexGrid<8, 8>;
using Controller = da::test::CarrierController<Grid, da::UniformField>;
using Engine = da::test::KinematicEngine;
using Simulator = da::ArraySimulator<Controller, Engine>;
using Workers = da::RolloutWorkers<Controller, Simulator>;

/// The engine's options for an object carried at @p speed by the saturated field (1 m/s).
inline Engine::Options carriedAt(double speed) {
  Engine::Options o;
  o.slip = 1.0 - speed;
  return o;
}

Workers makeWorkers(unsigned threads, const Engine::Options& options = carriedAt(0.01)) {
  return Workers::withEngineArgs(threads, Controller(Grid{}, da::UniformField(Vec2::Zero())),
                                 da::World{}, options);
}

}  // namespace gait_episode_test

namespace da = deltaarray;
namespace ge = gait_episode_test;
using da::Vec2;

TEST(GaitEpisode, MeasuresSpeedAlongTheDirectionAndTheFlightFraction) {
  auto w = ge::makeWorkers(1);
  // The fingertips drop 2 cm at t = 1.0025 s (after the skipped 0.5 s): the object flies,
  // still falling at the sample of t = 1.05 s.
  constexpr double kDrop = 0.02;
  w.controller(0).dropTime = 1.0025;
  w.controller(0).dropDepth = kDrop;
  const double theta = da::kPi / 3;
  const Vec2 u(std::cos(theta), std::sin(theta));
  const da::GaitEpisode e = da::runGaitEpisode(w.controller(0), w.engine(0), theta);
  EXPECT_TRUE(e.measured);
  EXPECT_EQ(e.status, da::RolloutStatus::kOk);
  EXPECT_FALSE(e.refused);
  EXPECT_NEAR(e.speed, 0.01, 1e-12);  // the saturated field: 1 m/s, 1 % kept by the engine
  // The field pushes along theta; the object starts 7 cm behind the array's centre.
  EXPECT_TRUE(w.controller(0).field().velocity().isApprox(u));
  EXPECT_TRUE(da::Vec2(w.engine(0).engine().start().position.head<2>())
                  .isApprox(ge::Grid{}.bounds().center() - 0.07 * u));
  // The episode's rollout once more: the episode reports its metrics, and its flight over
  // the measured 2 s (the fall, sqrt(2 h / g), in whole 5 ms engine steps).
  const da::RolloutResult r = w.engine(0).rollout(da::gaitEpisodeRequest(w.controller(0), theta));
  ASSERT_TRUE(r.metrics.has_value());
  EXPECT_EQ(e.vertical, r.metrics->maxVerticalDeviation);
  EXPECT_GT(e.vertical, 0.4 * kDrop);
  EXPECT_EQ(e.accel, r.metrics->maxAcceleration);
  EXPECT_GT(e.accel, 1.0);  // m/s^2: the fall, between the samples of 1.0 and 1.1 s
  const double fall = std::sqrt(2.0 * kDrop / 9.81);
  EXPECT_GE(r.airborneTime, fall);
  EXPECT_LT(r.airborneTime, fall + 0.005);
  EXPECT_NEAR(e.flight, r.airborneTime / (2.5 - 0.5), 1e-15);
}

TEST(GaitEpisode, LeavingTheArrayIsMeasuredOnlyAfterEnoughSamples) {
  const da::GaitEpisodeOptions o;  // more than 20 samples are measured
  const da::Box2 bounds = ge::Grid{}.bounds();
  const double toEdge = bounds.max().x() - (bounds.center().x() - o.startOffset);
  const double lateSpeed = toEdge / (0.05 * 40);  // leaves at tick 40 or 41: measured
  auto lateWorkers = ge::makeWorkers(1, ge::carriedAt(lateSpeed));
  const da::GaitEpisode late =
      da::runGaitEpisode(lateWorkers.controller(0), lateWorkers.engine(0), 0.0, o);
  EXPECT_EQ(late.status, da::RolloutStatus::kLeftArray);
  EXPECT_TRUE(late.measured);
  EXPECT_NEAR(late.speed, lateSpeed, 1e-9);
  const double earlySpeed = toEdge / (0.05 * 10);  // leaves at tick 10 or 11: not measured
  auto earlyWorkers = ge::makeWorkers(1, ge::carriedAt(earlySpeed));
  const da::GaitEpisode early =
      da::runGaitEpisode(earlyWorkers.controller(0), earlyWorkers.engine(0), 0.0, o);
  EXPECT_EQ(early.status, da::RolloutStatus::kLeftArray);
  EXPECT_FALSE(early.measured);
  EXPECT_EQ(early.speed, 0.0);
  EXPECT_EQ(da::GaitReturn{}(early), -3.0);
}

TEST(GaitEpisode, ARefusedRolloutIsAFailedEpisodeAndBadInputThrows) {
  ge::Engine::Options slow = ge::carriedAt(0.01);
  slow.maxFingertipSpeed = 0.5;  // the saturated field moves the fingertips at 1 m/s
  auto w = ge::makeWorkers(1, slow);
  const da::GaitEpisode e = da::runGaitEpisode(w.controller(0), w.engine(0), 0.0);
  EXPECT_TRUE(e.refused);
  EXPECT_FALSE(e.measured);
  EXPECT_NE(e.message.find("cannot be resolved"), std::string::npos);
  da::test::expectInvalid([&] { da::runGaitEpisode(w.controller(0), w.engine(0), da::test::kNaN); },
                          "runGaitEpisode: direction theta (rad)");
  da::GaitEpisodeOptions bad;
  bad.ticks = 0;
  da::test::expectInvalid([&] { da::runGaitEpisode(w.controller(0), w.engine(0), 0.0, bad); },
                          "runGaitEpisode: ticks must be >= 1, got 0");
  bad = {};
  bad.skipTime = -1;
  da::test::expectInvalid([&] { da::runGaitEpisode(w.controller(0), w.engine(0), 0.0, bad); },
                          "runGaitEpisode: skipTime (s)");
}

// The request an episode runs: the push along theta set on the controller, the start behind
// the centre, the options' ticks and metrics; bad input named after gaitEpisodeRequest.
TEST(GaitEpisode, TheRequestIsTheEpisodes) {
  auto w = ge::makeWorkers(1);
  da::GaitEpisodeOptions o;
  o.ticks = 17;
  o.startOffset = 0.02;
  o.skipTime = 0.25;
  const double theta = da::kPi / 3.0;
  const da::RolloutRequest rq = da::gaitEpisodeRequest(w.controller(0), theta, o);
  const Vec2 u(std::cos(theta), std::sin(theta));
  EXPECT_EQ(rq.ticks, 17);
  EXPECT_LT((rq.start.position - (w.controller(0).grid().bounds().center() - 0.02 * u)).norm(),
            1e-15);
  ASSERT_TRUE(rq.metrics.direction.has_value());
  EXPECT_LT((*rq.metrics.direction - u).norm(), 1e-15);
  EXPECT_EQ(rq.metrics.skipTime, 0.25);
  EXPECT_EQ(rq.metrics.spacing, w.controller(0).grid().spacing());
  EXPECT_LT((w.controller(0).field().velocity(5, Vec2::Zero()) - o.fieldSpeed * u).norm(), 1e-15);
  // runGaitEpisode runs exactly this request: the engine saw its start.
  da::runGaitEpisode(w.controller(0), w.engine(0), theta, o);
  EXPECT_EQ(da::Vec2(w.engine(0).engine().start().position.head<2>()), rq.start.position);
  da::test::expectInvalid([&] { da::gaitEpisodeRequest(w.controller(0), da::test::kInf, o); },
                          "gaitEpisodeRequest: direction theta (rad)");
  o.ticks = 0;
  da::test::expectInvalid([&] { da::gaitEpisodeRequest(w.controller(0), 0.0, o); },
                          "gaitEpisodeRequest: ticks must be >= 1, got 0");
}

TEST(GaitEpisode, BatchesPrepareEachEpisodeAndDoNotDependOnTheThreadCount) {
  auto one = ge::makeWorkers(1);
  auto three = ge::makeWorkers(3);
  // Episode k pushes along k * 60 degrees; prepare() gets a worker's controller first.
  std::atomic<int> calls{0};
  const auto prepare = [&](long k, ge::Controller& c) {
    ++calls;
    EXPECT_TRUE(&c == &one.controller(0) || &c == &three.controller(0) ||
                &c == &three.controller(1) || &c == &three.controller(2));
    return static_cast<double>(k % 6) * da::kPi / 3.0;
  };
  const auto a = da::runGaitEpisodes(one, 7, prepare);
  const auto b = da::runGaitEpisodes(three, 7, prepare);
  EXPECT_EQ(calls.load(), 14);
  ASSERT_EQ(a.size(), 7u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(a[k].measured);
    EXPECT_NEAR(a[k].speed, 0.01, 1e-12);  // along its own direction, whichever it is
    EXPECT_EQ(a[k].speed, b[k].speed) << k;
    EXPECT_EQ(a[k].flight, b[k].flight) << k;
  }
  da::test::expectInvalid([&] { da::runGaitEpisodes(one, -1, prepare); },
                          "runGaitEpisodes: n must be >= 0, got -1");
}

// Ctrl-C during a batch (core/interrupt.hpp): the episode running finishes, no other starts,
// and the batch throws instead of returning episodes that were never run.
TEST(GaitEpisode, ABatchStopsWithinOneEpisodeOfAnInterrupt) {
  const da::test::ClearInterruptAtExit clear;
  auto one = ge::makeWorkers(1);
  int calls = 0;
  const auto prepare = [&](long, ge::Controller&) {
    ++calls;
    da::requestInterrupt();  // as the SIGINT handler does, during the first episode
    return 0.0;
  };
  try {
    da::runGaitEpisodes(one, 5, prepare);
    ADD_FAILURE() << "expected interrupted_error";
  } catch (const da::interrupted_error& e) {
    EXPECT_EQ(std::string(e.what()), "runGaitEpisodes: interrupted (Ctrl-C)");
  }
  EXPECT_EQ(calls, 1);
}

TEST(GaitReturn, IsThePapersReturnAndFailedEpisodesGetTheFailedValue) {
  da::GaitEpisode e;
  e.measured = true;
  e.speed = 0.02;
  e.vertical = 0.001;
  e.accel = 0.4;
  const da::GaitReturn r;
  EXPECT_DOUBLE_EQ(r(e), 100 * 0.02 - 250 * 0.001 - 0.5 * 0.4);
  const da::GaitReturn speedOnly{100.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(speedOnly(e), 2.0);
  da::GaitEpisode failed;
  const Eigen::VectorXd all = r(std::vector<da::GaitEpisode>{e, failed});
  ASSERT_EQ(all.size(), 2);
  EXPECT_EQ(all[0], r(e));
  EXPECT_EQ(all[1], -3.0);
}

TEST(GaitEpisode, MeansCountOnlyMeasuredEpisodes) {
  std::vector<da::GaitEpisode> es(4);
  es[0].measured = es[2].measured = true;
  es[0].speed = 0.01;
  es[2].speed = 0.03;
  es[1].speed = 9.0;  // not measured: left out
  es[2].flight = 0.4;
  const da::GaitEpisodeMeans m = da::meanOfMeasured(es);
  EXPECT_EQ(m.measured, 2);
  EXPECT_DOUBLE_EQ(m.speed, 0.02);
  EXPECT_DOUBLE_EQ(m.flight, 0.2);
  const da::GaitEpisodeMeans none = da::meanOfMeasured(es, 3, 1);
  EXPECT_EQ(none.measured, 0);
  EXPECT_EQ(none.speed, 0.0);
  EXPECT_EQ(da::meanOfMeasured(es, 2, 2).speed, 0.03);
  da::test::expectInvalid([&] { da::meanOfMeasured(es, 3, 2); },
                          "meanOfMeasured: range [3, 5) must lie within the 4 episodes");
}
