#pragma once
/// @file
/// ArraySimulator: the delta array and its carried parts (one object, or several: World::
/// otherParts) on a physics engine, and the rollout protocol every engine shares, written once
/// over the engine interface of sim/physics_engine.hpp.
///
/// The engine moves bodies and resolves contact. The protocol does the rest: it places the
/// object at the start and checks the placement (geometry, sim/contact_geometry.hpp), samples
/// the fingertips' motion bound for the engine, composes the fingertip positions (the
/// controller's setpoints, then the faults, then the base z offsets, then the force-limit
/// yield), advances the weak fingertips' lags and the yield once per engine step, sums the
/// flight time, tests for tunnelling, records one sample (and optionally one fingertip
/// frame) per tick, and ends the rollout with a status: the engine's failure, tunnelling,
/// the termination rules, RolloutRequest::stopWhen; then it calls onTick and forgets its
/// cached setpoints. The metrics come from the recorded trajectory.
///
/// With several parts (a multi-part engine, is_multi_part_engine) the placement, the
/// tunnelling test, the samples and the termination rules are each part's; the starts must
/// not overlap (geometry/shape_gap.hpp); a rollout ends when any part's does, its message
/// naming the part. The force limit (World::yield) is one part's only: a world of several
/// parts with a force limit is refused.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/shape_gap.hpp"
#include "deltaarray/sim/contact_geometry.hpp"
#include "deltaarray/sim/engine.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/sim/fingertip_yield.hpp"
#include "deltaarray/sim/metrics.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/physics_engine.hpp"
#include "deltaarray/sim/rollout.hpp"
#include "deltaarray/sim/termination.hpp"
#include "deltaarray/sim/world.hpp"

namespace deltaarray {

namespace detail {
/// Whether a controller has `period()` (the cycle of its fingertip trajectory, s).
template <typename C, typename = void>
struct has_period : std::false_type {};
template <typename C>
struct has_period<C, std::void_t<decltype(double(std::declval<const C&>().period()))>>
    : std::true_type {};

/// Whether a controller has `restPoint(int)` (delta i's rest point, world, m).
template <typename C, typename = void>
struct has_rest_point : std::false_type {};
template <typename C>
struct has_rest_point<C, std::void_t<decltype(Vec3(std::declval<const C&>().restPoint(0)))>>
    : std::true_type {};

/// Whether a controller has footprint activation (`activation()` and
/// `activationWeight(int, double)`).
template <typename C, typename = void>
struct has_footprint_activation : std::false_type {};
template <typename C>
struct has_footprint_activation<
    C, std::void_t<decltype(bool(std::declval<const C&>().activation().enabled())),
                   decltype(double(std::declval<const C&>().activationWeight(0, 0.0)))>>
    : std::true_type {};

/// Whether an engine has the optional `void pose(Mat3& world_R_body, Vec3& origin) const`:
/// the object's pose now as the engine holds it. The protocol's per-step geometry (tunnelling,
/// force-limit yield) then uses the very rotation the engine's contact force uses, instead of
/// one rebuilt from body().orientation (equal to the last bits only), and skips body().
template <typename E, typename = void>
struct has_engine_pose : std::false_type {};
template <typename E>
struct has_engine_pose<E, std::void_t<decltype(std::declval<const E&>().pose(
                              std::declval<Mat3&>(), std::declval<Vec3&>()))>> : std::true_type {};

/// Everything of ArraySimulator that does not depend on the controller's type: the world,
/// the engine, the fingertip composition and the rollout protocol. A template of the engine
/// only: a program that simulates several controller types on one engine compiles the
/// protocol once; ArraySimulator adds the controller through the six hooks below.
template <typename Engine>
class RolloutCore : private FingertipSource {
  static_assert(checkPhysicsEngine<Engine>());

 public:
  RolloutCore(const RolloutCore&) = delete;
  RolloutCore& operator=(const RolloutCore&) = delete;
  virtual ~RolloutCore() = default;

  /// Runs one rollout (see ArrayEngine::rollout()).
  /// @throws invalid_argument for a bad request (RolloutRequest::validate()), an object whose
  ///   centre is off the array, without a fingertip under it, or intersecting a fingertip at
  ///   t = 0, or a start or fingertip motion the engine refuses (Engine::reset() says why).
  RolloutResult runRollout(const RolloutRequest& request);

  /// The object's state at t = 0 of a rollout from @p start: level at heading start.yaw,
  /// its bottom on the highest fingertip under it (or at start.bottomZ), moving at
  /// start.velocity without spin. Validated as in rollout().
  BodyState startState(const ObjectStart& start) const { return startState(0, start); }
  /// startState() of part @p part (World::part()).
  BodyState startState(int part, const ObjectStart& start) const;

  /// Forgets the cached fingertip setpoints (and the faulty deltas' rest points). Call after
  /// changing the controller (its field, trajectory or base offsets) while driving the
  /// engine yourself; rollout(), startState() and restingBottomZ() do it.
  void invalidateFingertipCache() const {
    setpointCacheValid_ = false;
    faultRestValid_ = false;
    forgetFingertips();
  }

  /// The penetration at which a force-limited fingertip yields (World::yield), m: the
  /// engine's depthAtForce(maxForce) as of the last rollout's reset when the engine has that
  /// member (sim/physics_engine.hpp), otherwise (and before the first rollout) the world's
  /// Hunt-Crossley depth (maxForce / k)^{2/3}; infinity without a limit.
  double yieldDepth() const { return yieldDepth_; }

  /// World z at which the bottom of the object, centred at @p xy with heading @p yaw, rests
  /// on the highest fingertip at time @p t, m; -infinity when no fingertip is below it.
  double restingBottomZ(const Vec2& xy, double yaw, double t = 0.0) const {
    return restingBottomZ(world_.object, xy, yaw, t);
  }
  /// restingBottomZ() of a part @p part (ObjectSpec) centred at @p xy with heading @p yaw.
  double restingBottomZ(const ObjectSpec& part, const Vec2& xy, double yaw, double t) const;

  /// The world (validated).
  const World& world() const { return world_; }
  /// The carried object.
  const ObjectSpec& object() const { return world_.object; }
  /// The physics engine (for driving it yourself).
  Engine& engine() { return engine_; }
  /// The physics engine.
  const Engine& engine() const { return engine_; }

 protected:
  /// Builds the world of @p deltas fingertips on the engine.
  /// @throws invalid_argument for an invalid world (World::validate()) or engine options,
  ///   or a world the engine cannot represent.
  RolloutCore(int deltas, World world, const typename Engine::Options& options);

  /// The controller's setpoints at @p t (deltas x 3, world frame, m and m/s).
  virtual void setpointsAt(double t, PointMatrix& P, PointMatrix& V) const = 0;
  /// The array's bounds (world x, y).
  virtual Box2 arrayBounds() const = 0;
  /// Whether @p p lies over a cell of the array.
  virtual bool onArray(const Vec2& p) const = 0;
  /// The fingertip trajectory's cycle, s; empty when the controller has none.
  virtual std::optional<double> cyclePeriod() const = 0;
  /// Rest point of delta @p i (world, m), which fault offsets are relative to; only asked for
  /// when World::faults has a fault.
  virtual Vec3 restPointAt(int i) const = 0;
  /// The controller's footprint activation weight of every delta at @p t into @p w (sized by
  /// the callee); empty when it parks none.
  virtual void activationAt(double t, Eigen::VectorXd& w) const = 0;

 private:
  int fingertipCount() const override { return deltas_; }
  std::optional<std::uint64_t> revision() const override { return revision_; }
  void fingertips(double t, PointMatrix& P, PointMatrix& V) const override {
    // An engine's internal stages and the per-step bookkeeping ask for the same time
    // repeatedly.
    if (cacheValid_ && t == cacheTime_) {
      P = cacheP_;
      V = cacheV_;
      return;
    }
    commandedFingertips(t, P, V);
    if (yielded_) P += yieldOffsets_;
    cacheP_ = P;
    cacheV_ = V;
    cacheTime_ = t;
    cacheValid_ = true;
  }
  /// Forgets the fingertips (and the engine's summaries keyed on the revision) but not the
  /// controller's setpoints: after the yield offsets changed.
  void forgetFingertips() const {
    cacheValid_ = false;
    ++revision_;
  }
  /// The controller's setpoints at @p t, from the cache when the last time asked for was @p t:
  /// the force limit and the weak fingertips' lags ask for the time of the step just taken,
  /// whose forces the engine has just evaluated.
  void controllerSetpoints(double t, PointMatrix& P, PointMatrix& V) const {
    if (setpointCacheValid_ && t == setpointTime_) {
      P = setpointP_;
      V = setpointV_;
      return;
    }
    setpointsAt(t, P, V);
    setpointP_ = P;
    setpointV_ = V;
    setpointTime_ = t;
    setpointCacheValid_ = true;
  }
  /// The fingertips as the world moves them before the force limit: the controller's
  /// setpoints, then the faults (World::faults), then the base z offsets.
  void commandedFingertips(double t, PointMatrix& P, PointMatrix& V) const {
    controllerSetpoints(t, P, V);
    if (faulted_.any()) {
      refreshFaultRest();
      faulted_.apply(t, P, V);
    }
    if (world_.baseZOffsets.size() > 0) P.col(2) += world_.baseZOffsets;
  }
  /// The faulty deltas' rest points, from the controller, once after every invalidation.
  void refreshFaultRest() const {
    if (faultRestValid_) return;
    faulted_.setRest([this](int i) { return restPointAt(i); });
    faultRestValid_ = true;
  }
  /// The fastest fingertip over one cycle of the controller's trajectory (one tick without
  /// one), from 64 samples of its setpoints.
  FingertipMotion sampleMotion() const;
  /// Part @p k's rotation and origin now (has_engine_pose, has_engine_part_pose).
  void objectPose(int k, Mat3& R, Vec3& p) const {
    if constexpr (has_engine_pose<Engine>::value) {
      if (k == 0) return engine_.pose(R, p);
    }
    if constexpr (is_multi_part_engine_v<Engine> && has_engine_part_pose<Engine>::value) {
      engine_.pose(k, R, p);
    } else {
      const BodyState b = bodyOf(k);
      R = b.orientation.toRotationMatrix();
      p = b.position;
    }
  }
  /// Part @p k's state now.
  BodyState bodyOf(int k) const {
    if constexpr (is_multi_part_engine_v<Engine>) {
      if (k > 0) return engine_.body(k);
    }
    return engine_.body();
  }
  /// A fingertip that tunnelled into a part in the last step (-1: none), and the part.
  int tunnellingFingertip(int& part) const;
  ObjectSample sample(ContactSummary* summary = nullptr, FingertipFrame* frame = nullptr) const;
  /// Every part's sample now into samples_ (summaries into summaries_).
  void sampleParts(FingertipFrame* frame) const;
  /// The starts of every part, validated: each placed (startState()), and no two overlapping.
  std::vector<BodyState> partStarts(const RolloutRequest& request) const;
  bool yieldStep(double step);
  static World validated(World world, int deltas) {
    world.validate(deltas);
    DELTAARRAY_CHECK(world.partCount() == 1 || is_multi_part_engine_v<Engine>,
                     "ArraySimulator: the world has "
                         << world.partCount() << " parts, but the engine (" << Engine::kName
                         << ") holds one (hint: an engine with is_multi_part_engine)");
    DELTAARRAY_CHECK(world.partCount() == 1 || !world.yield.limited(),
                     "ArraySimulator: force-limited fingertips (World::yield) yield against one "
                     "part; the world has "
                         << world.partCount() << " (hint: no force limit with several parts)");
    return world;
  }

  int deltas_;
  World world_;
  mutable PointMatrix P_, V_;
  // Fingertips of the last time asked for; invalidated at the start of every rollout since
  // the controller may have changed in between.
  mutable PointMatrix cacheP_, cacheV_;
  mutable double cacheTime_ = 0.0;
  mutable bool cacheValid_ = false;
  // Bumped whenever the fingertips at a time may change: FingertipSource::revision().
  mutable std::uint64_t revision_ = 0;
  // The controller's setpoints of the last time asked for (controllerSetpoints()), before
  // faults, base offsets and yield; invalidated with the fingertip cache, but not by yielding.
  mutable PointMatrix setpointP_, setpointV_;
  mutable double setpointTime_ = 0.0;
  mutable bool setpointCacheValid_ = false;
  // Yield offsets of force-limited fingertips (world frame, m; World::yield), added to the
  // setpoints while yielded_; zero outside rollout().
  PointMatrix yieldOffsets_;
  bool yielded_ = false;
  // Penetration at which the elastic force reaches the limit, m (yieldDepth()).
  double yieldDepth_ = 0.0;
  // Faulty fingertips (World::faults): their rest points, refreshed from the controller
  // after every cache invalidation, and the weak ones' lags, which run only inside rollout().
  mutable FaultedFingertips faulted_;
  mutable bool faultRestValid_ = false;
  // Fingertip centres in each part's frame after the previous engine step, for the swept
  // tunnelling test; a row of NaN: not known yet.
  mutable std::vector<PointMatrix> prevLocal_;
  // A world of several parts: every part's sample and fingertip contacts (sampleParts()).
  mutable std::vector<ObjectSample> samples_;
  mutable std::vector<ContactSummary> summaries_;
  // Last: built from the world and this fingertip source, which must exist by then.
  Engine engine_;
};

}  // namespace detail

/// The array with one object on the physics engine @p Engine; an ArrayEngine.
///
/// @tparam Controller provides `grid()` (a GridTopology with kSize, bounds(),
///   cellContaining(), spacing()) and `setpoints(t, P, V)` filling kSize x 3 world
///   fingertip-centre positions (m) and velocities (m/s) — deltaarray::ArrayController does.
///   The controller must outlive the simulator; changes to it (its field, base offsets)
///   apply to the next force evaluation. With World::faults it must also provide
///   `restPoint(int)` (delta i's rest point, world, m; ArrayController does), which the
///   faults' positions are relative to.
/// @tparam Engine a physics engine (is_physics_engine, sim/physics_engine.hpp).
///
/// All the work is done by detail::RolloutCore<Engine>, which is not a template of the
/// controller: a program that simulates several controller types compiles the protocol
/// once per engine.
///
/// Not thread safe: use one simulator (and controller) per thread.
template <typename Controller, typename Engine>
class ArraySimulator final : public ArrayEngine, public detail::RolloutCore<Engine> {
  using Core = detail::RolloutCore<Engine>;

 public:
  /// The controller's grid type.
  using Grid = std::decay_t<decltype(std::declval<const Controller&>().grid())>;
  /// Number of deltas.
  static constexpr int kSize = Grid::kSize;

  /// Builds the world on the engine.
  /// @param controller fingertip setpoints; must outlive the simulator.
  /// @param world the object, fingertips, contact, defects, faults (validated).
  /// @param options the engine's own knobs (validated by the engine).
  /// @throws invalid_argument for an invalid world or options, a world the engine cannot
  ///   represent, or faults with a controller that has no restPoint(int).
  ArraySimulator(Controller& controller, World world, const typename Engine::Options& options = {})
      : Core(kSize, std::move(world), options), controller_(&controller) {
    DELTAARRAY_CHECK(detail::has_rest_point<Controller>::value || !this->world().faults.any(),
                     "ArraySimulator: World::faults are relative to the deltas' rest "
                     "points, but this controller type has no restPoint(int) (hint: "
                     "ArrayController has one)");
  }

  /// Runs one rollout (see ArrayEngine::rollout() and detail::RolloutCore::runRollout()).
  RolloutResult rollout(const RolloutRequest& request) override {
    return this->runRollout(request);
  }
  /// Length of one control tick, s.
  double tickLength() const override { return this->world().tickLength; }
  /// The engine's name (Engine::kName).
  std::string name() const override { return Engine::kName; }
  /// The controller driving the fingertips.
  const Controller& controller() const { return *controller_; }

 private:
  void setpointsAt(double t, PointMatrix& P, PointMatrix& V) const override {
    controller_->setpoints(t, P, V);
  }
  Box2 arrayBounds() const override { return controller_->grid().bounds(); }
  bool onArray(const Vec2& p) const override {
    return controller_->grid().cellContaining(p).has_value();
  }
  std::optional<double> cyclePeriod() const override {
    if constexpr (detail::has_period<Controller>::value) return controller_->period();
    return std::nullopt;
  }
  Vec3 restPointAt(int i) const override {
    if constexpr (detail::has_rest_point<Controller>::value) {
      return controller_->restPoint(i);
    } else {
      static_cast<void>(i);  // the constructor refused faults for this controller
      return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  void activationAt(double t, Eigen::VectorXd& w) const override {
    if constexpr (detail::has_footprint_activation<Controller>::value) {
      if (controller_->activation().enabled()) {
        w.resize(kSize);
        for (int i = 0; i < kSize; ++i)
          w[i] = controller_->activationWeight(i, t);
        return;
      }
    }
    static_cast<void>(t);
    w.resize(0);
  }

  Controller* controller_;
};

// ---- definitions ------------------------------------------------------------------------

namespace detail {

/// Whether every coordinate of @p b is finite.
inline bool allFinite(const BodyState& b) {
  return b.position.allFinite() && b.orientation.coeffs().allFinite() &&
         b.linearVelocity.allFinite() && b.angularVelocity.allFinite();
}

template <typename Engine>
RolloutCore<Engine>::RolloutCore(int deltas, World world, const typename Engine::Options& options)
    : deltas_(deltas),
      world_(validated(std::move(world), deltas)),
      faulted_(world_.faults),
      engine_(world_, deltas, static_cast<const FingertipSource&>(*this), options) {
  P_.resize(deltas_, 3);
  V_.resize(deltas_, 3);
  yieldOffsets_.setZero(deltas_, 3);
  // Hunt-Crossley's depth of the limit; an engine with depthAtForce() replaces it at every
  // rollout's reset.
  yieldDepth_ = std::pow(world_.yield.maxForce / world_.contact.stiffness, 2.0 / 3.0);
  cacheP_.resize(deltas_, 3);
  cacheV_.resize(deltas_, 3);
  setpointP_.resize(deltas_, 3);
  setpointV_.resize(deltas_, 3);
}

template <typename Engine>
double RolloutCore<Engine>::restingBottomZ(const ObjectSpec& spec, const Vec2& xy, double yaw,
                                           double t) const {
  invalidateFingertipCache();  // the controller may have changed since the last evaluation
  fingertips(t, P_, V_);
  const double r = world_.fingertipRadius;
  const double c = std::cos(yaw), s = std::sin(yaw);
  double top = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < deltas_; ++i) {
    const Vec2 d = P_.row(i).head<2>().transpose() - xy;
    const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    double horiz = 0.0;  // horizontal distance from the sphere centre to the footprint
    if (spec.shape == ObjectShape::kPolygon) {
      horiz = std::max(0.0, -spec.footprintSignedDistanceLocal(local));  // 0 inside
    } else if (spec.shape == ObjectShape::kCuboid) {
      horiz = Vec2(std::max(0.0, std::abs(local.x()) - 0.5 * spec.sizeX),
                   std::max(0.0, std::abs(local.y()) - 0.5 * spec.sizeY))
                  .norm();
    } else {
      horiz = std::max(0.0, local.norm() - spec.radius());
    }
    if (horiz >= r) continue;
    top = std::max(top, P_(i, 2) + std::sqrt(r * r - horiz * horiz));
  }
  return top;
}

template <typename Engine>
BodyState RolloutCore<Engine>::startState(int part, const ObjectStart& start) const {
  constexpr const char* kWhere = "ArraySimulator::rollout";
  const ObjectSpec& spec = world_.part(part);
  // Several parts: the messages name the part ("the object" is part 0 of one).
  const std::string which = world_.partCount() == 1 ? "the object" : "part " + std::to_string(part);
  checkAllFinite(start.position, kWhere, "start.position (m)");
  checkFinite(start.yaw, kWhere, "start.yaw (rad)");
  const Box2 bounds = arrayBounds();
  DELTAARRAY_CHECK(onArray(start.position),
                   kWhere << ": " << which << "'s centre (" << start.position.x() << ", "
                          << start.position.y() << ") m is off the array (hint: the array "
                          << "spans " << bounds.min().transpose() << " to "
                          << bounds.max().transpose() << " m)");
  const double rest = restingBottomZ(spec, start.position, start.yaw, 0.0);
  DELTAARRAY_CHECK(std::isfinite(rest), kWhere << ": no fingertip lies under " << which << " at ("
                                               << start.position.x() << ", " << start.position.y()
                                               << ") m");
  double bottom = rest;
  if (start.bottomZ) {
    checkFinite(*start.bottomZ, kWhere, "start.bottomZ (m)");
    DELTAARRAY_CHECK(*start.bottomZ >= rest - 1e-12,
                     kWhere << ": " << which << " would start intersecting a fingertip: bottom z "
                            << *start.bottomZ << " m is below the highest fingertip top " << rest
                            << " m (hint: leave bottomZ unset to rest on them)");
    bottom = *start.bottomZ;
  }
  // A level pose at heading yaw, at the body origin (the geometric centre): the start pose is
  // the shape's, wherever the centre of mass lies.
  BodyState body;
  body.position = Vec3(start.position.x(), start.position.y(), bottom + 0.5 * spec.thickness);
  body.orientation =
      Eigen::Quaterniond(std::cos(0.5 * start.yaw), 0.0, 0.0, std::sin(0.5 * start.yaw));
  checkAllFinite(start.velocity, kWhere, "start.velocity (m/s)");
  body.linearVelocity = start.velocity;
  // Any fingertip not under the footprint could still cut into the object's side: the
  // deepest overlap of any fingertip sphere with the object at t = 0 (restingBottomZ() has
  // just evaluated the fingertips there).
  fingertips(0.0, P_, V_);
  DELTAARRAY_CHECK(P_.allFinite(), kWhere << ": the fingertips at t = 0 are not finite (hint: "
                                             "the controller's setpoints)");
  const Mat3 R = body.orientation.toRotationMatrix();
  double depth = 0.0;
  for (int i = 0; i < deltas_; ++i) {
    const Vec3 local = R.transpose() * (P_.row(i).transpose() - body.position);
    const SphereContact sc = sphereObjectContact(spec, local, world_.fingertipRadius);
    if (sc.touching) depth = std::max(depth, sc.depth);
  }
  DELTAARRAY_CHECK(depth <= 1e-9, kWhere << ": " << which
                                         << " would start intersecting a fingertip by " << depth
                                         << " m (hint: move it or raise bottomZ)");
  return body;
}

template <typename Engine>
FingertipMotion RolloutCore<Engine>::sampleMotion() const {
  FingertipMotion motion;
  motion.period = cyclePeriod();
  const double span = motion.period ? *motion.period : world_.tickLength;
  constexpr int kSamples = 64;
  for (int k = 0; k < kSamples; ++k) {
    setpointsAt(span * k / kSamples, P_, V_);
    for (int i = 0; i < deltas_; ++i)  // a NaN velocity is the engine's to report
      if (V_.row(i).allFinite()) motion.peakSpeed = std::max(motion.peakSpeed, V_.row(i).norm());
  }
  invalidateFingertipCache();
  return motion;
}

template <typename Engine>
int RolloutCore<Engine>::tunnellingFingertip(int& part) const {
  fingertips(engine_.time(), P_, V_);
  const double r = world_.fingertipRadius;
  // Depth > maxPen means the centre is within r - maxPen of the solid (or inside it).
  const double core = r - world_.termination.maxPenetrationFraction * r;
  int found = -1;
  for (int k = 0; k < world_.partCount(); ++k) {
    const ObjectSpec& spec = world_.part(k);
    PointMatrix& prev = prevLocal_[static_cast<std::size_t>(k)];
    Mat3 R;
    Vec3 p;
    objectPose(k, R, p);
    for (int i = 0; i < deltas_; ++i) {
      const Vec3 now = R.transpose() * (P_.row(i).transpose() - p);
      const Vec3 before = prev.row(i).transpose();
      // Tunnelling: clear of the part (no contact) before the step, and the centre's path
      // reached the core during it; a contact that deepens over several steps is not this.
      // The cheap swept test first: it is false for almost every fingertip.
      if (found < 0 && before.allFinite() && now.allFinite() &&
          segmentMeetsGrownObject(spec, before, now, core) &&
          !sphereObjectContact(spec, before, r).touching) {
        found = i;
        part = k;
      }
      prev.row(i) = now.transpose();
    }
  }
  return found;
}

template <typename Engine>
ObjectSample RolloutCore<Engine>::sample(ContactSummary* summary, FingertipFrame* frame) const {
  // Position, velocity and acceleration of the body origin: the geometric centre, not the
  // centre of mass (ObjectSpec); the two coincide without a comOffset.
  const BodyState b = engine_.body();
  const ContactSummary cs = engine_.contacts(frame);
  if (frame) activationAt(engine_.time(), frame->activation);
  if (summary) *summary = cs;
  return objectSample(engine_.time(), b, cs);
}

template <typename Engine>
void RolloutCore<Engine>::sampleParts(FingertipFrame* frame) const {
  const int parts = world_.partCount();
  samples_.resize(static_cast<std::size_t>(parts));
  if constexpr (is_multi_part_engine_v<Engine>) {
    engine_.contacts(summaries_, frame);
    for (int k = 0; k < parts; ++k)
      samples_[static_cast<std::size_t>(k)] =
          objectSample(engine_.time(), bodyOf(k), summaries_[static_cast<std::size_t>(k)]);
  } else {
    summaries_.resize(1);
    samples_[0] = sample(&summaries_[0], frame);
    return;
  }
  if (frame) activationAt(engine_.time(), frame->activation);
}

template <typename Engine>
std::vector<BodyState> RolloutCore<Engine>::partStarts(const RolloutRequest& request) const {
  const int parts = world_.partCount();
  DELTAARRAY_CHECK(static_cast<int>(request.otherStarts.size()) == parts - 1,
                   "ArraySimulator::rollout: expected one start per part beside the object ("
                       << parts - 1 << ", RolloutRequest::otherStarts), got "
                       << request.otherStarts.size());
  std::vector<BodyState> starts;
  starts.push_back(startState(0, request.start));
  if (parts == 1) return starts;
  std::vector<PlanarShape> shapes;
  std::vector<Pose2> poses;
  for (int k = 0; k < parts; ++k) {
    const ObjectStart& s = k == 0 ? request.start : request.otherStarts[std::size_t(k - 1)];
    if (k > 0) starts.push_back(startState(k, s));
    shapes.push_back(world_.part(k).footprintShape());
    poses.emplace_back(s.position, s.yaw);
  }
  for (int a = 0; a < parts; ++a)
    for (int b = a + 1; b < parts; ++b) {
      const std::size_t ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
      DELTAARRAY_CHECK(!shapeGap(shapes[ia], poses[ia], shapes[ib], poses[ib]).overlap,
                       "ArraySimulator::rollout: parts " << a << " and " << b
                                                         << " overlap at the start (hint: "
                                                            "move one; parts may touch, on "
                                                            "MuJoCo at least 1 um apart)");
    }
  return starts;
}

template <typename Engine>
bool RolloutCore<Engine>::yieldStep(double step) {
  Mat3 R;
  Vec3 p;
  objectPose(0, R, p);
  commandedFingertips(engine_.time(), P_, V_);
  const bool changed = yieldFingertips(world_.object, R, p, P_, world_.fingertipRadius, yieldDepth_,
                                       world_.yield.recoverySpeed * step, yieldOffsets_);
  yielded_ = (yieldOffsets_.array() != 0.0).any();
  // Unchanged offsets are all zero before and after (yieldFingertips()): the cached
  // fingertips stay right. The controller's setpoints stay right either way.
  if (changed) forgetFingertips();
  return changed;
}

template <typename Engine>
RolloutResult RolloutCore<Engine>::runRollout(const RolloutRequest& request) {
  request.validate();
  checkPositive(request.metrics.spacing, "ArraySimulator::rollout", "metrics.spacing (m)");
  checkNonNegative(request.metrics.skipTime, "ArraySimulator::rollout", "metrics.skipTime (s)");
  RolloutResult result;
  const FingertipMotion motion = sampleMotion();
  yieldOffsets_.setZero();
  yielded_ = false;
  invalidateFingertipCache();
  const int parts = world_.partCount();
  const std::vector<BodyState> starts = partStarts(request);
  const BodyState& start = starts.front();
  if (faulted_.anyWeak()) {
    // The lags start on their targets at t = 0, where startState() put them.
    controllerSetpoints(0.0, P_, V_);
    refreshFaultRest();
    faulted_.start(0.0, P_);
    invalidateFingertipCache();
  }
  try {
    if constexpr (is_multi_part_engine_v<Engine>) {
      if (parts > 1) {
        engine_.reset(starts, motion);
      } else {
        engine_.reset(start, motion);
      }
    } else {
      engine_.reset(start, motion);
    }
    if constexpr (has_engine_depth_at_force<Engine>::value) {
      // The engine's own contact law, mapped by reset(): where its force reaches the limit.
      if (world_.yield.limited()) {
        yieldDepth_ = engine_.depthAtForce(world_.yield.maxForce);
        DELTAARRAY_CHECK(std::isfinite(yieldDepth_) && yieldDepth_ > 0.0,
                         "ArraySimulator::rollout: the engine ("
                             << Engine::kName << ") gave a yield depth of " << yieldDepth_
                             << " m for " << world_.yield.maxForce
                             << " N, expected finite and > 0");
      }
    }
  } catch (...) {
    faulted_.stop();
    invalidateFingertipCache();
    throw;
  }
  result.trajectory.reserve(static_cast<std::size_t>(request.ticks) + 1);
  result.otherTrajectories.resize(static_cast<std::size_t>(parts - 1));
  for (ObjectTrajectory& other : result.otherTrajectories)
    other.reserve(static_cast<std::size_t>(request.ticks) + 1);
  FingertipFrame frame;
  FingertipFrame* const record = request.recordFingertips ? &frame : nullptr;
  if (record) result.fingertips.reserve(static_cast<std::size_t>(request.ticks) + 1);
  // The other parts' samples of this instant (samples_).
  auto recordOthers = [&] {
    for (int k = 1; k < parts; ++k)
      result.otherTrajectories[static_cast<std::size_t>(k - 1)].push_back(
          samples_[static_cast<std::size_t>(k)]);
  };
  if (parts == 1) {
    result.trajectory.push_back(sample(nullptr, record));
  } else {
    sampleParts(record);
    result.trajectory.push_back(samples_.front());
    recordOthers();
  }
  if (record) result.fingertips.push_back(frame);

  const Box2 bounds = arrayBounds();
  auto stop = [&](RolloutStatus status, int tick, std::string why) {
    result.status = status;
    result.failedTick = tick;
    result.message = std::move(why);
  };
  // In flight: the object (part 0) touches no fingertip.
  bool airborne = engine_.contacts().contacts == 0;
  prevLocal_.assign(static_cast<std::size_t>(parts),
                    PointMatrix::Constant(deltas_, 3, std::numeric_limits<double>::quiet_NaN()));
  bool partsTouching = false;  // two parts in contact after the last step
  if constexpr (is_multi_part_engine_v<Engine>)
    if (parts > 1) {
      const PartContactSummary pc = engine_.partContacts();
      partsTouching = pc.contacts > 0;
      result.partContactEvents = partsTouching;
      result.maxPartPenetration = pc.maxPenetration;
    }
  int tunnelPart = 0;
  tunnellingFingertip(tunnelPart);
  int tunnel = -1;
  double yieldTime = 0.0;  // when the yield offsets were last updated, s
  double lagTime = 0.0;    // when the weak fingertips' lags were last advanced, s
  for (int tick = 1; tick <= request.ticks; ++tick) {
    std::optional<std::string> failed;  // the engine's reason for not stepping on
    try {
      const double tEnd = tick * world_.tickLength;
      while (engine_.time() < tEnd) {
        const double t0 = std::max(engine_.time(), request.metrics.skipTime);
        StepStatus step = engine_.step(tEnd);
        if (!step.ok) {
          failed = std::move(step.message);
          break;
        }
        const double now = engine_.time();
        // Weak fingertips' lags advance once per step that advanced time. Their positions and
        // velocities at the new time do not change (FaultedFingertips::advance), so neither
        // the fingertip cache nor the engine's forces need recomputing.
        if (faulted_.lagging() && now > lagTime) {
          lagTime = now;
          controllerSetpoints(lagTime, P_, V_);
          faulted_.advance(lagTime, P_);
        }
        // Force-limited fingertips yield once per step that advanced time.
        if (world_.yield.limited() && now > yieldTime) {
          const double dt = now - yieldTime;
          yieldTime = now;
          if (yieldStep(dt)) {
            engine_.fingertipsChanged();  // they moved under the engine's forces
            if (yielded_) ++result.yieldedSteps;
          }
        }
        if constexpr (is_multi_part_engine_v<Engine>) {
          // Part-to-part contact after every step: a collision between two ticks counts.
          if (parts > 1) {
            const PartContactSummary pc = engine_.partContacts();
            result.maxPartPenetration = std::max(result.maxPartPenetration, pc.maxPenetration);
            result.partContactEvents += pc.contacts > 0 && !partsTouching;
            partsTouching = pc.contacts > 0;
          }
        }
        const bool nowAirborne = engine_.contacts().contacts == 0;
        if (now > t0) result.airborneTime += 0.5 * (now - t0) * (airborne + nowAirborne);
        airborne = nowAirborne;
        if ((tunnel = tunnellingFingertip(tunnelPart)) >= 0) break;
      }
    } catch (const std::exception& e) {
      stop(RolloutStatus::kDiverged, tick, std::string("engine failed: ") + e.what());
      break;
    }
    if (failed) {
      stop(RolloutStatus::kDiverged, tick, std::move(*failed));
      break;
    }
    if (tunnel >= 0) {
      const std::string into = parts == 1 ? "the object" : "part " + std::to_string(tunnelPart);
      stop(RolloutStatus::kTunnelled, tick,
           "fingertip " + std::to_string(tunnel) + " passed into " + into + " within one " +
               "engine step of " + std::to_string(engine_.lastStepSize()) +
               " s (hint: smaller steps, or a slower object)");
      break;
    }
    int nonFinite = -1;
    for (int k = 0; k < parts && nonFinite < 0; ++k)
      if (!allFinite(bodyOf(k))) nonFinite = k;
    if (nonFinite >= 0) {
      stop(RolloutStatus::kDiverged, tick,
           parts == 1 ? std::string("non-finite state")
                      : "non-finite state of part " + std::to_string(nonFinite));
      break;
    }
    ContactSummary cs;
    ObjectSample smp;
    bool finite = true;
    if (parts == 1) {
      smp = sample(&cs, record);
      finite = smp.allFinite();
    } else {
      sampleParts(record);
      smp = samples_.front();
      cs = summaries_.front();
      for (const ObjectSample& other : samples_)
        finite = finite && other.allFinite();
    }
    if (!finite) {
      stop(RolloutStatus::kDiverged, tick, "non-finite acceleration or contact force");
      break;
    }
    fingertips(smp.t, P_, V_);
    // The first part whose rules end the rollout (a diverged one first: its sample is not a
    // result).
    std::optional<Termination> end;
    int endPart = 0;
    for (int k = 0; k < parts; ++k) {
      const std::size_t ik = static_cast<std::size_t>(k);
      const TerminationContext context{
          bounds, P_.col(2).minCoeff(), world_.fingertipRadius,
          parts == 1 ? cs.maxPenetration : summaries_[ik].maxPenetration};
      std::optional<Termination> e =
          checkTermination(parts == 1 ? smp : samples_[ik], context, world_.termination);
      if (e && (!end || e->status == RolloutStatus::kDiverged)) {
        end = std::move(e);
        endPart = k;
      }
      if (end && end->status == RolloutStatus::kDiverged) break;
    }
    if (end && parts > 1) end->message = "part " + std::to_string(endPart) + ": " + end->message;
    if (end && end->status == RolloutStatus::kDiverged) {  // the sample is not a result
      stop(end->status, tick, end->message);
      break;
    }
    result.trajectory.push_back(smp);
    if (parts > 1) recordOthers();
    if (record) result.fingertips.push_back(frame);
    result.ticksCompleted = tick;
    if (end) {
      stop(end->status, tick, end->message);
      break;
    }
    if (request.stopWhen && tick < request.ticks) {
      if (std::optional<std::string> why = request.stopWhen(tick, smp)) {
        stop(RolloutStatus::kStopped, tick, std::move(*why));
        break;
      }
    }
    if ((request.onTick || request.onPartsTick) && tick < request.ticks) {
      if (request.onTick) request.onTick(tick, smp);
      if (request.onPartsTick) {
        if (parts == 1) samples_.assign(1, smp);
        request.onPartsTick(tick, samples_);
      }
      invalidateFingertipCache();
    }
  }
  result.steps = engine_.steps();
  yieldOffsets_.setZero();
  yielded_ = false;
  faulted_.stop();
  invalidateFingertipCache();
  if (result.ok()) result.metrics = computeMetrics(result.trajectory, request.metrics);
  return result;
}

}  // namespace detail

}  // namespace deltaarray
