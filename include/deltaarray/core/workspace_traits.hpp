#pragma once
/// @file
/// The Workspace interface, in core/ so that both control/ (which clamps to a workspace) and
/// kinematics/ (whose RobotWorkspace is one) include the one contract:
/// @code
/// double maxStroke(int i, const Vec2& u) const;  // largest |s| with rest + s u reachable, m
/// bool clamp(int i, Vec3& p) const;              // p: fingertip offset from delta i's rest;
///                                                // true when it had to move
/// @endcode

#include <type_traits>
#include <utility>

#include "deltaarray/core/types.hpp"

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct is_workspace_impl : std::false_type {};
template <typename T>
struct is_workspace_impl<
    T, std::void_t<decltype(double(std::declval<const T&>().maxStroke(0, Vec2()))),
                   decltype(bool(std::declval<const T&>().clamp(0, std::declval<Vec3&>())))>>
    : std::true_type {};
}  // namespace detail

/// True when @p T provides the Workspace API (CellPrismWorkspace in control/, RobotWorkspace
/// in kinematics/).
template <typename T>
inline constexpr bool is_workspace_v = detail::is_workspace_impl<T>::value;

}  // namespace deltaarray
