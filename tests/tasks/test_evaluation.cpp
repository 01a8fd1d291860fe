// Batches of translation rollouts, their evaluation and the inverse-model datasets, run
// through the rollout protocol (deltaarray::ArraySimulator) on the kinematic test engine with
// the carrier controller (tests/common): the object moves with the field at its centre, an
// Euler step a tick, so the logic is tested without a physics engine; tests/simbody runs the
// same code on Simbody.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "carrier_controller.hpp"
#include "kinematic_engine.hpp"
#include "test_support.hpp"

namespace da = deltaarray;
using da::Vec2;
using namespace deltaarray::test;

namespace {

using Grid = da::HexGrid<4, 4>;
using AttractorController = CarrierController<Grid, da::RadialAttractor>;
using UniformController = CarrierController<Grid, da::UniformField>;
using FeedbackController = CarrierController<Grid, da::PositionFeedback>;

template <typename Controller>
using Workers = da::RolloutWorkers<Controller, da::ArraySimulator<Controller, KinematicEngine>>;

template <typename Controller>
Workers<Controller> makeWorkers(unsigned threads, const typename Controller::FieldType& field) {
  return Workers<Controller>::withEngineArgs(threads, Controller(Grid{}, field), da::World{});
}

std::vector<da::TranslationJob<da::RadialAttractor>> attractorJobs(
    const std::vector<da::TranslationTask>& tasks) {
  std::vector<da::TranslationJob<da::RadialAttractor>> jobs;
  for (const auto& t : tasks) {
    da::TranslationJob<da::RadialAttractor> j;
    j.start = t.start;
    j.field = da::RadialAttractor(t.goal, 0.5, 0.5);
    jobs.push_back(j);
  }
  return jobs;
}

}  // namespace

TEST(RolloutWorkers, EachWorkerOwnsItsControllerAndEngine) {
  auto w = makeWorkers<AttractorController>(3, da::RadialAttractor(Vec2::Zero(), 1, 1));
  ASSERT_EQ(w.size(), 3u);
  w.controller(1).field() = da::RadialAttractor(Vec2(0.05, 0.05), 1, 1);
  EXPECT_EQ(w.controller(0).field().center(), Vec2::Zero());
  EXPECT_EQ(w.controller(1).field().center(), Vec2(0.05, 0.05));
  EXPECT_NE(&w.controller(0), &w.controller(1));
  EXPECT_NE(&w.engine(0), &w.engine(1));
  expectInvalid([&] { w.controller(3); }, "RolloutWorkers::controller: worker");
  expectInvalid([&] { w.engine(7); }, "RolloutWorkers::engine: worker");
}

TEST(RunTranslations, OutcomesFollowTheFieldsAndDoNotDependOnTheThreadCount) {
  const Grid grid;
  const da::TaskRegion region(grid, 0.01);
  const auto tasks = da::sampleTasks(region, 9, 42, 0.02);
  const auto jobs = attractorJobs(tasks);
  da::TranslationOptions opt;
  opt.keepPath = true;
  auto one = makeWorkers<AttractorController>(1, da::RadialAttractor());
  auto three = makeWorkers<AttractorController>(3, da::RadialAttractor());
  const auto a = da::runTranslations(one, jobs, opt);
  const auto b = da::runTranslations(three, jobs, opt);
  ASSERT_EQ(a.size(), tasks.size());
  std::vector<Vec2> goals;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    goals.push_back(tasks[k].goal);
    EXPECT_TRUE(a[k].ok());
    EXPECT_EQ(a[k].final, b[k].final) << "task " << k;
    ASSERT_EQ(a[k].path.size(), 401u);
    EXPECT_EQ(a[k].path.front(), tasks[k].start);
    EXPECT_EQ(a[k].path.back(), a[k].final);
    // 20 s at 0.5 / s: the distance shrinks by exp(-10) up to the Euler step's (0.975^400).
    const double d0 = (tasks[k].goal - tasks[k].start).norm();
    EXPECT_NEAR((a[k].final - tasks[k].goal).norm(), d0 * std::pow(0.975, 400), 1e-12);
  }
  const auto e = da::evaluateTranslations(a, goals);
  EXPECT_EQ(e.errors.count, 9);
  EXPECT_EQ(e.errors.failed, 0);
  EXPECT_EQ(e.statuses.at("ok"), 9);
  EXPECT_LT(e.errors.max, 1e-5);
}

TEST(RunTranslations, AJobCanKeepItsRecordAlone) {
  const auto tasks = da::sampleTasks(da::TaskRegion(Grid(), 0.02), 3, 11);
  auto jobs = attractorJobs(tasks);
  jobs[1].keepRecord = true;
  auto w = makeWorkers<AttractorController>(2, da::RadialAttractor());
  da::TranslationOptions opt;
  opt.ticks = 30;
  const auto out = da::runTranslations(w, jobs, opt);
  EXPECT_TRUE(out[0].trajectory.empty());
  EXPECT_TRUE(out[2].trajectory.empty());
  ASSERT_EQ(out[1].trajectory.size(), 31u);  // the start and every tick
  EXPECT_EQ(Vec2(out[1].trajectory.back().position.head<2>()), out[1].final);
  opt.keepRecord = true;  // the batch's option still keeps every record
  EXPECT_EQ(da::runTranslations(w, jobs, opt)[0].trajectory.size(), 31u);
}

// Ctrl-C (core/interrupt.hpp) during a batch: the rollout running ends after its tick, and
// so does every job left, each an outcome with status stopped saying why. (The rollout asks
// stopWhen before onTick, RolloutRequest: an interrupt requested in tick 1's feedback stops
// its rollout at tick 2.)
TEST(RunTranslations, AnInterruptStopsEveryRolloutAfterItsTick) {
  const ClearInterruptAtExit clear;
  const auto tasks = da::sampleTasks(da::TaskRegion(Grid(), 0.02), 3, 11);
  auto jobs = attractorJobs(tasks);
  jobs[0].feedback = [](const da::ObjectSample&, da::RadialAttractor&) {
    da::requestInterrupt();  // as the SIGINT handler does, after the first tick
  };
  auto w = makeWorkers<AttractorController>(1, da::RadialAttractor());
  da::TranslationOptions opt;
  opt.ticks = 30;
  opt.keepRecord = true;
  const auto out = da::runTranslations(w, jobs, opt);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const da::TranslationOutcome& o = out[k];
    EXPECT_TRUE(o.ran);
    EXPECT_EQ(o.status, da::RolloutStatus::kStopped);
    EXPECT_EQ(o.message, da::kInterrupted);
    // The start and the tick the interrupt came in (job 0: after its first tick's feedback).
    EXPECT_EQ(o.trajectory.size(), k == 0 ? 3u : 2u) << "job " << k;
  }
  da::clearInterrupt();
  jobs[0].feedback = nullptr;
  for (const da::TranslationOutcome& o : da::runTranslations(w, jobs, opt)) {
    EXPECT_NE(o.status, da::RolloutStatus::kStopped);
    EXPECT_GT(o.trajectory.size(), 2u);
  }
}

TEST(RunTranslations, FeedbackClosesTheLoopEveryTick) {
  // A closed-loop controller is an ordinary controller whose field is the feedback law.
  const Vec2 start(0.03, 0.03), goal(0.09, 0.06);
  auto w = makeWorkers<FeedbackController>(2, da::PositionFeedback(goal, 2.0, 0.02));
  int calls = 0;
  std::vector<da::TranslationJob<da::PositionFeedback>> jobs(2);
  for (auto& j : jobs) {
    j.start = start;
    j.field = da::PositionFeedback(goal, 2.0, 0.02);
  }
  jobs[1].field->measure(start);
  jobs[1].feedback = [&](const da::ObjectSample& s, da::PositionFeedback& f) {
    ++calls;
    f.measure(s.position.head<2>());
  };
  da::TranslationOptions opt;
  opt.ticks = 200;
  const auto out = da::runTranslations(w, jobs, opt);
  EXPECT_EQ(out[0].final, start);  // never measured: a zero command, nothing moves
  EXPECT_EQ(calls, 200 - 1);       // not after the last tick: nothing follows it
  EXPECT_LT((out[1].final - goal).norm(), 1e-6);
}

TEST(EvaluateTranslations, FailedAndSkippedRolloutsAreCountedApartNeverAveraged) {
  const Grid grid;
  auto w = makeWorkers<UniformController>(2, da::UniformField(Vec2::Zero()));
  std::vector<da::TranslationJob<da::UniformField>> jobs(3);
  for (auto& j : jobs)
    j.start = Vec2(0.05, 0.05);
  jobs[0].field = da::UniformField(Vec2(0.001, 0.0));  // ends 20 mm further in x
  jobs[1].field = da::UniformField(Vec2(-1.0, 0.0));   // leaves the array
  jobs[2].skipReason = "wall_under_start";
  const auto out = da::runTranslations(w, jobs);
  EXPECT_TRUE(out[0].ok());
  EXPECT_FALSE(out[1].ok());
  EXPECT_EQ(out[1].statusName(), "left_array");
  EXPECT_FALSE(out[2].ran);
  EXPECT_EQ(out[2].statusName(), "wall_under_start");
  EXPECT_EQ(w.engine(0).engine().resets() + w.engine(1).engine().resets(), 2);
  const std::vector<Vec2> goals(3, Vec2(0.05, 0.05));
  const auto e = da::evaluateTranslations(out, goals);
  EXPECT_EQ(e.errors.count, 1);
  EXPECT_EQ(e.errors.failed, 2);
  EXPECT_NEAR(e.errors.mean, 0.02, 1e-12);
  EXPECT_TRUE(std::isnan(e.perTask[1]) && std::isnan(e.perTask[2]));
  EXPECT_EQ(e.statuses.at("left_array"), 1);
  EXPECT_EQ(e.statuses.at("wall_under_start"), 1);

  expectInvalid([&] { da::evaluateTranslations(out, std::vector<Vec2>(2)); },
                "evaluateTranslations: expected one goal per outcome, got 2 goals for 3");
  expectInvalid([&] { da::evaluateTranslations(out, std::vector<Vec2>(3, Vec2(kNaN, 0))); },
                "evaluateTranslations: goal");
  da::TranslationOptions bad;
  bad.ticks = 0;
  expectInvalid([&] { da::runTranslations(w, jobs, bad); }, "runTranslations: ticks must be >= 1");
  // A job with neither field nor skip reason is an outcome with its error, the others kept.
  jobs[2].skipReason.clear();
  const auto withError = da::runTranslations(w, jobs);
  EXPECT_TRUE(withError[0].ok());
  EXPECT_TRUE(withError[2].failed());
  EXPECT_NE(withError[2].error.find("runTranslations: job 2 of 3 threw: runTranslation: the job "
                                    "has neither a field nor a skip reason"),
            std::string::npos)
      << withError[2].error;
}

TEST(RunTranslations, AJobThatThrowsIsAnOutcomeNamingItAndTheOthersAreKept) {
  const auto tasks = da::sampleTasks(da::TaskRegion(Grid(), 0.01), 5, 7, 0.02);
  auto jobs = attractorJobs(tasks);
  auto w = makeWorkers<AttractorController>(2, da::RadialAttractor());
  const auto reference = da::runTranslations(w, jobs);
  jobs[3].feedback = [](const da::ObjectSample& s, da::RadialAttractor&) {
    if (s.t > 0.5) throw std::runtime_error("feedback lost the object");
  };
  const auto out = da::runTranslations(w, jobs);
  ASSERT_EQ(out.size(), 5u);
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (k == 3) continue;
    EXPECT_TRUE(out[k].ok()) << "job " << k;
    EXPECT_EQ(out[k].final, reference[k].final) << "job " << k;
  }
  EXPECT_TRUE(out[3].failed());
  EXPECT_FALSE(out[3].ok() || out[3].ran);
  EXPECT_EQ(out[3].error, "runTranslations: job 3 of 5 threw: feedback lost the object");
  EXPECT_EQ(out[3].statusName(), "error");
  // Counted apart, never averaged.
  const auto e = da::evaluateTranslations(out, tasks);
  EXPECT_EQ(e.errors.count, 4);
  EXPECT_EQ(e.errors.failed, 1);
  EXPECT_TRUE(std::isnan(e.perTask[3]));
  EXPECT_EQ(e.statuses.at("error"), 1);
  EXPECT_EQ(da::countStatuses(out, false), (std::map<std::string, int>{{"ok", 4}, {"error", 1}}));
}

TEST(RolloutWorkers, RefusesMoreThreadsThanTheCap) {
  for (unsigned threads : {da::kMaxThreadCount + 1, 1u << 31})
    expectInvalid([&] { makeWorkers<AttractorController>(threads, da::RadialAttractor()); },
                  "RolloutWorkers: threads must be at most kMaxThreadCount (1024; 0: all "
                  "cores), got " +
                      std::to_string(threads));
}

TEST(InverseDataset, PairsFinalPositionsWithCommandsAndLeavesFailuresOut) {
  std::vector<da::TranslationOutcome> out(4);
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].ran = true;
    out[k].final = Vec2(0.01 * double(k), 0.02);
  }
  out[2].status = da::RolloutStatus::kTipped;
  const auto d = da::makeInverseDataset(out, [](int k) {
    Eigen::VectorXd t(3);
    t << k, 2 * k, 3 * k;
    return t;
  });
  ASSERT_EQ(d.size(), 3);
  EXPECT_EQ(d.failed, 1);
  EXPECT_EQ(d.used, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(Vec2(d.inputs.col(2)), out[3].final);
  EXPECT_EQ(d.targets(2, 2), 9.0);

  expectInvalid(
      [&] {
        da::makeInverseDataset(out, [](int k) {
          Eigen::VectorXd t = Eigen::VectorXd::Zero(2);
          t[1] = k == 3 ? kInf : 0.0;
          return t;
        });
      },
      "makeInverseDataset: dataset column 2 (outcome 3) has non-finite entries");
  expectInvalid(
      [&] {
        da::makeInverseDataset(out, [](int k) { return Eigen::VectorXd::Zero(k == 0 ? 2 : 3); });
      },
      "makeInverseDataset: encode(1) returned 3 values, expected 2");
  std::vector<da::TranslationOutcome> none(2);
  expectInvalid([&] { da::makeInverseDataset(none, [](int) { return Eigen::VectorXd(1); }); },
                "makeInverseDataset: none of the 2 rollouts finished ok");
}

TEST(PositionFeedback, ProportionalToTheErrorCappedAndCheckedInput) {
  const da::PositionFeedback f(Vec2(0.1, 0.1), 3.0, 0.03);
  EXPECT_TRUE(f.commandFor(Vec2(0.1, 0.1)).isZero());
  EXPECT_TRUE(f.commandFor(Vec2(0.098, 0.1)).isApprox(Vec2(0.006, 0.0)));
  const Vec2 far = f.commandFor(Vec2(0.0, 0.0));
  EXPECT_NEAR(far.norm(), 0.03, 1e-15);
  EXPECT_TRUE(far.normalized().isApprox(Vec2(1, 1).normalized()));
  expectInvalid([] { da::PositionFeedback(Vec2(kNaN, 0), 1, 1); }, "PositionFeedback: goal");
  expectInvalid([] { da::PositionFeedback(Vec2::Zero(), 0, 1); }, "PositionFeedback: gain");
  expectInvalid([] { da::PositionFeedback(Vec2::Zero(), 1, -1); }, "PositionFeedback: maxSpeed");
  expectInvalid([&] { (void)f.commandFor(Vec2(0, kNaN)); },
                "PositionFeedback::commandFor: measured position");
}

TEST(PositionFeedback, IsAFieldThatHoldsItsLastMeasurement) {
  static_assert(da::is_velocity_field_v<da::PositionFeedback>);
  da::PositionFeedback f(Vec2(0.1, 0.1), 3.0, 0.03);
  EXPECT_TRUE(f.velocity(5, Vec2(0.3, 0.3)).isZero());  // nothing measured yet
  f.measure(Vec2(0.098, 0.1));
  for (const int i : {0, 7, 15})  // the same command at every delta, wherever it is
    EXPECT_TRUE(f.velocity(i, Vec2(0.01 * i, 0.2)).isApprox(Vec2(0.006, 0.0)));
  EXPECT_TRUE(f.command().isApprox(Vec2(0.006, 0.0)));
  // A lost track is an error and leaves the last command in place.
  expectInvalid([&] { f.measure(Vec2(kNaN, 0.1)); }, "PositionFeedback::commandFor");
  EXPECT_TRUE(f.command().isApprox(Vec2(0.006, 0.0)));
  // A measured pose: its position, whatever its heading.
  f.measure(da::Pose2(0.1, 0.097, 2.5));
  EXPECT_TRUE(f.command().isApprox(Vec2(0.0, 0.009)));
  expectInvalid([&] { f.measure(da::Pose2(kNaN, 0.1, 0.0)); }, "PositionFeedback::commandFor");
  EXPECT_TRUE(f.command().isApprox(Vec2(0.0, 0.009)));
}

TEST(RolloutWorkers, WithEngineArgsBuildsOneEngineOnEachWorkersController) {
  auto w = Workers<UniformController>::withEngineArgs(
      2, UniformController(Grid{}, da::UniformField(Vec2(0.001, 0.0))), da::World{});
  ASSERT_EQ(w.size(), 2u);
  w.controller(1).field() = da::UniformField(Vec2(0.0, 0.001));
  da::RolloutRequest req;
  req.start.position = Vec2(0.05, 0.05);
  req.ticks = 10;
  // Each engine moves the object with its own worker's field.
  EXPECT_GT(w.engine(0).rollout(req).trajectory.back().position.x(), 0.05);
  EXPECT_GT(w.engine(1).rollout(req).trajectory.back().position.y(), 0.05);
}

TEST(TranslationJobs, OneJobPerTaskFromItsStartAndTheFieldOfTheTask) {
  const Grid grid;
  const auto tasks = da::sampleTasks(da::TaskRegion(grid, 0.01), 5, 7, 0.02);
  const auto jobs = da::translationJobs(
      tasks, [](const da::TranslationTask& t) { return da::RadialAttractor(t.goal, 0.5, 0.5); });
  static_assert(
      std::is_same_v<decltype(jobs)::value_type, da::TranslationJob<da::RadialAttractor>>);
  ASSERT_EQ(jobs.size(), tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    EXPECT_EQ(jobs[k].start, tasks[k].start);
    EXPECT_EQ(jobs[k].field->center(), tasks[k].goal);
    EXPECT_FALSE(jobs[k].feedback);
    EXPECT_TRUE(jobs[k].skipReason.empty());
  }
  // The same outcomes as jobs built by hand, evaluated against the tasks' goals.
  auto w = makeWorkers<AttractorController>(2, da::RadialAttractor());
  const auto a = da::runTranslations(w, jobs);
  const auto b = da::runTranslations(w, attractorJobs(tasks));
  std::vector<Vec2> goals;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    EXPECT_EQ(a[k].final, b[k].final);
    goals.push_back(tasks[k].goal);
  }
  EXPECT_EQ(da::evaluateTranslations(a, tasks).perTask, da::evaluateTranslations(a, goals).perTask);
  expectInvalid([&] { da::evaluateTranslations(a, std::vector<da::TranslationTask>(2)); },
                "evaluateTranslations: expected one goal per outcome, got 2 goals for 5");
}

TEST(FeedbackJobs, TheLawMeasuresTheStartAndThenEveryTick) {
  const Grid grid;
  const auto tasks = da::sampleTasks(da::TaskRegion(grid, 0.01), 3, 11, 0.03);
  const auto jobs = da::feedbackJobs(
      tasks, [](const da::TranslationTask& t) { return da::PositionFeedback(t.goal, 2.0, 0.02); });
  ASSERT_EQ(jobs.size(), 3u);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    EXPECT_EQ(jobs[k].start, tasks[k].start);
    // Measured at the start: the first tick already pushes towards the goal.
    EXPECT_TRUE(jobs[k].field->command().isApprox(
        da::PositionFeedback(tasks[k].goal, 2.0, 0.02).commandFor(tasks[k].start)));
    ASSERT_TRUE(jobs[k].feedback);
  }
  auto w = makeWorkers<FeedbackController>(2, da::PositionFeedback(Vec2::Zero(), 2.0, 0.02));
  da::TranslationOptions opt;
  opt.ticks = 300;
  const auto e = da::evaluateTranslations(da::runTranslations(w, jobs, opt), tasks);
  EXPECT_EQ(e.errors.count, 3);
  EXPECT_LT(e.errors.max, 1e-6);
}

TEST(CountStatuses, SkippedJobsUnderTheirReasonUnlessLeftOut) {
  std::vector<da::TranslationOutcome> out(4);
  out[0].ran = out[1].ran = out[2].ran = true;
  out[1].status = da::RolloutStatus::kTipped;
  out[3].skipReason = "no_wall_found";
  const auto all = da::countStatuses(out);
  EXPECT_EQ(all, (std::map<std::string, int>{{"ok", 2}, {"tipped", 1}, {"no_wall_found", 1}}));
  EXPECT_EQ(da::countStatuses(out, false), (std::map<std::string, int>{{"ok", 2}, {"tipped", 1}}));
  // evaluateTranslations counts the same way.
  EXPECT_EQ(da::evaluateTranslations(out, std::vector<Vec2>(4, Vec2::Zero())).statuses, all);
}
