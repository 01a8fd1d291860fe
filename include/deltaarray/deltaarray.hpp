#pragma once
/// @file
/// deltaarray for controlling an array (Eigen only): the grids, phase partitions, fingertip
/// trajectories, velocity fields, delta kinematics and the control module (controller, feedback
/// laws, footprint activation, estimators), as the README's quick start uses them.
///
/// The other modules have umbrellas of their own, so that a program pays to compile only what
/// it uses (docs/design.md "Layers"): `deltaarray/sim/sim.hpp` (the world, the rollout's
/// records and metrics, faults, the camera), `deltaarray/learning/learning.hpp` (REPS, neural
/// networks), `deltaarray/tasks/tasks.hpp` (tasks, batches, evaluations), `deltaarray/io/io.hpp`,
/// `deltaarray/report/report.hpp`, `deltaarray/control/anomaly_score.hpp` (fault diagnosis),
/// and, with their targets, `deltaarray/simbody/simbody.hpp` and `deltaarray/mpi/mpi.hpp`.

#include "deltaarray/control/control.hpp"
#include "deltaarray/core/core.hpp"
#include "deltaarray/field/field.hpp"
#include "deltaarray/fwd.hpp"
#include "deltaarray/gait/gait.hpp"
#include "deltaarray/grid/grid.hpp"
#include "deltaarray/kinematics/kinematics.hpp"
#include "deltaarray/trajectory/trajectory.hpp"
