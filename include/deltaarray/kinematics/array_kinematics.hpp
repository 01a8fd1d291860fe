#pragma once
/// @file
/// Joint commands for a whole array in one call: N x 3 fingertip setpoints (world frame) ->
/// N x 3 joint commands, with a reachability status per delta and no heap allocation.
///
/// Every delta's robot frame has the world's axes and its origin at basePositions().row(i)
/// plus the known base offset; commands are joint values minus the known actuator offsets
/// (DeltaDefects). An unreachable setpoint never produces a number: inverse() leaves that
/// delta's row of the command matrix as it was (the previous command, or the home command
/// from makeJointMatrix()) and reports why in its status; inverseChecked() throws instead.

#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/kinematics/defects.hpp"
#include "deltaarray/kinematics/delta_robot_traits.hpp"
#include "deltaarray/kinematics/reach.hpp"

namespace deltaarray {

/// One status per delta, as filled by ArrayKinematics::inverse() and forward().
using ReachVector = std::vector<Reach>;

/// Array-wide kinematics of N identical delta robots of type @p Robot (a DeltaRobot).
///
/// Immutable description (Pinocchio's Model): the robot, each delta's base position and the
/// known defects. The hot calls write into caller-owned matrices and status vectors sized
/// once with makeJointMatrix(), makePointMatrix() and makeStatus(), and never allocate.
template <typename Robot>
class ArrayKinematics {
  static_assert((assertDeltaRobot<Robot>(), true), "");

 public:
  /// The robot model type.
  using RobotType = Robot;

  /// @param robot the robot model shared by all deltas.
  /// @param world_p_base N x 3 world positions of each delta's robot frame origin, m.
  /// @param calibration known defects (N x 3 each), compensated by every call; none by default.
  /// @throws invalid_argument when world_p_base is not N x 3 with N >= 1 or not finite, or the
  ///   calibration has the wrong shape or is not finite.
  ArrayKinematics(const Robot& robot, const PointMatrix& world_p_base,
                  const DeltaDefects& calibration)
      : robot_(robot), base_(world_p_base), calibration_(calibration) {
    DELTAARRAY_CHECK(
        world_p_base.rows() >= 1,
        "ArrayKinematics: world_p_base must have at least one row, got " << world_p_base.rows());
    checkAllFinite(world_p_base, "ArrayKinematics", "world_p_base (m)");
    calibration_.validate(size(), "ArrayKinematics");
    origin_ = base_ + calibration_.baseOffset;
  }

  /// No defects. @throws as the main constructor.
  ArrayKinematics(const Robot& robot, const PointMatrix& world_p_base)
      : ArrayKinematics(robot, world_p_base, DeltaDefects::none(checkedRows(world_p_base))) {}

  /// Deltas placed so that their homePosition() lands on @p world_p_rest (N x 3, m): base
  /// origin = rest - robot.homePosition(), e.g. the grid centres at the fingertip rest height.
  /// @throws as the main constructor.
  static ArrayKinematics fromRestPoints(const Robot& robot, const PointMatrix& world_p_rest,
                                        const DeltaDefects& calibration) {
    checkAllFinite(world_p_rest, "ArrayKinematics::fromRestPoints", "world_p_rest (m)");
    PointMatrix base = world_p_rest;
    base.rowwise() -= robot.homePosition().transpose();
    return ArrayKinematics(robot, base, calibration);
  }
  /// As above, without defects.
  static ArrayKinematics fromRestPoints(const Robot& robot, const PointMatrix& world_p_rest) {
    return fromRestPoints(robot, world_p_rest, DeltaDefects::none(checkedRows(world_p_rest)));
  }

  /// Number of deltas N.
  int size() const { return static_cast<int>(base_.rows()); }
  /// The robot model.
  const Robot& robot() const { return robot_; }
  /// N x 3 nominal base origins, world frame, m.
  const PointMatrix& basePositions() const { return base_; }
  /// The known defects that every call compensates.
  const DeltaDefects& calibration() const { return calibration_; }

  /// N x 3 commands that put every delta at its home pose (home joints minus the actuator
  /// offsets): the safe initial content of a command matrix.
  PointMatrix makeJointMatrix() const {
    PointMatrix q(size(), 3);
    q.rowwise() = robot_.homeJoints().transpose();
    q -= calibration_.actuatorOffset;
    return q;
  }
  /// N x 3 matrix for fingertip positions, set to every delta's home position, world, m.
  PointMatrix makePointMatrix() const {
    PointMatrix p = origin_;
    p.rowwise() += robot_.homePosition().transpose();
    return p;
  }
  /// Status vector of N entries (all Reach::kOk).
  ReachVector makeStatus() const {
    return ReachVector(static_cast<std::size_t>(size()), Reach::kOk);
  }

  /// Inverse kinematics of delta @p i: command @p cmd for world setpoint @p world_p (m).
  /// Writes @p cmd only when the result is kOk.
  /// @throws invalid_argument when i is out of range or world_p is not finite.
  Reach inverse(int i, const Vec3& world_p, Vec3& cmd) const {
    checkIndex(i, size(), "ArrayKinematics::inverse", "delta index i");
    return solveOne(i, world_p, cmd);
  }
  /// Forward kinematics of delta @p i: world fingertip @p world_p for command @p cmd.
  /// @throws invalid_argument when i is out of range or cmd is not finite.
  Reach forward(int i, const Vec3& cmd, Vec3& world_p) const {
    checkIndex(i, size(), "ArrayKinematics::forward", "delta index i");
    return forwardOne(i, cmd, world_p);
  }

  /// Commands for all deltas in one call, no allocation.
  /// @param world_p_tip N x 3 setpoints, world frame, m.
  /// @param commands N x 3 joint commands (rad or m); row i is written only when delta i is
  ///   reachable, otherwise it keeps its previous (valid) content.
  /// @param status N entries, set to each delta's Reach.
  /// @return the number of unreachable deltas (0: every row was written).
  /// @throws invalid_argument for wrong shapes, a status vector not of size N, or a
  ///   non-finite setpoint (naming the row and column).
  template <typename In, typename Out>
  int inverse(const Eigen::MatrixBase<In>& world_p_tip, Eigen::MatrixBase<Out>& commands,
              ReachVector& status) const {
    checkArgs(world_p_tip, commands, status, "ArrayKinematics::inverse", "world_p_tip (m)");
    int failed = 0;
    for (int i = 0; i < size(); ++i) {
      Vec3 q;
      const Reach r = solveOne(i, world_p_tip.row(i).transpose(), q);
      status[static_cast<std::size_t>(i)] = r;
      if (ok(r)) {
        commands.row(i) = q.transpose();
      } else {
        ++failed;
      }
    }
    return failed;
  }

  /// As inverse(), all or nothing: writes every row when every delta is reachable, otherwise
  /// writes nothing and throws (strong guarantee). Costs two inverse passes when it succeeds
  /// (check, then write) and one when it throws.
  /// @throws invalid_argument naming the first unreachable delta, its setpoint and why, and
  ///   the number of unreachable deltas; also for wrong shapes or non-finite setpoints.
  template <typename In, typename Out>
  void inverseChecked(const Eigen::MatrixBase<In>& world_p_tip,
                      Eigen::MatrixBase<Out>& commands) const {
    const char* where = "ArrayKinematics::inverseChecked";
    checkShape(world_p_tip, size(), 3, where, "world_p_tip");
    checkShape(commands, size(), 3, where, "commands");
    checkAllFinite(world_p_tip, where, "world_p_tip (m)");
    int first = -1, failed = 0;
    Reach why = Reach::kOk;
    for (int i = 0; i < size(); ++i) {
      Vec3 q;
      const Reach r = solveOne(i, world_p_tip.row(i).transpose(), q);
      if (!ok(r)) {
        if (first < 0) {
          first = i;
          why = r;
        }
        ++failed;
      }
    }
    DELTAARRAY_CHECK(first < 0, where << ": setpoint of delta " << first << " ("
                                      << world_p_tip.row(first < 0 ? 0 : first) << ") m is "
                                      << "unreachable (" << why << ") by " << Robot::kName << "; "
                                      << failed << " of " << size()
                                      << " deltas unreachable, no command written");
    for (int i = 0; i < size(); ++i) {
      Vec3 q = Vec3::Zero();
      const Reach r = solveOne(i, world_p_tip.row(i).transpose(), q);
      DELTAARRAY_ASSERT(ok(r));  // the first pass found every delta reachable
      (void)r;
      commands.row(i) = q.transpose();
    }
  }

  /// Joint velocities for all deltas from fingertip setpoints and their velocities (e.g.
  /// ArrayController::setpoints(t, p, v)), no allocation: qdot_i = (dq/dp)(p_i) v_i, the
  /// velocity feed-forward of the commands inverse() makes. For an unreachable delta (or one
  /// at a serial singularity) row i is set to 0, the velocity of its held command.
  /// @param world_p_tip N x 3 setpoints, m. @param world_v_tip N x 3 velocities, m/s.
  /// @param jointVelocities N x 3 output, rad/s or m/s.
  /// @return the number of deltas whose row was set to 0.
  /// @throws invalid_argument for wrong shapes, a status vector not of size N, or non-finite
  ///   input.
  template <typename P, typename V, typename Out>
  int inverseVelocity(const Eigen::MatrixBase<P>& world_p_tip,
                      const Eigen::MatrixBase<V>& world_v_tip,
                      Eigen::MatrixBase<Out>& jointVelocities, ReachVector& status) const {
    const char* where = "ArrayKinematics::inverseVelocity";
    checkArgs(world_p_tip, jointVelocities, status, where, "world_p_tip (m)");
    checkShape(world_v_tip, size(), 3, where, "world_v_tip");
    checkAllFinite(world_v_tip, where, "world_v_tip (m/s)");
    int failed = 0;
    for (int i = 0; i < size(); ++i) {
      Mat3 jinv = Mat3::Zero();
      const Reach r = robot_.inverseJacobian(
          Vec3(world_p_tip.row(i).transpose() - origin_.row(i).transpose()), jinv);
      status[static_cast<std::size_t>(i)] = r;
      if (ok(r)) {
        jointVelocities.row(i) = (jinv * world_v_tip.row(i).transpose()).transpose();
      } else {
        jointVelocities.row(i).setZero();
        ++failed;
      }
    }
    return failed;
  }

  /// Fingertip positions for all deltas from joint commands, no allocation: row i of
  /// @p world_p_tip is written only when delta i's forward kinematics is kOk.
  /// @return the number of deltas whose forward kinematics failed.
  /// @throws invalid_argument for wrong shapes, a status vector not of size N, or a
  ///   non-finite command.
  template <typename In, typename Out>
  int forward(const Eigen::MatrixBase<In>& commands, Eigen::MatrixBase<Out>& world_p_tip,
              ReachVector& status) const {
    checkArgs(commands, world_p_tip, status, "ArrayKinematics::forward", "commands");
    int failed = 0;
    for (int i = 0; i < size(); ++i) {
      Vec3 p;
      const Reach r = forwardOne(i, commands.row(i).transpose(), p);
      status[static_cast<std::size_t>(i)] = r;
      if (ok(r)) {
        world_p_tip.row(i) = p.transpose();
      } else {
        ++failed;
      }
    }
    return failed;
  }

 private:
  static int checkedRows(const PointMatrix& m) {
    DELTAARRAY_CHECK(m.rows() >= 1,
                     "ArrayKinematics: expected at least one delta (row), got " << m.rows());
    return static_cast<int>(m.rows());
  }

  template <typename In, typename Out>
  void checkArgs(const Eigen::MatrixBase<In>& in, const Eigen::MatrixBase<Out>& out,
                 const ReachVector& status, const char* where, const char* what) const {
    checkShape(in, size(), 3, where, what);
    checkShape(out, size(), 3, where, "output");
    DELTAARRAY_CHECK(status.size() == static_cast<std::size_t>(size()),
                     where << ": status must have " << size() << " entries (makeStatus()), got "
                           << status.size());
    checkAllFinite(in, where, what);
  }

  Reach solveOne(int i, const Vec3& world_p, Vec3& cmd) const {
    Vec3 q;
    const Reach r = robot_.inverse(world_p - origin_.row(i).transpose(), q);
    if (ok(r)) cmd = q - calibration_.actuatorOffset.row(i).transpose();
    return r;
  }

  Reach forwardOne(int i, const Vec3& cmd, Vec3& world_p) const {
    Vec3 p;
    const Reach r = robot_.forward(cmd + calibration_.actuatorOffset.row(i).transpose(), p);
    if (ok(r)) world_p = p + origin_.row(i).transpose();
    return r;
  }

  Robot robot_;
  PointMatrix base_;
  DeltaDefects calibration_;
  PointMatrix origin_;  // base_ + calibration_.baseOffset: the true robot frame origins
};

}  // namespace deltaarray
