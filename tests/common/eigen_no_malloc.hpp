#pragma once
// Force-included first into every TU of a test program that proves allocation-free hot
// paths (CMake: deltaarray_guard_allocations(target); the whole program must agree):
// EIGEN_RUNTIME_NO_MALLOC makes Eigen check Eigen::internal::set_is_malloc_allowed(), and
// eigen_assert is turned into an exception so that the check (and every other Eigen
// assertion) is live in Release builds too, where NDEBUG would otherwise compile it out.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#include <stdexcept>
#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : throw std::logic_error("eigen_assert failed: " #x))
