#pragma once
/// @file
/// Umbrella header of the trajectory module.

#include "deltaarray/trajectory/cycle_sample.hpp"
#include "deltaarray/trajectory/cyclic_trajectory_traits.hpp"
#include "deltaarray/trajectory/ellipse.hpp"
#include "deltaarray/trajectory/gaussian_profile.hpp"
#include "deltaarray/trajectory/speed_bounds.hpp"
#include "deltaarray/trajectory/tip_state.hpp"
