#pragma once
/// @file
/// The experiments under an MPI launcher (mpirun, srun): one hook for every example.
///
/// Example plumbing, not library API: the Session is a program's policy for its process
/// (which rank prints, where the other ranks' --out goes, MPI_Abort on a rank's own error),
/// which a library must not impose on its users; and the examples build from one source with
/// or without MPI, so the choice between deltaarray:: and deltaarray::mpi:: batches is made
/// here, at compile time and by the launcher. The batches themselves are the library's
/// (tasks/evaluation.hpp, tasks/gait_episode.hpp, mpi/rollouts.hpp).
///
/// examples::run() starts a Session: when the program was started by an MPI launcher and
/// built with deltaarray::mpi, MPI is initialised and every rank runs the whole program
/// (SPMD). The ranks then
///   - check that they were given the same command line (Cli::parse; a rank with another
///     --seed is an error on every rank),
///   - share the rollouts: examples::runTranslations() and examples::runGaitEpisodes() spread
///     the jobs over the ranks (deltaarray::mpi) and give every rank all the outcomes, bit-
///     identical to one process's, so that every step after them (training, the next job
///     list, the summary) is computed alike on every rank,
///   - leave the output to rank 0: the others print nothing (stdout, and stderr but for
///     their errors), and their --out is a scratch folder removed at exit, so only rank 0
///     writes files, progress and the summary.
/// An error every rank learnt together (deltaarray::mpi::isCollective) ends each rank with
/// exit code 2; any other error under MPI ends all ranks through MPI_Abort (the others
/// might otherwise wait for this rank forever). Started plainly, nothing of this happens.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <deltaarray/tasks/evaluation.hpp>
#include <deltaarray/tasks/gait_episode.hpp>

#if DELTAARRAY_EXAMPLES_MPI
#include <unistd.h>

#include <deltaarray/mpi/mpi.hpp>
#endif

namespace examples {

/// The MPI side of one example run (see the file comment); one per process, made by run().
class Session {
 public:
  Session() {
#if DELTAARRAY_EXAMPLES_MPI
    if (!deltaarray::mpi::launchedByMpi()) return;
    env_ = std::make_unique<deltaarray::mpi::Environment>();
    rank_ = env_->rank();
    size_ = env_->size();
    if (rank_ != 0) {
      // Rank 0 speaks for all: the others' stdout and stderr (results, progress) go to
      // /dev/null; their errors still reach the original stderr (fail()).
      const int fd = ::dup(2);
      if (fd >= 0) errors_ = ::fdopen(fd, "w");
      if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr))
        std::fprintf(errors(), "rank %d: cannot silence stdout and stderr\n", rank_);
    }
#endif
    current() = this;
  }
  ~Session() {
    if (errors_) std::fclose(errors_);
    if (!scratch_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(scratch_, ec);
    }
    current() = nullptr;
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// The session of this process, or nullptr outside run().
  static Session*& current() {
    static Session* session = nullptr;
    return session;
  }

  int rank() const {
    return rank_;
  }
  int size() const {
    return size_;
  }
  /// More than one rank: the rollouts are shared.
  bool distributed() const {
    return size_ > 1;
  }

  /// The folder a rank other than 0 writes to instead of @p out (created, removed at exit).
  std::string scratchFor(const std::string& program) {
    if (scratch_.empty()) {
      std::string id = std::to_string(rank_);
#if DELTAARRAY_EXAMPLES_MPI
      id += "-" + std::to_string(static_cast<long>(::getpid()));
#endif
      scratch_ = (std::filesystem::temp_directory_path() / (program + "-rank" + id)).string();
    }
    return scratch_;
  }

  /// Under MPI: every rank must have been given the same @p args (collective).
  /// @throws deltaarray::mpi::JobListMismatch (every rank) otherwise.
  void agreeOnCommandLine(const std::string& program, const std::vector<std::string>& args) const {
#if DELTAARRAY_EXAMPLES_MPI
    if (!distributed()) return;
    deltaarray::mpi::ByteWriter w;
    w.put(args);
    deltaarray::mpi::checkAgreement(MPI_COMM_WORLD, program, static_cast<long>(args.size()),
                                    deltaarray::mpi::fingerprint(w), "arguments", "command line");
#else
    (void)program;
    (void)args;
#endif
  }

  /// Reports @p e (on stderr, naming this rank under MPI) and returns the exit code; an
  /// error this rank alone knows about ends every rank here (MPI_Abort).
  int fail(const std::string& message, const std::exception* e) const {
#if DELTAARRAY_EXAMPLES_MPI
    if (distributed()) {
      std::fprintf(errors(), "%s (rank %d of %d)\n", message.c_str(), rank_, size_);
      std::fflush(errors());
      if (!e || !deltaarray::mpi::isCollective(*e)) deltaarray::mpi::Environment::abort(2);
      return 2;
    }
#else
    (void)e;
#endif
    std::fprintf(stderr, "%s\n", message.c_str());
    return 2;
  }

 private:
  // Where this rank's errors go: stderr, or on ranks other than 0 a copy of it taken before
  // stderr was silenced.
  std::FILE* errors() const {
    return errors_ ? errors_ : stderr;
  }

#if DELTAARRAY_EXAMPLES_MPI
  std::unique_ptr<deltaarray::mpi::Environment> env_;
#endif
  std::FILE* errors_ = nullptr;
  int rank_ = 0;
  int size_ = 1;
  std::string scratch_;
};

/// deltaarray::runTranslations(), or deltaarray::mpi::runTranslations() over every rank when
/// the example runs under MPI: every rank gets every outcome (the jobs that keep their record,
/// such as report::TaskReplay's, run on every rank: mpi/rollouts.hpp says why). Ctrl-C
/// (deltaarray/core/interrupt.hpp) stops each rollout after its current tick on one process;
/// under MPI the batch throws mpi::Interrupted on every rank. A program whose jobs all keep
/// state in their closures (fault_detection's detectors) calls deltaarray::runTranslations,
/// each rank running every job.
template <typename Controller, typename Engine>
std::vector<deltaarray::TranslationOutcome> runTranslations(
    deltaarray::RolloutWorkers<Controller, Engine>& workers,
    const std::vector<deltaarray::TranslationJob<typename Controller::FieldType>>& jobs,
    const deltaarray::TranslationOptions& options = {},
    deltaarray::ProgressReporter* progress = nullptr) {
#if DELTAARRAY_EXAMPLES_MPI
  if (Session::current() && Session::current()->distributed())
    return deltaarray::mpi::runTranslations(MPI_COMM_WORLD, workers, jobs, options, progress);
#endif
  return deltaarray::runTranslations(workers, jobs, options, progress);
}

/// deltaarray::runGaitEpisodes(), spread over the ranks when the example runs under MPI.
template <typename Controller, typename Engine, typename Prepare>
std::vector<deltaarray::GaitEpisode> runGaitEpisodes(
    deltaarray::RolloutWorkers<Controller, Engine>& workers, long n, Prepare&& prepare,
    const deltaarray::GaitEpisodeOptions& options = {},
    deltaarray::ProgressReporter* progress = nullptr) {
#if DELTAARRAY_EXAMPLES_MPI
  if (Session::current() && Session::current()->distributed())
    return deltaarray::mpi::runGaitEpisodes(MPI_COMM_WORLD, workers, n, prepare, options, progress);
#endif
  return deltaarray::runGaitEpisodes(workers, n, prepare, options, progress);
}

}  // namespace examples
