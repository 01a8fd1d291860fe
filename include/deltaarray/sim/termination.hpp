#pragma once
/// @file
/// When a rollout stops, engine-agnostic: the rules that turn one recorded sample of the
/// object into a RolloutStatus (left the array, tipped over, fell below the fingertips,
/// penetrated too deep). An engine steps and samples; it asks checkTermination() after every
/// tick, so a second engine applies the same rules without copying them.

#include <cmath>
#include <optional>
#include <string>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object_trajectory.hpp"
#include "deltaarray/sim/rollout.hpp"

namespace deltaarray {

/// Thresholds of the stop rules.
struct TerminationOptions {
  /// The object counts as tipped when its z axis leans more than this from world z, rad.
  double tipAngle = kPi / 3.0;
  /// A penetration deeper than this fraction of the fingertip radius means divergence.
  double maxPenetrationFraction = 0.75;

  /// @throws invalid_argument for tipAngle outside (0, pi] or maxPenetrationFraction not
  ///   finite and > 0.
  void validate() const {
    DELTAARRAY_CHECK(std::isfinite(tipAngle) && tipAngle > 0.0 && tipAngle <= kPi,
                     "TerminationOptions: tipAngle must be in (0, pi], got " << tipAngle);
    DELTAARRAY_CHECK(std::isfinite(maxPenetrationFraction) && maxPenetrationFraction > 0.0,
                     "TerminationOptions: maxPenetrationFraction must be finite and > 0, got "
                         << maxPenetrationFraction);
  }
};

/// What the scene around the sample looked like at its time.
struct TerminationContext {
  Box2 arrayBounds;               ///< the array's bounds (world x, y), m
  double lowestFingertipZ = 0.0;  ///< lowest fingertip-centre z at the sample's time, m
  double fingertipRadius = 0.0;   ///< m
  double maxPenetration = 0.0;    ///< deepest fingertip-object overlap at that time, m
};

/// Why a rollout stops.
struct Termination {
  RolloutStatus status = RolloutStatus::kOk;
  std::string message;
};

/// The first stop rule that @p sample breaks, in this order: penetration beyond
/// maxPenetrationFraction x fingertip radius (`kDiverged`: the contact was not resolved),
/// centre off the array (`kLeftArray`), z axis leaning beyond tipAngle (`kTipped`), centre
/// more than a fingertip radius below the lowest fingertip centre (`kTipped`: it fell
/// between or off them). Empty when the rollout goes on. A non-finite sample is the
/// engine's to report (as `kDiverged`) before it asks.
inline std::optional<Termination> checkTermination(const ObjectSample& sample,
                                                   const TerminationContext& context,
                                                   const TerminationOptions& options) {
  const double maxPen = options.maxPenetrationFraction * context.fingertipRadius;
  if (context.maxPenetration > maxPen)
    return Termination{RolloutStatus::kDiverged,
                       "penetration " + std::to_string(context.maxPenetration) +
                           " m exceeds the bound " + std::to_string(maxPen) + " m"};
  if (!context.arrayBounds.contains(sample.position.head<2>()))
    return Termination{RolloutStatus::kLeftArray, "the object's centre left the array"};
  if (sample.orientation.toRotationMatrix()(2, 2) < std::cos(options.tipAngle))
    return Termination{RolloutStatus::kTipped, "the object tipped over"};
  if (sample.position.z() < context.lowestFingertipZ - context.fingertipRadius)
    return Termination{RolloutStatus::kTipped, "the object fell below the fingertips"};
  return std::nullopt;
}

}  // namespace deltaarray
