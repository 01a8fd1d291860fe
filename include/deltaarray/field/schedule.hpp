#pragma once
/// @file
/// FieldSchedule: a sequence of fields, each for a duration, run open loop (the sensorless
/// plans of issue 30: a sequence of squeezes at different angles).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// A sequence of fields of one type @p F, stage k for its duration: the field of the stage
/// whose time span [start_k, start_k + duration_k) holds the time set, the last stage's from
/// the schedule's end on (a plan's last squeeze keeps the part where it came to rest).
///
/// The schedule has no clock, as ProbedField: setTime(t) selects the stage of the tick that
/// starts at t (a job's feedback, or the caller's loop, calls it after every tick with the
/// sample's time; times within 1e-9 s of a stage's end count as the next stage, so tick times
/// that are sums of tick lengths land where they should). Nothing in it depends on the part:
/// it is open loop. Walls are not forwarded: apply withWalls() to the schedule, last.
template <typename F>
class FieldSchedule {
  static_assert(is_velocity_field_v<F>, "deltaarray: FieldSchedule needs a VelocityField type");
  static_assert(!has_walls_v<F>,
                "deltaarray: apply withWalls() last: a schedule of wall fields would drop them");

 public:
  /// One stage: a field and how long it runs, s.
  struct Stage {
    F field;
    double duration = 0.0;  ///< s (finite, >= 0; a stage of 0 s is skipped)
  };

  /// The schedule of @p stages, at time 0.
  /// @throws invalid_argument naming FieldSchedule for no stages, or a duration that is
  ///   negative, not finite or beyond the time range (kMaxTimeS, core/ranges.hpp), or a total
  ///   beyond it.
  explicit FieldSchedule(std::vector<Stage> stages) : stages_(std::move(stages)) {
    DELTAARRAY_CHECK(!stages_.empty(),
                     "FieldSchedule: expected at least one stage, got an empty schedule");
    starts_.reserve(stages_.size());
    double start = 0.0;
    for (std::size_t k = 0; k < stages_.size(); ++k) {
      const double d = stages_[k].duration;
      DELTAARRAY_CHECK(std::isfinite(d) && d >= 0.0 && d <= kMaxTimeS,
                       "FieldSchedule: stage " << k << "'s duration must be finite and in [0, "
                                               << kMaxTimeS << "] s, got " << d);
      starts_.push_back(start);
      start += d;
    }
    DELTAARRAY_CHECK(start <= kMaxTimeS, "FieldSchedule: the total duration must be <= "
                                             << kMaxTimeS << " s (core/ranges.hpp), got " << start);
    total_ = start;
    // The last stage that runs: trailing stages of 0 s are skipped like the others (with
    // none that runs, the last stage).
    last_ = stages_.size() - 1;
    while (last_ > 0 && stages_[last_].duration == 0.0)
      --last_;
    setTime(0.0);
  }

  /// Selects the stage of time @p t, s (before 0: the first; from duration() on: the last
  /// that lasts longer than 0 s).
  /// Allocation-free; O(log stages).
  /// @throws invalid_argument for a time outside the time range (the stage is kept).
  void setTime(double t) {
    checkTime(t, "FieldSchedule::setTime", "time t (s)");
    time_ = t;
    // The last stage whose start is at or before t (within 1e-9 s), a zero-length stage
    // giving way to the one after it.
    std::size_t lo = 0, hi = starts_.size();
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (starts_[mid] <= t + 1e-9)
        lo = mid;
      else
        hi = mid;
    }
    current_ = std::min(lo, last_);
  }

  /// VelocityField: the current stage's velocity, m/s.
  Vec2 velocity(int index, const Vec2& world_p) const {
    return stages_[current_].field.velocity(index, world_p);
  }

  /// Batched velocity() (field_traits.hpp): the current stage's, batched when it is.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    fieldVelocities(stages_[current_].field, first, world_p, out);
  }

  /// The number of stages.
  int stages() const { return static_cast<int>(stages_.size()); }
  /// Stage @p k. @throws invalid_argument for k outside [0, stages()).
  const Stage& stage(int k) const {
    checkIndex(k, stages(), "FieldSchedule::stage", "stage");
    return stages_[static_cast<std::size_t>(k)];
  }
  /// When stage @p k starts, s. @throws invalid_argument for k outside [0, stages()).
  double start(int k) const {
    checkIndex(k, stages(), "FieldSchedule::start", "stage");
    return starts_[static_cast<std::size_t>(k)];
  }
  /// The index of the stage setTime() selected.
  int current() const { return static_cast<int>(current_); }
  /// The field of the stage setTime() selected.
  const F& field() const { return stages_[current_].field; }
  /// The time last set, s.
  double time() const { return time_; }
  /// The sum of the durations, s.
  double duration() const { return total_; }
  /// True from the end of the last stage on.
  bool finished() const { return time_ >= total_; }

 private:
  std::vector<Stage> stages_;
  std::vector<double> starts_;
  double total_ = 0.0;
  double time_ = 0.0;
  std::size_t current_ = 0;
  std::size_t last_ = 0;  // the last stage that runs (the constructor)
};

}  // namespace deltaarray
