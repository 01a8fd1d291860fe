#pragma once
/// @file
/// The VelocityField interface.

#include <type_traits>
#include <utility>

#include "deltaarray/core/types.hpp"

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct is_velocity_field_impl : std::false_type {};
template <typename T>
struct is_velocity_field_impl<
    T, std::void_t<decltype(Vec2(std::declval<const T&>().velocity(0, Vec2())))>> : std::true_type {
};

template <typename T, typename = void>
struct has_walls_impl : std::false_type {};
template <typename T>
struct has_walls_impl<T, std::void_t<decltype(bool(std::declval<const T&>().raised(0))),
                                     decltype(Vec2(std::declval<const T&>().wallOffset(0)))>>
    : std::true_type {};
}  // namespace detail

/// True when @p T provides the VelocityField API:
/// @code
/// Vec2 velocity(int index, const Vec2& world_p) const;  // desired object velocity, m/s,
///                                                       // at delta `index`, centred at world_p
/// @endcode
/// A field may also mark raised "wall" deltas (paper Sec. VI-B) by providing
/// `bool raised(int index) const` and `Vec2 wallOffset(int index) const` (see WithWalls).
template <typename T>
inline constexpr bool is_velocity_field_v = detail::is_velocity_field_impl<T>::value;

/// True when field @p T marks wall deltas.
template <typename T>
inline constexpr bool has_walls_v = detail::has_walls_impl<T>::value;

#ifdef __cpp_concepts
template <typename T>
concept VelocityField = is_velocity_field_v<T>;
#endif

/// Fails compilation with a readable message when @p T is not a velocity field.
template <typename T>
constexpr void assertVelocityField() {
  static_assert(is_velocity_field_v<T>,
                "deltaarray: this type is not a VelocityField: it needs "
                "Vec2 velocity(int index, const Vec2& world_p) const (see "
                "deltaarray/field/field_traits.hpp and docs/extending.md)");
}

}  // namespace deltaarray
