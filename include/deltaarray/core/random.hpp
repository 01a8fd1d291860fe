#pragma once
/// @file
/// Seeded random numbers with results that do not depend on the standard library.
///
/// std::uniform_real_distribution and std::normal_distribution are implementation-defined,
/// so their draws differ between libstdc++ and libc++. Rng draws raw 64-bit words from
/// std::mt19937_64 (fully specified by the standard) and transforms them itself, so the
/// same seed gives the same numbers on every conforming platform.

#include <cmath>
#include <cstdint>
#include <random>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// A seeded pseudo-random generator. Every random draw in the library takes one.
class Rng {
 public:
  /// @param seed any 64-bit value; equal seeds give equal streams.
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Raw 64 random bits.
  std::uint64_t bits() { return engine_(); }

  /// Uniform on [0, 1) with 53 bits of resolution.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform on [lo, hi). @throws invalid_argument unless lo <= hi, both finite.
  double uniform(double lo, double hi) {
    DELTAARRAY_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo <= hi,
                     "Rng::uniform: expected finite lo <= hi, got [" << lo << ", " << hi << ")");
    return lo + (hi - lo) * uniform01();
  }

  /// Uniform integer on [0, n). @throws invalid_argument unless n > 0.
  std::uint64_t below(std::uint64_t n) {
    DELTAARRAY_CHECK(n > 0, "Rng::below: expected n > 0, got " << n);
    // Lemire's rejection keeps the draw unbiased.
    const std::uint64_t threshold = (0 - n) % n;
    for (;;) {
      const std::uint64_t r = engine_();
      if (r >= threshold) return r % n;
    }
  }

  /// Standard normal draw (Marsaglia polar method; caches the second value).
  double normal() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = 2.0 * uniform01() - 1.0;
      v = 2.0 * uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    hasSpare_ = true;
    return u * f;
  }

  /// Normal draw with the given mean and standard deviation (>= 0).
  double normal(double mean, double stddev) {
    DELTAARRAY_CHECK(std::isfinite(mean) && std::isfinite(stddev) && stddev >= 0.0,
                     "Rng::normal: expected finite mean and stddev >= 0, got mean "
                         << mean << ", stddev " << stddev);
    return mean + stddev * normal();
  }

  /// Derives an independent seed for stream @p k (task k, thread k) from @p seed, so that
  /// parallel work is reproducible whatever the thread count (SplitMix64 finaliser).
  static std::uint64_t derive(std::uint64_t seed, std::uint64_t k) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (k + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

}  // namespace deltaarray
