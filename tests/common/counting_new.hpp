#pragma once
// Counting replacements of the global allocation functions (C++17 [new.delete]) for the
// no-allocation tests. Include in exactly ONE translation unit of a test program: the
// replacements are program-wide. gNews counts every operator new call.

#include <Eigen/Core>

#include <atomic>
#include <cstdlib>
#include <new>

namespace deltaarray::test {
inline std::atomic<long> gNews{0};

/// Runs @p f with Eigen's heap guard on (tests/common/eigen_no_malloc.hpp: an Eigen allocation
/// throws) and returns the number of operator new calls it made.
template <typename F>
long allocationsDuring(F&& f) {
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  return gNews.load() - before;
}
}  // namespace deltaarray::test

// They pair malloc with free, which GCC's heuristic cannot see through.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  deltaarray::test::gNews.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return ::operator new(n);
}
// The nothrow forms too (std::stable_sort's buffer uses them): otherwise the library's nothrow
// new would pair with the free below.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  deltaarray::test::gNews.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept {
  return ::operator new(n, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
