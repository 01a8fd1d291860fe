#pragma once
/// @file
/// MPI's lifetime for a program: Environment initialises MPI (with the thread level the
/// distributed calls need) and finalises it; launchedByMpi() tells whether the program was
/// started by an MPI launcher (mpirun, mpiexec, srun).

#include <mpi.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace deltaarray::mpi {

/// True when an MPI launcher started this process: Open MPI's mpirun (OMPI_COMM_WORLD_SIZE),
/// PMIx launchers such as `srun --mpi=pmix` and Open MPI 5 (PMIX_RANK), or PMI-1/2 launchers
/// such as MPICH's Hydra and `srun --mpi=pmi2` (PMI_RANK). A program may then initialise
/// MPI; started plainly it may skip MPI altogether (a singleton MPI_Init costs a daemon).
inline bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

/// Initialises MPI on construction (MPI_THREAD_FUNNELED: only the thread that made the
/// Environment calls MPI, which is how distributedFor() uses it) and finalises it on
/// destruction, unless MPI was already initialised by someone else (then it does neither).
class Environment {
 public:
  /// @throws std::runtime_error when MPI cannot give MPI_THREAD_FUNNELED.
  Environment() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (initialised) return;
    int provided = MPI_THREAD_SINGLE;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    owner_ = true;
    if (provided < MPI_THREAD_FUNNELED) {
      MPI_Finalize();
      owner_ = false;
      throw std::runtime_error(
          "deltaarray::mpi::Environment: expected MPI_THREAD_FUNNELED support, got level " +
          std::to_string(provided));
    }
  }
  ~Environment() {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (owner_ && !finalised) MPI_Finalize();
  }
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  /// MPI_COMM_WORLD's rank and size.
  int rank() const {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
  int size() const {
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
  }

  /// Ends every rank of MPI_COMM_WORLD with exit code @p code: for an error that only this
  /// rank knows about (the others would wait for it in their next collective).
  [[noreturn]] static void abort(int code) {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();  // MPI_Abort does not return
  }

 private:
  bool owner_ = false;
};

}  // namespace deltaarray::mpi
