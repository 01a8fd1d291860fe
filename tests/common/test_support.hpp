#pragma once
// Helpers shared by the test suites.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <deltaarray/core/error.hpp>
#include <deltaarray/core/interrupt.hpp>

namespace deltaarray::test {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Clears the interrupt flag (core/interrupt.hpp) when it goes out of scope, so a test that
/// requests an interrupt leaves none behind for the next, also when it fails.
struct ClearInterruptAtExit {
  ClearInterruptAtExit() { deltaarray::clearInterrupt(); }
  ~ClearInterruptAtExit() { deltaarray::clearInterrupt(); }
};

/// Expects @p f to throw deltaarray::invalid_argument whose message contains @p needle.
template <typename F>
void expectInvalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected deltaarray::invalid_argument mentioning '" << needle << "'";
  } catch (const deltaarray::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message was: " << e.what();
  }
}

/// The message of the deltaarray::invalid_argument that @p f throws, or "" if it throws none.
template <typename F>
std::string thrownMessage(F&& f) {
  try {
    f();
  } catch (const deltaarray::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// Central finite difference of a scalar function of one variable.
template <typename F>
double centralDifference(F&& f, double x, double h) {
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

/// How often @p what occurs in @p s (e.g. SVG elements of a kind).
inline std::size_t countOf(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1))
    ++n;
  return n;
}

/// Whether this build may contract a * b + c into one fused multiply-add (hardware FMA, e.g.
/// -march=native on an AVX2 or AVX-512 machine, and g++'s default -ffp-contract=fast for C++):
/// then two codes that write the same operations in the same order may still round
/// differently, at the compiler's discretion, and can only be compared to a few ulp. (The
/// project's default build targets the x86-64 baseline, which has no FMA.)
#ifdef __FP_FAST_FMA
inline constexpr bool kMayContractFma = true;
#else
inline constexpr bool kMayContractFma = false;
#endif

/// @p got equals @p expected bit for bit (as doubles compare: -0 == +0) where the build
/// cannot contract multiply-adds; otherwise within 8 ulp of @p scale, the magnitude of the
/// terms that were summed (a fused multiply-add rounds once where the plain one rounds twice:
/// at most half an ulp of each term per contracted operation, a few per computed value).
inline ::testing::AssertionResult sameUpToContraction(double got, double expected, double scale) {
  if (got == expected) return ::testing::AssertionSuccess();
  const double tolerance = 8.0 * std::numeric_limits<double>::epsilon() * scale;
  if (kMayContractFma && std::abs(got - expected) <= tolerance)
    return ::testing::AssertionSuccess();
  ::testing::AssertionResult failure = ::testing::AssertionFailure();
  failure << "got " << got << ", expected " << expected << " (difference " << got - expected;
  if (kMayContractFma)
    failure << ", tolerance " << tolerance << ")";
  else
    failure << "; bit for bit: this build does not contract multiply-adds)";
  return failure;
}

}  // namespace deltaarray::test
