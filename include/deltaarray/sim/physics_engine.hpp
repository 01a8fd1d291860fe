#pragma once
/// @file
/// The physics-engine plug-in interface: what an engine must do so that the one rollout
/// protocol of sim/ (deltaarray::ArraySimulator) can run the array on it. An engine moves
/// bodies and resolves contact; everything else (where the object starts, how the fingertip
/// positions are composed, faults, force-limit yield, flight time, tunnelling, recording,
/// termination, metrics) is the protocol's, written once.
///
/// An engine type E provides (checked by is_physics_engine, with a static_assert message per
/// missing member):
/// - `typename E::Options`: the engine's own knobs (integrator, accuracy, timestep, solver),
///   default-constructible; the world description has none of them;
/// - `static constexpr const char* kName`: the engine's name as the command line and
///   summary.json spell it ("simbody", "mujoco");
/// - `E(const World& world, int fingertips, const FingertipSource& source, const Options&)`:
///   builds the bodies: @p fingertips kinematic spheres of world.fingertipRadius whose centres
///   follow @p source, and the object world.object as a free body under gravity. Throws
///   invalid_argument for a world it cannot represent (say which part and why);
/// - `void reset(const BodyState& start, const FingertipMotion& motion)`: puts the object at
///   @p start at t = 0 (the protocol has placed and checked it) and readies a rollout whose
///   fingertips move as @p motion bounds them; throws invalid_argument for a start or a
///   motion it cannot resolve (e.g. a start speed its steps cannot follow);
/// - `StepStatus step(double tEnd)`: advances by one internal step, ending at tEnd or
///   before, never after (the engine chooses the step); after it time() is the step's end. A
///   step that goes non-finite or that the engine cannot take returns kDiverged with a
///   message, never throws for that;
/// - `double time() const`, `long steps() const` (internal steps taken since reset()),
///   `double lastStepSize() const` (s);
/// - `BodyState body() const`: the object now (pose, velocities and acceleration);
/// - `ContactSummary contacts(FingertipFrame* frame = nullptr) const`: every fingertip's
///   contact now; with @p frame, also each fingertip's force, normal, point and depth;
/// - `void fingertipsChanged()`: the source now answers differently at the current time
///   (a force-limited fingertip yielded): recompute whatever depends on the fingertips.
///
/// Optional:
/// - `void pose(Mat3& world_R_body, Vec3& origin) const`, the object's pose as the engine
///   holds it; the protocol's per-step tunnelling and yield geometry then use that exact
///   rotation (the one the engine's contact uses) instead of rebuilding it from body()
///   (deltaarray::detail::has_engine_pose, sim/simulator.hpp);
/// - `double depthAtForce(double newtons) const`, the penetration (m) at which one contact's
///   elastic force at rest is @p newtons in the engine's own contact law, asked after
///   reset() (an engine may map its contact per rollout). A force-limited world
///   (World::yield) yields each fingertip at depthAtForce(maxForce); without the member, at
///   the world's Hunt-Crossley depth (maxForce / k)^{2/3}, which is right for an engine
///   whose contact is that law (detail::has_engine_depth_at_force). An engine whose contact
///   differs from Hunt-Crossley between the resting load and the limit must provide it, or
///   its fingertips yield at a force other than the limit.
///
/// Several parts (World::otherParts; issue 28). An engine that can hold them is a multi-part
/// engine (is_multi_part_engine) and has, beside the members above (which are then part 0's:
/// body(), contacts(), pose()):
/// - `int partCount() const`: World::partCount();
/// - `void reset(const std::vector<BodyState>& starts, const FingertipMotion&)`: part k at
///   starts[k] (one per part);
/// - `BodyState body(int part) const`;
/// - `void contacts(std::vector<ContactSummary>& perPart, FingertipFrame* frame) const`:
///   every part's fingertip contacts (perPart resized to partCount()), and with @p frame
///   every fingertip's contact with any part;
/// - `PartContactSummary partContacts() const`: the part-to-part contacts now;
/// - optional: `void pose(int part, Mat3&, Vec3&) const`, as pose() for part @p part.
/// Its constructor builds every part, their contact by World::partContact and the applied
/// forces (World::appliedForces). An engine that is not a multi-part engine is refused a
/// world of several parts by the rollout protocol (sim/simulator.hpp); its constructor should
/// refuse one too.
///
/// An engine is not thread safe; one per thread (RolloutWorkers).

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/fingertip_record.hpp"
#include "deltaarray/sim/object_trajectory.hpp"
#include "deltaarray/sim/world.hpp"

namespace deltaarray {

/// Where the fingertips are: the engine asks for their world positions (sphere centres) and
/// velocities at any time t it integrates over. The rollout protocol implements it (the
/// controller's setpoints, then faults, base z offsets and yield).
class FingertipSource {
 public:
  virtual ~FingertipSource() = default;
  /// Number of fingertips (rows of P and V).
  virtual int fingertipCount() const = 0;
  /// Fills @p P and @p V (fingertipCount() x 3, world frame, m and m/s) for time @p t.
  virtual void fingertips(double t, PointMatrix& P, PointMatrix& V) const = 0;
  /// A number that changes whenever fingertips(t, ...) may give another answer for the same
  /// t: an engine may reuse what it computed for the same time, pose and revision. Empty
  /// (the default): unknown, compute afresh.
  virtual std::optional<std::uint64_t> revision() const { return std::nullopt; }
};

/// The rigid object's state in the world frame, at its body origin (the shape's geometric
/// centre, ObjectSpec; the centre of mass lies at comOffset in the body frame).
struct BodyState {
  Vec3 position = Vec3::Zero();                                     ///< m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< world_R_body
  Vec3 linearVelocity = Vec3::Zero();                               ///< of the origin, m/s
  Vec3 angularVelocity = Vec3::Zero();                              ///< world frame, rad/s
  Vec3 linearAcceleration = Vec3::Zero();  ///< of the origin, m/s^2 (body() only)
};

/// How fast the fingertips move over a rollout, sampled by the protocol over one cycle of
/// their trajectory (or one tick when it has no cycle) before it starts.
struct FingertipMotion {
  double peakSpeed = 0.0;        ///< fastest fingertip, m/s
  std::optional<double> period;  ///< the trajectory's cycle, s; empty: none
};

/// Totals of the fingertip-object contact at one instant.
struct ContactSummary {
  int contacts = 0;             ///< fingertips overlapping the object
  double normalForce = 0.0;     ///< sum of normal-force magnitudes, N
  double maxPenetration = 0.0;  ///< largest overlap, m
  Vec3 force = Vec3::Zero();    ///< net force on the object, world frame, N
  /// Net torque about the body origin, world frame, N m.
  Vec3 torque = Vec3::Zero();
  double potentialEnergy = 0.0;  ///< elastic energy stored in the contacts, J
};

/// Totals of the part-to-part contacts at one instant (a world of several parts).
struct PartContactSummary {
  int contacts = 0;             ///< contact points between two parts' pieces
  double normalForce = 0.0;     ///< sum of their normal-force magnitudes, N
  double maxPenetration = 0.0;  ///< largest overlap of two parts, m
};

/// The sample of the object at time @p t: its state @p b (at the body origin, the geometric
/// centre) with the contact totals of @p c; what the rollout protocol records each tick.
inline ObjectSample objectSample(double t, const BodyState& b, const ContactSummary& c) {
  ObjectSample s;
  s.t = t;
  s.position = b.position;
  s.orientation = b.orientation;
  s.linearVelocity = b.linearVelocity;
  s.angularVelocity = b.angularVelocity;
  s.linearAcceleration = b.linearAcceleration;
  s.contacts = c.contacts;
  s.normalForce = c.normalForce;
  return s;
}

/// How one internal step went.
struct StepStatus {
  bool ok = true;
  std::string message;  ///< why not, when !ok (the rollout ends as kDiverged)
};

namespace detail {
template <typename E, typename = void>
struct has_engine_options : std::false_type {};
template <typename E>
struct has_engine_options<E, std::void_t<typename E::Options>>
    : std::is_default_constructible<typename E::Options> {};

template <typename E, typename = void>
struct has_engine_name : std::false_type {};
template <typename E>
struct has_engine_name<E, std::void_t<decltype(std::string(E::kName))>> : std::true_type {};

template <typename E, typename = void>
struct has_engine_constructor : std::false_type {};
template <typename E>
struct has_engine_constructor<E, std::void_t<typename E::Options>>
    : std::is_constructible<E, const World&, int, const FingertipSource&,
                            const typename E::Options&> {};

template <typename E, typename = void>
struct has_engine_reset : std::false_type {};
template <typename E>
struct has_engine_reset<
    E, std::void_t<decltype(std::declval<E&>().reset(std::declval<const BodyState&>(),
                                                     std::declval<const FingertipMotion&>()))>>
    : std::true_type {};

template <typename E, typename = void>
struct has_engine_step : std::false_type {};
template <typename E>
struct has_engine_step<E, std::void_t<decltype(StepStatus(std::declval<E&>().step(0.0))),
                                      decltype(double(std::declval<const E&>().time())),
                                      decltype(long(std::declval<const E&>().steps())),
                                      decltype(double(std::declval<const E&>().lastStepSize()))>>
    : std::true_type {};

/// Whether E has the optional `double depthAtForce(double newtons) const` (see the file's
/// documentation).
template <typename E, typename = void>
struct has_engine_depth_at_force : std::false_type {};
template <typename E>
struct has_engine_depth_at_force<
    E, std::void_t<decltype(double(std::declval<const E&>().depthAtForce(0.0)))>> : std::true_type {
};

template <typename E, typename = void>
struct has_engine_state : std::false_type {};
template <typename E>
struct has_engine_state<E, std::void_t<decltype(BodyState(std::declval<const E&>().body())),
                                       decltype(ContactSummary(std::declval<const E&>().contacts(
                                           std::declval<FingertipFrame*>()))),
                                       decltype(std::declval<E&>().fingertipsChanged())>>
    : std::true_type {};

template <typename E, typename = void>
struct has_multi_part_members : std::false_type {};
template <typename E>
struct has_multi_part_members<
    E,
    std::void_t<decltype(int(std::declval<const E&>().partCount())),
                decltype(std::declval<E&>().reset(std::declval<const std::vector<BodyState>&>(),
                                                  std::declval<const FingertipMotion&>())),
                decltype(BodyState(std::declval<const E&>().body(0))),
                decltype(std::declval<const E&>().contacts(
                    std::declval<std::vector<ContactSummary>&>(), std::declval<FingertipFrame*>())),
                decltype(PartContactSummary(std::declval<const E&>().partContacts()))>>
    : std::true_type {};

/// Whether an engine has the optional `void pose(int part, Mat3&, Vec3&) const`.
template <typename E, typename = void>
struct has_engine_part_pose : std::false_type {};
template <typename E>
struct has_engine_part_pose<E, std::void_t<decltype(std::declval<const E&>().pose(
                                   0, std::declval<Mat3&>(), std::declval<Vec3&>()))>>
    : std::true_type {};
}  // namespace detail

/// Whether E is a physics engine (see the file's documentation for the members).
template <typename E>
struct is_physics_engine
    : std::bool_constant<
          detail::has_engine_options<E>::value && detail::has_engine_name<E>::value &&
          detail::has_engine_constructor<E>::value && detail::has_engine_reset<E>::value &&
          detail::has_engine_step<E>::value && detail::has_engine_state<E>::value> {};
template <typename E>
inline constexpr bool is_physics_engine_v = is_physics_engine<E>::value;

/// Whether E is a physics engine that can hold several parts (the file's documentation).
template <typename E>
struct is_multi_part_engine
    : std::bool_constant<is_physics_engine_v<E> && detail::has_multi_part_members<E>::value> {};
template <typename E>
inline constexpr bool is_multi_part_engine_v = is_multi_part_engine<E>::value;

/// Fails to compile, with a message naming the missing member, unless E is a physics engine.
template <typename E>
constexpr bool checkPhysicsEngine() {
  static_assert(detail::has_engine_options<E>::value,
                "deltaarray: a physics engine needs a default-constructible nested Options type");
  static_assert(detail::has_engine_name<E>::value,
                "deltaarray: a physics engine needs static constexpr const char* kName");
  static_assert(detail::has_engine_constructor<E>::value,
                "deltaarray: a physics engine needs a constructor (const World&, int fingertips, "
                "const FingertipSource&, const Options&)");
  static_assert(detail::has_engine_reset<E>::value,
                "deltaarray: a physics engine needs reset(const BodyState&, const "
                "FingertipMotion&)");
  static_assert(detail::has_engine_step<E>::value,
                "deltaarray: a physics engine needs StepStatus step(double tEnd), double time() "
                "const, long steps() const and double lastStepSize() const");
  static_assert(detail::has_engine_state<E>::value,
                "deltaarray: a physics engine needs BodyState body() const, ContactSummary "
                "contacts(FingertipFrame*) const and void fingertipsChanged()");
  return true;
}

/// Builds engine E once for @p world with @p fingertips still fingertips and discards it: a
/// world (or options) E cannot represent is refused here, with E's named error, before a
/// program starts its rollouts (e.g. in worker threads).
/// @param fingertips number of fingertips (the grid's size).
/// @throws invalid_argument what E's constructor throws (and World::validate()).
template <typename E>
void checkEngineAccepts(const World& world, int fingertips, const typename E::Options& options) {
  static_assert(checkPhysicsEngine<E>());
  class Still final : public FingertipSource {
   public:
    explicit Still(int n) : n_(n) {}
    int fingertipCount() const override { return n_; }
    void fingertips(double, PointMatrix& P, PointMatrix& V) const override {
      P.setZero();
      V.setZero();
    }

   private:
    int n_;
  };
  const Still source(fingertips);
  const E engine(world, fingertips, source, options);
  (void)engine;
}

}  // namespace deltaarray
