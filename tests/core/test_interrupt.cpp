// core/interrupt.hpp: the Ctrl-C flag a signal handler sets and the long loops read.
#include <deltaarray/core/interrupt.hpp>

#include <gtest/gtest.h>

#include <signal.h>  // sigaction (POSIX)

#include <csignal>
#include <string>

#include "test_support.hpp"

namespace interrupt_test {

namespace da = deltaarray;

TEST(Interrupt, ARequestSetsTheFlagThatTheChecksRead) {
  const da::test::ClearInterruptAtExit clear;
  EXPECT_FALSE(da::interruptRequested());
  EXPECT_NO_THROW(da::throwIfInterrupted("loop"));
  EXPECT_FALSE(da::stopIfInterrupted().has_value());
  da::requestInterrupt();
  EXPECT_TRUE(da::interruptRequested());
  try {
    da::throwIfInterrupted("loop");
    ADD_FAILURE() << "expected interrupted_error";
  } catch (const da::interrupted_error& e) {
    EXPECT_EQ(std::string(e.what()), "loop: interrupted (Ctrl-C)");
  }
  EXPECT_EQ(da::stopIfInterrupted().value_or(""), da::kInterrupted);
  da::clearInterrupt();
  EXPECT_FALSE(da::interruptRequested());
  EXPECT_EQ(da::kInterruptedExitCode, 128 + SIGINT);
}

// The handler: SIGINT sets the flag and gives Ctrl-C back its default action (a second one
// ends the program); the scope object restores the default when it ends.
TEST(Interrupt, TheHandlerTurnsSigintIntoTheFlagOnce) {
  const da::test::ClearInterruptAtExit clear;
  {
    const da::InterruptHandler handler;
    ASSERT_EQ(std::raise(SIGINT), 0);
    EXPECT_TRUE(da::interruptRequested());
    struct sigaction now {};
    ASSERT_EQ(sigaction(SIGINT, nullptr, &now), 0);
    EXPECT_EQ(now.sa_handler, SIG_DFL);
  }
  struct sigaction after {};
  ASSERT_EQ(sigaction(SIGINT, nullptr, &after), 0);
  EXPECT_EQ(after.sa_handler, SIG_DFL);
}

}  // namespace interrupt_test
