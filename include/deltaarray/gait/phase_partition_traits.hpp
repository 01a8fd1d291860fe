#pragma once
/// @file
/// The PhasePartition interface: which deltas move together in a finger gait, and when. The
/// minimal API, documented in docs/extending.md:
/// @code
/// static constexpr int kPhases;                                   // number of groups, >= 1
/// template <class Grid> int group(const Grid&, int index) const;  // in [0, kPhases)
/// double phaseOffset(int group) const;                            // rad, in [0, 2 pi)
/// @endcode
///
/// Contract (checked for every model by tests/gait/test_phase_partition_conformance.cpp):
/// every delta is in exactly one group, every group is used on a large enough grid, the
/// offsets are distinct and lie in [0, 2 pi), group 0 starts the cycle (offset 0), and the
/// group of a delta does not depend on the grid's spacing. `group` is a member template (it
/// takes any GridTopology), so the trait checks `kPhases` and `phaseOffset` only; a partition
/// without `group` fails where the controller calls it.

#include <type_traits>
#include <utility>

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct has_partition_api : std::false_type {};
template <typename T>
struct has_partition_api<
    T, std::enable_if_t<
           std::is_convertible_v<decltype(T::kPhases), int> &&
           std::is_convertible_v<decltype(std::declval<const T&>().phaseOffset(0)), double>>>
    : std::true_type {};
}  // namespace detail

/// True when @p T provides the PhasePartition API (see this file's documentation).
template <typename T>
struct is_phase_partition : std::bool_constant<detail::has_partition_api<T>::value> {};

/// is_phase_partition<T>::value.
template <typename T>
inline constexpr bool is_phase_partition_v = is_phase_partition<T>::value;

/// Fails compilation with a message naming what is missing when @p T is not a PhasePartition.
template <typename T>
constexpr void assertPhasePartition() {
  static_assert(detail::has_partition_api<T>::value,
                "deltaarray: this type is not a PhasePartition: it needs `static constexpr int "
                "kPhases` and `double phaseOffset(int group) const` (see "
                "deltaarray/gait/phase_partition_traits.hpp and docs/extending.md)");
}

#ifdef __cpp_concepts
namespace concepts {
/// C++20 concept form of is_phase_partition_v.
template <typename T>
concept PhasePartition = is_phase_partition_v<T>;
}  // namespace concepts
#endif

}  // namespace deltaarray
