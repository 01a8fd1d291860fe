#pragma once
/// @file
/// Reports of hybrid-control (wall) experiments: Fig. 8 of a rollout and the table of where
/// wall fingertips touched the object (tasks/wall_contacts.hpp).

#include <cstddef>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/io/array_figure.hpp"
#include "deltaarray/io/csv.hpp"
#include "deltaarray/io/svg.hpp"
#include "deltaarray/io/svg_writer.hpp"
#include "deltaarray/tasks/evaluation.hpp"
#include "deltaarray/tasks/translation_task.hpp"
#include "deltaarray/tasks/wall_contacts.hpp"

namespace deltaarray::report {

/// Fig. 8 of one hybrid-control rollout as the SVG file @p path: @p grid's cells (raised
/// ones grey), the wall fingertips of @p walls (anything with raised(i) and wallOffset(i):
/// a WithWalls field) as discs of @p tipRadius, the object's path, start (green) and goal
/// (red). @throws std::runtime_error if the file cannot be written.
template <typename Grid, typename Walls>
void saveWallFigure(const std::string& path, const Grid& grid, const Walls& walls,
                    const TranslationTask& task, const TranslationOutcome& outcome,
                    double tipRadius) {
  io::SvgCanvas svg = io::arrayCanvas(grid, 420.0);
  io::drawCells(svg, grid, [&](int i) { return walls.raised(i) ? "#7f7f7f" : "#f4f4f4"; });
  for (int i = 0; i < Grid::kSize; ++i)
    if (walls.raised(i)) svg.circle(grid.center(i) + walls.wallOffset(i), tipRadius, "#333");
  svg.polyline(outcome.path, "#1f77b4", 2.0);
  svg.circle(task.start, 0.003, "#2ca02c");
  svg.circle(task.goal, 0.003, "#d62728");
  svg.save(path);
}

/// wall_contacts.csv: one row per rollout that ran, `policy`, `task`, `ok`, the tilt
/// (largest and 95th percentile, degrees), the largest wall force (N), its height in the
/// object's frame (mm; +thickness/2 is the top face) and the samples with a wall contact on a
/// side face, on the top (pressing down: a dive) and on the underside (a ride).
class WallContactTable {
 public:
  WallContactTable()
      : csv_({"policy", "task", "ok", "max_tilt_deg", "tilt95_deg", "max_wall_force_N",
              "max_force_height_mm", "side_samples", "top_samples", "bottom_samples"}) {}

  /// Summarises the records of @p outcomes (TranslationOptions::keepRecord) of policy number
  /// @p policy, run as @p jobs, and frees them. Returns the summaries of those that ran.
  /// @throws invalid_argument unless there is one job per outcome and each record is whole.
  template <typename Field>
  std::vector<WallContactSummary> add(int policy, const std::vector<TranslationJob<Field>>& jobs,
                                      std::vector<TranslationOutcome>& outcomes,
                                      const ObjectSpec& object) {
    DELTAARRAY_CHECK(jobs.size() == outcomes.size(),
                     "WallContactTable::add: expected one job "
                     "per outcome, got "
                         << jobs.size() << " and " << outcomes.size());
    std::vector<WallContactSummary> out;
    for (std::size_t k = 0; k < outcomes.size(); ++k) {
      TranslationOutcome& o = outcomes[k];
      if (!o.ran) continue;
      const WallContactSummary c =
          summarizeWallContacts(jobs[k].field->mask(), object, o.trajectory, o.fingertips);
      csv_.row({double(policy), double(k), double(o.ok()), c.maxTilt * kDegPerRad,
                c.tilt95 * kDegPerRad, c.maxWallForce, c.maxForceHeight * 1e3,
                double(c.sideSamples), double(c.topSamples), double(c.bottomSamples)});
      o.trajectory = {};
      o.fingertips = {};
      out.push_back(c);
    }
    return out;
  }

  /// Writes the table. @throws std::runtime_error if the file cannot be written.
  void save(const std::string& path) const { csv_.save(path); }

 private:
  io::CsvWriter csv_;
};

}  // namespace deltaarray::report
