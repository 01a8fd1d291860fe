#pragma once
/// @file
/// Umbrella header of the Simbody adapter (target deltaarray::simbody): the fingertip contact
/// force element and ArraySimulator. The only module of deltaarray that includes Simbody.

#include "deltaarray/sim/sim.hpp"
#include "deltaarray/simbody/contact_force.hpp"
#include "deltaarray/simbody/scene_options.hpp"
#include "deltaarray/simbody/simulator.hpp"
