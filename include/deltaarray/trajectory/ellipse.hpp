#pragma once
/// @file
/// The elliptical fingertip trajectory of the paper (Sec. IV-A).

#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/trajectory/cycle_sample.hpp"
#include "deltaarray/trajectory/cyclic_trajectory_traits.hpp"

namespace deltaarray {

/// Parameters of the ellipse. Defaults fit the hexagonal cell of the 37.5 mm array.
struct EllipseParams {
  double d1 = 0.010;    ///< horizontal half-amplitude (the paper's d1), m
  double d2 = 0.004;    ///< vertical half-amplitude (the paper's d2), m
  double period = 0.5;  ///< cycle period, s (the paper's f is period / 2: psi = phi + t pi / f)
};

/// Elliptical cycle: h(psi) = -cos(psi), z(psi) = d2 sin(psi).
///
/// The paper writes x = d1 cos(theta) cos(phi + t pi / f), y = d1 sin(theta) cos(...),
/// z = d2 sin(...). Taken literally, the fingertip moves towards -theta while it is up
/// (z > 0, where it touches the object), so objects would travel against theta. We flip the
/// horizontal sign so that the upper, contact half of the cycle moves along the push
/// direction: our ellipse in direction theta is the paper's in direction theta + pi.
/// The paper's f is half our period (its phase advances by pi per f seconds).
class Ellipse {
 public:
  /// @throws invalid_argument unless d1 >= 0, d2 >= 0, period > 0, all finite.
  explicit Ellipse(const EllipseParams& p = {}) : p_(p) {
    checkNonNegative(p.d1, "Ellipse", "d1 (horizontal half-amplitude, m)");
    checkNonNegative(p.d2, "Ellipse", "d2 (vertical half-amplitude, m)");
    checkPositive(p.period, "Ellipse", "period (s)");
  }

  const EllipseParams& params() const { return p_; }
  double period() const { return p_.period; }
  /// Largest horizontal half-amplitude, m (d1).
  double stroke() const { return p_.d1; }
  /// Vertical half-amplitude, m (d2).
  double lift() const { return p_.d2; }

  /// Cycle shape at phase @p psi (rad).
  CycleSample sample(double psi) const {
    const double c = std::cos(psi), s = std::sin(psi);
    return {-c, s, c, p_.d2 * s, p_.d2 * c, -p_.d2 * s};
  }

 private:
  EllipseParams p_;
};

static_assert(is_cyclic_trajectory_v<Ellipse>, "deltaarray: Ellipse must be a CyclicTrajectory");

}  // namespace deltaarray
