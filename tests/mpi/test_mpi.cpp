// deltaarray::mpi: the scatter/gather of rollouts across ranks. Run under mpirun -np 2 (and
// alone): every outcome must be bit-identical to a single process's, for 1 and 2 ranks
// (MPI_COMM_SELF and MPI_COMM_WORLD), 1 and 2 threads per rank, n < ranks and n = 0; ranks
// that disagree on their jobs, or a rank whose distributedFor() job throws, make every rank
// throw; a translation job that throws is an outcome with its error, as in one process.
#include <deltaarray/mpi/mpi.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "translation_jobs.hpp"

namespace test_mpi {

namespace da = deltaarray;
namespace dm = deltaarray::mpi;
using mpi_test::makeJobs;
using mpi_test::makeWorkers;

// The bytes of @p outcomes as Serializer writes them: equal bytes are bitwise equal
// outcomes (every double by its 8 bytes).
template <typename T>
std::vector<unsigned char> bytesOf(const std::vector<T>& outcomes) {
  dm::ByteWriter w;
  w.put(outcomes);
  return w.buffer();
}

// The message of the JobListMismatch @p f throws ("" when it throws none).
template <typename F>
std::string mismatchMessage(F&& f) {
  try {
    f();
  } catch (const dm::JobListMismatch& e) {
    EXPECT_TRUE(dm::isCollective(e));
    return e.what();
  }
  return "";
}

int worldSize() {
  return dm::sizeOf(MPI_COMM_WORLD);
}
int worldRank() {
  return dm::rankOf(MPI_COMM_WORLD);
}

TEST(MpiBlockOf, ContiguousBlocksInRankOrderCoverEveryJobOnce) {
  for (long n : {0L, 1L, 2L, 7L, 100L, 1000003L})
    for (int size : {1, 2, 3, 8}) {
      long expectedFirst = 0;
      for (int r = 0; r < size; ++r) {
        const auto [first, last] = dm::blockOf(n, size, r);
        EXPECT_EQ(first, expectedFirst) << n << " jobs, rank " << r << " of " << size;
        EXPECT_GE(last - first, n / size);
        EXPECT_LE(last - first, n / size + 1);
        expectedFirst = last;
      }
      EXPECT_EQ(expectedFirst, n);
    }
  EXPECT_THROW(dm::blockOf(-1, 2, 0), da::invalid_argument);
  EXPECT_THROW(dm::blockOf(4, 2, 2), da::invalid_argument);
}

TEST(MpiSerializer, RoundTripKeepsEveryBitIncludingNaNPayloadsAndSignedZeros) {
  da::TranslationOutcome o;
  o.ran = true;
  o.status = da::RolloutStatus::kTunnelled;
  o.skipReason = "";
  o.final = da::Vec2(-0.0, 0.1 + 0.2);
  std::uint64_t payload = 0x7ff8000000012345ull;
  std::memcpy(&o.finalYaw, &payload, sizeof payload);
  o.path = {da::Vec2(1, 2), da::Vec2(std::nextafter(1.0, 2.0), 3)};
  o.headings = {0.5, -0.25};
  o.times = {0.0, 0.05};
  o.yieldedSteps = -7;
  o.message = std::string("with\0nul", 8);
  da::ObjectSample s;
  s.t = 0.125;
  s.position = da::Vec3(1, 2, 3);
  s.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  s.contacts = 5;
  s.normalForce = 1e-300;
  o.trajectory.push_back(s);
  s.t = 0.25;
  o.trajectory.push_back(s);
  o.fingertips.push_back(da::FingertipFrame::zero(2, 0.125));
  o.fingertips[0].depths << 1.5, -0.0;
  da::GaitEpisode e;
  e.status = da::RolloutStatus::kLeftArray;
  e.measured = true;
  e.speed = 0.01;
  e.message = "m";

  const auto bytes = bytesOf(std::vector<da::TranslationOutcome>{o, da::TranslationOutcome{}});
  dm::ByteReader r(bytes.data(), bytes.size());
  const auto back = r.get<std::vector<da::TranslationOutcome>>();
  EXPECT_EQ(r.remaining(), 0u);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(bytesOf(back), bytes);
  std::uint64_t payloadBack = 0;
  std::memcpy(&payloadBack, &back[0].finalYaw, sizeof payloadBack);
  EXPECT_EQ(payloadBack, payload);
  EXPECT_TRUE(std::signbit(back[0].final.x()));
  EXPECT_EQ(back[0].final.y(), 0.1 + 0.2);
  EXPECT_EQ(back[0].status, da::RolloutStatus::kTunnelled);
  EXPECT_EQ(back[0].message, o.message);
  EXPECT_EQ(back[0].path, o.path);
  EXPECT_TRUE(back[0].trajectory == o.trajectory);
  EXPECT_EQ(back[0].fingertips[0].depths, o.fingertips[0].depths);
  EXPECT_TRUE(std::signbit(back[0].fingertips[0].depths[1]));
  EXPECT_FALSE(back[1].ran);

  const auto eb = bytesOf(std::vector<da::GaitEpisode>{e});
  dm::ByteReader er(eb.data(), eb.size());
  const auto eBack = er.get<std::vector<da::GaitEpisode>>();
  ASSERT_EQ(eBack.size(), 1u);
  EXPECT_EQ(eBack[0].speed, 0.01);
  EXPECT_EQ(eBack[0].status, da::RolloutStatus::kLeftArray);
  EXPECT_TRUE(eBack[0].measured);

  // A truncated stream is an error, not a read past the end.
  dm::ByteReader cut(bytes.data(), bytes.size() - 1);
  EXPECT_THROW(cut.get<std::vector<da::TranslationOutcome>>(), std::runtime_error);
}

// Every (communicator, threads, n): the gathered outcomes equal one process's, bitwise.
TEST(MpiRunTranslations, BitIdenticalToOneProcessForAnyRanksThreadsAndSize) {
  const da::TranslationOptions options{40, true, false};
  for (long n : {0L, 1L, 7L}) {
    const auto jobs = makeJobs(n, 42);
    auto single = makeWorkers(1);
    const auto reference = da::runTranslations(single, jobs, options);
    if (n == 7) {  // the reference is not trivial: outcomes differ, records where asked
      ASSERT_TRUE(reference[1].ok());
      EXPECT_FALSE(reference[1].fingertips.empty());
      EXPECT_FALSE(reference[2].ran);
      EXPECT_NE(reference[0].final, reference[3].final);
    }
    for (MPI_Comm comm : {MPI_COMM_SELF, MPI_COMM_WORLD})
      for (unsigned threads : {1u, 2u}) {
        auto workers = makeWorkers(threads);
        const auto out = dm::runTranslations(comm, workers, jobs, options);
        EXPECT_EQ(out.size(), jobs.size());
        EXPECT_TRUE(bytesOf(out) == bytesOf(reference))
            << n << " jobs on " << dm::sizeOf(comm) << " ranks x " << threads << " threads";
        // Gathered on the root only: the others get nothing.
        const auto rooted =
            dm::runTranslations(comm, workers, jobs, options, nullptr, dm::Gather::kRoot);
        if (dm::rankOf(comm) == 0)
          EXPECT_TRUE(bytesOf(rooted) == bytesOf(reference));
        else
          EXPECT_TRUE(rooted.empty());
      }
  }
}

// A job that keeps its record runs on every rank that gets the outcomes, so state its
// feedback records (report::TaskReplay's fields) exists on each; its outcome is unchanged.
TEST(MpiRunTranslations, AJobThatKeepsItsRecordRunsOnEveryRank) {
  auto jobs = makeJobs(7, 42);
  int ticksSeen = 0;
  jobs[1].feedback = [&](const da::ObjectSample&, da::RadialAttractor&) { ++ticksSeen; };
  const da::TranslationOptions options{40, true, false};
  auto single = makeWorkers(1);
  const auto reference = da::runTranslations(single, jobs, options);
  ASSERT_EQ(ticksSeen, 39);  // every tick but the last
  ticksSeen = 0;
  auto workers = makeWorkers(2);
  const auto out = dm::runTranslations(MPI_COMM_WORLD, workers, jobs, options);
  EXPECT_EQ(ticksSeen, 39) << "rank " << worldRank();
  EXPECT_TRUE(bytesOf(out) == bytesOf(reference));
  ticksSeen = 0;
  const auto rooted =
      dm::runTranslations(MPI_COMM_WORLD, workers, jobs, options, nullptr, dm::Gather::kRoot);
  EXPECT_EQ(ticksSeen, worldRank() == 0 ? 39 : 0);  // only where the outcomes go
  EXPECT_TRUE(worldRank() != 0 || bytesOf(rooted) == bytesOf(reference));
}

TEST(MpiRunTranslations, ProgressOnTheRootCountsTheWholeList) {
  const auto jobs = makeJobs(7, 3);
  auto workers = makeWorkers(2);
  da::ProgressReporter progress("", 7);
  dm::runTranslations(MPI_COMM_WORLD, workers, jobs, {20, false, false}, &progress);
  EXPECT_EQ(progress.done(), worldRank() == 0 ? 7 : 0);
}

TEST(MpiRunTranslations, RanksThatDisagreeOnTheJobsAllThrow) {
  if (worldSize() < 2) GTEST_SKIP() << "needs 2 ranks (ctest runs it under mpirun -np 2)";
  auto workers = makeWorkers(1);
  const std::string sizes = mismatchMessage([&] {
    dm::runTranslations(MPI_COMM_WORLD, workers, makeJobs(worldRank() == 1 ? 5 : 4, 42), {});
  });
  EXPECT_NE(sizes.find("deltaarray::mpi::runTranslations: the 2 ranks must build the same job "
                       "list"),
            std::string::npos)
      << sizes;
  EXPECT_NE(sizes.find("rank 1 has 5 jobs"), std::string::npos) << sizes;
  EXPECT_NE(sizes.find("where rank 0 has 4"), std::string::npos) << sizes;
  EXPECT_NE(sizes.find("different sizes"), std::string::npos) << sizes;
  const std::string seeds = mismatchMessage([&] {
    dm::runTranslations(MPI_COMM_WORLD, workers, makeJobs(4, worldRank() == 1 ? 43 : 42), {});
  });
  EXPECT_NE(seeds.find("same size, different jobs"), std::string::npos) << seeds;
  // Options are part of the job list.
  const std::string ticks = mismatchMessage([&] {
    dm::runTranslations(MPI_COMM_WORLD, workers, makeJobs(4, 42), {worldRank() == 1 ? 10 : 20});
  });
  EXPECT_NE(ticks.find("rank 1 has 4 jobs"), std::string::npos) << ticks;
  // After a mismatch the ranks still work together.
  EXPECT_EQ(dm::runTranslations(MPI_COMM_WORLD, workers, makeJobs(4, 42), {10}).size(), 4u);
}

TEST(MpiRunTranslations, AJobThatThrowsIsAnOutcomeNamingItAndTheOthersAreKept) {
  auto jobs = makeJobs(7, 42);
  jobs[5].start = mpi_test::kOffArray;  // in the last rank's block
  auto workers = makeWorkers(2);
  const auto out = dm::runTranslations(MPI_COMM_WORLD, workers, jobs, {20});
  ASSERT_EQ(out.size(), 7u);
  EXPECT_TRUE(out[5].failed());
  EXPECT_EQ(out[5].statusName(), "error");
  EXPECT_NE(out[5].error.find(std::string("deltaarray::mpi::runTranslations: job 5 of 7 threw: ") +
                              mpi_test::kOffArrayError),
            std::string::npos)
      << out[5].error;
  // The others bit-identical to a single process's, the failed one with the same error.
  auto single = makeWorkers(1);
  const auto reference = da::runTranslations(single, jobs, {20});
  EXPECT_TRUE(reference[5].failed());
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (k == 5) continue;
    EXPECT_FALSE(out[k].failed()) << "job " << k;
    EXPECT_EQ(bytesOf(std::vector<da::TranslationOutcome>{out[k]}),
              bytesOf(std::vector<da::TranslationOutcome>{reference[k]}))
        << "job " << k;
  }
  EXPECT_EQ(reference[5].error.substr(reference[5].error.find(": job")),
            out[5].error.substr(out[5].error.find(": job")));
  // A bad option is the same error on every rank, after they agreed on it.
  EXPECT_THROW(dm::runTranslations(MPI_COMM_WORLD, workers, makeJobs(2, 1), {0}),
               da::invalid_argument);
}

TEST(MpiDistributedFor, AJobThatThrowsOnOneRankMakesEveryRankThrow) {
  const int owner = worldSize() - 1;
  try {
    dm::distributedFor<double>(MPI_COMM_WORLD, "test", 7, 0, {2, nullptr}, [](long k, unsigned) {
      if (k == 6) throw std::runtime_error("job 6 asked to fail");
      return double(k);
    });
    ADD_FAILURE() << "expected RankFailure on rank " << worldRank();
  } catch (const dm::RankFailure& e) {
    const std::string what = e.what();
    EXPECT_TRUE(dm::isCollective(e));
    EXPECT_NE(what.find("test: a job of the 7 failed; rank " + std::to_string(owner) +
                        ": job 6 asked to fail"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("(this is rank " + std::to_string(worldRank()) + ")"), std::string::npos);
  }
}

// Ctrl-C on one rank (core/interrupt.hpp; requested as the SIGINT handler does, in the first
// job of the last rank's share): that rank runs no other job, and every rank throws
// Interrupted together, naming it, instead of gathering results that were never computed.
TEST(MpiDistributedFor, AnInterruptOnOneRankStopsItWithinOneJobAndEveryRankThrows) {
  const int owner = worldSize() - 1;
  const long first = dm::blockOf(7, worldSize(), owner).first;
  long ran = 0;
  try {
    dm::distributedFor<double>(MPI_COMM_WORLD, "test", 7, 0, {1, nullptr}, [&](long k, unsigned) {
      ++ran;
      if (k == first) da::requestInterrupt();
      return double(k);
    });
    ADD_FAILURE() << "expected Interrupted on rank " << worldRank();
  } catch (const dm::Interrupted& e) {
    EXPECT_TRUE(dm::isCollective(e));
    EXPECT_EQ(std::string(e.what()), "test: interrupted (Ctrl-C) on rank " + std::to_string(owner) +
                                         " (this is rank " + std::to_string(worldRank()) + ")");
  }
  const auto block = dm::blockOf(7, worldSize(), worldRank());
  EXPECT_EQ(ran, worldRank() == owner ? 1 : block.second - block.first);
  da::clearInterrupt();
}

TEST(MpiDistributedFor, AnySerialisableResultInJobOrder) {
  for (long n : {0L, 1L, 9L}) {
    const auto out = dm::distributedFor<std::vector<double>>(
        MPI_COMM_WORLD, "test", n, 0, {2, nullptr}, [](long k, unsigned) {
          return std::vector<double>(static_cast<std::size_t>(k % 3), std::sqrt(double(k)));
        });
    ASSERT_EQ(out.size(), static_cast<std::size_t>(n));
    for (long k = 0; k < n; ++k)
      EXPECT_EQ(out[std::size_t(k)],
                std::vector<double>(static_cast<std::size_t>(k % 3), std::sqrt(double(k))));
  }
}

}  // namespace test_mpi

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  deltaarray::mpi::Environment mpi;
  return RUN_ALL_TESTS();
}
