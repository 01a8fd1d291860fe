#pragma once
/// @file
/// The contact law of the Simbody engine's own force elements, without Simbody types: the
/// Hunt-Crossley normal force and the regularized friction of deltaarray::ContactModel, shared
/// by the fingertip contact (simbody/contact_force.hpp) and the part-to-part contact
/// (simbody/part_contact.hpp), so that both follow one law written once.

#include <algorithm>
#include <cmath>

#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/world.hpp"

namespace deltaarray::simbody {

/// The elastic part of the Hunt-Crossley force, k x^{3/2} (N), at penetration @p x >= 0 (m).
inline double hertzForce(const ContactModel& model, double x) {
  return model.stiffness * x * std::sqrt(x);
}

/// The Hunt-Crossley normal force f_n = k x^{3/2} (1 + 3/2 c xdot), clamped at >= 0 (N), from
/// its elastic part @p elastic (hertzForce(), N) and the penetration rate @p xdot (m/s, > 0
/// while the penetration grows); finite inputs.
inline double huntCrossleyForce(const ContactModel& model, double elastic, double xdot) {
  return std::max(0.0, elastic * (1.0 + 1.5 * model.dissipation * xdot));
}

/// Adds to @p force (N) the friction on a body whose contact point slips at @p slipVelocity
/// (m/s, tangential, relative to the other body) under the normal force @p normalForce (N):
/// magnitude mu(s) f_n, s = |v_t| / v_tr, against the slip, with
///   mu(s) = mu_s s (2 - s)                              for s < 1,
///   mu(s) = mu_d + (mu_s - mu_d) / (1 + (s - 1)^2)      for s >= 1
/// (FingertipContactForce's class comment says why this shape). Nothing without a normal
/// force, friction or slip.
inline void addFriction(const ContactModel& model, double normalForce, const Vec3& slipVelocity,
                        Vec3& force) {
  const double mus = model.staticFriction, mud = model.dynamicFriction;
  const double vtr = model.transitionVelocity;
  const double slip = slipVelocity.norm();
  if (!(normalForce > 0.0 && mus > 0.0 && slip > 0.0)) return;
  const double s = slip / vtr;
  // Written without dividing by |v_t| below v_tr. With mu_s = mu_d the tail adds an exact 0:
  // Coulomb's force, bit for bit.
  const double mu = s < 1.0 ? mus : mud + (mus - mud) / (1.0 + (s - 1.0) * (s - 1.0));
  force -= s < 1.0 ? (mu * normalForce * (2.0 - s) / vtr) * slipVelocity
                   : (mu * normalForce / slip) * slipVelocity;
}

}  // namespace deltaarray::simbody
