#pragma once
/// @file
/// What every fingertip did at one recorded instant of a rollout: where it stood and the
/// contact it made with the object. Engine-agnostic; an engine fills it when a
/// RolloutRequest asks for it (recordFingertips), once per sample of the trajectory.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// The fingertips at one instant. Row i belongs to fingertip (delta) i; a fingertip that does
/// not touch the object has zero rows in forces, normals and points and depth 0.
struct FingertipFrame {
  double t = 0.0;          ///< time, s (equal to the trajectory sample's)
  PointMatrix positions;   ///< sphere centres as the engine placed them (faults, base
                           ///< offsets and force-limit yield included), world, m
  PointMatrix forces;      ///< force the fingertip applies to the object, world, N
  PointMatrix normals;     ///< unit contact normal, from the object towards the fingertip
  PointMatrix points;      ///< contact point on the object's surface, world, m
  Eigen::VectorXd depths;  ///< overlap, m
  /// Footprint activation weight of each delta at t (ArrayController::activationWeight():
  /// 1 runs its gait, 0 parked, between: blending); empty when the controller parks none.
  Eigen::VectorXd activation;

  /// Every member, once (core/fields.hpp): what mpi::Serializer writes.
  static constexpr auto fields() {
    return std::make_tuple(
        field("t", &FingertipFrame::t), field("positions", &FingertipFrame::positions),
        field("forces", &FingertipFrame::forces), field("normals", &FingertipFrame::normals),
        field("points", &FingertipFrame::points), field("depths", &FingertipFrame::depths),
        field("activation", &FingertipFrame::activation));
  }

  /// A frame of @p n fingertips at time @p time, none touching.
  static FingertipFrame zero(int n, double time = 0.0) {
    DELTAARRAY_CHECK(n >= 0, "FingertipFrame::zero: n must be >= 0, got " << n);
    FingertipFrame f;
    f.t = time;
    f.positions.setZero(n, 3);
    f.forces.setZero(n, 3);
    f.normals.setZero(n, 3);
    f.points.setZero(n, 3);
    f.depths.setZero(n);
    return f;
  }

  /// Number of fingertips.
  int size() const { return static_cast<int>(positions.rows()); }
  /// Whether fingertip @p i touches the object.
  bool touching(int i) const { return depths[i] > 0.0; }
  /// Magnitude of fingertip @p i's normal force on the object, N (0 without contact).
  /// The friction force is tangential, so this is the force's component against the normal.
  double normalForce(int i) const { return -forces.row(i).dot(normals.row(i)); }
  /// Whether delta @p i is parked or on its way there (activation weight below 1/2); false
  /// when the frame has no activation weights.
  bool parked(int i) const { return activation.size() > 0 && activation[i] < 0.5; }
  /// Number of fingertips touching the object.
  int contacts() const { return static_cast<int>((depths.array() > 0.0).count()); }
};

static_assert(listsEveryField<FingertipFrame>(),
              "FingertipFrame::fields() must list every member (core/fields.hpp)");

/// The fingertips of a rollout: one frame per sample of its trajectory, in the same order.
using FingertipRecord = std::vector<FingertipFrame>;

}  // namespace deltaarray
