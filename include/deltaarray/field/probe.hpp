#pragma once
/// @file
/// A seeded per-delta probe on top of any field: a small zero-mean perturbation of each
/// delta's commanded velocity that makes the object's response reveal which deltas act
/// (issue 14: unknown faults are detectable; control/anomaly_score.hpp explains why a rigid
/// command alone cannot show a dead delta).

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// Settings of a ProbedField.
struct ProbeOptions {
  /// a: the probe's speed at every delta, m/s (finite, >= 0; 0 turns it off). Keep the wrapped
  /// field's largest speed plus a below 2 pi d1 / period (the gait's unsaturated range, see
  /// PoseFeedback) so that the probe is not clipped by the stroke limit.
  double amplitude = 0.01;
  /// How long each draw holds, s (finite, >= kMinTimeStepS = 1 ns, core/ranges.hpp, so that
  /// a time within the time range is at most 3.2e16 draws); one gait period keeps every
  /// stance of every delta on one draw.
  double interval = 0.5;
  /// The probe is off from this time on, s (>= 0; infinity: always on). Probing only the first
  /// part of a task leaves its end to the wrapped field alone.
  double until = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 0;  ///< seed of the draws (the same seed, the same probe)

  /// @throws invalid_argument naming @p where for a value outside the ranges above.
  void validate(const char* where) const {
    checkNonNegative(amplitude, where, "probe amplitude (m/s)");
    checkPositive(interval, where, "probe interval (s)");
    DELTAARRAY_CHECK(interval >= kMinTimeStepS,
                     where << ": probe interval must be >= " << kMinTimeStepS
                           << " s (core/ranges.hpp), got " << interval << " s");
    DELTAARRAY_CHECK(
        !std::isnan(until) && until >= 0.0,
        where << ": probe 'until' must be >= 0 s (infinity: always on), got " << until);
  }
};

/// The field @p F plus a probe: V_i(p) = F_i(p) + a xi_i(k), where xi_i(k) is a unit vector
/// at a uniformly random angle, drawn for delta i and draw k = floor(t / interval) from the
/// seed by a counter-based hash (SplitMix64, Rng::derive), so nothing is stored per delta, a
/// draw costs a few multiplications, and the same seed gives the same probe on every
/// platform. The probe has zero mean over deltas and draws, and is zero from
/// ProbeOptions::until on.
///
/// The field has no clock: setTime(t) selects the draw for the tick that starts at t (a job's
/// feedback calls it after every tick with the sample's time). measure(...) is forwarded to
/// the wrapped field, so a ProbedField of a feedback law is still that law for poseJobs(),
/// sensedPoseJobs() and the like; inner() reaches the rest of the law.
///
/// Walls are not forwarded: wrap the field in the probe first, then apply withWalls().
template <typename F>
class ProbedField {
  static_assert(is_velocity_field_v<F>, "deltaarray: ProbedField needs a VelocityField type");
  static_assert(!has_walls_v<F>,
                "deltaarray: apply withWalls() last: a probed field would drop the walls");

 public:
  /// @p inner plus the probe of @p options, at time 0.
  /// @throws invalid_argument for invalid options.
  ProbedField(F inner, const ProbeOptions& options) : inner_(std::move(inner)), options_(options) {
    options.validate("ProbedField");
    setTime(0.0);
  }

  /// VelocityField: the wrapped field's velocity plus offset(@p index), m/s.
  Vec2 velocity(int index, const Vec2& world_p) const {
    return inner_.velocity(index, world_p) + offset(index);
  }

  /// Batched velocity() (field_traits.hpp): the wrapped field's, batched when it is, plus
  /// each row's offset (one hash and one sine and cosine per delta while the probe is on).
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    fieldVelocities(inner_, first, world_p, out);
    if (!on_) return;
    for (Eigen::Index k = 0; k < out.rows(); ++k) {
      const Vec2 o = offset(first + static_cast<int>(k));
      out(k, 0) += o.x();
      out(k, 1) += o.y();
    }
  }

  /// The probe's velocity at delta @p index for the current draw, m/s (zero when off).
  Vec2 offset(int index) const {
    if (!on_) return Vec2::Zero();
    const std::uint64_t h =
        Rng::derive(drawSeed_, static_cast<std::uint64_t>(static_cast<std::int64_t>(index)));
    const double angle = kTwoPi * (static_cast<double>(h >> 11) * 0x1.0p-53);
    return options_.amplitude * Vec2(std::cos(angle), std::sin(angle));
  }

  /// Selects the draw for time @p t (s): k = floor(t / interval) (times within 1e-9 of an
  /// interval's end count as the next one, so tick times that are sums of tick lengths land
  /// where they should), off from options().until on. Allocation-free.
  /// @throws invalid_argument for a time outside the time range, +-kMaxTimeS
  ///   (core/ranges.hpp; the draw is kept): t / interval must fit the draw's 64-bit index.
  void setTime(double t) {
    checkTime(t, "ProbedField::setTime", "time t (s)");
    time_ = t;
    draw_ = static_cast<std::int64_t>(std::floor(t / options_.interval + 1e-9));
    drawSeed_ = Rng::derive(options_.seed, static_cast<std::uint64_t>(draw_));
    on_ = options_.amplitude > 0.0 && t < options_.until;
  }

  /// Forwards to the wrapped field's measure(...) (feedback laws; absent when the wrapped
  /// field has none).
  template <typename... Args, typename G = F>
  auto measure(Args&&... args)
      -> decltype(std::declval<G&>().measure(std::forward<Args>(args)...)) {
    return inner_.measure(std::forward<Args>(args)...);
  }

  /// The time of the current draw, s.
  double time() const { return time_; }
  /// The current draw's index k.
  std::int64_t draw() const { return draw_; }
  /// Whether the probe is on at time().
  bool active() const { return on_; }
  const ProbeOptions& options() const { return options_; }
  F& inner() { return inner_; }
  const F& inner() const { return inner_; }

 private:
  F inner_;
  ProbeOptions options_;
  double time_ = 0.0;
  std::int64_t draw_ = 0;
  std::uint64_t drawSeed_ = 0;
  bool on_ = false;
};

/// @p f plus the probe of @p options. @throws invalid_argument for invalid options.
template <typename F>
ProbedField<F> probed(F f, const ProbeOptions& options) {
  return ProbedField<F>(std::move(f), options);
}

}  // namespace deltaarray
