#pragma once
/// @file
/// Umbrella header of the grid module: topologies and their interface.

#include "deltaarray/grid/grid_base.hpp"
#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/grid/hex_grid.hpp"
#include "deltaarray/grid/square_grid.hpp"
