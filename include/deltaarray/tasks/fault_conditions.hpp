#pragma once
/// @file
/// The fault conditions of the robustness experiments (issue 14; docs/results.md): named sets
/// of faulty deltas unknown to the controller (dead, weak, or one stuck raised near the
/// array's centre), the pose tasks run under each (with a stuck delta, only tasks whose
/// straight path takes the footprint over it). The robustness and fault-detection experiments
/// share them, so both run under the same faults and tasks for the same seed (their camera
/// loop: control/camera_loop.hpp, robustnessCameraLoop()).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/tasks/pose_task.hpp"
#include "deltaarray/tasks/translation_task.hpp"

namespace deltaarray {

/// The names faultCondition() knows, in the order the experiments report them.
inline constexpr std::array<const char*, 5> kFaultConditions = {"none", "3_dead", "6_dead",
                                                                "1_stuck_raised", "3_weak"};

/// The faults of condition @p name on @p grid, drawn by randomFaults() from
/// Rng::derive(@p seed, 500): "none"; "3_dead" and "6_dead" (that many dead deltas);
/// "3_weak" (three weak deltas, tau in [0.1, 0.3] s, stroke 0.5); "1_stuck_raised" (one
/// delta stuck raised, among those within one spacing of the array's centre, so that tasks
/// can cross it).
/// @throws invalid_argument "faultCondition: expected one of none, 3_dead, ..., got NAME".
template <typename Grid>
FaultSet faultCondition(const Grid& grid, const std::string& name, std::uint64_t seed) {
  assertGridTopology<Grid>();
  const bool known = std::any_of(kFaultConditions.begin(), kFaultConditions.end(),
                                 [&](const char* c) { return name == c; });
  DELTAARRAY_CHECK(known,
                   "faultCondition: expected one of none, 3_dead, 6_dead, 1_stuck_raised, "
                   "3_weak, got '"
                       << name << "'");
  constexpr std::uint64_t kFaultStream = 500;
  constexpr double kWeakTauMin = 0.1;  // s
  constexpr double kWeakTauMax = 0.3;  // s
  FaultCounts counts;
  RandomFaultOptions o;
  if (name == "3_dead") counts.dead = 3;
  if (name == "6_dead") counts.dead = 6;
  if (name == "3_weak") {
    counts.weak = 3;
    o.weakTauMin = kWeakTauMin;
    o.weakTauMax = kWeakTauMax;
  }
  if (name == "1_stuck_raised") {
    counts.stuckRaised = 1;
    for (int i = 0; i < Grid::kSize; ++i)
      if ((grid.center(i) - grid.bounds().center()).norm() < grid.spacing())
        o.candidates.push_back(i);
  }
  return randomFaults(Grid::kSize, counts, Rng::derive(seed, kFaultStream), o);
}

/// @p n pose tasks for @p object on @p grid under @p faults, seeded by @p seed: drawn by
/// samplePoseTasks() (20 n candidates from Rng::derive(@p seed, 1), starts and goals at
/// least two spacings apart, over the disc on which the footprint stays on the array at any
/// heading, with a 5 mm margin) and kept in order; when @p faults holds stuck deltas, only the
/// tasks whose straight path from start to goal passes within half the footprint's side
/// (half the square root of its area) of one of them. Fewer than @p n when fewer qualify.
/// @throws invalid_argument for a fault set of the wrong size, an object that does not fit on
///   the array at every heading (anyHeadingRegion()), or as samplePoseTasks().
template <typename Grid>
std::vector<PoseTask> faultConditionTasks(const Grid& grid, const ObjectSpec& object,
                                          const FaultSet& faults, int n, std::uint64_t seed) {
  assertGridTopology<Grid>();
  faults.validate(Grid::kSize, "faultConditionTasks");
  constexpr double kRegionMargin = 0.005;  // m beyond the footprint's circumradius
  constexpr int kCandidatesPerTask = 20;
  constexpr std::uint64_t kTaskStream = 1;
  const double half = 0.5 * std::sqrt(object.footprintArea());
  const TaskRegion region = anyHeadingRegion(grid, object, kRegionMargin, "faultConditionTasks");
  std::vector<int> stuck;
  for (int i = 0; i < Grid::kSize; ++i)
    if (faults.kind(i) == FaultKind::kStuck) stuck.push_back(i);
  std::vector<PoseTask> out;
  const std::vector<PoseTask> candidates = samplePoseTasks(
      region, kCandidatesPerTask * n, Rng::derive(seed, kTaskStream), 2 * grid.spacing());
  for (const PoseTask& t : candidates) {
    bool keep = stuck.empty();
    for (int i : stuck) {
      const Vec2 a = t.start.position();
      const Vec2 d = t.goal.position() - a;
      const Vec2 p = grid.center(i);
      const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      keep = keep || (a + s * d - p).norm() < half;
    }
    if (keep && static_cast<int>(out.size()) < n) out.push_back(t);
  }
  return out;
}

}  // namespace deltaarray
