#pragma once
/// @file
/// ArrayEngine: a simulator bound to one array scene, behind a virtual interface, for code
/// that picks the physics engine at run time. deltaarray::ArraySimulator<Controller, Engine>
/// (sim/simulator.hpp) implements it for every physics engine; a physics engine itself
/// implements the compile-time interface of sim/physics_engine.hpp.

#include <string>

#include "deltaarray/sim/rollout.hpp"

namespace deltaarray {

/// A simulator bound to one array scene (grid, controller, world).
///
/// An implementation owns its engine state; it is not thread safe — run parallel rollouts
/// with one per thread (see RolloutWorkers). Contract of rollout():
/// - validates the request and throws invalid_argument for bad input (non-finite start,
///   an object placed off the array or intersecting a fingertip, a start or fingertip
///   motion the engine cannot resolve);
/// - starts from the request's pose and velocity at t = 0 (at rest by default), and steps
///   forward;
/// - records one ObjectSample at t = 0 and one at every tick;
/// - stops early with a status (RolloutStatus: left_array, tipped, diverged, tunnelled,
///   stopped) instead of throwing or producing non-finite numbers; metrics are present only
///   when the status is ok;
/// - gives bit-identical results for identical inputs on the same build.
class ArrayEngine {
 public:
  virtual ~ArrayEngine() = default;

  /// Runs one rollout. @throws invalid_argument for bad requests (see class docs).
  virtual RolloutResult rollout(const RolloutRequest& request) = 0;

  /// Length of one control tick (the interval between recorded samples), s.
  virtual double tickLength() const = 0;

  /// Name of the physics engine, as the command line spells it (e.g. "simbody").
  virtual std::string name() const = 0;
};

}  // namespace deltaarray
