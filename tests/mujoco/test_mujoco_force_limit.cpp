// The MuJoCo engine in a force-limited world (World::yield; issue 26): its elastic contact
// force follows Hunt-Crossley from the resting load up, max(K x, k x^{3/2}), so a fingertip
// at the limit presses with the limit at the depth the protocol yields it at
// (Engine::depthAtForce()); below the resting load, and in a world without a limit, it is
// the linear contact of mapContact(), bit for bit (docs/physics.md, "MuJoCo engine").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mujoco_support.hpp"
#include "test_support.hpp"

#if DELTAARRAY_TEST_WITH_SIMBODY
#include <deltaarray/simbody/simbody.hpp>
#endif

namespace mujoco_force_limit_test {

namespace da = deltaarray;
using Grid = da::HexGrid<8, 8>;

static_assert(da::detail::has_engine_depth_at_force<da::mujoco::Engine>::value);

// The conformance suite's plate (nine cells, 100 g) resting level on 8x8 fingertips at z = 0,
// and one fingertip (the wall of EngineConformance.ForceLimitedFingertipsHoldBack) pressed
// `depth` into its +x side face at mid-height, all at rest.
class PressSource final : public da::FingertipSource {
 public:
  PressSource(const Grid& grid, const da::World& world) : grid_(grid) {
    half_ = 0.5 * world.object.sizeX;
    r_ = world.fingertipRadius;
    zMid_ = r_ + 0.5 * world.object.thickness;
    centre_ = grid.bounds().center();
    wall_ = *grid.cellContaining(centre_ + da::Vec2(half_ + r_, 0.0));
  }
  int fingertipCount() const override { return Grid::kSize; }
  void fingertips(double, da::PointMatrix& P, da::PointMatrix& V) const override {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << grid_.center(i).x(), grid_.center(i).y(), 0.0;
      V.row(i).setZero();
    }
    if (depth >= 0.0) P.row(wall_) << centre_.x() + half_ + r_ - depth, centre_.y(), zMid_;
  }
  // The plate level on the fingertips' tops (not on the pressed one: levelStart() would).
  da::BodyState start() const {
    da::BodyState s;
    s.position << centre_, zMid_;
    return s;
  }
  int wall() const { return wall_; }
  double depth = -1.0;  // m; < 0: the wall fingertip stays at its cell centre

 private:
  Grid grid_;
  da::Vec2 centre_;
  double half_ = 0.0, r_ = 0.0, zMid_ = 0.0;
  int wall_ = -1;
};

struct PressScene {
  Grid grid{0.0375};
  da::World world;
  PressScene() { world.object = da::test::nineCells(grid); }
  // The load per contact the engine matches its stiffness at for the plate resting on the
  // array (12 fingertips): the conformance scene's mapping.
  double restingLoad() const {
    PressSource rest(grid, world);
    da::mujoco::Engine e(world, Grid::kSize, rest);
    e.reset(rest.start(), da::FingertipMotion{});
    return e.mapping().referenceLoad;
  }
};

// The elastic force of the wall fingertip's contact pressed to each depth, read at rest
// (t = 0, no velocity): the force law itself.
template <typename Engine>
std::vector<double> pressForces(const da::World& world, const std::vector<double>& depths,
                                const typename Engine::Options& options,
                                std::vector<double>* measuredDepths = nullptr) {
  const Grid grid(0.0375);
  PressSource source(grid, world);
  Engine e(world, Grid::kSize, source, options);
  std::vector<double> forces;
  for (const double x : depths) {
    source.depth = x;
    e.reset(source.start(), da::FingertipMotion{});
    da::FingertipFrame frame;
    e.contacts(&frame);
    forces.push_back(frame.forces.row(source.wall()).norm());
    if (measuredDepths) measuredDepths->push_back(frame.depths[source.wall()]);
  }
  return forces;
}

const std::vector<double> kDepths = {0.05e-3, 0.1e-3, 0.2e-3, 0.5e-3, 1e-3,
                                     1.5e-3,  2e-3,   2.5e-3, 3e-3};

// Fails on the old engine, which refused a force-limited world (its linear contact carried
// 3.2 N at the Hunt-Crossley depth of 20 N).
TEST(MujocoForceLimit, ContactCarriesHuntCrossleysForceFromTheRestingLoadUp) {
  PressScene s;
  const double f0 = s.restingLoad();
  const double k = s.world.contact.stiffness;
  const double x0 = std::pow(f0 / k, 2.0 / 3.0), K = f0 / x0;
  da::mujoco::EngineOptions o;
  o.referenceLoad = f0;  // the pressed fingertip would change the start's support count
  da::World limited = s.world;
  limited.yield.maxForce = 20.0;
  std::vector<double> depths;
  const std::vector<double> f = pressForces<da::mujoco::Engine>(limited, kDepths, o, &depths);
  for (std::size_t i = 0; i < kDepths.size(); ++i) {
    const double x = kDepths[i];
    EXPECT_NEAR(depths[i], x, 1e-9);
    const double law = x <= x0 ? K * x : k * std::pow(x, 1.5);  // max(K x, k x^1.5)
    EXPECT_NEAR(f[i], law, 1e-3 * law) << "x = " << x << " m";
  }
  // At the depth the protocol yields a fingertip at, the contact carries the limit.
  PressSource source(s.grid, limited);
  da::mujoco::Engine e(limited, Grid::kSize, source, o);
  source.depth = 0.0;
  e.reset(source.start(), da::FingertipMotion{});
  const double yieldDepth = e.depthAtForce(20.0);
  EXPECT_NEAR(yieldDepth, std::pow(20.0 / k, 2.0 / 3.0), 1e-15);
  const std::vector<double> atLimit =
      pressForces<da::mujoco::Engine>(limited, {yieldDepth}, o, nullptr);
  EXPECT_NEAR(atLimit[0], 20.0, 0.02);
  // Without a limit the contact is linear at every depth (the old law, unchanged).
  const std::vector<double> linear =
      pressForces<da::mujoco::Engine>(s.world, {x0 / 2.0, yieldDepth}, o, nullptr);
  EXPECT_NEAR(linear[0], K * x0 / 2.0, 1e-3 * K * x0 / 2.0);
  EXPECT_NEAR(linear[1], K * yieldDepth, 1e-3 * K * yieldDepth);
}

#if DELTAARRAY_TEST_WITH_SIMBODY
static_assert(!da::detail::has_engine_depth_at_force<da::simbody::Engine>::value);

// The same presses on Simbody: its contact is the world's Hunt-Crossley law; MuJoCo's agrees
// with it from the resting depth up.
TEST(MujocoForceLimit, AgreesWithSimbodysContactAboveTheRestingDepth) {
  PressScene s;
  da::mujoco::EngineOptions o;
  o.referenceLoad = s.restingLoad();
  const double x0 = std::pow(o.referenceLoad / s.world.contact.stiffness, 2.0 / 3.0);
  da::World limited = s.world;
  limited.yield.maxForce = 20.0;
  const std::vector<double> mj = pressForces<da::mujoco::Engine>(limited, kDepths, o);
  const std::vector<double> sb =
      pressForces<da::simbody::Engine>(limited, kDepths, da::simbody::EngineOptions{});
  for (std::size_t i = 0; i < kDepths.size(); ++i) {
    if (kDepths[i] <= x0) continue;
    EXPECT_NEAR(mj[i], sb[i], 1e-3 * sb[i]) << "x = " << kDepths[i] << " m";
  }
}
#endif

// Below the reference load the force-limited world's contact is the linear one, bit for bit
// (and so is the forward dynamics MuJoCo computes around the stiffened rows): a plate carried
// by the 2-phase gait for 0.5 s with the stiffness matched at 5 N per contact, which no
// contact reaches.
TEST(MujocoForceLimit, BelowTheReferenceLoadTheContactIsTheLinearOneBitForBit) {
  using Gait = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField>;
  const Grid grid(0.0375);
  da::ControllerOptions co;
  co.restHeight = 0.002;
  const Gait ctrl(grid, da::TwoPhase{}, da::Ellipse(da::EllipseParams{0.008, 0.004, 0.5}),
                  da::UniformField::fromAngle(0.0, 0.05), co);
  const da::test::ControllerSource<Gait> source(ctrl);
  da::World world;
  world.object = da::test::nineCells(grid);
  da::World limited = world;
  limited.yield.maxForce = 20.0;
  da::mujoco::EngineOptions o;
  o.referenceLoad = 5.0;  // x0 = 0.85 mm (at 1 N, x0 = 0.29 mm, one contact reached 0.31 mm)
  const da::FingertipMotion motion{da::test::peakSpeed(source, 0.5), 0.5};
  const da::BodyState start = da::test::levelStart(world.object, source, world.fingertipRadius,
                                                   grid.bounds().center(), 0.0);
  auto run = [&](const da::World& w, bool stiffens) {
    da::mujoco::Engine e(w, Grid::kSize, source, o);
    e.reset(start, motion);
    EXPECT_EQ(e.mapping().stiffens(), stiffens);
    double deepest = 0.0;
    da::test::BareRollout r =
        da::test::runTicks<da::mujoco::Engine>(e, 10, 0.05, [&](const da::mujoco::Engine& en) {
          deepest = std::max(deepest, en.contacts().maxPenetration);
        });
    EXPECT_FALSE(r.failure.has_value());
    EXPECT_LT(deepest, e.mapping().referencePenetration);
    EXPECT_GT(deepest, 0.0);
    return r.trajectory;
  };
  const da::ObjectTrajectory a = run(world, false), b = run(limited, true);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << "t = " << a[i].t;
    EXPECT_EQ(a[i].linearVelocity, b[i].linearVelocity) << "t = " << a[i].t;
    EXPECT_EQ(a[i].linearAcceleration, b[i].linearAcceleration) << "t = " << a[i].t;
    EXPECT_EQ(a[i].normalForce, b[i].normalForce) << "t = " << a[i].t;
  }
  EXPECT_GT(a.back().position.x() - a.front().position.x(), 0.005);  // it was carried
}

TEST(MujocoForceLimit, DepthAtForceInvertsTheContactLaw) {
  const da::ContactModel hc;
  const double f0 = 0.1 * 9.81 / 12.0, mass = 0.1 / 12.0, v = 0.31321;
  const da::mujoco::ContactMapping lin = da::mujoco::mapContact(hc, f0, mass, v);
  const da::mujoco::ContactMapping hcAbove = da::mujoco::mapContact(hc, f0, mass, v, true);
  EXPECT_FALSE(lin.stiffens());
  ASSERT_TRUE(hcAbove.stiffens());
  // Everything but the law above f0 is the same mapping.
  EXPECT_EQ(hcAbove.stiffness, lin.stiffness);
  EXPECT_EQ(hcAbove.damping, lin.damping);
  EXPECT_EQ(hcAbove.frictionSlope, lin.frictionSlope);
  const double x0 = lin.referencePenetration;
  // Continuous at x0, where the secant meets Hunt-Crossley.
  EXPECT_NEAR(hcAbove.elasticForce(x0 * (1.0 + 1e-12)), f0, 1e-12);
  EXPECT_NEAR(hcAbove.elasticForce(x0), f0, 1e-15);
  for (const double F : {0.5 * f0, f0, 2.0 * f0, 1.0, 20.0}) {
    EXPECT_NEAR(hcAbove.elasticForce(hcAbove.depthAtForce(F)), F, 1e-12 * F) << F;
    EXPECT_NEAR(lin.elasticForce(lin.depthAtForce(F)), F, 1e-12 * F) << F;
    EXPECT_NEAR(lin.depthAtForce(F), F / lin.stiffness, 1e-18) << F;
  }
  EXPECT_NEAR(hcAbove.depthAtForce(20.0), std::pow(20.0 / hc.stiffness, 2.0 / 3.0), 1e-15);
  EXPECT_NEAR(hcAbove.depthAtForce(0.5 * f0), 0.5 * f0 / lin.stiffness, 1e-18);
  // The energy is the force's integral (central differences, both sides of x0).
  for (const double x : {0.5 * x0, 2.0 * x0, 2e-3}) {
    const double h = 1e-3 * x;
    EXPECT_NEAR((hcAbove.elasticEnergy(x + h) - hcAbove.elasticEnergy(x - h)) / (2.0 * h),
                hcAbove.elasticForce(x), 1e-6 * hcAbove.elasticForce(x))
        << x;
  }
  EXPECT_EQ(lin.elasticEnergy(2e-3), 0.5 * lin.stiffness * 2e-3 * 2e-3);
  da::test::expectInvalid([&] { hcAbove.depthAtForce(0.0); }, "newtons");
  da::test::expectInvalid([&] { hcAbove.depthAtForce(std::nan("")); }, "newtons");
  // The engine's law is per rollout: asked before reset() it says so.
  PressScene s;
  PressSource source(s.grid, s.world);
  const da::mujoco::Engine e(s.world, Grid::kSize, source);
  da::test::expectInvalid([&] { e.depthAtForce(20.0); }, "call reset()");
}

}  // namespace mujoco_force_limit_test
