#pragma once
/// @file
/// Everyday aliases.

#include "deltaarray/control/array_controller.hpp"
#include "deltaarray/field/fields.hpp"
#include "deltaarray/gait/phase_partition.hpp"
#include "deltaarray/grid/hex_grid.hpp"
#include "deltaarray/grid/square_grid.hpp"
#include "deltaarray/trajectory/ellipse.hpp"

namespace deltaarray {

/// The paper's array: 8 x 8 deltas in hexagonal packing.
using HexGrid8x8 = HexGrid<8, 8>;
using SquareGrid8x8 = SquareGrid<8, 8>;

/// The paper's main controller: 8 x 8 hex array, 2-phase gait, ellipse, radial attractor.
using PaperAttractorController = ArrayController<HexGrid8x8, TwoPhase, Ellipse, RadialAttractor>;

}  // namespace deltaarray
