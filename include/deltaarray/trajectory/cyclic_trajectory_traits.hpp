#pragma once
/// @file
/// The CyclicTrajectory interface: the shape of one fingertip cycle. The minimal API,
/// documented in docs/extending.md ("A trajectory"):
/// @code
/// CycleSample sample(double psi) const;  // shape of the cycle at phase psi (rad)
/// double period() const;                 // s, > 0
/// double stroke() const;                 // largest horizontal half-amplitude, m, >= 0
/// @endcode
///
/// Contract (checked for every model by tests/trajectory/test_trajectory_conformance.cpp):
/// samples are finite for every finite phase, periodic in psi with period 2 pi, h stays in
/// [-1, 1], and dh, ddh, dz, ddz are the derivatives of h and z with respect to psi.

#include <type_traits>
#include <utility>

#include "deltaarray/trajectory/cycle_sample.hpp"

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct has_trajectory_api : std::false_type {};
template <typename T>
struct has_trajectory_api<T,
                          std::void_t<decltype(CycleSample(std::declval<const T&>().sample(0.0))),
                                      decltype(double(std::declval<const T&>().period())),
                                      decltype(double(std::declval<const T&>().stroke()))>>
    : std::true_type {};
}  // namespace detail

/// True when @p T provides the CyclicTrajectory API (see this file's documentation).
template <typename T>
struct is_cyclic_trajectory : std::bool_constant<detail::has_trajectory_api<T>::value> {};

/// is_cyclic_trajectory<T>::value.
template <typename T>
inline constexpr bool is_cyclic_trajectory_v = is_cyclic_trajectory<T>::value;

/// Fails compilation with a message naming what is missing when @p T is not a
/// CyclicTrajectory.
template <typename T>
constexpr void assertCyclicTrajectory() {
  static_assert(is_cyclic_trajectory_v<T>,
                "deltaarray: this type is not a CyclicTrajectory: it needs `CycleSample "
                "sample(double psi) const`, `double period() const` and `double stroke() const` "
                "(see deltaarray/trajectory/cyclic_trajectory_traits.hpp and docs/extending.md)");
}

#ifdef __cpp_concepts
namespace concepts {
/// C++20 concept form of is_cyclic_trajectory_v.
template <typename T>
concept CyclicTrajectory = is_cyclic_trajectory_v<T>;
}  // namespace concepts
#endif

}  // namespace deltaarray
