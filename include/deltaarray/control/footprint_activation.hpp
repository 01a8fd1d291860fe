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

#include <algorithm>
#include <cmath>
#include <vector>

#include "deltaarray/core/error.hpp"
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

/// Which deltas carry the object, from its footprint and pose; default-constructed, disabled
/// (every delta active, nothing parked).
class FootprintActivation {
 public:
  /// Disabled: every delta always active.
  FootprintActivation() = default;

  /// Enabled for @p object (its shape and size; its mass is not used).
  /// @throws invalid_argument for an invalid object or options (non-finite margin,
  ///   non-positive park depth or blend time).
  explicit FootprintActivation(const ObjectSpec& object,
                               const FootprintActivationOptions& options = {})
      : object_(object), options_(options), enabled_(true) {
    object_.validate();
    checkFinite(options.margin, "FootprintActivation", "margin (m)");
    checkPositive(options.parkDepth, "FootprintActivation", "parkDepth (m)");
    checkPositive(options.blendTime, "FootprintActivation", "blendTime (s)");
  }

  bool enabled() const { return enabled_; }
  const ObjectSpec& object() const { return object_; }
  const FootprintActivationOptions& options() const { return options_; }

  /// Sizes the per-delta state for @p n deltas, all active (allocates: the controller does it
  /// once, when it takes the activation).
  void resize(int n) {
    DELTAARRAY_CHECK(n >= 1, "FootprintActivation::resize: expected n >= 1, got " << n);
    level_.assign(static_cast<std::size_t>(n), 1.0);
    target_.assign(static_cast<std::size_t>(n), 1.0);
    next_.assign(static_cast<std::size_t>(n), 1.0);
    since_ = 0.0;
  }
  int size() const { return static_cast<int>(level_.size()); }

  /// The object is at @p center with heading @p yaw (world, m and rad) at time @p t (s):
  /// every delta whose centre (row i of @p centers, kSize x 2) lies at least margin inside
  /// the footprint becomes a target for its gait, the others for parking. With @p instant
  /// the weights jump to their targets (the start of a rollout); otherwise each blends from
  /// its value at @p t. Does nothing when disabled. Allocation-free.
  /// @throws invalid_argument for a non-finite time or pose, a time outside the time range or
  ///   a centre outside the position range (core/ranges.hpp), or a footprint that covers no
  ///   delta (nothing could carry the object there).
  template <typename Centers>
  void observe(double t, const Centers& centers, const Vec2& center, double yaw,
               bool instant = false) {
    if (!enabled_) return;
    checkTime(t, "FootprintActivation::observe", "time t (s)");
    DELTAARRAY_CHECK(center.allFinite() && std::isfinite(yaw),
                     "FootprintActivation::observe: expected a finite pose, got ("
                         << center.x() << ", " << center.y() << ", " << yaw << ")");
    checkPositions(center, "FootprintActivation::observe", "object centre (m)");
    DELTAARRAY_CHECK(static_cast<int>(centers.rows()) == size(),
                     "FootprintActivation::observe: expected " << size() << " delta centres, got "
                                                               << centers.rows());
    // Targets first (into next_, so that a footprint covering no delta changes nothing).
    const double c = std::cos(yaw), s = std::sin(yaw);
    int active = 0;
    for (int i = 0; i < size(); ++i) {
      const Vec2 d(centers(i, 0) - center.x(), centers(i, 1) - center.y());
      const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
      const bool in = object_.footprintSignedDistanceLocal(local) >= options_.margin;
      next_[static_cast<std::size_t>(i)] = in ? 1.0 : 0.0;
      active += in ? 1 : 0;
    }
    DELTAARRAY_CHECK(active > 0, "FootprintActivation::observe: the footprint at ("
                                     << center.x() << ", " << center.y() << ") m, heading " << yaw
                                     << " rad covers no delta centre by the margin of "
                                     << options_.margin << " m: nothing could carry the object");
    for (int i = 0; i < size(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      level_[k] = instant ? next_[k] : ramp(i, t);
      target_[k] = next_[k];
    }
    since_ = t;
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

 private:
  /// The linear ramp of delta i at time t, from its level at the last observation towards
  /// its target at 1 / blendTime.
  double ramp(int i, double t) const {
    const auto k = static_cast<std::size_t>(i);
    const double step = std::max(0.0, t - since_) / options_.blendTime;
    return target_[k] > level_[k] ? std::min(target_[k], level_[k] + step)
                                  : std::max(target_[k], level_[k] - step);
  }

  ObjectSpec object_;
  FootprintActivationOptions options_;
  bool enabled_ = false;
  std::vector<double> level_;   // ramp value at the last observation, per delta
  std::vector<double> target_;  // 1: gait, 0: parked
  std::vector<double> next_;    // observe()'s scratch: the new targets
  double since_ = 0.0;          // time of the last observation, s
};

}  // namespace deltaarray
