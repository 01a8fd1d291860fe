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
/// - Contacts: fingertip-object only (contype/conaffinity; fingertips never touch each
///   other), condim 3 (sliding friction, no torsion, as the world has), elliptic cone, the
///   Newton solver, MuJoCo's direct (negative) solref: the world's Hunt-Crossley contact
///   mapped to a linear spring-damper (mapContact(), docs/physics.md "MuJoCo engine") at a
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
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/convex_partition.hpp"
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
  /// Fingertips as prescribed joints (default) or mocap bodies (see FingertipModel).
  FingertipModel fingertips = FingertipModel::kPrescribedJoints;
  /// Largest fingertip (or object point) travel per step, in fingertip radii, and fewest
  /// steps per fingertip cycle, that reset() accepts a motion for (as Simbody's step cap).
  static constexpr double kStepTravel = 0.25;
  static constexpr double kStepsPerPeriod = 20.0;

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
  ///   finite and > 0.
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
  }
};

/// The array's world in MuJoCo: a physics engine (sim/physics_engine.hpp). Of the World it
/// builds the object, the fingertip radius, the contact and gravity; the tick, base offsets,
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
  BodyState body() const;

  /// The fingertip-object contacts now (the constraint forces of the forward dynamics at
  /// time()); with @p frame, also every fingertip's position, force on the object (world),
  /// normal (object -> fingertip), point on the object's surface and depth (allocates).
  /// potentialEnergy is the contact law's elastic energy (ContactMapping::elasticEnergy():
  /// K x^2 / 2 for the linear contact).
  ContactSummary contacts(FingertipFrame* frame = nullptr) const;

  /// Re-reads the fingertips at time() (the source changed, e.g. a fingertip yielded) and
  /// re-evaluates the forward dynamics there.
  void fingertipsChanged();

  /// The object's rotation world_R_body and origin now (m), exactly as MuJoCo's collision
  /// saw them at time(): the body frame (xmat, xpos), which is a box or cylinder geom's frame
  /// exactly (the geom sits at the body origin: MuJoCo copies the body's frame to it; a
  /// polygon's mesh geoms sit at their pieces' centroids). The optional pose member the
  /// protocol's tunnelling and yield tests use (sim/simulator.hpp, has_engine_pose): body()'s
  /// quaternion, renormalised and turned back into a matrix, differs from it by rounding.
  void pose(Mat3& world_R_body, Vec3& origin) const {
    const mjData* d = data_.get();
    const std::size_t b = static_cast<std::size_t>(objectBody_);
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
    return mapping_.depthAtForce(newtons);
  }

  /// The contact mapping of the current rollout (after reset()).
  const ContactMapping& mapping() const { return mapping_; }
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

  std::string buildMjcf() const;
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
  int supportingFingertips(const Mat3& R, const Vec3& p) const;
  /// Finite object state (qpos, qvel) and, with @p acceleration, qacc.
  bool objectFinite(bool acceleration) const;

  World world_;
  int fingertips_;
  const FingertipSource* source_;
  Options options_;
  std::string mjcf_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  ContactMapping mapping_;
  int objectBody_ = -1;
  std::vector<Polygon2> pieces_;  // a polygon's convex pieces (body frame), else empty
  int objectQpos_ = 0, objectDof_ = 0;
  std::vector<int> tipQpos_, tipDof_, tipMocap_;  // per fingertip: first of x, y, z
  std::vector<int> geomTip_;                      // per geom: fingertip index, -1: none
  mutable std::vector<unsigned char> touched_;    // per fingertip: counted by contacts()
  double boundRadius_ = 0.0;                      // object's bounding radius about its origin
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
  DELTAARRAY_CHECK(world_.contact.staticFriction == world_.contact.dynamicFriction,
                   kWhere << ": MuJoCo has one Coulomb friction coefficient, so the world's "
                          << "static friction (" << world_.contact.staticFriction
                          << ") must equal its dynamic friction (" << world_.contact.dynamicFriction
                          << ")");
  DELTAARRAY_CHECK(world_.gravity > 0.0 || options_.referenceLoad > 0.0,
                   kWhere << ": with zero gravity nothing rests on the fingertips to match the "
                          << "contact stiffness at (hint: set Options::referenceLoad, N per "
                          << "contact)");
  const ObjectSpec& o = world_.object;
  boundRadius_ = std::hypot(o.footprintCircumradius(), 0.5 * o.thickness);
  // MuJoCo collides a sphere with a mesh through the mesh's convex hull: a polygon goes in as
  // its convex pieces.
  if (o.shape == ObjectShape::kPolygon) pieces_ = convexPartition(*o.planarShape);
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
  objectBody_ = mj_name2id(m, mjOBJ_BODY, "object");
  const int freeJoint = m->body_jntadr[objectBody_];
  objectQpos_ = m->jnt_qposadr[freeJoint];
  objectDof_ = m->jnt_dofadr[freeJoint];
  tipQpos_.assign(static_cast<std::size_t>(fingertips_), -1);
  tipDof_.assign(static_cast<std::size_t>(fingertips_), -1);
  tipMocap_.assign(static_cast<std::size_t>(fingertips_), -1);
  geomTip_.assign(static_cast<std::size_t>(m->ngeom), -1);
  touched_.assign(static_cast<std::size_t>(fingertips_), 0);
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
  const ObjectSpec& o = world_.object;
  const double mu = world_.contact.dynamicFriction;
  // Frictionless contacts need no tangential rows.
  const int condim = mu > 0.0 ? 3 : 1;
  const int objectGeoms = std::max(1, static_cast<int>(pieces_.size()));
  const int contactCapacity = fingertips_ * objectGeoms;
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
    // One contact per fingertip and object geom at most (sphere-box, sphere-cylinder and
    // sphere-convex mesh give one), each of condim rows.
    << "  <size nconmax=\"" << contactCapacity << "\" njmax=\"" << condim * contactCapacity
    << "\"/>\n"
    << "  <default><geom margin=\"0\" condim=\"" << condim << "\" friction=\"" << mu
    << " 0 0\" solmix=\"1\"/></default>\n"
    << "\"/>\n";
  // A polygon's pieces: prisms of the piece's outline at z = -+ thickness / 2 (body frame).
  if (!pieces_.empty()) {
    x << "  <asset>\n";
    for (std::size_t k = 0; k < pieces_.size(); ++k) {
      x << "    <mesh name=\"piece" << k << "\" vertex=\"";
      for (const double z : {-0.5 * o.thickness, 0.5 * o.thickness})
        for (Eigen::Index v = 0; v < pieces_[k].cols(); ++v)
          x << pieces_[k](0, v) << " " << pieces_[k](1, v) << " " << z << " ";
      x << "\"/>\n";
    }
    x << "  </asset>\n";
  }
  // The inertia about the centre of mass, body axes: fullinertia (Ixx Iyy Izz Ixy Ixz Iyz)
  // carries a polygon's products of inertia (MuJoCo diagonalises it itself).
  const Mat3 I = o.inertia();
  x << "  <worldbody>\n"
    << "    <body name=\"object\">\n"
    << "      <freejoint/>\n"
    << "      <inertial pos=\"" << o.comOffset.x() << " " << o.comOffset.y() << " "
    << o.comOffset.z() << "\" mass=\"" << o.mass << "\" fullinertia=\"" << I(0, 0) << " " << I(1, 1)
    << " " << I(2, 2) << " " << I(0, 1) << " " << I(0, 2) << " " << I(1, 2) << "\"/>\n";
  // The object collides with fingertips only (contype 0, conaffinity 1); fingertips
  // (contype 1, conaffinity 0) never with each other.
  const char* const collides = " contype=\"0\" conaffinity=\"1\"/>\n";
  if (o.shape == ObjectShape::kCuboid) {
    x << "      <geom type=\"box\" size=\"" << 0.5 * o.sizeX << " " << 0.5 * o.sizeY << " "
      << 0.5 * o.thickness << "\"" << collides;
  } else if (o.shape == ObjectShape::kDisk) {
    x << "      <geom type=\"cylinder\" size=\"" << o.radius() << " " << 0.5 * o.thickness << "\""
      << collides;
  } else {
    for (std::size_t k = 0; k < pieces_.size(); ++k)
      x << "      <geom type=\"mesh\" mesh=\"piece" << k << "\"" << collides;
  }
  x << "    </body>\n";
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
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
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
  for (int k = 0; k < 7; ++k)
    if (!std::isfinite(d->qpos[objectQpos_ + k])) return false;
  for (int k = 0; k < 6; ++k) {
    if (!std::isfinite(d->qvel[objectDof_ + k])) return false;
    if (acceleration && !std::isfinite(d->qacc[objectDof_ + k])) return false;
  }
  return true;
}

inline int Engine::supportingFingertips(const Mat3& R, const Vec3& p) const {
  const ObjectSpec& o = world_.object;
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
  constexpr const char* kWhere = "mujoco::Engine::reset";
  checkAllFinite(start.position, kWhere, "start.position (m)");
  checkAllFinite(start.orientation.coeffs(), kWhere, "start.orientation");
  DELTAARRAY_CHECK(start.orientation.norm() > 0.5,
                   kWhere << ": start.orientation must be a unit quaternion, got norm "
                          << start.orientation.norm());
  checkAllFinite(start.linearVelocity, kWhere, "start.linearVelocity (m/s)");
  checkAllFinite(start.angularVelocity, kWhere, "start.angularVelocity (rad/s)");
  checkNonNegative(motion.peakSpeed, kWhere, "motion.peakSpeed (m/s)");
  const double h = options_.timestep;
  const double travel = Options::kStepTravel * world_.fingertipRadius;
  const double speed =
      motion.peakSpeed + start.linearVelocity.norm() + start.angularVelocity.norm() * boundRadius_;
  DELTAARRAY_CHECK(speed * h <= travel,
                   kWhere << ": the fingertips (peak " << motion.peakSpeed
                          << " m/s) and the object's start (" << speed - motion.peakSpeed
                          << " m/s at its edge) move " << speed * h << " m per step of " << h
                          << " s, more than " << Options::kStepTravel << " fingertip radii ("
                          << travel << " m) (hint: a smaller Options::timestep)");
  if (motion.period) {
    checkPositive(*motion.period, kWhere, "motion.period (s)");
    DELTAARRAY_CHECK(*motion.period >= Options::kStepsPerPeriod * h,
                     kWhere << ": a fingertip cycle of " << *motion.period << " s needs at least "
                            << Options::kStepsPerPeriod << " steps, got steps of " << h
                            << " s (hint: a smaller Options::timestep)");
  }
  const Eigen::Quaterniond q = start.orientation.normalized();
  const Mat3 R = q.toRotationMatrix();

  // The contact mapping: the weight over the fingertips it would rest on from this start
  // (supportingFingertips()).
  source_->fingertips(0.0, P_, V_);
  checkAllFinite(P_, kWhere, "the source's fingertip positions at t = 0 (m)");
  checkAllFinite(V_, kWhere, "the source's fingertip velocities at t = 0 (m/s)");
  const ObjectSpec& o = world_.object;
  const int under = std::max(1, supportingFingertips(R, start.position));
  const double load =
      options_.referenceLoad > 0.0 ? options_.referenceLoad : o.mass * world_.gravity / under;
  // With a force limit the contact must carry it at a physical depth: a linear contact
  // matched at the resting load holds a fraction (f0 / F)^{1/3} of the limit at its
  // Hunt-Crossley depth (3.2 N of 20 N, docs/physics.md "MuJoCo engine"), so the elastic
  // force follows Hunt-Crossley above the resting load. Without one the contact stays linear.
  mapping_ = mapContact(world_.contact, load, o.mass / under, options_.impactSpeed,
                        world_.yield.limited());

  mjModel* m = model_.get();
  // MuJoCo's direct solref (-S, -B) at constant impedance d gives a contact whose force at
  // rest is (S x + B xdot) / ((1 - d) A), A the constraint's approximate inverse mass
  // (efc_diagApprox: the two bodies' translational invweight0); choose S and B so that this
  // is K x + C xdot.
  const double dImp = options_.impedance;
  const int tipBody = m->geom_bodyid[m->body_geomadr[mj_name2id(m, mjOBJ_BODY, "tip0")]];
  const double A = m->body_invweight0[2 * objectBody_] + m->body_invweight0[2 * tipBody];
  const double S = mapping_.stiffness * (1.0 - dImp) * A;
  const double B = mapping_.damping * (1.0 - dImp) * A;
  for (int g = 0; g < m->ngeom; ++g) {
    m->geom_solref[mjNREF * g] = -S;
    m->geom_solref[mjNREF * g + 1] = -B;
    const mjtNum imp[mjNIMP] = {dImp, dImp, 1e-3, 0.5, 2.0};
    for (int k = 0; k < mjNIMP; ++k)
      m->geom_solimp[mjNIMP * g + k] = imp[k];
  }
  // Friction rows share the normal's damping b and have R / impratio: below the cone their
  // force is C impratio v_t, which matches the world's slope 2 mu f0 / v_tr.
  m->opt.impratio = mapping_.frictionSlope > 0.0 ? mapping_.frictionSlope / mapping_.damping : 1.0;
  m->opt.timestep = h;

  mjData* d = data_.get();
  mj_resetData(m, d);
  for (int k = 0; k < 3; ++k)
    d->qpos[objectQpos_ + k] = start.position[k];
  d->qpos[objectQpos_ + 3] = q.w();
  d->qpos[objectQpos_ + 4] = q.x();
  d->qpos[objectQpos_ + 5] = q.y();
  d->qpos[objectQpos_ + 6] = q.z();
  // Free joint: linear velocity of the origin in the world frame, angular in the body frame.
  const Vec3 wLocal = R.transpose() * start.angularVelocity;
  for (int k = 0; k < 3; ++k) {
    d->qvel[objectDof_ + k] = start.linearVelocity[k];
    d->qvel[objectDof_ + 3 + k] = wLocal[k];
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

inline BodyState Engine::body() const {
  const mjData* d = data_.get();
  BodyState s;
  for (int k = 0; k < 3; ++k)
    s.position[k] = d->qpos[objectQpos_ + k];
  s.orientation = Eigen::Quaterniond(d->qpos[objectQpos_ + 3], d->qpos[objectQpos_ + 4],
                                     d->qpos[objectQpos_ + 5], d->qpos[objectQpos_ + 6]);
  s.orientation.normalize();
  const Vec3 wLocal(d->qvel[objectDof_ + 3], d->qvel[objectDof_ + 4], d->qvel[objectDof_ + 5]);
  for (int k = 0; k < 3; ++k) {
    s.linearVelocity[k] = d->qvel[objectDof_ + k];
    // The free joint's translational velocity is d/dt of the origin's world position, so
    // its acceleration is the origin's.
    s.linearAcceleration[k] = d->qacc[objectDof_ + k];
  }
  s.angularVelocity = s.orientation.toRotationMatrix() * wLocal;
  return s;
}

inline ContactSummary Engine::contacts(FingertipFrame* frame) const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  ContactSummary out;
  if (frame) {
    *frame = FingertipFrame::zero(fingertips_, time_);
    source_->fingertips(time_, P_, V_);
    frame->positions = P_;
  }
  Vec3 origin;
  for (int k = 0; k < 3; ++k)
    origin[k] = d->qpos[objectQpos_ + k];
  std::fill(touched_.begin(), touched_.end(), 0);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const double depth = -con.dist;
    if (!(depth > 0.0) || con.efc_address < 0) continue;
    const bool objectSecond = geomTip_[static_cast<std::size_t>(con.geom1)] >= 0;
    const int tip = geomTip_[static_cast<std::size_t>(objectSecond ? con.geom1 : con.geom2)];
    if (tip < 0) continue;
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
    out.force += f;
    out.torque += (pos - origin).cross(f);
    // A fingertip counts once, however many of a polygon's pieces it touches.
    unsigned char& seen = touched_[static_cast<std::size_t>(tip)];
    out.contacts += seen == 0;
    seen = 1;
    out.normalForce += local[0];
    out.maxPenetration = std::max(out.maxPenetration, depth);
    out.potentialEnergy += mapping_.elasticEnergy(depth);
    // A fingertip over the edge between two of a polygon's pieces touches both: its force is
    // their sum, its normal, point and depth the deeper contact's.
    if (frame) {
      frame->forces.row(tip) += f.transpose();
      if (depth > frame->depths[tip]) {
        frame->normals.row(tip) = normal.transpose();
        frame->points.row(tip) = (pos + 0.5 * depth * normal).transpose();
        frame->depths[tip] = depth;
      }
    }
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
  if (!mapping_.stiffens()) {
    mj_forward(m, d);
    return;
  }
  // mj_forward is the position stage (mj_fwdPosition, mj_sensorPos; energy is not enabled)
  // followed by mj_forwardSkip(mjSTAGE_POS). The position stage builds each constraint row's
  // stiffness, damping and impedance (efc_KBIP); the velocity stage turns them into the
  // reference acceleration aref = -B v - K I r, and the solver's force at rest is
  // aref / efc_R. Scaling a normal row's K by s scales its elastic force by s and nothing
  // else (R and I do not depend on K), so each contact deeper than x0 gets the secant of
  // max(K x, k x^{3/2}) at its own depth.
  mj_fwdPosition(m, d);
  mj_sensorPos(m, d);
  const double x0 = mapping_.referencePenetration;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const double depth = -con.dist;
    if (!(depth > x0) || con.efc_address < 0) continue;
    // The contact's first row is its normal (elliptic cone, or condim 1).
    d->efc_KBIP[4 * con.efc_address] *= mapping_.secantStiffness(depth) / mapping_.stiffness;
  }
  mj_forwardSkip(m, d, mjSTAGE_POS, 0);
}

static_assert(checkPhysicsEngine<Engine>());

}  // namespace deltaarray::mujoco
