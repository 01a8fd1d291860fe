#pragma once
// The physics-engine conformance suite: what every engine (sim/physics_engine.hpp) run through
// the rollout protocol (deltaarray::ArraySimulator) must do, with the same cases and
// tolerances for all. An engine E instantiates it with
//
//   template <> struct deltaarray::test::EngineUnderTest<E> {
//     static constexpr bool kDynamic = ...;  // resolves contact forces and rigid-body motion
//     static E::Options options();          // the options the suite runs it with
//   };
//   INSTANTIATE_TYPED_TEST_SUITE_P(MyEngine, EngineConformance, ::testing::Types<E>,
//                                  EngineName);
//
// (EngineName names the instantiation after E::kName; giving it also keeps clang's
// -Wgnu-zero-variadic-macro-arguments quiet in C++17, where GoogleTest's macro takes a
// variadic name-generator argument.)
//
// Cases that only a dynamic engine can pass (an object tipping over an edge, force-limited
// fingertips holding back) are reported as skipped, with the reason, on a kinematic one. An
// engine with a measured shortfall in a case names it in an optional
// `static const char* knownGap(const char* caseName)` (nullptr: none): the case then reports
// as skipped with that reason, never as passed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <deltaarray/control/control.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/geometry/shape.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

namespace deltaarray::test {

/// What the suite needs to know of an engine; specialised by each instantiation.
template <typename E>
struct EngineUnderTest;

namespace conformance {

using Grid = HexGrid<8, 8>;
template <typename Partition>
using GaitControllerOf = ArrayController<Grid, Partition, Ellipse, UniformField>;
using GaitController = GaitControllerOf<TwoPhase>;

inline const Grid kGrid(0.0375);
/// The paper's gait cycle: d1 = 8 mm, d2 = 4 mm, period 0.5 s.
inline const Ellipse kEllipse(EllipseParams{0.008, 0.004, 0.5});

/// The paper's object: a flat square of about nine cells in area (100 g); of @p cells cells.
inline World plateWorld(double cells = 9.0) {
  World world;
  const double side = std::sqrt(cells * kGrid.cellArea());
  world.object = ObjectSpec::cuboid(side, side, 0.01, 0.1);
  return world;
}

/// The no-slip cases' plate (@p cells cells) as a polygon, not convex: its four corners cut by
/// squares of a seventh of its side (a 20 mm notch each way at 16 cells), 100 g.
inline World notchedPlateWorld(double cells) {
  World world = plateWorld(cells);
  const double h = 0.5 * world.object.sizeX, n = h - world.object.sizeX / 7.0;
  Polygon2 v(2, 12);
  v << n, n, h, h, n, n, -n, -n, -h, -h, -n, -n,  // x
      -h, -n, -n, n, n, h, h, n, n, -n, -n, -h;   // y
  world.object = ObjectSpec::shaped(PlanarShape::polygon(v, 0.01, 0.1, 4));
  return world;
}

/// The paper's gait (@p Partition's groups) carrying along +x at @p speed (m/s, the field's).
template <typename Partition = TwoPhase>
GaitControllerOf<Partition> gaitController(double speed) {
  ControllerOptions o;
  o.restHeight = 0.002;
  return GaitControllerOf<Partition>(kGrid, Partition{}, kEllipse,
                                     UniformField::fromAngle(0.0, speed), o);
}

/// The no-slip share of @p Partition's gait: the time average of the highest group's forward
/// speed per unit of the fingertips' speed at the top of their stroke, <h'(psi_g*(t))>
/// (GaitSpeedBounds::highestGroupMean at a stroke of 1 / omega; docs/gait_speed.md, bound
/// (a): (P / pi) sin(pi / P) for P phases, 0.637, 0.827, 0.900). A flat rigid object that
/// rests on the highest fingertips and does not slip on them moves at this share of the
/// field's velocity wherever the stroke is not saturated (|V| <= d1 omega), since the
/// controller's stroke |V| / omega makes each fingertip's top speed |V|.
template <typename Partition>
double noSlipShare() {
  return gaitSpeedBounds(kEllipse, Partition{}, kEllipse.period() / kTwoPi).highestGroupMean;
}

/// How far from the no-slip prediction (noSlipShare) a carrying speed or yaw rate may be,
/// as a share of it; the no-slip cases carry a 16-cell plate (kNoSlipCells). The prediction
/// is a rigid plate resting level on the highest group and moving with it. A physical
/// contact departs from it by slip: the regularised friction transmits the hand-offs'
/// accelerations only with a slip of order v_tr (Simbody, 16 cells: speeds -1.24 / -0.54 /
/// -0.56 % for 2 / 3 / 4 phases at v_tr = 10 mm/s, -0.39 / -0.03 / +0.19 % at 1 mm/s).
/// Measured at the suite's scenes and two other starts (docs/physics.md, "The no-slip
/// cases"): speeds -1.35 to +0.24 % (Simbody), -0.51 to -0.05 % (MuJoCo); yaw rates -1.10 to
/// -0.47 % and -0.61 to -0.07 %. 2.5 % is the cross-engine goal (issue 26); it still tells
/// the gaits apart (the 4-phase prediction is 8.9 % above the 3-phase one).
inline constexpr double kNoSlipTolerance = 0.025;

/// The no-slip cases' plate, in cells (a 140 mm square). The prediction needs the highest
/// group alone to hold the plate level. The paper's 9-cell plate (105 mm) covers two or three
/// fingertips of a 4-phase group (a lattice of 75 mm on the hex array), which at some
/// positions do not surround its centre: it tilts 4-6 deg onto the next group and is carried
/// 4-6 % below the prediction (started 30 mm left of the centre: -6.0 % Simbody, -4.1 %
/// MuJoCo; 12 cells: -0.4 %, -0.5 %; 16 cells: within 0.6 % on both, tilting under 0.6 deg).
inline constexpr double kNoSlipCells = 16.0;

/// The mean yaw rate of @p traj from its first sample at or after @p from (s) to its end:
/// the unwrapped heading change over the time, rad/s.
inline double meanYawRateAfter(const ObjectTrajectory& traj, double from) {
  double turned = 0.0, t0 = 0.0, previous = 0.0;
  bool started = false;
  for (const ObjectSample& s : traj) {
    if (s.t < from) continue;
    if (started) turned += std::remainder(s.heading() - previous, kTwoPi);
    if (!started) t0 = s.t;
    started = true;
    previous = s.heading();
  }
  return turned / (traj.back().t - t0);
}

/// Every fingertip at its cell centre, z = @p z(x, t); at rest.
template <typename ZOf>
class StillController {
 public:
  explicit StillController(ZOf z) : z_(z) {}
  const Grid& grid() const { return kGrid; }
  void setpoints(double t, PointMatrix& P, PointMatrix& V) const {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << kGrid.center(i).x(), kGrid.center(i).y(), z_(kGrid.center(i).x(), t);
      V.row(i).setZero();
    }
  }
  Vec3 restPoint(int i) const {
    return Vec3(kGrid.center(i).x(), kGrid.center(i).y(), z_(kGrid.center(i).x(), 0.0));
  }

 private:
  ZOf z_;
};
template <typename ZOf>
StillController<ZOf> stillController(ZOf z) {
  return StillController<ZOf>(z);
}
inline auto levelController() {
  return stillController([](double, double) { return 0.0; });
}

/// Whether two frames hold the same numbers, bit for bit.
inline bool sameFrame(const FingertipFrame& a, const FingertipFrame& b) {
  return a.t == b.t && a.positions == b.positions && a.forces == b.forces &&
         a.normals == b.normals && a.points == b.points && a.depths == b.depths &&
         a.activation == b.activation;
}

/// The convex hull of a polygon @p outline as its edges' lines, for insideConvexHull(): each
/// a vertex and the direction to the next hull vertex (a vertex pair with every vertex on its
/// left; O(n^3), once per scene).
inline std::vector<std::pair<Vec2, Vec2>> convexHullEdges(const Polygon2& outline) {
  const Eigen::Index n = outline.cols();
  std::vector<std::pair<Vec2, Vec2>> edges;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j) continue;
      const Vec2 a = outline.col(i), e = Vec2(outline.col(j)) - a;
      bool hullEdge = true;
      for (Eigen::Index k = 0; k < n && hullEdge; ++k)
        hullEdge = ::deltaarray::detail::cross2(e, Vec2(outline.col(k)) - a) >= -1e-12;
      if (hullEdge) edges.emplace_back(a, e);
    }
  return edges;
}

/// Whether point @p p lies in the convex hull of edges @p hull (convexHullEdges()) or on it.
inline bool insideConvexHull(const std::vector<std::pair<Vec2, Vec2>>& hull, const Vec2& p) {
  for (const auto& [a, e] : hull)
    if (::deltaarray::detail::cross2(e, p - a) < 0.0) return false;
  return true;
}

/// The shape cases' scene: a cross (a plus sign, not convex, symmetry 4; arms 36 mm wide, span
/// 100 mm) centred on the cell centre nearest the array's centre, at the whole-degree heading
/// at which the fingertip centres lie farthest (at least a fingertip radius + 1 mm) from its
/// outline and some lie in its concave notches (inside the convex hull, outside the outline):
/// those (`notch`) stand kNotchRaise above the others, all still. (The benchmark cross, arms
/// 46.8 mm wide, leaves a fingertip within a radius of its outline at every heading on this
/// lattice.) The cross and the hex lattice are both symmetric under a half turn about that
/// centre, and so are the fingertips under the material (`under`): a plate resting level on
/// them at equal depths, each carrying m g / under.size(), is in equilibrium, and the only one
/// (the elastic energy is strictly convex in height and tilt).
struct NotchScene {
  /// How far the notch fingertips stand above the others, m: an engine that took the convex
  /// hull (or the bounding box) for the outline would rest the plate on them.
  static constexpr double kNotchRaise = 0.003;
  static constexpr double kHalfArm = 0.018;   ///< m
  static constexpr double kHalfSpan = 0.050;  ///< m
  World world;
  Vec2 centre = Vec2::Zero();
  double yaw = 0.0;
  std::vector<int> under;  ///< fingertips under the material
  std::vector<int> notch;  ///< fingertips under a notch
  Eigen::VectorXd z;       ///< every fingertip centre's height, m

  NotchScene() : z(Eigen::VectorXd::Zero(Grid::kSize)) {
    const double w = kHalfArm, l = kHalfSpan;
    Polygon2 plus(2, 12);
    plus << w, w, l, l, w, w, -w, -w, -l, -l, -w, -w,  // x
        -l, -w, -w, w, w, l, l, w, w, -w, -w, -l;      // y
    world.object = ObjectSpec::shaped(PlanarShape::polygon(plus, 0.01, 0.1, 4));
    // Ticks of 5 ms: the plate lands from zero depth and rings (damping ratio 0.04 at the
    // default dissipation, decaying e-fold in 65 ms). At the default 50 ms ticks Simbody did
    // not settle it (measured: this plate, and the 9-cell cuboid, put down at rest over a
    // fingertip bounced 2-4 mm clear in the first 0.3 s; cause not found).
    world.tickLength = 0.005;
    centre = kGrid.center(*kGrid.cellContaining(kGrid.bounds().center()));
    const PlanarShape& shape = *world.object.planarShape;
    const std::vector<std::pair<Vec2, Vec2>> hull = convexHullEdges(shape.vertices());
    double best = world.fingertipRadius + 0.001;  // the least clearance taken
    for (int deg = 0; deg < 90; ++deg) {
      const double a = deg * kRadPerDeg;
      std::vector<int> u, n;
      double clearance = std::numeric_limits<double>::infinity();
      for (int i = 0; i < Grid::kSize; ++i) {
        const Vec2 local = Eigen::Rotation2Dd(-a) * (kGrid.center(i) - centre);
        const double d = shape.signedDistance(local);
        clearance = std::min(clearance, std::abs(d));
        if (d > 0.0) u.push_back(i);
        if (d < 0.0 && insideConvexHull(hull, local)) n.push_back(i);
      }
      if (clearance <= best || n.empty()) continue;
      best = clearance;
      yaw = a;
      under = u;
      notch = n;
    }
    for (int i : notch)
      z[i] = kNotchRaise;
  }
  /// A controller holding every fingertip still at its cell centre and height z.
  struct Still {
    const Grid& grid() const { return kGrid; }
    void setpoints(double, PointMatrix& P, PointMatrix& V) const {
      for (int i = 0; i < Grid::kSize; ++i)
        P.row(i) << kGrid.center(i).x(), kGrid.center(i).y(), heights[i];
      V.setZero();
    }
    Vec3 restPoint(int i) const {
      return Vec3(kGrid.center(i).x(), kGrid.center(i).y(), heights[i]);
    }
    Eigen::VectorXd heights;
  };
  Still controller() const { return Still{z}; }
  /// The scene's rollout: the plate put down at its pose, 100 ticks (0.5 s: the landing's
  /// ringing decays), the fingertips recorded.
  RolloutRequest request() const {
    RolloutRequest rq;
    rq.start.position = centre;
    rq.start.yaw = yaw;
    rq.ticks = 100;
    rq.recordFingertips = true;
    return rq;
  }
};

}  // namespace conformance

namespace conformance {

/// Two square plates (100 g) of side @p side side by side along x, @p gap (m) apart, the first
/// centred at @p first, on motionless level fingertips: the world and the two starts.
struct TwoPlates {
  World world;
  RolloutRequest request;
  double side = 0.0;
  TwoPlates(double side_, double gap, const Vec2& first) : side(side_) {
    world.object = ObjectSpec::cuboid(side, side, 0.01, 0.1);
    world.otherParts = {world.object};
    request.start.position = first;
    request.otherStarts.resize(1);
    request.otherStarts[0].position = first + Vec2(side + gap, 0.0);
  }
};

/// Why engine E cannot run the several-parts cases (nullptr: it can).
template <typename E>
constexpr const char* multiPartGap() {
  if constexpr (!EngineUnderTest<E>::kDynamic) return "a kinematic engine has no part contact";
  if constexpr (!is_multi_part_engine_v<E>) return "not a multi-part engine (is_multi_part_engine)";
  return nullptr;
}

template <typename U, typename = void>
struct HasKnownGap : std::false_type {};
template <typename U>
struct HasKnownGap<U, std::void_t<decltype(U::knownGap(""))>> : std::true_type {};
}  // namespace conformance

/// Why engine E does not yet pass case @p name (EngineUnderTest<E>::knownGap, optional:
/// a measured, documented shortfall, reported as skipped with its reason so that it stays
/// visible; never a tolerance widened); nullptr: it must pass.
template <typename E>
const char* knownGap(const char* name) {
  if constexpr (conformance::HasKnownGap<EngineUnderTest<E>>::value) {
    return EngineUnderTest<E>::knownGap(name);
  } else {
    (void)name;
    return nullptr;
  }
}

#define DELTAARRAY_CONFORMANCE_GAP(name)                                               \
  if (const char* why = ::deltaarray::test::knownGap<TypeParam>(name); why != nullptr) \
  GTEST_SKIP() << "known gap of " << TypeParam::kName << ": " << why

template <typename E>
class EngineConformance : public ::testing::Test {
 protected:
  static constexpr bool kDynamic = EngineUnderTest<E>::kDynamic;
  template <typename Controller>
  using Simulator = ArraySimulator<Controller, E>;
  static typename E::Options options() { return EngineUnderTest<E>::options(); }
};

TYPED_TEST_SUITE_P(EngineConformance);

/// Names an instantiation's tests after the engine (E::kName), e.g.
/// Simbody/EngineConformance/simbody.ObjectRests.
struct EngineName {
  template <typename E>
  static std::string GetName(int) {
    return E::kName;
  }
};

// The same request on the same simulator gives the same numbers, bit for bit: trajectory,
// frames, step count and flight time.
TYPED_TEST_P(EngineConformance, RepeatedRolloutsAreBitIdentical) {
  namespace c = conformance;
  c::GaitController ctrl = c::gaitController(0.05);
  typename TestFixture::template Simulator<c::GaitController> sim(ctrl, c::plateWorld(),
                                                                  TestFixture::options());
  RolloutRequest rq;
  rq.start.position = c::kGrid.bounds().center();
  rq.ticks = 20;
  rq.recordFingertips = true;
  const RolloutResult a = sim.rollout(rq);
  const RolloutResult b = sim.rollout(rq);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_TRUE(a.trajectory == b.trajectory);
  ASSERT_EQ(a.fingertips.size(), b.fingertips.size());
  for (std::size_t k = 0; k < a.fingertips.size(); ++k)
    EXPECT_TRUE(c::sameFrame(a.fingertips[k], b.fingertips[k])) << "frame " << k;
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.airborneTime, b.airborneTime);
  // And the gait carried it (forward, along the field).
  EXPECT_GT(a.trajectory.back().position.x() - a.trajectory.front().position.x(), 0.002);
}

// One recorded frame per sample, matching it: time, contact count, total normal force; unit
// normals, contact points a radius less the overlap from the fingertip centres against the
// normal; and Newton: the recorded forces and gravity accelerate the plate as sampled.
TYPED_TEST_P(EngineConformance, RecordedFramesMatchTheSamples) {
  DELTAARRAY_CONFORMANCE_GAP("RecordedFramesMatchTheSamples");
  namespace c = conformance;
  c::GaitController ctrl = c::gaitController(0.05);
  const World world = c::plateWorld();
  typename TestFixture::template Simulator<c::GaitController> sim(ctrl, world,
                                                                  TestFixture::options());
  RolloutRequest rq;
  rq.start.position = c::kGrid.bounds().center();
  rq.ticks = 20;
  rq.recordFingertips = true;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.fingertips.size(), r.trajectory.size());
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const FingertipFrame& f = r.fingertips[k];
    const ObjectSample& s = r.trajectory[k];
    ASSERT_EQ(f.size(), c::Grid::kSize);
    EXPECT_EQ(f.t, s.t);
    EXPECT_EQ(f.contacts(), s.contacts) << "at t = " << s.t;
    double normal = 0.0;
    for (int i = 0; i < f.size(); ++i) {
      if (!f.touching(i)) {
        EXPECT_EQ(f.forces.row(i).norm(), 0.0);
        continue;
      }
      normal += f.normalForce(i);
      EXPECT_NEAR(f.normals.row(i).norm(), 1.0, 1e-12);
      const Vec3 expected = f.positions.row(i).transpose() -
                            (world.fingertipRadius - f.depths[i]) * f.normals.row(i).transpose();
      EXPECT_LT((f.points.row(i).transpose() - expected).norm(), 1e-12);
    }
    EXPECT_NEAR(normal, s.normalForce, 1e-9 * (1.0 + s.normalForce));
    const Vec3 net =
        f.forces.colwise().sum().transpose() - world.object.mass * Vec3(0, 0, world.gravity);
    EXPECT_LT((net - world.object.mass * s.linearAcceleration).norm(), 1e-9) << "at t = " << s.t;
  }
}

// A plate put down on level motionless fingertips runs every tick with status ok: one sample
// at t = 0 and one per tick, at the tick times; its weight rests on the fingertips (normal
// force m g within 1 % over the last half) and it stays put (within 0.1 mm).
TYPED_TEST_P(EngineConformance, APlateAtRestIsOkAndCarriesItsWeight) {
  namespace c = conformance;
  auto ctrl = c::levelController();
  const World world = c::plateWorld();
  typename TestFixture::template Simulator<decltype(ctrl)> sim(ctrl, world, TestFixture::options());
  RolloutRequest rq;
  rq.start.position = c::kGrid.bounds().center() + Vec2(0.004, -0.003);
  rq.start.yaw = 0.3;
  rq.ticks = 40;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.ticksCompleted, 40);
  EXPECT_FALSE(r.failedTick.has_value());
  ASSERT_TRUE(r.metrics.has_value());
  ASSERT_EQ(r.trajectory.size(), 41u);
  for (std::size_t k = 0; k < r.trajectory.size(); ++k)
    EXPECT_NEAR(r.trajectory[k].t, static_cast<double>(k) * sim.tickLength(), 1e-12);
  const double weight = world.object.mass * world.gravity;
  double normal = 0.0;
  for (std::size_t k = 20; k < r.trajectory.size(); ++k)
    normal += r.trajectory[k].normalForce;
  normal /= static_cast<double>(r.trajectory.size() - 20);
  EXPECT_NEAR(normal / weight, 1.0, 0.01);
  const Vec2 drift = (r.trajectory.back().position - r.trajectory[20].position).head<2>();
  EXPECT_LT(drift.norm(), 1e-4);
  EXPECT_EQ(sim.name(), TypeParam::kName);
}

// A plate released 5 mm above level motionless fingertips falls freely until its first
// contact: in every sample before it the plate moves at -g t and accelerates at -g, not
// sideways, and over every tick it drops between its velocities at the tick's ends times the
// tick (what any integrator whose position step uses a velocity of its step does: exact,
// semi-implicit Euler; so within g t dt / 2 of z0 - g t^2 / 2). The first sample in contact is
// within one tick of the landing time sqrt(2 h / g); then it bounces, settles and the rollout
// is ok: at rest (moved under 0.1 mm in the last 0.2 s) at its resting height (within 0.1 mm
// below the touching one: the contacts sink 55 um on both engines), on its weight (normal
// force m g within 1 % over the last 0.2 s). (Simbody's semi-explicit Euler at its default
// accuracy lands 0.37 mm lower than the exact fall, MuJoCo's 0.07 mm: both within the rule.)
TYPED_TEST_P(EngineConformance, AReleasedPlateFallsFreelyLandsOnTimeAndRests) {
  namespace c = conformance;
  auto ctrl = c::levelController();
  World world = c::plateWorld();
  world.tickLength = 0.005;  // samples fine enough to time the landing
  typename TestFixture::template Simulator<decltype(ctrl)> sim(ctrl, world, TestFixture::options());
  constexpr double kLift = 0.005;  // m
  RolloutRequest rq;
  rq.start.position = c::kGrid.bounds().center();
  const double touch = sim.restingBottomZ(rq.start.position, 0.0);
  rq.start.bottomZ = touch + kLift;
  rq.ticks = 100;  // 0.5 s
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  const double g = world.gravity, dt = world.tickLength;
  const ObjectTrajectory& traj = r.trajectory;
  std::optional<double> landed;  // the first sample in contact, s
  for (std::size_t k = 0; k < traj.size(); ++k) {
    const ObjectSample& s = traj[k];
    if (s.contacts > 0) {
      landed = s.t;
      break;
    }
    EXPECT_NEAR(s.linearVelocity.z(), -g * s.t, 1e-9) << "t = " << s.t;
    EXPECT_NEAR(s.linearAcceleration.z(), -g, 1e-9) << "t = " << s.t;
    EXPECT_LT((s.position - traj[0].position).head<2>().norm(), 1e-12) << "t = " << s.t;
    EXPECT_LT(s.linearVelocity.head<2>().norm(), 1e-12) << "t = " << s.t;
    EXPECT_EQ(s.normalForce, 0.0) << "t = " << s.t;
    if (k == 0) continue;
    const double drop = s.position.z() - traj[k - 1].position.z();
    EXPECT_LE(drop, traj[k - 1].linearVelocity.z() * dt + 1e-12) << "t = " << s.t;
    EXPECT_GE(drop, s.linearVelocity.z() * dt - 1e-12) << "t = " << s.t;
  }
  ASSERT_TRUE(landed.has_value()) << "never touched the fingertips";
  EXPECT_NEAR(*landed, std::sqrt(2.0 * kLift / g), dt);
  const ObjectSample& last = traj.back();
  const std::size_t settled = traj.size() - 1 - static_cast<std::size_t>(std::lround(0.2 / dt));
  EXPECT_LT((last.position - traj[settled].position).norm(), 1e-4);
  const double bottom = last.position.z() - 0.5 * world.object.thickness;
  EXPECT_LE(bottom, touch + 1e-9);
  EXPECT_GT(bottom, touch - 1e-4);
  double normal = 0.0;
  for (std::size_t k = settled; k < traj.size(); ++k)
    normal += traj[k].normalForce;
  normal /= static_cast<double>(traj.size() - settled);
  EXPECT_NEAR(normal / (world.object.mass * g), 1.0, 0.01);
}

// A uniform field carries the 16-cell plate at the no-slip speed of 2, 3 and 4 phases
// (conformance::noSlipShare: 31.8, 41.4 and 45.0 mm/s at 50 mm/s), measured over the two
// cycles after the first one, within kNoSlipTolerance; and so does it the same plate with its
// corners notched, a polygon (conformance::notchedPlateWorld), at 2 phases.
TYPED_TEST_P(EngineConformance, UniformFieldCarriesAtTheNoSlipSpeed) {
  DELTAARRAY_CONFORMANCE_GAP("UniformFieldCarriesAtTheNoSlipSpeed");
  namespace c = conformance;
  constexpr double kSpeed = 0.05;  // m/s, below the stroke's saturation d1 omega = 0.1 m/s
  auto speedOf = [&](auto partition, const World& world) {
    using Partition = decltype(partition);
    auto ctrl = c::gaitController<Partition>(kSpeed);
    typename TestFixture::template Simulator<decltype(ctrl)> sim(ctrl, world,
                                                                 TestFixture::options());
    RolloutRequest rq;
    // Left of the centre, so that the plate stays over the array for the 68 mm it travels.
    rq.start.position = c::kGrid.bounds().center() + Vec2(-0.03, 0.01);
    rq.ticks = 30;  // 1.5 s
    rq.metrics.skipTime = 0.5;
    rq.metrics.direction = Vec2(1.0, 0.0);
    const RolloutResult r = sim.rollout(rq);
    EXPECT_TRUE(r.ok()) << Partition::kPhases << " phases: " << r.message;
    return r.metrics ? r.metrics->averageSpeedAlong : 0.0;
  };
  const double two = kSpeed * c::noSlipShare<TwoPhase>();
  const double three = kSpeed * c::noSlipShare<ThreePhase>();
  const double four = kSpeed * c::noSlipShare<FourPhase>();
  const World plate = c::plateWorld(c::kNoSlipCells);
  EXPECT_NEAR(speedOf(TwoPhase{}, plate), two, c::kNoSlipTolerance * two);
  EXPECT_NEAR(speedOf(ThreePhase{}, plate), three, c::kNoSlipTolerance * three);
  EXPECT_NEAR(speedOf(FourPhase{}, plate), four, c::kNoSlipTolerance * four);
  const double notched = speedOf(TwoPhase{}, c::notchedPlateWorld(c::kNoSlipCells));
  std::printf("[ info ] %s: notched plate at 2 phases: %.3f mm/s, no-slip %.3f mm/s\n",
              TypeParam::kName, notched * 1e3, two * 1e3);
  EXPECT_NEAR(notched, two, c::kNoSlipTolerance * two) << "the notched plate";
}

// A rotation field about the array's centre turns the 16-cell plate centred there at the no-slip
// share of its rate (0.3 rad/s: 0.191, 0.248, 0.270 rad/s for 2, 3, 4 phases; every fingertip
// asks for the same rigid rotation), measured over the two cycles after the first one, within
// kNoSlipTolerance, and keeps its centre in place (within 1 mm).
TYPED_TEST_P(EngineConformance, RotationFieldTurnsAtTheNoSlipYawRate) {
  DELTAARRAY_CONFORMANCE_GAP("RotationFieldTurnsAtTheNoSlipYawRate");
  namespace c = conformance;
  constexpr double kRate = 0.3;  // rad/s: fingertips <= 52 mm/s on the array, unsaturated
  const Vec2 centre = c::kGrid.bounds().center();
  auto rateOf = [&](auto partition) {
    using Partition = decltype(partition);
    ControllerOptions o;
    o.restHeight = 0.002;
    using Ctrl = ArrayController<c::Grid, Partition, Ellipse, TwistField>;
    Ctrl ctrl(c::kGrid, Partition{}, c::kEllipse, TwistField::rotation(centre, kRate), o);
    typename TestFixture::template Simulator<Ctrl> sim(ctrl, c::plateWorld(c::kNoSlipCells),
                                                       TestFixture::options());
    RolloutRequest rq;
    rq.start.position = centre;
    rq.ticks = 30;  // 1.5 s
    const RolloutResult r = sim.rollout(rq);
    EXPECT_TRUE(r.ok()) << Partition::kPhases << " phases: " << r.message;
    EXPECT_LT((r.trajectory.back().position - r.trajectory.front().position).head<2>().norm(), 1e-3)
        << Partition::kPhases << " phases";
    return c::meanYawRateAfter(r.trajectory, 0.5);
  };
  const double two = kRate * c::noSlipShare<TwoPhase>();
  const double three = kRate * c::noSlipShare<ThreePhase>();
  const double four = kRate * c::noSlipShare<FourPhase>();
  EXPECT_NEAR(rateOf(TwoPhase{}), two, c::kNoSlipTolerance * two);
  EXPECT_NEAR(rateOf(ThreePhase{}), three, c::kNoSlipTolerance * three);
  EXPECT_NEAR(rateOf(FourPhase{}), four, c::kNoSlipTolerance * four);
}

// A fingertip that jumps through the plate between two engine steps (beside it at mid-height,
// then beside its far side, from t = 0.1234 s) ends the rollout as tunnelled at that tick,
// naming the fingertip: the contact was never resolved. The same jump that stays clear of
// the plate (to beside it, farther out) is no tunnelling: the rollout is ok.
TYPED_TEST_P(EngineConformance, AFingertipJumpThroughThePlateIsTunnelled) {
  namespace c = conformance;
  const World world = c::plateWorld();
  const double r = world.fingertipRadius, half = 0.5 * world.object.sizeX;
  const Vec2 centre = c::kGrid.bounds().center();
  // A fingertip whose cell lies off the plate's footprint, so that it carries none of it.
  const int jumper = *c::kGrid.cellContaining(centre + Vec2(0.0, half + 2.0 * r));
  constexpr double kJumpTime = 0.1234;  // s, in tick 3
  struct Jump {
    const c::Grid& grid() const { return c::kGrid; }
    void setpoints(double t, PointMatrix& P, PointMatrix& V) const {
      for (int i = 0; i < c::Grid::kSize; ++i)
        P.row(i) << c::kGrid.center(i).x(), c::kGrid.center(i).y(), 0.0;
      V.setZero();
      P.row(jumper) << (t < kJumpTime ? from : to), centre.y(), zMid;
    }
    Vec2 centre;
    double from, to, zMid;
    int jumper;
  };
  const double zMid = r + 0.5 * world.object.thickness;  // the plate's mid-height
  const double left = centre.x() - half - 2.0 * r;       // a radius clear of its side
  RolloutRequest rq;
  rq.start.position = centre;
  rq.ticks = 10;
  Jump through{centre, left, centre.x() + half + 2.0 * r, zMid, jumper};
  typename TestFixture::template Simulator<Jump> sim(through, world, TestFixture::options());
  const RolloutResult cut = sim.rollout(rq);
  EXPECT_EQ(cut.status, RolloutStatus::kTunnelled) << toString(cut.status) << ": " << cut.message;
  EXPECT_EQ(cut.failedTick.value_or(-1), 3);
  EXPECT_EQ(cut.ticksCompleted, 2);
  EXPECT_EQ(cut.trajectory.size(), 3u);
  EXPECT_FALSE(cut.metrics.has_value());
  EXPECT_NE(cut.message.find("fingertip " + std::to_string(jumper)), std::string::npos)
      << cut.message;
  Jump aside{centre, left, left - 0.05, zMid, jumper};
  typename TestFixture::template Simulator<Jump> clear(aside, world, TestFixture::options());
  const RolloutResult ok = clear.rollout(rq);
  EXPECT_TRUE(ok.ok()) << toString(ok.status) << ": " << ok.message;
}

// Carried off the array's edge, the rollout ends before its last tick with a status and no
// metrics: left_array (a dynamic engine may tip it off the last row first).
TYPED_TEST_P(EngineConformance, CarriedOffTheEdgeTheRolloutEnds) {
  namespace c = conformance;
  c::GaitController ctrl = c::gaitController(0.2);
  typename TestFixture::template Simulator<c::GaitController> sim(ctrl, c::plateWorld(),
                                                                  TestFixture::options());
  RolloutRequest rq;
  rq.start.position = Vec2(c::kGrid.bounds().max().x() - 0.06, c::kGrid.bounds().center().y());
  rq.ticks = 400;
  const RolloutResult r = sim.rollout(rq);
  if (TestFixture::kDynamic) {
    EXPECT_TRUE(r.status == RolloutStatus::kLeftArray || r.status == RolloutStatus::kTipped)
        << toString(r.status) << ": " << r.message;
  } else {
    EXPECT_EQ(r.status, RolloutStatus::kLeftArray) << toString(r.status) << ": " << r.message;
  }
  ASSERT_TRUE(r.failedTick.has_value());
  EXPECT_LT(*r.failedTick, 400);
  EXPECT_EQ(r.ticksCompleted, *r.failedTick);
  EXPECT_FALSE(r.metrics.has_value());
  EXPECT_FALSE(r.message.empty());
}

// stopWhen ends the rollout at its tick (status stopped, its reason as the message); onTick
// runs after every earlier tick and not after that one.
TYPED_TEST_P(EngineConformance, StopWhenStopsAtItsTick) {
  namespace c = conformance;
  c::GaitController ctrl = c::gaitController(0.05);
  typename TestFixture::template Simulator<c::GaitController> sim(ctrl, c::plateWorld(),
                                                                  TestFixture::options());
  RolloutRequest rq;
  rq.start.position = c::kGrid.bounds().center();
  rq.ticks = 10;
  int lastOnTick = 0;
  rq.onTick = [&](int tick, const ObjectSample&) { lastOnTick = tick; };
  rq.stopWhen = [](int tick, const ObjectSample&) -> std::optional<std::string> {
    if (tick == 3) return std::string("measurement lost");
    return std::nullopt;
  };
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kStopped);
  EXPECT_EQ(r.failedTick.value_or(-1), 3);
  EXPECT_EQ(r.ticksCompleted, 3);
  EXPECT_EQ(r.message, "measurement lost");
  EXPECT_EQ(r.trajectory.size(), 4u);
  EXPECT_EQ(lastOnTick, 2);
  EXPECT_FALSE(r.metrics.has_value());
}

// The three fault kinds, seen in the recorded fingertip frames: a dead fingertip sits its
// drop below the rest point (plus its base offset), a stuck one at its offset from the rest
// point, a weak one follows a step of its target with its time constant and reduced stroke;
// every other fingertip is where the controller puts it.
TYPED_TEST_P(EngineConformance, FaultsPlaceTheRecordedFingertips) {
  namespace c = conformance;
  c::GaitController ctrl = c::gaitController(0.03);
  const int dead = c::kGrid.index(0, 0), stuck = c::kGrid.index(7, 7);
  World world = c::plateWorld();
  world.faults =
      FaultSet(c::Grid::kSize).setDead(dead, 0.012).setStuck(stuck, Vec3(0.002, 0, 0.012));
  world.baseZOffsets = Eigen::VectorXd::Zero(c::Grid::kSize);
  world.baseZOffsets[dead] = 0.0005;
  typename TestFixture::template Simulator<c::GaitController> sim(ctrl, world,
                                                                  TestFixture::options());
  RolloutRequest rq;
  rq.start.position = c::kGrid.bounds().center();
  rq.ticks = 12;
  rq.recordFingertips = true;
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.fingertips.size(), 13u);
  const Vec3 deadAt = ctrl.restPoint(dead) + Vec3(0.0, 0.0, -0.012 + 0.0005);
  const Vec3 stuckAt = ctrl.restPoint(stuck) + Vec3(0.002, 0.0, 0.012);
  PointMatrix P = ctrl.makeSetpointMatrix(), V = P;
  for (const FingertipFrame& f : r.fingertips) {
    ASSERT_EQ(f.size(), c::Grid::kSize);
    EXPECT_EQ(f.positions.row(dead), deadAt.transpose()) << "t = " << f.t;
    EXPECT_EQ(f.positions.row(stuck), stuckAt.transpose()) << "t = " << f.t;
    ctrl.setpoints(f.t, P, V);
    for (int i = 0; i < c::Grid::kSize; ++i)
      if (i != dead && i != stuck) {
        ASSERT_EQ(f.positions.row(i), P.row(i)) << i << " " << f.t;
      }
  }

  // Weak: the target steps 8 mm along x at t = 0.25 s; the fingertip follows half of it
  // with tau = 0.2 s, 1 - exp(-(t - 0.25) / tau), exactly (the lag is integrated exactly
  // over every engine step).
  const int weak = c::kGrid.index(0, 0);
  constexpr double kStepTime = 0.25, tau = 0.2, stroke = 0.5;
  const Vec3 kStep(0.008, 0.0, 0.0);
  auto stepping = c::stillController([](double, double) { return 0.0; });
  struct StepController {
    const c::Grid& grid() const { return c::kGrid; }
    void setpoints(double t, PointMatrix& P, PointMatrix& V) const {
      still.setpoints(t, P, V);
      if (t > kStepTime + 1e-12) P.row(weakIndex) += step.transpose();
    }
    Vec3 restPoint(int i) const { return still.restPoint(i); }
    decltype(stepping) still;
    int weakIndex;
    Vec3 step;
  };
  StepController stepper{stepping, weak, kStep};
  World weakWorld = c::plateWorld();
  weakWorld.faults = FaultSet(c::Grid::kSize).setWeak(weak, tau, stroke);
  typename TestFixture::template Simulator<StepController> weakSim(stepper, weakWorld,
                                                                   TestFixture::options());
  rq.ticks = 30;
  const RolloutResult w = weakSim.rollout(rq);
  ASSERT_TRUE(w.ok()) << w.message;
  const Vec3 rest = stepper.restPoint(weak), reach = stroke * kStep;
  for (const FingertipFrame& f : w.fingertips) {
    const Vec3 moved = f.positions.row(weak).transpose() - rest;
    const double frac = 1.0 - std::exp(-std::max(0.0, f.t - kStepTime) / tau);
    EXPECT_NEAR((moved - frac * reach).norm(), 0.0, 1e-12) << "t = " << f.t;
  }
}

// An object overhanging a sunken half of the array tips over its edge (dynamic engines).
TYPED_TEST_P(EngineConformance, AnOverhangingObjectTipsOver) {
  if (!TestFixture::kDynamic)
    GTEST_SKIP() << "dynamic engines only: a kinematic object does not tip";
  namespace c = conformance;
  const double xCut = c::kGrid.bounds().center().x();
  // Fingertips right of xCut are 50 cm down: the object, centred 2.5 cm right of the cut,
  // has its centre of mass beyond its support.
  auto ctrl = c::stillController([xCut](double x, double) { return x > xCut ? -0.5 : 0.0; });
  typename TestFixture::template Simulator<decltype(ctrl)> sim(ctrl, c::plateWorld(),
                                                               TestFixture::options());
  RolloutRequest rq;
  rq.start.position = Vec2(xCut + 0.025, c::kGrid.bounds().center().y());
  rq.ticks = 60;
  const RolloutResult r = sim.rollout(rq);
  EXPECT_EQ(r.status, RolloutStatus::kTipped) << r.message;
  EXPECT_FALSE(r.metrics.has_value());
}

// Force-limited fingertips (World::yield): a plate squeezed between a wall fingertip and a
// pusher driven 16 mm into its side (0.04 m/s from t = 0.2 s) ends unresolved without a limit
// (penetration beyond its bound when the pusher is 8 mm in, t = 0.4 s, on both engines); with
// a 20 N limit the fingertips hold back, the squeeze stays at the limit (from t = 0.3 s) and
// the plate level to the end (dynamic engines: the limit is on a contact force). Was
// test_simbody_yield. 12 ticks: each tick at the limit costs Simbody about 1150 steps, 0.4 CPU
// s under the sanitizers (the 20 ticks of before, 32 mm: 8.6 CPU s for the case, now 5.5).
TYPED_TEST_P(EngineConformance, ForceLimitedFingertipsHoldBack) {
  if (!TestFixture::kDynamic) GTEST_SKIP() << "dynamic engines only: no contact forces to limit";
  DELTAARRAY_CONFORMANCE_GAP("ForceLimitedFingertipsHoldBack");
  namespace c = conformance;
  const World plate = c::plateWorld();
  const double r = plate.fingertipRadius;
  const double half = 0.5 * plate.object.sizeX, zMid = r + 0.5 * plate.object.thickness;
  const Vec2 centre = c::kGrid.bounds().center();
  const int wall = *c::kGrid.cellContaining(centre + Vec2(half + r, 0.0));
  const int pusher = *c::kGrid.cellContaining(centre - Vec2(half + r, 0.0));
  constexpr double kPushSpeed = 0.04;  // m/s, from t = 0.2 s
  struct Squeeze {
    const c::Grid& grid() const { return c::kGrid; }
    void setpoints(double t, PointMatrix& P, PointMatrix& V) const {
      for (int i = 0; i < c::Grid::kSize; ++i) {
        P.row(i) << c::kGrid.center(i).x(), c::kGrid.center(i).y(), 0.0;
        V.row(i).setZero();
      }
      P.row(wall) << centre.x() + half + r + 1e-4, centre.y(), zMid;
      const double drive = std::max(0.0, t - 0.2);
      P.row(pusher) << centre.x() - half - r - 1e-4 + kPushSpeed * drive, centre.y(), zMid;
      if (t > 0.2) V(pusher, 0) = kPushSpeed;
    }
    Vec2 centre;
    double half, r, zMid;
    int wall, pusher;
  };
  Squeeze ctrl{centre, half, r, zMid, wall, pusher};
  RolloutRequest rq;
  rq.start.position = centre;
  rq.ticks = 12;
  typename TestFixture::template Simulator<Squeeze> hard(ctrl, plate, TestFixture::options());
  const RolloutResult jammed = hard.rollout(rq);
  EXPECT_EQ(jammed.status, RolloutStatus::kDiverged) << jammed.message;
  EXPECT_NE(jammed.message.find("penetration"), std::string::npos) << jammed.message;
  EXPECT_EQ(jammed.yieldedSteps, 0);
  World world = plate;
  world.yield.maxForce = 20.0;
  typename TestFixture::template Simulator<Squeeze> sim(ctrl, world, TestFixture::options());
  double peak = 0.0;  // largest total normal force while squeezed, N
  rq.onTick = [&](int, const ObjectSample& s) { peak = std::max(peak, s.normalForce); };
  const RolloutResult held = sim.rollout(rq);
  ASSERT_EQ(held.status, RolloutStatus::kOk) << held.message;
  EXPECT_GT(held.yieldedSteps, 0);
  // Both sides at the limit, plus the weight (about 1 N) and the unlimited damping part.
  EXPECT_GT(peak, 2.0 * 20.0 * 0.9);
  EXPECT_LT(peak, 2.0 * 20.0 * 1.2);
  // Level throughout: held, not levered up between the two.
  for (const ObjectSample& s : held.trajectory)
    ASSERT_GT(s.orientation.toRotationMatrix()(2, 2), std::cos(0.05)) << "t = " << s.t << " s";
}

// A cross (not convex) on still fingertips, those under its concave notches
// (inside its convex hull, outside the outline) standing 3 mm higher (conformance::NotchScene):
// a notch fingertip never touches the plate, in any recorded frame, and every fingertip under
// the material does, together carrying the weight (within 1 %), the plate level (tilt under
// 1e-4 rad) and in place (0.1 mm).
// An engine that collided the fingertips with the outline's convex hull or its bounding box
// would rest the plate on the raised notch fingertips.
TYPED_TEST_P(EngineConformance, AFingertipUnderAConcaveNotchCarriesNothing) {
  namespace c = conformance;
  const c::NotchScene scene;
  ASSERT_FALSE(scene.notch.empty()) << "no heading puts a fingertip in a notch, clear of the edge";
  ASSERT_GE(scene.under.size(), 3u);
  c::NotchScene::Still ctrl = scene.controller();
  typename TestFixture::template Simulator<c::NotchScene::Still> sim(ctrl, scene.world,
                                                                     TestFixture::options());
  const RolloutRequest rq = scene.request();
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  for (const FingertipFrame& f : r.fingertips)
    for (int i : scene.notch) {
      EXPECT_FALSE(f.touching(i)) << "notch fingertip " << i << " at t = " << f.t;
      EXPECT_EQ(f.forces.row(i).norm(), 0.0) << "notch fingertip " << i << " at t = " << f.t;
    }
  const FingertipFrame& last = r.fingertips.back();
  const double weight = scene.world.object.mass * scene.world.gravity;
  double carried = 0.0;
  for (int i : scene.under) {
    EXPECT_TRUE(last.touching(i)) << "fingertip " << i << " under the material";
    EXPECT_GT(last.normalForce(i), 0.0) << "fingertip " << i << " under the material";
    carried += last.normalForce(i);
  }
  EXPECT_NEAR(carried, weight, 0.01 * weight);
  const ObjectSample& end = r.trajectory.back();
  const Mat3 R = end.orientation.toRotationMatrix();
  EXPECT_LT(std::hypot(R(0, 2), R(1, 2)), 1e-4) << "tilted";
  EXPECT_LT((end.position.head<2>() - scene.centre).norm(), 1e-4);
}

// The same cross at rest settles level at the depth its contact law gives each fingertip under
// the material for its share of the weight: depthAtForce(m g / n) where the engine has it
// (sim/physics_engine.hpp), else the world's Hunt-Crossley (m g / (n k))^{2/3}; the plate's
// bottom that depth below the fingertips' tops and every recorded depth at it (within 2 %),
// each fingertip carrying its share m g / n (within 1 %: the scene is symmetric under a half
// turn, conformance::NotchScene),
// tilted under 2e-5 rad (1.1 um at the cross's farthest vertex, 53 mm out: about 1 % of
// its 99 um depth).
// Dynamic engines only: the kinematic one has no contact law.
TYPED_TEST_P(EngineConformance, ANonConvexPlateRestsLevelAtItsContactDepth) {
  if (!TestFixture::kDynamic)
    GTEST_SKIP() << "dynamic engines only: a kinematic object rests on the fingertip tops at a "
                    "nominal overlap, without a contact law";
  DELTAARRAY_CONFORMANCE_GAP("ANonConvexPlateRestsLevelAtItsContactDepth");
  namespace c = conformance;
  const c::NotchScene scene;
  ASSERT_GE(scene.under.size(), 3u);
  c::NotchScene::Still ctrl = scene.controller();
  typename TestFixture::template Simulator<c::NotchScene::Still> sim(ctrl, scene.world,
                                                                     TestFixture::options());
  const RolloutRequest rq = scene.request();
  const RolloutResult r = sim.rollout(rq);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  const World& w = scene.world;
  const double share = w.object.mass * w.gravity / static_cast<double>(scene.under.size());
  double depth = std::pow(share / w.contact.stiffness, 2.0 / 3.0);
  if constexpr (detail::has_engine_depth_at_force<TypeParam>::value)
    depth = sim.engine().depthAtForce(share);
  const ObjectSample& end = r.trajectory.back();
  const double bottom = end.position.z() - 0.5 * w.object.thickness;
  std::printf("[ info ] %s: cross at rest on %zu fingertips: sunk %.3f um, law %.3f um\n",
              TypeParam::kName, scene.under.size(), (w.fingertipRadius - bottom) * 1e6,
              depth * 1e6);
  EXPECT_NEAR(w.fingertipRadius - bottom, depth, 0.02 * depth);
  const FingertipFrame& last = r.fingertips.back();
  for (int i : scene.under) {
    EXPECT_NEAR(last.depths[i], depth, 0.02 * depth) << "fingertip " << i;
    EXPECT_NEAR(last.normalForce(i), share, 0.01 * share) << "fingertip " << i;
  }
  const Mat3 R = end.orientation.toRotationMatrix();
  EXPECT_LT(std::hypot(R(0, 2), R(1, 2)), 2e-5) << "tilted";
}

// Several parts (issue 28). Two 85 mm plates 1 mm apart, pushed into each other by 1 N each
// (World::appliedForces, at their centres of mass; more than the fingertips' friction holds),
// slide together and come to rest pressed at 1 N: over the last second (of 2 s) the part-to-part
// contact carries the push (its normal force within 2 % of 1 N: the fingertips' regularised
// friction carries nothing at rest), the plates stand (their centres move under 0.1 mm: on
// MuJoCo they shift by up to 51 um as its box-box contact switches between 6 and 8 points, and
// their vertical velocities chatter at +-1.5 mm/s with a period of two 0.5 ms steps, gone at
// 0.1 ms steps; measured), and they overlap by at most 0.5 mm, measured from their centres'
// distance (side - overlap, the plates staying square to x) and as the engine reports it (the
// deepest part-to-part contact). On frictionless fingertips the pressed pair is not at rest: the
// plates turn together and slide past each other along their common face (MuJoCo, measured).
TYPED_TEST_P(EngineConformance, TwoPartsPressedTogetherAtOneNewtonRestWithinHalfAMillimetre) {
  if constexpr (conformance::multiPartGap<TypeParam>() != nullptr) {
    GTEST_SKIP() << conformance::multiPartGap<TypeParam>();
  } else {
    namespace c = conformance;
    auto ctrl = c::levelController();
    c::TwoPlates scene(0.085, 0.001, c::kGrid.bounds().center() - Vec2(0.043, 0.0));
    scene.world.appliedForces = {Vec3(1.0, 0.0, 0.0), Vec3(-1.0, 0.0, 0.0)};
    typename TestFixture::template Simulator<decltype(ctrl)> sim(ctrl, scene.world,
                                                                 TestFixture::options());
    RolloutRequest rq = scene.request;
    rq.ticks = 40;  // at rest by 0.35 s (MuJoCo)
    double force = 0.0, deepest = 0.0;
    int samples = 0;
    rq.onPartsTick = [&](int tick, const std::vector<ObjectSample>&) {
      if (tick < 20) return;
      const PartContactSummary pc = sim.engine().partContacts();
      force += pc.normalForce;
      deepest = std::max(deepest, pc.maxPenetration);
      ++samples;
    };
    const RolloutResult r = sim.rollout(rq);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.otherTrajectories.size(), 1u);
    ASSERT_GT(samples, 0);
    EXPECT_NEAR(force / samples, 1.0, 0.02);
    EXPECT_LE(deepest, 0.0005);
    // The deepest after any engine step covers the sampled ones. It includes the plates'
    // impact after their 1 mm run-up, which is not rest: 0.56 mm on Simbody, measured.
    EXPECT_GE(r.maxPartPenetration, deepest);
    EXPECT_GE(r.partContactEvents, 1);
    for (std::size_t k = 20; k < r.trajectory.size(); ++k) {
      const ObjectSample &a = r.trajectory[k], &b = r.otherTrajectories[0][k];
      EXPECT_GE(b.position.x() - a.position.x(), scene.side - 0.0005) << "at t = " << a.t;
      EXPECT_LT((a.position - r.trajectory[20].position).norm(), 1e-4) << "at t = " << a.t;
      EXPECT_LT((b.position - r.otherTrajectories[0][20].position).norm(), 1e-4)
          << "at t = " << a.t;
    }
  }
}

// A plate sliding at 0.1 m/s into a resting one 1 mm ahead, both released 20 mm above the
// fingertips: the collision, in flight, sets the resting plate moving, and the two plates'
// momentum along x when they land (t = 0.05 s, fallen 12 mm) is the start's within 2 %, and they
// part no faster than they met. Not on
// a floor of fingertips: one is flat only away from the plates' edges and their contacts' rims,
// and on frictionless fingertips a 75 mm plate sliding at 20 mm/s alone pitches and speeds up
// by 32 % in 0.35 s (MuJoCo, measured; the rim of a contact, not the collision).
TYPED_TEST_P(EngineConformance, APartSlidingIntoARestingOneConservesMomentum) {
  if constexpr (conformance::multiPartGap<TypeParam>() != nullptr) {
    GTEST_SKIP() << conformance::multiPartGap<TypeParam>();
  } else {
    namespace c = conformance;
    auto ctrl = c::levelController();
    c::TwoPlates scene(0.085, 0.001, c::kGrid.bounds().center() - Vec2(0.043, 0.0));
    typename TestFixture::template Simulator<decltype(ctrl)> sim(ctrl, scene.world,
                                                                 TestFixture::options());
    RolloutRequest rq = scene.request;
    const double v0 = 0.1, above = 0.020;
    rq.start.velocity = Vec3(v0, 0.0, 0.0);
    rq.start.bottomZ = sim.restingBottomZ(rq.start.position, 0.0) + above;
    rq.otherStarts[0].bottomZ = rq.start.bottomZ;
    rq.ticks = 1;
    const RolloutResult r = sim.rollout(rq);
    ASSERT_TRUE(r.ok()) << r.message;
    const ObjectSample &a = r.trajectory.back(), &b = r.otherTrajectories[0].back();
    EXPECT_EQ(a.contacts + b.contacts, 0) << "landed before the end of the tick";
    EXPECT_GT(b.linearVelocity.x(), 0.3 * v0) << "the resting plate was not hit";
    const double m = scene.world.object.mass;
    EXPECT_NEAR((m * a.linearVelocity.x() + m * b.linearVelocity.x()) / (m * v0), 1.0, 0.02);
    // And the collision makes no energy: they part at most as fast as they met (restitution
    // <= 1; Simbody's cap without kPartStepTravel rebounded at 2.33, measured).
    EXPECT_LE(b.linearVelocity.x() - a.linearVelocity.x(), v0);
  }
}

REGISTER_TYPED_TEST_SUITE_P(
    EngineConformance, RepeatedRolloutsAreBitIdentical, RecordedFramesMatchTheSamples,
    APlateAtRestIsOkAndCarriesItsWeight, CarriedOffTheEdgeTheRolloutEnds, StopWhenStopsAtItsTick,
    FaultsPlaceTheRecordedFingertips, AnOverhangingObjectTipsOver, ForceLimitedFingertipsHoldBack,
    AReleasedPlateFallsFreelyLandsOnTimeAndRests, UniformFieldCarriesAtTheNoSlipSpeed,
    RotationFieldTurnsAtTheNoSlipYawRate, AFingertipJumpThroughThePlateIsTunnelled,
    AFingertipUnderAConcaveNotchCarriesNothing, ANonConvexPlateRestsLevelAtItsContactDepth,
    TwoPartsPressedTogetherAtOneNewtonRestWithinHalfAMillimetre,
    APartSlidingIntoARestingOneConservesMomentum);

}  // namespace deltaarray::test
