#pragma once
/// @file
/// Ctrl-C (SIGINT) in the examples: the first one asks the run to stop, a second one ends the
/// program at once.
///
/// examples::run() installs the handler for the body it runs. The handler only sets a flag
/// (all a signal handler may safely do) and restores the default action, so a second Ctrl-C
/// kills the program as usual. The flag is read where a run can stop cleanly: the rollouts of
/// examples::runTranslations() and translate's rollout stop after their current tick (status
/// "stopped", message kInterrupted), the rest of a batch stops after one tick per job, and
/// the program then writes its files as usual (whole files, each written atomically), with
/// "interrupted": true in summary.json; run() says so on stderr and exits with code 130
/// (128 + SIGINT, as a shell reports a program killed by Ctrl-C).
///
/// Not covered: examples::runGaitEpisodes() and the learning loops do not look at the flag;
/// there the first Ctrl-C only marks the run as interrupted when it ends.

#include <csignal>
#include <optional>
#include <string>

namespace examples {

/// The reason an interrupted rollout stopped with (RolloutResult::message).
inline constexpr const char* kInterrupted = "interrupted (Ctrl-C)";

/// Set by the SIGINT handler; volatile sig_atomic_t is what a handler may write.
inline volatile std::sig_atomic_t interruptRequested = 0;

/// The SIGINT handler: records the request and lets a second Ctrl-C end the program.
inline void onInterrupt(int) {
  interruptRequested = 1;
  std::signal(SIGINT, SIG_DFL);
}

/// Whether Ctrl-C was pressed since run() started the body.
inline bool interrupted() {
  return interruptRequested != 0;
}

/// kInterrupted if Ctrl-C was pressed, else nothing: a RolloutRequest::stopWhen rule.
inline std::optional<std::string> stopIfInterrupted() {
  if (interrupted()) return std::string(kInterrupted);
  return std::nullopt;
}

}  // namespace examples
