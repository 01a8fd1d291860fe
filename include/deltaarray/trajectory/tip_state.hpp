#pragma once
/// @file
/// tipState: one delta's fingertip state along any CyclicTrajectory.

#include "deltaarray/core/types.hpp"
#include "deltaarray/trajectory/cycle_sample.hpp"
#include "deltaarray/trajectory/cyclic_trajectory_traits.hpp"

namespace deltaarray {

/// Full fingertip state of a cyclic trajectory at time @p t (s) for a delta whose phase
/// offset is @p phi (rad), pushing along unit direction @p u with stroke @p stroke (m).
/// Offsets are from the rest point. Used by tests and by anyone who wants one delta's path.
template <typename Trajectory>
TipState tipState(const Trajectory& traj, double t, double phi, const Vec2& u, double stroke) {
  assertCyclicTrajectory<Trajectory>();
  const double w = kTwoPi / traj.period();
  const CycleSample s = traj.sample(phi + w * t);
  TipState out;
  out.p << stroke * s.h * u, s.z;
  out.v << stroke * s.dh * w * u, s.dz * w;
  out.a << stroke * s.ddh * w * w * u, s.ddz * w * w;
  return out;
}

}  // namespace deltaarray
