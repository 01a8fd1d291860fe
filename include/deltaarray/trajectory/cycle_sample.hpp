#pragma once
/// @file
/// CycleSample and the CyclicTrajectory interface.

#include <type_traits>
#include <utility>

#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// One point of a fingertip cycle, in the delta's push frame, as a function of the phase
/// psi (rad, period 2 pi).
///
/// The horizontal motion is `stroke * h(psi)` along the push direction u: h is dimensionless
/// in [-1, 1], and the controller chooses the stroke (m) from the field. The vertical motion
/// z(psi) is in metres above the rest height. Derivatives are with respect to psi; multiply
/// by omega = 2 pi / period (and omega^2) for time derivatives.
struct CycleSample {
  double h = 0.0;    ///< horizontal displacement per unit stroke, [-1, 1]
  double dh = 0.0;   ///< dh / dpsi
  double ddh = 0.0;  ///< d^2 h / dpsi^2
  double z = 0.0;    ///< height above rest, m
  double dz = 0.0;   ///< dz / dpsi, m / rad
  double ddz = 0.0;  ///< d^2 z / dpsi^2, m / rad^2
};

/// A fingertip position, velocity and acceleration (m, m/s, m/s^2).
struct TipState {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 a = Vec3::Zero();
};

namespace detail {
template <typename T, typename = void>
struct is_cyclic_trajectory_impl : std::false_type {};
template <typename T>
struct is_cyclic_trajectory_impl<
    T, std::void_t<decltype(CycleSample(std::declval<const T&>().sample(0.0))),
                   decltype(double(std::declval<const T&>().period())),
                   decltype(double(std::declval<const T&>().stroke()))>> : std::true_type {};
}  // namespace detail

/// True when @p T provides the CyclicTrajectory API:
/// @code
/// CycleSample sample(double psi) const;  // shape of the cycle at phase psi
/// double period() const;                 // s, > 0
/// double stroke() const;                 // largest horizontal half-amplitude, m
/// @endcode
template <typename T>
inline constexpr bool is_cyclic_trajectory_v = detail::is_cyclic_trajectory_impl<T>::value;

#ifdef __cpp_concepts
template <typename T>
concept CyclicTrajectory = is_cyclic_trajectory_v<T>;
#endif

/// Full fingertip state of a cyclic trajectory at time @p t (s) for a delta whose phase
/// offset is @p phi (rad), pushing along unit direction @p u with stroke @p stroke (m).
/// Offsets are from the rest point. Used by tests and by anyone who wants one delta's path.
template <typename Trajectory>
TipState tipState(const Trajectory& traj, double t, double phi, const Vec2& u, double stroke) {
  static_assert(is_cyclic_trajectory_v<Trajectory>,
                "deltaarray: not a CyclicTrajectory: it needs sample(psi), period(), stroke() "
                "(see deltaarray/trajectory/cycle_sample.hpp)");
  const double w = kTwoPi / traj.period();
  const CycleSample s = traj.sample(phi + w * t);
  TipState out;
  out.p << stroke * s.h * u, s.z;
  out.v << stroke * s.dh * w * u, s.dz * w;
  out.a << stroke * s.ddh * w * w * u, s.ddz * w * w;
  return out;
}

}  // namespace deltaarray
