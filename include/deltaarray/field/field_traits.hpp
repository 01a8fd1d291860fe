#pragma once
/// @file
/// The VelocityField interface: the desired object velocity at each delta. The minimal API,
/// documented in docs/extending.md ("A field"):
/// @code
/// Vec2 velocity(int index, const Vec2& world_p) const;  // desired object velocity, m/s,
///                                                       // at delta `index`, centred at world_p
/// @endcode
/// A field may also mark raised "wall" deltas (paper Sec. VI-B) by providing
/// `bool raised(int index) const` and `Vec2 wallOffset(int index) const` (see WithWalls).
///
/// Contract (checked for every model by tests/field/test_field_conformance.cpp): velocity()
/// is finite for every delta of the array and every finite position, does not change the
/// field (calling it twice gives the same value), and depends only on its arguments and the
/// field's own state.

#include <type_traits>
#include <utility>

#include "deltaarray/core/types.hpp"

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct has_field_velocity : std::false_type {};
template <typename T>
struct has_field_velocity<T,
                          std::void_t<decltype(Vec2(std::declval<const T&>().velocity(0, Vec2())))>>
    : std::true_type {};

template <typename T, typename = void>
struct has_field_walls : std::false_type {};
template <typename T>
struct has_field_walls<T, std::void_t<decltype(bool(std::declval<const T&>().raised(0))),
                                      decltype(Vec2(std::declval<const T&>().wallOffset(0)))>>
    : std::true_type {};
}  // namespace detail

/// True when @p T provides the VelocityField API (see this file's documentation).
template <typename T>
struct is_velocity_field : std::bool_constant<detail::has_field_velocity<T>::value> {};

/// is_velocity_field<T>::value.
template <typename T>
inline constexpr bool is_velocity_field_v = is_velocity_field<T>::value;

/// True when field @p T marks wall deltas (the optional `raised` and `wallOffset`).
template <typename T>
struct has_walls : std::bool_constant<detail::has_field_walls<T>::value> {};

/// has_walls<T>::value.
template <typename T>
inline constexpr bool has_walls_v = has_walls<T>::value;

/// Fails compilation with a message naming what is missing when @p T is not a VelocityField.
template <typename T>
constexpr void assertVelocityField() {
  static_assert(is_velocity_field_v<T>,
                "deltaarray: this type is not a VelocityField: it needs `Vec2 velocity(int "
                "index, const Vec2& world_p) const` (see deltaarray/field/field_traits.hpp and "
                "docs/extending.md)");
}

#ifdef __cpp_concepts
namespace concepts {
/// C++20 concept form of is_velocity_field_v.
template <typename T>
concept VelocityField = is_velocity_field_v<T>;
}  // namespace concepts
#endif

}  // namespace deltaarray
