#pragma once
/// @file
/// simbody::ArraySimulator: the delta array and one carried object in Simbody, i.e. the
/// rollout protocol of sim/simulator.hpp on simbody::Engine.

#include "deltaarray/sim/simulator.hpp"
#include "deltaarray/simbody/engine.hpp"

namespace deltaarray {

/// `ArraySimulator sim(controller, world, simbody::EngineOptions{...})` deduces the
/// controller and the engine from the options' type.
template <typename Controller>
ArraySimulator(Controller&, World, const simbody::EngineOptions&)
    -> ArraySimulator<Controller, simbody::Engine>;

namespace simbody {

/// The array with one object in Simbody (see deltaarray::ArraySimulator and Engine).
template <typename Controller>
using ArraySimulator = deltaarray::ArraySimulator<Controller, Engine>;

}  // namespace simbody

}  // namespace deltaarray
