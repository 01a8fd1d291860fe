#pragma once
/// @file
/// The library's one parallel primitive: parallelFor() runs independent jobs on all cores,
/// reproducibly, with optional progress on stderr. Everything that runs in parallel (batches
/// of rollouts, dataset generation, REPS episodes) goes through it.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"

namespace deltaarray {

/// Number of hardware threads, at least 1.
inline unsigned hardwareThreads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

/// Most threads parallelFor() and RolloutWorkers accept: each thread has a stack (and a
/// worker its own engine), so a count far beyond any machine's cores (`1u << 31`, a wrapped
/// negative) would only exhaust memory; 1024 is above the hardware threads of the machines
/// the library targets (the examples cap --threads at 256, below it).
inline constexpr unsigned kMaxThreadCount = 1024;

/// Requires @p threads <= kMaxThreadCount (0, all cores, is accepted).
/// @throws invalid_argument naming @p where otherwise.
inline void checkThreadCount(unsigned threads, const char* where) {
  DELTAARRAY_CHECK(threads <= kMaxThreadCount,
                   where << ": threads must be at most kMaxThreadCount (" << kMaxThreadCount
                         << "; 0: all cores), got " << threads);
}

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

  /// Items done so far.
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

/// How parallelFor() runs.
struct ParallelOptions {
  unsigned threads = 0;  ///< threads to use (at most kMaxThreadCount); 0: hardwareThreads()
  ProgressReporter* progress = nullptr;  ///< advanced once per finished job when set
};

/// Calls `job(i, thread)` for every i in [0, n), on `options.threads` threads.
///
/// Jobs are taken from a shared counter, so which thread runs job i depends on scheduling:
/// job i must write only its own results (slot i) and derive every random draw from i
/// (Rng::derive(seed, i)), never from the thread. Then the results do not depend on the
/// thread count. @p thread, in [0, threads), indexes per-thread state that a job may reuse
/// (one simulator per thread, as RolloutWorkers keeps). More threads than jobs are not
/// started; thread 0 is the caller's. The first exception thrown by a job is rethrown after
/// all threads have stopped (the others stop taking jobs).
/// @throws invalid_argument for n < 0 or more than kMaxThreadCount threads.
template <typename Job>
void parallelFor(long n, const ParallelOptions& options, Job&& job) {
  DELTAARRAY_CHECK(n >= 0, "parallelFor: n must be >= 0, got " << n);
  checkThreadCount(options.threads, "parallelFor");
  const unsigned threads = options.threads == 0 ? hardwareThreads() : options.threads;
  std::atomic<long> next{0};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto body = [&](unsigned thread) {
    try {
      for (;;) {
        const long i = next.fetch_add(1);
        if (i >= n) break;
        job(i, thread);
        if (options.progress) options.progress->advance();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error) error = std::current_exception();
      next.store(n);
    }
  };
  const auto used = static_cast<unsigned>(std::min<long>(threads, std::max<long>(n, 1)));
  std::vector<std::thread> pool;
  pool.reserve(used - 1);
  for (unsigned k = 1; k < used; ++k)
    pool.emplace_back(body, k);
  body(0);
  for (std::thread& th : pool)
    th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace deltaarray
