#pragma once
/// @file
/// Ctrl-C (SIGINT) for long runs: one process-wide flag that a signal handler sets and the
/// library's long loops read, so that a run asked to stop stops within one work item.
///
/// InterruptHandler (a scope object) installs the handler: the first Ctrl-C sets the flag
/// (all a handler may safely do) and restores the default action, so a second Ctrl-C ends the
/// program at once. requestInterrupt() sets the flag from code (what the handler calls; tests
/// use it). Nothing reads the flag unless it is set, and it is set only by those two.
///
/// Who looks at it, and what they do:
///   - the loops whose partial results are no result (runGaitEpisodes before each episode,
///     mpi::distributedFor before each job of a rank's share, RepsType::run before each
///     epoch, Trainer::run and trainDistalTeacher before each training epoch) throw
///     interrupted_error ("<where>: interrupted (Ctrl-C)"), so that nothing after them runs
///     and no file is written from a half-done run; mpi::distributedFor throws on every rank
///     together (mpi::InterruptedCollectively) once the ranks have agreed that one of them was
///     interrupted;
///   - a rollout given stopIfInterrupted() as its stop rule (RolloutRequest::stopWhen) ends
///     after its current tick with status stopped and message kInterrupted: its record up to
///     then is kept (an experiment then writes its files whole and says they hold a partial
///     run).
/// A program that catches interrupted_error reports it and, by the shell's convention for a
/// program ended by SIGINT, exits with code kInterruptedExitCode (130 = 128 + SIGINT).

#include <atomic>
#include <csignal>
#include <optional>
#include <stdexcept>
#include <string>

namespace deltaarray {

/// What an interrupted run says: the message of a stopped rollout, and the end of
/// interrupted_error's.
inline constexpr const char* kInterrupted = "interrupted (Ctrl-C)";

/// The exit code of a program that stopped because of Ctrl-C (128 + SIGINT, as a shell
/// reports a program that SIGINT ended).
inline constexpr int kInterruptedExitCode = 130;

/// Thrown by a long loop that found an interrupt requested: "<where>: interrupted (Ctrl-C)".
class interrupted_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
// A lock-free atomic is what a signal handler may write besides a volatile sig_atomic_t, and
// unlike the latter it may also be read from the worker threads without a data race.
static_assert(ATOMIC_INT_LOCK_FREE == 2, "core/interrupt.hpp needs a lock-free std::atomic<int>");
inline std::atomic<int> interruptFlag{0};

inline void onInterruptSignal(int) {
  interruptFlag.store(1);
  std::signal(SIGINT, SIG_DFL);
}
}  // namespace detail

/// Asks the running loops to stop (what the SIGINT handler does).
inline void requestInterrupt() noexcept {
  detail::interruptFlag.store(1);
}

/// Whether an interrupt was requested since the flag was last cleared.
inline bool interruptRequested() noexcept {
  return detail::interruptFlag.load() != 0;
}

/// Clears the flag (a program that carries on after an interrupted step; tests).
inline void clearInterrupt() noexcept {
  detail::interruptFlag.store(0);
}

/// @throws interrupted_error "<where>: interrupted (Ctrl-C)" if an interrupt was requested.
inline void throwIfInterrupted(const char* where) {
  if (interruptRequested()) throw interrupted_error(std::string(where) + ": " + kInterrupted);
}

/// kInterrupted if an interrupt was requested, else nothing: a stop rule for a rollout
/// (RolloutRequest::stopWhen, TranslationJob::stopWhen), which then ends after its tick.
inline std::optional<std::string> stopIfInterrupted() {
  if (interruptRequested()) return std::string(kInterrupted);
  return std::nullopt;
}

/// Installs the SIGINT handler (file comment) for its lifetime and restores the default
/// action after it. One at a time: it neither nests nor restores a handler of the program's.
class InterruptHandler {
 public:
  InterruptHandler() { std::signal(SIGINT, detail::onInterruptSignal); }
  ~InterruptHandler() { std::signal(SIGINT, SIG_DFL); }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
};

}  // namespace deltaarray
