#pragma once
/// @file
/// Gait episodes (paper Sec. V): the object pushed across the array by a saturated uniform
/// field, measured for the REPS return R = c1 v - c2 h - c3 a, in parallel on RolloutWorkers.
///
/// Engine-agnostic like evaluation.hpp: the Controller's field must be a UniformField; what
/// varies between episodes (e.g. the trajectory's weights) is set on the worker's controller
/// before each episode.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/core/interrupt.hpp"
#include "deltaarray/core/parallel.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/fields.hpp"
#include "deltaarray/sim/metrics.hpp"
#include "deltaarray/sim/rollout.hpp"
#include "deltaarray/tasks/evaluation.hpp"

namespace deltaarray {

/// How a gait episode runs.
struct GaitEpisodeOptions {
  int ticks = 50;  ///< control ticks (50: 2.5 s, the object stays on an 8 x 8 array)
  /// The object starts this far behind the array's centre, along -direction, m.
  double startOffset = 0.07;
  /// Settling of the dropped object, excluded from every measure, s.
  double skipTime = 0.5;
  /// Field speed, m/s; the default saturates the stroke (the fingertips' full ellipse).
  double fieldSpeed = 1.0;
  /// An object carried off the array still moved as the gait made it: with more than this
  /// many samples recorded, the part before it left is measured.
  std::size_t minLeftArraySamples = 20;

  /// @throws invalid_argument naming @p where for ticks < 1 or a negative or non-finite
  ///   startOffset, skipTime or fieldSpeed.
  void validate(const char* where) const {
    DELTAARRAY_CHECK(ticks >= 1, where << ": ticks must be >= 1, got " << ticks);
    checkNonNegative(startOffset, where, "startOffset (m)");
    checkNonNegative(skipTime, where, "skipTime (s)");
    checkNonNegative(fieldSpeed, where, "fieldSpeed (m/s)");
  }
};

/// What one gait episode measured. Only a measured episode's numbers are results.
struct GaitEpisode {
  RolloutStatus status = RolloutStatus::kOk;  ///< how the rollout ended
  /// The engine refused the rollout (it threw invalid_argument, e.g. a fingertip motion too
  /// fast to resolve); the message is kept. Not measured.
  bool refused = false;
  std::string message;
  bool measured = false;  ///< ran to the end, or left the array after enough samples
  double speed = 0.0;     ///< average speed along the push direction, m/s (the paper's v)
  double vertical = 0.0;  ///< maximum vertical deviation, m (the paper's h)
  double accel = 0.0;     ///< maximum acceleration, m/s^2 (the paper's a)
  double flight = 0.0;    ///< fraction of the measured time with no fingertip touching

  /// Every member, once (core/fields.hpp): what mpi::Serializer writes.
  static constexpr auto fields() {
    return std::make_tuple(
        field("status", &GaitEpisode::status), field("refused", &GaitEpisode::refused),
        field("message", &GaitEpisode::message), field("measured", &GaitEpisode::measured),
        field("speed", &GaitEpisode::speed), field("vertical", &GaitEpisode::vertical),
        field("accel", &GaitEpisode::accel), field("flight", &GaitEpisode::flight));
  }
};
static_assert(listsEveryField<GaitEpisode>(),
              "GaitEpisode::fields() must list every member (core/fields.hpp)");

/// The REPS return of a gait episode (paper Sec. V), R = c1 v - c2 h - c3 a. The default
/// factors make each term of order one for the ellipse gait: 1 cm/s of speed, 2 mm of
/// vertical deviation and 1 m/s^2 of peak acceleration.
struct GaitReturn {
  double c1 = 1.0 / 0.01;   ///< per m/s
  double c2 = 0.5 / 0.002;  ///< per m
  double c3 = 0.5 / 1.0;    ///< per m/s^2
  double failed = -3.0;     ///< the return of an episode that was not measured

  /// The return of @p e: R when it was measured, `failed` otherwise.
  double operator()(const GaitEpisode& e) const {
    return e.measured ? c1 * e.speed - c2 * e.vertical - c3 * e.accel : failed;
  }
  /// The return of every episode of @p es, in order (what RepsType::tell takes).
  Eigen::VectorXd operator()(const std::vector<GaitEpisode>& es) const {
    Eigen::VectorXd r(static_cast<Eigen::Index>(es.size()));
    for (std::size_t k = 0; k < es.size(); ++k)
      r[static_cast<Eigen::Index>(k)] = (*this)(es[k]);
    return r;
  }
};

/// Means over the measured episodes of a batch.
struct GaitEpisodeMeans {
  int measured = 0;  ///< episodes averaged; the means are 0 when none was measured
  double speed = 0.0, vertical = 0.0, accel = 0.0, flight = 0.0;  ///< as in GaitEpisode
};

/// Runs one episode on @p engine, bound to @p controller: the controller's field becomes
/// UniformField::fromAngle(@p theta, fieldSpeed); the object starts startOffset behind the
/// centre of the controller's grid and is pushed for `ticks` ticks.
/// The rollout of an episode in direction @p theta (rad): sets @p controller's field to the
/// push along it and returns the request (start, ticks, metrics) runGaitEpisode() runs, e.g.
/// to run it once more with RolloutRequest::recordFingertips.
/// @throws invalid_argument for a non-finite theta or bad options.
template <typename Controller>
RolloutRequest gaitEpisodeRequest(Controller& controller, double theta,
                                  const GaitEpisodeOptions& options = {}) {
  static_assert(std::is_same_v<typename Controller::FieldType, UniformField>,
                "gaitEpisodeRequest: the controller's field must be a UniformField");
  checkFinite(theta, "gaitEpisodeRequest", "direction theta (rad)");
  options.validate("gaitEpisodeRequest");
  controller.field() = UniformField::fromAngle(theta, options.fieldSpeed);
  const Vec2 u(std::cos(theta), std::sin(theta));
  RolloutRequest req;
  req.start.position = controller.grid().bounds().center() - options.startOffset * u;
  req.ticks = options.ticks;
  req.metrics.direction = u;
  req.metrics.spacing = controller.grid().spacing();
  req.metrics.skipTime = options.skipTime;
  return req;
}

/// @throws invalid_argument for a non-finite theta or bad options (a refused rollout is a
///   result, GaitEpisode::refused).
template <typename Controller, typename Engine>
GaitEpisode runGaitEpisode(Controller& controller, Engine& engine, double theta,
                           const GaitEpisodeOptions& options = {}) {
  checkFinite(theta, "runGaitEpisode", "direction theta (rad)");
  options.validate("runGaitEpisode");
  const RolloutRequest req = gaitEpisodeRequest(controller, theta, options);
  GaitEpisode e;
  RolloutResult r;
  try {
    r = engine.rollout(req);
  } catch (const invalid_argument& error) {
    e.refused = true;
    e.message = error.what();
    return e;
  }
  e.status = r.status;
  std::optional<ObjectMetrics> m = r.metrics;
  if (r.status == RolloutStatus::kLeftArray && r.trajectory.size() > options.minLeftArraySamples)
    m = computeMetrics(r.trajectory, req.metrics);
  if (!m) return e;
  e.measured = true;
  e.speed = m->averageSpeedAlong;
  e.vertical = m->maxVerticalDeviation;
  e.accel = m->maxAcceleration;
  e.flight = r.airborneTime / std::max(1e-9, r.trajectory.back().t - options.skipTime);
  return e;
}

/// Runs @p n episodes on all of @p workers' threads, episode k's result in slot k: each calls
/// @p prepare(k, controller) on its worker's controller first (e.g. to set the trajectory's
/// weights), which returns the push direction theta (rad). Progress goes to @p progress.
/// @throws invalid_argument for n < 0, and what runGaitEpisode throws; interrupted_error
///   once Ctrl-C was pressed (core/interrupt.hpp), before the next episode starts.
template <typename Controller, typename Engine, typename Prepare>
std::vector<GaitEpisode> runGaitEpisodes(RolloutWorkers<Controller, Engine>& workers, long n,
                                         Prepare&& prepare, const GaitEpisodeOptions& options = {},
                                         ProgressReporter* progress = nullptr) {
  DELTAARRAY_CHECK(n >= 0, "runGaitEpisodes: n must be >= 0, got " << n);
  std::vector<GaitEpisode> out(static_cast<std::size_t>(n));
  parallelFor(n, {workers.size(), progress}, [&](long k, unsigned w) {
    throwIfInterrupted("runGaitEpisodes");  // Ctrl-C: a batch of episodes is no result
    Controller& c = workers.controller(w);
    const double theta = prepare(k, c);
    out[static_cast<std::size_t>(k)] = runGaitEpisode(c, workers.engine(w), theta, options);
  });
  return out;
}

/// Means of the measured episodes among @p count episodes of @p episodes from @p first.
/// @throws invalid_argument when the range does not lie within @p episodes.
inline GaitEpisodeMeans meanOfMeasured(const std::vector<GaitEpisode>& episodes, std::size_t first,
                                       std::size_t count) {
  DELTAARRAY_CHECK(first <= episodes.size() && count <= episodes.size() - first,
                   "meanOfMeasured: range [" << first << ", " << first + count
                                             << ") must lie within the " << episodes.size()
                                             << " episodes");
  GaitEpisodeMeans s;
  for (std::size_t k = first; k < first + count; ++k) {
    const GaitEpisode& e = episodes[k];
    if (!e.measured) continue;
    ++s.measured;
    s.speed += e.speed;
    s.vertical += e.vertical;
    s.accel += e.accel;
    s.flight += e.flight;
  }
  const double n = std::max(1, s.measured);
  s.speed /= n;
  s.vertical /= n;
  s.accel /= n;
  s.flight /= n;
  return s;
}

/// Means of all measured @p episodes.
inline GaitEpisodeMeans meanOfMeasured(const std::vector<GaitEpisode>& episodes) {
  return meanOfMeasured(episodes, 0, episodes.size());
}

}  // namespace deltaarray
