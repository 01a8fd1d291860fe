#pragma once
/// @file
/// SceneOptions: everything about a Simbody scene that is not the controller or the object
/// (fingertips, contact model, integrator, step cap, defects, faults, force limit, stop
/// thresholds), and the integrators it can use.

#include <Eigen/Core>
#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/sim/fingertip_yield.hpp"
#include "deltaarray/sim/termination.hpp"
#include "deltaarray/simbody/contact_force.hpp"

namespace deltaarray::simbody {

/// Simbody integrators that a scene can use.
enum class IntegratorKind {
  kRungeKuttaMerson,    ///< 4th order, error controlled
  kRungeKutta3,         ///< 3rd order, error controlled
  kRungeKuttaFeldberg,  ///< 4/5th order, error controlled
  kSemiExplicitEuler2,  ///< 1st/2nd order semi-explicit Euler, error controlled (default;
                        ///< chosen by measurement, docs/physics.md)
  kVerlet,              ///< 2nd order velocity Verlet, error controlled
};

/// True when @p k is one of the IntegratorKind enumerators (not an out-of-range cast).
inline bool isKnown(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kRungeKuttaMerson:
    case IntegratorKind::kRungeKutta3:
    case IntegratorKind::kRungeKuttaFeldberg:
    case IntegratorKind::kSemiExplicitEuler2:
    case IntegratorKind::kVerlet:
      return true;
  }
  return false;
}

/// Lower-case name of @p k.
inline const char* toString(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kRungeKuttaMerson:
      return "rk_merson";
    case IntegratorKind::kRungeKutta3:
      return "rk3";
    case IntegratorKind::kRungeKuttaFeldberg:
      return "rk_feldberg";
    case IntegratorKind::kSemiExplicitEuler2:
      return "semi_explicit_euler2";
    case IntegratorKind::kVerlet:
      return "verlet";
  }
  return "unknown";
}

/// Everything about the scene that is not the controller or the object. Defaults are chosen
/// by measurement (docs/physics.md).
struct SceneOptions {
  double fingertipRadius = 0.006;  ///< fingertip sphere radius, m
  ContactParams contact;           ///< fingertip-object contact model
  double gravity = 9.81;           ///< m/s^2, along -z
  /// Length of one control tick, s: the interval at which the trajectory is recorded and
  /// statuses are checked. 0.05 s is CoppeliaSim's default time step, so 400 ticks = 20 s.
  double tickLength = 0.05;
  /// The integrator. Semi-explicit Euler 2 at accuracy 0.1 is the fastest setting that is
  /// converged (docs/physics.md): over four 20 s attractor tasks the worst x-y displacement
  /// is within 1.8 % of the 10x tighter run, and a resting object drifts < 0.1 mm in 4 s.
  /// Error-controlled RK methods need accuracy <= 3e-3 for the same resting drift (Simbody
  /// weighs velocity errors in absolute m/s), which costs 3x more.
  IntegratorKind integrator = IntegratorKind::kSemiExplicitEuler2;
  /// Integrator accuracy, in (0, 1): Simbody's `Integrator::setAccuracy` asserts
  /// 0 < accuracy < 1 and aborts the process otherwise (Integrator.cpp:269; the Debian
  /// Simbody keeps its assertions), so 1 itself is rejected by validate().
  double accuracy = 0.1;
  /// Integrator step cap, s. 0 (default): automatic and set before every step, so that no
  /// point of the object moves more than kStepTravel fingertip radii relative to a fingertip
  /// in one step: the smallest of the tick length, the period / kStepsPerPeriod (when the
  /// fingertips move) and kStepTravel r / (peak fingertip speed + |v| + |w| * the object's
  /// bounding radius).
  /// A step that lands in a contact it did not see coming stores elastic energy for free:
  /// with the old cap of one tick (50 ms) an object in flight (the error estimate is zero
  /// without contact) landed up to 1.3 r deep in one step and was thrown, or the state
  /// diverged (docs/physics.md, "Diverged rollouts"). A fixed cap above what the fingertip
  /// motion needs, or a motion that would need more than kMaxStepsPerTick steps per tick, is
  /// refused by ArraySimulator::rollout().
  double maxStepSize = 0.0;
  /// Integrator steps the cap must allow per fingertip cycle.
  static constexpr double kStepsPerPeriod = 20.0;
  /// Largest fingertip travel per capped step, in fingertip radii.
  static constexpr double kStepTravel = 0.25;
  /// Largest number of capped steps per tick before a motion counts as unresolvable.
  static constexpr double kMaxStepsPerTick = 1000.0;
  /// Per-delta z offsets of the bases (the paper's manufacturing defects, Sec. VI), m:
  /// added to the fingertip positions in the scene, unknown to the controller. Empty: none;
  /// otherwise one entry per delta.
  Eigen::VectorXd baseZOffsets;
  /// Faulty deltas (sim/faults.hpp: dead, stuck, weak), unknown to the controller: the scene
  /// moves their fingertips as the faults say instead of as commanded, relative to the
  /// controller's rest points (its `restPoint(int)`), before baseZOffsets and the force limit
  /// apply. Empty (the default): none; otherwise one entry per delta.
  FaultSet faults;
  /// The fingertips' force limit (default: none, the paper's prescribed fingertips). With a
  /// finite limit, rollout() holds back a fingertip whose elastic contact force would exceed
  /// it (docs/physics.md, "Jams against raised walls"); RolloutResult::yieldedSteps counts
  /// the integrator steps after which one was held back.
  FingertipYieldOptions yield;
  /// When a rollout stops (tip angle, penetration bound): the engine-agnostic rules of
  /// sim/termination.hpp.
  TerminationOptions termination;

  /// @throws invalid_argument for any invalid value (see each field).
  void validate(int deltas) const {
    constexpr const char* kWhere = "SceneOptions";
    checkPositive(fingertipRadius, kWhere, "fingertipRadius (m)");
    contact.validate();
    checkNonNegative(gravity, kWhere, "gravity (m/s^2)");
    checkPositive(tickLength, kWhere, "tickLength (s)");
    DELTAARRAY_CHECK(isKnown(integrator),
                     kWhere << ": integrator must be one of the IntegratorKind enumerators "
                            << "(0 to 4), got " << static_cast<int>(integrator));
    DELTAARRAY_CHECK(
        std::isfinite(accuracy) && accuracy > 0.0 && accuracy < 1.0,
        kWhere << ": accuracy must be in (0, 1) (Simbody aborts on 1 or more), got " << accuracy);
    checkNonNegative(maxStepSize, kWhere, "maxStepSize (s)");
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

/// The scene pose control runs in: the defaults at integrator accuracy 1e-2, the cheapest
/// setting measured to match the tight references on rotation and twist scenes (docs/physics.md,
/// "Rotation and twist scenes": at the default 0.1, 6 of 30 scenes show tilts or jumps no
/// tight run shows); it costs about 2x the CPU of the default.
inline SceneOptions poseControlScene() {
  SceneOptions options;
  options.accuracy = 1e-2;
  return options;
}

}  // namespace deltaarray::simbody
