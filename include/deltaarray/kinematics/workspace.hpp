#pragma once
/// @file
/// The reachable workspace of one delta robot: membership, distance to the boundary along a
/// ray, the largest gait ellipse around a rest point, boundary slices for plots, and seeded
/// sampling of reachable points.
///
/// A point is reachable when the robot's inverse() returns Reach::kOk: the legs close, every
/// joint is within its limits, and the pose is in the working assembly mode. Searches along
/// rays assume the reachable set is star-shaped about the ray's origin over the searched
/// range (true around the home region of the default geometries, checked by the tests); the
/// boundary slices scan first and so also find the first exit of a non-star-shaped set.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/kinematics/delta_robot_traits.hpp"
#include "deltaarray/kinematics/reach.hpp"

namespace deltaarray {

/// True when @p robot can put its effector at @p p (m, robot frame).
/// @throws invalid_argument when @p p is not finite.
template <typename Robot>
bool isReachable(const Robot& robot, const Vec3& p) {
  assertDeltaRobot<Robot>();
  Vec3 q;
  return ok(robot.inverse(p, q));
}

/// Options of the ray searches.
struct RaySearchOptions {
  double tolerance = 1e-9;  ///< width of the final bracket, m (> 0)
  int scanSteps = 0;        ///< > 0: first scan the ray in this many equal steps and bisect
                            ///< the first reachable -> unreachable step (robust for sets that
                            ///< are not star-shaped); 0: bisect the whole range directly
};

namespace detail {
// Largest s in [0, range] with origin + s u reachable (origin reachable, u unit): optional scan
// in scanSteps steps for the first exit, then bisection to tol. No input validation.
template <typename Robot>
double rayBisect(const Robot& robot, const Vec3& origin, const Vec3& u, double range, double tol,
                 int scanSteps) {
  double lo = 0.0, hi = range;
  if (scanSteps > 0) {
    const double step = range / scanSteps;
    bool exited = false;
    for (int j = 1; j <= scanSteps && !exited; ++j) {
      const double s = j * step;
      if (isReachable(robot, Vec3(origin + s * u))) {
        lo = s;
      } else {
        hi = s;
        exited = true;
      }
    }
    if (!exited) return range;
  } else if (isReachable(robot, Vec3(origin + hi * u))) {
    return range;
  }
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (isReachable(robot, Vec3(origin + mid * u)) ? lo : hi) = mid;
  }
  return lo;
}
}  // namespace detail

/// Largest distance s in [0, maxDistance] such that origin + s dir is reachable, found by
/// bisection to RaySearchOptions::tolerance and always on the reachable side.
/// @param origin a reachable point, m (robot frame).
/// @param dir direction, normalized here (must be non-zero).
/// @param maxDistance search range, m; <= 0 means 2 reachRadius() (the whole workspace).
/// @throws invalid_argument when @p origin is not finite or not reachable, or @p dir is zero
///   or not finite.
template <typename Robot>
double rayReach(const Robot& robot, const Vec3& origin, const Vec3& dir, double maxDistance = 0.0,
                const RaySearchOptions& options = {}) {
  assertDeltaRobot<Robot>();
  checkAllFinite(origin, "rayReach", "origin (m)");
  checkAllFinite(dir, "rayReach", "direction");
  checkPositive(options.tolerance, "rayReach", "tolerance (m)");
  checkFinite(maxDistance, "rayReach", "maxDistance (m)");
  DELTAARRAY_CHECK(options.scanSteps >= 0,
                   "rayReach: scanSteps must be >= 0, got " << options.scanSteps);
  const double n = dir.norm();
  DELTAARRAY_CHECK(n > 0.0,
                   "rayReach: direction must be non-zero, got (" << dir.transpose() << ")");
  DELTAARRAY_CHECK(isReachable(robot, origin), "rayReach: origin (" << origin.transpose()
                                                                    << ") m is not reachable by "
                                                                    << Robot::kName);
  return detail::rayBisect(robot, origin, Vec3(dir / n),
                           maxDistance > 0.0 ? maxDistance : 2.0 * robot.reachRadius(),
                           options.tolerance, options.scanSteps);
}

/// Half-amplitudes of a gait ellipse (the paper's d1 horizontal, d2 vertical, Sec. IV-A), m.
struct EllipseAmplitudes {
  double d1 = 0.0;  ///< horizontal half-amplitude, m
  double d2 = 0.0;  ///< vertical half-amplitude, m
};

/// Sampling of the ellipse searches.
struct EllipseSearchOptions {
  int directions = 72;      ///< push directions theta checked, equally spaced in [0, 2 pi)
  int phases = 120;         ///< points per ellipse, equally spaced in phase
  double tolerance = 1e-7;  ///< bracket width of the bisection, m
};

namespace detail {
// True when every sampled point centre + (d1 cos psi cos theta, d1 cos psi sin theta,
// d2 sin psi) is reachable, for nDir directions starting at theta0 (step 2 pi / nDir).
template <typename Robot>
bool ellipseReachable(const Robot& robot, const Vec3& centre, double d1, double d2, double theta0,
                      int nDir, int nPhase) {
  for (int i = 0; i < nDir; ++i) {
    const double th = theta0 + kTwoPi * i / nDir;
    const double ct = std::cos(th), st = std::sin(th);
    for (int j = 0; j < nPhase; ++j) {
      const double psi = kTwoPi * j / nPhase;
      const double h = d1 * std::cos(psi);
      if (!isReachable(robot, Vec3(centre + Vec3(h * ct, h * st, d2 * std::sin(psi)))))
        return false;
    }
  }
  return true;
}

// Largest scale s in [0, hi] with reachable(s), by bisection; reachable(0) must hold.
template <typename Pred>
double bisectScale(Pred reachable, double hi, double tol) {
  double lo = 0.0;
  if (reachable(hi)) return hi;
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (reachable(mid) ? lo : hi) = mid;
  }
  return lo;
}

inline void checkEllipseOptions(const EllipseSearchOptions& o, const char* where) {
  DELTAARRAY_CHECK(o.directions > 0 && o.phases >= 4,
                   where << ": expected directions > 0 and phases >= 4, got directions "
                         << o.directions << ", phases " << o.phases);
  checkPositive(o.tolerance, where, "tolerance (m)");
}
}  // namespace detail

/// Largest ellipse of aspect d2 / d1 = @p aspect around @p centre that is reachable for every
/// push direction: the scale is maximized by bisection, every sampled point of every sampled
/// direction is reachable (between samples the boundary can cut in by O(d1 (2 pi / phases)^2)).
/// @param centre rest point of the fingertip, m (robot frame), e.g. (0, 0, rest height).
/// @param aspect d2 / d1 (finite, >= 0).
/// @throws invalid_argument when @p centre is not finite or not reachable, or @p aspect or the
///   options are invalid.
template <typename Robot>
EllipseAmplitudes largestEllipse(const Robot& robot, const Vec3& centre, double aspect,
                                 const EllipseSearchOptions& options = {}) {
  assertDeltaRobot<Robot>();
  checkNonNegative(aspect, "largestEllipse", "aspect d2 / d1");
  detail::checkEllipseOptions(options, "largestEllipse");
  checkAllFinite(centre, "largestEllipse", "centre (m)");
  DELTAARRAY_CHECK(isReachable(robot, centre), "largestEllipse: centre ("
                                                   << centre.transpose()
                                                   << ") m is not reachable by " << Robot::kName);
  const double s = detail::bisectScale(
      [&](double d1) {
        return detail::ellipseReachable(robot, centre, d1, aspect * d1, 0.0, options.directions,
                                        options.phases);
      },
      2.0 * robot.reachRadius(), options.tolerance);
  return {s, aspect * s};
}

/// As largestEllipse, for the single push direction @p theta (rad, from +x towards +y).
template <typename Robot>
EllipseAmplitudes largestEllipseInDirection(const Robot& robot, const Vec3& centre, double theta,
                                            double aspect,
                                            const EllipseSearchOptions& options = {}) {
  assertDeltaRobot<Robot>();
  checkFinite(theta, "largestEllipseInDirection", "theta (rad)");
  checkNonNegative(aspect, "largestEllipseInDirection", "aspect d2 / d1");
  detail::checkEllipseOptions(options, "largestEllipseInDirection");
  checkAllFinite(centre, "largestEllipseInDirection", "centre (m)");
  DELTAARRAY_CHECK(isReachable(robot, centre), "largestEllipseInDirection: centre ("
                                                   << centre.transpose()
                                                   << ") m is not reachable by " << Robot::kName);
  const double s = detail::bisectScale(
      [&](double d1) {
        return detail::ellipseReachable(robot, centre, d1, aspect * d1, theta, 1, options.phases);
      },
      2.0 * robot.reachRadius(), options.tolerance);
  return {s, aspect * s};
}

/// Largest horizontal half-amplitude d1 for a given lift @p d2 (m) around @p centre, for every
/// push direction (bisection on d1; assumes horizontal slices star-shaped about the axis).
/// @return d1 >= 0, m; 0 when even the vertical segment of height 2 d2 is not reachable.
/// @throws invalid_argument when @p centre is not finite or not reachable, or @p d2 < 0.
template <typename Robot>
double largestStroke(const Robot& robot, const Vec3& centre, double d2,
                     const EllipseSearchOptions& options = {}) {
  assertDeltaRobot<Robot>();
  checkNonNegative(d2, "largestStroke", "d2 (m)");
  detail::checkEllipseOptions(options, "largestStroke");
  checkAllFinite(centre, "largestStroke", "centre (m)");
  DELTAARRAY_CHECK(isReachable(robot, centre), "largestStroke: centre ("
                                                   << centre.transpose()
                                                   << ") m is not reachable by " << Robot::kName);
  auto fits = [&](double d1) {
    return detail::ellipseReachable(robot, centre, d1, d2, 0.0, options.directions, options.phases);
  };
  if (!fits(0.0)) return 0.0;
  return detail::bisectScale(fits, 2.0 * robot.reachRadius(), options.tolerance);
}

/// Boundary of the workspace in the vertical plane through @p centre that contains the
/// horizontal direction @p theta: point j lies on the ray from @p centre at angle
/// 2 pi j / rays from u_theta = (cos theta, sin theta, 0) towards +z.
/// @return rays x 3 points, m (robot frame). Scans each ray (RaySearchOptions::scanSteps
///   defaults to 64 here) so the first exit is found.
/// @throws invalid_argument when @p centre is not finite or not reachable, or rays < 3.
template <typename Robot>
PointMatrix verticalSlice(const Robot& robot, const Vec3& centre, double theta, int rays = 180,
                          RaySearchOptions options = {1e-7, 64}) {
  assertDeltaRobot<Robot>();
  checkFinite(theta, "verticalSlice", "theta (rad)");
  DELTAARRAY_CHECK(rays >= 3, "verticalSlice: rays must be >= 3, got " << rays);
  checkAllFinite(centre, "verticalSlice", "centre (m)");
  const Vec3 u(std::cos(theta), std::sin(theta), 0.0);
  PointMatrix out(rays, 3);
  for (int j = 0; j < rays; ++j) {
    const double a = kTwoPi * j / rays;
    const Vec3 dir = std::cos(a) * u + std::sin(a) * Vec3::UnitZ();
    out.row(j) = (centre + rayReach(robot, centre, dir, 0.0, options) * dir).transpose();
  }
  return out;
}

/// Boundary of the workspace in the horizontal plane through @p centre: point j lies on the
/// ray at azimuth 2 pi j / rays from +x. @return rays x 3 points, m (robot frame).
/// @throws invalid_argument when @p centre is not finite or not reachable, or rays < 3.
template <typename Robot>
PointMatrix horizontalSlice(const Robot& robot, const Vec3& centre, int rays = 180,
                            RaySearchOptions options = {1e-7, 64}) {
  assertDeltaRobot<Robot>();
  DELTAARRAY_CHECK(rays >= 3, "horizontalSlice: rays must be >= 3, got " << rays);
  checkAllFinite(centre, "horizontalSlice", "centre (m)");
  PointMatrix out(rays, 3);
  for (int j = 0; j < rays; ++j) {
    const double a = kTwoPi * j / rays;
    const Vec3 dir(std::cos(a), std::sin(a), 0.0);
    out.row(j) = (centre + rayReach(robot, centre, dir, 0.0, options) * dir).transpose();
  }
  return out;
}

/// Axis-aligned box around the forward kinematics of a grid of @p perJoint^3 joint vectors
/// spanning the joint limits, grown by @p margin on every side (m). A cheap outer estimate of
/// the workspace for sampling and plots (not a guaranteed bound: use reachRadius()).
/// @throws invalid_argument when perJoint < 2 or margin < 0.
template <typename Robot>
Eigen::AlignedBox3d reachableBounds(const Robot& robot, int perJoint = 17, double margin = 0.0) {
  assertDeltaRobot<Robot>();
  DELTAARRAY_CHECK(perJoint >= 2, "reachableBounds: perJoint must be >= 2, got " << perJoint);
  checkNonNegative(margin, "reachableBounds", "margin (m)");
  const Vec3 lo = robot.lowerLimits(), hi = robot.upperLimits();
  Eigen::AlignedBox3d box;
  box.extend(robot.homePosition());
  for (int i = 0; i < perJoint; ++i)
    for (int j = 0; j < perJoint; ++j)
      for (int k = 0; k < perJoint; ++k) {
        const Vec3 t = Vec3(i, j, k) / (perJoint - 1);
        const Vec3 q = lo + t.cwiseProduct(hi - lo);
        Vec3 p;
        if (ok(robot.forward(q, p))) box.extend(p);
      }
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

/// Up to @p n points drawn uniformly from the reachable part of @p box by rejection with a
/// seeded generator; stops after @p maxAttempts draws. @return rows() <= n points, m.
/// @throws invalid_argument when n < 0, maxAttempts < 0 or the box is empty or not finite.
template <typename Robot>
PointMatrix sampleReachable(const Robot& robot, const Eigen::AlignedBox3d& box, int n,
                            std::uint64_t seed, long maxAttempts = 100000000L) {
  assertDeltaRobot<Robot>();
  DELTAARRAY_CHECK(n >= 0 && maxAttempts >= 0,
                   "sampleReachable: expected n >= 0 and maxAttempts "
                   ">= 0, got n "
                       << n << ", maxAttempts " << maxAttempts);
  checkAllFinite(box.min(), "sampleReachable", "box.min() (m)");
  checkAllFinite(box.max(), "sampleReachable", "box.max() (m)");
  DELTAARRAY_CHECK(!box.isEmpty(), "sampleReachable: box must not be empty, got min ("
                                       << box.min().transpose() << "), max ("
                                       << box.max().transpose() << ")");
  Rng rng(seed);
  PointMatrix out(n, 3);
  int found = 0;
  for (long a = 0; a < maxAttempts && found < n; ++a) {
    const Vec3 p(rng.uniform(box.min().x(), box.max().x()),
                 rng.uniform(box.min().y(), box.max().y()),
                 rng.uniform(box.min().z(), box.max().z()));
    if (isReachable(robot, p)) out.row(found++) = p.transpose();
  }
  out.conservativeResize(found, 3);
  return out;
}

}  // namespace deltaarray
