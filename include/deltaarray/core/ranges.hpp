#pragma once
/// @file
/// The physical ranges of the quantities the library takes, and their checks.
///
/// A finite number can still be far outside anything a delta array meets: a waypoint at
/// 1e308 m or a measurement 1e200 s after the last one is finite, but the first subtraction
/// or square of it overflows, and the NaN or infinity that comes out is passed along as if it
/// were a command. Rather than guard every such operation, every entry point that takes a
/// position, a time or a speed refuses one outside the range below with a named
/// deltaarray::invalid_argument. The ranges are generous on purpose (a delta array spans
/// decimetres, a task lasts seconds): they exclude only values that are unit errors or
/// garbage, and within them every formula of the library stays finite in double precision.

#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"

namespace deltaarray {

/// @name Physical ranges
/// @{

/// Largest |coordinate| of a position, m (1 km): world x, y, z of an object, a goal, a
/// waypoint; a fingertip offset; a height. Arrays are decimetres wide; a kilometre is a
/// unit error, and differences and squares of coordinates within it cannot overflow.
inline constexpr double kMaxPositionM = 1e3;

/// Largest |time|, s (3.2e7 s, about a year): a waypoint time, a measurement's capture or
/// arrival time, the time a field is set to. Tasks last seconds to hours.
inline constexpr double kMaxTimeS = 3.2e7;

/// Shortest time step between two times the library divides by, s (1 ns): consecutive
/// waypoint times, a probe's draw interval. With positions within kMaxPositionM and times
/// within kMaxTimeS, a rate over such a step stays finite (at most 2.9e12 m/s), and a time
/// divided by it stays within a 64-bit integer (3.2e16 steps).
inline constexpr double kMinTimeStepS = 1e-9;

/// Largest speed of a simulated object or a commanded delta, m/s (10 m/s). Delta fingertips
/// move at decimetres per second (the gaits' 2 pi d1 / period: 0.1-0.13 m/s); an object thrown
/// at 10 m/s crosses a 0.3 m array in 30 ms, within the first control tick, so a faster start
/// describes nothing the array can act on.
inline constexpr double kMaxSpeedMps = 10.0;
/// @}

/// @name Checks of physical quantities
/// Each names the calling function (@p where) and the quantity (@p what) in its message, as
/// the checks of error.hpp.
/// @{

/// True when @p value is a coordinate within the position range (finite, |value| <= 1 km).
inline bool isPositionInRange(double value) {
  return std::isfinite(value) && std::abs(value) <= kMaxPositionM;
}

/// True when @p t is a time within the time range (finite, |t| <= kMaxTimeS).
inline bool isTimeInRange(double t) {
  return std::isfinite(t) && std::abs(t) <= kMaxTimeS;
}

/// Requires @p value (m) within [-kMaxPositionM, kMaxPositionM]. A non-finite value gets
/// checkFinite()'s message, a finite one outside the range names the range.
inline void checkPosition(double value, const char* where, const char* what) {
  checkFinite(value, where, what);
  DELTAARRAY_CHECK(isPositionInRange(value),
                   where << ": " << what << " must be within +-" << kMaxPositionM
                         << " m (the library's position range, core/ranges.hpp), got " << value);
}

/// Requires every coefficient of an Eigen expression (m) within the position range.
template <typename Derived>
void checkPositions(const Derived& m, const char* where, const char* what) {
  checkAllFinite(m, where, what);
  for (long j = 0; j < static_cast<long>(m.cols()); ++j) {
    for (long i = 0; i < static_cast<long>(m.rows()); ++i) {
      DELTAARRAY_CHECK(isPositionInRange(static_cast<double>(m(i, j))),
                       where << ": " << what << " must be within +-" << kMaxPositionM
                             << " m (the library's position range, core/ranges.hpp), got "
                             << m(i, j) << " at (" << i << ", " << j << ")");
    }
  }
}

/// Requires @p pose finite, with x and y (m) within the position range (any finite heading
/// is exact under wrapAngle).
inline void checkPose(const Pose2& pose, const char* where, const char* what) {
  DELTAARRAY_CHECK(pose.isFinite(), where << ": " << what << " must be finite, got " << pose);
  DELTAARRAY_CHECK(isPositionInRange(pose.x) && isPositionInRange(pose.y),
                   where << ": " << what << " must have x and y within +-" << kMaxPositionM
                         << " m (the library's position range, core/ranges.hpp), got " << pose);
}

/// Requires @p t (s) within [-kMaxTimeS, kMaxTimeS].
inline void checkTime(double t, const char* where, const char* what) {
  checkFinite(t, where, what);
  DELTAARRAY_CHECK(isTimeInRange(t), where << ": " << what << " must be within +-" << kMaxTimeS
                                           << " s (about a year: the library's time range, "
                                              "core/ranges.hpp), got "
                                           << t);
}

/// Requires @p speed (m/s) finite and within [0, kMaxSpeedMps].
inline void checkSpeed(double speed, const char* where, const char* what) {
  DELTAARRAY_CHECK(std::isfinite(speed) && speed >= 0.0 && speed <= kMaxSpeedMps,
                   where << ": " << what << " must be within [0, " << kMaxSpeedMps
                         << "] m/s (the library's speed range, core/ranges.hpp), got " << speed);
}
/// @}

}  // namespace deltaarray
