#pragma once
// The controller the tests of tasks/ and mpi/ run the kinematic test engine with
// (kinematic_engine.hpp) through the one rollout protocol (deltaarray::ArraySimulator), so
// that batches, episodes and their bookkeeping are tested on the protocol every engine runs,
// with an object motion known in closed form.
//
// Every fingertip stays at its cell centre, level at z = 0, while its surface moves like a
// conveyor belt's (the shape stays, the surface moves): at the field's velocity at the
// object's centre plus a spin of yawRate about that centre. The kinematic engine carries the
// object with its support's rigid motion, so the object moves at exactly the field's velocity
// at its centre (an Euler step of one tick, since the centre is measured once a tick) and
// turns at yawRate: the motion a gait is designed to give, without a gait's ripple. The
// centre is the one the controller last observed (runTranslation() reports the start and
// every tick's sample, as it does to ArrayController); the origin until then.
//
// From dropTime on every fingertip is dropDepth lower: the object falls that far (a flight
// of about sqrt(2 dropDepth / g), in the engine's steps) and rides on.

#include <cmath>
#include <limits>

#include <deltaarray/core/types.hpp>
#include <deltaarray/field/field_traits.hpp>

namespace deltaarray::test {

/// @tparam Grid the array's GridTopology.
/// @tparam Field the field type runTranslation() and runGaitEpisode() set (FieldType); when it
///   is a velocity field, the fingertips carry the object with it; otherwise (a pose law
///   that only measures) they carry it only with yawRate.
template <typename Grid, typename Field>
class CarrierController {
 public:
  using FieldType = Field;

  explicit CarrierController(const Grid& grid = Grid{}, const Field& field = Field{})
      : grid_(grid), field_(field) {}

  const Grid& grid() const { return grid_; }
  Field& field() { return field_; }
  const Field& field() const { return field_; }

  /// Where the object is (what runTranslation() reports at the start and after every tick):
  /// the centre the fingertips carry it about from now on.
  void observeObject(double /*t*/, const Vec2& position, double /*yaw*/, bool /*reset*/ = false) {
    centre_ = position;
  }

  /// Fingertip centres at their cell centres (z = 0, or -dropDepth from dropTime on), their
  /// surfaces moving at the field's velocity at the observed centre plus yawRate about it.
  void setpoints(double t, PointMatrix& P, PointMatrix& V) const {
    Vec2 v = Vec2::Zero();
    if constexpr (is_velocity_field_v<Field>) v = field_.velocity(0, centre_);
    const double z = t >= dropTime ? -dropDepth : 0.0;
    for (int i = 0; i < Grid::kSize; ++i) {
      const Vec2 c = grid_.center(i);
      const Vec2 arm = c - centre_;
      P.row(i) << c.x(), c.y(), z;
      V.row(i) << v.x() - yawRate * arm.y(), v.y() + yawRate * arm.x(), 0.0;
    }
  }

  double yawRate = 0.0;  ///< spin of the fingertips' surfaces about the observed centre, rad/s
  double dropTime = std::numeric_limits<double>::infinity();  ///< s
  double dropDepth = 0.0;                                     ///< m

 private:
  Grid grid_;
  Field field_;
  Vec2 centre_ = Vec2::Zero();
};

}  // namespace deltaarray::test
