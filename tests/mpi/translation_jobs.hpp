#pragma once
// The workers and jobs of the MPI tests: translation rollouts through the rollout protocol
// (deltaarray::ArraySimulator) on the kinematic test engine with the carrier controller
// (tests/common), as tests/tasks runs them: the object follows each job's attractor field,
// so every outcome carries full-precision doubles (bit-identity is then a real check). A job
// whose start is kOffArray throws (the protocol refuses it): a job that fails during a
// rank's share.

#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/tasks/tasks.hpp>

#include <cstdint>
#include <utility>
#include <vector>

#include "carrier_controller.hpp"
#include "kinematic_engine.hpp"

namespace mpi_test {

namespace da = deltaarray;
using Grid = da::HexGrid<4, 4>;
using Controller = da::test::CarrierController<Grid, da::RadialAttractor>;
using Workers =
    da::RolloutWorkers<Controller, da::ArraySimulator<Controller, da::test::KinematicEngine>>;
/// A start off the array: the rollout protocol throws for it.
inline const da::Vec2 kOffArray(1.0, 1.0);
/// The start of the message a job started at kOffArray throws with.
inline constexpr const char* kOffArrayError = "ArraySimulator::rollout: the object's centre (1, 1)";

inline Workers makeWorkers(unsigned threads) {
  return Workers::withEngineArgs(
      threads, Controller(Grid{}, da::RadialAttractor(da::Vec2::Zero(), 0.5, 0.5)), da::World{});
}

/// @p n jobs from seeded random tasks: attractor fields, one skipped job, one with its full
/// record, one with feedback (every third job).
inline std::vector<da::TranslationJob<da::RadialAttractor>> makeJobs(long n, std::uint64_t seed) {
  std::vector<da::TranslationJob<da::RadialAttractor>> jobs;
  const da::Box2 b = Grid{}.bounds();
  for (long k = 0; k < n; ++k) {
    da::Rng rng(da::Rng::derive(seed, static_cast<std::uint64_t>(k)));
    da::TranslationJob<da::RadialAttractor> j;
    j.start = b.center() + 0.3 * da::Vec2(rng.uniform(-1, 1) * b.sizes().x(),
                                          rng.uniform(-1, 1) * b.sizes().y());
    const da::Vec2 goal = b.center() + 0.3 * da::Vec2(rng.uniform(-1, 1) * b.sizes().x(),
                                                      rng.uniform(-1, 1) * b.sizes().y());
    j.field = da::RadialAttractor(goal, rng.uniform(0.2, 2.0), rng.uniform(0.2, 2.0));
    if (k == 2) j.skipReason = "wall_under_start";
    if (k == 1) j.keepRecord = true;
    if (k % 3 == 0)
      j.feedback = [](const da::ObjectSample& s, da::RadialAttractor& f) {
        f = da::RadialAttractor(f.center() + 1e-3 * s.position.head<2>(), 0.5, 0.5);
      };
    jobs.push_back(std::move(j));
  }
  return jobs;
}

}  // namespace mpi_test
