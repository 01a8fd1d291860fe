#pragma once
/// @file
/// Footprint-aware activation: only the deltas under the object run their gait; the others
/// park below the object's reach (an extension of the paper, whose controllers move every
/// delta whether it carries the object or not).
///
/// Why (measured, docs/results.md "Why the attractor stops short"): a delta whose centre is
/// outside the footprint but within its stroke plus its fingertip radius of the edge touches
/// the object's edge from outside and pushes it back, against the carrying deltas under it;
/// the open-loop attractor locks about 0.5 spacings short of its goal that way.
///
/// The controller holds a FootprintActivation; ArrayController::observeObject() tells it where
/// the object is (measured, or estimated), once per tick. A delta is active while its centre
/// lies at least `margin` inside the footprint; when it enters or leaves, its weight w blends
/// between 1 (the gait) and 0 (parked: at its rest point lowered by `parkDepth`) over
/// `blendTime` along a smoothstep in time, so setpoints and their velocities stay continuous.
///
/// Several parts (issue 28): one FootprintActivation for all of them, each delta owned by at
/// most one part (observeParts(); a delta under two footprints is a conflict and parks), each
/// part's field and hold its own (control/part_fields.hpp, ArrayController::observeParts).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object.hpp"

namespace deltaarray {

/// Settings of a FootprintActivation.
struct FootprintActivationOptions {
  /// A delta is active while its centre lies at least this far inside the footprint, m
  /// (negative: it may lie outside by up to -margin). 0 (the default) keeps every fingertip
  /// centre whose delta is active inside the footprint at the middle of its stroke; see
  /// docs/results.md for the margins measured.
  double margin = 0.0;
  /// How far below its rest height a parked fingertip waits, m (> 0). The default, 10 mm, is
  /// 6 mm below the lowest point of the paper's 4 mm-lift ellipse: a parked fingertip cannot
  /// reach the underside of an object carried by the active ones, nor its edge.
  double parkDepth = 0.010;
  /// Time over which a delta switches between its gait and its parking point, s (> 0); the
  /// default is one cycle of the paper's gait.
  double blendTime = 0.5;
};

/// What the last observation of several parts found (FootprintActivation::observeParts).
struct PartsObservation {
  /// Deltas whose centre lies under two or more footprints (by the margin): claimed by no
  /// part, they park (FootprintActivation::kConflict). The plan keeps the footprints a
  /// clearance apart, so any conflict is a failure of the plan, reported, never a tie broken.
  int conflicts = 0;
  /// Parts whose footprint covers no delta centre by the margin (off the array, or between
  /// centres): nothing carries them; their PartStatus is kUncovered. The other parts go on.
  int uncovered = 0;
};

/// How one part stands at the last observation (FootprintActivation::partStatus).
enum class PartStatus : std::uint8_t {
  kCarried,   ///< its footprint covers at least one delta centre by the margin
  kUncovered  ///< it covers none (lifted off, off the array): a failure of this part alone
};

/// Which deltas carry which part, from the parts' footprints and poses; default-constructed,
/// disabled (every delta active, nothing parked).
///
/// With one part (the usual case) a delta runs its gait while its centre lies at least
/// margin inside the footprint and parks otherwise. With several parts (issue 28) each delta
/// belongs to at most one of them, its owner (owner()): the part whose footprint covers its
/// centre by the margin. A delta under no footprint parks; a delta under two or more is
/// claimed by none (claim() is kConflict, counted in PartsObservation::conflicts and
/// TickReport::conflicts) and parks too, since neither part's gait is right for it. A delta
/// changes hands through its parking point: it blends out of its old owner's gait (still
/// driven by that part's field, ArrayController with PartFields) down to weight 0, and at the
/// first observation that finds it parked it becomes the new owner's and blends into its gait:
/// setpoints stay continuous (observe once per tick, as a rollout does; the hand-over then
/// waits at the parking point for at most one tick).
class FootprintActivation {
 public:
  /// claim() of a delta under no footprint, and owner() of a parked delta.
  static constexpr int kNoPart = -1;
  /// claim() of a delta under two or more footprints (by the margin).
  static constexpr int kConflict = -2;

  /// Disabled: every delta always active.
  FootprintActivation() = default;

  /// Enabled for @p object (its shape and size; its mass is not used).
  /// @throws invalid_argument for an invalid object or options (non-finite margin,
  ///   non-positive park depth or blend time).
  explicit FootprintActivation(const ObjectSpec& object,
                               const FootprintActivationOptions& options = {})
      : FootprintActivation(std::vector<ObjectSpec>{object}, options) {}

  /// Enabled for several parts, @p parts (at least one; their shapes and sizes), in the order
  /// of the poses given to observeParts().
  /// @throws invalid_argument for no part, an invalid part or invalid options (as above).
  FootprintActivation(std::vector<ObjectSpec> parts, const FootprintActivationOptions& options)
      : parts_(std::move(parts)), options_(options), enabled_(true) {
    DELTAARRAY_CHECK(!parts_.empty(), "FootprintActivation: expected at least one part, got none");
    for (const ObjectSpec& part : parts_)
      part.validate();
    checkFinite(options.margin, "FootprintActivation", "margin (m)");
    checkPositive(options.parkDepth, "FootprintActivation", "parkDepth (m)");
    checkPositive(options.blendTime, "FootprintActivation", "blendTime (s)");
    // Beyond R - margin of the centre no point is margin inside the footprint (R: its
    // circumradius); the slack keeps rounding from ever excluding a delta that is.
    reach_.reserve(parts_.size());
    for (const ObjectSpec& part : parts_)
      reach_.push_back(part.footprintCircumradius() - options.margin + 1e-6);
    covered_.assign(parts_.size(), 0);
    coveredNext_ = covered_;
  }

  bool enabled() const { return enabled_; }
  /// The part (the first, with several parts); a default ObjectSpec when disabled (as before
  /// there were several).
  const ObjectSpec& object() const {
    static const ObjectSpec kNone{};
    return parts_.empty() ? kNone : parts_.front();
  }
  /// Number of parts (0 when disabled).
  int parts() const { return static_cast<int>(parts_.size()); }
  /// Part @p k. @throws invalid_argument for a bad index.
  const ObjectSpec& part(int k) const {
    checkIndex(k, parts(), "FootprintActivation::part", "part");
    return parts_[static_cast<std::size_t>(k)];
  }
  const FootprintActivationOptions& options() const { return options_; }

  /// Sizes the per-delta state for @p n deltas (allocates: the controller does it once, when
  /// it takes the activation). With one part every delta starts active (part 0's); with
  /// several, parked (no part is anywhere until the first observation, best made @p instant).
  void resize(int n) {
    DELTAARRAY_CHECK(n >= 1, "FootprintActivation::resize: expected n >= 1, got " << n);
    const bool one = parts() == 1;
    const auto size = static_cast<std::size_t>(n);
    level_.assign(size, one ? 1.0 : 0.0);
    target_.assign(size, one ? 1.0 : 0.0);
    owner_.assign(size, one ? 0 : kNoPart);
    claim_.assign(size, one ? 0 : kNoPart);
    claimNext_ = claim_;
    conflicts_ = 0;
    since_ = 0.0;
  }
  int size() const { return static_cast<int>(level_.size()); }

  /// The object is at @p center with heading @p yaw (world, m and rad) at time @p t (s):
  /// every delta whose centre (row i of @p centers, kSize x 2) lies at least margin inside
  /// the footprint becomes a target for its gait, the others for parking. With @p instant
  /// the weights jump to their targets (the start of a rollout); otherwise each blends from
  /// its value at @p t. Does nothing when disabled. Allocation-free.
  /// @throws invalid_argument for several parts (observeParts()), a non-finite time or pose, a
  ///   time outside the time range or a centre outside the position range (core/ranges.hpp),
  ///   or a footprint that covers no delta (nothing could carry the object there).
  template <typename Centers>
  void observe(double t, const Centers& centers, const Vec2& center, double yaw,
               bool instant = false) {
    if (!enabled_) return;
    DELTAARRAY_CHECK(parts() == 1, "FootprintActivation::observe: expected one part, got "
                                       << parts() << " (hint: observeParts)");
    checkTime(t, "FootprintActivation::observe", "time t (s)");
    DELTAARRAY_CHECK(center.allFinite() && std::isfinite(yaw),
                     "FootprintActivation::observe: expected a finite pose, got ("
                         << center.x() << ", " << center.y() << ", " << yaw << ")");
    checkPositions(center, "FootprintActivation::observe", "object centre (m)");
    checkCenters(centers, "FootprintActivation::observe");
    // Claims first (into the scratch, so that a footprint covering no delta changes nothing).
    const std::array<Pose2, 1> pose{Pose2(center, yaw)};
    const int conflicts = classify(centers, pose);
    DELTAARRAY_CHECK(coveredNext_[0] > 0,
                     "FootprintActivation::observe: the footprint at ("
                         << center.x() << ", " << center.y() << ") m, heading " << yaw
                         << " rad covers no delta centre by the margin of " << options_.margin
                         << " m: nothing could carry the object");
    commit(t, conflicts, instant);
  }

  /// The parts are at @p poses (world x, y, m, and heading, rad; one per part, in the
  /// constructor's order: any container with size() and operator[] giving a Pose2) at time
  /// @p t (s): each delta is claimed by the part whose footprint covers its centre by the
  /// margin, by none, or, under two or more footprints, is a conflict (the class
  /// documentation); each blends towards its claim's gait or its parking point from its value
  /// at @p t (@p instant: at once, the start of a rollout). A part that covers no delta is not
  /// an error here (partStatus(): its failure, not the others'). Does nothing when disabled
  /// (an empty result). Allocation-free.
  /// @return the conflicts and the uncovered parts.
  /// @throws invalid_argument for a number of poses other than parts(), a non-finite time or
  ///   pose, a time outside the time range or a centre outside the position range
  ///   (core/ranges.hpp); nothing is changed then.
  template <typename Centers, typename Poses>
  PartsObservation observeParts(double t, const Centers& centers, const Poses& poses,
                                bool instant = false) {
    if (!enabled_) return {};
    constexpr const char* kWhere = "FootprintActivation::observeParts";
    DELTAARRAY_CHECK(
        static_cast<int>(poses.size()) == parts(),
        kWhere << ": expected " << parts() << " poses (one per part), got " << poses.size());
    checkTime(t, kWhere, "time t (s)");
    for (int k = 0; k < parts(); ++k)
      checkPose(poses[static_cast<std::size_t>(k)], kWhere, "part pose");
    checkCenters(centers, kWhere);
    const int conflicts = classify(centers, poses);
    commit(t, conflicts, instant);
    PartsObservation out;
    out.conflicts = conflicts;
    for (int k = 0; k < parts(); ++k)
      out.uncovered += covered_[static_cast<std::size_t>(k)] == 0 ? 1 : 0;
    return out;
  }

  /// Weight of delta @p i at time @p t, in [0, 1] (1: its gait, 0: parked), and its time
  /// derivative into @p rate (1/s). Times before the last observation hold its value.
  double weight(int i, double t, double& rate) const {
    const auto k = static_cast<std::size_t>(i);
    const double r = ramp(i, t);
    const bool moving = r != target_[k] && t > since_;
    rate = moving ? 6.0 * r * (1.0 - r) * (target_[k] > level_[k] ? 1.0 : -1.0) / options_.blendTime
                  : 0.0;
    return r * r * (3.0 - 2.0 * r);  // smoothstep: continuous velocity at both ends
  }

  /// Whether delta @p i is heading for its gait (true) or its parking point.
  bool targetActive(int i) const { return target_[static_cast<std::size_t>(i)] > 0.5; }

  /// The part whose gait delta @p i runs, blends into or blends out of (its field drives it:
  /// PartFields), or kNoPart once it is parked; changes only at an observation.
  int owner(int i) const { return owner_[static_cast<std::size_t>(i)]; }
  /// What the last observation found at delta @p i: the one part whose footprint covers its
  /// centre by the margin, kNoPart (none) or kConflict (two or more).
  int claim(int i) const { return claim_[static_cast<std::size_t>(i)]; }
  /// Whether two or more footprints claimed delta @p i at the last observation.
  bool conflicted(int i) const { return claim_[static_cast<std::size_t>(i)] == kConflict; }
  /// Deltas claimed by two or more footprints at the last observation.
  int conflicts() const { return conflicts_; }
  /// Delta centres part @p k's footprint covered by the margin at the last observation
  /// (counting conflicts). @throws invalid_argument for a bad index.
  int covered(int k) const {
    checkIndex(k, parts(), "FootprintActivation::covered", "part");
    return covered_[static_cast<std::size_t>(k)];
  }
  /// Whether part @p k was carried (covered a delta) at the last observation.
  /// @throws invalid_argument for a bad index.
  PartStatus partStatus(int k) const {
    return covered(k) > 0 ? PartStatus::kCarried : PartStatus::kUncovered;
  }

 private:
  template <typename Centers>
  void checkCenters(const Centers& centers, const char* where) const {
    DELTAARRAY_CHECK(static_cast<int>(centers.rows()) == size(),
                     where << ": expected " << size() << " delta centres, got " << centers.rows());
  }

  /// Each delta's claim into claimNext_ and each part's covered count into coveredNext_;
  /// returns the conflicts. Changes nothing else.
  template <typename Centers, typename Poses>
  int classify(const Centers& centers, const Poses& poses) {
    std::fill(claimNext_.begin(), claimNext_.end(), kNoPart);
    std::fill(coveredNext_.begin(), coveredNext_.end(), 0);
    int conflicts = 0;
    for (int k = 0; k < parts(); ++k) {
      const auto pk = static_cast<std::size_t>(k);
      const Pose2& pose = poses[pk];
      const ObjectSpec& part = parts_[pk];
      const double reach2 = reach_[pk] * reach_[pk];
      const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
      for (int i = 0; i < size(); ++i) {
        const Vec2 d(centers(i, 0) - pose.x, centers(i, 1) - pose.y);
        if (reach_[pk] < 0.0 || d.squaredNorm() > reach2) continue;  // out of its reach
        const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
        if (!(part.footprintSignedDistanceLocal(local) >= options_.margin)) continue;
        ++coveredNext_[pk];
        int& claim = claimNext_[static_cast<std::size_t>(i)];
        if (claim == kNoPart) {
          claim = k;
        } else if (claim != kConflict) {
          claim = kConflict;
          ++conflicts;
        }
      }
    }
    return conflicts;
  }

  /// Takes classify()'s claims at time t: the owners, levels and targets (the class
  /// documentation's hand-over through the parking point).
  void commit(double t, int conflicts, bool instant) {
    for (int i = 0; i < size(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      const int claim = claimNext_[k];
      const int next = claim >= 0 ? claim : kNoPart;
      if (instant) {
        owner_[k] = next;
        level_[k] = next >= 0 ? 1.0 : 0.0;
      } else {
        const double r = ramp(i, t);
        // At its parking point a delta changes hands (or is nobody's); in a gait it first
        // blends out of its owner's.
        if (next != owner_[k] && r == 0.0) owner_[k] = next;
        level_[k] = r;
      }
      target_[k] = owner_[k] >= 0 && owner_[k] == next ? 1.0 : 0.0;
    }
    claim_.swap(claimNext_);
    covered_.swap(coveredNext_);
    conflicts_ = conflicts;
    since_ = t;
  }

  /// The linear ramp of delta i at time t, from its level at the last observation towards
  /// its target at 1 / blendTime.
  double ramp(int i, double t) const {
    const auto k = static_cast<std::size_t>(i);
    const double step = std::max(0.0, t - since_) / options_.blendTime;
    return target_[k] > level_[k] ? std::min(target_[k], level_[k] + step)
                                  : std::max(target_[k], level_[k] - step);
  }

  std::vector<ObjectSpec> parts_;
  FootprintActivationOptions options_;
  bool enabled_ = false;
  std::vector<double> reach_;     // per part: circumradius - margin (+ slack), m
  std::vector<double> level_;     // ramp value at the last observation, per delta
  std::vector<double> target_;    // 1: gait, 0: parked
  std::vector<int> owner_;        // per delta: the part whose field drives it, or kNoPart
  std::vector<int> claim_;        // per delta: the last observation's claim
  std::vector<int> claimNext_;    // classify()'s scratch: the new claims
  std::vector<int> covered_;      // per part: delta centres covered at the last observation
  std::vector<int> coveredNext_;  // classify()'s scratch
  int conflicts_ = 0;             // deltas in conflict at the last observation
  double since_ = 0.0;            // time of the last observation, s
};

}  // namespace deltaarray
