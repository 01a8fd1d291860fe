#pragma once
/// @file
/// Running independent jobs (rollouts, tasks) on all cores, reproducibly.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/sim/parallel.hpp"

namespace deltaarray {

/// Progress of a long run, written to stderr: "label: k/n (p%), elapsed, ~remaining".
///
/// Thread-safe; prints at most every @p intervalSeconds (and at the end) so it does not slow
/// the work. Silent when @p label is empty.
class ProgressReporter {
 public:
  ProgressReporter(std::string label, long total, double intervalSeconds = 1.0)
      : label_(std::move(label)),
        total_(total),
        interval_(intervalSeconds),
        start_(Clock::now()),
        last_(start_) {}

  /// Records that @p n more items are done.
  void advance(long n = 1) {
    const long done = done_ += n;
    if (label_.empty()) return;
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    if (done < total_ && std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double remaining =
        done > 0 ? elapsed * static_cast<double>(total_ - done) / static_cast<double>(done) : 0.0;
    std::fprintf(stderr, "\r%s: %ld/%ld (%3.0f%%), %.0f s elapsed, ~%.0f s left   ", label_.c_str(),
                 done, total_, 100.0 * static_cast<double>(done) / static_cast<double>(total_),
                 elapsed, remaining);
    if (done >= total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

  long done() const { return done_.load(); }

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  long total_;
  double interval_;
  std::atomic<long> done_{0};
  Clock::time_point start_, last_;
  std::mutex mutex_;
};

/// Calls @p job(i, worker) for i in [0, n) on @p threads threads (0: all cores): parallelMap()
/// for jobs that store their own results, with optional progress reporting.
///
/// Results must be written by index (job i owns slot i) and every random draw of job i must
/// derive from i (Rng::derive(seed, i)), never from the worker: then the results do not depend
/// on the thread count. @p worker in [0, threads) lets a job reuse per-thread state (one
/// simulator per thread). The first exception thrown by a job is rethrown after all threads
/// have stopped.
/// @throws invalid_argument for n < 0.
template <typename Job>
void parallelFor(long n, unsigned threads, Job&& job, ProgressReporter* progress = nullptr) {
  DELTAARRAY_CHECK(n >= 0, "parallelFor: n must be >= 0, got " << n);
  parallelMap(
      static_cast<std::size_t>(n), threads == 0 ? hardwareThreads() : threads,
      [](unsigned worker) { return worker; },
      [&](unsigned worker, std::size_t i) {
        job(static_cast<long>(i), worker);
        if (progress) progress->advance();
        return 0;  // parallelMap's per-task slot (not vector<bool>: threads write slots at once)
      });
}

}  // namespace deltaarray
