#pragma once
/// @file
/// Force-limited fingertips, engine-agnostic: a fingertip whose contact would press harder
/// than its actuators can is pushed back (it yields along the contact normal) and returns to
/// its setpoint at a bounded speed once the obstruction is gone.
///
/// Why: a prescribed fingertip has no force limit. When a plate lifted onto raised wall
/// fingertips is pressed sideways by a moving fingertip beside its footprint, the moving
/// fingertip drives into the side face with nothing to stop it (measured in hybrid_walls'
/// dataset: 1.1 -> 3.5 -> 5.2 mm deep in three ticks, 22 -> 114 N, until the penetration
/// bound ends the rollout as `diverged`; docs/physics.md, "Jams against raised walls"). A real
/// delta's motors stall at a finite force; this model is that stall, quasi-statically.

#include <cmath>
#include <limits>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/contact_geometry.hpp"
#include "deltaarray/sim/object.hpp"

namespace deltaarray {

/// The fingertips' force limit and how fast a yielded fingertip returns to its setpoint.
struct FingertipYieldOptions {
  /// Largest elastic contact force one fingertip exerts, N; infinity: never yields (the
  /// fingertips follow their setpoints whatever the force, as prescribed joints do).
  double maxForce = std::numeric_limits<double>::infinity();
  /// Speed at which a yielded fingertip moves back towards its setpoint, m/s (> 0).
  double recoverySpeed = 0.05;

  /// @throws invalid_argument for maxForce <= 0 or NaN, or recoverySpeed not finite and > 0.
  void validate() const {
    DELTAARRAY_CHECK(maxForce > 0.0,
                     "FingertipYieldOptions: maxForce must be > 0 N (infinity: "
                     "no limit), got "
                         << maxForce);
    checkPositive(recoverySpeed, "FingertipYieldOptions", "recoverySpeed (m/s)");
  }
  /// True when fingertips can yield at all.
  bool limited() const { return std::isfinite(maxForce); }
};

/// Moves every fingertip's yield offset (rows of @p offsets, world frame, m, added to the
/// setpoints) so that no fingertip presses deeper than @p yieldDepth into the object, after
/// first letting each offset shrink towards zero by @p recoveryStep (m). Returns true when
/// some offset changed.
///
/// @param spec the object; @p R, @p p its orientation and centre (world frame).
/// @param setpoints fingertip-centre setpoints, one row per fingertip, world frame, m.
/// @param radius fingertip sphere radius, m.
/// @param yieldDepth the penetration at which the elastic force reaches the limit, m: the
///   engine's depthAtForce(maxForce) when it has one (sim/physics_engine.hpp), else the
///   world's Hunt-Crossley f = k x^{3/2} gives (maxForce / k)^{2/3}.
///
/// Moving a sphere along its contact normal changes its depth one for one (the normal joins
/// the closest surface point to the centre), so one correction lands exactly at yieldDepth.
inline bool yieldFingertips(const ObjectSpec& spec, const Mat3& R, const Vec3& p,
                            const PointMatrix& setpoints, double radius, double yieldDepth,
                            double recoveryStep, PointMatrix& offsets) {
  bool changed = false;
  for (Eigen::Index i = 0; i < setpoints.rows(); ++i) {
    Vec3 d = offsets.row(i).transpose();
    const double len = d.norm();
    if (len > 0.0) {
      d *= len > recoveryStep ? 1.0 - recoveryStep / len : 0.0;
      changed = true;
    }
    const Vec3 local = R.transpose() * (setpoints.row(i).transpose() + d - p);
    const SphereContact c = sphereObjectContact(spec, local, radius);
    if (c.touching && c.depth > yieldDepth) {
      d += (c.depth - yieldDepth) * (R * c.normal);
      changed = true;
    }
    offsets.row(i) = d.transpose();
  }
  return changed;
}

}  // namespace deltaarray
