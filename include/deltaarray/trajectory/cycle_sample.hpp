#pragma once
/// @file
/// CycleSample, one point of a fingertip cycle, and TipState. The CyclicTrajectory interface
/// that returns CycleSamples is in deltaarray/trajectory/cyclic_trajectory_traits.hpp, and
/// tipState() in deltaarray/trajectory/tip_state.hpp.

#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// One point of a fingertip cycle, in the delta's push frame, as a function of the phase
/// psi (rad, period 2 pi).
///
/// The horizontal motion is `stroke * h(psi)` along the push direction u: h is dimensionless
/// in [-1, 1], and the controller chooses the stroke (m) from the field. The vertical motion
/// z(psi) is in metres above the rest height. Derivatives are with respect to psi; multiply
/// by omega = 2 pi / period (and omega^2) for time derivatives.
struct CycleSample {
  double h = 0.0;    ///< horizontal displacement per unit stroke, [-1, 1]
  double dh = 0.0;   ///< dh / dpsi
  double ddh = 0.0;  ///< d^2 h / dpsi^2
  double z = 0.0;    ///< height above rest, m
  double dz = 0.0;   ///< dz / dpsi, m / rad
  double ddz = 0.0;  ///< d^2 z / dpsi^2, m / rad^2
};

/// A fingertip position, velocity and acceleration (m, m/s, m/s^2).
struct TipState {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 a = Vec3::Zero();
};

}  // namespace deltaarray
