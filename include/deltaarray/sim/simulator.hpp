#pragma once
/// @file
/// ArraySimulator: the delta array and one carried object on a physics engine, and the
/// rollout protocol every engine shares, written once over the engine interface of
/// sim/physics_engine.hpp.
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

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Geometry>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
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
  BodyState startState(const ObjectStart& start) const;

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
  double restingBottomZ(const Vec2& xy, double yaw, double t = 0.0) const;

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
  /// The object's rotation and origin now (has_engine_pose).
  void objectPose(Mat3& R, Vec3& p) const {
    if constexpr (has_engine_pose<Engine>::value) {
      engine_.pose(R, p);
    } else {
      const BodyState b = engine_.body();
      R = b.orientation.toRotationMatrix();
      p = b.position;
    }
  }
  int tunnellingFingertip() const;
  ObjectSample sample(ContactSummary* summary = nullptr, FingertipFrame* frame = nullptr) const;
  bool yieldStep(double step);
  static World validated(World world, int deltas) {
    world.validate(deltas);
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
  // Fingertip centres in the object frame after the previous engine step, for the swept
  // tunnelling test; a row of NaN: not known yet.
  mutable PointMatrix prevLocal_;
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
double RolloutCore<Engine>::restingBottomZ(const Vec2& xy, double yaw, double t) const {
  invalidateFingertipCache();  // the controller may have changed since the last evaluation
  fingertips(t, P_, V_);
  const ObjectSpec& spec = world_.object;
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
BodyState RolloutCore<Engine>::startState(const ObjectStart& start) const {
  constexpr const char* kWhere = "ArraySimulator::rollout";
  checkAllFinite(start.position, kWhere, "start.position (m)");
  checkFinite(start.yaw, kWhere, "start.yaw (rad)");
  const Box2 bounds = arrayBounds();
  DELTAARRAY_CHECK(onArray(start.position),
                   kWhere << ": the object's centre (" << start.position.x() << ", "
                          << start.position.y() << ") m is off the array (hint: the array "
                          << "spans " << bounds.min().transpose() << " to "
                          << bounds.max().transpose() << " m)");
  const double rest = restingBottomZ(start.position, start.yaw, 0.0);
  DELTAARRAY_CHECK(std::isfinite(rest), kWhere << ": no fingertip lies under the object at ("
                                               << start.position.x() << ", " << start.position.y()
                                               << ") m");
  double bottom = rest;
  if (start.bottomZ) {
    checkFinite(*start.bottomZ, kWhere, "start.bottomZ (m)");
    DELTAARRAY_CHECK(*start.bottomZ >= rest - 1e-12,
                     kWhere << ": the object would start intersecting a fingertip: bottom z "
                            << *start.bottomZ << " m is below the highest fingertip top " << rest
                            << " m (hint: leave bottomZ unset to rest on them)");
    bottom = *start.bottomZ;
  }
  // A level pose at heading yaw, at the body origin (the geometric centre): the start pose is
  // the shape's, wherever the centre of mass lies.
  BodyState body;
  body.position =
      Vec3(start.position.x(), start.position.y(), bottom + 0.5 * world_.object.thickness);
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
    const SphereContact sc = sphereObjectContact(world_.object, local, world_.fingertipRadius);
    if (sc.touching) depth = std::max(depth, sc.depth);
  }
  DELTAARRAY_CHECK(depth <= 1e-9, kWhere << ": the object would start intersecting a fingertip by "
                                         << depth << " m (hint: move it or raise bottomZ)");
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
int RolloutCore<Engine>::tunnellingFingertip() const {
  Mat3 R;
  Vec3 p;
  objectPose(R, p);
  fingertips(engine_.time(), P_, V_);
  const double r = world_.fingertipRadius;
  // Depth > maxPen means the centre is within r - maxPen of the solid (or inside it).
  const double core = r - world_.termination.maxPenetrationFraction * r;
  int found = -1;
  for (int i = 0; i < deltas_; ++i) {
    const Vec3 now = R.transpose() * (P_.row(i).transpose() - p);
    const Vec3 before = prevLocal_.row(i).transpose();
    // Tunnelling: clear of the object (no contact) before the step, and the centre's path
    // reached the core during it; a contact that deepens over several steps is not this.
    // The cheap swept test first: it is false for almost every fingertip.
    if (found < 0 && before.allFinite() && now.allFinite() &&
        segmentMeetsGrownObject(world_.object, before, now, core) &&
        !sphereObjectContact(world_.object, before, r).touching)
      found = i;
    prevLocal_.row(i) = now.transpose();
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
bool RolloutCore<Engine>::yieldStep(double step) {
  Mat3 R;
  Vec3 p;
  objectPose(R, p);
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
  const BodyState start = startState(request.start);
  if (faulted_.anyWeak()) {
    // The lags start on their targets at t = 0, where startState() put them.
    controllerSetpoints(0.0, P_, V_);
    refreshFaultRest();
    faulted_.start(0.0, P_);
    invalidateFingertipCache();
  }
  try {
    engine_.reset(start, motion);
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
  FingertipFrame frame;
  FingertipFrame* const record = request.recordFingertips ? &frame : nullptr;
  if (record) result.fingertips.reserve(static_cast<std::size_t>(request.ticks) + 1);
  result.trajectory.push_back(sample(nullptr, record));
  if (record) result.fingertips.push_back(frame);

  const Box2 bounds = arrayBounds();
  auto stop = [&](RolloutStatus status, int tick, std::string why) {
    result.status = status;
    result.failedTick = tick;
    result.message = std::move(why);
  };
  bool airborne = engine_.contacts().contacts == 0;
  prevLocal_.setConstant(deltas_, 3, std::numeric_limits<double>::quiet_NaN());
  tunnellingFingertip();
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
        const bool nowAirborne = engine_.contacts().contacts == 0;
        if (now > t0) result.airborneTime += 0.5 * (now - t0) * (airborne + nowAirborne);
        airborne = nowAirborne;
        if ((tunnel = tunnellingFingertip()) >= 0) break;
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
      stop(RolloutStatus::kTunnelled, tick,
           "fingertip " + std::to_string(tunnel) + " passed into the object within one " +
               "engine step of " + std::to_string(engine_.lastStepSize()) +
               " s (hint: smaller steps, or a slower object)");
      break;
    }
    if (!allFinite(engine_.body())) {
      stop(RolloutStatus::kDiverged, tick, "non-finite state");
      break;
    }
    ContactSummary cs;
    const ObjectSample smp = sample(&cs, record);
    if (!smp.allFinite()) {
      stop(RolloutStatus::kDiverged, tick, "non-finite acceleration or contact force");
      break;
    }
    fingertips(smp.t, P_, V_);
    const TerminationContext context{bounds, P_.col(2).minCoeff(), world_.fingertipRadius,
                                     cs.maxPenetration};
    const std::optional<Termination> end = checkTermination(smp, context, world_.termination);
    if (end && end->status == RolloutStatus::kDiverged) {  // the sample is not a result
      stop(end->status, tick, end->message);
      break;
    }
    result.trajectory.push_back(smp);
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
    if (request.onTick && tick < request.ticks) {
      request.onTick(tick, smp);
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
