// A polygon object (ObjectSpec::shaped, issue 27) in the MuJoCo engine: its convex pieces as
// mesh geoms (docs/physics.md, "MuJoCo engine"). The benchmark star rests at its weight and is
// carried at Simbody's speed; a rectangle given as a polygon behaves as the cuboid does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <deltaarray/geometry/geometry.hpp>

#include "mujoco_support.hpp"
#include "test_support.hpp"

#if DELTAARRAY_HAVE_SIMBODY
#include <deltaarray/simbody/simbody.hpp>
#endif

// One namespace for the whole file, as in the unity-built test_mujoco.
namespace mujoco_polygon_test {

using namespace deltaarray;
using deltaarray::test::BareRollout;
using deltaarray::test::ControllerSource;
using deltaarray::test::FunctionSource;
using deltaarray::test::levelStart;
using deltaarray::test::nineCells;
using deltaarray::test::Rested;
using deltaarray::test::runTicks;

using PolygonGrid = HexGrid<8, 8>;
using PolygonGait = ArrayController<PolygonGrid, TwoPhase, Ellipse, UniformField>;

const PolygonGrid kPolygonGrid(0.0375);

ObjectSpec star() {
  return ObjectSpec::shaped(benchmarkShape("star"));
}

// The 9-cell plate's rectangle as a polygon (counter-clockwise, centred on the origin).
ObjectSpec nineCellRectangle() {
  const ObjectSpec box = nineCells(kPolygonGrid);
  const double hx = 0.5 * box.sizeX, hy = 0.5 * box.sizeY;
  Polygon2 v(2, 4);
  v << -hx, hx, hx, -hx, -hy, -hy, hy, hy;
  return ObjectSpec::shaped(PlanarShape::polygon(v, box.thickness, box.mass, 4));
}

// @p object carried by the uniform field along +x at 0.05 m/s for @p ticks ticks of 0.05 s
// from the array's centre.
BareRollout carryOnMujoco(const ObjectSpec& object, int ticks) {
  PolygonGait ctrl(kPolygonGrid, TwoPhase{}, Ellipse(EllipseParams{}),
                   UniformField::fromAngle(0.0, 0.05));
  ControllerSource<PolygonGait> source(ctrl);
  World w;
  w.object = object;
  mujoco::Engine e(w, 64, source);
  e.reset(levelStart(w.object, source, w.fingertipRadius, kPolygonGrid.bounds().center(), 0.0),
          FingertipMotion{deltaarray::test::peakSpeed(source, 0.5), 0.5});
  return runTicks(e, ticks, 0.05);
}

double speedAlongX(const ObjectTrajectory& trajectory) {
  MetricsOptions mo;
  mo.direction = Vec2::UnitX();
  return computeMetrics(trajectory, mo).averageSpeedAlong;
}

// The body MuJoCo compiled: one mesh geom per convex piece, and the shape's mass and full
// inertia (the parallelogram's has products of inertia: MuJoCo diagonalises it into
// body_inertia and body_iquat), not the meshes'.
TEST(MujocoPolygon, TheBodyIsTheConvexPiecesWithTheShapesInertia) {
  World w;
  w.object = star();
  const FunctionSource source = deltaarray::test::stillSource(kPolygonGrid);
  const mujoco::Engine starEngine(w, 64, source);
  const int pieces = static_cast<int>(convexPartition(*w.object.planarShape).size());
  EXPECT_GT(pieces, 1);  // a non-convex outline
  EXPECT_EQ(starEngine.model()->ngeom, 64 + pieces);
  w.object = ObjectSpec::shaped(benchmarkShape("parallelogram"));
  const Mat3 I = w.object.inertia();
  ASSERT_GT(std::abs(I(0, 1)), 0.01 * I(0, 0));  // not principal in the body axes
  const mujoco::Engine e(w, 64, source);
  const mjModel* m = e.model();
  const int b = mj_name2id(m, mjOBJ_BODY, "object");
  EXPECT_DOUBLE_EQ(m->body_mass[b], w.object.mass);
  const Eigen::Quaterniond q(m->body_iquat[4 * b], m->body_iquat[4 * b + 1],
                             m->body_iquat[4 * b + 2], m->body_iquat[4 * b + 3]);
  const Vec3 principal(m->body_inertia[3 * b], m->body_inertia[3 * b + 1],
                       m->body_inertia[3 * b + 2]);
  const Mat3 R = q.normalized().toRotationMatrix();
  const Mat3 compiled = R * principal.asDiagonal() * R.transpose();
  EXPECT_LT((compiled - I).norm(), 1e-9 * I.norm()) << compiled << "\n vs\n" << I;
}

TEST(MujocoPolygon, TheStarRestsAtItsWeightAndStaysPut) {
  const ObjectSpec s = star();
  Rested r(s, 3.0);
  ASSERT_FALSE(r.run.failure) << *r.run.failure;
  const ContactSummary cs = r.engine->contacts();
  const double weight = s.mass * r.world.gravity;
  std::printf("[ info ] star at rest: normal force %.5g N (weight %.5g N), %d fingertips\n",
              cs.normalForce, weight, cs.contacts);
  EXPECT_NEAR(cs.normalForce, weight, 0.01 * weight);
  EXPECT_NEAR(cs.force.z(), weight, 1e-3 * weight);
  EXPECT_GE(cs.contacts, 3);
  const deltaarray::test::RestDrift drift = deltaarray::test::restDrift(r.run);
  EXPECT_LT(drift.horizontal, 2e-4);
  // MuJoCo's sphere-mesh depths (MPR, below) wander by a few um as the fingertips'
  // portals change; the plate's analytic box holds 1e-6 m (measured here: 1.5e-6 m).
  EXPECT_LT(drift.vertical, 5e-6);
  EXPECT_LT(drift.yaw, 0.005);
}

// Not equal: MuJoCo collides a sphere with a box analytically but with a mesh through its
// general convex collision (libccd's MPR), whose depth and normal are the portal's where the
// ray between the two geoms' centres leaves their Minkowski difference, not the closest
// points': a resting fingertip's depth is off by up to 35 um of the 40-90 um mapped depths
// (measured; the sum, so the weight carried, stays: 1 % below), so the rectangle rests tilted
// by a few um against the box and its carry differs by tens of um. A tighter
// mpr_tolerance (1e-10, 200 iterations) does not change this (measured 6.6e-6 m rest,
// 3.9e-5 m carry): it is MPR's depth, not its convergence. Measured: 5.6e-6 m apart at rest,
// 3.3e-5 m over 1 s of gait (of 3.2e-2 m travelled, 0.1 %).
TEST(MujocoPolygon, ARectanglePolygonRestsAndCarriesAsTheCuboid) {
  const ObjectSpec cuboid = nineCells(kPolygonGrid);
  const Rested box(cuboid, 1.0), poly(nineCellRectangle(), 1.0);
  ASSERT_FALSE(box.run.failure) << *box.run.failure;
  ASSERT_FALSE(poly.run.failure) << *poly.run.failure;
  const double heightGap =
      std::abs(box.run.trajectory.back().position.z() - poly.run.trajectory.back().position.z());
  const BareRollout boxCarry = carryOnMujoco(cuboid, 20),
                    polyCarry = carryOnMujoco(nineCellRectangle(), 20);
  ASSERT_FALSE(boxCarry.failure) << *boxCarry.failure;
  ASSERT_FALSE(polyCarry.failure) << *polyCarry.failure;
  double gap = 0.0;
  for (std::size_t k = 0; k < boxCarry.trajectory.size(); ++k)
    gap =
        std::max(gap, (boxCarry.trajectory[k].position - polyCarry.trajectory[k].position).norm());
  const double travel =
      boxCarry.trajectory.back().position.x() - boxCarry.trajectory.front().position.x();
  std::printf(
      "[ info ] rectangle polygon vs cuboid: rest height %.3g m apart; over 1 s of gait "
      "%.3g m apart (the cuboid travelled %.4g m)\n",
      heightGap, gap, travel);
  EXPECT_GT(travel, 0.02);
  EXPECT_LT(heightGap, 1e-5);
  EXPECT_LT(gap, 1e-4);
  // At rest the rectangle still carries its weight (MPR's depth errors cancel in the sum).
  const double weight = cuboid.mass * poly.world.gravity;
  EXPECT_NEAR(poly.engine->contacts().normalForce, weight, 0.01 * weight);
}

#if DELTAARRAY_HAVE_SIMBODY
TEST(MujocoPolygon, CarriesTheStarAtSimbodysSpeed) {
  constexpr int kTicks = 40;
  PolygonGait ctrl(kPolygonGrid, TwoPhase{}, Ellipse(EllipseParams{}),
                   UniformField::fromAngle(0.0, 0.05));
  World world;
  world.object = star();
  simbody::ArraySimulator<PolygonGait> sim(ctrl, world, simbody::EngineOptions{});
  RolloutRequest rq;
  rq.start.position = kPolygonGrid.bounds().center();
  rq.ticks = kTicks;
  rq.metrics.direction = Vec2::UnitX();
  const RolloutResult ref = sim.rollout(rq);
  ASSERT_EQ(ref.status, RolloutStatus::kOk) << ref.message;
  const double simbodySpeed = ref.metrics->averageSpeedAlong;
  const BareRollout mj = carryOnMujoco(world.object, kTicks);
  ASSERT_FALSE(mj.failure) << *mj.failure;
  const double mujocoSpeed = speedAlongX(mj.trajectory);
  const Vec3 d = mj.trajectory.back().position - mj.trajectory.front().position;
  std::printf(
      "[ info ] star along +x: MuJoCo %.5g m/s, Simbody %.5g m/s (%+.2f %%); MuJoCo "
      "moved (%.4f, %.4f) m\n",
      mujocoSpeed, simbodySpeed, 100.0 * (mujocoSpeed / simbodySpeed - 1.0), d.x(), d.y());
  EXPECT_GT(simbodySpeed, 0.02);
  EXPECT_LT(std::abs(d.y()), 0.1 * d.x());  // along the field, not across it
  EXPECT_NEAR(mujocoSpeed, simbodySpeed, 0.025 * simbodySpeed);
}
#endif

}  // namespace mujoco_polygon_test
