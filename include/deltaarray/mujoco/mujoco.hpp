#pragma once
/// @file
/// Umbrella header of the MuJoCo engine (target deltaarray::mujoco): the contact mapping,
/// mujoco::Engine and mujoco::ArraySimulator. The only module of deltaarray that includes MuJoCo.

#include "deltaarray/mujoco/contact_mapping.hpp"
#include "deltaarray/mujoco/engine.hpp"
#include "deltaarray/mujoco/simulator.hpp"
#include "deltaarray/sim/sim.hpp"
