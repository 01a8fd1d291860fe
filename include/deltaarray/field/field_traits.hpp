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
/// Such a wall field must then also provide `mask()`, whose `size()` is the number of deltas
/// (the controller checks it against its grid's; WithWalls: its WallMask), and `inner()`, the
/// field without its walls (a VelocityField: what wall designs and replays read). The
/// controller checks all four at compile time (is_wall_field_v, assertWallField()).
///
/// A field may also evaluate a block of consecutive deltas at once (the controller's hot path
/// calls it once per block of deltas, so its arithmetic vectorises):
/// @code
/// void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
///                 Eigen::Ref<Eigen::ArrayX2d> out) const;  // row k: delta first + k
/// @endcode
/// It must give what velocity() gives row by row (to rounding; the library's fields give the
/// same bits where the build does not contract multiply-adds into FMA), not allocate, and throw
/// invalid_argument for rows outside the array or blocks of different sizes. Without it,
/// fieldVelocities() calls velocity() per row, so every field works in the batched path.
///
/// Contract (checked for every model by tests/field/test_field_conformance.cpp): velocity()
/// is finite for every delta of the array and every finite position, does not change the
/// field (calling it twice gives the same value), and depends only on its arguments and the
/// field's own state.

#include <type_traits>
#include <utility>

#include "deltaarray/core/error.hpp"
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
struct has_field_velocities : std::false_type {};
template <typename T>
struct has_field_velocities<T, std::void_t<decltype(std::declval<const T&>().velocities(
                                   0, std::declval<const Eigen::Ref<const Eigen::ArrayX2d>&>(),
                                   std::declval<Eigen::Ref<Eigen::ArrayX2d>>()))>>
    : std::true_type {};

template <typename T, typename = void>
struct has_field_walls : std::false_type {};
template <typename T>
struct has_field_walls<T, std::void_t<decltype(bool(std::declval<const T&>().raised(0))),
                                      decltype(Vec2(std::declval<const T&>().wallOffset(0)))>>
    : std::true_type {};

template <typename T, typename = void>
struct has_field_wall_mask : std::false_type {};
template <typename T>
struct has_field_wall_mask<
    T, std::void_t<decltype(static_cast<Eigen::Index>(std::declval<const T&>().mask().size()))>>
    : std::true_type {};

template <typename T, typename = void>
struct has_field_inner : std::false_type {};
template <typename T>
struct has_field_inner<T, std::void_t<decltype(std::declval<const T&>().inner())>>
    : has_field_velocity<std::decay_t<decltype(std::declval<const T&>().inner())>> {};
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

/// True when field @p T is a complete wall field: it marks wall deltas (has_walls) and has
/// the `mask()` (with `size()`) and the `inner()` (a VelocityField) a wall field needs.
template <typename T>
struct is_wall_field : std::bool_constant<has_walls_v<T> && detail::has_field_wall_mask<T>::value &&
                                          detail::has_field_inner<T>::value> {};

/// is_wall_field<T>::value.
template <typename T>
inline constexpr bool is_wall_field_v = is_wall_field<T>::value;

/// Fails compilation with a message naming what is missing when @p T marks wall deltas
/// (has_walls_v) but lacks the rest of a wall field's API (nothing for a field without walls).
template <typename T>
constexpr void assertWallField() {
  if constexpr (has_walls_v<T>) {
    static_assert(detail::has_field_wall_mask<T>::value,
                  "deltaarray: this field has walls (raised(), wallOffset()), so it needs "
                  "mask(): a wall field needs mask(), whose size() is the number of deltas (see "
                  "deltaarray/field/field_traits.hpp and docs/extending.md)");
    static_assert(detail::has_field_inner<T>::value,
                  "deltaarray: this field has walls (raised(), wallOffset()), so it needs "
                  "inner(): a wall field needs inner(), the field without its walls, a "
                  "VelocityField (see deltaarray/field/field_traits.hpp and docs/extending.md)");
  }
}

/// True when field @p T provides the optional batched `velocities(first, world_p, out)`.
template <typename T>
struct has_batch_velocities : std::bool_constant<detail::has_field_velocities<T>::value> {};

/// has_batch_velocities<T>::value.
template <typename T>
inline constexpr bool has_batch_velocities_v = has_batch_velocities<T>::value;

/// Checks the arguments of a batched velocities() call: @p out as many rows as @p world_p
/// (both n x 2), and rows first .. first + n - 1 inside an array of @p size deltas (size < 0:
/// no upper bound known). @throws invalid_argument naming @p where otherwise.
inline void checkVelocityBlock(int first, Eigen::Index rows, Eigen::Index outRows, int size,
                               const char* where) {
  DELTAARRAY_CHECK(outRows == rows, where << ": expected out with as many rows as world_p (" << rows
                                          << "), got " << outRows);
  DELTAARRAY_CHECK(first >= 0 && (size < 0 || first + rows <= size),
                   where << ": expected deltas in [0, " << size << "), got rows " << first << " .. "
                         << first + rows - 1);
}

/// The velocities of @p field at deltas first .. first + n - 1, centred at the rows of
/// @p world_p (n x 2, world x, y, m), into @p out (n x 2, m/s): the field's batched
/// velocities() when it has one, velocity() row by row otherwise. Allocation-free.
/// @throws invalid_argument for blocks of different sizes or a negative @p first.
template <typename F>
void fieldVelocities(const F& field, int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                     Eigen::Ref<Eigen::ArrayX2d> out) {
  if constexpr (has_batch_velocities_v<F>) {
    field.velocities(first, world_p, out);
  } else {
    checkVelocityBlock(first, world_p.rows(), out.rows(), -1, "fieldVelocities");
    for (Eigen::Index k = 0; k < world_p.rows(); ++k) {
      const Vec2 v =
          field.velocity(first + static_cast<int>(k), Vec2(world_p(k, 0), world_p(k, 1)));
      out(k, 0) = v.x();
      out(k, 1) = v.y();
    }
  }
}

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
/// C++20 concept form of is_wall_field_v.
template <typename T>
concept WallField = is_wall_field_v<T>;
}  // namespace concepts
#endif

}  // namespace deltaarray
