#pragma once
/// @file
/// Umbrella header of the kinematics module: rotary and linear delta robots (inverse and
/// forward kinematics, Jacobian, singularity measure), the DeltaRobot interface, workspace
/// queries, array-wide joint commands, manufacturing defects, and RobotWorkspace for the
/// controller's clamping. Conventions: docs/kinematics.md.

#include "deltaarray/kinematics/array_kinematics.hpp"
#include "deltaarray/kinematics/defects.hpp"
#include "deltaarray/kinematics/delta_robot_traits.hpp"
#include "deltaarray/kinematics/linear_delta.hpp"
#include "deltaarray/kinematics/reach.hpp"
#include "deltaarray/kinematics/robot_workspace.hpp"
#include "deltaarray/kinematics/rotary_delta.hpp"
#include "deltaarray/kinematics/workspace.hpp"

namespace deltaarray {
/// Array kinematics of rotary deltas.
using RotaryDeltaArray = ArrayKinematics<RotaryDelta>;
/// Array kinematics of linear deltas.
using LinearDeltaArray = ArrayKinematics<LinearDelta>;
}  // namespace deltaarray
