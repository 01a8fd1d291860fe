// parallelFor (core/parallel.hpp): the library's one parallel primitive.
#include <deltaarray/core/parallel.hpp>
#include <deltaarray/core/random.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace parallel_test {

namespace da = deltaarray;

// Job i fills slot i from a stream derived from i.
std::vector<double> seededSums(unsigned threads) {
  std::vector<double> out(500);
  da::parallelFor(500, {threads}, [&](long i, unsigned) {
    da::Rng rng(da::Rng::derive(99, static_cast<std::uint64_t>(i)));
    double s = 0;
    for (int k = 0; k < 100; ++k)
      s += rng.normal();
    out[static_cast<std::size_t>(i)] = s;
  });
  return out;
}

TEST(ParallelFor, ResultsDoNotDependOnTheThreadCount) {
  const auto one = seededSums(1);
  EXPECT_EQ(one, seededSums(2));
  EXPECT_EQ(one, seededSums(7));
  EXPECT_EQ(one, seededSums(0));  // all cores
}

TEST(ParallelFor, RunsEveryIndexOnceOnThreadsBelowTheCountAndReportsProgress) {
  std::vector<std::atomic<int>> hits(300);
  da::ProgressReporter progress("", 300);
  std::set<unsigned> threads;
  std::mutex m;
  da::parallelFor(300, {3, &progress}, [&](long i, unsigned t) {
    ++hits[static_cast<std::size_t>(i)];
    std::lock_guard<std::mutex> lock(m);
    threads.insert(t);
  });
  for (auto& h : hits)
    EXPECT_EQ(h.load(), 1);
  EXPECT_EQ(progress.done(), 300);
  for (unsigned t : threads)
    EXPECT_LT(t, 3u);
}

TEST(ParallelFor, OneThreadRunsTheJobsInOrderOnTheCaller) {
  std::vector<long> order;
  da::parallelFor(5, {1}, [&](long i, unsigned t) {
    EXPECT_EQ(t, 0u);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<long>{0, 1, 2, 3, 4}));
  int calls = 0;
  da::parallelFor(0, {4}, [&](long, unsigned) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, RethrowsTheFirstFailureAndRejectsANegativeCount) {
  EXPECT_THROW(da::parallelFor(100, {2},
                               [](long i, unsigned) {
                                 if (i == 17) throw std::runtime_error("job 17 failed");
                               }),
               std::runtime_error);
  da::test::expectInvalid([] { da::parallelFor(-1, {1}, [](long, unsigned) {}); },
                          "parallelFor: n must be >= 0, got -1");
}

TEST(ParallelFor, RefusesMoreThreadsThanTheCapBeforeStartingAny) {
  int calls = 0;
  for (unsigned threads : {da::kMaxThreadCount + 1, 1u << 31})
    da::test::expectInvalid(
        [&] { da::parallelFor(10, {threads}, [&](long, unsigned) { ++calls; }); },
        "parallelFor: threads must be at most kMaxThreadCount (1024; 0: all cores), got " +
            std::to_string(threads));
  EXPECT_EQ(calls, 0);
  da::parallelFor(3, {da::kMaxThreadCount}, [&](long, unsigned) { ++calls; });  // the cap: ok
  EXPECT_EQ(calls, 3);
}

}  // namespace parallel_test
