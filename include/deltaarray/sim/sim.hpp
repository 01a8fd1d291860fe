#pragma once
/// @file
/// Umbrella header of the sim module: engine-agnostic object trajectories, the paper's
/// metrics, rollout requests and results, the world description, the physics-engine
/// interface and the rollout protocol over it (ArraySimulator), the fault model (dead, stuck,
/// weak deltas) and the simulated camera.
/// No physics engine is included: each is its own module (deltaarray/simbody/simbody.hpp,
/// deltaarray/mujoco/mujoco.hpp), and deltaarray/engines/engines.hpp chooses one by name.

#include "deltaarray/sim/camera.hpp"
#include "deltaarray/sim/contact_geometry.hpp"
#include "deltaarray/sim/engine.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/sim/fingertip_record.hpp"
#include "deltaarray/sim/fingertip_yield.hpp"
#include "deltaarray/sim/metrics.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/object_trajectory.hpp"
#include "deltaarray/sim/physics_engine.hpp"
#include "deltaarray/sim/rollout.hpp"
#include "deltaarray/sim/simulator.hpp"
#include "deltaarray/sim/termination.hpp"
#include "deltaarray/sim/world.hpp"
