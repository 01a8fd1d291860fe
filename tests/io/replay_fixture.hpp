#pragma once
// A kinematic rollout record for the replay tests (no physics engine): an 8x8 hex array runs
// the 2-phase ellipse gait with a radial attractor (two raised wall deltas, a dead, a stuck
// and a weak delta, the dead one in the controller's fault mask) while a 90 x 50 mm cuboid
// (or any object given) glides from start to goal, turning, resting on the highest fingertip under
// it. Every number is known, so a replay of it can be checked against the record exactly.

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/replay.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>

namespace deltaarray::test {

/// A scene and its record, ready for io::writeReplay.
struct ReplayCase {
  io::ReplayScene scene;
  ObjectTrajectory trajectory;
  FingertipRecord fingertips;
};

/// The object's planar pose at fraction @p u in [0, 1] of the synthetic rollout: a smooth
/// step from @p a to @p b.
inline Pose2 syntheticPose(const Pose2& a, const Pose2& b, double u) {
  const double s = u * u * (3.0 - 2.0 * u);
  return Pose2(a.position() + s * (b.position() - a.position()), a.yaw + s * (b.yaw - a.yaw));
}

/// The kinematic record of @p ticks ticks of @p tickLength s (see the file comment); the
/// field is recorded every tick when @p fieldEveryTick; with @p footprint only the deltas
/// under the object run their gait (footprint activation), the others park. @p object is the
/// carried object (the file comment's cuboid unless given: any shape, a polygon too).
inline ReplayCase syntheticReplay(int ticks, double tickLength = 0.05, bool fieldEveryTick = false,
                                  bool footprint = false,
                                  const ObjectSpec& object = ObjectSpec::cuboid(0.09, 0.05, 0.01,
                                                                                0.1)) {
  using Grid = HexGrid<8, 8>;
  using Field = WithWalls<RadialAttractor>;
  const Grid grid;
  const Box2 b = grid.bounds();
  const Pose2 start(b.min() + 0.3 * b.sizes(), 0.3), goal(b.min() + 0.68 * b.sizes(), 1.2);
  WallMask walls(Grid::kSize);
  walls.raise(Grid::kSize - 1);
  walls.raise(Grid::kSize - 2);
  ArrayController<Grid, TwoPhase, Ellipse, Field> ctrl(
      grid, TwoPhase{}, Ellipse(), Field(RadialAttractor(goal.position(), 2.0, 2.0), walls));
  FaultSet faults(Grid::kSize);
  faults.setDead(1);
  faults.setStuck(7, Vec3(0.0, 0.0, 0.01));
  faults.setWeak(8, 0.2, 0.5);
  FaultSet mask(Grid::kSize);
  mask.setDead(1);
  ctrl.setFaultMask(mask);
  if (footprint) {
    ctrl.setActivation(FootprintActivation(object));
    ctrl.observeObject(0.0, start.position(), start.yaw, true);
  }

  ReplayCase c;
  c.scene = io::replayScene(ctrl, object, faults);
  c.scene.title = "synthetic replay: " + std::to_string(ticks) + " ticks";
  c.scene.goal = goal;
  if (fieldEveryTick) c.scene.fieldFrames.clear();
  PointMatrix tips = ctrl.makeSetpointMatrix();
  const double r = c.scene.fingertipRadius;
  for (int k = 0; k <= ticks; ++k) {
    const double t = k * tickLength;
    ctrl.setpoints(t, tips);
    const Pose2 p = syntheticPose(start, goal, static_cast<double>(k) / ticks);
    double support = -1.0;  // the highest fingertip top under the footprint
    for (int i = 0; i < Grid::kSize; ++i)
      if (object.footprintContains(p.position(), p.yaw, tips.row(i).head<2>().transpose()))
        support = std::max(support, tips(i, 2) + r);
    ObjectSample s;
    s.t = t;
    s.position << p.position(), support + 0.5 * object.thickness;
    s.orientation = Eigen::AngleAxisd(p.yaw, Vec3::UnitZ());
    FingertipFrame f = FingertipFrame::zero(Grid::kSize, t);
    f.positions = tips;
    if (footprint) {
      f.activation.resize(Grid::kSize);
      for (int i = 0; i < Grid::kSize; ++i)
        f.activation[i] = ctrl.activationWeight(i, t);
    }
    for (int i = 0; i < Grid::kSize; ++i) {
      const bool under =
          object.footprintContains(p.position(), p.yaw, tips.row(i).head<2>().transpose());
      const double gap = support - (tips(i, 2) + r);  // 0 for the supporting fingertip
      if (under && gap < 5e-4) f.depths[i] = 5e-4 - gap;
    }
    s.contacts = f.contacts();
    c.trajectory.push_back(s);
    c.fingertips.push_back(f);
    if (fieldEveryTick) c.scene.fieldFrames.push_back(io::replayFieldArrows(ctrl));
    if (footprint) ctrl.observeObject(t, p.position(), p.yaw);
    ctrl.field().inner() =
        RadialAttractor(goal.position() + 0.01 * Vec2(std::cos(t), 0.0), 2.0, 2.0);
  }
  setReplayOutcome(c.scene, "ok", c.trajectory);
  return c;
}

}  // namespace deltaarray::test
