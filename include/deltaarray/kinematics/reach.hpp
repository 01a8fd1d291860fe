#pragma once
/// @file
/// The outcome of a kinematics query: a status, never a sentinel number.
///
/// Every inverse, forward and Jacobian call in deltaarray::kinematics returns a Reach and
/// writes its numeric output only when the status is Reach::kOk, so an unreachable setpoint
/// can never turn into a joint command such as -42 or NaN.

#include <cstdint>
#include <ostream>

namespace deltaarray {

/// Why a kinematics query succeeded or failed.
enum class Reach : std::uint8_t {
  kOk = 0,          ///< solved; the output was written
  kOutOfReach = 1,  ///< no real solution: a leg cannot span the distance (beyond the workspace)
  kJointLimit = 2,  ///< a solution exists, but a joint angle or carriage is outside its limits
  kSingular = 3,    ///< at or past a parallel (type II) singularity / the other assembly mode
};

/// The name of @p r as a snake_case token, e.g. "out_of_reach" (every toString of the
/// library names an enumerator this way, so that it can stand in a file and be parsed back).
inline const char* toString(Reach r) {
  switch (r) {
    case Reach::kOk:
      return "ok";
    case Reach::kOutOfReach:
      return "out_of_reach";
    case Reach::kJointLimit:
      return "joint_limit";
    case Reach::kSingular:
      return "singular";
  }
  return "unknown";
}

/// Streams toString(@p r).
inline std::ostream& operator<<(std::ostream& os, Reach r) {
  return os << toString(r);
}

/// True when @p r is Reach::kOk.
constexpr bool ok(Reach r) {
  return r == Reach::kOk;
}

}  // namespace deltaarray
