#pragma once
/// @file
/// mujoco::Engine: the array's world in MuJoCo (2.2 or later), a physics engine of the plug-in
/// interface of sim/physics_engine.hpp (target deltaarray::mujoco).
///
/// - The object is a free body whose frame sits at the shape's geometric centre (a box geom,
///   or a cylinder geom for a disk; a polygon as one convex mesh geom per piece of its convex
///   partition, geometry/convex_partition.hpp, each piece extruded to the thickness), its
///   centre of mass at ObjectSpec::comOffset with the uniform shape's inertia about it
///   (ObjectSpec::inertia(), set explicitly: never inferred from the geoms).
/// - Each fingertip is a sphere on a body with three slide joints (x, y, z) whose positions
///   *and velocities* are prescribed from the FingertipSource before every force evaluation
///   (EngineOptions::fingertips, FingertipModel::kPrescribedJoints). Not mocap bodies: MuJoCo
///   gives a mocap body no degrees of freedom, so its contact Jacobian is zero and the
///   contact (friction and damping) sees a moving mocap fingertip as standing still; the
///   array carries the object by friction from moving fingertips (measured: the mocap model
///   carries a plate at a fraction of the speed, docs/physics.md). The slide joints carry a
///   large armature so that contact forces do not move them within a step.
/// - Several parts (World::otherParts): one free body per part ("object" for part 0, "part1",
///   ...), each with its own contact mapping (its own weight over its own fingertips; MuJoCo
///   takes a fingertip-part contact's parameters from the part's geom, which has the higher
///   priority), and an explicit <pair> for every two pieces of two parts: World::partContact
///   mapped as the fingertips' (mapContact()), matched at Options::partReferenceLoad and
///   following Hunt-Crossley above it, so that each contact point sinks as deep as the
///   world's law says at any load above that reference (per point: two boxes pressed face to
///   face meet in 6-8 points, each carrying the law, where Simbody's part contact applies it
///   once per face; docs/physics.md, "Several parts").
/// - Contacts: fingertip-part and part-part only (contype/conaffinity and the pairs;
///   fingertips never touch each other), condim 3 (sliding friction, no torsion, as the world has),
///   elliptic cone, the Newton solver, MuJoCo's direct (negative) solref: the world's Hunt-Crossley
///   contact mapped to a linear spring-damper (mapContact(), docs/physics.md "MuJoCo engine") at a
///   small constant impedance, where MuJoCo's soft constraint is that spring-damper. In a
///   world with a fingertip force limit (World::yield) the elastic force follows Hunt-Crossley
///   above the resting load, max(K x, k x^{3/2}) (ContactMapping::huntCrossleyAbove): after
///   MuJoCo's position stage each deeper contact's stiffness row (efc_KBIP) is scaled to that
///   law's secant, so a fingertip at the limit presses with the limit at a physical depth.
/// - Stepping: semi-implicit Euler, one mj_Euler per step() from the forward dynamics
///   computed at the step's start; the fingertips are then put where the source says at the
///   step's end and the forward dynamics (mj_forward, or its stiffened equivalent in a
///   force-limited world) evaluates the new state, so body() and contacts() describe
///   time() exactly. The last step of a tick is shortened to end on it.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/convex_partition.hpp"
#include "deltaarray/geometry/shape_gap.hpp"
#include "deltaarray/mujoco/contact_mapping.hpp"
#include "deltaarray/sim/physics_engine.hpp"
#include "deltaarray/sim/world.hpp"

namespace deltaarray::mujoco {

namespace detail {
/// Serialises MuJoCo's XML compiler: engines are built one per thread (RolloutWorkers), and
/// MuJoCo 2.2 does not document mj_loadXML as thread safe (stepping separate mjData is).
inline std::mutex& compilerMutex() {
  static std::mutex m;
  return m;
}
}  // namespace detail

/// MuJoCo's constraint solvers.
enum class Solver {
  kNewton,  ///< primal Newton (default: converges in a few iterations)
  kCG,      ///< primal conjugate gradient
  kPGS,     ///< dual projected Gauss-Seidel
};

/// How the fingertips enter MuJoCo.
enum class FingertipModel {
  /// Bodies on three slide joints whose positions and velocities are set from the source
  /// before every force evaluation (default): contacts see the fingertips' velocities.
  kPrescribedJoints,
  /// Mocap bodies at the source's positions: MuJoCo's contacts see them motionless (zero
  /// Jacobian), so friction does not carry; kept to measure exactly that.
  kMocap,
};

/// The MuJoCo engine's own knobs (the world has none of them). Defaults chosen by
/// measurement, docs/physics.md "MuJoCo engine".
struct EngineOptions {
  /// Time step, s. The last step of each tick is shortened to end on it.
  double timestep = 5e-4;
  /// Constraint solver.
  Solver solver = Solver::kNewton;
  /// Largest number of solver iterations per step.
  int iterations = 50;
  /// Solver tolerance: MuJoCo stops when the cost's improvement or gradient, scaled by
  /// 1 / (mean inertia x dofs), falls below it. The fingertips' 1e4 kg armature makes that
  /// scale ~5e-7 1/kg, so at 1e-10 Newton stopped after one iteration with 3e-9 N of unbalanced
  /// force on the object (m a != sum f + m g; measured, 11 contacts); at 1e-16 it takes a second
  /// iteration where needed (1.03 per step on a carrying plate, same CPU time) and the balance
  /// holds to 1e-15 N.
  double tolerance = 1e-16;
  /// The contacts' constant impedance d (MuJoCo's solimp dmin = dmax), in [1e-4, 0.9999]
  /// (MuJoCo clamps to that range). As d -> 0 MuJoCo's soft contact becomes the linear
  /// spring-damper of mapContact() (the constraint's "rigid" share d N vanishes for N
  /// contacts); a resting object carries the mapped stiffness at any d.
  double impedance = 1e-4;
  /// Load per contact the stiffness is matched at (mapContact()), N; 0: the object's weight
  /// m g over the fingertips under its footprint at the start of each rollout.
  double referenceLoad = 0.0;
  /// Impact speed the restitution is matched at, m/s: that of a drop from 5 mm.
  double impactSpeed = 0.31321;
  /// Load a part-to-part contact's linear stiffness is matched at, N (> 0); above it the
  /// contact follows the world's Hunt-Crossley law (ContactMapping::huntCrossleyAbove), so
  /// only lighter contacts than this are stiffer than the world's law. Parts touch by their
  /// sides: there is no resting load to match at, as there is for the fingertips.
  double partReferenceLoad = 0.05;
  /// Fingertips as prescribed joints (default) or mocap bodies (see FingertipModel).
  FingertipModel fingertips = FingertipModel::kPrescribedJoints;
  /// Largest fingertip (or object point) travel per step, in fingertip radii, and fewest
  /// steps per fingertip cycle, that reset() accepts a motion for (as Simbody's step cap).
  static constexpr double kStepTravel = 0.25;
  static constexpr double kStepsPerPeriod = 20.0;
  /// Smallest gap between two level parts at the start that reset() accepts, m, unless they
  /// overlap (see reset()).
  static constexpr double kMinPartGap = 1e-6;

  /// The options pose control runs with (a preset, deltaarray/engines/engines.hpp): the
  /// defaults, which meet the pose goals (docs/physics.md, "Cross-engine: `translate` seeds
  /// 1-10 and `pose_control`").
  static EngineOptions poseControl() { return EngineOptions{}; }

  /// The defaults with steps of at most @p maxStepSize s, 0: the defaults (a preset,
  /// deltaarray/engines/engines.hpp): the timestep is fixed, so the smaller of the two.
  /// @throws invalid_argument for a negative or non-finite @p maxStepSize.
  static EngineOptions stepsAtMost(double maxStepSize) {
    checkNonNegative(maxStepSize, "mujoco::EngineOptions::stepsAtMost", "maxStepSize (s)");
    EngineOptions options;
    if (maxStepSize > 0.0 && maxStepSize < options.timestep) options.timestep = maxStepSize;
    return options;
  }

  /// @throws invalid_argument for a timestep not finite and > 0, an unknown solver or
  ///   fingertip model, iterations < 1, a tolerance not finite and > 0, an impedance outside
  ///   [1e-4, 0.9999], a negative or non-finite reference load, or an impact speed not
  ///   finite and > 0, or a part reference load not finite and > 0.
  void validate() const {
    constexpr const char* kWhere = "mujoco::EngineOptions";
    checkPositive(timestep, kWhere, "timestep (s)");
    DELTAARRAY_CHECK(solver == Solver::kNewton || solver == Solver::kCG || solver == Solver::kPGS,
                     kWhere << ": solver must be one of the Solver enumerators (0 to 2), got "
                            << static_cast<int>(solver));
    DELTAARRAY_CHECK(
        fingertips == FingertipModel::kPrescribedJoints || fingertips == FingertipModel::kMocap,
        kWhere << ": fingertips must be one of the FingertipModel enumerators (0 or "
               << "1), got " << static_cast<int>(fingertips));
    DELTAARRAY_CHECK(iterations >= 1, kWhere << ": iterations must be >= 1, got " << iterations);
    checkPositive(tolerance, kWhere, "tolerance");
    checkInRange(impedance, 1e-4, 0.9999, kWhere, "impedance (MuJoCo's solimp d)");
    checkNonNegative(referenceLoad, kWhere, "referenceLoad (N)");
    checkPositive(impactSpeed, kWhere, "impactSpeed (m/s)");
    checkPositive(partReferenceLoad, kWhere, "partReferenceLoad (N)");
  }
};

/// The array's world in MuJoCo: a physics engine (sim/physics_engine.hpp), and one of several
/// parts (is_multi_part_engine). Of the World it builds the parts, the fingertip radius, the
/// contacts, gravity and the applied forces; the tick, base offsets,
/// faults, force limit and termination are the rollout protocol's (they reach the engine
/// through the FingertipSource and fingertipsChanged()). Not thread safe; one per thread.
/// Movable, not copyable.
class Engine {
 public:
  using Options = EngineOptions;
  /// The engine's name on the command line and in summary.json.
  static constexpr const char* kName = "mujoco";

  /// Builds the MuJoCo model (an MJCF document compiled from memory) for @p world with
  /// @p fingertips fingertip spheres following @p source.
  /// @param world the world (validated for @p fingertips deltas).
  /// @param fingertips number of fingertips (> 0; source.fingertipCount()).
  /// @param source fingertip positions and velocities; must outlive the engine.
  /// @param options the engine's knobs (validated).
  /// @throws invalid_argument for an invalid world or options, a fingertip count that is not
  ///   the source's, or a world MuJoCo cannot represent: static friction above dynamic
  ///   friction (MuJoCo has one Coulomb coefficient), or zero gravity with no
  ///   Options::referenceLoad (the contact stiffness is matched at the resting load).
  Engine(const World& world, int fingertips, const FingertipSource& source,
         const Options& options = Options());

  /// Puts the object at @p start at t = 0, the fingertips where the source has them at 0,
  /// and maps the contact for this rollout (Options::referenceLoad 0: the weight over the
  /// fingertips under the start footprint; Hunt-Crossley above that load when the world has
  /// a fingertip force limit).
  /// @throws invalid_argument for a non-finite start, or a motion (or start speed) whose
  ///   travel per step exceeds Options::kStepTravel fingertip radii or whose period has
  ///   fewer than Options::kStepsPerPeriod steps (hint: a smaller timestep).
  void reset(const BodyState& start, const FingertipMotion& motion);

  /// reset() for a world of several parts: part k at @p starts[k]; each part's fingertip
  /// contact is mapped at its own weight over the fingertips under its start.
  /// @throws invalid_argument as reset(), naming the part, unless there is one start per part,
  ///   or for two level parts that start closer than Options::kMinPartGap without
  ///   overlapping (MuJoCo 2.2's box-box test gives them a bogus deep contact).
  void reset(const std::vector<BodyState>& starts, const FingertipMotion& motion);

  /// The number of parts (World::partCount()).
  int partCount() const { return static_cast<int>(parts_.size()); }

  /// One step of Options::timestep, shortened to end on @p tEnd when that is nearer (the
  /// remaining time is split into equal steps, so no sliver step is left).
  /// @returns ok, or not ok with a message when the source gave a non-finite fingertip, the
  ///   state went non-finite or MuJoCo raised a warning (the state is then undefined).
  /// @throws invalid_argument when reset() was never called or @p tEnd <= time().
  StepStatus step(double tEnd);

  /// Time, s.
  double time() const { return time_; }
  /// Steps taken since reset().
  long steps() const { return steps_; }
  /// Length of the last step, s (0 before the first).
  double lastStepSize() const { return lastStep_; }

  /// The object now: pose and velocities of its body origin (the geometric centre), and the
  /// origin's linear acceleration from the forward dynamics at time().
  BodyState body() const { return body(0); }
  /// body() of part @p part. @throws invalid_argument for a part index out of range.
  BodyState body(int part) const;

  /// The fingertip-object contacts now (the constraint forces of the forward dynamics at
  /// time()); with @p frame, also every fingertip's position, force on the object (world),
  /// normal (object -> fingertip), point on the object's surface and depth (allocates).
  /// potentialEnergy is the contact law's elastic energy (ContactMapping::elasticEnergy():
  /// K x^2 / 2 for the linear contact).
  ContactSummary contacts(FingertipFrame* frame = nullptr) const {
    ContactSummary out;
    contactsInto(&out, 1, frame);
    return out;
  }
  /// contacts() of every part: @p perPart[k] is part k's fingertip contacts (resized to
  /// partCount(): allocates only when it grows), @p frame every fingertip's contact with any
  /// part (a fingertip touching two parts: the sum of its forces, the deeper contact's normal,
  /// point and depth).
  void contacts(std::vector<ContactSummary>& perPart, FingertipFrame* frame = nullptr) const {
    perPart.resize(parts_.size());
    contactsInto(perPart.data(), partCount(), frame);
  }
  /// The part-to-part contacts now (none in a world of one part).
  PartContactSummary partContacts() const;

  /// Re-reads the fingertips at time() (the source changed, e.g. a fingertip yielded) and
  /// re-evaluates the forward dynamics there.
  void fingertipsChanged();

  /// The object's rotation world_R_body and origin now (m), exactly as MuJoCo's collision
  /// saw them at time(): the body frame (xmat, xpos), which is a box or cylinder geom's frame
  /// exactly (the geom sits at the body origin: MuJoCo copies the body's frame to it; a
  /// polygon's mesh geoms sit at their pieces' centroids). The optional pose member the
  /// protocol's tunnelling and yield tests use (sim/simulator.hpp, has_engine_pose): body()'s
  /// quaternion, renormalised and turned back into a matrix, differs from it by rounding.
  void pose(Mat3& world_R_body, Vec3& origin) const { pose(0, world_R_body, origin); }
  /// pose() of part @p part (an index in [0, partCount()), unchecked: the protocol's per-step
  /// geometry asks for it).
  void pose(int part, Mat3& world_R_body, Vec3& origin) const {
    const mjData* d = data_.get();
    const std::size_t b = static_cast<std::size_t>(parts_[static_cast<std::size_t>(part)].body);
    for (int r = 0; r < 3; ++r) {
      origin[r] = d->xpos[3 * b + static_cast<std::size_t>(r)];
      for (int c = 0; c < 3; ++c)
        world_R_body(r, c) = d->xmat[9 * b + static_cast<std::size_t>(3 * r + c)];
    }
  }

  /// The penetration at which one contact's elastic force at rest is @p newtons, m: the
  /// inverse of this rollout's contact law (mapping().depthAtForce()). The optional member of
  /// the plug-in interface the rollout protocol yields force-limited fingertips at
  /// (sim/physics_engine.hpp): MuJoCo's law is not the world's Hunt-Crossley below the
  /// resting load, and it is mapped per rollout, so the depth is asked after reset().
  /// @throws invalid_argument before reset(), or unless @p newtons is finite and > 0.
  double depthAtForce(double newtons) const {
    DELTAARRAY_CHECK(ready_,
                     "mujoco::Engine::depthAtForce: call reset() first (the contact "
                     "is mapped per rollout)");
    return parts_.front().mapping.depthAtForce(newtons);
  }

  /// The fingertip contact mapping of the current rollout (after reset()): part 0's.
  const ContactMapping& mapping() const { return parts_.front().mapping; }
  /// The fingertip contact mapping of part @p part in the current rollout (after reset()).
  /// @throws invalid_argument for a part index out of range.
  const ContactMapping& mapping(int part) const {
    checkIndex(part, partCount(), "mujoco::Engine::mapping", "part");
    return parts_[static_cast<std::size_t>(part)].mapping;
  }
  /// The part-to-part contact mapping (Options::partReferenceLoad; after reset() in a world
  /// of several parts).
  const ContactMapping& partMapping() const { return partMapping_; }
  /// The options (validated).
  const Options& options() const { return options_; }
  /// The compiled MuJoCo model (read only: the engine owns it).
  const mjModel* model() const { return model_.get(); }
  /// The MuJoCo data (read only).
  const mjData* data() const { return data_.get(); }
  /// The MJCF document the model was compiled from.
  const std::string& mjcf() const { return mjcf_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };

  /// One part: its body, state addresses, convex pieces and this rollout's contact mapping.
  struct Part {
    ObjectSpec spec;
    int body = -1;
    int qpos = 0, dof = 0;         // of its free joint
    std::vector<Polygon2> pieces;  // a polygon's convex pieces (body frame), else empty
    double boundRadius = 0.0;      // bounding radius about its origin, m
    ContactMapping mapping;        // its fingertip contacts'
  };

  std::string buildMjcf() const;
  /// The MJCF body of part @p k.
  void writePart(std::ostringstream& x, int k) const;
  /// contacts() of parts [0, @p count) into @p out, and @p frame over every part.
  void contactsInto(ContactSummary* out, int count, FingertipFrame* frame) const;
  /// Maps part @p k's fingertip contact at its start (@p R, @p p) and writes its geoms' and
  /// the part-to-part pairs' parameters into the model.
  void mapPart(int k, const Mat3& R, const Vec3& p);
  /// MuJoCo's forward dynamics at the current state: mj_forward, or, when the contact
  /// stiffens (ContactMapping::stiffens()), its position stage, then every contact deeper
  /// than the reference depth given its law's secant stiffness, then the rest of mj_forward.
  void forward();
  /// Writes the source's fingertips at @p t into the MuJoCo state; false (and nothing
  /// written) when they are not finite.
  bool applyFingertips(double t);
  /// Number of MuJoCo warnings raised so far.
  long warningCount() const {
    long n = 0;
    for (int i = 0; i < mjNWARNING; ++i)
      n += data_->warning[i].number;
    return n;
  }
  /// Number of fingertips (at P_) the object, with orientation @p R and origin @p p, would
  /// rest on: those whose sphere reaches the footprint and whose top lies within the
  /// Hunt-Crossley depth of the weight shared among them, (m g / N / k)^{2/3}, of the highest
  /// such top.
  int supportingFingertips(const ObjectSpec& o, const Mat3& R, const Vec3& p) const;
  /// Finite part states (qpos, qvel) and, with @p acceleration, qacc.
  bool objectFinite(bool acceleration) const;
  /// Whether @p b is level (turned about z only).
  static bool level(const BodyState& b) {
    const Eigen::Quaterniond q = b.orientation.normalized();
    return q.x() == 0.0 && q.y() == 0.0;
  }
  /// The heading and centre of a level @p b.
  static Pose2 planarPose(const BodyState& b) {
    const Eigen::Quaterniond q = b.orientation.normalized();
    return Pose2(b.position.head<2>(), 2.0 * std::atan2(q.z(), q.w()));
  }
  /// The contact law of a contact between @p geom1 and @p geom2: the part-to-part mapping, or
  /// the fingertip mapping of the part it touches.
  const ContactMapping& lawOf(int geom1, int geom2) const {
    const int p1 = geomPart_[static_cast<std::size_t>(geom1)];
    const int p2 = geomPart_[static_cast<std::size_t>(geom2)];
    if (p1 >= 0 && p2 >= 0) return partMapping_;
    return parts_[static_cast<std::size_t>(std::max(p1, p2))].mapping;
  }

  World world_;
  int fingertips_;
  const FingertipSource* source_;
  Options options_;
  std::string mjcf_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::vector<Part> parts_;                       // part k: World::part(k)
  std::vector<PlanarShape> gapShapes_;            // their footprints (reset()'s gap check)
  ContactMapping partMapping_;                    // part-to-part contacts'
  std::vector<int> tipQpos_, tipDof_, tipMocap_;  // per fingertip: first of x, y, z
  std::vector<int> geomTip_;                      // per geom: fingertip index, -1: none
  std::vector<int> geomPart_;                     // per geom: part index, -1: none
  // Per part and fingertip (part-major): counted by contacts().
  mutable std::vector<unsigned char> touched_;
  mutable PointMatrix P_, V_;
  double time_ = 0.0;
  double lastStep_ = 0.0;
  long steps_ = 0;
  bool ready_ = false;
};

// ---- definitions ------------------------------------------------------------------------

inline Engine::Engine(const World& world, int fingertips, const FingertipSource& source,
                      const Options& options)
    : world_(world), fingertips_(fingertips), source_(&source), options_(options) {
  constexpr const char* kWhere = "mujoco::Engine";
  DELTAARRAY_CHECK(fingertips > 0, kWhere << ": fingertips must be > 0, got " << fingertips);
  DELTAARRAY_CHECK(source.fingertipCount() == fingertips,
                   kWhere << ": the source has " << source.fingertipCount()
                          << " fingertips, expected " << fingertips);
  world_.validate(fingertips);
  options_.validate();
  for (const auto& [name, contact] :
       {std::pair<const char*, const ContactModel*>{"fingertip", &world_.contact},
        {"part-to-part", &world_.partContact}}) {
    DELTAARRAY_CHECK(contact->staticFriction == contact->dynamicFriction,
                     kWhere << ": MuJoCo has one Coulomb friction coefficient, so the world's "
                            << name << " static friction (" << contact->staticFriction
                            << ") must equal its dynamic friction (" << contact->dynamicFriction
                            << ")");
    if (world_.partCount() == 1) break;  // no part-to-part contact to build
  }
  DELTAARRAY_CHECK(world_.gravity > 0.0 || options_.referenceLoad > 0.0,
                   kWhere << ": with zero gravity nothing rests on the fingertips to match the "
                          << "contact stiffness at (hint: set Options::referenceLoad, N per "
                          << "contact)");
  parts_.resize(static_cast<std::size_t>(world_.partCount()));
  for (int k = 0; k < world_.partCount(); ++k) {
    Part& part = parts_[static_cast<std::size_t>(k)];
    part.spec = world_.part(k);
    part.boundRadius = std::hypot(part.spec.footprintCircumradius(), 0.5 * part.spec.thickness);
    // MuJoCo collides a sphere with a mesh through the mesh's convex hull: a polygon goes in
    // as its convex pieces.
    if (part.spec.shape == ObjectShape::kPolygon)
      part.pieces = convexPartition(*part.spec.planarShape);
  }
  if (world_.partCount() > 1)
    for (const Part& part : parts_)
      gapShapes_.push_back(part.spec.footprintShape());
  P_.setZero(fingertips_, 3);
  V_.setZero(fingertips_, 3);

  mjcf_ = buildMjcf();
  // Compile from memory: one file in a virtual file system (about 2 MB: on the heap).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(mjcf_.size());
  DELTAARRAY_CHECK(mj_makeEmptyFileVFS(vfs.get(), "deltaarray.xml", size) == 0,
                   kWhere << ": MuJoCo's virtual file system refused the model");
  const int file = mj_findFileVFS(vfs.get(), "deltaarray.xml");
  std::memcpy(vfs->filedata[file], mjcf_.data(), mjcf_.size());
  char error[1000] = "";
  {
    const std::lock_guard<std::mutex> lock(detail::compilerMutex());
    model_.reset(mj_loadXML("deltaarray.xml", vfs.get(), error, sizeof(error)));
  }
  mj_deleteVFS(vfs.get());
  DELTAARRAY_CHECK(model_ != nullptr, kWhere << ": MuJoCo did not compile the model: " << error);
  data_.reset(mj_makeData(model_.get()));
  DELTAARRAY_CHECK(data_ != nullptr, kWhere << ": MuJoCo could not allocate its data");

  const mjModel* m = model_.get();
  geomPart_.assign(static_cast<std::size_t>(m->ngeom), -1);
  for (int k = 0; k < partCount(); ++k) {
    Part& part = parts_[static_cast<std::size_t>(k)];
    const std::string name = k == 0 ? "object" : "part" + std::to_string(k);
    part.body = mj_name2id(m, mjOBJ_BODY, name.c_str());
    const int freeJoint = m->body_jntadr[part.body];
    part.qpos = m->jnt_qposadr[freeJoint];
    part.dof = m->jnt_dofadr[freeJoint];
    for (int g = 0; g < m->body_geomnum[part.body]; ++g)
      geomPart_[static_cast<std::size_t>(m->body_geomadr[part.body] + g)] = k;
  }
  tipQpos_.assign(static_cast<std::size_t>(fingertips_), -1);
  tipDof_.assign(static_cast<std::size_t>(fingertips_), -1);
  tipMocap_.assign(static_cast<std::size_t>(fingertips_), -1);
  geomTip_.assign(static_cast<std::size_t>(m->ngeom), -1);
  touched_.assign(static_cast<std::size_t>(fingertips_) * parts_.size(), 0);
  for (int i = 0; i < fingertips_; ++i) {
    const std::string name = "tip" + std::to_string(i);
    const int b = mj_name2id(m, mjOBJ_BODY, name.c_str());
    geomTip_[static_cast<std::size_t>(m->body_geomadr[b])] = i;
    if (options_.fingertips == FingertipModel::kMocap) {
      tipMocap_[static_cast<std::size_t>(i)] = m->body_mocapid[b];
    } else {
      const int j = m->body_jntadr[b];  // x, then y and z
      tipQpos_[static_cast<std::size_t>(i)] = m->jnt_qposadr[j];
      tipDof_[static_cast<std::size_t>(i)] = m->jnt_dofadr[j];
    }
  }
}

inline std::string Engine::buildMjcf() const {
  const double mu = world_.contact.dynamicFriction;
  const double muParts = world_.partContact.dynamicFriction;
  // Frictionless contacts need no tangential rows.
  const int condim = mu > 0.0 ? 3 : 1;
  const int condimParts = muParts > 0.0 ? 3 : 1;
  // One contact per fingertip and part geom at most (sphere-box, sphere-cylinder and
  // sphere-convex mesh give one), and a fingertip meets at most two parts at once (two parts
  // side by side); up to 8 per pair of part geoms (box-box; MPR gives one). The bound sizes
  // MuJoCo's stack: at a fingertip and part geom each for 8 nine-cell plates on 16x16 (2048
  // contacts) mj_makeData allocated and cleared 2.3 GB (measured; 366 MB with this bound).
  int partGeoms = 0, mostGeoms = 0, pairs = 0;
  for (std::size_t a = 0; a < parts_.size(); ++a) {
    const int ga = std::max(1, static_cast<int>(parts_[a].pieces.size()));
    for (std::size_t b = a + 1; b < parts_.size(); ++b)
      pairs += ga * std::max(1, static_cast<int>(parts_[b].pieces.size()));
    partGeoms += ga;
    mostGeoms = std::max(mostGeoms, ga);
  }
  const int tipContacts = fingertips_ * std::min(partGeoms, 2 * mostGeoms);
  const int contactCapacity = tipContacts + 8 * pairs;
  std::ostringstream x;
  x.precision(17);
  // solref/solimp/impratio are placeholders: reset() writes the mapped values.
  x << "<mujoco model=\"deltaarray\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << options_.timestep << "\" gravity=\"0 0 " << -world_.gravity
    << "\" integrator=\"Euler\" cone=\"elliptic\" solver=\""
    << (options_.solver == Solver::kNewton ? "Newton"
                                           : (options_.solver == Solver::kCG ? "CG" : "PGS"))
    << "\" iterations=\"" << options_.iterations << "\" tolerance=\"" << options_.tolerance
    << "\"/>\n"
    << "  <size nconmax=\"" << contactCapacity << "\" njmax=\""
    << condim * tipContacts + condimParts * 8 * pairs << "\"/>\n"
    << "  <default><geom margin=\"0\" condim=\"" << condim << "\" friction=\"" << mu
    << " 0 0\" solmix=\"1\"/></default>\n"
    << "\"/>\n";
  // A polygon's pieces: prisms of the piece's outline at z = -+ thickness / 2 (body frame).
  bool meshes = false;
  for (const Part& part : parts_)
    meshes = meshes || !part.pieces.empty();
  if (meshes) {
    x << "  <asset>\n";
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      const Part& part = parts_[k];
      for (std::size_t q = 0; q < part.pieces.size(); ++q) {
        x << "    <mesh name=\"" << (k == 0 ? "" : "part" + std::to_string(k)) << "piece" << q
          << "\" vertex=\"";
        for (const double z : {-0.5 * part.spec.thickness, 0.5 * part.spec.thickness})
          for (Eigen::Index v = 0; v < part.pieces[q].cols(); ++v)
            x << part.pieces[q](0, v) << " " << part.pieces[q](1, v) << " " << z << " ";
        x << "\"/>\n";
      }
    }
    x << "  </asset>\n";
  }
  x << "  <worldbody>\n";
  for (int k = 0; k < partCount(); ++k)
    writePart(x, k);
  // Fingertip bodies: light, on slide joints of large armature (contact forces do not move
  // them within a step: 1e4 kg against the object's grams), or mocap.
  for (int i = 0; i < fingertips_; ++i) {
    x << "    <body name=\"tip" << i << "\"";
    if (options_.fingertips == FingertipModel::kMocap) {
      x << " mocap=\"true\">\n";
    } else {
      x << ">\n";
      for (const char* axis : {"1 0 0", "0 1 0", "0 0 1"})
        x << "      <joint type=\"slide\" axis=\"" << axis << "\" armature=\"1e4\"/>\n";
      x << "      <inertial pos=\"0 0 0\" mass=\"1e-3\" diaginertia=\"1e-9 1e-9 1e-9\"/>\n";
    }
    x << "      <geom type=\"sphere\" size=\"" << world_.fingertipRadius
      << "\" contype=\"1\" conaffinity=\"0\"/>\n    </body>\n";
  }
  x << "  </worldbody>\n";
  // Part-to-part contacts: an explicit pair for every two geoms of two parts (the parts'
  // geoms do not collide dynamically: contype 0). Its parameters are reset()'s.
  if (pairs > 0) {
    x << "  <contact>\n";
    for (std::size_t a = 0; a < parts_.size(); ++a)
      for (std::size_t b = a + 1; b < parts_.size(); ++b)
        for (std::size_t ga = 0; ga < std::max<std::size_t>(1, parts_[a].pieces.size()); ++ga)
          for (std::size_t gb = 0; gb < std::max<std::size_t>(1, parts_[b].pieces.size()); ++gb)
            x << "    <pair geom1=\"p" << a << "g" << ga << "\" geom2=\"p" << b << "g" << gb
              << "\" condim=\"" << condimParts << "\" friction=\"" << muParts << " " << muParts
              << " 0 0 0\"/>\n";
    x << "  </contact>\n";
  }
  x << "</mujoco>\n";
  return x.str();
}

inline void Engine::writePart(std::ostringstream& x, int k) const {
  const Part& part = parts_[static_cast<std::size_t>(k)];
  const ObjectSpec& o = part.spec;
  // The inertia about the centre of mass, body axes: fullinertia (Ixx Iyy Izz Ixy Ixz Iyz)
  // carries a polygon's products of inertia (MuJoCo diagonalises it itself).
  const Mat3 I = o.inertia();
  x << "    <body name=\"" << (k == 0 ? std::string("object") : "part" + std::to_string(k))
    << "\">\n"
    << "      <freejoint/>\n"
    << "      <inertial pos=\"" << o.comOffset.x() << " " << o.comOffset.y() << " "
    << o.comOffset.z() << "\" mass=\"" << o.mass << "\" fullinertia=\"" << I(0, 0) << " " << I(1, 1)
    << " " << I(2, 2) << " " << I(0, 1) << " " << I(0, 2) << " " << I(1, 2) << "\"/>\n";
  // A part collides with fingertips only (contype 0, conaffinity 1), and with other parts
  // through the explicit pairs; fingertips (contype 1, conaffinity 0) never with each other.
  // Priority 1 over the fingertips' 0: a fingertip contact takes the part's parameters (each
  // part has its own mapping, reset()).
  std::ostringstream tail;
  tail << " contype=\"0\" conaffinity=\"1\" priority=\"1\"/>\n";
  auto name = [&](std::size_t g) {
    return " name=\"p" + std::to_string(k) + "g" + std::to_string(g) + "\"";
  };
  if (o.shape == ObjectShape::kCuboid) {
    x << "      <geom" << name(0) << " type=\"box\" size=\"" << 0.5 * o.sizeX << " "
      << 0.5 * o.sizeY << " " << 0.5 * o.thickness << "\"" << tail.str();
  } else if (o.shape == ObjectShape::kDisk) {
    x << "      <geom" << name(0) << " type=\"cylinder\" size=\"" << o.radius() << " "
      << 0.5 * o.thickness << "\"" << tail.str();
  } else {
    for (std::size_t q = 0; q < part.pieces.size(); ++q)
      x << "      <geom" << name(q) << " type=\"mesh\" mesh=\""
        << (k == 0 ? "" : "part" + std::to_string(k)) << "piece" << q << "\"" << tail.str();
  }
  x << "    </body>\n";
}

inline bool Engine::applyFingertips(double t) {
  source_->fingertips(t, P_, V_);
  if (!P_.allFinite() || !V_.allFinite()) return false;
  mjData* d = data_.get();
  for (int i = 0; i < fingertips_; ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    if (options_.fingertips == FingertipModel::kMocap) {
      for (int k = 0; k < 3; ++k)
        d->mocap_pos[3 * tipMocap_[s] + k] = P_(i, k);
    } else {
      for (int k = 0; k < 3; ++k) {
        d->qpos[tipQpos_[s] + k] = P_(i, k);
        d->qvel[tipDof_[s] + k] = V_(i, k);
      }
    }
  }
  return true;
}

inline bool Engine::objectFinite(bool acceleration) const {
  const mjData* d = data_.get();
  for (const Part& part : parts_) {
    for (int k = 0; k < 7; ++k)
      if (!std::isfinite(d->qpos[part.qpos + k])) return false;
    for (int k = 0; k < 6; ++k) {
      if (!std::isfinite(d->qvel[part.dof + k])) return false;
      if (acceleration && !std::isfinite(d->qacc[part.dof + k])) return false;
    }
  }
  return true;
}

inline int Engine::supportingFingertips(const ObjectSpec& o, const Mat3& R, const Vec3& p) const {
  const double r = world_.fingertipRadius;
  const double weight = world_.gravity > 0.0 ? o.mass * world_.gravity : options_.referenceLoad;
  const double k = world_.contact.stiffness;
  // Height of fingertip i's top over the footprint, object frame; -infinity: not under it.
  auto top = [&](int i) {
    const Vec3 local = R.transpose() * (P_.row(i).transpose() - p);
    const double horiz = std::max(0.0, -o.footprintSignedDistanceLocal(local.head<2>()));
    if (horiz >= r) return -std::numeric_limits<double>::infinity();
    return local.z() + std::sqrt(r * r - horiz * horiz);
  };
  double highest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < fingertips_; ++i)
    highest = std::max(highest, top(i));
  if (!std::isfinite(highest)) return 0;
  auto within = [&](double depth) {
    int count = 0;
    for (int i = 0; i < fingertips_; ++i)
      if (top(i) >= highest - depth) ++count;
    return count;
  };
  // A contact at rest sinks less than one fingertip carrying the whole weight: an upper
  // bound on the count. Then the fixed point: the fingertips within the Hunt-Crossley depth
  // of the weight shared among them (a few rounds; it settles in one or two).
  int count = within(std::pow(weight / k, 2.0 / 3.0));
  for (int round = 0; round < 8 && count > 0; ++round) {
    const int next = within(std::pow(weight / count / k, 2.0 / 3.0));
    if (next == count) break;
    count = next;
  }
  return count;
}

inline void Engine::reset(const BodyState& start, const FingertipMotion& motion) {
  DELTAARRAY_CHECK(partCount() == 1, "mujoco::Engine::reset: this world has "
                                         << partCount()
                                         << " parts: give one start per part (the vector form)");
  reset(std::vector<BodyState>{start}, motion);
}

inline void Engine::mapPart(int k, const Mat3& R, const Vec3& p) {
  Part& part = parts_[static_cast<std::size_t>(k)];
  const ObjectSpec& o = part.spec;
  // The contact mapping: the weight over the fingertips it would rest on from this start
  // (supportingFingertips()).
  const int under = std::max(1, supportingFingertips(o, R, p));
  const double load =
      options_.referenceLoad > 0.0 ? options_.referenceLoad : o.mass * world_.gravity / under;
  // With a force limit the contact must carry it at a physical depth: a linear contact
  // matched at the resting load holds a fraction (f0 / F)^{1/3} of the limit at its
  // Hunt-Crossley depth (3.2 N of 20 N, docs/physics.md "MuJoCo engine"), so the elastic
  // force follows Hunt-Crossley above the resting load. Without one the contact stays linear.
  part.mapping = mapContact(world_.contact, load, o.mass / under, options_.impactSpeed,
                            world_.yield.limited());

  mjModel* m = model_.get();
  // MuJoCo's direct solref (-S, -B) at constant impedance d gives a contact whose force at
  // rest is (S x + B xdot) / ((1 - d) A), A the constraint's approximate inverse mass
  // (efc_diagApprox: the two bodies' translational invweight0); choose S and B so that this
  // is K x + C xdot.
  const double dImp = options_.impedance;
  const mjtNum imp[mjNIMP] = {dImp, dImp, 1e-3, 0.5, 2.0};
  const int tipBody = m->geom_bodyid[m->body_geomadr[mj_name2id(m, mjOBJ_BODY, "tip0")]];
  const double A = m->body_invweight0[2 * part.body] + m->body_invweight0[2 * tipBody];
  const double S = part.mapping.stiffness * (1.0 - dImp) * A;
  const double B = part.mapping.damping * (1.0 - dImp) * A;
  for (int g = 0; g < m->ngeom; ++g) {
    // The part's own geoms; part 0's mapping also goes to the fingertips' (unused: a part's
    // geom has the priority).
    const int owner = geomPart_[static_cast<std::size_t>(g)];
    if (owner != k && !(k == 0 && owner < 0)) continue;
    m->geom_solref[mjNREF * g] = -S;
    m->geom_solref[mjNREF * g + 1] = -B;
    for (int q = 0; q < mjNIMP; ++q)
      m->geom_solimp[mjNIMP * g + q] = imp[q];
  }
}

inline void Engine::reset(const std::vector<BodyState>& starts, const FingertipMotion& motion) {
  constexpr const char* kWhere = "mujoco::Engine::reset";
  DELTAARRAY_CHECK(
      static_cast<int>(starts.size()) == partCount(),
      kWhere << ": expected one start per part (" << partCount() << "), got " << starts.size());
  checkNonNegative(motion.peakSpeed, kWhere, "motion.peakSpeed (m/s)");
  const double h = options_.timestep;
  const double travel = Options::kStepTravel * world_.fingertipRadius;
  for (int k = 0; k < partCount(); ++k) {
    const BodyState& start = starts[static_cast<std::size_t>(k)];
    // The one-part messages stay as they were; several parts name the part.
    const std::string what = partCount() == 1 ? "start" : "starts[" + std::to_string(k) + "]";
    checkAllFinite(start.position, kWhere, (what + ".position (m)").c_str());
    checkAllFinite(start.orientation.coeffs(), kWhere, (what + ".orientation").c_str());
    DELTAARRAY_CHECK(start.orientation.norm() > 0.5,
                     kWhere << ": " << what << ".orientation must be a unit quaternion, got norm "
                            << start.orientation.norm());
    checkAllFinite(start.linearVelocity, kWhere, (what + ".linearVelocity (m/s)").c_str());
    checkAllFinite(start.angularVelocity, kWhere, (what + ".angularVelocity (rad/s)").c_str());
    const double speed =
        motion.peakSpeed + start.linearVelocity.norm() +
        start.angularVelocity.norm() * parts_[static_cast<std::size_t>(k)].boundRadius;
    DELTAARRAY_CHECK(
        speed * h <= travel,
        kWhere << ": the fingertips (peak " << motion.peakSpeed << " m/s) and "
               << (partCount() == 1 ? "the object's" : "part " + std::to_string(k) + "'s")
               << " start (" << speed - motion.peakSpeed << " m/s at its edge) move " << speed * h
               << " m per step of " << h << " s, more than " << Options::kStepTravel
               << " fingertip radii (" << travel << " m) (hint: a smaller Options::timestep)");
  }
  if (motion.period) {
    checkPositive(*motion.period, kWhere, "motion.period (s)");
    DELTAARRAY_CHECK(*motion.period >= Options::kStepsPerPeriod * h,
                     kWhere << ": a fingertip cycle of " << *motion.period << " s needs at least "
                            << Options::kStepsPerPeriod << " steps, got steps of " << h
                            << " s (hint: a smaller Options::timestep)");
  }
  // Two level parts whose sides touch within rounding (the starts of parts placed side by side)
  // get a bogus contact from MuJoCo 2.2's box-box test: an 85 and a 50 mm square placed
  // exactly touching overlap by about 1e-17 m after one step and are given a 46 mm deep contact
  // that throws them apart at 16 m/s; 0.1 um into each other they meet as they should
  // (measured). So level starts must be at least kMinPartGap apart.
  for (int a = 0; a < partCount(); ++a)
    for (int b = a + 1; b < partCount(); ++b) {
      const BodyState &sa = starts[static_cast<std::size_t>(a)],
                      &sb = starts[static_cast<std::size_t>(b)];
      if (!level(sa) || !level(sb)) continue;
      const ShapeGap gap = shapeGap(gapShapes_[static_cast<std::size_t>(a)], planarPose(sa),
                                    gapShapes_[static_cast<std::size_t>(b)], planarPose(sb));
      DELTAARRAY_CHECK(gap.overlap || gap.distance >= Options::kMinPartGap,
                       kWhere << ": parts " << a << " and " << b << " start " << gap.distance
                              << " m apart, closer than " << Options::kMinPartGap
                              << " m without overlapping (hint: start them at least 1 um apart: "
                                 "MuJoCo 2.2's box-box test gives parts that touch within "
                                 "rounding a bogus deep contact)");
    }
  source_->fingertips(0.0, P_, V_);
  checkAllFinite(P_, kWhere, "the source's fingertip positions at t = 0 (m)");
  checkAllFinite(V_, kWhere, "the source's fingertip velocities at t = 0 (m/s)");

  mjModel* m = model_.get();
  for (int k = 0; k < partCount(); ++k) {
    const BodyState& start = starts[static_cast<std::size_t>(k)];
    mapPart(k, start.orientation.normalized().toRotationMatrix(), start.position);
  }
  const ContactMapping& tips = parts_.front().mapping;
  // Friction rows share the normal's damping b and have R / impratio: below the cone their
  // force is C impratio v_t, which matches the world's slope 2 mu f0 / v_tr (part 0's: the
  // option is one for every contact).
  m->opt.impratio = tips.frictionSlope > 0.0 ? tips.frictionSlope / tips.damping : 1.0;
  m->opt.timestep = h;
  if (m->npair > 0) {
    // Part to part: the world's law between two parts, matched at the reference load, with
    // Hunt-Crossley above it; the restitution matched for half the lightest part's mass (two
    // such parts' reduced mass), one mapping for every pair.
    double lightest = std::numeric_limits<double>::infinity();
    for (const Part& part : parts_)
      lightest = std::min(lightest, part.spec.mass);
    partMapping_ = mapContact(world_.partContact, options_.partReferenceLoad, 0.5 * lightest,
                              options_.impactSpeed, true);
    const double dImp = options_.impedance;
    const mjtNum imp[mjNIMP] = {dImp, dImp, 1e-3, 0.5, 2.0};
    for (int q = 0; q < m->npair; ++q) {
      const double A = m->body_invweight0[2 * m->geom_bodyid[m->pair_geom1[q]]] +
                       m->body_invweight0[2 * m->geom_bodyid[m->pair_geom2[q]]];
      m->pair_solref[mjNREF * q] = -partMapping_.stiffness * (1.0 - dImp) * A;
      m->pair_solref[mjNREF * q + 1] = -partMapping_.damping * (1.0 - dImp) * A;
      for (int i = 0; i < mjNIMP; ++i)
        m->pair_solimp[mjNIMP * q + i] = imp[i];
    }
  }

  mjData* d = data_.get();
  mj_resetData(m, d);
  for (int k = 0; k < partCount(); ++k) {
    const BodyState& start = starts[static_cast<std::size_t>(k)];
    const Part& part = parts_[static_cast<std::size_t>(k)];
    const Eigen::Quaterniond q = start.orientation.normalized();
    for (int c = 0; c < 3; ++c)
      d->qpos[part.qpos + c] = start.position[c];
    d->qpos[part.qpos + 3] = q.w();
    d->qpos[part.qpos + 4] = q.x();
    d->qpos[part.qpos + 5] = q.y();
    d->qpos[part.qpos + 6] = q.z();
    // Free joint: linear velocity of the origin in the world frame, angular in the body frame.
    const Vec3 wLocal = q.toRotationMatrix().transpose() * start.angularVelocity;
    for (int c = 0; c < 3; ++c) {
      d->qvel[part.dof + c] = start.linearVelocity[c];
      d->qvel[part.dof + 3 + c] = wLocal[c];
    }
    // At the centre of mass (xfrc_applied acts there), constant over the rollout.
    if (!world_.appliedForces.empty())
      for (int c = 0; c < 3; ++c)
        d->xfrc_applied[6 * part.body + c] = world_.appliedForces[static_cast<std::size_t>(k)][c];
  }
  time_ = 0.0;
  d->time = 0.0;
  applyFingertips(0.0);  // finite: checked above
  forward();
  steps_ = 0;
  lastStep_ = 0.0;
  ready_ = true;
}
inline StepStatus Engine::step(double tEnd) {
  constexpr const char* kWhere = "mujoco::Engine::step";
  DELTAARRAY_CHECK(ready_, kWhere << ": call reset() before stepping");
  DELTAARRAY_CHECK(
      std::isfinite(tEnd) && tEnd > time_,
      kWhere << ": tEnd must be finite and after time() = " << time_ << ", got " << tEnd);
  mjModel* m = model_.get();
  mjData* d = data_.get();
  const long warnings = warningCount();
  // Split what is left into equal steps of at most the timestep: the tick ends on tEnd with
  // no sliver step. 1e-9: a remainder a rounding error above n steps is still n.
  const double remaining = tEnd - time_;
  const double n = std::max(1.0, std::ceil(remaining / options_.timestep - 1e-9));
  const double h = remaining / n;
  m->opt.timestep = h;
  // Integrates qvel and qpos with the accelerations of the forward dynamics at time_.
  mj_Euler(m, d);
  m->opt.timestep = options_.timestep;
  const double t = n == 1.0 ? tEnd : time_ + h;
  time_ = t;
  d->time = t;
  lastStep_ = h;
  ++steps_;
  if (!objectFinite(false)) return {false, "non-finite object state after a MuJoCo step"};
  if (!applyFingertips(t)) {
    std::ostringstream why;
    why << "the fingertip source gave a non-finite position or velocity at t = " << t << " s";
    return {false, why.str()};
  }
  forward();
  if (!objectFinite(true)) return {false, "non-finite object acceleration after a MuJoCo step"};
  if (warningCount() != warnings) {
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d->warning[i].number > 0)
        return {false, std::string("MuJoCo warning ") + std::to_string(i) + " (mjtWarning)"};
    }
  }
  return {};
}

inline BodyState Engine::body(int part) const {
  checkIndex(part, partCount(), "mujoco::Engine::body", "part");
  const Part& p = parts_[static_cast<std::size_t>(part)];
  const mjData* d = data_.get();
  BodyState s;
  for (int k = 0; k < 3; ++k)
    s.position[k] = d->qpos[p.qpos + k];
  s.orientation = Eigen::Quaterniond(d->qpos[p.qpos + 3], d->qpos[p.qpos + 4], d->qpos[p.qpos + 5],
                                     d->qpos[p.qpos + 6]);
  s.orientation.normalize();
  const Vec3 wLocal(d->qvel[p.dof + 3], d->qvel[p.dof + 4], d->qvel[p.dof + 5]);
  for (int k = 0; k < 3; ++k) {
    s.linearVelocity[k] = d->qvel[p.dof + k];
    // The free joint's translational velocity is d/dt of the origin's world position, so
    // its acceleration is the origin's.
    s.linearAcceleration[k] = d->qacc[p.dof + k];
  }
  s.angularVelocity = s.orientation.toRotationMatrix() * wLocal;
  return s;
}

inline void Engine::contactsInto(ContactSummary* out, int count, FingertipFrame* frame) const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  for (int k = 0; k < count; ++k)
    out[k] = ContactSummary{};
  if (frame) {
    *frame = FingertipFrame::zero(fingertips_, time_);
    source_->fingertips(time_, P_, V_);
    frame->positions = P_;
  }
  std::fill(touched_.begin(), touched_.end(), 0);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const double depth = -con.dist;
    if (!(depth > 0.0) || con.efc_address < 0) continue;
    const bool objectSecond = geomTip_[static_cast<std::size_t>(con.geom1)] >= 0;
    const int tip = geomTip_[static_cast<std::size_t>(objectSecond ? con.geom1 : con.geom2)];
    if (tip < 0) continue;  // part to part
    const int k = geomPart_[static_cast<std::size_t>(objectSecond ? con.geom2 : con.geom1)];
    if (k >= count && !frame) continue;
    mjtNum local[6];
    mj_contactForce(m, d, c, local);
    // The force on geom2 in the contact frame (rows: normal from geom1 to geom2, tangents).
    Vec3 f = Vec3::Zero();
    for (int r = 0; r < 3; ++r)
      f += local[r] * Vec3(con.frame[3 * r], con.frame[3 * r + 1], con.frame[3 * r + 2]);
    const Vec3 n12(con.frame[0], con.frame[1], con.frame[2]);
    if (!objectSecond) f = -f;
    const Vec3 normal = objectSecond ? Vec3(-n12) : n12;  // object -> fingertip
    const Vec3 pos(con.pos[0], con.pos[1], con.pos[2]);   // midway between the surfaces
    if (k < count) {
      const Part& part = parts_[static_cast<std::size_t>(k)];
      ContactSummary& s = out[k];
      const Vec3 origin(d->qpos[part.qpos], d->qpos[part.qpos + 1], d->qpos[part.qpos + 2]);
      s.force += f;
      s.torque += (pos - origin).cross(f);
      // A fingertip counts once per part, however many of a polygon's pieces it touches.
      unsigned char& seen =
          touched_[static_cast<std::size_t>(k) * static_cast<std::size_t>(fingertips_) +
                   static_cast<std::size_t>(tip)];
      s.contacts += seen == 0;
      seen = 1;
      s.normalForce += local[0];
      s.maxPenetration = std::max(s.maxPenetration, depth);
      s.potentialEnergy += part.mapping.elasticEnergy(depth);
    }
    // A fingertip over the edge between two of a polygon's pieces (or two parts) touches
    // both: its force is their sum, its normal, point and depth the deeper contact's.
    if (frame) {
      frame->forces.row(tip) += f.transpose();
      if (depth > frame->depths[tip]) {
        frame->normals.row(tip) = normal.transpose();
        frame->points.row(tip) = (pos + 0.5 * depth * normal).transpose();
        frame->depths[tip] = depth;
      }
    }
  }
}

inline PartContactSummary Engine::partContacts() const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  PartContactSummary out;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const double depth = -con.dist;
    if (!(depth > 0.0) || con.efc_address < 0) continue;
    if (geomPart_[static_cast<std::size_t>(con.geom1)] < 0 ||
        geomPart_[static_cast<std::size_t>(con.geom2)] < 0)
      continue;
    mjtNum local[6];
    mj_contactForce(m, d, c, local);
    ++out.contacts;
    out.normalForce += local[0];
    out.maxPenetration = std::max(out.maxPenetration, depth);
  }
  return out;
}

inline void Engine::fingertipsChanged() {
  DELTAARRAY_CHECK(ready_, "mujoco::Engine::fingertipsChanged: call reset() first");
  // A non-finite answer leaves the last fingertips; the next step() reports it.
  if (applyFingertips(time_)) forward();
}

inline void Engine::forward() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  bool stiffens = partMapping_.stiffens() && m->npair > 0;
  for (const Part& part : parts_)
    stiffens = stiffens || part.mapping.stiffens();
  if (!stiffens) {
    mj_forward(m, d);
    return;
  }
  // mj_forward is the position stage (mj_fwdPosition, mj_sensorPos; energy is not enabled)
  // followed by mj_forwardSkip(mjSTAGE_POS). The position stage builds each constraint row's
  // stiffness, damping and impedance (efc_KBIP); the velocity stage turns them into the
  // reference acceleration aref = -B v - K I r, and the solver's force at rest is
  // aref / efc_R. Scaling a normal row's K by s scales its elastic force by s and nothing
  // else (R and I do not depend on K), so each contact deeper than its law's x0 gets the
  // secant of max(K x, k x^{3/2}) at its own depth.
  mj_fwdPosition(m, d);
  mj_sensorPos(m, d);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const ContactMapping& law = lawOf(con.geom1, con.geom2);
    const double depth = -con.dist;
    if (!law.stiffens() || !(depth > law.referencePenetration) || con.efc_address < 0) continue;
    // The contact's first row is its normal (elliptic cone, or condim 1).
    d->efc_KBIP[4 * con.efc_address] *= law.secantStiffness(depth) / law.stiffness;
  }
  mj_forwardSkip(m, d, mjSTAGE_POS, 0);
}

static_assert(checkPhysicsEngine<Engine>());
static_assert(is_multi_part_engine_v<Engine>);

}  // namespace deltaarray::mujoco
