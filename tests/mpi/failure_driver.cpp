// Two ranks where something goes wrong, each ending as a program built on deltaarray::mpi
// should (as examples/common/cli.hpp does): a collective error (every rank throws it) is
// reported and the rank exits with code 3; an error only this rank knows about ends every
// rank through MPI_Abort (exit code 4). tests/mpi/expect_failure.cmake checks that both
// ranks end non-zero, in time, with messages that name the rank and what went wrong.
//
//   mpi_failure_driver throw     a job on rank 1 throws during its share (distributedFor;
//                                runTranslations keeps a throwing job as an outcome instead)
//   mpi_failure_driver mismatch  rank 1 builds its jobs from another seed
//   mpi_failure_driver abort     rank 1 throws before the collective call
#include <deltaarray/mpi/mpi.hpp>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "translation_jobs.hpp"

int main(int argc, char** argv) {
  namespace dm = deltaarray::mpi;
  dm::Environment mpi;
  const int rank = mpi.rank();
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode != "throw" && mode != "mismatch" && mode != "abort")
      throw deltaarray::invalid_argument(
          "mpi_failure_driver: expected a mode throw|mismatch|"
          "abort, got '" +
          mode + "'");
    auto jobs = mpi_test::makeJobs(6, mode == "mismatch" && rank == 1 ? 43 : 42);
    if (mode == "abort" && rank == 1) throw std::runtime_error("rank-local failure");
    if (mode == "throw") {
      const auto out = dm::distributedFor<double>(
          MPI_COMM_WORLD, "mpi_failure_driver", 6, 0, {2, nullptr}, [](long k, unsigned) {
            // rank 1's block: [3, 6)
            if (k == 4) throw std::runtime_error("job 4 asked to fail");
            return double(k);
          });
      std::printf("rank %d: %zu outcomes\n", rank, out.size());
      return 0;
    }
    auto workers = mpi_test::makeWorkers(2);
    const auto out = dm::runTranslations(MPI_COMM_WORLD, workers, jobs, {20});
    std::printf("rank %d: %zu outcomes\n", rank, out.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: %s\n", rank, e.what());
    if (mpi.size() > 1 && !dm::isCollective(e)) {
      std::fprintf(stderr, "rank %d: aborting every rank\n", rank);
      std::fflush(stderr);
      dm::Environment::abort(4);
    }
    std::fprintf(stderr, "rank %d exits with 3\n", rank);
    return 3;
  }
}
