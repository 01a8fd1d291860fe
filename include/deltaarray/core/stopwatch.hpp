#pragma once
/// @file
/// Stopwatch: wall-clock seconds since construction (or the last restart), for the experiments'
/// reports. Monotonic (std::chrono::steady_clock); not for timing hot code (use bench/).

#include <chrono>

namespace deltaarray {

/// Wall-clock time since it started.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  /// Starts again from now.
  void restart() { start_ = std::chrono::steady_clock::now(); }
  /// Seconds since the start.
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace deltaarray
