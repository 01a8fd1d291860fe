#pragma once
/// @file
/// The GridTopology interface: what a grid type must provide, checked at compile time.
///
/// A grid topology is a type describing where the deltas of an array stand. Its size is a
/// compile-time constant; its spacing (centre-to-centre distance of neighbouring deltas) is a
/// runtime value. The minimal API, documented in docs/extending.md ("Adding a topology"):
///
/// @code
/// static constexpr int kRows, kCols, kSize;          // kSize == kRows * kCols
/// static constexpr int kCellVertices;                // vertices of a workspace cell polygon
/// static constexpr int kMaxNeighbours;
/// static constexpr bool supportsPhases(int phases);  // which gait partitions exist
/// int phaseGroup(int row, int col, int phases) const;  // sublattice colour in [0, phases)
/// double spacing() const;
/// Vec2 center(int index) const;                      // world x, y of the delta's base centre
/// @endcode
///
/// Everything else (index <-> row/col, cells, neighbours, containment, lines of cells) comes
/// from deltaarray::GridBase, which a topology derives from (CRTP).

#include <type_traits>
#include <utility>

#include "deltaarray/core/types.hpp"

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct has_grid_constants : std::false_type {};
template <typename T>
struct has_grid_constants<T, std::void_t<decltype(T::kRows), decltype(T::kCols), decltype(T::kSize),
                                         decltype(T::kCellVertices), decltype(T::kMaxNeighbours)>>
    : std::true_type {};

template <typename T, typename = void>
struct has_grid_geometry : std::false_type {};
template <typename T>
struct has_grid_geometry<T, std::void_t<decltype(std::declval<const T&>().spacing()),
                                        decltype(Vec2(std::declval<const T&>().center(0))),
                                        decltype(std::declval<const T&>().phaseGroup(0, 0, 2)),
                                        decltype(bool(T::supportsPhases(2))),
                                        decltype(std::declval<const T&>().cellContaining(Vec2())),
                                        decltype(std::declval<const T&>().neighbours(0)),
                                        decltype(std::declval<const T&>().cellFaceNormals()),
                                        decltype(std::declval<const T&>().cellInradius())>>
    : std::true_type {};
}  // namespace detail

/// True when @p T provides the GridTopology API (see this file's documentation).
template <typename T>
struct is_grid_topology : std::bool_constant<detail::has_grid_constants<T>::value &&
                                             detail::has_grid_geometry<T>::value> {};

/// is_grid_topology<T>::value.
template <typename T>
inline constexpr bool is_grid_topology_v = is_grid_topology<T>::value;

/// Fails compilation with a message naming what is missing when @p T is not a GridTopology.
template <typename T>
constexpr void assertGridTopology() {
  static_assert(detail::has_grid_constants<T>::value,
                "deltaarray: this type is not a GridTopology: it needs static constexpr int "
                "kRows, kCols, kSize, kCellVertices, kMaxNeighbours (see "
                "deltaarray/grid/grid_traits.hpp and docs/extending.md)");
  static_assert(detail::has_grid_geometry<T>::value,
                "deltaarray: this type is not a GridTopology: it needs spacing(), center(i), "
                "phaseGroup(row, col, phases), supportsPhases(phases), and the GridBase API "
                "(derive from deltaarray::GridBase<Derived>; see "
                "deltaarray/grid/grid_traits.hpp and docs/extending.md)");
}

#ifdef __cpp_concepts
namespace concepts {
/// C++20 concept form of is_grid_topology_v.
template <typename T>
concept GridTopology = is_grid_topology_v<T>;
}  // namespace concepts
#endif

}  // namespace deltaarray
