#pragma once
/// @file
/// Kinematic bounds on how fast a finger gait can carry an object (docs/gait_speed.md).

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/gait/phase_partition_traits.hpp"
#include "deltaarray/trajectory/cycle_sample.hpp"
#include "deltaarray/trajectory/cyclic_trajectory_traits.hpp"

namespace deltaarray {

/// Speeds along the push direction that a gait's fingertips allow, m/s (docs/gait_speed.md).
///
/// With v_g(t) = stroke * omega * h'(psi(t) + phi_g) the forward speed of group g:
/// - fastestGroupMean = <max_g v_g(t)>, the time average over a cycle of the fastest group's
///   forward speed. Bound (a): an object that always rests on some fingertip and does not slip
///   relative to the group carrying it moves at the carrying group's speed at every instant,
///   so its mean forward speed is at most this. It depends on x/y and the partition only.
/// - highestGroupMean = <v_{g*(t)}(t)>, g*(t) = argmax_g z(psi + phi_g): the mean speed of
///   the highest group. A flat, rigid object that rests on the highest fingertips and does not
///   slip moves at this speed (the kinematic prediction). It equals fastestGroupMean when the
///   highest group is always the fastest, as for the ellipse.
/// - peakSpeed = max_t max_g v_g(t). Bound (b): friction from a fingertip only pulls the
///   object towards that fingertip's velocity, so no object that is carried or thrown by
///   level contacts moves faster on average than the fastest fingertip ever does.
struct GaitSpeedBounds {
  double fastestGroupMean = 0.0;  ///< bound (a), m/s
  double highestGroupMean = 0.0;  ///< speed of the highest group, time average, m/s
  double peakSpeed = 0.0;         ///< bound (b), m/s
  /// Fraction of the cycle in which the highest group is also (within 1e-9 m/s) the fastest.
  double highestIsFastestFraction = 0.0;
};

/// Computes GaitSpeedBounds of @p trajectory run by the groups of @p partition.
///
/// The cycle is sampled at @p samples midpoints psi_k = 2 pi (k + 1/2) / samples (midpoint
/// rule; for the ellipse the averages are exact to O(samples^-2)).
/// @param trajectory a CyclicTrajectory (its period sets omega = 2 pi / period).
/// @param partition a PhasePartition (kPhases groups, phaseOffset(g) in rad).
/// @param stroke horizontal half-amplitude used by the controller, m (>= 0; the controller
///   caps it at trajectory.stroke(), which is used when it is empty).
/// @param samples number of phase samples over one cycle (>= 16).
/// @throws invalid_argument for a negative or non-finite stroke, or samples < 16.
template <typename Trajectory, typename Partition>
GaitSpeedBounds gaitSpeedBounds(const Trajectory& trajectory, const Partition& partition,
                                std::optional<double> stroke = std::nullopt, int samples = 4096) {
  static_assert(is_cyclic_trajectory_v<Trajectory>,
                "deltaarray: gaitSpeedBounds needs a CyclicTrajectory: it needs sample(psi), "
                "period(), stroke() (see deltaarray/trajectory/cyclic_trajectory_traits.hpp)");
  static_assert(is_phase_partition_v<Partition>,
                "deltaarray: gaitSpeedBounds needs a PhasePartition: it needs kPhases and "
                "phaseOffset(g) (see deltaarray/gait/phase_partition_traits.hpp)");
  const double h = stroke.value_or(trajectory.stroke());
  checkNonNegative(h, "gaitSpeedBounds", "stroke (m)");
  DELTAARRAY_CHECK(samples >= 16, "gaitSpeedBounds: samples must be >= 16, got " << samples);
  const double omega = kTwoPi / trajectory.period();
  constexpr int kGroups = Partition::kPhases;
  GaitSpeedBounds out;
  out.peakSpeed = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < samples; ++k) {
    const double psi = kTwoPi * (k + 0.5) / samples;
    double fastest = -std::numeric_limits<double>::infinity();
    double highestZ = -std::numeric_limits<double>::infinity(), highestV = 0.0;
    for (int g = 0; g < kGroups; ++g) {
      const CycleSample s = trajectory.sample(psi + partition.phaseOffset(g));
      const double v = h * omega * s.dh;
      fastest = std::max(fastest, v);
      if (s.z > highestZ) highestZ = s.z, highestV = v;
    }
    out.fastestGroupMean += fastest;
    out.highestGroupMean += highestV;
    out.peakSpeed = std::max(out.peakSpeed, fastest);
    if (highestV >= fastest - 1e-9) out.highestIsFastestFraction += 1.0;
  }
  out.fastestGroupMean /= samples;
  out.highestGroupMean /= samples;
  out.highestIsFastestFraction /= samples;
  return out;
}

}  // namespace deltaarray
