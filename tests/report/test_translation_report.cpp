// Reporting translation results: summary entries, dataset tables and the paper's figures.
#include <deltaarray/core/core.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/report/report.hpp>
#include <deltaarray/tasks/tasks.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace translation_report_test {

namespace da = deltaarray;
using da::Vec2;

// Two tasks: the first ran to the end 3 mm from its goal, the second tipped.
struct Batch {
  std::vector<da::TranslationTask> tasks;
  std::vector<da::TranslationOutcome> outcomes;
};

Batch twoTasks() {
  Batch b;
  b.tasks.resize(2);
  b.tasks[0].start = Vec2(0.02, 0.02);
  b.tasks[0].goal = Vec2(0.10, 0.05);
  b.tasks[1].start = Vec2(0.12, 0.03);
  b.tasks[1].goal = Vec2(0.05, 0.08);
  b.outcomes.resize(2);
  for (auto& o : b.outcomes)
    o.ran = true;
  b.outcomes[0].final = Vec2(0.103, 0.05);
  b.outcomes[0].path = {b.tasks[0].start, Vec2(0.06, 0.04), b.outcomes[0].final};
  b.outcomes[1].status = da::RolloutStatus::kTipped;
  b.outcomes[1].final = Vec2(0.09, 0.05);
  b.outcomes[1].path = {b.tasks[1].start, b.outcomes[1].final};
  return b;
}

}  // namespace translation_report_test

namespace da = deltaarray;
namespace tr = translation_report_test;

TEST(EvaluationJson, ErrorsInMetresAndSpacingsWithTheStatuses) {
  const tr::Batch b = tr::twoTasks();
  const da::TranslationEvaluation ev = da::evaluateTranslations(b.outcomes, b.tasks);
  const std::string s = da::report::evaluationJson(ev, 0.0375).dump();
  // The numbers as computed (summary.json writes every digit: 0.002999999999999989, not 0.003).
  const da::io::Json back = da::io::Json::parse(s);
  EXPECT_NEAR(back.at("mean_m").number(), 0.003, 1e-15) << s;
  EXPECT_EQ(back.at("mean_m").number(), ev.errors.mean) << s;
  EXPECT_EQ(back.at("mean_spacings").number(), ev.errors.mean / 0.0375) << s;
  EXPECT_NE(s.find("\"std_m\": null"), std::string::npos) << s;  // one value: unknown
  EXPECT_EQ(back.at("max_m").number(), ev.errors.max) << s;
  EXPECT_NE(s.find("\"count\": 1"), std::string::npos) << s;
  EXPECT_NE(s.find("\"failed\": 1"), std::string::npos) << s;
  EXPECT_NE(s.find("\"statuses\": {\n    \"ok\": 1,\n    \"tipped\": 1\n  }"), std::string::npos)
      << s;
  // The keys in the order summary.json has always had them.
  EXPECT_LT(s.find("mean_m"), s.find("std_m"));
  EXPECT_LT(s.find("std_spacings"), s.find("max_m"));
  EXPECT_LT(s.find("failed"), s.find("statuses"));
  da::test::expectInvalid([&] { da::report::evaluationJson(ev, 0.0); },
                          "evaluationJson: spacing (m)");
}

TEST(DatasetCsv, OneRowPerUsedOutcomeWithItsTask) {
  const tr::Batch b = tr::twoTasks();
  const da::InverseDataset d =
      da::makeInverseDataset(b.outcomes, [](int) { return Eigen::VectorXd::Zero(1); });
  EXPECT_EQ(da::report::datasetCsv(d, b.tasks).str(),
            "start_x,start_y,center_x,center_y,final_x,final_y\n"
            "0.02,0.02,0.10000000000000001,0.050000000000000003,0.10299999999999999,"
            "0.050000000000000003\n");
  da::test::expectInvalid([&] { da::report::datasetCsv(d, {}); },
                          "datasetCsv: task must be in [0, 0), got 0");
}

TEST(TranslationFigures, OnePathAndGoalPerTaskAndArrowsColouredByStatus) {
  const da::HexGrid<4, 4> grid;
  const tr::Batch b = tr::twoTasks();
  da::io::SvgCanvas paths = da::io::arrayCanvas(grid, 300.0);
  da::report::drawPaths(paths, b.tasks, b.outcomes);
  const std::string p = paths.str();
  EXPECT_EQ(da::test::countOf(p, "<circle"), 2u);
  EXPECT_EQ(da::test::countOf(p, da::io::paletteColor(0)), 2u);  // task 0's path and goal
  EXPECT_EQ(da::test::countOf(p, da::io::paletteColor(1)), 2u);
  da::io::SvgCanvas arrows = da::io::arrayCanvas(grid, 300.0);
  da::report::drawErrorArrows(arrows, b.tasks, b.outcomes);
  const std::string a = arrows.str();
  EXPECT_EQ(da::test::countOf(a, "<circle"), 2u);
  EXPECT_GE(da::test::countOf(a, "#d62728"), 1u);  // ran to the end: red
  EXPECT_GE(da::test::countOf(a, "#999"), 1u);     // tipped: grey
  da::test::expectInvalid([&] { da::report::drawPaths(paths, b.tasks, {}); },
                          "drawPaths: expected one outcome per task, got 0 outcomes for 2 tasks");
  da::test::expectInvalid([&] { da::report::drawErrorArrows(arrows, {}, b.outcomes); },
                          "drawErrorArrows: expected one outcome per task, got 2 outcomes");
}

TEST(PaperNumbers, AreQuotedAsPublished) {
  EXPECT_EQ(da::report::paper::text(da::report::paper::kTable1[0][0]), "0.143 ± 0.093");
  EXPECT_EQ(da::report::paper::text(da::report::paper::kTable1[2][1]), "0.128 ± 0.012");
  EXPECT_EQ(da::report::paper::text(da::report::paper::kLearnedWalls), "0.418 ± 0.053");
}
