#pragma once
/// @file
/// Umbrella header of the MuJoCo engine (target deltaarray::mujoco): the contact mapping and
/// mujoco::Engine. The only module of deltaarray that includes MuJoCo.

#include "deltaarray/mujoco/contact_mapping.hpp"
#include "deltaarray/mujoco/engine.hpp"
#include "deltaarray/sim/sim.hpp"
