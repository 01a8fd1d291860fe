#pragma once
/// @file
/// Parallel rollouts: one worker (for example one simulator) per thread.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "deltaarray/core/error.hpp"

namespace deltaarray {

/// Number of hardware threads, at least 1.
inline unsigned hardwareThreads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

/// Runs @p task for tasks 0..n-1 on @p threads threads, each with its own worker.
///
/// Each thread calls `makeWorker(threadIndex)` once, inside the thread, and then
/// `task(worker, taskIndex)` for the tasks it takes from a shared counter. Results are
/// stored by task index, so they do not depend on the thread count or on scheduling as
/// long as each task's result depends only on its index (derive per-task seeds with
/// Rng::derive(seed, taskIndex)). The first exception thrown by any task or worker is
/// rethrown here after all threads stopped.
///
/// @param n number of tasks (0 allowed).
/// @param threads threads to use (>= 1; more than n are not started).
/// @throws invalid_argument when threads is 0; whatever a task throws.
template <typename MakeWorker, typename Task>
auto parallelMap(std::size_t n, unsigned threads, MakeWorker makeWorker, Task task) {
  using Worker = std::decay_t<decltype(makeWorker(0u))>;
  using Result = std::decay_t<decltype(task(std::declval<Worker&>(), std::size_t{0}))>;
  DELTAARRAY_CHECK(threads >= 1, "parallelMap: threads must be >= 1, got " << threads);
  std::vector<Result> results(n);
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto body = [&](unsigned threadIndex) {
    try {
      Worker worker = makeWorker(threadIndex);
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= n) break;
        results[i] = task(worker, i);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error) error = std::current_exception();
      next.store(n);
    }
  };
  const unsigned used =
      static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(n, 1)));
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < used; ++k)
    pool.emplace_back(body, k);
  body(0);
  for (std::thread& th : pool)
    th.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace deltaarray
