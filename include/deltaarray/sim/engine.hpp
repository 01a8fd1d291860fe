#pragma once
/// @file
/// The interface a physics engine implements to run the array (deltaarray::simbody is one).

#include <string>

#include "deltaarray/sim/rollout.hpp"

namespace deltaarray {

/// A physics engine bound to one array scene (grid, controller, object, contact model).
///
/// An implementation owns its engine state; it is not thread safe — run parallel rollouts
/// with one engine per thread (see parallelFor()). Contract of rollout():
/// - validates the request and throws invalid_argument for bad input (non-finite start,
///   an object placed off the array or intersecting a fingertip);
/// - starts from the request's pose and velocity at t = 0 (at rest by default), and steps
///   forward;
/// - records one ObjectSample at t = 0 and one at every tick;
/// - stops early with a status (leftArray, tipped, diverged) instead of throwing or
///   producing non-finite numbers; metrics are present only when the status is ok;
/// - gives bit-identical results for identical inputs on the same build.
class ArrayEngine {
 public:
  virtual ~ArrayEngine() = default;

  /// Runs one rollout. @throws invalid_argument for bad requests (see class docs).
  virtual RolloutResult rollout(const RolloutRequest& request) = 0;

  /// Length of one control tick (the interval between recorded samples), s.
  virtual double tickLength() const = 0;

  /// Name of the engine, e.g. "simbody".
  virtual std::string name() const = 0;
};

}  // namespace deltaarray
