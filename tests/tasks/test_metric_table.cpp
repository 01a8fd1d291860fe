// The metric table (tasks/metric_table.hpp) and where a sweep settles (statistics.hpp).
#include <deltaarray/tasks/metric_table.hpp>
#include <deltaarray/tasks/statistics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace da = deltaarray;

namespace metric_table_test {

da::ObjectMetrics metrics(double vdev, double acc) {
  da::ObjectMetrics m;
  m.maxVerticalDeviation = vdev;
  m.averageAcceleration = acc;
  m.maxRollDeviation = da::kPi / 2;
  m.averageSpeedAlong = 0.03;
  return m;
}

da::MetricMeans cell(std::vector<double> mean, int failed = 0) {
  return {std::move(mean), failed};
}

}  // namespace metric_table_test

TEST(MetricTable, ColumnsReadTheirMetricInTheirUnit) {
  const auto m = metric_table_test::metrics(0.002, 0.9);
  EXPECT_DOUBLE_EQ(da::objectMetricColumn("max_vertical_deviation_mm")(m), 2.0);
  EXPECT_DOUBLE_EQ(da::objectMetricColumn("average_acceleration_mps2")(m), 0.9);
  EXPECT_DOUBLE_EQ(da::objectMetricColumn("max_roll_deg")(m), 90.0);
  EXPECT_DOUBLE_EQ(da::objectMetricColumn("average_speed_along_mmps")(m), 30.0);
  EXPECT_TRUE(std::isnan(da::objectMetricColumn("max_roll_deg")(std::nullopt)));  // failed
  // Keys are unique and every key names its unit's suffix.
  std::set<std::string> keys;
  for (const da::MetricColumn& c : da::objectMetricColumns()) {
    keys.insert(c.key);
    EXPECT_NE(std::string(c.key).find('_'), std::string::npos) << c.key;
    EXPECT_FALSE(std::string(c.title).empty());
  }
  EXPECT_EQ(keys.size(), da::objectMetricColumns().size());
  // The first five are Fig. 4's, in the paper's order.
  EXPECT_STREQ(da::objectMetricColumns()[0].key, "max_vertical_deviation_mm");
  EXPECT_STREQ(da::objectMetricColumns()[4].key, "max_yaw_deg");
  da::test::expectInvalid([] { da::objectMetricColumn("speed"); },
                          "objectMetricColumn: no metric 'speed'; expected one of "
                          "max_vertical_deviation_mm, ");
}

TEST(MetricTable, MeansSkipFailedRolloutsAndCountThem) {
  const std::vector<std::optional<da::ObjectMetrics>> runs = {
      metric_table_test::metrics(0.001, 1.0), std::nullopt, metric_table_test::metrics(0.003, 2.0)};
  const auto& columns = da::objectMetricColumns();
  const da::MetricMeans means = da::metricMeans(columns, runs);
  EXPECT_EQ(means.failed, 1);
  ASSERT_EQ(means.mean.size(), columns.size());
  EXPECT_DOUBLE_EQ(means.mean[0], 2.0);  // mm
  EXPECT_DOUBLE_EQ(means.mean[1], 1.5);
  const da::MetricMeans none = da::metricMeans(columns, {std::nullopt});
  EXPECT_EQ(none.failed, 1);
  EXPECT_TRUE(std::isnan(none.mean[0]));
}

TEST(SettlesFrom, FirstPointFromWhichEveryLaterValueStaysNearTheLast) {
  const std::vector<double> x = {2, 4, 8, 16};
  EXPECT_DOUBLE_EQ(da::settlesFrom(x, {5.0, 1.2, 1.1, 1.0}, 0.25, 0.0), 4.0);
  EXPECT_DOUBLE_EQ(da::settlesFrom(x, {5.0, 1.2, 1.4, 1.0}, 0.25, 0.0), 16.0);  // 8 is off
  EXPECT_DOUBLE_EQ(da::settlesFrom(x, {5.0, 1.2, 1.4, 1.0}, 0.25, 0.5), 4.0);   // absolute floor
  EXPECT_DOUBLE_EQ(da::settlesFrom(x, {1.0, da::test::kNaN, 1.0, 1.0}, 0.0, 0.0), 8.0);
  EXPECT_TRUE(std::isnan(da::settlesFrom(x, {1.0, 1.0, 1.0, da::test::kNaN}, 0.5, 0.5)));
  da::test::expectInvalid([&] { da::settlesFrom(x, {1.0}, 0.1, 0.1); },
                          "settlesFrom: expected x and v of one non-zero length, got 4 and 1");
  da::test::expectInvalid(
      [&] {
        da::settlesFrom(x, {1, 1, 1, 1}, -0.1, 0.1);
      },
      "settlesFrom: tolerances must be >= 0, got -0.1 and 0.1");
}

TEST(SettlesFrom, ASweepSettlesWhereEveryColumnHasAndNothingLaterFails) {
  using metric_table_test::cell;
  const std::vector<double> x = {2, 4, 8, 16};
  // Column 0 settles from 4, column 1 from 8; a failure at 4 would not matter then.
  std::vector<da::MetricMeans> sweep = {cell({9, 9}), cell({1.1, 5}, 1), cell({1, 2.1}),
                                        cell({1, 2})};
  EXPECT_DOUBLE_EQ(da::sweepSettlesFrom(x, sweep, 0.1, {0.0, 0.0}), 8.0);
  sweep[2].failed = 1;  // a failure at 8: only the largest size qualifies
  EXPECT_DOUBLE_EQ(da::sweepSettlesFrom(x, sweep, 0.1, {0.0, 0.0}), 16.0);
  sweep[3].failed = 1;  // the largest fails: no settled size
  EXPECT_TRUE(std::isnan(da::sweepSettlesFrom(x, sweep, 0.1, {0.0, 0.0})));
  EXPECT_EQ(da::failedColumn(sweep), (std::vector<double>{0, 1, 1, 1}));
  EXPECT_EQ(da::meanColumn(sweep, 1), (std::vector<double>{9, 5, 2.1, 2}));
  da::test::expectInvalid([&] { da::meanColumn(sweep, 2); }, "meanColumn");
  da::test::expectInvalid([&] { da::sweepSettlesFrom({1.0}, sweep, 0.1, {}); },
                          "sweepSettlesFrom: expected one cell per x, got 4 for 1");
}
