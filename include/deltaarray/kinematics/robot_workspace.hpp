#pragma once
/// @file
/// RobotWorkspace: the real reachable set of a robot as the Workspace model that
/// ArrayController uses to clamp fingertips, optionally intersected with another workspace
/// (e.g. the cell prism CellPrismWorkspace<Grid>).
///
/// The Workspace interface (duck-typed; defined by deltaarray/control/workspace.hpp, which this
/// lower layer does not include):
/// @code
/// double maxStroke(int i, const Vec2& u) const;  // largest |s| with rest + s u reachable, m
/// bool clamp(int i, Vec3& p) const;              // p: fingertip offset from delta i's rest
///                                                // point, m; moved inside; true if changed
/// @endcode

#include <cmath>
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
};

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
/// call when the point is inside and about 30 when it is outside.
template <typename Robot, typename Bound = UnboundedWorkspace>
class RobotWorkspace {
  static_assert((assertDeltaRobot<Robot>(), true), "");

 public:
  /// Bisection tolerance, m.
  static constexpr double kTolerance = 1e-9;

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

 private:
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
