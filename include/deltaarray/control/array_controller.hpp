#pragma once
/// @file
/// ArrayController: grid + phase partition + trajectory + field -> every fingertip setpoint.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "deltaarray/control/footprint_activation.hpp"
#include "deltaarray/control/part_fields.hpp"
#include "deltaarray/control/workspace.hpp"
#include "deltaarray/core/detail/simd.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/core/workspace_traits.hpp"
#include "deltaarray/field/field_traits.hpp"
#include "deltaarray/gait/phase_partition.hpp"
#include "deltaarray/gait/phase_partition_traits.hpp"
#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/trajectory/cycle_sample.hpp"
#include "deltaarray/trajectory/cyclic_trajectory_traits.hpp"

namespace deltaarray {

namespace detail {
/// A lower bound of the workspace's horizontal reach in every direction (0 if unknown).
template <typename W>
double minReach(const W& w, int i) {
  if constexpr (has_min_reach_v<W>)
    return w.minReach(i);
  else
    return 0.0;
}

/// Whether field F can hold a reached goal: `bool holding() const` (PoseFeedback).
template <typename F, typename = void>
struct has_hold_state : std::false_type {};
template <typename F>
struct has_hold_state<F, std::void_t<decltype(bool(std::declval<const F&>().holding()))>>
    : std::true_type {};
template <typename F>
inline constexpr bool has_hold_state_v = has_hold_state<F>::value;
}  // namespace detail

/// Settings of an ArrayController that are not part of its policy types.
struct ControllerOptions {
  double restHeight = 0.0;    ///< world z of a fingertip centre at rest, m
  double zMin = -0.015;       ///< workspace floor relative to rest, m (default workspace)
  double zMax = 0.015;        ///< workspace ceiling relative to rest, m (default workspace)
  double cellMargin = 0.0;    ///< horizontal clearance from cell edges, m (default workspace)
  double wallHeight = 0.012;  ///< height of raised wall fingertips above rest, m
  /// Height of the gait's centre above rest, m: the level at which the array carries the
  /// object. Raise it to lift the object over a fingertip stuck above the gait
  /// (control/lift_over.hpp: liftOverHeight); parking points and walls do not move with it.
  double carryHeight = 0.0;
  /// Time over which the fingertips blend between their gait and the level stand of a hold
  /// (ArrayController::hold), s (> 0); the default is one cycle of the paper's gait, as
  /// FootprintActivationOptions::blendTime.
  double holdBlendTime = 0.5;
};

/// What one control tick did.
struct TickReport {
  int clamped = 0;   ///< deltas whose setpoint the workspace had to clamp
  int raised = 0;    ///< deltas standing as walls
  int parked = 0;    ///< deltas parked by footprint activation (weight 0)
  int blending = 0;  ///< deltas between their gait and their parking point
  int faulty = 0;    ///< deltas parked because the fault mask marks them (not in `parked`)
  int held = 0;      ///< gait deltas standing level for a hold, or blending to or from it
  /// Deltas that two or more footprints claimed at the last observation (several parts:
  /// FootprintActivation::kConflict); they park (counted in `parked` or `blending` too).
  int conflicts = 0;
};

/// The array's gait controller (paper Sec. IV-VI).
///
/// For each delta i at time t (DESIGN.md, "Data flow of one control tick"):
/// 1. the field's velocity V_i at the delta's centre gives the push direction u = V / |V|
///    and the stroke min(|V| / omega, d1, workspace reach along u), omega = 2 pi / period:
///    the fingertip's speed at the top of its stroke equals |V| until the stroke saturates;
/// 2. its group's phase psi = omega t + phi_g gives the cycle sample (h, z);
/// 3. offset = (stroke h u, z), clamped to the workspace (counted in the TickReport); the
///    velocity of a clamped offset is the workspace's clampVelocity, the derivative of its
///    clamp (deltaarray/core/workspace_traits.hpp);
/// 4. setpoint = rest point (cell centre, rest height) + per-delta base offset + offset, the
///    offset's z raised by ControllerOptions::carryHeight (0 by default);
/// 5. with footprint activation (setActivation), the offset is blended with the delta's
///    parking point by its activation weight (1 under the object's footprint, 0 away from it).
/// 6. while the controller holds (hold(), or a field that holds a reached goal, PoseFeedback:
///    observeObject()), the offset of step 3 (before the clamp) is blended, by the hold's
///    weight, with the level stand (0, 0, z_top + carryHeight), z_top the gait's highest z:
///    every fingertip in its gait stands still at the same height, so the object rests level
///    on all of them instead of being handed from one phase group to the other.
/// Wall deltas (fields with walls) hold still at the wall height instead, and deltas known to
/// be faulty (setFaultMask) are parked before anything else.
///
/// Several parts (issue 28): with a FootprintActivation of N parts and a PartFields field of N
/// fields, observeParts() gives each delta its owner (the part whose footprint covers it; none
/// or two: parked, the latter counted in TickReport::conflicts), each delta's velocity is its
/// owner's field's, and step 6 uses its owner's hold (holdPart(); hold() holds every part).
/// One part is the same controller: with footprint activation a delta always follows its
/// owner's hold, and with one part that is the controller's own hold.
///
/// The trigonometry and the trajectory are evaluated once per phase group, not per delta,
/// so a tick costs a few flops per delta. Those run over blocks of 64 deltas as structure of
/// arrays in Eigen's SIMD packets (the field batched where it has velocities(), the clamp where
/// the workspace has a batched clamp; field_traits.hpp, workspace_traits.hpp), with the same
/// setpoints as the per-delta steps above; with footprint activation on or while holding, the
/// tick runs one delta at a time. Nothing is allocated per tick.
///
/// @tparam Grid a GridTopology (HexGrid, SquareGrid).
/// @tparam Partition a PhasePartition.
/// @tparam Trajectory a CyclicTrajectory (Ellipse, GaussianZTrajectory<N>).
/// @tparam Field a VelocityField (UniformField, RadialAttractor, GridTableField, WithWalls).
/// @tparam Workspace a Workspace (CellPrismWorkspace, or a robot's reachable set).
template <typename Grid, typename Partition, typename Trajectory, typename Field,
          typename Workspace = CellPrismWorkspace<Grid>>
class ArrayController {
  static_assert(is_grid_topology_v<Grid>,
                "deltaarray: ArrayController's first parameter must be a GridTopology: it needs "
                "the GridTopology API (see deltaarray/grid/grid_traits.hpp)");
  static_assert(is_phase_partition_v<Partition>,
                "deltaarray: ArrayController's second parameter must be a PhasePartition: it "
                "needs kPhases, phaseOffset(int), group(grid, int) (see "
                "deltaarray/gait/phase_partition_traits.hpp)");
  static_assert(is_cyclic_trajectory_v<Trajectory>,
                "deltaarray: ArrayController's third parameter must be a CyclicTrajectory: it "
                "needs sample(psi), period(), stroke() (see "
                "deltaarray/trajectory/cyclic_trajectory_traits.hpp)");
  static_assert(is_velocity_field_v<Field>,
                "deltaarray: ArrayController's fourth parameter must be a VelocityField: it "
                "needs Vec2 velocity(int, const Vec2&) const (see "
                "deltaarray/field/field_traits.hpp)");
  static_assert((assertWallField<Field>(), true));  // a field with walls: mask() and inner()
  static_assert(is_workspace_v<Workspace>,
                "deltaarray: ArrayController's fifth parameter must be a Workspace: it needs "
                "maxStroke(int, Vec2), clamp(int, Vec3&), clampVelocity(int, Vec3, Vec3) (see "
                "deltaarray/core/workspace_traits.hpp)");
  static_assert(Grid::supportsPhases(Partition::kPhases),
                "deltaarray: this grid topology has no colouring for this many phases");

 public:
  using GridType = Grid;
  using PartitionType = Partition;
  using TrajectoryType = Trajectory;
  using FieldType = Field;
  using WorkspaceType = Workspace;
  static constexpr int kSize = Grid::kSize;
  static constexpr int kPhases = Partition::kPhases;

  /// With the default cell-prism workspace built from @p options.
  /// @throws invalid_argument for invalid options.
  template <typename W = Workspace,
            typename = std::enable_if_t<std::is_same_v<W, CellPrismWorkspace<Grid>>>>
  ArrayController(Grid grid, Partition partition, Trajectory trajectory, Field field,
                  const ControllerOptions& options = {})
      : ArrayController(
            grid, partition, std::move(trajectory), std::move(field),
            CellPrismWorkspace<Grid>(grid, options.zMin, options.zMax, options.cellMargin),
            options) {}

  /// With an explicit workspace model.
  /// @throws invalid_argument for invalid options.
  ArrayController(Grid grid, Partition partition, Trajectory trajectory, Field field,
                  Workspace workspace, const ControllerOptions& options)
      : grid_(std::move(grid)),
        partition_(std::move(partition)),
        trajectory_(std::move(trajectory)),
        field_(std::move(field)),
        workspace_(std::move(workspace)),
        options_(options) {
    checkFinite(options.restHeight, "ArrayController", "options.restHeight (m)");
    checkFinite(options.wallHeight, "ArrayController", "options.wallHeight (m)");
    checkPositive(trajectory_.period(), "ArrayController", "trajectory period (s)");
    checkPositive(options.holdBlendTime, "ArrayController", "options.holdBlendTime (s)");
    checkNonNegative(trajectory_.stroke(), "ArrayController", "trajectory stroke (m)");
    Vec3 wall(0.0, 0.0, options.wallHeight);
    DELTAARRAY_CHECK(!workspace_.clamp(0, wall),
                     "ArrayController: options.wallHeight must lie inside the workspace, got "
                         << options.wallHeight << " m");
    checkCarryHeight();
    holdZ_ = gaitZRange().second + options_.carryHeight;
    centers_.resize(kSize, 2);
    rest_.resize(kSize, 3);
    offsets_ = PointMatrix::Zero(kSize, 3);
    group_.resize(static_cast<std::size_t>(kSize));
    minReach_.resize(kSize);
    for (int i = 0; i < kSize; ++i) {
      centers_.row(i) = grid_.center(i).transpose();
      group_[static_cast<std::size_t>(i)] = partition_.group(grid_, i);
      // A negative or NaN reach guarantees nothing: 0, so that a stroke beyond it is > 0
      // (a zero field never asks for maxStroke, in either path of the tick).
      minReach_(i) = std::max(0.0, detail::minReach(workspace_, i));
    }
    minReachMin_ = minReach_.minCoeff();
    if constexpr (kPhases == 2) {
      // All bits set (a NaN pattern, only ever used as a mask) for group 1, zero for group 0.
      const double ones = detail::simd::allOnes();
      groupMask_ = Eigen::ArrayXd::Zero(kSize);
      for (int i = 0; i < kSize; ++i)
        if (group_[static_cast<std::size_t>(i)] == 1) groupMask_(i) = ones;
    }
    for (int g = 0; g < kPhases; ++g)
      phaseOffset_[static_cast<std::size_t>(g)] = partition_.phaseOffset(g);
    updateRest();
  }

  const Grid& grid() const { return grid_; }
  const Partition& partition() const { return partition_; }
  const Trajectory& trajectory() const { return trajectory_; }
  Trajectory& trajectory() { return trajectory_; }
  const Field& field() const { return field_; }
  /// The field, to change the policy between ticks (attractor centre, learned table, walls).
  Field& field() { return field_; }
  const Workspace& workspace() const { return workspace_; }
  const ControllerOptions& options() const { return options_; }
  double period() const { return trajectory_.period(); }

  /// Footprint-aware activation (footprint_activation.hpp): from now on only the deltas under
  /// the object's footprint run their gait, the others park; observeObject() tells the
  /// controller where the object is. A default-constructed FootprintActivation turns it off.
  /// Allocates (once). With a PartFields field, the activation has one part per field, and the
  /// owners it starts with are the field's. Each part starts with the controller's hold.
  /// @throws invalid_argument if a parked fingertip would leave the workspace (parkDepth below
  ///   its floor), or for a PartFields field of another number of parts or deltas.
  void setActivation(FootprintActivation activation) {
    if (activation.enabled()) {
      if constexpr (is_part_fields_v<Field>) {
        DELTAARRAY_CHECK(activation.parts() == field_.parts() && field_.deltas() == kSize,
                         "ArrayController::setActivation: expected an activation of "
                             << field_.parts() << " parts (the field's) on " << kSize
                             << " deltas, got " << activation.parts() << " parts; the field has "
                             << field_.deltas() << " deltas");
      }
      activation.resize(kSize);
      for (int i = 0; i < kSize; ++i) {
        Vec3 parked(0.0, 0.0, -activation.options().parkDepth);
        DELTAARRAY_CHECK(!workspace_.clamp(i, parked),
                         "ArrayController::setActivation: parkDepth "
                             << activation.options().parkDepth << " m puts delta " << i
                             << "'s parked fingertip outside its workspace");
      }
    }
    activation_ = std::move(activation);
    partHolds_.assign(static_cast<std::size_t>(activation_.parts()), hold_);
    if constexpr (is_part_fields_v<Field>) {
      if (activation_.enabled()) field_.assignOwners(activation_);
    }
  }
  const FootprintActivation& activation() const { return activation_; }
  /// Footprint activation weight of delta @p i at time @p t: 1 runs its gait, 0 parked,
  /// between: blending (always 1 without footprint activation). The fingertip records of a
  /// rollout hold it (FingertipFrame::activation). @throws invalid_argument for a bad index or
  /// a non-finite @p t.
  double activationWeight(int i, double t) const {
    checkIndex(i, kSize, "ArrayController::activationWeight", "index");
    DELTAARRAY_CHECK(std::isfinite(t),
                     "ArrayController::activationWeight: expected a finite time, got " << t);
    if (!activation_.enabled()) return 1.0;
    double rate = 0.0;
    return activation_.weight(i, t, rate);
  }

  /// Default depth below the rest point at which known-faulty deltas are parked, m (that of
  /// FootprintActivationOptions::parkDepth).
  static constexpr double kFaultParkDepth = 0.010;

  /// Tells the controller which deltas are faulty (@p known: kSize entries, or empty to
  /// clear the mask). From now on each faulty delta gets no field, no stroke and no gait: it
  /// is parked at its rest point lowered by @p parkDepth (m), whatever its fault, before walls
  /// and footprint activation are considered, and counted in TickReport::faulty; the other
  /// deltas are unchanged. The faults' kinds and positions do not change the command; they
  /// tell a planner where known dead or stuck fingertips stand (knownFaultyFingertip()), so
  /// it can route the object around a stuck-raised one. Allocates (once).
  /// @throws invalid_argument for a set of neither size, an invalid fault, or a parkDepth
  ///   that is not finite and > 0 or puts a parked fingertip outside its workspace.
  void setFaultMask(FaultSet known, double parkDepth = kFaultParkDepth) {
    constexpr const char* kWhere = "ArrayController::setFaultMask";
    known.validate(kSize, kWhere);
    checkPositive(parkDepth, kWhere, "parkDepth (m)");
    std::vector<std::uint8_t> masked(known.size() > 0 ? static_cast<std::size_t>(kSize) : 0u, 0);
    for (int i = 0; i < known.size(); ++i) {
      if (!known.faulty(i)) continue;
      Vec3 parked(0.0, 0.0, -parkDepth);
      DELTAARRAY_CHECK(!workspace_.clamp(i, parked),
                       kWhere << ": parkDepth " << parkDepth << " m puts faulty delta " << i
                              << "'s parked fingertip outside its workspace");
      masked[static_cast<std::size_t>(i)] = 1;
    }
    if (known.count() == 0) masked.clear();  // nothing masked: the tick skips the test
    faultMask_ = std::move(known);
    faultMasked_ = std::move(masked);
    faultParkDepth_ = parkDepth;
  }
  /// The known faults (empty: no mask).
  const FaultSet& faultMask() const { return faultMask_; }
  /// Depth below the rest point at which known-faulty deltas are parked, m.
  double faultParkDepth() const { return faultParkDepth_; }
  /// Whether the fault mask marks delta @p i. @throws invalid_argument for a bad index.
  bool knownFaulty(int i) const {
    checkIndex(i, kSize, "ArrayController::knownFaulty", "index");
    return !faultMasked_.empty() && faultMasked_[static_cast<std::size_t>(i)] != 0;
  }
  /// Where the fingertip of delta @p i stands if the mask knows it as dead or stuck: its rest
  /// point plus the fault's offset (world, m; a stuck-raised one is an obstacle there). Empty
  /// for healthy, weak or unmasked deltas. @throws invalid_argument for a bad index.
  std::optional<Vec3> knownFaultyFingertip(int i) const {
    checkIndex(i, kSize, "ArrayController::knownFaultyFingertip", "index");
    if (!knownFaulty(i) || !faultMask_[i].fixed()) return std::nullopt;
    return Vec3(rest_.row(i).transpose() + faultMask_[i].offset);
  }

  /// The object is at @p center with heading @p yaw (world, m and rad) at time @p t (s), as
  /// measured or estimated: with footprint activation on, the deltas under it blend into
  /// their gait and the others out of it from @p t on (@p instant: at once, for the start of
  /// a rollout). With a field that holds a reached goal (`bool holding() const`,
  /// PoseFeedback), the controller also holds or releases as the field last decided:
  /// hold(@p t, field().holding(), @p instant). Otherwise does nothing. Allocation-free.
  /// Several parts: observeParts().
  /// @throws invalid_argument for a non-finite pose, a footprint that covers no delta, or an
  ///   activation of several parts.
  void observeObject(double t, const Vec2& center, double yaw, bool instant = false) {
    activation_.observe(t, centers_, center, yaw, instant);
    if constexpr (is_part_fields_v<Field>) {
      if (activation_.enabled()) field_.assignOwners(activation_);
    }
    if constexpr (detail::has_hold_state_v<Field>) hold(t, field_.holding(), instant);
  }

  /// The parts are at @p poses (world x, y, m, heading, rad; one per part of the activation,
  /// in its order; any container with size() and operator[] giving a Pose2) at time @p t (s),
  /// as measured or estimated: each delta's owner and blend follow
  /// FootprintActivation::observeParts() (@p instant: at once, for the start of a rollout);
  /// with a PartFields field its owners become the activation's and, where its part fields
  /// hold a reached goal (PoseFeedback), each part holds or releases as its own field last
  /// decided (holdPart()); with one field that holds (PoseFeedback itself), every part as it
  /// decided (hold(), as observeObject()). Allocation-free.
  /// @return the conflicts (deltas under two footprints, parked) and the uncovered parts
  ///   (FootprintActivation::partStatus(): a failure of that part; the others go on).
  /// @throws invalid_argument without footprint activation, for a number of poses other than
  ///   its parts, or as FootprintActivation::observeParts (nothing is changed then).
  template <typename Poses>
  PartsObservation observeParts(double t, const Poses& poses, bool instant = false) {
    DELTAARRAY_CHECK(activation_.enabled(),
                     "ArrayController::observeParts: expected footprint activation (hint: "
                     "setActivation with one ObjectSpec per part), got none");
    const PartsObservation seen = activation_.observeParts(t, centers_, poses, instant);
    if constexpr (is_part_fields_v<Field>) {
      field_.assignOwners(activation_);
      if constexpr (detail::has_hold_state_v<typename Field::PartField>) {
        for (int k = 0; k < field_.parts(); ++k)
          setHold(partHolds_[static_cast<std::size_t>(k)], t, field_.part(k).holding(), instant);
      }
    } else if constexpr (detail::has_hold_state_v<Field>) {
      hold(t, field_.holding(), instant);  // one field for every part, as observeObject()
    }
    return seen;
  }

  /// Holds (@p on) or releases the object from time @p t (s): every fingertip in its gait
  /// blends, along a smoothstep in time over ControllerOptions::holdBlendTime, to the level
  /// stand (its rest point at the gait's highest z plus carryHeight: no stroke, no lift) or
  /// back into its gait (@p instant: at once). Parked, faulty and wall deltas are not moved. A
  /// call that changes nothing (the same @p on) keeps the blend under way. With footprint
  /// activation every part holds or releases (holdPart()). Allocation-free.
  /// @throws invalid_argument for a non-finite @p t.
  void hold(double t, bool on, bool instant = false) {
    checkFinite(t, "ArrayController::hold", "time t (s)");
    for (HoldState& h : partHolds_)
      setHold(h, t, on, instant);
    setHold(hold_, t, on, instant);
  }
  /// Whether the controller is holding, or blending into the hold (hold()).
  bool holding() const { return hold_.on; }
  /// The hold's weight at time @p t (s), in [0, 1]: 0 the gait, 1 the level stand.
  /// @throws invalid_argument for a non-finite @p t.
  double holdWeight(double t) const {
    checkFinite(t, "ArrayController::holdWeight", "time t (s)");
    double rate = 0.0;
    return holdWeightAt(hold_, t, rate);
  }

  /// hold() for part @p k of the footprint activation alone: the deltas it owns blend to the
  /// level stand (@p on) or back into their gait from time @p t (s); the other parts' deltas
  /// are not moved. Allocation-free.
  /// @throws invalid_argument without footprint activation, for a bad part or a non-finite @p t.
  void holdPart(int k, double t, bool on, bool instant = false) {
    checkIndex(k, static_cast<long>(partHolds_.size()), "ArrayController::holdPart", "part");
    checkFinite(t, "ArrayController::holdPart", "time t (s)");
    setHold(partHolds_[static_cast<std::size_t>(k)], t, on, instant);
  }
  /// Whether part @p k holds, or blends into its hold. @throws invalid_argument for a bad part.
  bool partHolding(int k) const {
    checkIndex(k, static_cast<long>(partHolds_.size()), "ArrayController::partHolding", "part");
    return partHolds_[static_cast<std::size_t>(k)].on;
  }
  /// Part @p k's hold weight at time @p t (s), in [0, 1] (holdWeight() of its deltas).
  /// @throws invalid_argument for a bad part or a non-finite @p t.
  double partHoldWeight(int k, double t) const {
    checkIndex(k, static_cast<long>(partHolds_.size()), "ArrayController::partHoldWeight", "part");
    checkFinite(t, "ArrayController::partHoldWeight", "time t (s)");
    double rate = 0.0;
    return holdWeightAt(partHolds_[static_cast<std::size_t>(k)], t, rate);
  }
  /// Height of the level stand above the rest point: the gait's highest z plus carryHeight, m
  /// (of the gait when the hold last started, or at construction).
  double holdHeight() const { return holdZ_; }
  /// Group of delta @p i in the partition. @throws invalid_argument for a bad index.
  int group(int i) const {
    checkIndex(i, kSize, "ArrayController::group", "index");
    return group_[static_cast<std::size_t>(i)];
  }

  /// Centre of delta @p i (world x, y, m).
  Vec2 center(int i) const {
    checkIndex(i, kSize, "ArrayController::center", "index");
    return centers_.row(i).transpose();
  }

  /// Rest point of delta @p i: centre, rest height, plus its base offset (world, m).
  Vec3 restPoint(int i) const {
    checkIndex(i, kSize, "ArrayController::restPoint", "index");
    return rest_.row(i).transpose();
  }

  /// A zero kSize x 3 matrix to hold setpoints (allocates; do it once).
  PointMatrix makeSetpointMatrix() const { return PointMatrix::Zero(kSize, 3); }

  /// Per-delta base offsets (kSize x 3, m): manufacturing defects, e.g. the paper's constant
  /// z offsets. They move the whole workspace of a delta; its setpoints follow.
  /// @throws invalid_argument for the wrong shape or non-finite values.
  template <typename Derived>
  void setBaseOffsets(const Eigen::MatrixBase<Derived>& offsets) {
    checkShape(offsets, kSize, 3, "ArrayController::setBaseOffsets", "offsets");
    checkAllFinite(offsets, "ArrayController::setBaseOffsets", "offsets");
    offsets_ = offsets;
    updateRest();
  }
  const PointMatrix& baseOffsets() const { return offsets_; }

  /// World fingertip setpoints of every delta at time @p t (s) into @p positions (kSize x 3,
  /// caller-owned; any Eigen matrix or block of that shape). Allocation-free.
  /// @throws invalid_argument for a t outside the time range (core/ranges.hpp), a wrong shape,
  ///   or a non-finite field value.
  template <typename P>
  TickReport setpoints(double t, const Eigen::MatrixBase<P>& positions) const {
    return tick<false>(t, positions, positions);
  }

  /// Setpoints and their analytic time derivatives (m/s) into @p velocities (kSize x 3).
  template <typename P, typename V>
  TickReport setpoints(double t, const Eigen::MatrixBase<P>& positions,
                       const Eigen::MatrixBase<V>& velocities) const {
    return tick<true>(t, positions, velocities);
  }

 private:
  void updateRest() {
    rest_.leftCols<2>() = centers_;
    rest_.col(2).setConstant(options_.restHeight);
    rest_ += offsets_;
  }

  template <bool WithVelocity, typename P, typename V>
  TickReport tick(double t, const Eigen::MatrixBase<P>& positionsConst,
                  const Eigen::MatrixBase<V>& velocitiesConst) const {
    checkTime(t, "ArrayController::setpoints", "time t (s)");
    checkShape(positionsConst, kSize, 3, "ArrayController::setpoints", "positions");
    // Eigen's documented idiom for writable expression arguments.
    auto& out = const_cast<Eigen::MatrixBase<P>&>(positionsConst);
    auto& vout = const_cast<Eigen::MatrixBase<V>&>(velocitiesConst);
    if constexpr (WithVelocity)
      checkShape(velocitiesConst, kSize, 3, "ArrayController::setpoints", "velocities");
    if constexpr (has_walls_v<Field>) {
      DELTAARRAY_CHECK(field_.mask().size() == kSize, "ArrayController::setpoints: wall mask has "
                                                          << field_.mask().size()
                                                          << " deltas, grid has " << kSize);
    }

    TickConstants c;
    c.t = t;
    c.omega = kTwoPi / trajectory_.period();
    c.invOmega = 1.0 / c.omega;
    c.maxStroke = trajectory_.stroke();
    // The phase wraps exactly once per period; reduce t first so large times keep precision.
    const double cycles = t / trajectory_.period();
    const double phase = kTwoPi * (cycles - std::floor(cycles));
    for (int g = 0; g < kPhases; ++g) {
      const double psi = phase + phaseOffset_[static_cast<std::size_t>(g)];
      const CycleSample& s = c.samples[static_cast<std::size_t>(g)] = trajectory_.sample(psi);
      DELTAARRAY_CHECK(
          std::isfinite(s.h) && std::isfinite(s.dh) && std::isfinite(s.z) && std::isfinite(s.dz),
          "ArrayController::setpoints: the trajectory's sample for phase group "
              << g << " at phase " << psi << " rad is not finite: h " << s.h << ", dh " << s.dh
              << ", z " << s.z << " m, dz " << s.dz << " m/rad");
    }

    c.hold = holdWeightAt(hold_, t, c.holdRate);

    TickReport report;
    if (activation_.enabled()) {
      tickWithActivation<WithVelocity>(c, out, vout, report);
      report.conflicts = activation_.conflicts();
      return report;
    }
    if (c.hold > 0.0) {  // the hold's blend is per delta (gaitOffset)
      tickBlockPerDelta<WithVelocity>(0, kSize, c, out, vout, report);
      return report;
    }
    for (int first = 0; first < kSize; first += kBlock)
      tickBlock<WithVelocity>(first, std::min(kBlock, kSize - first), c, out, vout, report);
    return report;
  }

  /// What a tick computes once, for every delta.
  struct TickConstants {
    double t = 0.0;          // time, s
    double omega = 0.0;      // 2 pi / period, rad/s
    double invOmega = 0.0;   // 1 / omega, s/rad
    double maxStroke = 0.0;  // the trajectory's stroke, m
    std::array<CycleSample, static_cast<std::size_t>(kPhases)> samples;  // one per phase group
    double hold = 0.0;      // the hold's weight (0: the gait, 1: the level stand)
    double holdRate = 0.0;  // its time derivative, 1/s
  };

  /// A hold (the controller's, or one part's): its target and its ramp at its last change.
  struct HoldState {
    bool on = false;     // the target: the level stand
    double level = 0.0;  // the ramp at the last change
    double since = 0.0;  // time of the last change, s
  };

  /// Sets hold @p h's target to @p on from time t (hold()'s rule; t checked by the caller).
  void setHold(HoldState& h, double t, bool on, bool instant) {
    if (on == h.on && !instant) return;
    // The stand's height from the gait as it is now (trajectory() may have changed it).
    if (on) holdZ_ = gaitZRange().second + options_.carryHeight;
    h.level = instant ? (on ? 1.0 : 0.0) : holdRamp(h, t);
    h.on = on;
    h.since = t;
  }
  /// Hold @p h's linear ramp at time t, from its level at the last change towards its target.
  double holdRamp(const HoldState& h, double t) const {
    const double step = std::max(0.0, t - h.since) / options_.holdBlendTime;
    return h.on ? std::min(1.0, h.level + step) : std::max(0.0, h.level - step);
  }
  /// Hold @p h's weight at time t (smoothstep of its ramp: continuous setpoint velocities at
  /// both ends, as FootprintActivation::weight) and its rate into @p rate, 1/s.
  double holdWeightAt(const HoldState& h, double t, double& rate) const {
    const double r = holdRamp(h, t);
    const double target = h.on ? 1.0 : 0.0;
    const bool moving = r != target && t > h.since;
    rate = moving ? 6.0 * r * (1.0 - r) * (h.on ? 1.0 : -1.0) / options_.holdBlendTime : 0.0;
    return r * r * (3.0 - 2.0 * r);
  }

  /// The tick with footprint activation, which weighs every delta on its own: one delta at a
  /// time, the parked ones (most of a large array) without a call. Out of line, so that its
  /// loop is compiled as on its own, not inside the batched tick's registers.
  template <bool WithVelocity, typename P, typename V>
  EIGEN_DONT_INLINE void tickWithActivation(const TickConstants& c, Eigen::MatrixBase<P>& out,
                                            Eigen::MatrixBase<V>& vout, TickReport& report) const {
    const double t = c.t;
    const double parkZ = -activation_.options().parkDepth;  // inside: setActivation checked
    // Whether some part's hold weighs at t: if none does (the usual case), no delta needs its
    // owner's (a zero weight has a zero rate).
    bool partHold = false;
    for (const HoldState& h : partHolds_) {
      double rate = 0.0;
      partHold = partHold || holdWeightAt(h, t, rate) > 0.0;
    }
    for (int i = 0; i < kSize; ++i) {
      Vec3 p, v;
      if (const GaitExit exit = gaitExit(i); exit != GaitExit::kNone) {
        fixedOffset(exit, i, p, v, report);
      } else {
        double weightRate = 0.0;
        const double weight = activation_.weight(i, t, weightRate);
        if (weight <= 0.0) {
          p << 0.0, 0.0, parkZ;
          v.setZero();
          ++report.parked;
        } else {
          // A delta in a gait has an owner (FootprintActivation: it changes hands parked), and
          // follows that part's hold.
          const int owner = activation_.owner(i);
          DELTAARRAY_ASSERT(owner >= 0);
          double hold = 0.0, holdRate = 0.0;
          if (partHold)
            hold = holdWeightAt(partHolds_[static_cast<std::size_t>(owner)], t, holdRate);
          gaitOffset<WithVelocity>(i, c, weight, weightRate, hold, holdRate, p, v, report);
        }
      }
      writeRow<WithVelocity>(out, vout, i, p, v);
    }
  }

  /// Deltas per block of the batched tick: a block's scratch (a dozen arrays of kBlock
  /// doubles, 6 kB) lives on the stack and stays in L1.
  static constexpr int kBlock = 64;
  template <int Cols>
  using BlockArray = Eigen::Array<double, Eigen::Dynamic, Cols, Eigen::ColMajor, kBlock, Cols>;

  /// Whether the tick can store into @p M's columns through pointers (doubles, column-major,
  /// unit inner stride: a PointMatrix, a block of rows of one, a Ref or Map of one).
  template <typename M>
  static constexpr bool kDirectColumns = std::is_same_v<typename M::Scalar, double> &&
                                         (int(M::Flags) & Eigen::DirectAccessBit) != 0 &&
                                         (int(M::Flags) & Eigen::RowMajorBit) == 0 &&
                                         int(M::InnerStrideAtCompileTime) == 1;

  /// The tick of deltas first .. first + n - 1 (n <= kBlock), as structure of arrays: the
  /// field once for the block (batched when the field has velocities()), then one loop over
  /// the block in SIMD packets (core/detail/simd.hpp) for speed, push direction, stroke and
  /// offset, the workspace's clamp for the whole block (batched when it has one), and each
  /// output column written contiguously. What a delta needs beyond the common case is done
  /// for that delta alone, by deltaOffset(), the per-delta definition of the tick: a stroke
  /// beyond the workspace's minReach (its maxStroke), a clamp (and the clamped velocity), a
  /// fault or a wall. A non-finite field or overflowing speed anywhere in the block sends the
  /// whole block through deltaOffset() (its error, or its saturation of an infinite speed).
  /// Every lane computes deltaOffset()'s operations in deltaOffset()'s order, each a correctly
  /// rounded IEEE operation: the same bits (tests/control/test_batched_tick.cpp; where the
  /// build contracts multiply-adds into FMA, to a few ulp: core/detail/simd.hpp), but for a
  /// zero |V|, whose direction is 0 here and +x there, times a zero stroke: the same offset
  /// (up to the sign of a zero). (1 / |V| is floored at the smallest normal double only for
  /// |V| = 0: a nonzero |V| is at least sqrt of the smallest subnormal, about 2.2e-162.)
  template <bool WithVelocity, typename P, typename V>
  void tickBlock(int first, int n, const TickConstants& c, Eigen::MatrixBase<P>& out,
                 Eigen::MatrixBase<V>& vout, TickReport& report) const {
    namespace simd = detail::simd;
    BlockArray<2> vel(n, 2);
    fieldVelocities(field_, first, centers_.middleRows(first, n).array(), vel);
    BlockArray<1> inv(n), stroke(n), h(n), dh(WithVelocity ? n : 0);
    BlockArray<3> p(n, 3), v(WithVelocity ? n : 0, 3);
    // The phase group's cycle sample at each delta: h and z (plus the carry height), and for
    // velocities dh and dz omega.
    std::array<double, static_cast<std::size_t>(kPhases)> hs, zs, dhs, dzs;
    for (std::size_t g = 0; g < hs.size(); ++g) {
      hs[g] = c.samples[g].h;
      zs[g] = c.samples[g].z + options_.carryHeight;
      dhs[g] = c.samples[g].dh;
      dzs[g] = c.samples[g].dz * c.omega;
    }
    const int* group = group_.data() + first;
    // Two phases (the usual gait): each lane selects its group's sample by a bit mask, in the
    // loop below; more phases: gathered here.
    constexpr bool kSelect = kPhases == 2;
    for (int k = 0; k < (kSelect ? 0 : n); ++k) {
      const auto g = static_cast<std::size_t>(group[k]);
      h(k) = hs[g];
      p(k, 2) = zs[g];
      if constexpr (WithVelocity) {
        dh(k) = dhs[g];
        v(k, 2) = dzs[g];
      }
    }
    const double* vx = vel.col(0).data();
    const double* vy = vel.col(1).data();
    // Positions go straight to the caller's columns where they can (and the rows the clamp,
    // a wall or a fault changes are written again below); the offsets stay in p for the clamp.
    constexpr bool kDirect = kDirectColumns<P>;
    const std::array<const double*, 3> rest{
        rest_.col(0).data() + first, rest_.col(1).data() + first, rest_.col(2).data() + first};
    const double *const rx = rest[0], *const ry = rest[1], *const rz = rest[2];
    double *ox = nullptr, *oy = nullptr, *oz = nullptr;
    if constexpr (kDirect) {
      ox = &out.derived().coeffRef(first, 0);
      oy = &out.derived().coeffRef(first, 1);
      oz = &out.derived().coeffRef(first, 2);
    }
    // Locals, not members or references: the compiler keeps them in registers across the
    // loops' stores.
    const double* const hp = h.data();
    double* const px = p.col(0).data();
    double* const py = p.col(1).data();
    double* const pz = p.col(2).data();
    double* const vxp = v.col(0).data();
    double* const vyp = v.col(1).data();
    double* const vzp = v.col(2).data();
    const double* const dhp = dh.data();
    const double* const select = kSelect ? groupMask_.data() + first : nullptr;
    const double omega = c.omega, invOmega = c.invOmega, maxStroke = c.maxStroke;
    // The offset (stroke h u, z) and its velocity ((stroke dh omega) u, dz omega) of the lanes
    // at k, from the stroke s and 1 / |V| r.
    auto offsets = [&](auto lane, int k, const auto& s, const auto& r) {
      using T = decltype(lane);
      T hk{}, zk{}, dhk{};
      if constexpr (kSelect) {
        const T m = simd::load<T>(select + k);
        hk = simd::pselect(m, simd::set1<T>(hs[1]), simd::set1<T>(hs[0]));
        zk = simd::pselect(m, simd::set1<T>(zs[1]), simd::set1<T>(zs[0]));
        simd::store(pz + k, zk);
        if constexpr (WithVelocity) {
          dhk = simd::pselect(m, simd::set1<T>(dhs[1]), simd::set1<T>(dhs[0]));
          simd::store(vzp + k, simd::pselect(m, simd::set1<T>(dzs[1]), simd::set1<T>(dzs[0])));
        }
      } else {
        hk = simd::load<T>(hp + k);
        zk = simd::load<T>(pz + k);
        if constexpr (WithVelocity) dhk = simd::load<T>(dhp + k);
      }
      const T ux = simd::pmul(simd::load<T>(vx + k), r);
      const T uy = simd::pmul(simd::load<T>(vy + k), r);
      const T sh = simd::pmul(s, hk);
      const T x = simd::pmul(sh, ux), y = simd::pmul(sh, uy);
      simd::store(px + k, x);
      simd::store(py + k, y);
      if constexpr (kDirect) {
        simd::store(ox + k, simd::padd(simd::load<T>(rx + k), x));
        simd::store(oy + k, simd::padd(simd::load<T>(ry + k), y));
        simd::store(oz + k, simd::padd(simd::load<T>(rz + k), zk));
      }
      if constexpr (WithVelocity) {
        const T a = simd::pmul(simd::pmul(s, dhk), simd::set1<T>(omega));
        simd::store(vxp + k, simd::pmul(a, ux));
        simd::store(vyp + k, simd::pmul(a, uy));
      }
    };
    // |V|, 1 / |V| (floored: a zero field gives u = 0, see above) and the stroke
    // min(|V| / omega, d1); returns the mask of lanes whose |V| is NaN or infinite.
    auto strokes = [&](auto lane, int k, auto& s, auto& r) {
      using T = decltype(lane);
      const T x = simd::load<T>(vx + k), y = simd::load<T>(vy + k);
      const T speed = simd::psqrt(simd::padd(simd::pmul(x, x), simd::pmul(y, y)));
      r = simd::pdiv(simd::set1<T>(1.0),
                     simd::pmax(speed, simd::set1<T>(std::numeric_limits<double>::min())));
      s = simd::pmin(simd::pmul(speed, simd::set1<T>(invOmega)), simd::set1<T>(maxStroke));
      return simd::pcmp_lt_or_nan(simd::set1<T>(std::numeric_limits<double>::max()), speed);
    };
    const bool reachLimited = c.maxStroke > minReachMin_;
    if (!reachLimited) {
      // Within every delta's minReach: no stroke needs the workspace's reach, one pass.
      const bool bad = simd::anyLane(n, [&](auto lane, int k) {
        decltype(lane) s{}, r{};
        const auto mask = strokes(lane, k, s, r);
        offsets(lane, k, s, r);
        return mask;
      });
      if (bad) {
        tickBlockPerDelta<WithVelocity>(first, n, c, out, vout, report);
        return;
      }
    } else {
      const bool bad = simd::anyLane(n, [&](auto lane, int k) {
        decltype(lane) s{}, r{};
        const auto mask = strokes(lane, k, s, r);
        simd::store(stroke.data() + k, s);
        simd::store(inv.data() + k, r);
        return mask;
      });
      if (bad) {
        tickBlockPerDelta<WithVelocity>(first, n, c, out, vout, report);
        return;
      }
      // Ask the workspace for its reach along u only where the stroke could exceed it.
      for (int k = 0; k < n; ++k) {
        if (stroke(k) > minReach_(first + k)) {
          const Vec2 u(vx[k] * inv(k), vy[k] * inv(k));
          stroke(k) = std::min(stroke(k), workspace_.maxStroke(first + k, u));
        }
      }
      simd::forEachLane(n, [&](auto lane, int k) {
        using T = decltype(lane);
        offsets(lane, k, simd::load<T>(stroke.data() + k), simd::load<T>(inv.data() + k));
      });
    }
    Eigen::Array<bool, Eigen::Dynamic, 1, Eigen::ColMajor, kBlock, 1> moved(n);
    const int clamped = workspaceClamp(workspace_, first, p, moved);
    report.clamped += clamped;
    if constexpr (WithVelocity) {
      if (clamped > 0) {
        for (int k = 0; k < n; ++k) {
          if (!moved(k)) continue;
          // The setpoint path is clamp(offset(t)); its derivative is the workspace's to give.
          // The lane's offset before the clamp, recomputed as the loop computed it.
          const double speed = std::sqrt(vx[k] * vx[k] + vy[k] * vy[k]);
          const double r = 1.0 / std::max(speed, std::numeric_limits<double>::min());
          const double s = reachLimited ? stroke(k) : std::min(speed * invOmega, maxStroke);
          const auto g = static_cast<std::size_t>(group[k]);
          const double sh = s * hs[g];
          const Vec3 before(sh * (vx[k] * r), sh * (vy[k] * r), zs[g]);
          const Vec3 vk =
              workspace_.clampVelocity(first + k, before, Vec3(v(k, 0), v(k, 1), v(k, 2)));
          v.row(k) = vk.transpose().array();
        }
      }
    }
    // Known-faulty and wall deltas leave the gait (gaitExit(), fixedOffset()).
    const bool someLeaveGait = mayLeaveGait();
    if (someLeaveGait) {
      for (int k = 0; k < n; ++k) {
        const int i = first + k;
        const GaitExit exit = gaitExit(i);
        if (exit == GaitExit::kNone) continue;
        if (moved(k)) --report.clamped;  // the gait offset it does not take
        moved(k) = true;                 // its row is written again below
        Vec3 pk, vk;
        fixedOffset(exit, i, pk, vk, report);
        p.row(k) = pk.transpose().array();
        if constexpr (WithVelocity) v.row(k) = vk.transpose().array();
      }
    }
    if constexpr (kDirect) {
      if (clamped > 0 || someLeaveGait) {
        for (int k = 0; k < n; ++k) {
          if (!moved(k)) continue;
          for (int col = 0; col < 3; ++col)
            out(first + k, col) = rest_(first + k, col) + p(k, col);
        }
      }
    } else {
      for (int col = 0; col < 3; ++col)
        storeColumn(out, col, first, n, rest[static_cast<std::size_t>(col)], p.col(col).data());
    }
    if constexpr (WithVelocity) {
      for (int col = 0; col < 3; ++col)
        storeColumn(vout, col, first, n, nullptr, v.col(col).data());
    }
  }

  /// Rows first .. first + n - 1 of column @p col of @p m: @p base + @p offset (@p base null:
  /// @p offset), through a pointer where @p m allows it.
  template <typename M>
  static void storeColumn(Eigen::MatrixBase<M>& m, int col, int first, int n, const double* base,
                          const double* offset) {
    if constexpr (kDirectColumns<M>) {
      namespace simd = detail::simd;
      double* dst = &m.derived().coeffRef(first, col);
      if (base) {
        simd::forEachLane(n, [&](auto lane, int k) {
          using T = decltype(lane);
          simd::store(dst + k, simd::padd(simd::load<T>(base + k), simd::load<T>(offset + k)));
        });
      } else {
        simd::forEachLane(n, [&](auto lane, int k) {
          using T = decltype(lane);
          simd::store(dst + k, simd::load<T>(offset + k));
        });
      }
    } else {
      for (int k = 0; k < n; ++k)
        m(first + k, col) = base ? base[k] + offset[k] : offset[k];
    }
  }

  /// tickBlock() one delta at a time.
  template <bool WithVelocity, typename P, typename V>
  void tickBlockPerDelta(int first, int n, const TickConstants& c, Eigen::MatrixBase<P>& out,
                         Eigen::MatrixBase<V>& vout, TickReport& report) const {
    for (int i = first; i < first + n; ++i) {
      Vec3 p, v;
      deltaOffset<WithVelocity>(i, c, p, v, report);
      writeRow<WithVelocity>(out, vout, i, p, v);
    }
  }

  /// Whether any delta may leave the gait this tick: a fault mask is set or the field has
  /// walls. False lets the batched tick skip the per-delta test.
  bool mayLeaveGait() const { return !faultMasked_.empty() || has_walls_v<Field>; }

  /// Why a delta leaves the gait this tick, if it does.
  enum class GaitExit : std::uint8_t {
    kNone,    ///< it follows the gait (or footprint activation parks it)
    kFaulty,  ///< the fault mask marks it: it holds its parking point (no field, gait or wall)
    kWall     ///< the field raises it as a wall: it stands at its wall offset and height
  };

  /// Whether and why delta @p i leaves the gait this tick: the one place the three tick paths
  /// (per delta, batched, with footprint activation) decide it, a known fault before a wall.
  EIGEN_ALWAYS_INLINE GaitExit gaitExit(int i) const {
    if (!faultMasked_.empty() && faultMasked_[static_cast<std::size_t>(i)])
      return GaitExit::kFaulty;
    if constexpr (has_walls_v<Field>) {
      if (field_.raised(i)) return GaitExit::kWall;
    }
    return GaitExit::kNone;
  }

  /// The offset @p p and velocity @p v (zero) of delta @p i, which leaves the gait for
  /// @p exit (not kNone), counted in @p report.
  EIGEN_ALWAYS_INLINE void fixedOffset(GaitExit exit, int i, Vec3& p, Vec3& v,
                                       TickReport& report) const {
    v.setZero();
    if (exit == GaitExit::kFaulty) {
      p << 0.0, 0.0, -faultParkDepth_;  // inside: setFaultMask checked
      ++report.faulty;
      return;
    }
    if constexpr (has_walls_v<Field>) {
      p << field_.wallOffset(i), options_.wallHeight;
      if (workspace_.clamp(i, p)) ++report.clamped;
      ++report.raised;
    }
  }

  /// The tick of delta @p i: its offset @p p from its rest point and velocity @p v, counted in
  /// @p report (the class documentation's steps, for one delta).
  template <bool WithVelocity>
  EIGEN_ALWAYS_INLINE void deltaOffset(int i, const TickConstants& c, Vec3& p, Vec3& v,
                                       TickReport& report) const {
    if (const GaitExit exit = gaitExit(i); exit != GaitExit::kNone) {
      fixedOffset(exit, i, p, v, report);
      return;
    }
    // Footprint activation: a parked delta holds its parking point (no field, no gait).
    double weight = 1.0, weightRate = 0.0;
    if (activation_.enabled()) {
      weight = activation_.weight(i, c.t, weightRate);
      if (weight <= 0.0) {
        p << 0.0, 0.0, -activation_.options().parkDepth;  // inside: setActivation checked
        v.setZero();
        ++report.parked;
        return;
      }
    }
    gaitOffset<WithVelocity>(i, c, weight, weightRate, c.hold, c.holdRate, p, v, report);
  }

  /// deltaOffset() of a delta in its gait, at activation weight @p weight in (0, 1] (rate
  /// @p weightRate, 1/s) and hold weight @p hold (rate @p holdRate, 1/s).
  template <bool WithVelocity>
  EIGEN_ALWAYS_INLINE void gaitOffset(int i, const TickConstants& c, double weight,
                                      double weightRate, double hold, double holdRate, Vec3& p,
                                      Vec3& v, TickReport& report) const {
    const Vec2 center(centers_(i, 0), centers_(i, 1));
    const Vec2 vel = field_.velocity(i, center);
    double speed = std::sqrt(vel.x() * vel.x() + vel.y() * vel.y());
    Vec2 u(1.0, 0.0);
    if (speed > 0.0 && speed <= std::numeric_limits<double>::max()) {
      u = vel * (1.0 / speed);
    } else if (!(speed == 0.0)) {
      // NaN or infinity in the field, or the squares of a large finite velocity overflowed.
      DELTAARRAY_CHECK(vel.allFinite(), "ArrayController::setpoints: field velocity at delta "
                                            << i << " is not finite: (" << vel.transpose()
                                            << ") m/s");
      const Vec2 scaled = vel / vel.cwiseAbs().maxCoeff();
      u = scaled / scaled.norm();
      speed = std::numeric_limits<double>::infinity();  // past any stroke: saturates
    }
    double stroke = 0.0;
    if (speed > 0.0) {
      stroke = std::min(speed * c.invOmega, c.maxStroke);
      // Ask the workspace for its reach along u only where the stroke could exceed it.
      if (stroke > minReach_(i)) stroke = std::min(stroke, workspace_.maxStroke(i, u));
    }
    const CycleSample& s = c.samples[static_cast<std::size_t>(group_[static_cast<std::size_t>(i)])];
    p << stroke * s.h * u, s.z + options_.carryHeight;
    if constexpr (WithVelocity) v << (stroke * s.dh * c.omega) * u, s.dz * c.omega;
    if (hold > 0.0) {
      // The hold: blended with the level stand L, p = (1 - w) p + w L, whose velocity is
      // (1 - w) v + w' (L - p).
      const Vec3 level(0.0, 0.0, holdZ_);
      if constexpr (WithVelocity) v = (1.0 - hold) * v + holdRate * (level - p);
      p = (1.0 - hold) * p + hold * level;
      ++report.held;
    }
    const Vec3 before = p;
    if (workspace_.clamp(i, p)) {
      ++report.clamped;
      // The setpoint path is clamp(offset(t)); its derivative is the workspace's to give
      // (motion along every active face kept, the part that would leave removed).
      if constexpr (WithVelocity) v = workspace_.clampVelocity(i, before, v);
    }
    if (weight < 1.0) blendWithParking<WithVelocity>(weight, weightRate, p, v, report);
  }

  /// A raised gait must stay inside the workspace at a cell centre: its z over one cycle
  /// (sampled finely) plus carryHeight, checked against delta 0's workspace. (Without a carry
  /// height a gait beyond the workspace is clamped and counted, as it always was.)
  void checkCarryHeight() const {
    constexpr const char* kWhere = "ArrayController";
    checkFinite(options_.carryHeight, kWhere, "options.carryHeight (m)");
    if (options_.carryHeight == 0.0) return;
    const auto [lo, hi] = gaitZRange();
    for (double z : {lo, hi}) {
      Vec3 p(0.0, 0.0, z + options_.carryHeight);
      DELTAARRAY_CHECK(!workspace_.clamp(0, p),
                       kWhere << ": options.carryHeight " << options_.carryHeight
                              << " m raises the gait's z range [" << lo << ", " << hi << "] m to ["
                              << lo + options_.carryHeight << ", " << hi + options_.carryHeight
                              << "] m, outside the workspace (hint: a smaller carry height or "
                                 "gait lift)");
    }
  }

  /// The lowest and highest z of the gait over one cycle (sampled finely), m.
  std::pair<double, double> gaitZRange() const {
    constexpr int kSamples = 256;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int k = 0; k < kSamples; ++k) {
      const double z = trajectory_.sample(kTwoPi * k / kSamples).z;
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
    return {lo, hi};
  }

  /// Footprint activation: a delta's gait offset p (velocity v) weighted against its parking
  /// point by its activation weight @p w; the blend's own rate @p rate moves it between them.
  template <bool WithVelocity>
  void blendWithParking(double w, double rate, Vec3& p, Vec3& v, TickReport& report) const {
    const Vec3 parked(0.0, 0.0, -activation_.options().parkDepth);  // inside: setActivation
    if constexpr (WithVelocity) v = w * v + rate * (p - parked);
    p = w * p + (1.0 - w) * parked;
    ++report.blending;
  }

  template <bool WithVelocity, typename P, typename V>
  void writeRow(Eigen::MatrixBase<P>& out, Eigen::MatrixBase<V>& vout, int i, const Vec3& p,
                const Vec3& v) const {
    out(i, 0) = rest_(i, 0) + p.x();
    out(i, 1) = rest_(i, 1) + p.y();
    out(i, 2) = rest_(i, 2) + p.z();
    if constexpr (WithVelocity) {
      vout(i, 0) = v.x();
      vout(i, 1) = v.y();
      vout(i, 2) = v.z();
    }
  }

  Grid grid_;
  Partition partition_;
  Trajectory trajectory_;
  Field field_;
  Workspace workspace_;
  ControllerOptions options_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> centers_;
  PointMatrix rest_;
  PointMatrix offsets_;
  std::vector<int> group_;
  Eigen::ArrayXd minReach_;   // detail::minReach of every delta, m
  double minReachMin_ = 0.0;  // its minimum
  Eigen::ArrayXd groupMask_;  // two phases: per delta, a bit mask of "in group 1"
  std::array<double, static_cast<std::size_t>(kPhases)> phaseOffset_{};
  FootprintActivation activation_;
  FaultSet faultMask_;                     // the known faults (empty: none)
  std::vector<std::uint8_t> faultMasked_;  // 1: masked; empty when nothing is
  double faultParkDepth_ = kFaultParkDepth;
  double holdZ_ = 0.0;                // the level stand's z above rest, m (holdHeight())
  HoldState hold_;                    // hold()'s
  std::vector<HoldState> partHolds_;  // per part of the activation (empty without one)
};

}  // namespace deltaarray
