#pragma once
/// @file
/// The rollout metrics an experiment reports, as a table of columns: a key for files, a title
/// and a unit for people, and the accessor that reads the value (in that unit) from
/// ObjectMetrics. Experiments loop over the columns instead of switching on indices, so a
/// CSV header, a JSON key, a plot's axis and the number under it cannot disagree.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/metrics.hpp"
#include "deltaarray/tasks/statistics.hpp"

namespace deltaarray {

/// One reported quantity of a rollout.
struct MetricColumn {
  const char* key;    ///< file name of the column, unit included: "max_vertical_deviation_mm"
  const char* title;  ///< for people: "max vertical deviation"
  const char* unit;   ///< of the value `of` returns: "mm"
  double (*of)(const ObjectMetrics&);  ///< the value, in `unit`

  /// The value for a rollout that may have no metrics (it failed): NaN then.
  double operator()(const std::optional<ObjectMetrics>& m) const {
    return m ? of(*m) : std::numeric_limits<double>::quiet_NaN();
  }
};

/// The object metrics of the paper's Figs. 3-4 (vertical deviation, acceleration, roll, pitch
/// and yaw deviations: the first five, in that order) and the ones beside them (speed along
/// the direction, peak acceleration, heading error), in display units.
inline const std::vector<MetricColumn>& objectMetricColumns() {
  static const std::vector<MetricColumn> columns = {
      {"max_vertical_deviation_mm", "max vertical deviation", "mm",
       [](const ObjectMetrics& m) { return m.maxVerticalDeviation * 1e3; }},
      {"average_acceleration_mps2", "mean acceleration", "m/s^2",
       [](const ObjectMetrics& m) { return m.averageAcceleration; }},
      {"max_roll_deg", "max roll deviation", "deg",
       [](const ObjectMetrics& m) { return m.maxRollDeviation * kDegPerRad; }},
      {"max_pitch_deg", "max pitch deviation", "deg",
       [](const ObjectMetrics& m) { return m.maxPitchDeviation * kDegPerRad; }},
      {"max_yaw_deg", "max yaw deviation", "deg",
       [](const ObjectMetrics& m) { return m.maxYawDeviation * kDegPerRad; }},
      {"average_speed_along_mmps", "mean speed along the direction", "mm/s",
       [](const ObjectMetrics& m) { return m.averageSpeedAlong * 1e3; }},
      {"max_acceleration_mps2", "max acceleration", "m/s^2",
       [](const ObjectMetrics& m) { return m.maxAcceleration; }},
      {"heading_error_deg", "heading error", "deg",
       [](const ObjectMetrics& m) { return m.headingError * kDegPerRad; }},
  };
  return columns;
}

/// The column of objectMetricColumns() with @p key.
/// @throws invalid_argument naming the known keys if there is none.
inline const MetricColumn& objectMetricColumn(const std::string& key) {
  std::string known;
  for (const MetricColumn& c : objectMetricColumns()) {
    if (key == c.key) return c;
    known += known.empty() ? c.key : std::string(", ") + c.key;
  }
  throw invalid_argument("objectMetricColumn: no metric '" + key + "'; expected one of " + known);
}

/// Every column's mean over a set of rollouts, and how many of them failed (have no metrics).
struct MetricMeans {
  std::vector<double> mean;  ///< per column, over the rollouts with metrics (NaN if none)
  int failed = 0;            ///< rollouts without metrics
};

/// The means of @p columns over @p runs (one entry per rollout; nullopt: it failed).
inline MetricMeans metricMeans(const std::vector<MetricColumn>& columns,
                               const std::vector<std::optional<ObjectMetrics>>& runs) {
  MetricMeans means;
  for (const auto& r : runs)
    means.failed += r ? 0 : 1;
  for (const MetricColumn& column : columns) {
    std::vector<double> values;
    for (const auto& r : runs)
      values.push_back(column(r));
    means.mean.push_back(summarize(values).mean);
  }
  return means;
}

/// Column @p m of a sweep of @p cells (one metric's mean per cell); with @p maskFailed, NaN
/// in the cells where a rollout failed. @throws invalid_argument for a column out of range.
inline std::vector<double> meanColumn(const std::vector<MetricMeans>& cells, std::size_t m,
                                      bool maskFailed = false) {
  std::vector<double> v;
  for (const MetricMeans& c : cells) {
    checkIndex(static_cast<long>(m), static_cast<long>(c.mean.size()), "meanColumn", "column");
    v.push_back(maskFailed && c.failed ? std::numeric_limits<double>::quiet_NaN() : c.mean[m]);
  }
  return v;
}

/// The failure count of every cell of a sweep.
inline std::vector<double> failedColumn(const std::vector<MetricMeans>& cells) {
  std::vector<double> v;
  for (const MetricMeans& c : cells)
    v.push_back(c.failed);
  return v;
}

/// Where a sweep over @p x settles: the first x from which no later cell has a failure and
/// each column m < absTol.size() stays within max(@p relTol |last|, absTol[m]) of the last
/// cell's value (settlesFrom() per column); NaN if the last cell does not qualify.
/// @throws invalid_argument for mismatched sizes or negative tolerances.
inline double sweepSettlesFrom(const std::vector<double>& x, const std::vector<MetricMeans>& cells,
                               double relTol, const std::vector<double>& absTol) {
  DELTAARRAY_CHECK(
      !x.empty() && x.size() == cells.size(),
      "sweepSettlesFrom: expected one cell per x, got " << cells.size() << " for " << x.size());
  double from = x.front();
  for (std::size_t m = 0; m < absTol.size(); ++m) {
    const double settled = settlesFrom(x, meanColumn(cells, m, true), relTol, absTol[m]);
    if (!std::isfinite(settled)) return settled;
    from = std::max(from, settled);
  }
  return from;
}

}  // namespace deltaarray
