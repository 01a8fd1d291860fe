// Reporting pose tasks and path tracking: summary entries in spacings and degrees, and the
// footprints along a rollout.
#include <deltaarray/core/core.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace pose_report_test {

namespace da = deltaarray;

// `"key": v` as summary.json writes it (Json's number format, without dump()'s newline).
std::string number(const char* key, double v) {
  const std::string text = da::io::Json(v).dump();
  return "\"" + std::string(key) + "\": " + text.substr(0, text.size() - 1);
}

}  // namespace pose_report_test

namespace da = deltaarray;
namespace prt = pose_report_test;
using da::Pose2;

TEST(PoseEvaluationJson, ErrorsInSpacingsAndDegreesSuccessAndFailuresByStatus) {
  da::PoseEvaluation e;
  e.tasks = 4;
  e.position = da::summarize({0.001, 0.003, std::nan("")}, 1);
  e.heading = da::summarize({0.01, 0.03, std::nan("")}, 1);
  e.timeToGoal = da::summarize({4.0, std::nan(""), std::nan("")}, 3);
  e.succeeded = 2;
  e.statuses = {{"ok", 3}, {"tipped", 1}};
  e.lastCycleMeanPosition = da::summarize({0.002, 0.004}, 2);
  e.lastCycleMaxPosition = da::summarize({0.004, 0.008}, 2);
  e.lastCycleMaxHeading = da::summarize({0.01, 0.02}, 2);
  const std::string s = da::report::poseEvaluationJson(e, 0.04).dump();
  // Over the last gait cycle (issue 25), beside the final errors.
  EXPECT_NE(s.find(prt::number("last_cycle_mean_error_spacings_mean", 0.003 / 0.04)),
            std::string::npos)
      << s;
  EXPECT_NE(s.find(prt::number("last_cycle_max_error_spacings_max", 0.008 / 0.04)),
            std::string::npos)
      << s;
  EXPECT_NE(s.find(prt::number("last_cycle_max_heading_deg_mean", 0.015 * 180 / da::kPi)),
            std::string::npos)
      << s;
  EXPECT_NE(s.find(prt::number("position_error_spacings_mean", 0.002 / 0.04)), std::string::npos)
      << s;
  EXPECT_NE(s.find(prt::number("yaw_error_deg_mean", 0.02 * 180 / da::kPi)), std::string::npos)
      << s;
  EXPECT_NE(s.find("\"time_to_goal_s_mean\": 4"), std::string::npos) << s;
  EXPECT_NE(s.find("\"time_to_goal_s_std\": null"), std::string::npos) << s;  // one value
  EXPECT_NE(s.find("\"reached\": 1"), std::string::npos) << s;
  EXPECT_NE(s.find("\"success_rate\": 0.5"), std::string::npos) << s;
  EXPECT_NE(s.find("\"failed\": 1"), std::string::npos) << s;
  EXPECT_NE(s.find("\"tipped\": 1"), std::string::npos) << s;
  da::test::expectInvalid([&] { da::report::poseEvaluationJson(e, -1.0); }, "spacing (m)");

  da::TrackingErrors t;
  t.rmsCrossTrack = 0.0005;
  t.rmsHeading = 0.5 * da::kPi / 180;
  const std::string j = da::report::trackingJson(t).dump();
  EXPECT_NE(j.find(prt::number("rms_cross_track_mm", 0.5)), std::string::npos) << j;
  EXPECT_NE(j.find(prt::number("rms_yaw_error_deg", 0.5)), std::string::npos) << j;
}

TEST(DrawPoseRollouts, GoalDashedStartFilledAndAnOutlineEverySecond) {
  const da::HexGrid<4, 4> grid;
  const da::ObjectSpec object = da::ObjectSpec::cuboid(0.05, 0.05, 0.01, 0.1);
  da::TranslationOutcome o;
  o.ran = true;
  for (int k = 0; k <= 50; ++k) {  // 2.5 s: outlines at 0 (start), 1 and 2 s
    o.path.push_back(da::Vec2(0.05 + 0.001 * k, 0.06));
    o.headings.push_back(0.01 * k);
    o.times.push_back(0.05 * k);
  }
  da::TranslationOutcome notKept;
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 300.0);
  da::report::drawPoseRollouts(svg, object, {Pose2(0.1, 0.06, 0.5), Pose2(0.05, 0.05, 0.0)},
                               {o, notKept});
  const std::string s = svg.str();
  // Outlines: goal, start, 1 s, 2 s, the second goal; and one path.
  EXPECT_EQ(da::test::countOf(s, "<polygon"), 5u) << s;
  EXPECT_EQ(da::test::countOf(s, "<polyline"), 1u);
  EXPECT_EQ(da::test::countOf(s, "stroke-dasharray=\"5,3\""), 2u);
  da::test::expectInvalid([&] { da::report::drawPoseRollouts(svg, object, {}, {o}); },
                          "drawPoseRollouts: expected one goal per outcome, got 0 goals");
  // The pose overload draws what the sample overload draws.
  da::ObjectSample sample;
  sample.position << 0.07, 0.06, 0.01;
  sample.orientation = Eigen::AngleAxisd(0.4, da::Vec3::UnitZ());
  da::io::SvgCanvas a = da::io::arrayCanvas(grid, 300.0), b = da::io::arrayCanvas(grid, 300.0);
  da::io::drawFootprint(a, object, sample, "none", "#123");
  da::io::drawFootprint(b, object, Pose2(0.07, 0.06, 0.4), "none", "#123");
  EXPECT_EQ(a.str(), b.str());
}

TEST(SavePoseFigure, ShadesTheFaultyCellsByKind) {
  const da::HexGrid<4, 4> grid;
  const da::ObjectSpec object = da::ObjectSpec::cuboid(0.05, 0.05, 0.01, 0.1);
  const std::string file = ::testing::TempDir() + "pose_figure_faults.svg";
  const da::FaultSet faults =
      da::FaultSet(grid.kSize).setDead(1).setDead(2).setStuck(5, da::Vec3(0, 0, 0.012));
  da::report::savePoseFigure(file, grid, object, {Pose2(0.1, 0.06, 0.5)},
                             {da::TranslationOutcome{}}, "caption", 1.0, faults);
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string s = buffer.str();
  EXPECT_EQ(da::test::countOf(s, "fill=\"#9e9e9e\""), 2u);  // dead
  EXPECT_EQ(da::test::countOf(s, "fill=\"#e57373\""), 1u);  // stuck
  EXPECT_EQ(da::test::countOf(s, "fill=\"#ffd54f\""), 0u);  // no weak one
  EXPECT_EQ(da::test::countOf(s, "fill=\"#f4f4f4\""), 13u);
  da::test::expectInvalid(
      [&] { da::report::savePoseFigure(file, grid, object, {}, {}, "c", 1.0, da::FaultSet(3)); },
      "savePoseFigure: expected a fault set of 0 or 16 deltas, got 3");
}

TEST(HardestCells, KeepsTheLowestSuccessCellsWithTheirFirstMissedTasks) {
  // A cell of n tasks, the first `miss` of them missed (their rollouts tipped).
  auto cell = [](int n, int miss, std::vector<da::PoseTask>& tasks,
                 std::vector<da::TranslationOutcome>& out) {
    tasks.assign(std::size_t(n), da::PoseTask{});
    out.assign(std::size_t(n), da::TranslationOutcome{});
    for (int k = 0; k < n; ++k) {
      tasks[std::size_t(k)].goal = Pose2(0.01 * k, 0.0, 0.0);
      da::TranslationOutcome& o = out[std::size_t(k)];
      o.ran = true;
      o.final = da::Vec2(0.01 * k, 0.0);
      o.path = {o.final}, o.headings = {0.0}, o.times = {0.0};
      if (k < miss) o.status = da::RolloutStatus::kTipped;
    }
    return da::evaluatePoses(out, tasks, 4, da::PoseTolerance{0.001, 0.01});
  };
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.05, 0.05, 0.01, 0.1);
  da::report::HardestCells hardest(2, 3);
  std::vector<da::PoseTask> tasks;
  std::vector<da::TranslationOutcome> out;
  for (const auto& [name, miss] : std::vector<std::pair<std::string, int>>{
           {"none", 0}, {"half", 5}, {"most", 8}, {"also half", 5}, {"some", 2}}) {
    const da::PoseEvaluation ev = cell(10, miss, tasks, out);
    hardest.offer(name, plate, da::FaultSet(), ev, tasks, out);
    if (miss > 0) {
      EXPECT_TRUE(out[0].path.empty()) << "a kept outcome is moved out";
    }
  }
  ASSERT_EQ(hardest.size(), 2u);
  EXPECT_EQ(hardest.title(0), "most: 3 of 8 missed tasks");
  EXPECT_EQ(hardest.title(1), "half: 3 of 5 missed tasks");  // the first of two equals
  const std::string prefix = ::testing::TempDir() + "hardest_";
  hardest.save(prefix, da::HexGrid<4, 4>(), "note", 1.0);
  std::ifstream in(prefix + "2.svg");
  std::stringstream svg;
  svg << in.rdbuf();
  EXPECT_NE(svg.str().find("half: 3 of 5 missed tasks (note)"), std::string::npos);
  da::test::expectInvalid([&] { hardest.title(2); }, "HardestCells::title: k");
  da::test::expectInvalid([] { da::report::HardestCells(0, 1); }, "keep must be >= 1, got 0");
  da::test::expectInvalid([] { da::report::HardestCells(1, 0); }, "tasksPerCell must be >= 1");
  const da::PoseEvaluation ev = cell(3, 1, tasks, out);
  out.pop_back();
  da::test::expectInvalid([&] { hardest.offer("bad", plate, da::FaultSet(), ev, tasks, out); },
                          "HardestCells::offer: expected as many tasks as outcomes and "
                          "evaluated tasks, got 3, 2 and 3");
}
