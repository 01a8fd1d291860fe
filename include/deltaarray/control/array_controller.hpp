#pragma once
/// @file
/// ArrayController: grid + phase partition + trajectory + field -> every fingertip setpoint.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "deltaarray/control/footprint_activation.hpp"
#include "deltaarray/control/workspace.hpp"
#include "deltaarray/core/error.hpp"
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
};

/// What one control tick did.
struct TickReport {
  int clamped = 0;   ///< deltas whose setpoint the workspace had to clamp
  int raised = 0;    ///< deltas standing as walls
  int parked = 0;    ///< deltas parked by footprint activation (weight 0)
  int blending = 0;  ///< deltas between their gait and their parking point
  int faulty = 0;    ///< deltas parked because the fault mask marks them (not in `parked`)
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
/// Wall deltas (fields with walls) hold still at the wall height instead, and deltas known to
/// be faulty (setFaultMask) are parked before anything else.
///
/// The trigonometry and the trajectory are evaluated once per phase group, not per delta,
/// so a tick costs a few flops per delta. Nothing is allocated per tick.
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
    checkNonNegative(trajectory_.stroke(), "ArrayController", "trajectory stroke (m)");
    Vec3 wall(0.0, 0.0, options.wallHeight);
    DELTAARRAY_CHECK(!workspace_.clamp(0, wall),
                     "ArrayController: options.wallHeight must lie inside the workspace, got "
                         << options.wallHeight << " m");
    checkCarryHeight();
    centers_.resize(kSize, 2);
    rest_.resize(kSize, 3);
    offsets_ = PointMatrix::Zero(kSize, 3);
    group_.resize(static_cast<std::size_t>(kSize));
    for (int i = 0; i < kSize; ++i) {
      centers_.row(i) = grid_.center(i).transpose();
      group_[static_cast<std::size_t>(i)] = partition_.group(grid_, i);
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
  /// Allocates (once). @throws invalid_argument if a parked fingertip would leave the
  ///   workspace (parkDepth below its floor).
  void setActivation(FootprintActivation activation) {
    if (activation.enabled()) {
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
  }
  const FootprintActivation& activation() const { return activation_; }
  /// Footprint activation weight of delta @p i at time @p t: 1 runs its gait, 0 parked,
  /// between: blending (always 1 without footprint activation). The fingertip records of a
  /// rollout hold it (FingertipFrame::activation). @throws invalid_argument for a bad index.
  double activationWeight(int i, double t) const {
    checkIndex(i, kSize, "ArrayController::activationWeight", "index");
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
  /// a rollout). Does nothing without footprint activation. Allocation-free.
  /// @throws invalid_argument for a non-finite pose or a footprint that covers no delta.
  void observeObject(double t, const Vec2& center, double yaw, bool instant = false) {
    activation_.observe(t, centers_, center, yaw, instant);
  }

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
  /// @throws invalid_argument for a non-finite t, a wrong shape, or a non-finite field value.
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
    checkFinite(t, "ArrayController::setpoints", "time t (s)");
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

    const double omega = kTwoPi / trajectory_.period();
    const double invOmega = 1.0 / omega;
    const double maxStroke = trajectory_.stroke();
    // The phase wraps exactly once per period; reduce t first so large times keep precision.
    const double cycles = t / trajectory_.period();
    const double phase = kTwoPi * (cycles - std::floor(cycles));
    std::array<CycleSample, static_cast<std::size_t>(kPhases)> samples;
    for (int g = 0; g < kPhases; ++g) {
      const double psi = phase + phaseOffset_[static_cast<std::size_t>(g)];
      const CycleSample& s = samples[static_cast<std::size_t>(g)] = trajectory_.sample(psi);
      DELTAARRAY_CHECK(
          std::isfinite(s.h) && std::isfinite(s.dh) && std::isfinite(s.z) && std::isfinite(s.dz),
          "ArrayController::setpoints: the trajectory's sample for phase group "
              << g << " at phase " << psi << " rad is not finite: h " << s.h << ", dh " << s.dh
              << ", z " << s.z << " m, dz " << s.dz << " m/rad");
    }

    TickReport report;
    const bool masking = !faultMasked_.empty();
    for (int i = 0; i < kSize; ++i) {
      Vec3 p, v;
      // Known-faulty deltas hold their parking point (no field, no gait, no wall).
      if (masking && faultMasked_[static_cast<std::size_t>(i)]) {
        p << 0.0, 0.0, -faultParkDepth_;  // inside: setFaultMask checked
        v.setZero();
        ++report.faulty;
        writeRow<WithVelocity>(out, vout, i, p, v);
        continue;
      }
      if constexpr (has_walls_v<Field>) {
        if (field_.raised(i)) {
          p << field_.wallOffset(i), options_.wallHeight;
          v.setZero();
          if (workspace_.clamp(i, p)) ++report.clamped;
          ++report.raised;
          writeRow<WithVelocity>(out, vout, i, p, v);
          continue;
        }
      }
      // Footprint activation: a parked delta holds its parking point (no field, no gait).
      double weight = 1.0, weightRate = 0.0;
      if (activation_.enabled()) {
        weight = activation_.weight(i, t, weightRate);
        if (weight <= 0.0) {
          p << 0.0, 0.0, -activation_.options().parkDepth;  // inside: setActivation checked
          v.setZero();
          ++report.parked;
          writeRow<WithVelocity>(out, vout, i, p, v);
          continue;
        }
      }
      const Vec2 c(centers_(i, 0), centers_(i, 1));
      const Vec2 vel = field_.velocity(i, c);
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
        stroke = std::min(speed * invOmega, maxStroke);
        // Ask the workspace for its reach along u only where the stroke could exceed it.
        if (stroke > detail::minReach(workspace_, i))
          stroke = std::min(stroke, workspace_.maxStroke(i, u));
      }
      const CycleSample& s = samples[static_cast<std::size_t>(group_[static_cast<std::size_t>(i)])];
      p << stroke * s.h * u, s.z + options_.carryHeight;
      if constexpr (WithVelocity) v << (stroke * s.dh * omega) * u, s.dz * omega;
      const Vec3 before = p;
      if (workspace_.clamp(i, p)) {
        ++report.clamped;
        // The setpoint path is clamp(offset(t)); its derivative is the workspace's to give
        // (motion along every active face kept, the part that would leave removed).
        if constexpr (WithVelocity) v = workspace_.clampVelocity(i, before, v);
      }
      if (weight < 1.0) blendWithParking<WithVelocity>(weight, weightRate, p, v, report);
      writeRow<WithVelocity>(out, vout, i, p, v);
    }
    return report;
  }

  /// A raised gait must stay inside the workspace at a cell centre: its z over one cycle
  /// (sampled finely) plus carryHeight, checked against delta 0's workspace. (Without a carry
  /// height a gait beyond the workspace is clamped and counted, as it always was.)
  void checkCarryHeight() const {
    constexpr const char* kWhere = "ArrayController";
    checkFinite(options_.carryHeight, kWhere, "options.carryHeight (m)");
    if (options_.carryHeight == 0.0) return;
    constexpr int kSamples = 256;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int k = 0; k < kSamples; ++k) {
      const double z = trajectory_.sample(kTwoPi * k / kSamples).z;
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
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
  std::array<double, static_cast<std::size_t>(kPhases)> phaseOffset_{};
  FootprintActivation activation_;
  FaultSet faultMask_;                     // the known faults (empty: none)
  std::vector<std::uint8_t> faultMasked_;  // 1: masked; empty when nothing is
  double faultParkDepth_ = kFaultParkDepth;
};

}  // namespace deltaarray
