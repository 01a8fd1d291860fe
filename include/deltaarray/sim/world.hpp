#pragma once
/// @file
/// World: the engine-agnostic description of what is simulated: the object, the fingertips
/// and their contact with it as physical quantities, gravity, the tick, the array's defects
/// and faults, the fingertips' force limit and the stop rules. Every physics engine builds
/// the same world from it (sim/physics_engine.hpp); an engine's own knobs (integrator,
/// accuracy, timestep, solver) are in its Options, never here.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/sim/fingertip_yield.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/termination.hpp"

namespace deltaarray {

/// The fingertip-object contact as physical quantities.
///
/// Normal force (Hunt & Crossley 1975):
///   f_n = k x^{3/2} (1 + 3/2 c xdot),  clamped at >= 0,
/// with penetration x (m) and penetration rate xdot (m/s); for a Hertz sphere on a flat,
/// k = 4/3 E* sqrt(R). Friction opposes the tangential slip velocity v_t; it is static
/// friction up to the transition velocity v_tr and dynamic friction beyond it. An engine
/// maps these to its own contact parameters and documents the mapping and what it measured
/// (docs/physics.md).
struct ContactModel {
  double stiffness = 2.0e5;          ///< k, N / m^{3/2}
  double dissipation = 2.0;          ///< c, s / m
  double staticFriction = 0.6;       ///< mu_s (>= dynamicFriction)
  double dynamicFriction = 0.6;      ///< mu_d (>= 0)
  double transitionVelocity = 0.01;  ///< slip speed v_tr where friction saturates, m/s

  /// @throws invalid_argument for non-finite values, k <= 0, c < 0, mu_d < 0,
  ///   mu_s < mu_d or v_tr <= 0.
  void validate() const {
    constexpr const char* kWhere = "ContactModel";
    checkPositive(stiffness, kWhere, "stiffness (N/m^1.5)");
    checkNonNegative(dissipation, kWhere, "dissipation (s/m)");
    checkNonNegative(dynamicFriction, kWhere, "dynamicFriction");
    checkFinite(staticFriction, kWhere, "staticFriction");
    DELTAARRAY_CHECK(staticFriction >= dynamicFriction,
                     kWhere << ": staticFriction must be >= dynamicFriction (" << dynamicFriction
                            << "), got " << staticFriction);
    checkPositive(transitionVelocity, kWhere, "transitionVelocity (m/s)");
  }
};

/// Everything simulated that is not the controller. Defaults are the measured scene of
/// docs/physics.md.
///
/// Several parts (issue 28): `object` is part 0 and `otherParts` the parts beside it, part k
/// >= 1 being otherParts[k - 1]; they touch each other by `partContact`. Every part is a free
/// body of its own; the rollout protocol refuses such a world on an engine that holds one part
/// (ArraySimulator's constructor; is_multi_part_engine, sim/physics_engine.hpp).
struct World {
  ObjectSpec object = ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);  ///< the carried object: part 0
  /// The parts carried beside object (default: none): part k >= 1 is otherParts[k - 1].
  std::vector<ObjectSpec> otherParts;
  /// The contact between two parts (their side faces, or a part pushed onto another): the
  /// same law as the fingertips' (ContactModel).
  ContactModel partContact;
  /// A constant force on each part at its centre of mass, world frame, N: a pusher, or a
  /// test's load. Empty (the default): none; otherwise one entry per part (partCount()).
  std::vector<Vec3> appliedForces;
  double fingertipRadius = 0.006;  ///< fingertip sphere radius, m
  ContactModel contact;            ///< fingertip-object contact
  double gravity = 9.81;           ///< m/s^2, along -z
  /// Length of one control tick, s: the interval at which the trajectory is recorded and
  /// statuses are checked. 0.05 s is CoppeliaSim's default time step, so 400 ticks = 20 s.
  double tickLength = 0.05;
  /// Per-delta z offsets of the bases (the paper's manufacturing defects, Sec. VI), m: added
  /// to the fingertip positions, unknown to the controller. Empty: none; otherwise one entry
  /// per delta.
  Eigen::VectorXd baseZOffsets;
  /// Faulty deltas (sim/faults.hpp: dead, stuck, weak), unknown to the controller, relative
  /// to the controller's rest points; applied before baseZOffsets and the force limit.
  FaultSet faults;
  /// The fingertips' force limit (default: none, the paper's prescribed fingertips).
  FingertipYieldOptions yield;
  /// When a rollout stops (tip angle, penetration bound).
  TerminationOptions termination;

  /// The number of parts: 1 + otherParts.size().
  int partCount() const { return 1 + static_cast<int>(otherParts.size()); }
  /// Part @p k (0: object). @throws invalid_argument for k outside [0, partCount()).
  const ObjectSpec& part(int k) const {
    checkIndex(k, partCount(), "World::part", "part index");
    return k == 0 ? object : otherParts[static_cast<std::size_t>(k - 1)];
  }

  /// @throws invalid_argument for any invalid value (see each field), baseZOffsets and
  ///   faults not sized for @p deltas, or appliedForces neither empty nor one finite force per
  ///   part.
  void validate(int deltas) const {
    constexpr const char* kWhere = "World";
    object.validate();
    for (const ObjectSpec& other : otherParts)
      other.validate();
    partContact.validate();
    DELTAARRAY_CHECK(appliedForces.empty() || static_cast<int>(appliedForces.size()) == partCount(),
                     kWhere << ": appliedForces must be empty or have one entry per part ("
                            << partCount() << "), got " << appliedForces.size());
    for (const Vec3& f : appliedForces)
      checkAllFinite(f, kWhere, "appliedForces (N)");
    checkPositive(fingertipRadius, kWhere, "fingertipRadius (m)");
    contact.validate();
    checkNonNegative(gravity, kWhere, "gravity (m/s^2)");
    checkPositive(tickLength, kWhere, "tickLength (s)");
    DELTAARRAY_CHECK(baseZOffsets.size() == 0 || baseZOffsets.size() == deltas,
                     kWhere << ": baseZOffsets must be empty or have one entry per delta ("
                            << deltas << "), got " << baseZOffsets.size()
                            << " (hint: the grid of the controller does not match)");
    if (baseZOffsets.size() > 0) checkAllFinite(baseZOffsets, kWhere, "baseZOffsets (m)");
    faults.validate(deltas, kWhere);
    yield.validate();
    termination.validate();
  }
};

}  // namespace deltaarray
