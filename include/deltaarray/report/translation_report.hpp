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
#include "deltaarray/core/types.hpp"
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

}  // namespace deltaarray::report
