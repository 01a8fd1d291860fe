#pragma once
/// @file
/// What the controller commanded each delta while it touched the object, over an observation
/// window: the input of DeltaAnomalyScore::observe (delta_anomaly_score.hpp).

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/object.hpp"

namespace deltaarray {

/// What the controller commanded each delta while it touched the object, accumulated over an
/// observation window: it mirrors the controller (a copy with the same field, activation and
/// fault mask, fed the same observations) and integrates every delta's commanded fingertip
/// velocity over the times its setpoint is in the upper half of its gait (z above its rest
/// point by more than zContact) and under the object's footprint at the given pose (the
/// measured or estimated one).
///
/// Use, per rollout: start() at the controller's first observation; after every tick,
/// record() with the field that drove it (before the law updates it) and then
/// observeObject() with what the controller observed; at the end of each window read
/// commanded(), weights(), points() into DeltaAnomalyScore::observe() and clear(). Nothing
/// allocates after construction.
/// @tparam Controller an ArrayController (its copy is the mirror).
template <typename Controller>
class ContactCommandRecorder {
 public:
  using Field = typename Controller::FieldType;
  static constexpr int kSize = Controller::kSize;

  /// Mirrors @p prototype (copied, with its activation and fault mask) for @p object; the
  /// commands of a tick are sampled at @p substeps midpoints (>= 1); a setpoint counts as in
  /// contact when it stands more than @p zContact (m, finite) above its rest point.
  /// Allocates (once). @throws invalid_argument for an invalid object, substeps < 1 or a
  /// non-finite zContact.
  ContactCommandRecorder(const Controller& prototype, const ObjectSpec& object, int substeps = 10,
                         double zContact = 0.0)
      : mirror_(prototype), object_(object), substeps_(substeps), zContact_(zContact) {
    object_.validate();
    DELTAARRAY_CHECK(substeps >= 1,
                     "ContactCommandRecorder: substeps must be >= 1, got " << substeps);
    checkFinite(zContact, "ContactCommandRecorder", "zContact (m)");
    positions_ = mirror_.makeSetpointMatrix();
    velocities_ = positions_;
    displacement_ = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(kSize, 2);
    moment_ = displacement_;
    commanded_ = displacement_;
    points_ = displacement_;
    time_.setZero(kSize);
    weights_.setZero(kSize);
    restZ_.resize(kSize);
    for (int i = 0; i < kSize; ++i)
      restZ_(i) = mirror_.restPoint(i).z();
  }

  /// A rollout starts at time @p t with the object at @p observed (what the controller is told
  /// at once, ArrayController::observeObject(t, ..., instant)); the window is cleared.
  /// @throws invalid_argument as ArrayController::observeObject.
  void start(double t, const Pose2& observed) {
    checkFinite(t, "ContactCommandRecorder::start", "time t (s)");
    mirror_.observeObject(t, observed.position(), observed.yaw, true);
    last_ = t;
    clear();
  }

  /// The tick from the last record() (or start()) to @p t (s, later) was driven by @p field;
  /// the object's footprint at @p footprintPose decides which fingertips touch it.
  /// Allocation-free. @throws invalid_argument for a time not after the last one, a
  ///   non-finite pose, or as ArrayController::setpoints.
  void record(const Field& field, double t, const Pose2& footprintPose) {
    constexpr const char* kWhere = "ContactCommandRecorder::record";
    checkFinite(t, kWhere, "time t (s)");
    DELTAARRAY_CHECK(t > last_,
                     kWhere << ": time must advance, got " << t << " s after " << last_ << " s");
    DELTAARRAY_CHECK(footprintPose.isFinite(),
                     kWhere << ": footprint pose must be finite, got " << footprintPose);
    mirror_.field() = field;
    const double dt = (t - last_) / substeps_;
    const double c = std::cos(footprintPose.yaw), s = std::sin(footprintPose.yaw);
    for (int k = 0; k < substeps_; ++k) {
      mirror_.setpoints(last_ + (k + 0.5) * dt, positions_, velocities_);
      for (int i = 0; i < kSize; ++i) {
        if (positions_(i, 2) - restZ_(i) <= zContact_) continue;
        const Vec2 d(positions_(i, 0) - footprintPose.x, positions_(i, 1) - footprintPose.y);
        if (object_.footprintSignedDistanceLocal(
                Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y())) < 0.0)
          continue;
        time_(i) += dt;
        displacement_(i, 0) += velocities_(i, 0) * dt;
        displacement_(i, 1) += velocities_(i, 1) * dt;
        moment_(i, 0) += positions_(i, 0) * dt;
        moment_(i, 1) += positions_(i, 1) * dt;
      }
    }
    window_ += t - last_;
    last_ = t;
    dirty_ = true;
  }

  /// The controller observed the object at @p observed at time @p t (ArrayController::
  /// observeObject, after the tick). Allocation-free.
  /// @throws invalid_argument as ArrayController::observeObject.
  void observeObject(double t, const Pose2& observed) {
    mirror_.observeObject(t, observed.position(), observed.yaw);
  }

  /// Starts a new window at the last recorded time.
  void clear() {
    displacement_.setZero();
    moment_.setZero();
    time_.setZero();
    window_ = 0.0;
    dirty_ = true;
  }

  /// Length of the current window, s.
  double window() const { return window_; }
  /// Time of the last record() (or start()), s.
  double time() const { return last_; }
  /// Per delta, the commanded fingertip velocity averaged over its contact time in the window
  /// (kSize x 2, m/s; zero without contact).
  const Eigen::Matrix<double, Eigen::Dynamic, 2>& commanded() const {
    update();
    return commanded_;
  }
  /// Per delta, the fraction of the window it was in contact (kSize, in [0, 1]).
  const Eigen::VectorXd& weights() const {
    update();
    return weights_;
  }
  /// Per delta, its mean fingertip position while in contact (kSize x 2, world, m; its rest
  /// point without contact).
  const Eigen::Matrix<double, Eigen::Dynamic, 2>& points() const {
    update();
    return points_;
  }
  /// Per delta, the commanded contact displacement over the window (kSize x 2, m).
  const Eigen::Matrix<double, Eigen::Dynamic, 2>& displacement() const { return displacement_; }
  const Controller& mirror() const { return mirror_; }
  const ObjectSpec& object() const { return object_; }

 private:
  void update() const {
    if (!dirty_) return;
    for (int i = 0; i < kSize; ++i) {
      const double ti = time_(i);
      weights_(i) = window_ > 0.0 ? std::min(1.0, ti / window_) : 0.0;
      if (ti > 0.0) {
        commanded_.row(i) = displacement_.row(i) / ti;
        points_.row(i) = moment_.row(i) / ti;
      } else {
        commanded_.row(i).setZero();
        points_.row(i) = mirror_.restPoint(i).template head<2>().transpose();
      }
    }
    dirty_ = false;
  }

  Controller mirror_;
  ObjectSpec object_;
  int substeps_ = 10;
  double zContact_ = 0.0;
  PointMatrix positions_, velocities_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> displacement_, moment_;
  Eigen::VectorXd time_, restZ_;
  double window_ = 0.0, last_ = 0.0;
  mutable bool dirty_ = true;
  mutable Eigen::Matrix<double, Eigen::Dynamic, 2> commanded_, points_;
  mutable Eigen::VectorXd weights_;
};

}  // namespace deltaarray
