#pragma once
/// @file
/// From the world's Hunt-Crossley contact (sim/world.hpp, ContactModel) to the linear
/// spring-damper and viscous friction slope the MuJoCo engine builds its soft contacts from.
/// Pure arithmetic, no MuJoCo: testable on its own and usable by anyone comparing engines.
///
/// The derivation (docs/physics.md, "MuJoCo engine"):
/// - MuJoCo's contacts are linear in the penetration x: at rest each contact carries
///   f = K x. Hunt-Crossley carries f = k x^{3/2}. They agree at one load: the reference load
///   f0 per contact (the object's weight shared by the fingertips under it), whose
///   Hunt-Crossley penetration is x0 = (f0 / k)^{2/3}; K = f0 / x0 = k sqrt(x0) (the secant
///   stiffness) makes a resting object sink exactly as deep as in the Hunt-Crossley world.
/// - Hunt-Crossley's damping grows with the penetration (1.5 c f_e xdot), a linear damper
///   does not, so no damping coefficient matches at every speed. The mapping matches the
///   coefficient of restitution at a reference impact speed (a drop): e_HC is integrated for
///   a mass m / N hitting one contact, and the damping C is the one whose linear contact
///   (force clamped at >= 0, as MuJoCo's) rebounds with the same e.
/// - The world's regularized Coulomb friction has slope d f_t / d v_t = 2 mu f_n / v_tr at
///   zero slip; MuJoCo's soft friction is viscous below the cone with a slope fixed by the
///   normal damping and the impedance ratio, which the engine sets to match this slope at f0.
/// - Above the reference load, optionally (ContactMapping::huntCrossleyAbove; the MuJoCo
///   engine sets it for a world with a fingertip force limit): the elastic force follows
///   Hunt-Crossley itself, f = max(K x, k x^{3/2}). The secant K x meets k x^{3/2} exactly at
///   x0 (K = k sqrt(x0)), so the law is continuous, the linear one up to the resting load and
///   the world's from there up to any force limit: a linear contact matched at f0 carries
///   only (f0 / F)^{1/3} of a limit F at its Hunt-Crossley depth (3.2 N of 20 N, measured).

#include <algorithm>
#include <cmath>

#include "deltaarray/core/error.hpp"
#include "deltaarray/sim/world.hpp"

namespace deltaarray::mujoco {

/// The linear contact that stands in for the world's Hunt-Crossley contact (SI units, per
/// fingertip contact).
struct ContactMapping {
  double referenceLoad = 0.0;         ///< f0, the load the stiffness is matched at, N
  double referencePenetration = 0.0;  ///< x0 = (f0 / k)^{2/3}, Hunt-Crossley's depth at f0, m
  double stiffness = 0.0;             ///< K = f0 / x0, N/m
  double impactSpeed = 0.0;           ///< speed the restitution is matched at, m/s
  double restitution = 0.0;           ///< Hunt-Crossley's (and the linear contact's) e there
  double damping = 0.0;               ///< C, N s/m
  double frictionSlope = 0.0;         ///< 2 mu f0 / v_tr, the friction's slope at zero slip, N s/m
  /// k of the world's Hunt-Crossley law, N/m^{3/2}, when the elastic force follows it above
  /// the reference load (f = max(K x, k x^{3/2})); 0: linear, K x, at every depth.
  double huntCrossleyAbove = 0.0;

  /// Whether the elastic force follows Hunt-Crossley above the reference load.
  bool stiffens() const { return huntCrossleyAbove > 0.0; }
  /// Elastic (rest) force at penetration @p x (m, >= 0), N: K x, or max(K x, k x^{3/2}).
  double elasticForce(double x) const {
    if (stiffens() && x > referencePenetration) return huntCrossleyAbove * x * std::sqrt(x);
    return stiffness * x;
  }
  /// The secant stiffness elasticForce(x) / x at penetration @p x (m, > 0), N/m: K up to x0,
  /// k sqrt(x) above it when the contact stiffens.
  double secantStiffness(double x) const {
    if (stiffens() && x > referencePenetration) return huntCrossleyAbove * std::sqrt(x);
    return stiffness;
  }
  /// Elastic energy stored at penetration @p x (m, >= 0), J: the integral of elasticForce().
  double elasticEnergy(double x) const {
    if (!stiffens() || x <= referencePenetration) return 0.5 * stiffness * x * x;
    const double x0 = referencePenetration;
    return 0.5 * stiffness * x0 * x0 +
           0.4 * huntCrossleyAbove * (x * x * std::sqrt(x) - x0 * x0 * std::sqrt(x0));
  }
  /// The penetration at which the elastic force is @p newtons (inverse of elasticForce()), m.
  /// @throws invalid_argument unless @p newtons is finite and > 0.
  double depthAtForce(double newtons) const {
    checkPositive(newtons, "mujoco::ContactMapping::depthAtForce", "newtons (N)");
    if (stiffens() && newtons > referenceLoad)
      return std::pow(newtons / huntCrossleyAbove, 2.0 / 3.0);
    return newtons / stiffness;
  }
};

namespace detail {

/// Coefficient of restitution of a mass @p mass (kg) hitting, at @p speed (m/s), a contact
/// whose force is @p force(x, xdot) (N, clamped at >= 0 by the caller), with x the
/// penetration (m): integrated with classical Runge-Kutta, without gravity, in steps of
/// @p dt (s), until the mass leaves the contact. Returns v_out / v_in.
template <typename Force>
double restitutionOf(const Force& force, double mass, double speed, double dt) {
  double x = 0.0, v = speed;  // v > 0: penetrating
  auto acc = [&](double xx, double vv) { return -force(xx, vv) / mass; };
  // A contact that holds the mass (no rebound) ends at the cap: e = 0 then.
  for (long k = 0; k < 10000000; ++k) {
    const double a1 = acc(x, v);
    const double a2 = acc(x + 0.5 * dt * v, v + 0.5 * dt * a1);
    const double a3 = acc(x + 0.5 * dt * (v + 0.5 * dt * a1), v + 0.5 * dt * a2);
    const double a4 = acc(x + dt * (v + 0.5 * dt * a2), v + dt * a3);
    x += dt * (v + dt / 6.0 * (a1 + a2 + a3));
    v += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (x <= 0.0 && v < 0.0) return -v / speed;
  }
  return 0.0;
}

}  // namespace detail

/// Coefficient of restitution of the world's Hunt-Crossley contact for a mass @p mass (kg)
/// hitting one contact at @p speed (m/s), without gravity.
/// @throws invalid_argument for an invalid contact or a mass or speed not finite and > 0.
inline double huntCrossleyRestitution(const ContactModel& contact, double mass, double speed) {
  contact.validate();
  checkPositive(mass, "huntCrossleyRestitution", "mass (kg)");
  checkPositive(speed, "huntCrossleyRestitution", "speed (m/s)");
  const double k = contact.stiffness, c = contact.dissipation;
  // Deepest penetration without damping, from the energy 2/5 k x^{5/2} = m v^2 / 2; the
  // contact lasts about 3.2 x_max / v: 4000 steps of it.
  const double xMax = std::pow(1.25 * mass * speed * speed / k, 0.4);
  const double dt = 3.2 * xMax / speed / 4000.0;
  auto force = [&](double x, double xdot) {
    if (x <= 0.0) return 0.0;
    return std::max(0.0, k * x * std::sqrt(x) * (1.0 + 1.5 * c * xdot));
  };
  return detail::restitutionOf(force, mass, speed, dt);
}

/// Coefficient of restitution of a linear contact f = max(0, K x + C xdot) for a mass
/// @p mass (kg): independent of the impact speed.
/// @throws invalid_argument unless stiffness (N/m) and mass are finite and > 0 and damping
///   (N s/m) finite and >= 0.
inline double linearRestitution(double stiffness, double damping, double mass) {
  checkPositive(stiffness, "linearRestitution", "stiffness (N/m)");
  checkNonNegative(damping, "linearRestitution", "damping (N s/m)");
  checkPositive(mass, "linearRestitution", "mass (kg)");
  const double period = kTwoPi * std::sqrt(mass / stiffness);
  auto force = [&](double x, double xdot) {
    if (x <= 0.0) return 0.0;
    return std::max(0.0, stiffness * x + damping * xdot);
  };
  return detail::restitutionOf(force, mass, 1.0, period / 4000.0);
}

/// The linear contact matched to @p contact (see the file's documentation).
/// @param contact the world's contact model.
/// @param referenceLoad f0, the load per contact to match the penetration at, N (e.g. the
///   object's weight m g over the number of fingertips under it).
/// @param contactMass the mass one contact stops in a drop, kg (e.g. m / that number).
/// @param impactSpeed the speed to match the restitution at, m/s.
/// @param huntCrossleyAboveLoad whether the elastic force follows the world's Hunt-Crossley
///   law above @p referenceLoad (ContactMapping::huntCrossleyAbove); the stiffness, damping
///   and friction slope are the same either way.
/// @throws invalid_argument for an invalid contact, or f0, the mass or the speed not finite
///   and > 0.
inline ContactMapping mapContact(const ContactModel& contact, double referenceLoad,
                                 double contactMass, double impactSpeed,
                                 bool huntCrossleyAboveLoad = false) {
  contact.validate();
  checkPositive(referenceLoad, "mujoco::mapContact", "referenceLoad (N)");
  checkPositive(contactMass, "mujoco::mapContact", "contactMass (kg)");
  checkPositive(impactSpeed, "mujoco::mapContact", "impactSpeed (m/s)");
  ContactMapping m;
  m.referenceLoad = referenceLoad;
  m.referencePenetration = std::pow(referenceLoad / contact.stiffness, 2.0 / 3.0);
  m.stiffness = referenceLoad / m.referencePenetration;
  m.impactSpeed = impactSpeed;
  m.restitution = huntCrossleyRestitution(contact, contactMass, impactSpeed);
  // linearRestitution decreases with the damping: bisect between none and 20x critical.
  double lo = 0.0, hi = 40.0 * std::sqrt(m.stiffness * contactMass);
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (linearRestitution(m.stiffness, mid, contactMass) > m.restitution)
      lo = mid;
    else
      hi = mid;
  }
  m.damping = 0.5 * (lo + hi);
  m.frictionSlope = 2.0 * contact.dynamicFriction * referenceLoad / contact.transitionVelocity;
  if (huntCrossleyAboveLoad) m.huntCrossleyAbove = contact.stiffness;
  return m;
}

}  // namespace deltaarray::mujoco
