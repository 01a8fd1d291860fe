#pragma once
/// @file
/// The numbers the paper (Sec. VI, its Table I and Sec. VI-B) reports, for the experiments to
/// print beside their own. The paper does not state their unit; we quote them as published
/// and compare them with our errors in delta spacings, never converted.

#include <array>
#include <cstdio>
#include <string>

namespace deltaarray::report::paper {

/// A mean and a standard deviation as published.
struct Reported {
  double mean;
  double stddev;
};

/// "mean ± std" of @p r as published (three decimals).
inline std::string text(const Reported& r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f ± %.3f", r.mean, r.stddev);
  return buf;
}

/// Table I: final error of the ideal attractor, the MLP and the transposed-convolution
/// inverse model (rows, in that order), on the ideal array and with z-defects (columns).
inline constexpr std::array<std::array<Reported, 2>, 3> kTable1 = {{
    {{{0.143, 0.093}, {0.197, 0.076}}},  // attractor
    {{{0.129, 0.011}, {0.124, 0.012}}},  // MLP
    {{{0.114, 0.011}, {0.128, 0.012}}},  // TC
}};

/// Sec. VI-B: the learned hybrid (wall) policy's final error.
inline constexpr Reported kLearnedWalls = {0.418, 0.053};
/// Sec. VI-B: how much lower the continuous-wall variant's error is than the learned walls'.
inline constexpr double kContinuousWallReduction = 0.120;

}  // namespace deltaarray::report::paper
