#pragma once
/// @file
/// Forward declarations of the library's main types and the everyday aliases, for headers
/// that only name them (a function taking `const HexGrid8x8&`, a member pointer). Include the
/// defining header (or its module's umbrella) to use one. Default template arguments live
/// with the definitions: ArrayController declared here takes all five.

namespace deltaarray {

// core/
struct Pose2;
struct Twist2;
class PosePath;

// grid/
template <int Rows, int Cols>
class HexGrid;
template <int Rows, int Cols>
class SquareGrid;
/// The paper's array: 8 x 8 deltas in hexagonal packing (also in grid/hex_grid.hpp).
using HexGrid8x8 = HexGrid<8, 8>;
/// 8 x 8 deltas on a square lattice (also in grid/square_grid.hpp).
using SquareGrid8x8 = SquareGrid<8, 8>;

// gait/
template <int Phases>
class PhasePartition;
using TwoPhase = PhasePartition<2>;
using ThreePhase = PhasePartition<3>;
using FourPhase = PhasePartition<4>;

// trajectory/
class Ellipse;
template <int N>
class GaussianZProfile;
template <int N>
class GaussianZTrajectory;

// field/
class UniformField;
class RadialAttractor;
template <typename Grid>
class GridTableField;
class TwistField;
class WallMask;
template <typename F>
class WithWalls;

// control/
template <typename Grid>
class CellPrismWorkspace;
template <typename Grid, typename Partition, typename Trajectory, typename Field,
          typename Workspace>
class ArrayController;
class PositionFeedback;
struct PoseFeedbackOptions;
class PoseFeedback;
class PathTracker;

// geometry/
class PlanarShape;

// sim/
struct ObjectSpec;
class ArrayEngine;
struct RolloutRequest;
struct RolloutResult;

}  // namespace deltaarray
