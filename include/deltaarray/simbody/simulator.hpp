#pragma once
/// @file
/// ArraySimulator: the delta array and one carried object in Simbody.
///
/// The fingertips are kinematic spheres that follow the controller's setpoints exactly (as
/// the paper's prescribed x/y/z joints do); the object is a Simbody free body; their contact
/// is one FingertipContactForce. A rollout steps the system tick by tick, records the object's
/// state at every tick, and stops with a status when the object leaves the array, tips over
/// or the state diverges.

#include "deltaarray/simbody/detail/simbody_include.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/engine.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/sim/metrics.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/rollout.hpp"
#include "deltaarray/sim/termination.hpp"
#include "deltaarray/simbody/contact_force.hpp"
#include "deltaarray/simbody/scene_options.hpp"

namespace deltaarray::simbody {

namespace detail {
/// True when every entry of @p v is finite.
inline bool allFinite(const SimTK::Vector& v) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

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
}  // namespace detail

namespace detail {

/// Everything of ArraySimulator that does not depend on the controller's type: the Simbody
/// system, the contact force, the stepping loop and its statuses. Compiled once per
/// translation unit however many controller types a program simulates; ArraySimulator adds
/// the controller through the four hooks below.
class ArrayScene : private FingertipSource {
 public:
  ArrayScene(const ArrayScene&) = delete;
  ArrayScene& operator=(const ArrayScene&) = delete;
  virtual ~ArrayScene() = default;

  /// Runs one rollout (see ArrayEngine::rollout()). An object that speeds up past what the
  /// automatic step cap can resolve (its step would fall below tick / kMaxStepsPerTick) ends
  /// the rollout with status kDiverged, so a tick takes a bounded number of capped steps.
  /// @throws invalid_argument for a bad request (RolloutRequest::validate()), a start speed
  ///   the scene cannot resolve (above maxResolvableObjectSpeed(): SceneOptions::kStepTravel
  ///   fingertip radii per step at kMaxStepsPerTick steps a tick, less the fingertips' peak
  ///   speed; 30 m/s minus that for the defaults), an object whose centre is off the array,
  ///   without a fingertip under it, or intersecting a fingertip at t = 0, or a fingertip
  ///   motion the integrator cannot resolve (its peak speed and period, sampled over one
  ///   cycle at the start, need steps below tick / SceneOptions::kMaxStepsPerTick, or below
  ///   an explicit SceneOptions::maxStepSize; see there).
  RolloutResult runRollout(const RolloutRequest& request);

  /// The initial state of a rollout from @p start (validated as in rollout()).
  SimTK::State initialState(const ObjectStart& start) const;

  /// Forgets the cached fingertip setpoints (and the faulty deltas' rest points). Call after
  /// changing the controller (its field, trajectory or base offsets) while driving the system
  /// yourself; rollout(), initialState() and restingBottomZ() do it.
  void invalidateFingertipCache() const {
    setpointCacheValid_ = false;
    faultRestValid_ = false;
    forgetFingertips();
  }

  /// World z at which the bottom of the object, centred at @p xy with heading @p yaw, rests
  /// on the highest fingertip at time @p t, m; -infinity when no fingertip is below it.
  double restingBottomZ(const Vec2& xy, double yaw, double t = 0.0) const;

  /// Contact totals at @p state (realizes it to Velocity stage).
  ContactSummary contactSummary(const SimTK::State& state) const {
    system_.realize(state, SimTK::Stage::Velocity);
    return contact_->summarize(state);
  }

  /// The scene's options (validated).
  const SceneOptions& options() const { return options_; }
  /// The carried object.
  const ObjectSpec& object() const { return spec_; }
  /// The Simbody system (for driving it yourself, e.g. with your own integrator).
  const SimTK::MultibodySystem& system() const { return system_; }
  /// The object's free mobilized body.
  const SimTK::MobilizedBody::Free& objectBody() const { return object_; }

 protected:
  /// Builds the scene for @p deltas fingertips.
  /// @throws invalid_argument for invalid object or options.
  ArrayScene(int deltas, const ObjectSpec& object, SceneOptions options);

  /// The controller's setpoints at @p t (deltas x 3, world frame, m and m/s).
  virtual void setpointsAt(double t, PointMatrix& P, PointMatrix& V) const = 0;
  /// The array's bounds (world x, y).
  virtual Box2 arrayBounds() const = 0;
  /// Whether @p p lies over a cell of the array.
  virtual bool onArray(const Vec2& p) const = 0;
  /// The fingertip trajectory's cycle, s; empty when the controller has none.
  virtual std::optional<double> cyclePeriod() const = 0;
  /// Rest point of delta @p i (world, m), which fault offsets are relative to; only asked for
  /// when SceneOptions::faults has a fault.
  virtual Vec3 restPointAt(int i) const = 0;
  /// The controller's footprint activation weight of every delta at @p t into @p w (sized by
  /// the callee); empty when it parks none.
  virtual void activationAt(double t, Eigen::VectorXd& w) const = 0;

 private:
  int fingertipCount() const override { return deltas_; }
  std::optional<std::uint64_t> revision() const override { return revision_; }
  void fingertips(double t, PointMatrix& P, PointMatrix& V) const override {
    // Runge-Kutta stages and the per-tick bookkeeping ask for the same time repeatedly.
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
  /// Forgets the fingertips (and the force element's summaries) but not the controller's
  /// setpoints: after the yield offsets changed.
  void forgetFingertips() const {
    cacheValid_ = false;
    ++revision_;  // the force element's contact summaries are stale too
  }
  /// The controller's setpoints at @p t, from the cache when the last time asked for was @p t:
  /// the force limit and the weak fingertips' lags ask for the time of the step just taken,
  /// whose forces the integrator has just evaluated.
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
  /// The fingertips as the scene moves them before the force limit: the controller's
  /// setpoints, then the faults (SceneOptions::faults), then the base z offsets.
  void commandedFingertips(double t, PointMatrix& P, PointMatrix& V) const {
    controllerSetpoints(t, P, V);
    if (faulted_.any()) {
      refreshFaultRest();
      faulted_.apply(t, P, V);
    }
    if (options_.baseZOffsets.size() > 0) P.col(2) += options_.baseZOffsets;
  }
  /// The faulty deltas' rest points, from the controller, once after every invalidation.
  void refreshFaultRest() const {
    if (faultRestValid_) return;
    faulted_.setRest([this](int i) { return restPointAt(i); });
    faultRestValid_ = true;
  }
  std::unique_ptr<SimTK::Integrator> makeIntegrator() const;
  double resolveStepCap();
  double stepCapAt(const SimTK::State& state) const;
  // The fastest object point (m/s) whose automatic step cap stays at or above the floor
  // tick / kMaxStepsPerTick, given the fingertips' peak speed (resolveStepCap()).
  double maxResolvableObjectSpeed() const {
    const double floor = options_.tickLength / SceneOptions::kMaxStepsPerTick;
    return SceneOptions::kStepTravel * options_.fingertipRadius / floor - peakTipSpeed_;
  }
  int tunnellingFingertip(const SimTK::State& state) const;
  ObjectSample sample(const SimTK::State& state, ContactSummary* summary = nullptr,
                      FingertipFrame* frame = nullptr) const;
  bool yieldStep(const SimTK::State& state, double step);

  int deltas_;
  ObjectSpec spec_;
  SceneOptions options_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::MobilizedBody::Free object_;
  FingertipContactForce* contact_ = nullptr;  // owned by forces_
  SimTK::State defaultState_;
  mutable PointMatrix P_, V_;
  // Setpoints of the last time asked for; invalidated at the start of every rollout since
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
  double stepCap_ = 0.0;       // the rollout's largest integrator step, s (resolveStepCap())
  double peakTipSpeed_ = 0.0;  // over one cycle, m/s (resolveStepCap())
  double boundRadius_ = 0.0;   // the object's bounding-sphere radius, m
  // Yield offsets of force-limited fingertips (world frame, m; SceneOptions::yield), added to
  // the setpoints while yielded_; zero outside rollout().
  PointMatrix yieldOffsets_;
  bool yielded_ = false;
  double yieldDepth_ = 0.0;  // penetration at which the elastic force reaches the limit, m
  // Faulty fingertips (SceneOptions::faults): their rest points, refreshed from the
  // controller after every cache invalidation, and the weak ones' lags, which run only
  // inside rollout().
  mutable FaultedFingertips faulted_;
  mutable bool faultRestValid_ = false;
  // Fingertip centres in the object frame after the previous integrator step, for the swept
  // tunnelling test; a row of NaN: not known yet.
  mutable PointMatrix prevLocal_;
};

}  // namespace detail

/// The array with one object in Simbody; an ArrayEngine.
///
/// @tparam Controller provides `grid()` (a GridTopology with kSize, bounds(),
///   cellContaining(), spacing()) and `setpoints(t, P, V)` filling kSize x 3 world
///   fingertip-centre positions (m) and velocities (m/s) — deltaarray::ArrayController does.
///   The controller must outlive the simulator; changes to it (its field, base offsets)
///   apply to the next force evaluation. With SceneOptions::faults it must also provide
///   `restPoint(int)` (delta i's rest point, world, m; ArrayController does), which the
///   faults' positions are relative to.
///
/// All the work is done by detail::ArrayScene, which is not a template: a program that
/// simulates several controller types compiles the scene once.
///
/// Not thread safe: use one simulator (and controller) per thread.
template <typename Controller>
class ArraySimulator final : public ArrayEngine, public detail::ArrayScene {
 public:
  /// The controller's grid type.
  using Grid = std::decay_t<decltype(std::declval<const Controller&>().grid())>;
  /// Number of deltas.
  static constexpr int kSize = Grid::kSize;

  /// Builds the scene.
  /// @param controller fingertip setpoints; must outlive the simulator.
  /// @param object the carried object (validated).
  /// @param options fingertips, contact model, integrator, defects, faults (validated).
  /// @throws invalid_argument for invalid object or options, or faults with a controller
  ///   that has no restPoint(int).
  ArraySimulator(Controller& controller, const ObjectSpec& object, SceneOptions options = {})
      : detail::ArrayScene(kSize, object, std::move(options)), controller_(&controller) {
    DELTAARRAY_CHECK(detail::has_rest_point<Controller>::value || !this->options().faults.any(),
                     "ArraySimulator: SceneOptions::faults are relative to the deltas' rest "
                     "points, but this controller type has no restPoint(int) (hint: "
                     "ArrayController has one)");
  }

  /// Runs one rollout (see ArrayEngine::rollout() and detail::ArrayScene::runRollout()).
  RolloutResult rollout(const RolloutRequest& request) override { return runRollout(request); }
  /// Length of one control tick, s.
  double tickLength() const override { return options().tickLength; }
  /// "simbody".
  std::string name() const override { return "simbody"; }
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

inline ArrayScene::ArrayScene(int deltas, const ObjectSpec& object, SceneOptions options)
    : deltas_(deltas),
      spec_(object),
      options_(std::move(options)),
      matter_(system_),
      forces_(system_) {
  spec_.validate();
  options_.validate(deltas_);
  faulted_ = FaultedFingertips(options_.faults);
  P_.resize(deltas_, 3);
  V_.resize(deltas_, 3);
  yieldOffsets_.setZero(deltas_, 3);
  yieldDepth_ = std::pow(options_.yield.maxForce / options_.contact.stiffness, 2.0 / 3.0);
  cacheP_.resize(deltas_, 3);
  cacheV_.resize(deltas_, 3);
  setpointP_.resize(deltas_, 3);
  setpointV_.resize(deltas_, 3);
  SimTK::Force::UniformGravity(forces_, matter_, SimTK::Vec3(0, 0, -options_.gravity));
  // The body frame sits at the shape's geometric centre (the contact geometry, the sample's
  // position and the start pose all refer to it); the centre of mass at spec_.comOffset.
  // Simbody takes the inertia about the body origin: the central one shifted by the parallel
  // axis theorem (ObjectSpec::inertiaAboutGeometricCentre()).
  const Vec3 I = spec_.principalInertia();
  const SimTK::Inertia central(SimTK::Vec3(I.x(), I.y(), I.z()));
  const Vec3& c = spec_.comOffset;
  const SimTK::Vec3 com(c.x(), c.y(), c.z());
  const SimTK::Body::Rigid body(
      spec_.hasComOffset()
          ? SimTK::MassProperties(spec_.mass, com, central.shiftFromMassCenter(-com, spec_.mass))
          : SimTK::MassProperties(spec_.mass, SimTK::Vec3(0), central));
  object_ =
      SimTK::MobilizedBody::Free(matter_.Ground(), SimTK::Transform(), body, SimTK::Transform());
  contact_ =
      new FingertipContactForce(object_, spec_, options_.fingertipRadius, options_.contact, *this);
  SimTK::Force::Custom(forces_, contact_);  // the force subsystem owns contact_
  defaultState_ = system_.realizeTopology();
  // About the body origin (the geometric centre, whatever comOffset is): stepCapAt() adds it
  // to the origin's speed.
  boundRadius_ = std::hypot(0.5 * spec_.sizeX, 0.5 * spec_.sizeY, 0.5 * spec_.thickness);
}

inline double ArrayScene::restingBottomZ(const Vec2& xy, double yaw, double t) const {
  invalidateFingertipCache();  // the controller may have changed since the last evaluation
  fingertips(t, P_, V_);
  const double r = options_.fingertipRadius;
  const double c = std::cos(yaw), s = std::sin(yaw);
  double top = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < deltas_; ++i) {
    const Vec2 d = P_.row(i).head<2>().transpose() - xy;
    const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    double horiz = 0.0;  // horizontal distance from the sphere centre to the footprint
    if (spec_.shape == ObjectShape::kCuboid) {
      horiz = Vec2(std::max(0.0, std::abs(local.x()) - 0.5 * spec_.sizeX),
                   std::max(0.0, std::abs(local.y()) - 0.5 * spec_.sizeY))
                  .norm();
    } else {
      horiz = std::max(0.0, local.norm() - spec_.radius());
    }
    if (horiz >= r) continue;
    top = std::max(top, P_(i, 2) + std::sqrt(r * r - horiz * horiz));
  }
  return top;
}

inline SimTK::State ArrayScene::initialState(const ObjectStart& start) const {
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
  SimTK::State state = defaultState_;
  state.setTime(0.0);
  // Free mobilizer q = (quaternion w, x, y, z; position): a level pose at heading yaw.
  // The mobilizer moves the body origin, the geometric centre: the start pose is the
  // shape's, wherever the centre of mass lies.
  object_.setQ(state,
               SimTK::Vec7(std::cos(0.5 * start.yaw), 0.0, 0.0, std::sin(0.5 * start.yaw),
                           start.position.x(), start.position.y(), bottom + 0.5 * spec_.thickness));
  checkAllFinite(start.velocity, kWhere, "start.velocity (m/s)");
  state.updU() = 0.0;
  object_.setUToFitLinearVelocity(
      state, SimTK::Vec3(start.velocity.x(), start.velocity.y(), start.velocity.z()));
  // Any fingertip not under the footprint could still cut into the object's side.
  const ContactSummary cs = contactSummary(state);
  DELTAARRAY_CHECK(cs.maxPenetration <= 1e-9,
                   kWhere << ": the object would start intersecting a fingertip by "
                          << cs.maxPenetration << " m (hint: move it or raise bottomZ)");
  return state;
}

inline double ArrayScene::resolveStepCap() {
  constexpr const char* kWhere = "ArraySimulator::rollout";
  // Peak fingertip speed over one cycle (or one tick when the controller has no period).
  const std::optional<double> period = cyclePeriod();
  const double span = period ? *period : options_.tickLength;
  constexpr int kSamples = 64;
  double peak = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    setpointsAt(span * k / kSamples, P_, V_);
    for (int i = 0; i < deltas_; ++i)
      if (V_.row(i).allFinite()) peak = std::max(peak, V_.row(i).norm());  // NaN: see summarize()
  }
  invalidateFingertipCache();
  // Largest step the motion allows; motionless fingertips have no cycle to resolve.
  double need = std::numeric_limits<double>::infinity();
  if (peak > 0.0) {
    need = SceneOptions::kStepTravel * options_.fingertipRadius / peak;
    if (period) need = std::min(need, *period / SceneOptions::kStepsPerPeriod);
  }
  const double floor = options_.tickLength / SceneOptions::kMaxStepsPerTick;
  DELTAARRAY_CHECK(need >= floor, kWhere
                                      << ": the fingertip motion cannot be resolved: a period of "
                                      << span << " s and a peak fingertip speed of " << peak
                                      << " m/s need integrator steps of at most " << need
                                      << " s, more than " << SceneOptions::kMaxStepsPerTick
                                      << " per tick of " << options_.tickLength
                                      << " s (hint: a longer period or a smaller stroke)");
  if (options_.maxStepSize > 0.0) {
    DELTAARRAY_CHECK(options_.maxStepSize <= need,
                     kWhere << ": maxStepSize must be <= " << need
                            << " s to resolve the fingertip motion (period " << span
                            << " s, peak speed " << peak << " m/s), got " << options_.maxStepSize
                            << " s (hint: 0 picks the cap automatically)");
    peakTipSpeed_ = peak;
    return options_.maxStepSize;
  }
  peakTipSpeed_ = peak;
  return std::min(options_.tickLength, need);
}

inline double ArrayScene::stepCapAt(const SimTK::State& state) const {
  if (options_.maxStepSize > 0.0) return stepCap_;
  system_.realize(state, SimTK::Stage::Velocity);
  // Fastest object point: origin speed + |w| x the bound radius about the origin.
  const double speed = peakTipSpeed_ + object_.getBodyOriginVelocity(state).norm() +
                       object_.getBodyAngularVelocity(state).norm() * boundRadius_;
  const double travel = SceneOptions::kStepTravel * options_.fingertipRadius;
  return speed * stepCap_ > travel ? travel / speed : stepCap_;
}

inline int ArrayScene::tunnellingFingertip(const SimTK::State& state) const {
  system_.realize(state, SimTK::Stage::Position);
  fingertips(state.getTime(), P_, V_);
  Mat3 R;
  Vec3 p;
  detail::toEigen(object_.getBodyTransform(state), R, p);
  const double r = options_.fingertipRadius;
  // Depth > maxPen means the centre is within r - maxPen of the solid (or inside it).
  const double core = r - options_.termination.maxPenetrationFraction * r;
  int found = -1;
  for (int i = 0; i < deltas_; ++i) {
    const Vec3 now = R.transpose() * (P_.row(i).transpose() - p);
    const Vec3 before = prevLocal_.row(i).transpose();
    // Tunnelling: clear of the object (no contact) before the step, and the centre's path
    // reached the core during it; a contact that deepens over several steps is not this.
    // The cheap swept test first: it is false for almost every fingertip.
    if (found < 0 && before.allFinite() && now.allFinite() &&
        segmentMeetsGrownObject(spec_, before, now, core) &&
        !sphereObjectContact(spec_, before, r).touching)
      found = i;
    prevLocal_.row(i) = now.transpose();
  }
  return found;
}

inline std::unique_ptr<SimTK::Integrator> ArrayScene::makeIntegrator() const {
  std::unique_ptr<SimTK::Integrator> integ;
  switch (options_.integrator) {
    case IntegratorKind::kRungeKuttaMerson:
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system_);
      break;
    case IntegratorKind::kRungeKutta3:
      integ = std::make_unique<SimTK::RungeKutta3Integrator>(system_);
      break;
    case IntegratorKind::kRungeKuttaFeldberg:
      integ = std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system_);
      break;
    case IntegratorKind::kSemiExplicitEuler2:
      integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system_);
      break;
    case IntegratorKind::kVerlet:
      integ = std::make_unique<SimTK::VerletIntegrator>(system_);
      break;
  }
  DELTAARRAY_CHECK(integ != nullptr,
                   "ArraySimulator: integrator must be one of the "
                   "IntegratorKind enumerators, got "
                       << static_cast<int>(options_.integrator));
  integ->setAccuracy(options_.accuracy);
  integ->setMaximumStepSize(stepCap_);
  return integ;
}

inline ObjectSample ArrayScene::sample(const SimTK::State& state, ContactSummary* summary,
                                       FingertipFrame* frame) const {
  system_.realize(state, SimTK::Stage::Acceleration);
  // Position, velocity and acceleration of the body origin: the geometric centre, not the
  // centre of mass (ObjectSpec); the two coincide without a comOffset.
  ObjectSample s;
  s.t = state.getTime();
  const SimTK::Transform& X = object_.getBodyTransform(state);
  const SimTK::Quaternion q = X.R().convertRotationToQuaternion();
  s.position = Vec3(X.p()[0], X.p()[1], X.p()[2]);
  s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  const SimTK::Vec3& v = object_.getBodyOriginVelocity(state);
  const SimTK::Vec3& w = object_.getBodyAngularVelocity(state);
  const SimTK::Vec3& a = object_.getBodyOriginAcceleration(state);
  s.linearVelocity = Vec3(v[0], v[1], v[2]);
  s.angularVelocity = Vec3(w[0], w[1], w[2]);
  s.linearAcceleration = Vec3(a[0], a[1], a[2]);
  const ContactSummary cs = contact_->summarize(state, frame);
  if (frame) activationAt(s.t, frame->activation);
  s.contacts = cs.contacts;
  s.normalForce = cs.normalForce;
  if (summary) *summary = cs;
  return s;
}

inline bool ArrayScene::yieldStep(const SimTK::State& state, double step) {
  system_.realize(state, SimTK::Stage::Position);
  commandedFingertips(state.getTime(), P_, V_);
  Mat3 R;
  Vec3 p;
  detail::toEigen(object_.getBodyTransform(state), R, p);
  const bool changed = yieldFingertips(spec_, R, p, P_, options_.fingertipRadius, yieldDepth_,
                                       options_.yield.recoverySpeed * step, yieldOffsets_);
  yielded_ = (yieldOffsets_.array() != 0.0).any();
  // Unchanged offsets are all zero before and after (yieldFingertips()): the cached
  // fingertips stay right. The controller's setpoints stay right either way.
  if (changed) forgetFingertips();
  return changed;
}

inline RolloutResult ArrayScene::runRollout(const RolloutRequest& request) {
  request.validate();
  checkPositive(request.metrics.spacing, "ArraySimulator::rollout", "metrics.spacing (m)");
  checkNonNegative(request.metrics.skipTime, "ArraySimulator::rollout", "metrics.skipTime (s)");
  RolloutResult result;
  stepCap_ = resolveStepCap();
  yieldOffsets_.setZero();
  yielded_ = false;
  invalidateFingertipCache();
  SimTK::State state = initialState(request.start);
  // A start the step cap cannot resolve would take unbounded steps per tick (1e4 m/s: 333 337
  // steps in the first tick): refuse it before anything runs.
  DELTAARRAY_CHECK(request.start.velocity.norm() <= maxResolvableObjectSpeed(),
                   "ArraySimulator::rollout: start speed |start.velocity| must be at most "
                       << maxResolvableObjectSpeed() << " m/s (" << SceneOptions::kStepTravel
                       << " fingertip radii per integrator step at "
                       << SceneOptions::kMaxStepsPerTick << " steps per tick of "
                       << options_.tickLength << " s, less the fingertips' peak speed "
                       << peakTipSpeed_ << " m/s), got " << request.start.velocity.norm()
                       << " m/s (hint: a longer tick or a slower start)");
  if (faulted_.anyWeak()) {
    // The lags start on their targets at t = 0, where initialState() put them.
    controllerSetpoints(0.0, P_, V_);
    refreshFaultRest();
    faulted_.start(0.0, P_);
    invalidateFingertipCache();
  }
  std::unique_ptr<SimTK::Integrator> integ = makeIntegrator();
  // The integrator is stepped directly, not through a SimTK::TimeStepper: the scene has no
  // events, so the stepper's per-step event bookkeeping (scheduled event and report times,
  // handleEvents() and reinitialize() after every step) changed nothing but cost time.
  integ->initialize(state);
  result.trajectory.reserve(static_cast<std::size_t>(request.ticks) + 1);
  FingertipFrame frame;
  FingertipFrame* const record = request.recordFingertips ? &frame : nullptr;
  if (record) result.fingertips.reserve(static_cast<std::size_t>(request.ticks) + 1);
  result.trajectory.push_back(sample(integ->getState(), nullptr, record));
  if (record) result.fingertips.push_back(frame);

  const Box2 bounds = arrayBounds();
  auto stop = [&](RolloutStatus status, int tick, std::string why) {
    result.status = status;
    result.failedTick = tick;
    result.message = std::move(why);
  };
  // One integrator step per stepTo() call, to total the flight time.
  integ->setReturnEveryInternalStep(true);
  bool airborne = contactSummary(integ->getState()).contacts == 0;
  prevLocal_.setConstant(deltas_, 3, std::numeric_limits<double>::quiet_NaN());
  tunnellingFingertip(integ->getState());
  int tunnel = -1;
  double yieldTime = 0.0;  // when the yield offsets were last updated, s
  double lagTime = 0.0;    // when the weak fingertips' lags were last advanced, s
  // The automatic cap's floor: an object faster than the scene resolves ends the rollout.
  const double capFloor =
      options_.maxStepSize > 0.0 ? 0.0 : options_.tickLength / SceneOptions::kMaxStepsPerTick;
  bool tooFast = false;
  for (int tick = 1; tick <= request.ticks; ++tick) {
    try {
      const double tEnd = tick * options_.tickLength;
      while (integ->getTime() < tEnd) {
        const double t0 = std::max(integ->getTime(), request.metrics.skipTime);
        const double cap = stepCapAt(integ->getState());
        if (cap < capFloor) {
          tooFast = true;
          break;
        }
        integ->setMaximumStepSize(cap);
        // tEnd also as the scheduled event time, as TimeStepper passed it: the step ends on
        // the tick exactly (a report time alone would let the step overshoot and interpolate).
        integ->stepTo(tEnd, tEnd);
        // Weak fingertips' lags advance once per step that advanced time. Their positions and
        // velocities at the new time do not change (FaultedFingertips::advance), so neither
        // the fingertip cache nor the state's forces need recomputing.
        if (faulted_.lagging() && integ->getTime() > lagTime) {
          lagTime = integ->getTime();
          controllerSetpoints(lagTime, P_, V_);
          faulted_.advance(lagTime, P_);
        }
        // Force-limited fingertips yield once per step that advanced time (after a
        // reinitialize() the integrator returns once without advancing).
        if (options_.yield.limited() && integ->getTime() > yieldTime) {
          const double dt = integ->getTime() - yieldTime;
          yieldTime = integ->getTime();
          if (yieldStep(integ->getState(), dt)) {
            // The fingertips moved under the state's cached forces: recompute them.
            integ->updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
            integ->reinitialize(SimTK::Stage::Dynamics, false);
            if (yielded_) ++result.yieldedSteps;
          }
        }
        const bool nowAirborne = contactSummary(integ->getState()).contacts == 0;
        if (integ->getTime() > t0)
          result.airborneTime += 0.5 * (integ->getTime() - t0) * (airborne + nowAirborne);
        airborne = nowAirborne;
        if ((tunnel = tunnellingFingertip(integ->getState())) >= 0) break;
      }
    } catch (const std::exception& e) {
      stop(RolloutStatus::kDiverged, tick, std::string("integrator failed: ") + e.what());
      break;
    }
    if (tooFast) {
      stop(RolloutStatus::kDiverged, tick,
           "the object moves faster than the scene resolves: its step cap fell below " +
               std::to_string(capFloor) + " s (more than " +
               std::to_string(static_cast<int>(SceneOptions::kMaxStepsPerTick)) +
               " steps per tick; object speed above " + std::to_string(maxResolvableObjectSpeed()) +
               " m/s)");
      break;
    }
    if (tunnel >= 0) {
      stop(RolloutStatus::kTunnelled, tick,
           "fingertip " + std::to_string(tunnel) + " passed into the object within one " +
               "integrator step of " + std::to_string(integ->getPreviousStepSizeTaken()) +
               " s (hint: a smaller maxStepSize, or a slower object)");
      break;
    }
    const SimTK::State& s = integ->getState();
    if (!detail::allFinite(s.getQ()) || !detail::allFinite(s.getU())) {
      stop(RolloutStatus::kDiverged, tick, "non-finite state");
      break;
    }
    ContactSummary cs;
    const ObjectSample smp = sample(s, &cs, record);
    if (!smp.allFinite()) {
      stop(RolloutStatus::kDiverged, tick, "non-finite acceleration or contact force");
      break;
    }
    fingertips(smp.t, P_, V_);
    const TerminationContext context{bounds, P_.col(2).minCoeff(), options_.fingertipRadius,
                                     cs.maxPenetration};
    const std::optional<Termination> end = checkTermination(smp, context, options_.termination);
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
  result.steps = integ->getNumStepsTaken();
  yieldOffsets_.setZero();
  yielded_ = false;
  faulted_.stop();
  invalidateFingertipCache();
  if (result.ok()) result.metrics = computeMetrics(result.trajectory, request.metrics);
  return result;
}

}  // namespace detail

}  // namespace deltaarray::simbody
