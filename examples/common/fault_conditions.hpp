#pragma once
/// @file
/// The camera loop, the fault conditions and their pose tasks of the issue-14 experiments, as
/// robustness.cpp sets them up: dead, weak or stuck-raised deltas unknown to the controller, the
/// stuck-raised one near the array's centre, and for it only tasks whose straight path takes
/// the footprint over it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <deltaarray/control/camera_loop.hpp>
#include <deltaarray/core/random.hpp>
#include <deltaarray/sim/faults.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/tasks/pose_task.hpp>

namespace examples {

/// The camera loop of the issue-14 experiments: 30 Hz, 50 ms late, 0.5 mm and 0.5 degree noise
/// (the CameraOptions defaults), 10 % of the frames dropped, a constant-velocity Kalman filter
/// with process noise 1e-3 m^2/s^3 (bandwidth about 19 rad/s, above the pose law's 10 /s)
/// predicting to the present.
inline deltaarray::CameraLoopOptions robustnessCamera() {
  deltaarray::CameraLoopOptions o;
  o.camera.dropoutProbability = 0.1;
  o.estimator.accelerationDensity = 1e-3;
  o.estimator.angularAccelerationDensity = 0.3;
  o.hold = deltaarray::HoldPolicy::kPredict;
  return o;
}

/// The faults of condition @p name ("none", "3_dead", "6_dead", "3_weak": tau in
/// [0.1, 0.3] s, stroke 0.5, "1_stuck_raised") on @p grid, drawn from Rng::derive(@p seed, 500).
template <typename Grid>
deltaarray::FaultSet faultCondition(const Grid& grid, const std::string& name, std::uint64_t seed) {
  deltaarray::FaultCounts counts;
  deltaarray::RandomFaultOptions o;
  if (name == "3_dead") counts.dead = 3;
  if (name == "6_dead") counts.dead = 6;
  if (name == "3_weak") {
    counts.weak = 3;
    o.weakTauMin = 0.1;
    o.weakTauMax = 0.3;
  }
  if (name == "1_stuck_raised") {
    counts.stuckRaised = 1;
    for (int i = 0; i < Grid::kSize; ++i)
      if ((grid.center(i) - grid.bounds().center()).norm() < grid.spacing())
        o.candidates.push_back(i);
  }
  return deltaarray::randomFaults(Grid::kSize, counts, deltaarray::Rng::derive(seed, 500), o);
}

/// @p n pose tasks for @p object on @p grid under @p faults (seeded by @p seed): with a stuck
/// delta, only those whose straight path takes the footprint over it.
template <typename Grid>
std::vector<deltaarray::PoseTask> conditionTasks(const Grid& grid,
                                                 const deltaarray::ObjectSpec& object,
                                                 const deltaarray::FaultSet& faults, int n,
                                                 std::uint64_t seed) {
  namespace da = deltaarray;
  const double half = 0.5 * std::sqrt(object.footprintArea());
  const da::TaskRegion region(grid, object.footprintCircumradius() + 0.005,
                              da::TaskRegion::Shape::kDisc);  // any heading
  std::vector<da::PoseTask> out;
  for (const da::PoseTask& t :
       da::samplePoseTasks(region, 20 * n, da::Rng::derive(seed, 1), 2 * grid.spacing())) {
    bool keep = true;
    for (int i = 0; i < Grid::kSize; ++i)
      if (faults.kind(i) == da::FaultKind::kStuck) {
        const da::Vec2 a = t.start.position(), d = t.goal.position() - a, p = grid.center(i);
        const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        keep = (a + s * d - p).norm() < half;
      }
    if (keep && static_cast<int>(out.size()) < n) out.push_back(t);
  }
  return out;
}

}  // namespace examples
