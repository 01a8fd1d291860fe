#pragma once
/// @file
/// Reporting pose tasks and path tracking (tasks/pose_task.hpp): summary.json entries, the
/// object's footprint along its paths over the array, and errors over time.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/io/array_figure.hpp"
#include "deltaarray/io/json.hpp"
#include "deltaarray/io/plot.hpp"
#include "deltaarray/io/rollout_figure.hpp"
#include "deltaarray/io/svg.hpp"
#include "deltaarray/io/svg_writer.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/tasks/evaluation.hpp"
#include "deltaarray/tasks/pose_task.hpp"

namespace deltaarray::report {

/// The summary.json entry of a pose @p evaluation: position_error_spacings_mean / _std /
/// _max, yaw_error_deg_mean / _std / _max, time_to_goal_s_mean / _std (over the rollouts
/// that got within the tolerance; null if none did), reached (how many did), success_rate
/// and succeeded (final pose within the tolerance, out of all tasks), count (rollouts that
/// ran to the end), failed (the others), statuses (outcomes per status name), and over the
/// last gait cycle of each task (PoseEvaluation's lastCycle*, when evaluatePoses had the gait
/// period) last_cycle_mean_error_spacings_mean / _max, last_cycle_max_error_spacings_mean /
/// _max and last_cycle_max_heading_deg_mean / _max. Unknown values are null.
/// @param spacing delta spacing, m (> 0). @throws invalid_argument for a bad spacing.
inline io::Json poseEvaluationJson(const PoseEvaluation& evaluation, double spacing) {
  checkPositive(spacing, "poseEvaluationJson", "spacing (m)");
  const double deg = 180.0 / kPi;
  io::Json j;
  j["position_error_spacings_mean"] = evaluation.position.mean / spacing;
  j["position_error_spacings_std"] = evaluation.position.stddev / spacing;
  j["position_error_spacings_max"] = evaluation.position.max / spacing;
  j["yaw_error_deg_mean"] = evaluation.heading.mean * deg;
  j["yaw_error_deg_std"] = evaluation.heading.stddev * deg;
  j["yaw_error_deg_max"] = evaluation.heading.max * deg;
  j["time_to_goal_s_mean"] = evaluation.timeToGoal.mean;
  j["time_to_goal_s_std"] = evaluation.timeToGoal.stddev;
  j["reached"] = evaluation.timeToGoal.count;
  j["success_rate"] = evaluation.successRate();
  j["succeeded"] = evaluation.succeeded;
  j["tasks"] = evaluation.tasks;
  j["count"] = evaluation.position.count;
  j["failed"] = evaluation.position.failed;
  j["statuses"] = evaluation.statuses;
  j["last_cycle_mean_error_spacings_mean"] = evaluation.lastCycleMeanPosition.mean / spacing;
  j["last_cycle_mean_error_spacings_max"] = evaluation.lastCycleMeanPosition.max / spacing;
  j["last_cycle_max_error_spacings_mean"] = evaluation.lastCycleMaxPosition.mean / spacing;
  j["last_cycle_max_error_spacings_max"] = evaluation.lastCycleMaxPosition.max / spacing;
  j["last_cycle_max_heading_deg_mean"] = evaluation.lastCycleMaxHeading.mean * deg;
  j["last_cycle_max_heading_deg_max"] = evaluation.lastCycleMaxHeading.max * deg;
  return j;
}

/// The summary.json entry of path-tracking @p errors: rms_cross_track_mm, max_cross_track_mm,
/// rms_along_track_mm, rms_yaw_error_deg, max_yaw_error_deg and samples.
inline io::Json trackingJson(const TrackingErrors& errors) {
  io::Json j;
  j["rms_cross_track_mm"] = errors.rmsCrossTrack * 1e3;
  j["max_cross_track_mm"] = errors.maxCrossTrack * 1e3;
  j["rms_along_track_mm"] = errors.rmsAlongTrack * 1e3;
  j["rms_yaw_error_deg"] = errors.rmsHeading * 180.0 / kPi;
  j["max_yaw_error_deg"] = errors.maxHeading * 180.0 / kPi;
  j["samples"] = errors.samples;
  return j;
}

/// Some pose rollouts on @p canvas: for each outcome (kept with its path) its centre's path,
/// the object's outline (io::drawFootprint) every @p every seconds, its start filled and its
/// goal dashed, outcome k in paletteColor(k) (an outcome without a kept path: its goal only).
/// @param goals one goal pose per outcome.
/// @throws invalid_argument unless there is one goal per outcome, or for a non-positive
///   @p every.
inline void drawPoseRollouts(io::SvgCanvas& canvas, const ObjectSpec& object,
                             const std::vector<Pose2>& goals,
                             const std::vector<TranslationOutcome>& outcomes, double every = 1.0) {
  DELTAARRAY_CHECK(goals.size() == outcomes.size(),
                   "drawPoseRollouts: expected one goal per outcome, got "
                       << goals.size() << " goals for " << outcomes.size() << " outcomes");
  checkPositive(every, "drawPoseRollouts", "every (s)");
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const TranslationOutcome& o = outcomes[k];
    const std::string colour = io::paletteColor(static_cast<int>(k));
    io::drawFootprint(canvas, object, goals[k], "none", colour, 1.0, "5,3");
    if (o.path.empty() || o.headings.size() != o.path.size() || o.times.size() != o.path.size())
      continue;
    io::drawFootprint(canvas, object, poseAt(o, 0), colour, colour, 0.15);
    double next = o.times.front() + every;
    for (std::size_t s = 1; s < o.path.size(); ++s)
      if (o.times[s] >= next - 1e-9) {
        io::drawFootprint(canvas, object, poseAt(o, s), "none", colour, 0.35);
        next += every;
      }
    canvas.polyline(o.path, colour, 1.6);
  }
}

/// drawPoseRollouts over @p grid's cells as the SVG file @p file, @p caption under the array.
/// @throws invalid_argument as drawPoseRollouts; std::runtime_error if the file cannot be
///   written.
/// Cells of the deltas that @p faults marks are filled by kind (FaultKindInfo::fill: dead
/// grey, stuck red, weak amber); an empty FaultSet marks none.
template <typename Grid>
void savePoseFigure(const std::string& file, const Grid& grid, const ObjectSpec& object,
                    const std::vector<Pose2>& goals,
                    const std::vector<TranslationOutcome>& outcomes, const std::string& caption,
                    double every = 1.0, const FaultSet& faults = FaultSet()) {
  DELTAARRAY_CHECK(faults.size() == 0 || faults.size() == Grid::kSize,
                   "savePoseFigure: expected a fault set of 0 or " << Grid::kSize << " deltas, got "
                                                                   << faults.size());
  io::SvgCanvas svg = io::arrayCanvas(grid, 640.0, 0.03, 30.0);
  io::drawCells(svg, grid, [&](int i) {
    const FaultKindInfo* info = faults.size() == 0 ? nullptr : faultKindInfo(faults.kind(i));
    return info ? info->fill : "#f4f4f4";
  });
  drawPoseRollouts(svg, object, goals, outcomes, every);
  svg.textPx(Vec2(svg.width() / 2, svg.height() - 10), caption, 12, "middle");
  svg.save(file);
}

/// The cells of a sweep (a condition, a policy) with the lowest pose success rates, kept to
/// be drawn: each with its title, object, faults and its first missed tasks (goal and
/// rollout), for figures of where a controller fails.
class HardestCells {
 public:
  /// Keeps the @p keep cells of lowest success rate (the first offered among equals), each
  /// with at most @p tasksPerCell of its missed tasks.
  /// @throws invalid_argument for keep or tasksPerCell of 0.
  explicit HardestCells(std::size_t keep = 3, std::size_t tasksPerCell = 4)
      : keep_(keep), tasksPerCell_(tasksPerCell) {
    DELTAARRAY_CHECK(keep >= 1, "HardestCells: keep must be >= 1, got " << keep);
    DELTAARRAY_CHECK(tasksPerCell >= 1,
                     "HardestCells: tasksPerCell must be >= 1, got " << tasksPerCell);
  }

  /// Offers the cell @p title: @p evaluation of @p outcomes on @p tasks (same order). A cell
  /// that missed no task is not kept; the outcomes of the missed tasks it keeps are moved out
  /// of @p outcomes. Its figure is titled "<title>: <kept> of <missed> missed tasks".
  /// @throws invalid_argument unless tasks, outcomes and the evaluation have the same size.
  void offer(const std::string& title, const ObjectSpec& object, const FaultSet& faults,
             const PoseEvaluation& evaluation, const std::vector<PoseTask>& tasks,
             std::vector<TranslationOutcome>& outcomes) {
    DELTAARRAY_CHECK(
        tasks.size() == outcomes.size() && evaluation.tasks == static_cast<int>(tasks.size()),
        "HardestCells::offer: expected as many tasks as outcomes and evaluated "
        "tasks, got "
            << tasks.size() << ", " << outcomes.size() << " and " << evaluation.tasks);
    if (evaluation.missed.empty()) return;
    Cell c{evaluation.successRate(), title, object, faults, {}, {}};
    for (std::size_t k : evaluation.missed) {
      if (c.goals.size() == tasksPerCell_) break;
      c.goals.push_back(tasks[k].goal);
      c.missed.push_back(std::move(outcomes[k]));
    }
    c.title += ": " + std::to_string(c.missed.size()) + " of " +
               std::to_string(evaluation.missed.size()) + " missed tasks";
    cells_.push_back(std::move(c));
    std::stable_sort(cells_.begin(), cells_.end(),
                     [](const Cell& a, const Cell& b) { return a.success < b.success; });
    if (cells_.size() > keep_) cells_.pop_back();
  }

  /// Cells kept, at most `keep`.
  std::size_t size() const { return cells_.size(); }
  /// Title of kept cell @p k (lowest success first). @throws invalid_argument for a bad k.
  const std::string& title(std::size_t k) const {
    checkIndex(long(k), long(cells_.size()), "HardestCells::title", "k");
    return cells_[k].title;
  }

  /// Writes kept cell k's figure to @p prefix + (k + 1) + ".svg" (savePoseFigure): the missed
  /// tasks' paths, an outline every @p every seconds, its faulty cells shaded, the caption
  /// "<title> (@p note)".
  template <typename Grid>
  void save(const std::string& prefix, const Grid& grid, const std::string& note,
            double every) const {
    for (std::size_t k = 0; k < cells_.size(); ++k)
      savePoseFigure(prefix + std::to_string(k + 1) + ".svg", grid, cells_[k].object,
                     cells_[k].goals, cells_[k].missed, cells_[k].title + " (" + note + ")", every,
                     cells_[k].faults);
  }

 private:
  struct Cell {
    double success = 1.0;
    std::string title;
    ObjectSpec object;
    FaultSet faults;
    std::vector<Pose2> goals;
    std::vector<TranslationOutcome> missed;
  };
  std::size_t keep_, tasksPerCell_;
  std::vector<Cell> cells_;
};

/// Errors over time as the SVG file @p file: position error (delta spacings) and heading
/// error (degrees) of every trace in two panels, trace k named @p names[k].
/// @param spacing delta spacing, m (> 0).
/// @throws invalid_argument unless there is one name per trace, or for a bad spacing;
///   std::runtime_error if the file cannot be written.
inline void savePoseErrorFigure(const std::string& file, const std::vector<PoseErrorTrace>& traces,
                                const std::vector<std::string>& names, double spacing,
                                const std::string& title) {
  DELTAARRAY_CHECK(traces.size() == names.size(),
                   "savePoseErrorFigure: expected one name per trace, got "
                       << names.size() << " names for " << traces.size() << " traces");
  checkPositive(spacing, "savePoseErrorFigure", "spacing (m)");
  io::LinePlot position(title + ": position error", "t (s)", "error (delta spacings)");
  io::LinePlot heading(title + ": heading error", "t (s)", "error (deg)");
  for (std::size_t k = 0; k < traces.size(); ++k) {
    std::vector<double> p = traces[k].position, h = traces[k].heading;
    for (double& v : p)
      v /= spacing;
    for (double& v : h)
      v *= 180.0 / kPi;
    position.add(names[k], traces[k].times, p);
    heading.add(names[k], traces[k].times, h);
  }
  io::SvgWriter svg(1200, 420);
  position.yFromZero().draw(svg, {0, 0, 600, 420});
  heading.yFromZero().draw(svg, {600, 0, 600, 420});
  svg.save(file);
}

}  // namespace deltaarray::report
