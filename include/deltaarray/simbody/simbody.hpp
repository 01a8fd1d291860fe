#pragma once
/// @file
/// Umbrella header of the Simbody engine (target deltaarray::simbody): the fingertip and part
/// contact force elements, simbody::Engine and simbody::ArraySimulator. The only module of
/// deltaarray that includes Simbody.

#include "deltaarray/sim/sim.hpp"
#include "deltaarray/simbody/contact_force.hpp"
#include "deltaarray/simbody/engine.hpp"
#include "deltaarray/simbody/part_contact.hpp"
#include "deltaarray/simbody/simulator.hpp"
