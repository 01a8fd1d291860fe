#pragma once
/// @file
/// mujoco::ArraySimulator: the delta array and one carried object in MuJoCo, i.e. the
/// rollout protocol of sim/simulator.hpp on mujoco::Engine.

#include "deltaarray/mujoco/engine.hpp"
#include "deltaarray/sim/simulator.hpp"

namespace deltaarray {

/// `ArraySimulator sim(controller, world, mujoco::EngineOptions{...})` deduces the
/// controller and the engine from the options' type.
template <typename Controller>
ArraySimulator(Controller&, World, const mujoco::EngineOptions&)
    -> ArraySimulator<Controller, mujoco::Engine>;

namespace mujoco {

/// The array with one object in MuJoCo (see deltaarray::ArraySimulator and Engine).
template <typename Controller>
using ArraySimulator = deltaarray::ArraySimulator<Controller, Engine>;

}  // namespace mujoco

}  // namespace deltaarray
