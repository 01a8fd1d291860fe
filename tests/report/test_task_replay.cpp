// report::TaskReplay and saveReplay(): the replay of one job of a batch is that job's own
// rollout (its record kept, nothing else's), with the field it ran after every tick and the
// goal its field steered to; no page for a batch run without a replay or a rollout without a
// tick; a job number outside the batch is a named error.

#include <gtest/gtest.h>

#include <deltaarray/control/control.hpp>
#include <deltaarray/report/task_replay.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "../io/replay_fixture.hpp"

namespace {

namespace da = deltaarray;
using ReplayGrid = da::HexGrid<8, 8>;
using ReplayController =
    da::ArrayController<ReplayGrid, da::TwoPhase, da::Ellipse, da::RadialAttractor>;

std::string readFile(const std::filesystem::path& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

struct TaskReplayTest : ::testing::Test {
  const ReplayGrid grid;
  const da::RadialAttractor attractor{da::Vec2(0.12, 0.1), 2.0, 2.0};
  ReplayController controller{grid, da::TwoPhase{}, da::Ellipse(), attractor};
  const da::ObjectSpec object = da::ObjectSpec::cuboid(0.09, 0.05, 0.01, 0.1);
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("deltaarray_task_replay_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }

  std::vector<da::TranslationJob<da::RadialAttractor>> jobs(int count, int* feedbackCalls) const {
    std::vector<da::TranslationJob<da::RadialAttractor>> out(static_cast<std::size_t>(count));
    for (auto& job : out) {
      job.field = attractor;
      job.feedback = [feedbackCalls](const da::ObjectSample&, da::RadialAttractor&) {
        ++*feedbackCalls;
      };
    }
    return out;
  }
  /// Outcomes of @p count jobs; job @p n ran and kept the synthetic record.
  static std::vector<da::TranslationOutcome> outcomes(int count, int n) {
    std::vector<da::TranslationOutcome> out(static_cast<std::size_t>(count));
    for (auto& o : out)
      o.ran = true;
    const da::test::ReplayCase c = da::test::syntheticReplay(20);
    out[static_cast<std::size_t>(n)].trajectory = c.trajectory;
    out[static_cast<std::size_t>(n)].fingertips = c.fingertips;
    return out;
  }
};

TEST_F(TaskReplayTest, WithoutAReplayNothingChangesAndNoPageIsWritten) {
  int calls = 0;
  auto batch = jobs(3, &calls);
  const da::report::TaskReplay replay(batch, std::nullopt, grid);
  for (const auto& job : batch)
    EXPECT_FALSE(job.keepRecord);
  EXPECT_FALSE(
      replay.save((dir / "none.html").string(), controller, object, outcomes(3, 1), {"x"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "none.html"));
}

TEST_F(TaskReplayTest, JobNKeepsItsRecordAndItsFeedbackStillRuns) {
  int calls = 0;
  auto batch = jobs(3, &calls);
  const da::report::TaskReplay replay(batch, 1u, grid);
  EXPECT_FALSE(batch[0].keepRecord);
  EXPECT_TRUE(batch[1].keepRecord);
  EXPECT_FALSE(batch[2].keepRecord);
  da::RadialAttractor field = attractor;
  batch[1].feedback(da::ObjectSample{}, field);  // the recorder wraps the job's own feedback
  EXPECT_EQ(calls, 1);
  const std::filesystem::path page = dir / "replay.html";
  ASSERT_TRUE(replay.save(page.string(), controller, object, outcomes(3, 1), {"pose"}));
  const std::string html = readFile(page);
  EXPECT_NE(html.find("pose: task 1 (ok)"), std::string::npos);
  // The field's goal is the attractor's centre, a position without a heading.
  const auto goal = da::report::goalOf(attractor);
  ASSERT_TRUE(goal.has_value());
  EXPECT_EQ(goal->first.position(), attractor.center());
  EXPECT_FALSE(goal->second);
}

TEST_F(TaskReplayTest, AJobOutsideTheBatchIsANamedError) {
  int calls = 0;
  auto batch = jobs(3, &calls);
  try {
    const da::report::TaskReplay replay(batch, 3u, grid);
    FAIL() << "no error for job 3 of 3";
  } catch (const da::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "TaskReplay: expected a job number below 3, got 3");
  }
  for (const auto& job : batch)
    EXPECT_FALSE(job.keepRecord);
  // Outcomes of another, shorter batch: job 1 is not among them.
  const da::report::TaskReplay replay(batch, 1u, grid);
  EXPECT_THROW(
      replay.save((dir / "short.html").string(), controller, object, outcomes(1, 0), {"x"}),
      da::invalid_argument);
}

TEST_F(TaskReplayTest, ARolloutWithoutATickHasNoPage) {
  da::TranslationOutcome skipped;  // a skipped job: no record at all
  skipped.skipReason = "wall under the start";
  EXPECT_FALSE(da::report::saveReplay((dir / "skipped.html").string(), controller, object, skipped,
                                      nullptr, {"x"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "skipped.html"));
}

TEST(TaskReplayGoal, TheGoalAFieldSteersTo) {
  const da::Pose2 goal(0.1, 0.12, 0.4);
  const auto pose = da::report::goalOf(da::PoseFeedback(goal, 0.05, 0.07));
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->first.yaw, goal.yaw);
  EXPECT_TRUE(pose->second);
  const auto position = da::report::goalOf(da::PositionFeedback(goal.position(), 2.0, 0.05));
  ASSERT_TRUE(position.has_value());
  EXPECT_EQ(position->first.position(), goal.position());
  EXPECT_FALSE(position->second);
  EXPECT_FALSE(da::report::goalOf(da::UniformField(da::Vec2(0.01, 0.0))).has_value());
}

}  // namespace
