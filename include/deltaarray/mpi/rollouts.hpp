#pragma once
/// @file
/// runTranslations() and runGaitEpisodes() across the ranks of an MPI communicator: the same
/// calls as deltaarray's (tasks/evaluation.hpp, tasks/gait_episode.hpp), their jobs spread
/// over ranks with distributedFor(), the outcomes gathered in job order, bit-identical to a
/// single process's for the same jobs whatever the number of ranks and threads per rank.
///
/// Every rank builds the whole job list (from the same seed) and calls with it; a dataset
/// for an inverse model is such a list of jobs (random fields from a seeded draw) whose
/// outcomes makeInverseDataset() turns into columns, an evaluation another.

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "deltaarray/core/parallel.hpp"
#include "deltaarray/mpi/distribute.hpp"
#include "deltaarray/mpi/serialize.hpp"
#include "deltaarray/tasks/evaluation.hpp"
#include "deltaarray/tasks/gait_episode.hpp"

namespace deltaarray::mpi {

/// The fingerprint the ranks compare before running @p jobs with @p options: the job count,
/// the options, and per job its start pose, skip reason, record flag, whether it has a
/// field, a feedback law and a stop rule, and its field's velocity (delta 0) at its start.
/// What it cannot see (the code of a feedback law, a field's value at other deltas) the
/// ranks must agree on by construction, as they do when they build the jobs from one seed.
template <typename Field>
std::uint64_t jobsFingerprint(const std::vector<TranslationJob<Field>>& jobs,
                              const TranslationOptions& options) {
  ByteWriter w;
  w.put(static_cast<std::uint64_t>(jobs.size()));
  w.put(options.ticks);
  w.put(options.keepPath);
  w.put(options.keepRecord);
  for (const TranslationJob<Field>& j : jobs) {
    w.put(j.start);
    w.put(j.startYaw);
    w.put(j.skipReason);
    w.put(j.keepRecord);
    w.put(j.field.has_value());
    w.put(static_cast<bool>(j.feedback));
    w.put(static_cast<bool>(j.stopWhen));
    if (j.field) w.put(Vec2(j.field->velocity(0, j.start)));
  }
  return fingerprint(w);
}

/// deltaarray::runTranslations() across the ranks of @p comm (collective): each rank runs
/// its block of @p jobs on all of @p workers' threads; the outcomes come back in job order on
/// every rank (Gather::kAll, the default) or on rank 0 only (Gather::kRoot). Progress goes to
/// @p progress on rank 0 (pass it on every rank or on rank 0 only).
/// A job that throws is, as in deltaarray::runTranslations(), an outcome that failed(), its
/// error naming the job (its index in @p jobs) and what it threw; the other outcomes are kept.
///
/// A job that keeps its record (TranslationJob::keepRecord, e.g. report::TaskReplay's) runs
/// on every rank that receives the outcomes instead of on one: its feedback and stop rule may
/// leave state in objects the caller shares with them (TaskReplay records the field after
/// every tick), and only outcomes travel between ranks. Its outcome is the one a single rank
/// would give; it costs one rollout per such job on every rank.
/// @throws invalid_argument for ticks < 1 (every rank); JobListMismatch when the ranks'
///   jobs or options differ; RankFailure when anything else failed on a rank (every rank);
///   Interrupted (every rank) after Ctrl-C (core/interrupt.hpp, distributedFor()).
template <typename Controller, typename Engine>
std::vector<TranslationOutcome> runTranslations(
    MPI_Comm comm, RolloutWorkers<Controller, Engine>& workers,
    const std::vector<TranslationJob<typename Controller::FieldType>>& jobs,
    const TranslationOptions& options = {}, ProgressReporter* progress = nullptr,
    Gather gather = Gather::kAll) {
  const char* where = "deltaarray::mpi::runTranslations";
  DistributeOptions d;
  d.threads = workers.size();
  d.progress = progress;
  d.gather = gather;
  const auto n = static_cast<long>(jobs.size());
  const std::uint64_t fp = jobsFingerprint(jobs, options);
  // Agreed first, so that the check throws on every rank or on none.
  checkAgreement(comm, where, n, fp);
  DELTAARRAY_CHECK(options.ticks >= 1, where << ": ticks must be >= 1, got " << options.ticks);
  std::vector<long> everywhere;  // the jobs that keep their record (see above)
  for (long k = 0; k < n; ++k)
    if (jobs[static_cast<std::size_t>(k)].keepRecord &&
        jobs[static_cast<std::size_t>(k)].skipReason.empty())
      everywhere.push_back(k);
  std::vector<TranslationOutcome> out =
      distributedFor<TranslationOutcome>(comm, where, n, fp, d, [&](long k, unsigned w) {
        const auto& job = jobs[static_cast<std::size_t>(k)];
        if (job.keepRecord && job.skipReason.empty()) return TranslationOutcome();  // below
        return deltaarray::detail::runTranslationJob(workers, w, jobs, k, options, where);
      });
  if (out.empty()) return out;  // Gather::kRoot, not the root
  const ParallelOptions local{workers.size(), nullptr};
  parallelFor(static_cast<long>(everywhere.size()), local, [&](long i, unsigned w) {
    const long k = everywhere[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(k)] =
        deltaarray::detail::runTranslationJob(workers, w, jobs, k, options, where);
  });
  return out;
}

/// deltaarray::runGaitEpisodes() across the ranks of @p comm (collective): episode k runs on
/// the rank whose block holds k, after @p prepare(k, controller) on that rank's worker. The
/// ranks compare @p n, the options and @p fingerprint (e.g. of the REPS samples the episodes
/// try; 0 when the caller has nothing more to compare).
/// @throws as runTranslations(); invalid_argument for bad options (every rank).
template <typename Controller, typename Engine, typename Prepare>
std::vector<GaitEpisode> runGaitEpisodes(MPI_Comm comm, RolloutWorkers<Controller, Engine>& workers,
                                         long n, Prepare&& prepare,
                                         const GaitEpisodeOptions& options = {},
                                         ProgressReporter* progress = nullptr,
                                         std::uint64_t fingerprint = 0,
                                         Gather gather = Gather::kAll) {
  ByteWriter w;
  w.put(fingerprint);
  w.put(options.ticks);
  w.put(options.startOffset);
  w.put(options.skipTime);
  w.put(options.fieldSpeed);
  w.put(static_cast<std::uint64_t>(options.minLeftArraySamples));
  DistributeOptions d;
  d.threads = workers.size();
  d.progress = progress;
  d.gather = gather;
  const char* where = "deltaarray::mpi::runGaitEpisodes";
  checkAgreement(comm, where, n, mpi::fingerprint(w));
  options.validate(where);
  return distributedFor<GaitEpisode>(
      comm, where, n, mpi::fingerprint(w), d, [&](long k, unsigned thread) {
        Controller& c = workers.controller(thread);
        const double theta = prepare(k, c);
        return runGaitEpisode(c, workers.engine(thread), theta, options);
      });
}

}  // namespace deltaarray::mpi
