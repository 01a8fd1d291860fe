#pragma once
/// @file
/// Errors and input checks.
///
/// Every public function that takes user numbers validates them and throws
/// deltaarray::invalid_argument with a message of the form
/// "Function: what must hold, got value (hint)". Internal invariants use
/// DELTAARRAY_ASSERT, which is compiled out in release builds.

#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace deltaarray {

/// Thrown when a caller passes a value the library cannot work with: NaN or infinity,
/// a non-positive size, an index out of range, mismatched dimensions.
/// Derives from std::invalid_argument so generic handlers still catch it.
class invalid_argument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Thrown when a file cannot be written (or read) whole: the folder is missing, the disk is
/// full, a rename fails. what() names the caller, the path and the reason. Derives from
/// std::runtime_error, which such failures were thrown as before it existed.
class io_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace deltaarray

/// Validates user input; always on. @p msg is a stream expression, evaluated only on failure:
/// `DELTAARRAY_CHECK(k > 0, "RadialAttractor: gain kx must be > 0, got " << k);`
#define DELTAARRAY_CHECK(cond, msg)                                         \
  do {                                                                      \
    if (!(cond)) {                                                          \
      std::ostringstream deltaarray_check_stream_;                          \
      deltaarray_check_stream_ << msg;                                      \
      throw ::deltaarray::invalid_argument(deltaarray_check_stream_.str()); \
    }                                                                       \
  } while (false)

/// Internal invariant; compiled out with NDEBUG. Never used for user input.
#define DELTAARRAY_ASSERT(cond) assert(cond)

namespace deltaarray {

/// @name Reusable checks for user numbers
/// Each names the calling function (@p where) and the parameter (@p what) in its message.
/// @{

/// Requires @p value to be finite (not NaN, not infinite).
inline void checkFinite(double value, const char* where, const char* what) {
  DELTAARRAY_CHECK(std::isfinite(value), where << ": " << what << " must be finite, got " << value);
}

/// Requires @p value to be finite and > 0.
inline void checkPositive(double value, const char* where, const char* what) {
  DELTAARRAY_CHECK(std::isfinite(value) && value > 0.0,
                   where << ": " << what << " must be finite and > 0, got " << value);
}

/// Requires @p value to be finite and >= 0.
inline void checkNonNegative(double value, const char* where, const char* what) {
  DELTAARRAY_CHECK(std::isfinite(value) && value >= 0.0,
                   where << ": " << what << " must be finite and >= 0, got " << value);
}

/// Requires @p lo <= @p value <= @p hi (and finite).
inline void checkInRange(double value, double lo, double hi, const char* where, const char* what) {
  DELTAARRAY_CHECK(
      std::isfinite(value) && value >= lo && value <= hi,
      where << ": " << what << " must be in [" << lo << ", " << hi << "], got " << value);
}

/// Requires 0 <= @p index < @p size.
inline void checkIndex(long index, long size, const char* where, const char* what) {
  DELTAARRAY_CHECK(index >= 0 && index < size,
                   where << ": " << what << " must be in [0, " << size << "), got " << index);
}

/// Requires every coefficient of an Eigen expression to be finite.
template <typename Derived>
void checkAllFinite(const Derived& m, const char* where, const char* what) {
  for (long j = 0; j < static_cast<long>(m.cols()); ++j) {
    for (long i = 0; i < static_cast<long>(m.rows()); ++i) {
      DELTAARRAY_CHECK(std::isfinite(static_cast<double>(m(i, j))),
                       where << ": " << what << " must be finite, got " << m(i, j) << " at (" << i
                             << ", " << j << ")");
    }
  }
}

/// Requires an Eigen object to have the given shape.
template <typename Derived>
void checkShape(const Derived& m, long rows, long cols, const char* where, const char* what) {
  DELTAARRAY_CHECK(static_cast<long>(m.rows()) == rows && static_cast<long>(m.cols()) == cols,
                   where << ": " << what << " must be " << rows << " x " << cols << ", got "
                         << m.rows() << " x " << m.cols());
}
/// @}

}  // namespace deltaarray
