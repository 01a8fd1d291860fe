#pragma once
/// @file
/// The whole core of deltaarray (Eigen only). The Simbody adapter is separate:
/// `#include <deltaarray/simbody/simbody.hpp>` with the deltaarray::simbody target.

#include "deltaarray/control/control.hpp"
#include "deltaarray/core/core.hpp"
#include "deltaarray/field/field.hpp"
#include "deltaarray/fwd.hpp"
#include "deltaarray/gait/gait.hpp"
#include "deltaarray/grid/grid.hpp"
#include "deltaarray/kinematics/kinematics.hpp"
#include "deltaarray/learning/learning.hpp"
#include "deltaarray/sim/sim.hpp"
#include "deltaarray/tasks/tasks.hpp"
#include "deltaarray/trajectory/trajectory.hpp"
