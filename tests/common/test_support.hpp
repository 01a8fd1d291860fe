#pragma once
// Helpers shared by the test suites.

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include <deltaarray/core/error.hpp>

namespace deltaarray::test {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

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

}  // namespace deltaarray::test
