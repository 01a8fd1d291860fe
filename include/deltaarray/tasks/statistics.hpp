#pragma once
/// @file
/// Summaries of per-task errors, with failed tasks counted apart.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"

namespace deltaarray {

/// Mean, sample standard deviation and range of the finite values; failures counted apart.
struct ErrorSummary {
  int count = 0;   ///< values summarised
  int failed = 0;  ///< tasks whose rollout failed (not averaged in)
  double mean = std::numeric_limits<double>::quiet_NaN();
  double stddev = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();
};

/// Summarises @p values; @p failed is the number of tasks that produced no value.
/// With fewer than two values the standard deviation stays NaN (unknown, not zero).
inline ErrorSummary summarize(std::vector<double> values, int failed = 0) {
  ErrorSummary s;
  s.failed = failed;
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0;
  for (double v : values)
    sum += v;
  s.mean = sum / s.count;
  if (s.count > 1) {
    double ss = 0;
    for (double v : values)
      ss += (v - s.mean) * (v - s.mean);
    s.stddev = std::sqrt(ss / (s.count - 1));
  }
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  s.median = s.count % 2 ? values[static_cast<std::size_t>(s.count / 2)]
                         : 0.5 * (values[static_cast<std::size_t>(s.count / 2 - 1)] +
                                  values[static_cast<std::size_t>(s.count / 2)]);
  return s;
}

/// Where a sequence settles: the first x[k] from which every value up to the last is finite
/// and within max(@p relTol |v_last|, @p absTol) of the last value; NaN if the last value is
/// not finite (it never settles). E.g. the object size from which a metric stops changing.
/// @throws invalid_argument for empty or mismatched inputs, or negative tolerances.
inline double settlesFrom(const std::vector<double>& x, const std::vector<double>& v, double relTol,
                          double absTol) {
  DELTAARRAY_CHECK(!x.empty() && x.size() == v.size(),
                   "settlesFrom: expected x and v of one non-zero length, got "
                       << x.size() << " and " << v.size());
  DELTAARRAY_CHECK(relTol >= 0.0 && absTol >= 0.0,
                   "settlesFrom: tolerances must be >= 0, got " << relTol << " and " << absTol);
  const double last = v.back(), tol = std::max(relTol * std::abs(last), absTol);
  double from = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = v.size(); k-- > 0;) {
    if (!std::isfinite(v[k]) || !(std::abs(v[k] - last) <= tol)) break;
    from = x[k];
  }
  return from;
}

/// "mean ± std" of @p s scaled by @p scale (e.g. 1 / spacing for delta spacings), with
/// @p digits decimals; "nan" where a value is unknown.
inline std::string meanStd(const ErrorSummary& s, double scale = 1.0, int digits = 3) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f", digits, s.mean * scale, digits, s.stddev * scale);
  return buf;
}

}  // namespace deltaarray
