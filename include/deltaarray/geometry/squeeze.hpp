#pragma once
/// @file
/// What a part does on the fields of sensorless orienting (field/squeeze.hpp), predicted from
/// its outline alone (issue 30): its rest orientations under a squeeze and which are stable,
/// the squeeze function, the shortest sequence of squeezes that leaves one orientation up to
/// symmetry, and its rest pose on the universal feeder field.
///
/// **The model** (Böhringer, Donald and MacDonald, "Programmable vector fields for
/// distributed manipulation, with applications to MEMS actuator arrays and vibratory parts
/// feeders", IJRR 18(2), 1999): the field pushes each element dA of the part with a force
/// proportional to the field's velocity there, the part moves quasi-statically (its velocity
/// proportional to the net force, its turn rate to the net torque). Under the ideal squeeze
/// field (unit push towards the line, along its normal) the net force along the normal is
/// (area below the line - area above it), so the part comes to rest straddling the line with
/// the line bisecting its area (translational equilibrium; along the line there is no force).
/// There, each half is pushed by a force proportional to its area A / 2, perpendicular to the
/// line, at its centroid: in the line's frame (x along the line, y along its normal) the
/// torque of the unit field is
///   tau = -(A / 2) (c_above.x - c_below.x),
/// about any point (the net force is zero). tau vanishes where the half-centroids lie on one
/// normal of the line: the rest orientations. The field has the potential |y - y0| per unit
/// area, so tau = -dU/dalpha with U(alpha) = min over y0 of the integral of |y - y0| dA (the
/// part's mean absolute spread across the line): the stable rest orientations are U's minima,
/// where tau falls through zero (d tau / d alpha < 0), the unstable its maxima.
///
/// **Headings.** alpha is the part's heading relative to the line: the part's heading (body
/// x axis, PlanarShape) minus the line's direction angle. tau(alpha) has period pi (a turn
/// by pi swaps the halves), and 2 pi / n for a part of n-fold symmetry; the squeeze function
/// s(alpha), the heading alpha comes to rest at, has the same period T, so a squeeze can tell
/// orientations apart only modulo T (SqueezeFunction::period: pi / k for the largest k the
/// rest orientations repeat with).
///
/// **The array.** discreteSqueezeFunction() samples the field only at the deltas under the
/// part (SqueezeLattice gives that model): offset-averaged it is the continuum again; with the
/// lattice fixed to the line and the part at the discrete force balance it departs from it
/// (docs/results.md, "Orienting without a camera", compares both with the measured rests).
///
/// Depends on core and the geometry module only; the fields themselves are in field/.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/polygon.hpp"
#include "deltaarray/geometry/shape.hpp"

namespace deltaarray {

/// A part at rest across a squeeze line, at one heading: the line's frame, origin at the part's
/// centroid, x along the line, y along its normal.
struct SqueezeBalance {
  double heading = 0.0;  ///< alpha, the part's heading relative to the line, rad
  /// y0: where the bisecting line lies from the centroid along the normal, m (the part rests
  /// with its centroid at -y0 from the squeeze line).
  double offset = 0.0;
  Vec2 centroidAbove = Vec2::Zero();  ///< the centroid of the half above the line (y > y0), m
  Vec2 centroidBelow = Vec2::Zero();  ///< the centroid of the half below it, m
  /// The torque of the unit squeeze field, -(A / 2) (c_above.x - c_below.x), m^3 (times the
  /// force per unit area per unit field speed, and the speed, for a torque); > 0 turns the
  /// part counter-clockwise, towards larger alpha.
  double torque = 0.0;
};

/// The squeeze function of a part: its rest orientations relative to a squeeze line and where
/// each heading comes to rest (Böhringer et al. 1999; the step function Goldberg's planner
/// works on, planSqueezes()). Build with squeezeFunction().
///
/// Over one period T the unstable rest headings u_0 < ... < u_{m-1} (in [0, T)) and the
/// stable ones interleave, u_k < stable_k < u_{k+1} (stable lifted above u_0; u_m = u_0 + T):
/// a heading in (u_k, u_{k+1}) turns to stable_k, and s(alpha + T) = s(alpha) + T.
struct SqueezeFunction {
  double period = kPi;           ///< T, rad (pi / k)
  std::vector<double> unstable;  ///< u_k, rad, sorted, in [0, T)
  std::vector<double> stable;    ///< stable_k, rad, sorted, in (u_0, u_0 + T)

  /// The number of stable rest headings per period.
  int steps() const { return static_cast<int>(stable.size()); }

  /// s(@p alpha): the heading (rad, relative to the line) a part squeezed from heading
  /// @p alpha comes to rest at, in alpha's own turn (|s(alpha) - alpha| < T); an unstable rest
  /// heading stays. @pre a function squeezeFunction() built (at least one step) and a finite
  /// alpha (neither checked: applySqueezes() checks both).
  double rest(double alpha) const {
    const double u0 = unstable.front();
    double turns = std::floor((alpha - u0) / period);
    double r = alpha - turns * period;  // in [u0, u0 + T), but for rounding
    if (r < u0) {
      turns -= 1.0;
      r += period;
    }
    const auto above = std::upper_bound(unstable.begin(), unstable.end(), r);
    const std::size_t k = static_cast<std::size_t>(above - unstable.begin()) - 1;
    if (r == unstable[k]) return alpha;
    return stable[k] + turns * period;
  }
};

/// A squeeze plan: the line angles of the squeezes, in order, and the heading they leave.
struct SqueezePlan {
  /// The squeeze lines' direction angles, rad, from world +x, in [0, pi) (a line has no
  /// direction); the first is 0: the plan works from any start heading, so its first line can
  /// be chosen, and the rest are relative to it.
  std::vector<double> angles;
  /// The part's heading after the plan, rad (body x from world +x), in [0, period): the same
  /// for every start heading but the measure-zero set on unstable rest headings.
  double finalHeading = 0.0;
  /// The squeeze function's period T, rad: the final heading is unique modulo T (a squeeze
  /// cannot tell headings T apart; T may be less than the part's own symmetry angle).
  double period = kPi;
  /// The smallest margin, rad, by which a stage's set of possible headings lies inside the
  /// next stage's interval of headings that share one image (Goldberg's intervals): how far a
  /// heading may stray between squeezes with the plan still working (period / 2 for a plan of
  /// one squeeze, which works from any start).
  double margin = 0.0;
};

/// The universal feeder's predicted rest pose (universalRestPose()).
struct UniversalRestPose {
  /// The part's areal Fermat-Weber point, body frame, m (areaFermatWeberPoint()).
  Vec2 fermatWeber = Vec2::Zero();
  /// The rest pose of the body origin (the centroid), world: the Fermat-Weber point on the
  /// field's centre, the vector from it to the centroid along the uniform field.
  Pose2 pose;
  /// |centroid - Fermat-Weber point|, m: the lever the uniform field turns the part by.
  double lever = 0.0;
};

namespace detail {

/// Area and first moment (integral of p dA) of the part of @p polygon with y >= @p y0:
/// Sutherland-Hodgman against the half-plane, the clipped outline's shoelace sums taken as
/// its vertices come (no storage). A concave polygon's clip is one outline with bridges along
/// y = y0 traversed both ways, whose terms cancel, so the moments are exact.
inline void momentsAbove(const Polygon2& polygon, double y0, double& area, Vec2& first) {
  double twice = 0.0;
  Vec2 m = Vec2::Zero();
  Vec2 start = Vec2::Zero(), previous = Vec2::Zero();
  bool any = false;
  auto emit = [&](const Vec2& q) {
    if (any) {
      const double c = previous.x() * q.y() - q.x() * previous.y();
      twice += c;
      m += (previous + q) * c;
    } else {
      start = q;
      any = true;
    }
    previous = q;
  };
  const Eigen::Index n = polygon.cols();
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const Vec2 a = polygon.col(j), b = polygon.col(k);
    const bool aIn = a.y() >= y0, bIn = b.y() >= y0;
    if (aIn != bIn) {
      const double t = (y0 - a.y()) / (b.y() - a.y());
      emit(Vec2(a.x() + t * (b.x() - a.x()), y0));
    }
    if (bIn) emit(b);
  }
  if (any) {
    const double c = previous.x() * start.y() - start.x() * previous.y();
    twice += c;
    m += (previous + start) * c;
  }
  area = 0.5 * twice;
  first = m / 6.0;
}

/// Sorts @p f's unstable rest headings into [0, T) and lifts the stable ones into
/// (u_0, u_0 + T), the order SqueezeFunction::rest() reads them in.
inline void arrangeSqueezeFunction(SqueezeFunction& f) {
  for (double& u : f.unstable)
    u = u - f.period * std::floor(u / f.period);
  std::sort(f.unstable.begin(), f.unstable.end());
  const double u0 = f.unstable.front();
  for (double& s : f.stable) {
    s = s - f.period * std::floor((s - u0) / f.period);
  }
  std::sort(f.stable.begin(), f.stable.end());
}

/// Whether the angles @p a (rad, each in [0, pi)) map onto themselves under a turn of
/// @p shift, modulo pi, within @p tolerance rad.
inline bool repeatsAfter(const std::vector<double>& a, double shift, double tolerance) {
  for (const double x : a) {
    bool found = false;
    for (const double y : a)
      found = found || std::abs(wrapAngle(x + shift - y, kPi)) <= tolerance;
    if (!found) return false;
  }
  return true;
}

/// The rest headings of a torque curve @p torque (rad -> m^3) of period @p range (rad): it is
/// sampled at @p samples headings over [0, range), each sign change refined by bisection to
/// 1e-12 rad, a fall through zero a stable rest heading (into @p f.stable), a rise an
/// unstable one (@p f.unstable), reduced modulo range. |tau| <= @p zero counts as zero: a run
/// of such samples between two of opposite signs is one rest heading; a zero touched without
/// a sign change is not reported. @throws invalid_argument naming @p where when the torque
/// vanishes at every sample or never changes sign (squeezeFunction()'s messages).
template <typename Torque>
void findRestHeadings(Torque&& torque, double range, int samples, double zero, const char* where,
                      SqueezeFunction& f) {
  const double step = range / samples;
  std::vector<double> tau(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i)
    tau[static_cast<std::size_t>(i)] = torque(i * step);
  auto sign = [&](double t) { return t > zero ? 1 : t < -zero ? -1 : 0; };
  std::vector<int> nonzero;
  for (int i = 0; i < samples; ++i)
    if (sign(tau[static_cast<std::size_t>(i)]) != 0) nonzero.push_back(i);
  DELTAARRAY_CHECK(!nonzero.empty(),
                   where << ": the squeeze function is undefined: the torque vanishes at every "
                            "heading (below "
                         << zero << " m^3), as for a part of continuous symmetry");
  for (std::size_t q = 0; q < nonzero.size(); ++q) {
    const int i = nonzero[q];
    const bool wraps = q + 1 == nonzero.size();
    const int j = wraps ? nonzero.front() : nonzero[q + 1];
    const int si = sign(tau[static_cast<std::size_t>(i)]);
    if (si == sign(tau[static_cast<std::size_t>(j)])) continue;
    double lo = i * step, hi = j * step + (wraps ? range : 0.0);
    while (hi - lo > 1e-12) {
      const double mid = 0.5 * (lo + hi);
      const double t = torque(mid);
      if ((t > 0.0) == (si > 0))
        lo = mid;
      else
        hi = mid;
    }
    const double at = std::fmod(0.5 * (lo + hi), range);
    (si > 0 ? f.stable : f.unstable).push_back(at);
  }
  // tau changes sign an even number of times around the circle, alternating; none (a torque
  // of one sign but for rounding, or nonzero at a single sample) leaves nothing to rest at.
  DELTAARRAY_CHECK(!f.stable.empty() && f.stable.size() == f.unstable.size(),
                   where << ": the squeeze function is undefined: the torque does not change sign "
                            "over the headings (its largest magnitude is near the zero threshold "
                         << zero << " m^3)");
}

}  // namespace detail

/// The balance of @p shape across a squeeze line at heading @p alpha (rad, relative to the
/// line): where the line bisects its area, the halves' centroids and the unit field's torque
/// (SqueezeBalance; this file's comment gives the model). The bisecting offset is found by
/// bisection to the rounding of the vertices (64 halvings of the part's height); the halves'
/// moments are exact (detail::momentsAbove). O(64 x vertices); allocates the turned outline.
/// @throws invalid_argument naming squeezeBalance for a circle (any line through its centre
///   bisects it, every heading is at rest: squeezeFunction()) or a non-finite alpha.
inline SqueezeBalance squeezeBalance(const PlanarShape& shape, double alpha) {
  DELTAARRAY_CHECK(!shape.isCircle(),
                   "squeezeBalance: expected a polygon, got a circle (continuous symmetry: every "
                   "heading is at rest on a squeeze field, there is no torque to compute)");
  checkFinite(alpha, "squeezeBalance", "heading alpha (rad)");
  const Polygon2 turned = Eigen::Rotation2Dd(alpha).toRotationMatrix() * shape.vertices();
  const double half = 0.5 * shape.area();
  double lo = turned.row(1).minCoeff(), hi = turned.row(1).maxCoeff();
  double area = 0.0;
  Vec2 first = Vec2::Zero();
  for (int i = 0; i < 64 && hi - lo > 0.0; ++i) {
    const double mid = 0.5 * (lo + hi);
    detail::momentsAbove(turned, mid, area, first);
    (area > half ? lo : hi) = mid;
  }
  SqueezeBalance b;
  b.heading = alpha;
  b.offset = 0.5 * (lo + hi);
  detail::momentsAbove(turned, b.offset, area, first);
  const double below = shape.area() - area;
  // The whole part's first moment is zero (its centroid is the body origin).
  b.centroidAbove = first / area;
  b.centroidBelow = -first / below;
  // Each half's force (its area) at its own centroid; the exact halves differ from A / 2 by
  // the bisection's rounding only.
  b.torque = -(area * b.centroidAbove.x() - below * b.centroidBelow.x());
  return b;
}

/// squeezeBalance(@p shape, @p alpha).torque: the unit squeeze field's torque at heading
/// @p alpha, m^3. @throws invalid_argument as squeezeBalance().
inline double squeezeTorque(const PlanarShape& shape, double alpha) {
  return squeezeBalance(shape, alpha).torque;
}

/// The squeeze function of @p shape (SqueezeFunction): tau(alpha) is sampled at @p samples
/// headings over [0, pi), each sign change refined by bisection to 1e-12 rad, a fall through
/// zero a stable rest heading, a rise an unstable one; then the period T = pi / k for the
/// largest k the rest headings repeat with (within 1e-7 rad), and the headings reduced to one
/// period. |tau| below 1e-12 A R (R the bounding radius) counts as zero: a run of such samples
/// between two of opposite signs is one rest heading; a zero that tau touches without changing
/// sign (a flow that stops from one side only) is not reported.
///
/// Rest headings closer than pi / samples apart can be missed in pairs (the default, 720,
/// resolves 0.25 deg; the benchmark shapes' are tens of degrees apart).
/// @throws invalid_argument naming squeezeFunction for a circle or any part whose torque
///   vanishes at every sampled heading or never changes sign (continuous symmetry: the squeeze
///   function is undefined, every heading is at rest), or fewer than 8 samples.
inline SqueezeFunction squeezeFunction(const PlanarShape& shape, int samples = 720) {
  const char* where = "squeezeFunction";
  DELTAARRAY_CHECK(!shape.isCircle(),
                   where << ": the squeeze function of a circle (a disc) is undefined: it has "
                            "continuous symmetry, every heading is at rest on a squeeze field, "
                            "so there is nothing to plan");
  DELTAARRAY_CHECK(samples >= 8, where << ": expected at least 8 samples, got " << samples);
  const double zero = 1e-12 * shape.area() * shape.boundingRadius();
  SqueezeFunction f;
  detail::findRestHeadings([&](double a) { return squeezeTorque(shape, a); }, kPi, samples, zero,
                           where, f);
  const int m = static_cast<int>(f.stable.size());
  for (int k = m; k >= 1; --k) {
    if (m % k != 0) continue;
    if (detail::repeatsAfter(f.stable, kPi / k, 1e-7) &&
        detail::repeatsAfter(f.unstable, kPi / k, 1e-7)) {
      f.period = kPi / k;
      break;
    }
  }
  // One period's worth: keep the headings in [0, T) (the rest repeat).
  auto keep = [&](std::vector<double>& a) {
    std::vector<double> out;
    for (const double x : a) {
      const double r = x - f.period * std::floor(x / f.period);
      bool seen = false;
      for (const double y : out)
        seen = seen || std::abs(wrapAngle(r - y, f.period)) <= 1e-7;
      if (!seen) out.push_back(r);
    }
    a = out;
  };
  keep(f.stable);
  keep(f.unstable);
  detail::arrangeSqueezeFunction(f);
  return f;
}

/// The heading (rad, world) a part at heading @p heading ends at after squeezes about lines at
/// @p angles (rad, world, in order), by the squeeze function @p f: each squeeze takes heading
/// theta to phi + s(theta - phi).
/// @throws invalid_argument for a non-finite angle or heading, or a squeeze function without
///   steps or period.
inline double applySqueezes(const SqueezeFunction& f, const std::vector<double>& angles,
                            double heading) {
  DELTAARRAY_CHECK(f.steps() >= 1 && f.unstable.size() == f.stable.size() && f.period > 0.0,
                   "applySqueezes: expected a squeeze function with at least one step and a "
                   "period > 0, got "
                       << f.steps() << " steps, period " << f.period << " rad");
  checkFinite(heading, "applySqueezes", "heading (rad)");
  for (const double phi : angles) {
    checkFinite(phi, "applySqueezes", "squeeze angle (rad)");
    heading = phi + f.rest(heading - phi);
  }
  return heading;
}

/// The shortest sequence of squeezes that leaves @p f's part in one heading modulo the
/// squeeze function's period, from any start heading: Goldberg's algorithm ("Orienting
/// polygonal parts without sensors", Algorithmica 10, 1993), which Böhringer et al.
/// (1999) apply to the squeeze function of a field. On the step function s:
///  1. Theta_1 is the widest interval of headings s maps to one heading (a step): width l_1.
///  2. Theta_{i+1} is the widest interval whose image s(Theta_{i+1}) is narrower than l_i
///     (so a squeeze at the right angle puts the image inside Theta_i); the candidates are
///     the runs of whole steps, (u_j, u_{j+L}), image [stable_j, stable_{j+L-1}].
///  3. Stop when l_k >= T: Theta_k holds every heading. k squeezes; Goldberg proves no
///     shorter sequence exists, since each squeeze can shrink an interval of possible
///     headings only to the image of one of these.
/// The angles follow backwards: the first squeeze at 0, each next one turned so that the
/// previous image lies centred in its interval (the largest margin, SqueezePlan::margin).
/// Ties prefer the narrower image. Intervals are open at the unstable rest headings (a start
/// exactly on one is not covered: it is a measure-zero set, and unstable).
/// @throws invalid_argument naming planSqueezes for a squeeze function without steps, or if
///   an iteration makes no progress (not expected for a well-formed step function).
inline SqueezePlan planSqueezes(const SqueezeFunction& f) {
  const char* where = "planSqueezes";
  const int m = f.steps();
  DELTAARRAY_CHECK(m >= 1 && static_cast<int>(f.unstable.size()) == m,
                   where << ": expected a squeeze function with at least one step, got " << m
                         << " stable and " << f.unstable.size() << " unstable rest headings");
  checkPositive(f.period, where, "squeeze function period (rad)");
  const double T = f.period;
  // Lifted: u(i) and st(i) for any i >= 0.
  auto u = [&](int i) { return f.unstable[static_cast<std::size_t>(i % m)] + (i / m) * T; };
  auto st = [&](int i) { return f.stable[static_cast<std::size_t>(i % m)] + (i / m) * T; };
  struct Interval {
    int first = 0, steps = 1;  // (u(first), u(first + steps))
    double width = 0.0, image = 0.0;
  };
  const double tolerance = 1e-9;  // rad: an image must be this much narrower to fit
  std::vector<Interval> chain;    // Theta_1, Theta_2, ...
  Interval best;
  for (int j = 0; j < m; ++j) {
    const double w = u(j + 1) - u(j);
    if (w > best.width) best = Interval{j, 1, w, 0.0};
  }
  chain.push_back(best);
  while (chain.back().width < T - tolerance) {
    const double fit = chain.back().width - tolerance;
    Interval next;
    for (int j = 0; j < m; ++j)
      for (int L = 1; L <= m; ++L) {
        const double image = st(j + L - 1) - st(j);
        if (image >= fit) break;  // longer runs have wider images
        const double w = u(j + L) - u(j);
        if (w > next.width + tolerance || (w > next.width - tolerance && image < next.image))
          next = Interval{j, L, w, image};
      }
    DELTAARRAY_CHECK(next.width > chain.back().width + tolerance,
                     where << ": no progress after " << chain.size()
                           << " squeezes: the widest interval is " << chain.back().width
                           << " rad of a period of " << T << " rad");
    chain.push_back(next);
  }
  SqueezePlan plan;
  plan.period = T;
  plan.margin = std::numeric_limits<double>::infinity();
  double phi = 0.0;
  for (std::size_t i = chain.size(); i-- > 0;) {
    const Interval& in = chain[i];
    if (i + 1 < chain.size()) {
      // The previous stage left headings phi_prev + [st(a), st(a + L - 1)]: centre them in
      // this stage's interval.
      const Interval& prev = chain[i + 1];
      const double imageMid = 0.5 * (st(prev.first) + st(prev.first + prev.steps - 1));
      const double intervalMid = 0.5 * (u(in.first) + u(in.first + in.steps));
      phi = phi + imageMid - intervalMid;
      plan.margin = std::min(plan.margin, 0.5 * (in.width - prev.image));
    }
    plan.angles.push_back(phi);
  }
  const Interval& last = chain.front();
  plan.finalHeading = phi + st(last.first);
  plan.finalHeading -= T * std::floor(plan.finalHeading / T);
  for (double& a : plan.angles)
    a -= kPi * std::floor(a / kPi);
  if (chain.size() == 1) plan.margin = 0.5 * T;  // one squeeze: any start heading works
  return plan;
}

/// planSqueezes(squeezeFunction(@p shape)). @throws invalid_argument as those.
inline SqueezePlan planSqueezes(const PlanarShape& shape) {
  return planSqueezes(squeezeFunction(shape));
}

/// The array a squeeze acts through, for discreteSqueezeFunction(): the part rests on the
/// fingertips of the deltas under it, not on a pressure spread over its area.
///
/// **The discrete model.** The deltas' bases form a lattice {o + i a + j b} (in the squeeze
/// line's frame: x along the line, y along its normal; for a line at angle phi from world x,
/// the world basis turned by -phi). Every lattice point inside the part's outline is a
/// supporting fingertip, pushed by the field there with one equal weight (the first model:
/// every supporting delta alike; a contact-weighted model would weight each by its normal
/// force); those outside push nothing (no edge pushes: docs/design.md measured them minor).
/// The field is the squeeze's, -s(y) along y, s(y) = sign(y) or, with a linear zone of width
/// w, clamp(2 y / w, -1, 1) (SqueezeField). The part's position relative to the lattice is
/// unknown and changes as it moves along the line and rocks across it: by default the
/// part stands where the continuum model puts it (the line bisecting its area:
/// squeezeBalance()) and the lattice's offset o is averaged over one period, o = u a + v b
/// with u, v at the midpoints of an offsets x offsets grid over [0, 1); `balanced` instead
/// fixes the lattice to the line and finds the part's place across it. Torque and force are
/// per unit field speed and scaled by the lattice's cell area |a x b|, so that a dense
/// lattice converges to the continuum (squeezeTorque(), m^3).
struct SqueezeLattice {
  Vec2 a = Vec2(1.0, 0.0);  ///< first basis vector, line frame, m
  Vec2 b = Vec2(0.0, 1.0);  ///< second basis vector, line frame, m
  double linearZone = 0.0;  ///< w, the field's linear band about the line, m (0: sign field)
  int offsets = 8;          ///< lattice offsets per basis direction (offsets^2 in all)
  /// false: the lattice's offset averaged over its whole cell, the part standing where the
  /// line bisects its area (then the mean is the continuum torque up to the offsets'
  /// quadrature error: averaging a lattice sum over a uniform offset is integrating over the
  /// area, whatever the lattice; only the spread says what one position does). true: the
  /// lattice is fixed to the line (as on an array, whose line is fixed to its deltas), its
  /// point @p origin in the line frame, and the part stands where the discrete normal force
  /// falls through zero across the line (the fall nearest the continuum's position: the force
  /// jumps as deltas cross the outline and can fall more than once; at a jump the deltas on
  /// the outline carry the share that balances it), averaged over offsets^2 positions along the
  /// line over one period |a| (requires a along the line, a.y = 0).
  bool balanced = false;
  Vec2 origin = Vec2::Zero();  ///< with balanced: a lattice point in the line frame, m

  /// A hexagonal array of @p spacing (m; HexGrid's rows along world x) under a line at
  /// @p lineAngle rad from world x, with a linear zone @p linearZone m.
  static SqueezeLattice hex(double spacing, double lineAngle = 0.0, double linearZone = 0.0,
                            int offsets = 8) {
    const Mat2 turn = Eigen::Rotation2Dd(-lineAngle).toRotationMatrix();
    SqueezeLattice l;
    l.a = turn * Vec2(spacing, 0.0);
    l.b = turn * Vec2(0.5 * spacing, 0.86602540378443864676 * spacing);
    l.linearZone = linearZone;
    l.offsets = offsets;
    return l;
  }

  /// hex() fixed to a line along the array's rows at @p lineOffset m above a row of deltas
  /// (balanced: the part at the discrete force balance). The 8x8 array's centre line, as
  /// examples/sensorless.cpp squeezes about, lies midway between two rows: lineOffset =
  /// (sqrt(3) / 4) spacing.
  static SqueezeLattice hexRows(double spacing, double lineOffset, double linearZone = 0.0,
                                int offsets = 8) {
    SqueezeLattice l = hex(spacing, 0.0, linearZone, offsets);
    l.balanced = true;
    l.origin = Vec2(0.0, -lineOffset);
    return l;
  }
};

/// The discrete squeeze torque at one heading (discreteSqueezeTorque()): its mean over the
/// lattice offsets and how it spreads.
struct DiscreteSqueezeTorque {
  double mean = 0.0;    ///< mean torque over the offsets, m^3 (> 0 turns the part towards +alpha)
  double spread = 0.0;  ///< their standard deviation, m^3
  double minimum = 0.0, maximum = 0.0;  ///< the extreme offsets' torques, m^3
  /// The share of the offsets whose torque has the mean's sign (0 for a zero mean).
  double agreement = 0.0;
  /// The mean force along the normal, m^2 (the continuum's is 0 at the bisecting offset):
  /// how far the discrete support is from the continuum's translational balance (balanced:
  /// 0, the supports on the outline at the balance's jump sharing what balances it).
  double force = 0.0;
  double supports = 0.0;  ///< the mean number of lattice points under the part
};

namespace detail {

/// Whether @p p lies inside @p polygon (crossing number; boundary points either way).
inline bool insidePolygon(const Polygon2& polygon, const Vec2& p) {
  bool in = false;
  const Eigen::Index n = polygon.cols();
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const double ay = polygon(1, j), by = polygon(1, k);
    if ((ay > p.y()) != (by > p.y())) {
      const double x = polygon(0, j) + (p.y() - ay) / (by - ay) * (polygon(0, k) - polygon(0, j));
      if (p.x() < x) in = !in;
    }
  }
  return in;
}

inline void checkSqueezeLattice(const SqueezeLattice& l, const char* where) {
  checkAllFinite(l.a, where, "lattice basis vector a (m)");
  checkAllFinite(l.b, where, "lattice basis vector b (m)");
  const double cell = std::abs(cross2(l.a, l.b));
  DELTAARRAY_CHECK(
      cell > 1e-12 * l.a.squaredNorm() && cell > 1e-12 * l.b.squaredNorm() && cell > 0.0,
      where << ": expected a lattice basis spanning the plane, got a = (" << l.a.transpose()
            << ") m, b = (" << l.b.transpose() << ") m (cell area " << cell << " m^2)");
  checkNonNegative(l.linearZone, where, "linear zone width (m)");
  checkFinite(l.linearZone, where, "linear zone width (m)");
  DELTAARRAY_CHECK(l.offsets >= 1 && l.offsets <= 1024,
                   where << ": expected 1..1024 lattice offsets per direction, got " << l.offsets);
  if (l.balanced) {
    checkAllFinite(l.origin, where, "lattice origin (m)");
    DELTAARRAY_CHECK(l.a.y() == 0.0, where << ": a balanced lattice needs its basis vector a "
                                              "along the line (a.y = 0), got a = ("
                                           << l.a.transpose() << ") m");
  }
}

/// The discrete torque and normal force (per unit field speed, times the cell area) on the
/// outline @p turned (centroid at the origin, line frame axes) from the lattice points
/// @p origin + i a + j b within @p radius of it, the line at y = @p line; @p count the
/// supporting points.
inline void latticeSum(const Polygon2& turned, double line, double radius, const SqueezeLattice& l,
                       const Vec2& origin, double& tau, double& force, int& count) {
  const double cell = std::abs(cross2(l.a, l.b));
  const double inverseHalfZone = l.linearZone > 0.0 ? 2.0 / l.linearZone : 0.0;
  // The indices of the lattice points nearest the centroid, and a range covering the disc of
  // the bounding radius: |i a + j b| <= reach bounds |i| by reach |b| / cell (and j alike).
  const Mat2 basis = (Mat2() << l.a, l.b).finished();
  const Vec2 centre = basis.inverse() * (-origin);
  const double reach = radius + l.a.norm() + l.b.norm();
  const int ni = static_cast<int>(std::ceil(reach * l.b.norm() / cell));
  const int nj = static_cast<int>(std::ceil(reach * l.a.norm() / cell));
  const int ci = static_cast<int>(std::lround(centre.x())),
            cj = static_cast<int>(std::lround(centre.y()));
  tau = 0.0;
  force = 0.0;
  count = 0;
  for (int i = ci - ni; i <= ci + ni; ++i)
    for (int j = cj - nj; j <= cj + nj; ++j) {
      const Vec2 p = origin + i * l.a + j * l.b;
      if (p.squaredNorm() > radius * radius || !insidePolygon(turned, p)) continue;
      const double d = p.y() - line;
      const double sv = inverseHalfZone > 0.0 ? std::min(std::max(d * inverseHalfZone, -1.0), 1.0)
                                              : (d > 0.0   ? 1.0
                                                 : d < 0.0 ? -1.0
                                                           : 0.0);
      tau += -sv * p.x();
      force += -sv;
      ++count;
    }
  tau *= cell;
  force *= cell;
}

/// discreteSqueezeTorque() without the checks: @p turned the outline at the heading, centroid
/// at the origin, @p offset the line's y there (squeezeBalance().offset).
inline DiscreteSqueezeTorque discreteTorqueAt(const Polygon2& turned, double offset, double radius,
                                              const SqueezeLattice& l) {
  const int n = l.offsets;
  const int positions = n * n;
  DiscreteSqueezeTorque out;
  out.minimum = std::numeric_limits<double>::infinity();
  out.maximum = -out.minimum;
  double sum2 = 0.0;
  std::vector<double> torques(static_cast<std::size_t>(positions));
  for (int k = 0; k < positions; ++k) {
    double tau = 0.0, force = 0.0;
    int count = 0;
    if (!l.balanced) {
      // The lattice's offset from the centroid, (u, v) on the cell's midpoint grid.
      const Vec2 o = ((k / n + 0.5) / n) * l.a + ((k % n + 0.5) / n) * l.b;
      latticeSum(turned, offset, radius, l, o, tau, force, count);
    } else {
      // The part's centroid at (x, y) in the line frame: the lattice seen from it is
      // origin - (x, y), the line at -y. x steps over one period along the line. The force
      // across the line, F(y), is > 0 with the part below the line and < 0 above, but jumps
      // as points cross the outline and need not be monotone: of its falls through zero (the
      // stable balances) the one nearest the continuum's position (-offset) is taken, found
      // by steps of a sixteenth of the row pitch outwards from it, then bisection.
      const double x = (k + 0.5) / positions * l.a.x();
      auto forceAt = [&](double y) {
        latticeSum(turned, -y, radius, l, l.origin - Vec2(x, y), tau, force, count);
        return force;
      };
      const double h = std::abs(cross2(l.a, l.b)) / l.a.norm() / 16.0;
      const int steps = static_cast<int>(std::ceil(2.0 * radius / h));
      double lo = -offset, hi = -offset;
      bool found = false;
      for (int q = 0; q <= 2 * steps && !found; ++q) {
        const int step = q % 2 == 0 ? q / 2 : -(q + 1) / 2;  // 0, -1, 1, -2, 2, ...
        lo = -offset + step * h;
        hi = lo + h;
        found = forceAt(lo) > 0.0 && forceAt(hi) <= 0.0;
      }
      if (!found) {  // no fall within the part's reach (not expected): the continuum's place
        lo = hi = -offset;
      }
      for (int it = 0; it < 60 && hi - lo > 1e-12 * radius; ++it) {
        const double y = 0.5 * (lo + hi);
        (forceAt(y) > 0.0 ? lo : hi) = y;
      }
      // The balance is usually a jump (a delta or a row of them on the outline): that edge
      // carries what balances the force, so the torque is the two sides' mixed in the share
      // that makes the force vanish (rounding alone would otherwise decide the edge).
      const double fLo = forceAt(lo);
      const double tLo = tau;
      const int cLo = count;
      const double fHi = forceAt(hi);
      const double share = fLo > fHi ? fLo / (fLo - fHi) : 0.0;
      tau = tLo + share * (tau - tLo);
      force = fLo + share * (fHi - fLo);
      count = share < 0.5 ? cLo : count;
    }
    torques[static_cast<std::size_t>(k)] = tau;
    out.mean += tau;
    sum2 += tau * tau;
    out.force += force;
    out.supports += count;
    out.minimum = std::min(out.minimum, tau);
    out.maximum = std::max(out.maximum, tau);
  }
  const double samples = static_cast<double>(positions);
  out.mean /= samples;
  out.force /= samples;
  out.supports /= samples;
  out.spread = std::sqrt(std::max(0.0, sum2 / samples - out.mean * out.mean));
  if (out.mean != 0.0) {
    int same = 0;
    for (const double t : torques)
      same += (t > 0.0) == (out.mean > 0.0) && t != 0.0 ? 1 : 0;
    out.agreement = same / samples;
  }
  return out;
}

}  // namespace detail

/// The discrete squeeze torque on @p shape at heading @p alpha (rad, relative to the line) on
/// the array @p lattice (SqueezeLattice gives the model): the sum over the lattice points
/// inside the outline of r x V, r from the centroid, times the cell area, averaged over the
/// lattice's offsets; with its spread over them, the mean normal force and the mean number
/// of supporting points. O(offsets^2 x the points within the bounding radius x vertices);
/// allocates the turned outline and the offsets' torques.
/// @throws invalid_argument naming discreteSqueezeTorque for a circle, a non-finite alpha, or
///   a bad lattice (non-finite or degenerate basis, negative or non-finite linear zone,
///   offsets outside 1..1024).
inline DiscreteSqueezeTorque discreteSqueezeTorque(const PlanarShape& shape, double alpha,
                                                   const SqueezeLattice& lattice) {
  const char* where = "discreteSqueezeTorque";
  DELTAARRAY_CHECK(!shape.isCircle(), where << ": expected a polygon, got a circle (continuous "
                                               "symmetry: its squeeze function is undefined)");
  checkFinite(alpha, where, "heading alpha (rad)");
  detail::checkSqueezeLattice(lattice, where);
  const SqueezeBalance b = squeezeBalance(shape, alpha);
  const Polygon2 turned = Eigen::Rotation2Dd(alpha).toRotationMatrix() * shape.vertices();
  return detail::discreteTorqueAt(turned, b.offset, shape.boundingRadius(), lattice);
}

/// The discrete squeeze function of @p shape on the array @p lattice: the rest headings of
/// discreteSqueezeTorque()'s mean, stable where it falls through zero, found as
/// squeezeFunction() finds the continuum's (@p samples headings over one period, bisection,
/// the zero threshold 1e-12 A R). The period is the one the model keeps whatever the lattice:
/// 2 pi / n for the part's symmetry order n when n is even, pi / n when odd (a turn by 2 pi / n
/// maps the outline onto itself at every lattice offset; a turn by pi reflects part, line,
/// field and lattice through the centroid, which maps the offsets' grid onto itself); it may
/// be longer than the continuum function's if the part's declared order is below its true one.
/// The same function serves every squeeze angle only if the lattice looks the same from each
/// line (it does not in general: a hex lattice repeats every 60 degrees of line angle):
/// build it with the lattice turned for the line it will be used with.
/// @throws invalid_argument naming discreteSqueezeFunction for a circle, fewer than 8
///   samples, a bad lattice (as discreteSqueezeTorque()), or a mean torque that vanishes at
///   every heading or never changes sign (the part too small for the lattice to turn it).
inline SqueezeFunction discreteSqueezeFunction(const PlanarShape& shape,
                                               const SqueezeLattice& lattice, int samples = 180) {
  const char* where = "discreteSqueezeFunction";
  DELTAARRAY_CHECK(!shape.isCircle(),
                   where << ": the squeeze function of a circle (a disc) is undefined: it has "
                            "continuous symmetry, every heading is at rest on a squeeze field");
  DELTAARRAY_CHECK(samples >= 8, where << ": expected at least 8 samples, got " << samples);
  detail::checkSqueezeLattice(lattice, where);
  const int n = shape.symmetryOrder();
  SqueezeFunction f;
  f.period = n % 2 == 0 ? kTwoPi / n : kPi / n;
  const double zero = 1e-12 * shape.area() * shape.boundingRadius();
  const double radius = shape.boundingRadius();
  auto torque = [&](double a) {
    const SqueezeBalance b = squeezeBalance(shape, a);
    const Polygon2 turned = Eigen::Rotation2Dd(a).toRotationMatrix() * shape.vertices();
    return detail::discreteTorqueAt(turned, b.offset, radius, lattice).mean;
  };
  detail::findRestHeadings(torque, f.period, samples, zero, where, f);
  detail::arrangeSqueezeFunction(f);
  return f;
}

namespace detail {

/// The exact integrals over @p polygon of 1 / |p - x| and of (p - x) / |p - x| (the unit
/// vectors from @p x), and of |p - x|, dA: a fan of signed triangles (x, a_k, a_{k+1}), each
/// in polar form about x. For an edge at signed distance h_s from x (h = |h_s|), with s the
/// position along the edge's unit direction e from the foot f of the perpendicular and
/// rho = sqrt(h^2 + s^2), dA = r dr dphi and dphi = h ds / rho^2 give
///   integral of 1/r dA          = h_s [asinh(s / h)],
///   integral of (p - x)/r dA    = h_s / 2 (f [asinh(s / h)] + e [rho]),
///   integral of r dA            = h_s / 6 [s rho + h^2 asinh(s / h)],
/// [.] the difference between the edge's ends. An edge on a line through x adds nothing.
inline void distanceMoments(const Polygon2& polygon, const Vec2& x, double& inverse, Vec2& unit,
                            double& distance) {
  inverse = 0.0;
  unit = Vec2::Zero();
  distance = 0.0;
  const Eigen::Index n = polygon.cols();
  for (Eigen::Index j = n - 1, k = 0; k < n; j = k++) {
    const Vec2 a = polygon.col(j) - x, b = polygon.col(k) - x;
    const double length = (b - a).norm();
    const Vec2 e = (b - a) / length;
    const double hs = a.x() * e.y() - a.y() * e.x();
    const double h = std::abs(hs);
    if (!(h > 1e-15 * length)) continue;
    const double sa = a.dot(e), sb = b.dot(e);
    const double ra = a.norm(), rb = b.norm();
    const double d = std::asinh(sb / h) - std::asinh(sa / h);
    const Vec2 foot = a - sa * e;
    inverse += hs * d;
    unit += 0.5 * hs * (foot * d + e * (rb - ra));
    distance += hs / 6.0 * ((sb * rb - sa * ra) + h * h * d);
  }
}

}  // namespace detail

/// The integral over @p shape of |p - @p x| dA, m^3 (body frame point @p x, m): the potential
/// of the unit radial field centred at x, up to the field's scale. Exact (detail::
/// distanceMoments; a circle in closed form only at its centre, 2 pi R^3 / 3).
/// @throws invalid_argument for a non-finite @p x, or a circle with x off its centre.
inline double areaDistanceIntegral(const PlanarShape& shape, const Vec2& x) {
  checkAllFinite(x, "areaDistanceIntegral", "point x (m)");
  if (shape.isCircle()) {
    DELTAARRAY_CHECK(x.isZero(0.0), "areaDistanceIntegral: for a circle only at its centre, got ("
                                        << x.transpose() << ") m");
    return kTwoPi * std::pow(shape.radius(), 3) / 3.0;
  }
  double inverse = 0.0, distance = 0.0;
  Vec2 unit;
  detail::distanceMoments(shape.vertices(), x, inverse, unit, distance);
  return distance;
}

/// The areal Fermat-Weber point of @p shape, body frame, m: the point w minimising the
/// integral over the part of |p - w| dA (the "median" of its area, unique: the integral is
/// strictly convex in w). From the centroid, Weiszfeld's steps on the exact integrals
/// (detail::distanceMoments), w <- w + integral (p - w)/|p - w| dA / integral 1/|p - w| dA,
/// which never increase the integral but slow down for elongated parts (the step divides by
/// the trace of the Hessian, integral (I - u u^T)/|p - w| dA), then Newton's steps with that
/// Hessian by central differences of the exact gradient, each taken only while it is shorter
/// than ten Weiszfeld steps; until a step is below 1e-12 of the bounding radius. A part of
/// rotational symmetry has it at its centroid (the symmetry maps it onto itself); a circle's
/// is its centre (0).
inline Vec2 areaFermatWeberPoint(const PlanarShape& shape) {
  if (shape.isCircle()) return Vec2::Zero();
  const Polygon2& v = shape.vertices();
  const double scale = shape.boundingRadius();
  auto gradient = [&](const Vec2& x, double& inverse) {  // integral of (p - x)/|p - x| dA
    double distance = 0.0;
    Vec2 unit;
    detail::distanceMoments(v, x, inverse, unit, distance);
    return unit;
  };
  Vec2 w = Vec2::Zero();
  for (int i = 0; i < 200; ++i) {
    double inverse = 0.0;
    const Vec2 g = gradient(w, inverse);
    Vec2 step = g / inverse;  // Weiszfeld
    if (i >= 10) {
      const double h = 1e-6 * scale;
      Mat2 hessian;  // of the integral of |p - x| dA: minus the gradient's derivative
      double unused = 0.0;
      for (int k = 0; k < 2; ++k) {
        const Vec2 e = h * Vec2::Unit(k);
        hessian.col(k) = -(gradient(w + e, unused) - gradient(w - e, unused)) / (2.0 * h);
      }
      const Vec2 newton = hessian.ldlt().solve(g);
      if (newton.allFinite() && newton.norm() <= 10.0 * step.norm()) step = newton;
    }
    w += step;
    if (step.norm() <= 1e-12 * scale) break;
  }
  return w;
}

/// The rest pose of @p shape on the universal feeder field centred at @p center (m, world)
/// with its uniform part along @p uniformDirection (any non-zero vector; UniversalField,
/// field/squeeze.hpp), for a uniform part small against the radial one (Böhringer, Donald,
/// Kavraki and Lamiraux, IEEE TRA 16(2), 2000).
///
/// Derivation. The field -(p - c)/|p - c| + delta e is the gradient of -(|p - c| - delta e.p),
/// so a part at rest minimises U = integral over the part of (|p - c| - delta e . p) dA. With
/// the part at heading theta and the body point b at world R b + t, write t = c - R w + R u
/// (w the areal Fermat-Weber point, u the offset of w from c in the body frame). Rotations
/// keep distances, so the first term is G(u) = integral |x - w + u| dA, minimal at u = 0 and
/// independent of theta; the second is -delta A e . (c + R (g - w) + R u), g the centroid (0
/// in the body frame). Minimising over u moves the part by O(delta) and changes U by
/// O(delta^2); what is left of theta is U = const - delta A e . R (g - w) + O(delta^2),
/// minimal with R (g - w) along +e: the centroid downstream of the Fermat-Weber point, one
/// stable heading (a maximum the other way). Directly: the radial field has no torque about
/// c ((p - c) x (p - c) = 0), so the torque about c is the uniform field's at the centroid,
/// delta A (centroid - c) x e, zero with the centroid on the line through c along e, and
/// restoring on its downstream side. The pose returned is the delta -> 0 limit: the
/// Fermat-Weber point on c, heading atan2(e) - atan2(g - w).
/// @throws invalid_argument naming universalRestPose for a zero or non-finite direction, a
///   centre outside the position range, or a part whose Fermat-Weber point lies within
///   1e-9 of its bounding radius of its centroid (every part of rotational symmetry; a disc):
///   the field then leaves its heading neutral, there is no unique rest pose.
inline UniversalRestPose universalRestPose(const PlanarShape& shape, const Vec2& center,
                                           const Vec2& uniformDirection) {
  const char* where = "universalRestPose";
  checkPositions(center, where, "field centre (m)");
  checkAllFinite(uniformDirection, where, "uniform field direction");
  DELTAARRAY_CHECK(uniformDirection.norm() > 0.0,
                   where << ": expected a non-zero uniform field direction, got ("
                         << uniformDirection.transpose() << ")");
  UniversalRestPose out;
  out.fermatWeber = areaFermatWeberPoint(shape);
  out.lever = out.fermatWeber.norm();
  DELTAARRAY_CHECK(out.lever > 1e-9 * shape.boundingRadius(),
                   where << ": the part's areal Fermat-Weber point lies on its centroid ("
                         << out.lever
                         << " m apart; a part of rotational symmetry or a disc): the universal "
                            "field leaves its heading neutral, there is no unique rest pose");
  const Vec2 lever = -out.fermatWeber;  // g - w, body frame
  const double yaw = wrapAngle(std::atan2(uniformDirection.y(), uniformDirection.x()) -
                               std::atan2(lever.y(), lever.x()));
  const Vec2 origin = center - Eigen::Rotation2Dd(yaw).toRotationMatrix() * out.fermatWeber;
  out.pose = Pose2(origin.x(), origin.y(), yaw);
  return out;
}

}  // namespace deltaarray
