#pragma once
/// @file
/// Lifting the object over known stuck-raised fingertips (issue 14, beyond the paper).
///
/// A fingertip stuck above the gait is an obstacle. Two ways past it: steer the object so that
/// its footprint never covers it, or carry the object high enough that its underside clears
/// it. deltaarray lifts over (ControllerOptions::carryHeight), because routing cannot serve
/// every task: on the 8x8 array a 20-cell plate is 4.5 spacings wide and cannot pass a delta
/// near the centre without covering it, and a goal whose footprint covers the stuck delta is
/// reachable by no route. Lifting serves every footprint and every goal as long as the
/// workspace has the headroom: carry height + the gait's top <= the workspace ceiling, which
/// for a fingertip stuck 12 mm up in the default +-15 mm workspace means a gait lift of at most
/// about 1.5 mm (docs/results.md, "Robustness", measures what that costs).
///
/// The object rides on the highest fingertips under it, so over a cycle it sinks to the gait's
/// *support floor*: the lowest, over the phase, of the highest phase group's z. For the 2-phase
/// ellipse (groups half a cycle apart) that is 0, the instant both groups cross mid-height; for
/// 3 phases d2 sin 30 deg; for 4 phases d2 sin 45 deg.

#include <algorithm>
#include <cmath>
#include <limits>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/gait/phase_partition_traits.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/trajectory/cyclic_trajectory_traits.hpp"

namespace deltaarray {

/// The support floor of a gait, m relative to the gait's centre: min over the phase psi of the
/// max over phase groups g of trajectory z(psi + phaseOffset(g)), sampled at @p samples phases
/// (>= 8). The object, carried by the highest fingertips, sinks to it once or more per cycle.
/// @throws invalid_argument for samples < 8 or a non-finite sample.
template <typename Trajectory, typename Partition>
double supportFloor(const Trajectory& trajectory, const Partition& partition, int samples = 720) {
  assertCyclicTrajectory<Trajectory>();
  DELTAARRAY_CHECK(samples >= 8, "supportFloor: samples must be >= 8, got " << samples);
  double floor = std::numeric_limits<double>::infinity();
  for (int k = 0; k < samples; ++k) {
    const double psi = kTwoPi * k / samples;
    double top = -std::numeric_limits<double>::infinity();
    for (int g = 0; g < Partition::kPhases; ++g) {
      const double z = trajectory.sample(psi + partition.phaseOffset(g)).z;
      DELTAARRAY_CHECK(std::isfinite(z), "supportFloor: the trajectory's z at phase "
                                             << psi + partition.phaseOffset(g)
                                             << " rad is not finite");
      top = std::max(top, z);
    }
    floor = std::min(floor, top);
  }
  return floor;
}

/// The carry height (ControllerOptions::carryHeight, m) that keeps a gait with support floor
/// @p floor (supportFloor) at least @p clearance above every fingertip that @p known marks stuck:
/// max over stuck deltas of (offset z) - floor + clearance, or 0 when none stands that high.
/// Only z is considered: a stuck fingertip is assumed to lie under the footprint's path
/// somewhere (its horizontal offset changes nothing: the whole carried plane is raised).
/// Base z offsets (defects) are not known to the controller and not included; leave them in
/// the clearance.
/// @throws invalid_argument for a floor or a clearance outside the position range (+-1 km,
///   core/ranges.hpp) or a negative clearance. With them and the faults' offsets (validated
///   by FaultSet) in that range, the height is finite.
inline double liftOverHeight(const FaultSet& known, double floor, double clearance) {
  constexpr const char* kWhere = "liftOverHeight";
  checkPosition(floor, kWhere, "floor (m)");
  checkNonNegative(clearance, kWhere, "clearance (m)");
  checkPosition(clearance, kWhere, "clearance (m)");
  double height = 0.0;
  for (int i = 0; i < known.size(); ++i)
    if (known.kind(i) == FaultKind::kStuck)
      height = std::max(height, known[i].offset.z() - floor + clearance);
  return height;
}

}  // namespace deltaarray
