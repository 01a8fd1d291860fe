#pragma once
/// @file
/// RobotWorkspace: the real reachable set of a robot as the Workspace model that
/// ArrayController uses to clamp fingertips, optionally intersected with another workspace
/// (e.g. the cell prism CellPrismWorkspace<Grid>).
///
/// Both are models of the Workspace interface, deltaarray/core/workspace_traits.hpp.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/core/workspace_traits.hpp"
#include "deltaarray/kinematics/defects.hpp"
#include "deltaarray/kinematics/delta_robot_traits.hpp"
#include "deltaarray/kinematics/workspace.hpp"

namespace deltaarray {

/// A Workspace model that contains everything: maxStroke is +infinity, clamp never moves.
/// The default second operand of RobotWorkspace.
struct UnboundedWorkspace {
  /// +infinity for every delta and direction.
  double maxStroke(int /*i*/, const Vec2& /*u*/) const {
    return std::numeric_limits<double>::infinity();
  }
  /// Never changes @p p; returns false.
  bool clamp(int /*i*/, Vec3& /*p*/) const { return false; }
  /// The clamp is the identity, so its derivative is: returns @p v.
  Vec3 clampVelocity(int /*i*/, const Vec3& /*p*/, const Vec3& v) const { return v; }
};

static_assert(is_workspace_v<UnboundedWorkspace>,
              "deltaarray: UnboundedWorkspace must be a Workspace");

/// The reachable set of @p Robot around each delta's rest point, intersected with @p Bound.
///
/// Offsets are relative to each delta's rest point, given in its robot frame (the rest point
/// must be reachable). The intersection is exact when @p Bound is star-shaped about the rest
/// point (a convex cell prism containing it is), because clamp() first applies
/// Bound::clamp() and then pulls the point back along the segment towards the rest point;
/// maxStroke() is the smaller of the two strokes. The robot's part assumes its reachable set
/// is star-shaped about the rest point (see workspace.hpp) and is exact to 1e-9 m.
///
/// Cost: maxStroke() is a bisection of about 30 inverse kinematics calls; clamp() costs one
/// call when the point is inside and about 30 when it is outside; clampVelocity() costs
/// Bound's, plus two calls inside and about 400 on or outside the boundary (the normals).
template <typename Robot, typename Bound = UnboundedWorkspace>
class RobotWorkspace {
  static_assert((assertDeltaRobot<Robot>(), true), "");
  static_assert((assertWorkspace<Bound>(), true), "");

 public:
  /// Bisection tolerance, m.
  static constexpr double kTolerance = 1e-9;
  /// Bisection tolerance of the boundary points that give clampVelocity() its normals, m.
  static constexpr double kNormalTolerance = 1e-13;
  /// Angle between the rays to those boundary points and the clamped point's ray, rad.
  static constexpr double kNormalAngle = 3e-6;
  /// Number of rays around the clamped point's ray that give clampVelocity() its normals.
  static constexpr std::size_t kNormalRays = 8;

  /// @p n deltas with the same rest point @p robot_p_rest (m, robot frame).
  /// @throws invalid_argument when n < 1, or the rest point is not finite or not reachable.
  RobotWorkspace(const Robot& robot, int n, const Vec3& robot_p_rest, Bound bound = Bound{})
      : RobotWorkspace(robot, repeatRows(n, robot_p_rest), std::move(bound)) {}

  /// @p n deltas resting at robot.homePosition().
  RobotWorkspace(const Robot& robot, int n) : RobotWorkspace(robot, n, robot.homePosition()) {}

  /// One rest point per delta: @p robot_p_rest is N x 3, m, in each delta's robot frame (a
  /// delta whose base is raised by dz rests dz lower in its own frame; see withDefects()).
  /// @throws invalid_argument when N < 1 or a rest point is not finite or not reachable
  ///   (naming the delta).
  RobotWorkspace(const Robot& robot, const PointMatrix& robot_p_rest, Bound bound = Bound{})
      : robot_(robot), rest_(robot_p_rest), bound_(std::move(bound)) {
    static_assert(is_workspace_v<RobotWorkspace>,
                  "deltaarray: RobotWorkspace must provide the Workspace API "
                  "(deltaarray/core/workspace_traits.hpp)");
    DELTAARRAY_CHECK(rest_.rows() >= 1,
                     "RobotWorkspace: expected at least one delta, got " << rest_.rows());
    checkAllFinite(rest_, "RobotWorkspace", "robot_p_rest (m)");
    range_ = 2.0 * robot_.reachRadius();
    for (int i = 0; i < size(); ++i) {
      DELTAARRAY_CHECK(isReachable(robot_, rest(i)), "RobotWorkspace: rest point of delta "
                                                         << i << " (" << rest_.row(i)
                                                         << ") m is not reachable by "
                                                         << Robot::kName);
    }
  }

  /// Deltas with known base offsets: delta i rests at the common world rest point, that is at
  /// @p robot_p_rest - defects.baseOffset.row(i) in its own frame.
  /// @throws as the constructors, or when the defects are not N x 3 and finite.
  static RobotWorkspace withDefects(const Robot& robot, const Vec3& robot_p_rest,
                                    const DeltaDefects& defects, Bound bound = Bound{}) {
    DELTAARRAY_CHECK(
        defects.size() >= 1,
        "RobotWorkspace::withDefects: expected at least one delta, got " << defects.size());
    defects.validate(defects.size(), "RobotWorkspace::withDefects");
    PointMatrix rest = repeatRows(defects.size(), robot_p_rest) - defects.baseOffset;
    return RobotWorkspace(robot, rest, std::move(bound));
  }

  /// Number of deltas.
  int size() const { return static_cast<int>(rest_.rows()); }
  /// Rest point of delta @p i, robot frame, m.
  Vec3 rest(int i) const { return rest_.row(i).transpose(); }
  /// The robot model.
  const Robot& robot() const { return robot_; }
  /// The other workspace this one is intersected with.
  const Bound& bound() const { return bound_; }

  /// True when offset @p p (m) from delta @p i's rest point is inside both sets.
  /// @throws invalid_argument when i is out of range or p is not finite.
  bool contains(int i, const Vec3& p) const {
    checkIndex(i, size(), "RobotWorkspace::contains", "delta index i");
    Vec3 b = p;
    return isReachable(robot_, Vec3(rest(i) + p)) && !bound_.clamp(i, b);
  }

  /// Largest s >= 0 such that rest + s u is inside (u horizontal; normalized here), m.
  /// @throws invalid_argument when i is out of range or u is zero or not finite.
  double maxStroke(int i, const Vec2& u) const {
    checkIndex(i, size(), "RobotWorkspace::maxStroke", "delta index i");
    checkAllFinite(u, "RobotWorkspace::maxStroke", "direction u");
    const double n = u.norm();
    DELTAARRAY_CHECK(n > 0.0, "RobotWorkspace::maxStroke: direction u must be non-zero, got ("
                                  << u.transpose() << ")");
    const Vec3 dir(u.x() / n, u.y() / n, 0.0);
    const double s = detail::rayBisect(robot_, rest(i), dir, range_, kTolerance, 0);
    const double b = bound_.maxStroke(i, Vec2(dir.x(), dir.y()));
    return s < b ? s : b;
  }

  /// Moves offset @p p (m) inside: Bound::clamp(), then, if the robot cannot reach it, the
  /// reachable point nearest to it on the segment from the rest point (direction kept).
  /// @return true when @p p changed.
  /// @throws invalid_argument when i is out of range or p is not finite.
  bool clamp(int i, Vec3& p) const {
    checkIndex(i, size(), "RobotWorkspace::clamp", "delta index i");
    checkAllFinite(p, "RobotWorkspace::clamp", "offset p (m)");
    const bool changed = bound_.clamp(i, p);
    const Vec3 c = rest(i);
    if (isReachable(robot_, Vec3(c + p))) return changed;
    const double len = p.norm();  // > 0: the rest point itself is reachable
    const double t = detail::rayBisect(robot_, c, Vec3(p / len), len, kTolerance, 0);
    p *= t / len;
    return true;
  }

  /// The derivative of clamp() at offset @p p along @p v: d/dh clamp(p + h v) at h = 0+,
  /// m/s (the Workspace contract, deltaarray/core/workspace_traits.hpp).
  ///
  /// clamp() is Bound::clamp(), giving q, followed by the robot's pull along the segment
  /// towards the rest point, c(q) = rho(q / |q|) q / |q| with rho the distance from the rest
  /// point to the reachable set's boundary along a ray; the chain rule gives
  /// w = Bound::clampVelocity(p, v) and then, with r = max_k (n_k . w) / (n_k . q) over the
  /// normals n_k of the boundary pieces that meet where the ray through q leaves the set
  /// (one on a smooth part; the reachable set is an intersection of one set per arm, whose
  /// pieces meet on ridges, e.g. in the robot's symmetry planes):
  /// - q inside (farther than 2 kTolerance from the boundary along its ray): w;
  /// - q on the boundary (a clamped point): w - q max(r, 0): the outward part is removed along
  ///   the pull direction, which leaves the motion along the boundary;
  /// - q outside: (rho / |q|) (w - q r), tangent to the boundary.
  /// The normals are those of the triangles between the boundary point and the boundary points
  /// of kNormalRays rays around it, kNormalAngle away (each to kNormalTolerance): one-sided, so
  /// that on a ridge the wedges on either side see either piece; about 1e-5 relative.
  /// @throws invalid_argument when i is out of range or p or v is not finite.
  Vec3 clampVelocity(int i, const Vec3& p, const Vec3& v) const {
    checkIndex(i, size(), "RobotWorkspace::clampVelocity", "delta index i");
    checkAllFinite(p, "RobotWorkspace::clampVelocity", "offset p (m)");
    checkAllFinite(v, "RobotWorkspace::clampVelocity", "velocity v (m/s)");
    Vec3 q = p;
    bound_.clamp(i, q);
    const Vec3 w = bound_.clampVelocity(i, p, v);
    const double len = q.norm();
    if (!(len > 0.0)) return w;  // the rest point, which is inside
    const Vec3 c = rest(i);
    const Vec3 d = q / len;
    double scale = 1.0;
    bool outside = false;
    if (isReachable(robot_, Vec3(c + q))) {
      if (isReachable(robot_, Vec3(c + q + 2.0 * kTolerance * d))) return w;
    } else {
      scale = detail::rayBisect(robot_, c, d, len, kTolerance, 0) / len;
      outside = true;
    }
    const double r = pullRate(c, d, q, w);
    if (!std::isfinite(r)) return w;  // no transversal piece: nothing to pull along
    if (outside) return scale * (w - q * r);
    return r > 0.0 ? Vec3(w - q * r) : w;
  }

 private:
  // max_k (n_k . w) / (n_k . q) over the one-sided normals n_k of the boundary where the ray
  // from c along unit d leaves the reachable set (see clampVelocity); -infinity when no
  // normal crosses the ray transversally.
  double pullRate(const Vec3& c, const Vec3& d, const Vec3& q, const Vec3& w) const {
    auto boundary = [&](const Vec3& r) {
      return Vec3(detail::rayBisect(robot_, c, r, range_, kNormalTolerance, 0) * r);
    };
    const Vec3 e1 = d.unitOrthogonal(), e2 = d.cross(e1);
    const Vec3 b0 = boundary(d);
    std::array<Vec3, kNormalRays> b;
    for (std::size_t k = 0; k < kNormalRays; ++k) {
      const double a = kTwoPi * static_cast<double>(k) / static_cast<double>(kNormalRays);
      b[k] = boundary(Vec3(d + kNormalAngle * (std::cos(a) * e1 + std::sin(a) * e2)).normalized());
    }
    double rate = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < kNormalRays; ++k) {
      Vec3 n = (b[k] - b0).cross(b[(k + 1) % kNormalRays] - b0);
      if (n.dot(d) < 0.0) n = -n;
      const double nq = n.dot(q);
      if (nq > 1e-9 * n.norm() * q.norm()) rate = std::max(rate, n.dot(w) / nq);
    }
    return rate;
  }

  static PointMatrix repeatRows(int n, const Vec3& v) {
    DELTAARRAY_CHECK(n >= 1, "RobotWorkspace: number of deltas must be >= 1, got " << n);
    PointMatrix m(n, 3);
    m.rowwise() = v.transpose();
    return m;
  }

  Robot robot_;
  PointMatrix rest_;
  Bound bound_;
  double range_ = 0.0;
};

}  // namespace deltaarray
