#pragma once
/// @file
/// Reporting translation results (paper Sec. VI): an evaluation as a summary.json entry, and
/// the paper's figures of many tasks over the array (Fig. 6 paths, Fig. 7 error arrows).
///
/// Joins tasks/ (what was run and how it went) to io/ (how it is written), which do not
/// include each other.

#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/io/array_figure.hpp"
#include "deltaarray/io/csv.hpp"
#include "deltaarray/io/json.hpp"
#include "deltaarray/io/svg.hpp"
#include "deltaarray/io/svg_writer.hpp"
#include "deltaarray/tasks/evaluation.hpp"
#include "deltaarray/tasks/translation_task.hpp"

namespace deltaarray::report {

/// The summary.json entry of @p evaluation: mean_m, std_m, mean_spacings, std_spacings,
/// max_m, count, failed and statuses (outcomes per status name). Unknown values (no rollout
/// finished; a standard deviation of one value) are written as null.
/// @param spacing delta spacing, m (> 0), the unit of the *_spacings values.
/// @throws invalid_argument for a spacing that is not positive and finite.
inline io::Json evaluationJson(const TranslationEvaluation& evaluation, double spacing) {
  checkPositive(spacing, "evaluationJson", "spacing (m)");
  const ErrorSummary& s = evaluation.errors;
  io::Json j;
  j["mean_m"] = s.mean;
  j["std_m"] = s.stddev;
  j["mean_spacings"] = s.mean / spacing;
  j["std_spacings"] = s.stddev / spacing;
  j["max_m"] = s.max;
  j["count"] = s.count;
  j["failed"] = s.failed;
  j["statuses"] = evaluation.statuses;
  return j;
}

/// A self-supervised @p dataset (makeInverseDataset) as a table, one row per column: the
/// start of the task behind it and its goal (the commanded attractor centre), then the final
/// position (the label): start_x, start_y, center_x, center_y, final_x, final_y (m).
/// @param tasks the tasks whose outcomes made the dataset, indexed by InverseDataset::used.
/// @throws invalid_argument when a used index is not a task of @p tasks.
inline io::CsvWriter datasetCsv(const InverseDataset& dataset,
                                const std::vector<TranslationTask>& tasks) {
  io::CsvWriter csv({"start_x", "start_y", "center_x", "center_y", "final_x", "final_y"});
  for (Eigen::Index j = 0; j < dataset.size(); ++j) {
    const int k = dataset.used[static_cast<std::size_t>(j)];
    checkIndex(k, static_cast<long>(tasks.size()), "datasetCsv", "task");
    const TranslationTask& t = tasks[static_cast<std::size_t>(k)];
    csv.row({t.start.x(), t.start.y(), t.goal.x(), t.goal.y(), dataset.inputs(0, j),
             dataset.inputs(1, j)});
  }
  return csv;
}

/// Fig. 6: every outcome's path (kept with TranslationOptions::keepPath) as a line of
/// @p width pixels, and its task's goal as a dot of radius @p goalRadius (m), task k in
/// paletteColor(k).
/// @throws invalid_argument unless there is one outcome per task.
inline void drawPaths(io::SvgCanvas& canvas, const std::vector<TranslationTask>& tasks,
                      const std::vector<TranslationOutcome>& outcomes, double width = 1.5,
                      double goalRadius = 0.002) {
  DELTAARRAY_CHECK(tasks.size() == outcomes.size(), "drawPaths: expected one outcome per task, got "
                                                        << outcomes.size() << " outcomes for "
                                                        << tasks.size() << " tasks");
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    canvas.polyline(outcomes[k].path, io::paletteColor(static_cast<int>(k)), width);
    canvas.circle(tasks[k].goal, goalRadius, io::paletteColor(static_cast<int>(k)));
  }
}

/// Fig. 7: for every task a dot at its goal (radius @p goalRadius, m) and an arrow of
/// @p width pixels from the goal to where the object ended: red for a rollout that ran to
/// the end, grey for a failed one (its final position is not a result).
/// @throws invalid_argument unless there is one outcome per task.
inline void drawErrorArrows(io::SvgCanvas& canvas, const std::vector<TranslationTask>& tasks,
                            const std::vector<TranslationOutcome>& outcomes, double width = 1.4,
                            double goalRadius = 0.0015) {
  DELTAARRAY_CHECK(tasks.size() == outcomes.size(),
                   "drawErrorArrows: expected one outcome per task, got "
                       << outcomes.size() << " outcomes for " << tasks.size() << " tasks");
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    canvas.circle(tasks[k].goal, goalRadius, "#333");
    canvas.arrow(tasks[k].goal, outcomes[k].final, outcomes[k].ok() ? "#d62728" : "#999", width);
  }
}

/// Fig. 6 of a batch as the SVG file @p path: its paths (drawPaths) over @p grid's cells.
/// @throws invalid_argument unless there is one outcome per task; std::runtime_error if the
///   file cannot be written.
template <typename Grid>
void savePathFigure(const std::string& path, const Grid& grid,
                    const std::vector<TranslationTask>& tasks,
                    const std::vector<TranslationOutcome>& outcomes) {
  io::SvgCanvas figure = io::arrayCanvas(grid, 520.0);
  io::drawCells(figure, grid, [](int) { return "#f4f4f4"; });
  drawPaths(figure, tasks, outcomes);
  figure.save(path);
}

/// Fig. 7 of a batch as the SVG file @p path: its error arrows (drawErrorArrows) over
/// @p grid's cells, with @p caption under them.
/// @throws invalid_argument unless there is one outcome per task; std::runtime_error if the
///   file cannot be written.
template <typename Grid>
void saveErrorFigure(const std::string& path, const Grid& grid,
                     const std::vector<TranslationTask>& tasks,
                     const std::vector<TranslationOutcome>& outcomes, const std::string& caption) {
  io::SvgCanvas figure = io::arrayCanvas(grid, 420.0, 0.01, 24.0);
  io::drawCells(figure, grid, [](int) { return "#f4f4f4"; });
  drawErrorArrows(figure, tasks, outcomes);
  figure.textPx(Vec2(figure.width() / 2, figure.height() - 8), caption, 13, "middle");
  figure.save(path);
}

// tasks.csv is a derived view of each outcome: its final position and ok() (ran, status),
// beside the task and the evaluation's error. A field added to TranslationOutcome stops the
// build here until it is written or named as left out.
static_assert(fieldsAre<TranslationOutcome>("ran", "status", "skipReason", "final", "finalYaw",
                                            "path", "headings", "times", "yieldedSteps", "message",
                                            "trajectory", "fingertips", "error"),
              "TaskTable: TranslationOutcome's fields changed: decide whether tasks.csv writes "
              "the new one, then update this list (report/translation_report.hpp)");

/// The per-task table of evaluated batches (tasks.csv): one row per task of every batch added,
/// `task`, the batch's label columns, then start_x, start_y, goal_x, goal_y, final_x, final_y,
/// error_m (empty where the rollout failed) and ok (1 or 0).
class TaskTable {
 public:
  /// @param labels the names of the columns that tell batches apart (e.g. scene, policy).
  explicit TaskTable(const std::vector<std::string>& labels)
      : csv_(header(labels)), labels_(labels.size()) {}

  /// Appends one row per task of a batch labelled @p labels.
  /// @throws invalid_argument for the wrong number of labels, or unless there is one outcome
  ///   and one error per task.
  void add(const std::vector<double>& labels, const std::vector<TranslationTask>& tasks,
           const std::vector<TranslationOutcome>& outcomes,
           const TranslationEvaluation& evaluation) {
    DELTAARRAY_CHECK(labels.size() == labels_,
                     "TaskTable::add: expected " << labels_ << " labels, got " << labels.size());
    DELTAARRAY_CHECK(outcomes.size() == tasks.size() && evaluation.perTask.size() == tasks.size(),
                     "TaskTable::add: expected one outcome and one error per task, got "
                         << outcomes.size() << " outcomes and " << evaluation.perTask.size()
                         << " errors for " << tasks.size() << " tasks");
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      std::vector<double> row = {static_cast<double>(k)};
      row.insert(row.end(), labels.begin(), labels.end());
      const TranslationOutcome& o = outcomes[k];
      row.insert(row.end(),
                 {tasks[k].start.x(), tasks[k].start.y(), tasks[k].goal.x(), tasks[k].goal.y(),
                  o.final.x(), o.final.y(), evaluation.perTask[k], o.ok() ? 1.0 : 0.0});
      csv_.row(row);
    }
  }

  std::string str() const { return csv_.str(); }
  /// Writes the table. @throws std::runtime_error if the file cannot be written.
  void save(const std::string& path) const { csv_.save(path); }

 private:
  static std::vector<std::string> header(const std::vector<std::string>& labels) {
    std::vector<std::string> h = {"task"};
    h.insert(h.end(), labels.begin(), labels.end());
    h.insert(h.end(),
             {"start_x", "start_y", "goal_x", "goal_y", "final_x", "final_y", "error_m", "ok"});
    return h;
  }
  io::CsvWriter csv_;
  std::size_t labels_;
};

}  // namespace deltaarray::report
