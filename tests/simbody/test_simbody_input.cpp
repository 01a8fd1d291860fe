// Bad input never reaches Simbody (which accepts some of it silently and aborts on other):
// every case below must throw deltaarray::invalid_argument.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "test_support.hpp"

namespace {

using namespace deltaarray;
using deltaarray::test::arrayCentre;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Controller = ArrayController<HexGrid<8, 8>, TwoPhase, Ellipse, UniformField>;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Controller makeController() {
  return Controller(HexGrid<8, 8>(0.0375), TwoPhase{}, Ellipse{}, UniformField(Vec2(0.05, 0)));
}

void expectSceneRejected(World world) {
  Controller ctrl = makeController();
  world.object = nineCellSquare(ctrl.grid());
  EXPECT_THROW(simbody::ArraySimulator<Controller>(ctrl, world), invalid_argument);
}

void expectSceneRejected(const simbody::EngineOptions& opts) {
  Controller ctrl = makeController();
  EXPECT_THROW(
      simbody::ArraySimulator<Controller>(ctrl, worldOf(nineCellSquare(ctrl.grid())), opts),
      invalid_argument);
}

TEST(SimbodyInput, RejectsBadFingertipRadius) {
  for (double r : {kNan, kInf, 0.0, -0.006}) {
    World o;
    o.fingertipRadius = r;
    expectSceneRejected(o);
  }
}

TEST(SimbodyInput, RejectsBadContactParameters) {
  for (double v : {kNan, 0.0, -1.0}) {
    World o;
    o.contact.stiffness = v;
    expectSceneRejected(o);
    o = {};
    o.contact.transitionVelocity = v;
    expectSceneRejected(o);
  }
  for (double v : {kNan, -0.1}) {
    World o;
    o.contact.dissipation = v;
    expectSceneRejected(o);
    o = {};
    o.contact.dynamicFriction = v;
    expectSceneRejected(o);
    o = {};
    o.contact.staticFriction = v;
    expectSceneRejected(o);
  }
  World o;  // static friction below dynamic
  o.contact.staticFriction = 0.5;
  o.contact.dynamicFriction = 0.6;
  expectSceneRejected(o);
}

TEST(SimbodyInput, RejectsBadIntegratorSettings) {
  // Simbody aborts the process on setAccuracy(NaN): it must never get there.
  for (double a : {kNan, kInf, 0.0, -1e-3, 2.0}) {
    simbody::EngineOptions o;
    o.accuracy = a;
    expectSceneRejected(o);
  }
  for (double dt : {kNan, 0.0, -0.05}) {
    World o;
    o.tickLength = dt;
    expectSceneRejected(o);
  }
  simbody::EngineOptions o;
  o.maxStepSize = -1.0;
  expectSceneRejected(o);
  World w;
  w.gravity = kNan;
  expectSceneRejected(w);
}

// Issue 10 item 4: Simbody asserts 0 < accuracy < 1 (abort, rc 134, at the first rollout),
// and an IntegratorKind outside its enumerators left the integrator null (segfault). Both
// must be rejected when the scene is built, naming what was expected and what came.
TEST(SimbodyInput, RejectsAccuracyOneAndUnknownIntegrators) {
  for (double a : {1.0, 1.5}) {
    simbody::EngineOptions o;
    o.accuracy = a;
    expectSceneRejected(o);
  }
  for (int k : {-1, 5, 99}) {
    simbody::EngineOptions o;
    o.integrator = static_cast<simbody::IntegratorKind>(k);
    expectSceneRejected(o);
    Controller ctrl = makeController();
    std::string what;
    try {
      simbody::ArraySimulator<Controller> sim(ctrl, worldOf(nineCellSquare(ctrl.grid())), o);
    } catch (const invalid_argument& e) {
      what = e.what();
    }
    EXPECT_NE(what.find("simbody::EngineOptions: integrator"), std::string::npos) << what;
    EXPECT_NE(what.find("got " + std::to_string(k)), std::string::npos) << what;
  }
  // The largest accuracy Simbody takes still runs.
  Controller ctrl = makeController();
  simbody::EngineOptions o;
  o.accuracy = 0.999;
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(nineCellSquare(ctrl.grid())), o);
  RolloutRequest req;
  req.start.position = arrayCentre(ctrl.grid());
  req.ticks = 2;
  EXPECT_NO_THROW(sim.rollout(req));
}

TEST(SimbodyInput, RejectsBadObjects) {
  Controller ctrl = makeController();
  ObjectSpec spec = nineCellSquare(ctrl.grid());
  spec.mass = kNan;  // Simbody would silently accept a NaN mass
  EXPECT_THROW(simbody::ArraySimulator<Controller>(ctrl, worldOf(spec)), invalid_argument);
  spec = nineCellSquare(ctrl.grid());
  spec.sizeX = -0.1;
  EXPECT_THROW(simbody::ArraySimulator<Controller>(ctrl, worldOf(spec)), invalid_argument);
  spec = nineCellSquare(ctrl.grid());
  spec.thickness = kInf;
  EXPECT_THROW(simbody::ArraySimulator<Controller>(ctrl, worldOf(spec)), invalid_argument);
}

TEST(SimbodyInput, RejectsDefectsThatDoNotMatchTheGrid) {
  World o;
  o.baseZOffsets = Eigen::VectorXd::Zero(63);
  expectSceneRejected(o);
  o.baseZOffsets = Eigen::VectorXd::Zero(64);
  o.baseZOffsets[5] = kNan;
  expectSceneRejected(o);
}

TEST(SimbodyInput, RejectsBadRolloutRequests) {
  Controller ctrl = makeController();
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(nineCellSquare(ctrl.grid())));
  const Vec2 c = arrayCentre(ctrl.grid());
  RolloutRequest rq;
  rq.start.position = c;
  rq.ticks = 0;
  EXPECT_THROW(sim.rollout(rq), invalid_argument);
  rq.ticks = 2;
  rq.start.position = Vec2(kNan, 0.1);
  EXPECT_THROW(sim.rollout(rq), invalid_argument);
  rq.start.position = c;
  rq.start.yaw = kInf;
  EXPECT_THROW(sim.rollout(rq), invalid_argument);
  rq.start.yaw = 0.0;
  rq.start.velocity = Vec3(kNan, 0, 0);
  EXPECT_THROW(sim.rollout(rq), invalid_argument);
  rq.start.velocity.setZero();
  rq.metrics.spacing = 0.0;
  EXPECT_THROW(sim.rollout(rq), invalid_argument);
  rq.metrics.spacing = 0.0375;
  EXPECT_NO_THROW(sim.rollout(rq));
}

TEST(SimbodyInput, RejectsAnObjectOffTheArray) {
  Controller ctrl = makeController();
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(nineCellSquare(ctrl.grid())));
  RolloutRequest rq;
  rq.ticks = 2;
  rq.start.position = ctrl.grid().bounds().max() + Vec2(0.05, 0.05);
  EXPECT_THROW(sim.rollout(rq), invalid_argument);
  rq.start.position = Vec2(-0.5, 0.1);
  EXPECT_THROW(sim.rollout(rq), invalid_argument);
}

TEST(SimbodyInput, RejectsAnObjectIntersectingTheFingertips) {
  Controller ctrl = makeController();
  simbody::ArraySimulator<Controller> sim(ctrl, worldOf(nineCellSquare(ctrl.grid())));
  RolloutRequest rq;
  rq.ticks = 2;
  rq.start.position = arrayCentre(ctrl.grid());
  const double rest = sim.restingBottomZ(rq.start.position, 0.0);
  rq.start.bottomZ = rest - 0.001;  // 1 mm inside the highest fingertip
  EXPECT_THROW(sim.rollout(rq), invalid_argument);
  rq.start.bottomZ = rest + 0.002;  // dropped from 2 mm: fine
  EXPECT_EQ(sim.rollout(rq).status, RolloutStatus::kOk);
}

}  // namespace
