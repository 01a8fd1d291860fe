#pragma once
/// @file
/// The PhasePartition interface: `static constexpr int kPhases` and
/// `double phaseOffset(int group) const` (rad), checked by is_phase_partition_v.

#include <type_traits>
#include <utility>

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct is_phase_partition_impl : std::false_type {};
template <typename T>
struct is_phase_partition_impl<
    T, std::void_t<decltype(T::kPhases), decltype(std::declval<const T&>().phaseOffset(0))>>
    : std::true_type {};
}  // namespace detail

/// True when @p T provides the PhasePartition API.
template <typename T>
inline constexpr bool is_phase_partition_v = detail::is_phase_partition_impl<T>::value;

#ifdef __cpp_concepts
template <typename T>
concept PhasePartitionType = is_phase_partition_v<T>;
#endif

}  // namespace deltaarray
