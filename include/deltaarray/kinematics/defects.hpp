#pragma once
/// @file
/// Manufacturing defects of a delta array and the paper's defect model.
///
/// A defect is known (measured by calibration) or unknown (simulated hardware error). Give
/// known defects to ArrayKinematics, which then compensates them exactly; simulate unknown
/// ones by commanding with a nominal ArrayKinematics and evaluating the true fingertips with a
/// second ArrayKinematics that holds the defects (see docs/kinematics.md).

#include <cstdint>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// Per-delta defects of an array of N deltas.
struct DeltaDefects {
  /// N x 3: displacement of each delta's base (its robot frame origin) from the nominal
  /// position, world axes, m. The paper's model fills the z column only.
  PointMatrix baseOffset;
  /// N x 3: joint offset of each actuator: actual joint = command + offset (rad for a rotary
  /// delta, e.g. a horn mounted a spline tooth off; m for a linear delta, e.g. a carriage
  /// homed off its switch).
  PointMatrix actuatorOffset;

  /// No defects for @p n deltas. @throws invalid_argument when n < 0.
  static DeltaDefects none(int n) {
    DELTAARRAY_CHECK(n >= 0, "DeltaDefects::none: number of deltas must be >= 0, got " << n);
    return {PointMatrix::Zero(n, 3), PointMatrix::Zero(n, 3)};
  }

  /// Number of deltas.
  int size() const { return static_cast<int>(baseOffset.rows()); }

  /// Checks that both matrices are @p n x 3 and finite.
  /// @throws invalid_argument naming @p where otherwise.
  void validate(int n, const char* where) const {
    checkShape(baseOffset, n, 3, where, "DeltaDefects::baseOffset");
    checkShape(actuatorOffset, n, 3, where, "DeltaDefects::actuatorOffset");
    checkAllFinite(baseOffset, where, "DeltaDefects::baseOffset (m)");
    checkAllFinite(actuatorOffset, where, "DeltaDefects::actuatorOffset");
  }
};

namespace detail {
// Uniform on the open interval (-h, h) (h > 0): Rng::uniform's [lo, hi) minus lo itself.
inline double uniformOpen(Rng& rng, double h) {
  for (;;) {
    const double u = rng.uniform01();
    if (u > 0.0) return -h + 2.0 * h * u;
  }
}
}  // namespace detail

/// The paper's manufacturing-error model (Sec. VI): a constant z offset of each delta's base,
/// uniform in (-d2/4, d2/4), d2 the minor half-axis of the baseline gait ellipse (the paper
/// says "minor diameter"; z(t) = d2 sin(.) makes d2 the half-axis). Draw i comes from the
/// seeded stream in order, so the same seed gives the same offsets for every N >= i.
/// @param n number of deltas (>= 0). @param d2 vertical ellipse amplitude, m (> 0).
/// @return n x 3 base offsets with x = y = 0, m.
/// @throws invalid_argument when n < 0 or d2 is not finite and > 0.
inline PointMatrix drawBaseZOffsets(int n, double d2, std::uint64_t seed) {
  DELTAARRAY_CHECK(n >= 0, "drawBaseZOffsets: number of deltas must be >= 0, got " << n);
  checkPositive(d2, "drawBaseZOffsets", "d2 (m)");
  Rng rng(seed);
  PointMatrix out = PointMatrix::Zero(n, 3);
  for (int i = 0; i < n; ++i)
    out(i, 2) = detail::uniformOpen(rng, 0.25 * d2);
  return out;
}

/// Independent actuator offsets, uniform in (-halfWidth, halfWidth) (rad or m).
/// @return n x 3. @throws invalid_argument when n < 0 or halfWidth is not finite and > 0.
inline PointMatrix drawActuatorOffsets(int n, double halfWidth, std::uint64_t seed) {
  DELTAARRAY_CHECK(n >= 0, "drawActuatorOffsets: number of deltas must be >= 0, got " << n);
  checkPositive(halfWidth, "drawActuatorOffsets", "halfWidth");
  Rng rng(seed);
  PointMatrix out(n, 3);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      out(i, k) = detail::uniformOpen(rng, halfWidth);
  return out;
}

/// The paper's defects for @p n deltas: drawBaseZOffsets(n, d2, seed), no actuator offsets.
inline DeltaDefects paperZDefects(int n, double d2, std::uint64_t seed) {
  DeltaDefects d = DeltaDefects::none(n);
  d.baseOffset = drawBaseZOffsets(n, d2, seed);
  return d;
}

}  // namespace deltaarray
