#pragma once
/// @file
/// The load shares of an object resting on contacts that only push (planar deflection about
/// its centre of mass): the weights of DeltaAnomalyScore's model (delta_anomaly_score.hpp).

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// The load shares n_i of DeltaAnomalyScore's model (delta_anomaly_score.hpp): the share of an
/// object's weight each contact carries (relative to the mean: sum a_i n_i = sum a_i), for a rigid
/// object whose centre of mass is at @p center (world, m) resting on equally stiff contacts at one
/// height at the rows of @p points (world, m), weighted by @p weights (in contact for that fraction
/// of the time).
///
/// The contacts only push, so the object's deflection is a plane d_i = alpha + beta . r_i,
/// r_i = c_i - center, and contact i carries n_i = max(0, d_i): the plane that balances the
/// weight and the moments about the centre with those loads (sum a_i n_i = sum a_i,
/// sum a_i n_i r_i = 0). A contact with d_i <= 0 is one the object pivots off (share 0). This
/// is the minimum of the convex potential E = sum a_i max(0, d_i)^2 / 2 - alpha sum a_i,
/// found by Newton steps with an exact line search: a step may unload contacts and load
/// again ones unloaded before, so the result is the equilibrium whatever the order (refitting
/// without the negative ones, as before issue 25, could end on a colinear remainder that
/// cannot carry an off-line centre, and then shared equally). When every contact gets a
/// positive share this is the plain planar-deflection fit.
///
/// Where no equilibrium exists, the centre of mass lying outside the convex hull of the
/// contacts (colinear contacts with the centre off their line; one or two contacts elsewhere
/// than under it), the object tips and the model says nothing about the shares: then every
/// contact gets the equal share 1. Colinear contacts with the centre on their line (to
/// rounding) share along the line as above.
///
/// Writes @p shares (one entry per row, 0 where the weight is 0). Allocation-free; not
/// validated (DeltaAnomalyScore::observe validates its input first).
template <typename Points, typename Weights, typename Shares>
void loadShares(const Vec2& center, const Eigen::MatrixBase<Points>& points,
                const Eigen::MatrixBase<Weights>& weights,
                const Eigen::MatrixBase<Shares>& sharesOut) {
  auto& shares = const_cast<Eigen::MatrixBase<Shares>&>(sharesOut);  // Eigen's output idiom
  const Eigen::Index n = weights.size();
  // Lengths in units of the contacts' largest distance from the centre, so that the
  // tolerances below are relative to the weight alone.
  double total = 0.0, reach = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(weights(i) > 0.0)) continue;
    total += weights(i);
    reach = std::max(reach, std::hypot(points(i, 0) - center.x(), points(i, 1) - center.y()));
  }
  const auto equal = [&] {
    for (Eigen::Index i = 0; i < n; ++i)
      shares(i) = weights(i) > 0.0 ? 1.0 : 0.0;
  };
  if (!(reach > 0.0)) return equal();  // no contact, or all at the centre
  const auto q = [&](Eigen::Index i) {
    return Eigen::Vector3d(1.0, (points(i, 0) - center.x()) / reach,
                           (points(i, 1) - center.y()) / reach);
  };
  // The plain fit over every contact as the start (the answer when all its shares are > 0).
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i)
    if (weights(i) > 0.0) H += weights(i) * q(i) * q(i).transpose();
  const Eigen::Vector3d e0(total, 0.0, 0.0);
  Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix3d> cod(H);
  Eigen::Vector3d theta = cod.solve(e0);
  const double tolerance = 1e-12 * total;
  // A cap on the steps: once the loaded set is the equilibrium's, one Newton step lands on
  // it; without an equilibrium the steps never balance (below).
  const Eigen::Index maxSteps = 4 * n + 8;
  bool balanced = false;
  for (Eigen::Index step = 0; step < maxSteps && !balanced; ++step) {
    Eigen::Vector3d g = -e0;
    H.setZero();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!(weights(i) > 0.0)) continue;
      const Eigen::Vector3d qi = q(i);
      const double d = qi.dot(theta);
      if (d <= 0.0) continue;
      g += weights(i) * d * qi;
      H += weights(i) * qi * qi.transpose();
    }
    balanced = g.lpNorm<Eigen::Infinity>() <= tolerance;
    if (balanced) break;
    // Newton's direction on the contacts now loaded, plus, where they do not fix the plane
    // (colinear or fewer than three), steepest descent across: still downhill.
    cod.compute(H);
    const Eigen::Vector3d newton = cod.solve(g);
    const Eigen::Vector3d p = -newton - (g - H * newton);  // H H^+ g: g's part H reaches
    // Exact line search: E'(t) = sum a_i max(0, d_i + t s_i) s_i - p(0) sum a_i is piecewise
    // linear and increasing; walk its breakpoints to its zero.
    double t = 0.0;
    for (;;) {
      double slope = 0.0, derivative = -total * p(0);
      double next = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < n; ++i) {
        if (!(weights(i) > 0.0)) continue;
        const Eigen::Vector3d qi = q(i);
        const double d = qi.dot(theta), s = qi.dot(p);
        const double dt = d + t * s;
        if (dt > 0.0 || (dt == 0.0 && s > 0.0)) {
          derivative += weights(i) * std::max(dt, 0.0) * s;
          slope += weights(i) * s * s;
        }
        if (s != 0.0 && -d / s > t) next = std::min(next, -d / s);
      }
      if (derivative >= 0.0) break;
      if (slope > 0.0 && t - derivative / slope <= next) {
        t -= derivative / slope;
        break;
      }
      if (!(next < std::numeric_limits<double>::infinity()))
        return equal();  // tips: no equilibrium
      t = next;
    }
    theta += t * p;
  }
  // Without an equilibrium E has no minimum: the steps run on (each to the next breakpoint
  // or further) and never balance.
  if (!balanced) return equal();
  for (Eigen::Index i = 0; i < n; ++i)
    shares(i) = weights(i) > 0.0 ? std::max(0.0, q(i).dot(theta)) : 0.0;
}

}  // namespace deltaarray
