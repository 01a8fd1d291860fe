#pragma once
/// @file
/// The DeltaRobot interface: what a robot type must provide to be used by ArrayKinematics,
/// RobotWorkspace and the workspace functions, checked at compile time.
///
/// @code
/// static constexpr const char* kName;                 // used in messages
/// Reach inverse(const Vec3& p, Vec3& q) const;       // p (m, robot frame) -> joints
/// Reach forward(const Vec3& q, Vec3& p) const;       // joints -> p
/// Reach jacobian(const Vec3& q, Mat3& J) const;      // J = dp/dq
/// Reach inverseJacobian(const Vec3& p, Mat3& Ji) const;  // Ji = dq/dp
/// bool withinLimits(const Vec3& q) const;
/// Vec3 lowerLimits() const; Vec3 upperLimits() const;  // per-joint limits
/// const Vec3& homeJoints() const;                    // a reachable pose on the axis
/// const Vec3& homePosition() const;
/// double reachRadius() const;                        // ball around homePosition() holding
///                                                    // every reachable point, m
/// @endcode
///
/// Outputs are written only when the returned Reach is kOk, and all queries must be
/// allocation-free. Models: RotaryDelta, LinearDelta.

#include <type_traits>
#include <utility>

#include "deltaarray/core/types.hpp"
#include "deltaarray/kinematics/reach.hpp"

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct has_robot_name : std::false_type {};
template <typename T>
struct has_robot_name<T, std::enable_if_t<std::is_convertible_v<decltype(T::kName), const char*>>>
    : std::true_type {};

template <typename T, typename = void>
struct has_robot_kinematics : std::false_type {};
template <typename T>
struct has_robot_kinematics<
    T, std::enable_if_t<std::is_same_v<decltype(std::declval<const T&>().inverse(
                                           std::declval<const Vec3&>(), std::declval<Vec3&>())),
                                       Reach> &&
                        std::is_same_v<decltype(std::declval<const T&>().forward(
                                           std::declval<const Vec3&>(), std::declval<Vec3&>())),
                                       Reach> &&
                        std::is_same_v<decltype(std::declval<const T&>().jacobian(
                                           std::declval<const Vec3&>(), std::declval<Mat3&>())),
                                       Reach> &&
                        std::is_same_v<decltype(std::declval<const T&>().inverseJacobian(
                                           std::declval<const Vec3&>(), std::declval<Mat3&>())),
                                       Reach>>> : std::true_type {};

template <typename T, typename = void>
struct has_robot_limits : std::false_type {};
template <typename T>
struct has_robot_limits<
    T,
    std::enable_if_t<
        std::is_convertible_v<
            decltype(std::declval<const T&>().withinLimits(std::declval<const Vec3&>())), bool> &&
        std::is_convertible_v<decltype(std::declval<const T&>().lowerLimits()), Vec3> &&
        std::is_convertible_v<decltype(std::declval<const T&>().upperLimits()), Vec3> &&
        std::is_convertible_v<decltype(std::declval<const T&>().homeJoints()), Vec3> &&
        std::is_convertible_v<decltype(std::declval<const T&>().homePosition()), Vec3> &&
        std::is_convertible_v<decltype(std::declval<const T&>().reachRadius()), double>>>
    : std::true_type {};
}  // namespace detail

/// True when @p T provides the DeltaRobot API (see this file's documentation).
template <typename T>
struct is_delta_robot : std::bool_constant<detail::has_robot_name<T>::value &&
                                           detail::has_robot_kinematics<T>::value &&
                                           detail::has_robot_limits<T>::value> {};

/// is_delta_robot<T>::value.
template <typename T>
inline constexpr bool is_delta_robot_v = is_delta_robot<T>::value;

/// Fails compilation with a message naming what is missing when @p T is not a DeltaRobot.
template <typename T>
constexpr void assertDeltaRobot() {
  static_assert(detail::has_robot_name<T>::value,
                "deltaarray: this type is not a DeltaRobot: it needs `static constexpr const "
                "char* kName` (see deltaarray/kinematics/delta_robot_traits.hpp)");
  static_assert(detail::has_robot_kinematics<T>::value,
                "deltaarray: this type is not a DeltaRobot: it needs `Reach inverse(const Vec3& "
                "p, Vec3& q) const`, `Reach forward(const Vec3& q, Vec3& p) const` and `Reach "
                "jacobian(const Vec3& q, Mat3& J) const` and `Reach inverseJacobian(const Vec3& p, "
                "Mat3& Ji) const` (see "
                "deltaarray/kinematics/delta_robot_traits.hpp)");
  static_assert(detail::has_robot_limits<T>::value,
                "deltaarray: this type is not a DeltaRobot: it needs `bool withinLimits(const "
                "Vec3&) const`, `lowerLimits()`, `upperLimits()`, `homeJoints()`, `homePosition()` "
                "and `double reachRadius() "
                "const` (see deltaarray/kinematics/delta_robot_traits.hpp)");
}

#ifdef __cpp_concepts
namespace concepts {
/// C++20 concept form of is_delta_robot_v.
template <typename T>
concept DeltaRobot = is_delta_robot_v<T>;
}  // namespace concepts
#endif

}  // namespace deltaarray
