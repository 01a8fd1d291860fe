#pragma once
// Pose feedback's test helpers: a kinematic plant under the law, the speeds it asks of the
// deltas and the footprint, the shortest equivalent turn. Shared by test_pose_feedback.cpp
// (test_control) and test_control_loops.cpp (the closed loops over many ticks).
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/grid/grid.hpp>

#include <algorithm>
#include <cmath>

namespace pose_feedback_test {

namespace da = deltaarray;
using da::Pose2;
using da::Twist2;
using da::Vec2;

using Grid = da::HexGrid<8, 8>;

// The object as a kinematic body whose twist follows the command with a first-order lag
// (time constant tau; tau = 0: it moves at the command). The heading is integrated
// unwrapped, so the turn taken is visible.
struct Plant {
  Pose2 pose;         // heading unwrapped
  Twist2 velocity;    // of the centre, and turn rate
  double tau = 0.05;  // s
  void step(const Twist2& command, double dt) {
    const double a = tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0;
    velocity.v += a * (command.v - velocity.v);
    velocity.omega += a * (command.omega - velocity.omega);
    pose.x += dt * velocity.v.x();
    pose.y += dt * velocity.v.y();
    pose.yaw += dt * velocity.omega;
  }
  Pose2 measured() const { return Pose2(pose.x, pose.y, da::wrapAngle(pose.yaw)); }
};

// The largest speed the field asks of any delta of the grid, and of any point of the
// footprint disk (sampled on rings) about the measured centre.
template <typename Field>
double largestDeltaSpeed(const Field& f, const Grid& grid) {
  double m = 0.0;
  for (int i = 0; i < Grid::kSize; ++i)
    m = std::max(m, f.velocity(i, grid.center(i)).norm());
  return m;
}
inline double largestFootprintSpeed(const da::PoseFeedback& f) {
  double m = 0.0;
  for (int ring = 0; ring <= 4; ++ring)
    for (int k = 0; k < 360; ++k) {
      const double r = f.footprintRadius() * ring / 4, phi = da::kTwoPi * k / 360;
      m = std::max(m, f.velocity(0, f.center() + r * Vec2(std::cos(phi), std::sin(phi))).norm());
    }
  return m;
}

// The smallest turn to any heading equivalent to the goal under n-fold symmetry.
inline double shortestTurn(double from, double goal, int n) {
  double best = 1e9;
  for (int k = -2 * n; k <= 2 * n; ++k) {
    const double d = goal + da::kTwoPi * k / n - from;
    if (std::abs(d) < std::abs(best)) best = d;
  }
  return best;
}

struct Run {
  Pose2 final;  // heading unwrapped
  double worstDeltaSpeed = 0.0;
  double worstFootprintSpeed = 0.0;
};

// Closes the loop for `seconds` at 100 Hz.
inline Run simulate(da::PoseFeedback f, const Pose2& start, double seconds, double tau = 0.05) {
  const Grid grid;
  Plant plant;
  plant.pose = start;
  plant.tau = tau;
  Run run;
  const double dt = 0.01;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    f.measure(plant.measured());
    run.worstDeltaSpeed = std::max(run.worstDeltaSpeed, largestDeltaSpeed(f, grid));
    if (k % 50 == 0)
      run.worstFootprintSpeed = std::max(run.worstFootprintSpeed, largestFootprintSpeed(f));
    // The object's centre moves at the field's velocity there; it turns at the command's rate.
    plant.step(Twist2(f.velocity(0, f.center()), f.command().omega), dt);
  }
  run.final = plant.pose;
  return run;
}

}  // namespace pose_feedback_test
