#pragma once
/// @file
/// simbody::Engine: the physics engine of sim/physics_engine.hpp in Simbody. The fingertips
/// are kinematic spheres that follow the rollout protocol's FingertipSource exactly (as the
/// paper's prescribed x/y/z joints do); each part (the object, and World::otherParts) is a
/// Simbody free body with one FingertipContactForce; several parts touch each other through
/// one PartContactForce (libccd's MPR on their convex pieces, simbody/part_contact.hpp). Its
/// own knobs (integrator, accuracy, step cap) are in EngineOptions; the world (parts, contact,
/// gravity, tick) in deltaarray::World.

#include "deltaarray/simbody/detail/simbody_include.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/physics_engine.hpp"
#include "deltaarray/sim/world.hpp"
#include "deltaarray/simbody/contact_force.hpp"
#include "deltaarray/simbody/part_contact.hpp"

namespace deltaarray::simbody {

/// Simbody integrators that the engine can use.
enum class IntegratorKind {
  kRungeKuttaMerson,    ///< 4th order, error controlled
  kRungeKutta3,         ///< 3rd order, error controlled
  kRungeKuttaFeldberg,  ///< 4/5th order, error controlled
  kSemiExplicitEuler2,  ///< 1st/2nd order semi-explicit Euler, error controlled (default;
                        ///< chosen by measurement, docs/physics.md)
  kVerlet,              ///< 2nd order velocity Verlet, error controlled
};

/// True when @p k is one of the IntegratorKind enumerators (not an out-of-range cast).
inline bool isKnown(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kRungeKuttaMerson:
    case IntegratorKind::kRungeKutta3:
    case IntegratorKind::kRungeKuttaFeldberg:
    case IntegratorKind::kSemiExplicitEuler2:
    case IntegratorKind::kVerlet:
      return true;
  }
  return false;
}

/// Lower-case name of @p k.
inline const char* toString(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kRungeKuttaMerson:
      return "rk_merson";
    case IntegratorKind::kRungeKutta3:
      return "rk3";
    case IntegratorKind::kRungeKuttaFeldberg:
      return "rk_feldberg";
    case IntegratorKind::kSemiExplicitEuler2:
      return "semi_explicit_euler2";
    case IntegratorKind::kVerlet:
      return "verlet";
  }
  return "unknown";
}

/// The Simbody engine's own knobs: the integrator, its accuracy and its step cap. Defaults
/// are chosen by measurement (docs/physics.md).
struct EngineOptions {
  /// The integrator. Semi-explicit Euler 2 at accuracy 0.1 is the fastest setting that is
  /// converged (docs/physics.md): over four 20 s attractor tasks the worst x-y displacement
  /// is within 1.8 % of the 10x tighter run, and a resting object drifts < 0.1 mm in 4 s.
  /// Error-controlled RK methods need accuracy <= 3e-3 for the same resting drift (Simbody
  /// weighs velocity errors in absolute m/s), which costs 3x more.
  IntegratorKind integrator = IntegratorKind::kSemiExplicitEuler2;
  /// Integrator accuracy, in (0, 1): Simbody's `Integrator::setAccuracy` asserts
  /// 0 < accuracy < 1 and aborts the process otherwise (Integrator.cpp:269; the Debian
  /// Simbody keeps its assertions), so 1 itself is rejected by validate().
  double accuracy = 0.1;
  /// Integrator step cap, s. 0 (default): automatic and set before every step, so that no
  /// point of the object moves more than kStepTravel fingertip radii relative to a fingertip
  /// in one step: the smallest of the tick length, the period / kStepsPerPeriod (when the
  /// fingertips move) and kStepTravel r / (peak fingertip speed + |v| + |w| * the object's
  /// bounding radius).
  /// A step that lands in a contact it did not see coming stores elastic energy for free:
  /// with the old cap of one tick (50 ms) an object in flight (the error estimate is zero
  /// without contact) landed up to 1.3 r deep in one step and was thrown, or the state
  /// diverged (docs/physics.md, "Diverged rollouts"). A fixed cap above what the fingertip
  /// motion needs, a motion that would need more than kMaxStepsPerTick steps per tick, or a
  /// start speed the automatic cap cannot resolve within kMaxStepsPerTick steps per tick, is
  /// refused by Engine::reset() (so by ArraySimulator::rollout()); an object that speeds up
  /// past it later ends the rollout as diverged.
  double maxStepSize = 0.0;
  /// Integrator steps the cap must allow per fingertip cycle.
  static constexpr double kStepsPerPeriod = 20.0;
  /// Largest fingertip travel per capped step, in fingertip radii.
  static constexpr double kStepTravel = 0.25;
  /// Largest distance two parts may close on each other in one automatically capped step, m
  /// (several parts). A step that lands in a part-to-part contact it did not see coming stores
  /// elastic energy for free, as with the fingertips: a plate flying at 0.1 m/s into another
  /// rebounded at 2.33 times the closing speed under the fingertips' cap alone (1.5 mm per
  /// step), at 0.833 (the world's Hunt-Crossley restitution there) with 0.1 mm per step, as
  /// with 10 um (measured). Two parts whose bounding spheres are g > 2 kPartStepTravel apart
  /// may close by g / 2 in one step (Engine::stepCapAt()).
  static constexpr double kPartStepTravel = 1e-4;
  /// Largest number of capped steps per tick before a motion counts as unresolvable.
  static constexpr double kMaxStepsPerTick = 1000.0;

  /// The options pose control runs with (a preset, deltaarray/engines/engines.hpp): the
  /// defaults at integrator accuracy 1e-2, the cheapest setting measured to match the tight
  /// references on rotation and twist scenes (docs/physics.md, "Rotation and twist scenes": at
  /// the default 0.1, 6 of 30 scenes show tilts or jumps no tight run shows); it costs about 2x
  /// the CPU of the default.
  static EngineOptions poseControl() {
    EngineOptions options;
    options.accuracy = 1e-2;
    return options;
  }

  /// The defaults with integrator steps of at most @p maxStepSize s, 0: the automatic cap (a
  /// preset, deltaarray/engines/engines.hpp).
  /// @throws invalid_argument for a negative or non-finite @p maxStepSize.
  static EngineOptions stepsAtMost(double maxStepSize) {
    checkNonNegative(maxStepSize, "simbody::EngineOptions::stepsAtMost", "maxStepSize (s)");
    EngineOptions options;
    options.maxStepSize = maxStepSize;
    return options;
  }

  /// @throws invalid_argument for an unknown integrator, accuracy outside (0, 1) or a
  ///   negative or non-finite maxStepSize.
  void validate() const {
    constexpr const char* kWhere = "simbody::EngineOptions";
    DELTAARRAY_CHECK(isKnown(integrator),
                     kWhere << ": integrator must be one of the IntegratorKind enumerators "
                            << "(0 to 4), got " << static_cast<int>(integrator));
    DELTAARRAY_CHECK(
        std::isfinite(accuracy) && accuracy > 0.0 && accuracy < 1.0,
        kWhere << ": accuracy must be in (0, 1) (Simbody aborts on 1 or more), got " << accuracy);
    checkNonNegative(maxStepSize, kWhere, "maxStepSize (s)");
  }
};

/// The physics engine (is_physics_engine, and is_multi_part_engine) in Simbody: a free body per
/// part, one force element for every part's fingertip contacts, one for the parts' contacts
/// with each other, an error-controlled integrator stepped directly.
///
/// Beyond the interface it gives access to the Simbody system, for driving it yourself
/// (system(), objectBody(), makeState(), contactSummary()).
///
/// Not thread safe; not copyable or movable (the force element refers into the system).
class Engine {
 public:
  using Options = EngineOptions;
  static constexpr const char* kName = "simbody";

  /// Builds the system: every part (World::part()) as a free body under world.gravity (and
  /// World::appliedForces), one contact force per part for @p fingertips spheres of
  /// world.fingertipRadius following @p source (which must outlive the engine), and with
  /// several parts their contact with each other (World::partContact).
  /// @throws invalid_argument for an invalid world or options.
  Engine(const World& world, int fingertips, const FingertipSource& source, const Options& options);
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Starts a rollout at @p start (t = 0) whose fingertips move as @p motion bounds them.
  /// @throws invalid_argument for a motion the step cap cannot resolve (its steps would fall
  ///   below tick / kMaxStepsPerTick, or it needs steps below an explicit maxStepSize) or a
  ///   start speed above maxResolvableObjectSpeed() (30 m/s less the fingertips' peak speed
  ///   for the defaults).
  void reset(const BodyState& start, const FingertipMotion& motion);
  /// reset() for a world of several parts: part k at @p starts[k].
  /// @throws invalid_argument as reset() (the start speed: each part's), or unless there is
  ///   one start per part.
  void reset(const std::vector<BodyState>& starts, const FingertipMotion& motion);
  /// The number of parts (World::partCount()).
  int partCount() const { return static_cast<int>(parts_.size()); }
  /// One integrator step, ending at @p tEnd or before. Not ok (the rollout diverges) when
  /// the object moves faster than the automatic step cap resolves, the integrator fails, or
  /// the state turns non-finite.
  StepStatus step(double tEnd);
  /// Time now, s (0 before reset()).
  double time() const { return integ_ ? integ_->getTime() : 0.0; }
  /// Integrator steps taken since reset().
  long steps() const { return integ_ ? static_cast<long>(integ_->getNumStepsTaken()) : 0; }
  /// The last step's size, s.
  double lastStepSize() const { return integ_ ? integ_->getPreviousStepSizeTaken() : 0.0; }
  /// The object now (realizes the state to Acceleration stage). @throws invalid_argument
  ///   before reset().
  BodyState body() const { return body(0); }
  /// body() of part @p part. @throws invalid_argument before reset() or for a part index out
  ///   of range.
  BodyState body(int part) const;
  /// Every fingertip's contact with the object (part 0) now. @throws invalid_argument before
  ///   reset().
  ContactSummary contacts(FingertipFrame* frame = nullptr) const {
    return contactSummary(current(), frame);
  }
  /// Every part's fingertip contacts now (@p perPart resized to partCount()); with @p frame,
  /// every fingertip's contact with any part (a fingertip touching two: the sum of its
  /// forces, the deeper contact's normal, point and depth; allocates).
  void contacts(std::vector<ContactSummary>& perPart, FingertipFrame* frame = nullptr) const;
  /// The part-to-part contacts now (none in a world of one part).
  PartContactSummary partContacts() const;
  /// The fingertips moved under the state's cached forces: recompute them.
  void fingertipsChanged();
  /// The object's rotation world_R_body and origin now (m), as the contact force sees them
  /// (realizes the state to Position stage): the optional pose member the protocol's
  /// tunnelling and yield tests use (sim/simulator.hpp, has_engine_pose).
  void pose(Mat3& R, Vec3& p) const { pose(0, R, p); }
  /// pose() of part @p part (an index in [0, partCount()), unchecked).
  void pose(int part, Mat3& R, Vec3& p) const {
    const SimTK::State& state = current();
    system_.realize(state, SimTK::Stage::Position);
    detail::toEigen(parts_[static_cast<std::size_t>(part)].body.getBodyTransform(state), R, p);
  }

  /// The state of a rollout's start at @p body (t = 0), the object's (one part).
  SimTK::State makeState(const BodyState& body) const {
    return makeState(std::vector<BodyState>{body});
  }
  /// The state of a rollout's start with part k at @p bodies[k] (t = 0).
  SimTK::State makeState(const std::vector<BodyState>& bodies) const;
  /// Contact totals at @p state (realizes it to Velocity stage); with @p frame, also every
  /// fingertip's contact.
  ContactSummary contactSummary(const SimTK::State& state, FingertipFrame* frame = nullptr) const {
    system_.realize(state, SimTK::Stage::Velocity);
    return parts_.front().contact->summarize(state, frame);
  }
  /// The fastest object point (m/s) whose automatic step cap stays at or above the floor
  /// tick / kMaxStepsPerTick, given the fingertips' peak speed of the last reset().
  double maxResolvableObjectSpeed() const {
    const double floor = tickLength_ / Options::kMaxStepsPerTick;
    return Options::kStepTravel * radius_ / floor - peakTipSpeed_;
  }
  /// The engine's options (validated).
  const Options& options() const { return options_; }
  /// The Simbody system (for driving it yourself, e.g. with your own integrator).
  const SimTK::MultibodySystem& system() const { return system_; }
  /// The object's free mobilized body.
  const SimTK::MobilizedBody::Free& objectBody() const { return parts_.front().body; }
  /// Part @p part's free mobilized body. @throws invalid_argument for an index out of range.
  const SimTK::MobilizedBody::Free& partBody(int part) const {
    checkIndex(part, partCount(), "simbody::Engine::partBody", "part");
    return parts_[static_cast<std::size_t>(part)].body;
  }

 private:
  const SimTK::State& current() const {
    DELTAARRAY_CHECK(integ_ != nullptr, "simbody::Engine: no rollout started (call reset())");
    return integ_->getState();
  }
  std::unique_ptr<SimTK::Integrator> makeIntegrator() const;
  double resolveStepCap(const FingertipMotion& motion);
  double stepCapAt(const SimTK::State& state) const;

  /// One part: its spec, free body, fingertip contact and bounding-sphere radius.
  struct Part {
    ObjectSpec spec;
    SimTK::MobilizedBody::Free body;
    FingertipContactForce* contact = nullptr;  // owned by forces_
    double boundRadius = 0.0;                  // about the body origin, m
  };

  std::vector<Part> parts_;  // part k: World::part(k)
  double radius_;
  double tickLength_;
  Options options_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  PartContactForce* partContact_ = nullptr;  // owned by forces_; null with one part
  SimTK::State defaultState_;
  std::unique_ptr<SimTK::Integrator> integ_;
  double stepCap_ = 0.0;       // the rollout's largest integrator step, s (resolveStepCap())
  double peakTipSpeed_ = 0.0;  // over one cycle, m/s (reset())
};

static_assert(checkPhysicsEngine<Engine>());
static_assert(is_multi_part_engine_v<Engine>);

// ---- definitions ------------------------------------------------------------------------

namespace detail {
/// True when every entry of @p v is finite.
inline bool allFinite(const SimTK::Vector& v) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
}  // namespace detail

inline Engine::Engine(const World& world, int fingertips, const FingertipSource& source,
                      const Options& options)
    : radius_(world.fingertipRadius),
      tickLength_(world.tickLength),
      options_(options),
      matter_(system_),
      forces_(system_) {
  world.validate(fingertips);
  options_.validate();
  SimTK::Force::UniformGravity(forces_, matter_, SimTK::Vec3(0, 0, -world.gravity));
  parts_.resize(static_cast<std::size_t>(world.partCount()));
  for (int k = 0; k < world.partCount(); ++k) {
    Part& part = parts_[static_cast<std::size_t>(k)];
    part.spec = world.part(k);
    const ObjectSpec& spec = part.spec;
    // The body frame sits at the shape's geometric centre (the contact geometry, the sample's
    // position and the start pose all refer to it); the centre of mass at spec.comOffset.
    // Simbody takes the inertia about the body origin: the central one shifted by the
    // parallel axis theorem (ObjectSpec::inertiaAboutGeometricCentre()). A cuboid's and a
    // disk's body axes are principal; a polygon's need not be (the products of inertia of
    // ObjectSpec::inertia()).
    const Mat3 I = spec.inertia();
    const SimTK::Inertia central(SimTK::Vec3(I(0, 0), I(1, 1), I(2, 2)),
                                 SimTK::Vec3(I(0, 1), I(0, 2), I(1, 2)));
    const Vec3& c = spec.comOffset;
    const SimTK::Vec3 com(c.x(), c.y(), c.z());
    const SimTK::Body::Rigid body(
        spec.hasComOffset()
            ? SimTK::MassProperties(spec.mass, com, central.shiftFromMassCenter(-com, spec.mass))
            : SimTK::MassProperties(spec.mass, SimTK::Vec3(0), central));
    part.body =
        SimTK::MobilizedBody::Free(matter_.Ground(), SimTK::Transform(), body, SimTK::Transform());
    // A constant force at the centre of mass (World::appliedForces).
    if (!world.appliedForces.empty()) {
      const Vec3& f = world.appliedForces[static_cast<std::size_t>(k)];
      SimTK::Force::ConstantForce(forces_, part.body, com, SimTK::Vec3(f.x(), f.y(), f.z()));
    }
    part.contact = new FingertipContactForce(part.body, spec, radius_, world.contact, source);
    SimTK::Force::Custom(forces_, part.contact);  // the force subsystem owns it
    // About the body origin (the geometric centre, whatever comOffset is): stepCapAt() adds it
    // to the origin's speed.
    part.boundRadius = spec.boundingSphereRadius();
  }
  if (world.partCount() > 1) {
    std::vector<SimTK::MobilizedBody> bodies;
    std::vector<ObjectSpec> specs;
    for (const Part& part : parts_) {
      bodies.push_back(part.body);
      specs.push_back(part.spec);
    }
    partContact_ =
        new PartContactForce(std::move(bodies), PartContacts(std::move(specs), world.partContact));
    SimTK::Force::Custom(forces_, partContact_);  // the force subsystem owns it
  }
  defaultState_ = system_.realizeTopology();
}

inline SimTK::State Engine::makeState(const std::vector<BodyState>& bodies) const {
  DELTAARRAY_CHECK(static_cast<int>(bodies.size()) == partCount(),
                   "simbody::Engine::makeState: expected one state per part ("
                       << partCount() << "), got " << bodies.size());
  SimTK::State state = defaultState_;
  state.setTime(0.0);
  state.updU() = 0.0;
  for (int k = 0; k < partCount(); ++k) {
    const BodyState& b = bodies[static_cast<std::size_t>(k)];
    const SimTK::MobilizedBody::Free& body = parts_[static_cast<std::size_t>(k)].body;
    // Free mobilizer q = (quaternion w, x, y, z; position of the body origin).
    const Eigen::Quaterniond& q = b.orientation;
    body.setQ(state, SimTK::Vec7(q.w(), q.x(), q.y(), q.z(), b.position.x(), b.position.y(),
                                 b.position.z()));
    if (!b.angularVelocity.isZero(0.0))
      body.setUToFitAngularVelocity(
          state, SimTK::Vec3(b.angularVelocity.x(), b.angularVelocity.y(), b.angularVelocity.z()));
    body.setUToFitLinearVelocity(
        state, SimTK::Vec3(b.linearVelocity.x(), b.linearVelocity.y(), b.linearVelocity.z()));
  }
  return state;
}

inline double Engine::resolveStepCap(const FingertipMotion& motion) {
  constexpr const char* kWhere = "simbody::Engine::reset";
  const std::optional<double>& period = motion.period;
  const double span = period ? *period : tickLength_;
  const double peak = motion.peakSpeed;
  // Largest step the motion allows; motionless fingertips have no cycle to resolve.
  double need = std::numeric_limits<double>::infinity();
  if (peak > 0.0) {
    need = Options::kStepTravel * radius_ / peak;
    if (period) need = std::min(need, *period / Options::kStepsPerPeriod);
  }
  const double floor = tickLength_ / Options::kMaxStepsPerTick;
  DELTAARRAY_CHECK(need >= floor,
                   kWhere << ": the fingertip motion cannot be resolved: a period of " << span
                          << " s and a peak fingertip speed of " << peak
                          << " m/s need integrator steps of at most " << need << " s, more than "
                          << Options::kMaxStepsPerTick << " per tick of " << tickLength_
                          << " s (hint: a longer period or a smaller stroke)");
  peakTipSpeed_ = peak;
  if (options_.maxStepSize > 0.0) {
    DELTAARRAY_CHECK(options_.maxStepSize <= need,
                     kWhere << ": maxStepSize must be <= " << need
                            << " s to resolve the fingertip motion (period " << span
                            << " s, peak speed " << peak << " m/s), got " << options_.maxStepSize
                            << " s (hint: 0 picks the cap automatically)");
    return options_.maxStepSize;
  }
  return std::min(tickLength_, need);
}

inline double Engine::stepCapAt(const SimTK::State& state) const {
  if (options_.maxStepSize > 0.0) return stepCap_;
  system_.realize(state, SimTK::Stage::Velocity);
  // Fastest point of any part: origin speed + |w| x the bound radius about the origin.
  // The fingertips' bound as one part's always was, (peak + |v|) + |w| R, in that order: a
  // one-part rollout steps exactly as before several parts existed.
  double speed = 0.0;
  for (const Part& part : parts_) {
    const double v = part.body.getBodyOriginVelocity(state).norm();
    const double spin = part.body.getBodyAngularVelocity(state).norm() * part.boundRadius;
    speed = std::max(speed, peakTipSpeed_ + v + spin);
  }
  const double travel = Options::kStepTravel * radius_;
  double cap = speed * stepCap_ > travel ? travel / speed : stepCap_;
  // Two parts close on each other at most at the sum of their fastest points' speeds. A pair
  // whose bounding spheres are apart by a gap g may close by half of it in one step, a pair
  // nearer (or overlapping) by kPartStepTravel: the fine steps are taken only where a contact
  // can begin or goes on, not across the whole array while any two parts move.
  for (std::size_t a = 0; a < parts_.size(); ++a) {
    const Part& pa = parts_[a];
    const double va = pa.body.getBodyOriginVelocity(state).norm() +
                      pa.body.getBodyAngularVelocity(state).norm() * pa.boundRadius;
    for (std::size_t b = 0; b < a; ++b) {
      const Part& pb = parts_[b];
      const double closing = va + pb.body.getBodyOriginVelocity(state).norm() +
                             pb.body.getBodyAngularVelocity(state).norm() * pb.boundRadius;
      const double gap =
          (pa.body.getBodyOriginLocation(state) - pb.body.getBodyOriginLocation(state)).norm() -
          pa.boundRadius - pb.boundRadius;
      const double allowed = std::max(Options::kPartStepTravel, 0.5 * gap);
      if (closing * cap > allowed) cap = allowed / closing;
    }
  }
  return cap;
}

inline std::unique_ptr<SimTK::Integrator> Engine::makeIntegrator() const {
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
                   "simbody::Engine: integrator must be one of the "
                   "IntegratorKind enumerators, got "
                       << static_cast<int>(options_.integrator));
  integ->setAccuracy(options_.accuracy);
  integ->setMaximumStepSize(stepCap_);
  return integ;
}

inline void Engine::reset(const BodyState& start, const FingertipMotion& motion) {
  DELTAARRAY_CHECK(partCount() == 1, "simbody::Engine::reset: this world has "
                                         << partCount()
                                         << " parts: give one start per part (the vector form)");
  reset(std::vector<BodyState>{start}, motion);
}

inline void Engine::reset(const std::vector<BodyState>& starts, const FingertipMotion& motion) {
  DELTAARRAY_CHECK(static_cast<int>(starts.size()) == partCount(),
                   "simbody::Engine::reset: expected one start per part ("
                       << partCount() << "), got " << starts.size());
  stepCap_ = resolveStepCap(motion);
  // A start the step cap cannot resolve would take unbounded steps per tick (1e4 m/s: 333 337
  // steps in the first tick): refuse it before anything runs.
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const double speed = starts[k].linearVelocity.norm();
    DELTAARRAY_CHECK(
        speed <= maxResolvableObjectSpeed(),
        "simbody::Engine::reset: start speed |"
            << (partCount() == 1 ? std::string("start") : "starts[" + std::to_string(k) + "]")
            << ".velocity| must be at most " << maxResolvableObjectSpeed() << " m/s ("
            << Options::kStepTravel << " fingertip radii per integrator step at "
            << Options::kMaxStepsPerTick << " steps per tick of " << tickLength_
            << " s, less the fingertips' peak speed " << peakTipSpeed_ << " m/s), got " << speed
            << " m/s (hint: a longer tick or a slower start)");
  }
  const SimTK::State state = makeState(starts);
  integ_ = makeIntegrator();
  // The integrator is stepped directly, not through a SimTK::TimeStepper: the scene has no
  // events, so the stepper's per-step event bookkeeping (scheduled event and report times,
  // handleEvents() and reinitialize() after every step) changed nothing but cost time.
  integ_->initialize(state);
  // One integrator step per stepTo() call: the protocol's per-step bookkeeping.
  integ_->setReturnEveryInternalStep(true);
}

inline StepStatus Engine::step(double tEnd) {
  // The automatic cap's floor: an object faster than the engine resolves ends the rollout.
  const double capFloor =
      options_.maxStepSize > 0.0 ? 0.0 : tickLength_ / Options::kMaxStepsPerTick;
  StepStatus status;
  try {
    const double cap = stepCapAt(current());
    if (cap < capFloor) {
      status.ok = false;
      status.message = "the object moves faster than the scene resolves: its step cap fell below " +
                       std::to_string(capFloor) + " s (more than " +
                       std::to_string(static_cast<int>(Options::kMaxStepsPerTick)) +
                       " steps per tick; object speed above " +
                       std::to_string(maxResolvableObjectSpeed()) + " m/s)";
      return status;
    }
    integ_->setMaximumStepSize(cap);
    // tEnd also as the scheduled event time, as TimeStepper passed it: the step ends on the
    // tick exactly (a report time alone would let the step overshoot and interpolate).
    integ_->stepTo(tEnd, tEnd);
  } catch (const std::exception& e) {
    status.ok = false;
    status.message = std::string("integrator failed: ") + e.what();
    return status;
  }
  const SimTK::State& s = integ_->getState();
  if (!detail::allFinite(s.getQ()) || !detail::allFinite(s.getU())) {
    status.ok = false;
    status.message = "non-finite state";
  }
  return status;
}

inline BodyState Engine::body(int part) const {
  checkIndex(part, partCount(), "simbody::Engine::body", "part");
  const SimTK::MobilizedBody::Free& object = parts_[static_cast<std::size_t>(part)].body;
  const SimTK::State& state = current();
  system_.realize(state, SimTK::Stage::Acceleration);
  BodyState b;
  const SimTK::Transform& X = object.getBodyTransform(state);
  const SimTK::Quaternion q = X.R().convertRotationToQuaternion();
  b.position = Vec3(X.p()[0], X.p()[1], X.p()[2]);
  b.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  const SimTK::Vec3& v = object.getBodyOriginVelocity(state);
  const SimTK::Vec3& w = object.getBodyAngularVelocity(state);
  const SimTK::Vec3& a = object.getBodyOriginAcceleration(state);
  b.linearVelocity = Vec3(v[0], v[1], v[2]);
  b.angularVelocity = Vec3(w[0], w[1], w[2]);
  b.linearAcceleration = Vec3(a[0], a[1], a[2]);
  return b;
}

inline void Engine::contacts(std::vector<ContactSummary>& perPart, FingertipFrame* frame) const {
  const SimTK::State& state = current();
  system_.realize(state, SimTK::Stage::Velocity);
  perPart.resize(parts_.size());
  FingertipFrame other;
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    FingertipFrame* into = frame == nullptr ? nullptr : (k == 0 ? frame : &other);
    perPart[k] = parts_[k].contact->summarize(state, into);
    if (k == 0 || frame == nullptr) continue;
    // Merge part k's fingertip contacts into the frame.
    for (Eigen::Index i = 0; i < other.depths.size(); ++i) {
      if (!(other.depths[i] > 0.0)) continue;
      frame->forces.row(i) += other.forces.row(i);
      if (other.depths[i] > frame->depths[i]) {
        frame->normals.row(i) = other.normals.row(i);
        frame->points.row(i) = other.points.row(i);
        frame->depths[i] = other.depths[i];
      }
    }
  }
}

inline PartContactSummary Engine::partContacts() const {
  PartContactSummary out;
  if (partContact_ == nullptr) return out;
  const SimTK::State& state = current();
  system_.realize(state, SimTK::Stage::Velocity);
  const PartContactResult& r = partContact_->evaluate(state);
  out.contacts = static_cast<int>(r.contacts.size());
  for (const PartContact& c : r.contacts)
    out.normalForce += c.normalForce;
  out.maxPenetration = r.maxPenetration;
  return out;
}

inline void Engine::fingertipsChanged() {
  if (!integ_) return;  // nothing computed yet
  integ_->updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  integ_->reinitialize(SimTK::Stage::Dynamics, false);
}

}  // namespace deltaarray::simbody
