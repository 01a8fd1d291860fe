#pragma once
/// @file
/// Faulty deltas, engine-agnostic: dead, stuck and weak fingertips (issue 14, beyond the
/// paper, which studies constant z offsets only).
///
/// A fault lives in the scene and is unknown to the controller unless it is told
/// (ArrayController::setFaultMask). Positions are relative to the delta's rest point, the
/// point the controller's setpoints are offsets from (ArrayController::restPoint: cell centre,
/// rest height, the controller's base offset), in world axes, m:
/// - `dead`: the fingertip sits at its lowest point, `parkDepth` below the rest point, and does
///   not move (zero velocity);
/// - `stuck`: the fingertip is frozen at `offset` from its rest point (zero velocity); a stuck
///   *raised* delta, e.g. at the wall height (0, 0, 0.012), is an obstacle the object must
///   avoid or clear;
/// - `weak`: the fingertip follows its commanded offset from the rest point scaled by
///   `strokeFactor` in (0, 1] (a reduced stroke), through a first-order lag of time constant
///   `tau` (s): dx/dt = (target - x) / tau, target = rest + strokeFactor (setpoint - rest).
/// An engine applies them after the controller and before its own defects: the scene's base z
/// offsets (unknown defects) and force-limit yield still move a faulty fingertip.
///
/// FaultedFingertips holds the state an engine needs (the faulty deltas, their rest points,
/// the weak ones' lags) and applies the faults to a matrix of setpoints without allocating.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// What is wrong with one delta.
enum class FaultKind : std::uint8_t {
  kNone,   ///< healthy: follows its setpoints
  kDead,   ///< parked at its lowest point, motionless
  kStuck,  ///< frozen at a fixed fingertip position
  kWeak,   ///< lagged and with a reduced stroke
};

/// What the library shows of a fault kind, written once: toString(), the replay page (which
/// reads names, colours and marks from its data, io/replay.hpp) and the report figures take it
/// from kFaultKinds, so that a new kind is added here (the enum, this table, FaultSet and
/// FaultedFingertips) and nowhere else.
struct FaultKindInfo {
  FaultKind kind;
  const char* name;     ///< snake_case token: toString(), summary files, the page's data
  const char* colour;   ///< CSS colour of its mark (the page's glyph and legend)
  const char* fill;     ///< CSS colour of its cell in static figures (lighter, for text on it)
  const char* mark;     ///< the page's glyph: "cross", "square" or "dashed_ring"
  const char* meaning;  ///< a few words for legends
};

/// Every fault kind but kNone, in the enum's order.
inline constexpr FaultKindInfo kFaultKinds[] = {
    {FaultKind::kDead, "dead", "#111111", "#9e9e9e", "cross", "parked at its lowest point"},
    {FaultKind::kStuck, "stuck", "#d97706", "#e57373", "square", "frozen in place"},
    {FaultKind::kWeak, "weak", "#b7950b", "#ffd54f", "dashed_ring", "lagged, reduced stroke"},
};

/// The entry of @p k in kFaultKinds; null for kNone (and for a value outside the enum).
constexpr const FaultKindInfo* faultKindInfo(FaultKind k) {
  for (const FaultKindInfo& info : kFaultKinds)
    if (info.kind == k) return &info;
  return nullptr;
}

/// The name of @p k: "none", or its kFaultKinds name ("dead", "stuck", "weak").
inline const char* toString(FaultKind k) {
  const FaultKindInfo* info = faultKindInfo(k);
  return info ? info->name : k == FaultKind::kNone ? "none" : "unknown";
}

/// The fault of one delta; build it with the named constructors, which validate.
struct DeltaFault {
  FaultKind kind = FaultKind::kNone;
  /// Dead and stuck: the fingertip's fixed offset from its rest point (world axes, m); a dead
  /// fingertip's is (0, 0, -parkDepth). Zero otherwise.
  Vec3 offset = Vec3::Zero();
  double tau = 0.0;           ///< weak: lag time constant, s (> 0); 0 otherwise
  double strokeFactor = 1.0;  ///< weak: scale of the commanded offset, in (0, 1]; 1 otherwise

  /// Default depth of a dead fingertip below its rest point, m: the floor of the controller's
  /// default workspace (ControllerOptions::zMin = -0.015).
  static constexpr double kDefaultParkDepth = 0.015;

  /// Healthy.
  static DeltaFault none() { return {}; }
  /// Dead: parked @p parkDepth (m, finite, >= 0) below its rest point.
  /// @throws invalid_argument for a negative depth or one outside the position range
  ///   (core/ranges.hpp).
  static DeltaFault dead(double parkDepth = kDefaultParkDepth) {
    checkNonNegative(parkDepth, "DeltaFault::dead", "parkDepth (m)");
    checkPosition(parkDepth, "DeltaFault::dead", "parkDepth (m)");
    DeltaFault f;
    f.kind = FaultKind::kDead;
    f.offset = Vec3(0.0, 0.0, -parkDepth);
    return f;
  }
  /// Stuck at @p offset (m) from its rest point. @throws invalid_argument for a non-finite one
  /// or one outside the position range (core/ranges.hpp).
  static DeltaFault stuck(const Vec3& offset) {
    DELTAARRAY_CHECK(offset.allFinite(), "DeltaFault::stuck: offset must be finite, got ("
                                             << offset.x() << ", " << offset.y() << ", "
                                             << offset.z() << ") m");
    checkPositions(offset, "DeltaFault::stuck", "offset (m)");
    DeltaFault f;
    f.kind = FaultKind::kStuck;
    f.offset = offset;
    return f;
  }
  /// Stuck raised: frozen @p height (m, within the position range) above its rest point, over
  /// the cell centre. @throws invalid_argument otherwise.
  static DeltaFault stuckRaised(double height) {
    checkPosition(height, "DeltaFault::stuckRaised", "height (m)");
    return stuck(Vec3(0.0, 0.0, height));
  }
  /// Weak: lag @p tau (s, finite, > 0), stroke scaled by @p strokeFactor (in (0, 1]).
  /// @throws invalid_argument otherwise.
  static DeltaFault weak(double tau, double strokeFactor) {
    checkPositive(tau, "DeltaFault::weak", "tau (s)");
    DELTAARRAY_CHECK(std::isfinite(strokeFactor) && strokeFactor > 0.0 && strokeFactor <= 1.0,
                     "DeltaFault::weak: strokeFactor must be in (0, 1], got " << strokeFactor);
    DeltaFault f;
    f.kind = FaultKind::kWeak;
    f.tau = tau;
    f.strokeFactor = strokeFactor;
    return f;
  }

  /// Whether the fingertip stands still (dead or stuck).
  bool fixed() const { return kind == FaultKind::kDead || kind == FaultKind::kStuck; }

  /// Checks a fault built field by field. @throws invalid_argument naming @p where.
  void validate(const char* where) const {
    switch (kind) {
      case FaultKind::kNone:
        return;
      case FaultKind::kDead:
      case FaultKind::kStuck:
        checkPositions(offset, where, "fault offset (m)");
        return;
      case FaultKind::kWeak:
        checkPositive(tau, where, "weak fault tau (s)");
        DELTAARRAY_CHECK(
            std::isfinite(strokeFactor) && strokeFactor > 0.0 && strokeFactor <= 1.0,
            where << ": weak fault strokeFactor must be in (0, 1], got " << strokeFactor);
        return;
    }
    DELTAARRAY_CHECK(false, where << ": fault kind must be one of the FaultKind enumerators, got "
                                  << static_cast<int>(kind));
  }
};

/// One fault per delta of an array, default none. An empty set (size 0) means no faults for
/// an array of any size.
class FaultSet {
 public:
  /// No deltas (no faults anywhere).
  FaultSet() = default;
  /// @p deltas healthy deltas. @throws invalid_argument when deltas < 0.
  explicit FaultSet(int deltas) {
    DELTAARRAY_CHECK(deltas >= 0, "FaultSet: number of deltas must be >= 0, got " << deltas);
    faults_.assign(static_cast<std::size_t>(deltas), DeltaFault{});
  }

  /// Number of deltas (0: an empty set).
  int size() const { return static_cast<int>(faults_.size()); }

  /// Gives delta @p index the fault @p fault (validated; DeltaFault::none() heals it).
  /// @throws invalid_argument for an index that does not exist or an invalid fault.
  FaultSet& set(int index, const DeltaFault& fault) {
    checkIndex(index, size(), "FaultSet::set", "delta index");
    fault.validate("FaultSet::set");
    faults_[static_cast<std::size_t>(index)] = fault;
    return *this;
  }
  /// Shorthands for set(index, DeltaFault::...) (same checks).
  FaultSet& setDead(int index, double parkDepth = DeltaFault::kDefaultParkDepth) {
    checkIndex(index, size(), "FaultSet::setDead", "delta index");
    return set(index, DeltaFault::dead(parkDepth));
  }
  FaultSet& setStuck(int index, const Vec3& offset) {
    checkIndex(index, size(), "FaultSet::setStuck", "delta index");
    return set(index, DeltaFault::stuck(offset));
  }
  FaultSet& setWeak(int index, double tau, double strokeFactor) {
    checkIndex(index, size(), "FaultSet::setWeak", "delta index");
    return set(index, DeltaFault::weak(tau, strokeFactor));
  }

  /// The fault of delta @p index. @throws invalid_argument for a bad index.
  const DeltaFault& operator[](int index) const {
    checkIndex(index, size(), "FaultSet", "delta index");
    return faults_[static_cast<std::size_t>(index)];
  }
  /// Kind of delta @p index's fault; kNone for every delta of an empty set.
  FaultKind kind(int index) const {
    return faults_.empty() ? FaultKind::kNone : (*this)[index].kind;
  }
  /// Whether delta @p index has a fault.
  bool faulty(int index) const { return kind(index) != FaultKind::kNone; }
  /// Number of faulty deltas.
  int count() const {
    return static_cast<int>(std::count_if(faults_.begin(), faults_.end(), [](const DeltaFault& f) {
      return f.kind != FaultKind::kNone;
    }));
  }
  /// Number of deltas with a fault of kind @p k.
  int count(FaultKind k) const {
    return static_cast<int>(std::count_if(faults_.begin(), faults_.end(),
                                          [k](const DeltaFault& f) { return f.kind == k; }));
  }
  /// Whether any delta is faulty.
  bool any() const { return count() > 0; }
  /// Indices of the faulty deltas, ascending (allocates).
  std::vector<int> faultyDeltas() const {
    std::vector<int> out;
    for (int i = 0; i < size(); ++i)
      if (faults_[static_cast<std::size_t>(i)].kind != FaultKind::kNone) out.push_back(i);
    return out;
  }

  /// Checks that the set is empty or has one entry per delta of an array of @p deltas, each
  /// valid. @throws invalid_argument naming @p where otherwise.
  void validate(int deltas, const char* where) const {
    DELTAARRAY_CHECK(faults_.empty() || size() == deltas,
                     where << ": faults must be empty or have one entry per delta (" << deltas
                           << "), got " << size()
                           << " (hint: FaultSet(n) for the grid's kSize deltas)");
    for (const DeltaFault& f : faults_)
      f.validate(where);
  }

 private:
  std::vector<DeltaFault> faults_;
};

/// How many faults of each kind randomFaults() draws.
struct FaultCounts {
  int dead = 0;         ///< dead deltas
  int stuckRaised = 0;  ///< deltas stuck at RandomFaultOptions::raisedHeight
  int weak = 0;         ///< weak deltas

  /// dead + stuckRaised + weak, summed in 64 bits (counts near INT_MAX must not overflow
  /// before randomFaults() compares the sum with the number of deltas).
  std::int64_t total() const {
    return std::int64_t{dead} + std::int64_t{stuckRaised} + std::int64_t{weak};
  }
};

/// The faults randomFaults() draws.
struct RandomFaultOptions {
  double parkDepth = DeltaFault::kDefaultParkDepth;  ///< dead: depth below rest, m (>= 0)
  /// Stuck raised: height above rest, m; the default is ControllerOptions::wallHeight, the
  /// height of a raised wall fingertip.
  double raisedHeight = 0.012;
  /// Weak: tau uniform in [weakTauMin, weakTauMax], s (0 < min <= max).
  double weakTauMin = 0.1, weakTauMax = 0.1;
  /// Weak: strokeFactor uniform in [weakStrokeMin, weakStrokeMax] (0 < min <= max <= 1).
  double weakStrokeMin = 0.5, weakStrokeMax = 0.5;
  /// The deltas that may fail (e.g. those on the object's path), distinct; empty: all.
  std::vector<int> candidates;
};

/// A seeded random fault set of @p deltas deltas with @p counts faults, on distinct deltas
/// drawn uniformly from the candidates (a Fisher-Yates shuffle on Rng(@p seed): the same seed,
/// counts and candidates give the same set on every platform). Dead deltas are drawn first,
/// then stuck-raised, then weak.
/// @throws invalid_argument for deltas < 0, a negative count, more faults than candidates (or
///   deltas), a candidate out of range or repeated, or invalid options.
inline FaultSet randomFaults(int deltas, const FaultCounts& counts, std::uint64_t seed,
                             const RandomFaultOptions& options = {}) {
  constexpr const char* kWhere = "randomFaults";
  DELTAARRAY_CHECK(deltas >= 0, kWhere << ": number of deltas must be >= 0, got " << deltas);
  DELTAARRAY_CHECK(counts.dead >= 0 && counts.stuckRaised >= 0 && counts.weak >= 0,
                   kWhere << ": fault counts must be >= 0, got dead " << counts.dead
                          << ", stuckRaised " << counts.stuckRaised << ", weak " << counts.weak);
  checkNonNegative(options.parkDepth, kWhere, "options.parkDepth (m)");
  checkPosition(options.parkDepth, kWhere, "options.parkDepth (m)");
  checkPosition(options.raisedHeight, kWhere, "options.raisedHeight (m)");
  checkPositive(options.weakTauMin, kWhere, "options.weakTauMin (s)");
  DELTAARRAY_CHECK(std::isfinite(options.weakTauMax) && options.weakTauMax >= options.weakTauMin,
                   kWhere << ": options.weakTauMax must be finite and >= weakTauMin ("
                          << options.weakTauMin << " s), got " << options.weakTauMax);
  DELTAARRAY_CHECK(options.weakStrokeMin > 0.0 && options.weakStrokeMin <= options.weakStrokeMax &&
                       options.weakStrokeMax <= 1.0,
                   kWhere << ": expected 0 < options.weakStrokeMin <= weakStrokeMax <= 1, got "
                          << options.weakStrokeMin << " and " << options.weakStrokeMax);
  std::vector<int> pool = options.candidates;
  if (pool.empty()) {
    pool.resize(static_cast<std::size_t>(deltas));
    for (int i = 0; i < deltas; ++i)
      pool[static_cast<std::size_t>(i)] = i;
  } else {
    std::vector<char> seen(static_cast<std::size_t>(deltas), 0);
    for (int c : pool) {
      checkIndex(c, deltas, kWhere, "candidate delta index");
      DELTAARRAY_CHECK(!seen[static_cast<std::size_t>(c)],
                       kWhere << ": candidates must be distinct, got delta " << c << " twice");
      seen[static_cast<std::size_t>(c)] = 1;
    }
  }
  const std::int64_t total64 = counts.total();
  DELTAARRAY_CHECK(total64 <= static_cast<std::int64_t>(pool.size()),
                   kWhere << ": " << total64 << " faults need as many distinct deltas, but only "
                          << pool.size() << (options.candidates.empty() ? " deltas" : " candidates")
                          << " are given");
  const int total = static_cast<int>(total64);  // <= pool.size() <= deltas: fits an int
  Rng rng(seed);
  // Partial Fisher-Yates: the first `total` entries of pool become a uniform random draw.
  for (int k = 0; k < total; ++k) {
    const auto j = static_cast<std::size_t>(k) +
                   static_cast<std::size_t>(rng.below(pool.size() - static_cast<std::size_t>(k)));
    std::swap(pool[static_cast<std::size_t>(k)], pool[j]);
  }
  FaultSet out(deltas);
  int k = 0;
  for (int n = 0; n < counts.dead; ++n)
    out.set(pool[static_cast<std::size_t>(k++)], DeltaFault::dead(options.parkDepth));
  for (int n = 0; n < counts.stuckRaised; ++n)
    out.set(pool[static_cast<std::size_t>(k++)], DeltaFault::stuckRaised(options.raisedHeight));
  for (int n = 0; n < counts.weak; ++n) {
    const double tau = rng.uniform(options.weakTauMin, options.weakTauMax);
    const double stroke = rng.uniform(options.weakStrokeMin, options.weakStrokeMax);
    out.set(pool[static_cast<std::size_t>(k++)], DeltaFault::weak(tau, stroke));
  }
  return out;
}

/// The faulty fingertips of a scene: applies a FaultSet to the controller's setpoints and
/// holds the weak fingertips' lag state. Everything but the constructor is allocation-free.
///
/// Use (the rollout protocol, sim/simulator.hpp): construct once from the world's faults;
/// setRest() whenever the controller's rest points may have changed; start() at the
/// beginning of a rollout; apply() to every setpoint matrix the engine sees; advance() once
/// after every engine step; stop() at the end. Outside start()/stop() a weak fingertip sits on its
/// target (no lag).
///
/// Within a step from t0 a weak fingertip stands at x(t) = x0 + (1 - exp(-(t - t0) / tau))
/// (target(t) - x0), exact for a target that is constant over the step, with velocity
/// (target(t) - x(t)) / tau, the lag's rate; advance(t) stores x(t) as the next x0, so the
/// fingertip's position and velocity are continuous across steps.
class FaultedFingertips {
 public:
  /// No faults.
  FaultedFingertips() = default;
  /// For @p faults (validated against its own size). Allocates.
  explicit FaultedFingertips(const FaultSet& faults) {
    faults.validate(faults.size(), "FaultedFingertips");
    for (int i = 0; i < faults.size(); ++i)
      if (faults.faulty(i)) entries_.push_back(Entry{i, faults[i], Vec3::Zero(), Vec3::Zero()});
  }

  /// Whether any fingertip is faulty.
  bool any() const { return !entries_.empty(); }
  /// Whether some fingertip is weak (has lag state).
  bool anyWeak() const {
    return std::any_of(entries_.begin(), entries_.end(),
                       [](const Entry& e) { return e.fault.kind == FaultKind::kWeak; });
  }

  /// Takes the rest points of the faulty deltas from @p restPoint (a callable: delta index ->
  /// world rest point Vec3, m). @throws invalid_argument for a non-finite rest point.
  template <typename RestPoint>
  void setRest(RestPoint&& restPoint) {
    for (Entry& e : entries_) {
      e.rest = restPoint(e.delta);
      DELTAARRAY_CHECK(e.rest.allFinite(), "FaultedFingertips::setRest: rest point of delta "
                                               << e.delta << " must be finite, got (" << e.rest.x()
                                               << ", " << e.rest.y() << ", " << e.rest.z()
                                               << ") m");
    }
  }

  /// Starts the lags at time @p t (s): each weak fingertip on its target for the commanded
  /// setpoints @p commanded (one row per delta, world, m).
  template <typename P>
  void start(double t, const Eigen::MatrixBase<P>& commanded) {
    for (Entry& e : entries_)
      if (e.fault.kind == FaultKind::kWeak) e.x0 = target(e, commanded);
    t0_ = t;
    lagging_ = true;
  }
  /// Ends the lags: weak fingertips sit on their targets again.
  void stop() { lagging_ = false; }
  /// Whether the lags run (between start() and stop()).
  bool lagging() const { return lagging_; }

  /// Replaces the rows of the faulty deltas in @p P and @p V (the commanded setpoints and
  /// velocities at time @p t, world, m and m/s) by where the faulty fingertips are.
  template <typename P, typename V>
  void apply(double t, Eigen::MatrixBase<P>& pos, Eigen::MatrixBase<V>& vel) const {
    for (const Entry& e : entries_) {
      const auto i = static_cast<Eigen::Index>(e.delta);
      if (e.fault.fixed()) {
        pos.row(i) = (e.rest + e.fault.offset).transpose();
        vel.row(i).setZero();
        continue;
      }
      const Vec3 goal = target(e, pos);
      if (!lagging_) {
        pos.row(i) = goal.transpose();
        vel.row(i) *= e.fault.strokeFactor;
        continue;
      }
      const Vec3 x = lagged(e, goal, t);
      pos.row(i) = x.transpose();
      vel.row(i) = ((goal - x) / e.fault.tau).transpose();
    }
  }

  /// Commits the lag state at time @p t (s, after the last start() or advance()) from the
  /// commanded setpoints @p commanded at t: the weak fingertips' positions at t become the
  /// starting points of the next step. apply() at t returns the same positions and velocities
  /// before and after, so the forces a state has cached stay valid.
  template <typename P>
  void advance(double t, const Eigen::MatrixBase<P>& commanded) {
    if (!lagging_) return;
    for (Entry& e : entries_)
      if (e.fault.kind == FaultKind::kWeak) e.x0 = lagged(e, target(e, commanded), t);
    t0_ = t;
  }

 private:
  struct Entry {
    int delta;
    DeltaFault fault;
    Vec3 rest;  // world rest point, m
    Vec3 x0;    // weak: position at t0_, world, m
  };

  template <typename P>
  static Vec3 target(const Entry& e, const Eigen::MatrixBase<P>& commanded) {
    const Vec3 p = commanded.row(static_cast<Eigen::Index>(e.delta)).transpose();
    return e.rest + e.fault.strokeFactor * (p - e.rest);
  }
  Vec3 lagged(const Entry& e, const Vec3& goal, double t) const {
    // x0 + (1 - decay) (goal - x0), not goal + decay (x0 - goal): at t = t0 it is x0 exactly.
    const double decay = std::exp(-std::max(0.0, t - t0_) / e.fault.tau);
    return e.x0 + (1.0 - decay) * (goal - e.x0);
  }

  std::vector<Entry> entries_;
  double t0_ = 0.0;  // time of the last start() or advance(), s
  bool lagging_ = false;
};

}  // namespace deltaarray
