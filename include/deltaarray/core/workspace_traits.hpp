#pragma once
/// @file
/// The Workspace interface: where a delta's fingertip may go. In core/ so that both control/
/// (whose CellPrismWorkspace is one, and whose ArrayController clamps to one) and kinematics/
/// (whose RobotWorkspace is one) include the one contract, documented in docs/extending.md
/// ("A workspace"):
/// @code
/// double maxStroke(int i, const Vec2& u) const;  // largest s >= 0 with rest + s u inside,
///                                                // m, for a horizontal unit vector u
/// bool clamp(int i, Vec3& p) const;              // p: fingertip offset from delta i's rest
///                                                // point, m; moved inside; true when moved
/// Vec3 clampVelocity(int i, const Vec3& p, const Vec3& v) const;
///                                                // d/dh clamp(p + h v) at h = 0+, m/s
/// double minReach(int i) const;                  // optional: a horizontal reach in every
///                                                // direction, m (a fast path)
/// int clamp(int first, Eigen::Ref<Eigen::ArrayX3d> p,
///           Eigen::Ref<Eigen::Array<bool, Eigen::Dynamic, 1>> moved) const;
///                                                // optional: clamp() of deltas first + k,
///                                                // row k of p, moved(k) its result; returns
///                                                // how many moved (a vectorised fast path)
/// @endcode
///
/// Contract (checked for every model by tests/core/test_workspace_conformance.cpp):
/// - clamp() leaves a point inside unchanged and returns false, moves a point outside onto the
///   workspace and returns true, and is idempotent: clamping a clamped point changes nothing;
/// - clamp() moves a point outside onto the boundary, not into the interior;
/// - the workspace is star-shaped about the rest point p = 0, which lies in it (possibly on
///   its floor or ceiling); rest + s u is inside for every 0 <= s <= maxStroke(i, u);
/// - clampVelocity(i, p, v) is the one-sided directional derivative of the clamp at @p p along
///   @p v: the velocity of the clamped motion clamp(p(t)) when p(t) passes p with velocity v.
///   It is @p v for a point strictly inside; on the boundary it keeps the motion along the
///   active faces (all of them at once: a wall and a floor at a corner) and removes the part
///   that would leave; for a point outside it is the derivative of the clamp map there. This is
///   what ArrayController reports as the velocity of a clamped setpoint, so each model owns the
///   derivative of its own clamp.

#include <type_traits>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

namespace detail {
template <typename T, typename = void>
struct has_workspace_clamp : std::false_type {};
template <typename T>
struct has_workspace_clamp<
    T, std::void_t<decltype(double(std::declval<const T&>().maxStroke(0, Vec2()))),
                   decltype(bool(std::declval<const T&>().clamp(0, std::declval<Vec3&>())))>>
    : std::true_type {};

template <typename T, typename = void>
struct has_workspace_clamp_velocity : std::false_type {};
template <typename T>
struct has_workspace_clamp_velocity<
    T, std::void_t<decltype(Vec3(std::declval<const T&>().clampVelocity(
           0, std::declval<const Vec3&>(), std::declval<const Vec3&>())))>> : std::true_type {};
}  // namespace detail

/// True when @p T provides the Workspace API (see this file's documentation).
template <typename T>
struct is_workspace : std::bool_constant<detail::has_workspace_clamp<T>::value &&
                                         detail::has_workspace_clamp_velocity<T>::value> {};

/// is_workspace<T>::value.
template <typename T>
inline constexpr bool is_workspace_v = is_workspace<T>::value;

/// True when workspace @p T also provides the optional `double minReach(int i) const`.
template <typename T, typename = void>
struct has_min_reach : std::false_type {};
/// @cond
template <typename T>
struct has_min_reach<T, std::void_t<decltype(double(std::declval<const T&>().minReach(0)))>>
    : std::true_type {};
/// @endcond

/// A block of per-delta flags (one per row of a batched call).
using FlagArray = Eigen::Array<bool, Eigen::Dynamic, 1>;

namespace detail {
template <typename T, typename = void>
struct has_workspace_batch_clamp : std::false_type {};
template <typename T>
struct has_workspace_batch_clamp<T, std::void_t<decltype(int(std::declval<const T&>().clamp(
                                        0, std::declval<Eigen::Ref<Eigen::ArrayX3d>>(),
                                        std::declval<Eigen::Ref<FlagArray>>())))>>
    : std::true_type {};
}  // namespace detail

/// True when workspace @p T also provides the optional batched `clamp(first, p, moved)`.
template <typename T>
struct has_batch_clamp : std::bool_constant<detail::has_workspace_batch_clamp<T>::value> {};

/// has_batch_clamp<T>::value.
template <typename T>
inline constexpr bool has_batch_clamp_v = has_batch_clamp<T>::value;

/// clamp() of deltas first .. first + n - 1 on the rows of @p p (n x 3 offsets from their rest
/// points, m, clamped in place), @p moved(k) whether row k moved; returns how many moved. The
/// workspace's batched clamp when it has one, clamp() row by row otherwise; the same result
/// either way. Allocation-free. @throws invalid_argument for blocks of different sizes or a
/// negative @p first.
template <typename W>
int workspaceClamp(const W& workspace, int first, Eigen::Ref<Eigen::ArrayX3d> p,
                   Eigen::Ref<FlagArray> moved) {
  if constexpr (has_batch_clamp_v<W>) {
    return workspace.clamp(first, p, moved);
  } else {
    DELTAARRAY_CHECK(moved.rows() == p.rows() && first >= 0,
                     "workspaceClamp: expected moved with as many rows as p ("
                         << p.rows() << ") and first >= 0, got " << moved.rows() << " rows, first "
                         << first);
    int count = 0;
    for (Eigen::Index k = 0; k < p.rows(); ++k) {
      Vec3 q(p(k, 0), p(k, 1), p(k, 2));
      moved(k) = workspace.clamp(first + static_cast<int>(k), q);
      if (moved(k)) {
        p.row(k) = q.transpose().array();
        ++count;
      }
    }
    return count;
  }
}

/// has_min_reach<T>::value.
template <typename T>
inline constexpr bool has_min_reach_v = has_min_reach<T>::value;

/// Fails compilation with a message naming what is missing when @p T is not a Workspace.
template <typename T>
constexpr void assertWorkspace() {
  static_assert(detail::has_workspace_clamp<T>::value,
                "deltaarray: this type is not a Workspace: it needs `double maxStroke(int i, "
                "const Vec2& u) const` and `bool clamp(int i, Vec3& p) const` (see "
                "deltaarray/core/workspace_traits.hpp and docs/extending.md)");
  static_assert(detail::has_workspace_clamp_velocity<T>::value,
                "deltaarray: this type is not a Workspace: it needs `Vec3 clampVelocity(int i, "
                "const Vec3& p, const Vec3& v) const`, the derivative of its clamp (see "
                "deltaarray/core/workspace_traits.hpp and docs/extending.md)");
}

#ifdef __cpp_concepts
namespace concepts {
/// C++20 concept form of is_workspace_v.
template <typename T>
concept Workspace = is_workspace_v<T>;
}  // namespace concepts
#endif

}  // namespace deltaarray
