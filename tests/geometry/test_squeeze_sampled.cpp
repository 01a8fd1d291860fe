// The prediction of geometry/squeeze.hpp (issue 30) against the fields of field/squeeze.hpp
// sampled over a part's area: the ideal model, each area element pushed by the field's
// velocity there. Here, not in test_field, because the sampling is a few million point
// queries: this program is optimised in the sanitizer build (CMakeLists.txt), test_field is not
// (at -O0 under ASan these two cases took 280 s).
#include <deltaarray/field/field.hpp>
#include <deltaarray/geometry/geometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace squeeze_sampled_test {

namespace da = deltaarray;
using da::Vec2;

// Net force (per unit force density) and torque about `about` of `field` on `shape` at
// `pose`, by the midpoint rule on an n x n grid of area elements over the body's bounding box.
template <typename Field>
void sampledWrench(const Field& field, const da::PlanarShape& shape, const da::Pose2& pose,
                   const Vec2& about, int n, Vec2& force, double& torque) {
  const Vec2 lo = shape.vertices().rowwise().minCoeff(), hi = shape.vertices().rowwise().maxCoeff();
  const Vec2 h = (hi - lo) / n;
  const double cell = h.x() * h.y();
  const da::Mat2 R = Eigen::Rotation2Dd(pose.yaw).toRotationMatrix();
  force.setZero();
  torque = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 b = lo + Vec2((i + 0.5) * h.x(), (j + 0.5) * h.y());
      if (!shape.contains(b)) continue;
      const Vec2 p = Vec2(pose.x, pose.y) + R * b;
      const Vec2 v = field.velocity(0, p);
      force += v * cell;
      const Vec2 r = p - about;
      torque += (r.x() * v.y() - r.y() * v.x()) * cell;
    }
}

}  // namespace squeeze_sampled_test

using namespace squeeze_sampled_test;

TEST(SqueezePrediction, TheTorqueIsTheSignFieldsSampledOverThePart) {
  // Each part at heading theta on the squeeze about a line at angle phi, placed where the
  // prediction says the line bisects it: the sampled sign field's net force vanishes (to the
  // grid's resolution) and its torque is speed times the predicted torque.
  const double speed = 0.03, phi = 0.4;
  const Vec2 q(0.15, 0.12);
  const da::SqueezeField field(q, Vec2(std::cos(phi), std::sin(phi)), speed);
  // One heading per shape, spread over the turn (the sampling is the cost: 160 000 points).
  const std::vector<std::pair<const char*, double>> cases = {
      {"trapezium", 0.1}, {"triangle", 0.9}, {"semicircle", 2.0}, {"cross", -1.2}};
  for (const auto& [name, theta] : cases) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    const double scale = speed * shape.area();
    {
      const da::SqueezeBalance b = da::squeezeBalance(shape, theta - phi);
      // The centroid at -offset along the normal from the line, anywhere along it.
      const Vec2 at = q + 0.01 * field.direction() - b.offset * field.normal();
      Vec2 force;
      double torque = 0.0;
      sampledWrench(field, shape, da::Pose2(at.x(), at.y(), theta), at, 400, force, torque);
      EXPECT_LT(force.norm(), 5e-4 * scale) << name << " " << theta;
      const double predicted = speed * b.torque;
      EXPECT_NEAR(torque, predicted, 1e-3 * scale * shape.boundingRadius()) << name << " " << theta;
    }
    // Off the bisecting position the net force pushes the part back towards it.
    const da::SqueezeBalance b = da::squeezeBalance(shape, 0.3);
    const Vec2 at = q - (b.offset + 0.01) * field.normal();
    Vec2 force;
    double torque = 0.0;
    sampledWrench(field, shape, da::Pose2(at.x(), at.y(), phi + 0.3), at, 300, force, torque);
    EXPECT_GT(force.dot(field.normal()), 0.1 * scale) << name;
  }
}

TEST(UniversalPrediction, AtThePredictedPoseTheSampledFieldIsBalancedAndRestoring) {
  // The universal field sampled over the part at universalRestPose(): the radial part's net
  // force is zero with the Fermat-Weber point on the centre, the torque about the centre
  // (the uniform part's alone: the radial field has none about its centre) vanishes, and a
  // turn either way about the centre is turned back.
  const Vec2 c(0.15, 0.12), e(0.6, 0.8);
  const double speed = 0.03, delta = 0.003;
  const da::UniversalField field = da::universalField(c, speed, delta * e);
  const da::UnitRadialField radial(c, speed);
  for (const char* name : {"semicircle", "trapezium"}) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    const da::UniversalRestPose rest = da::universalRestPose(shape, c, e);
    const double scale = speed * shape.area();
    Vec2 force;
    double torque = 0.0;
    sampledWrench(radial, shape, rest.pose, c, 600, force, torque);
    EXPECT_LT(force.norm(), 5e-4 * scale) << name;  // the Fermat-Weber balance
    EXPECT_LT(std::abs(torque), 1e-3 * scale * shape.boundingRadius()) << name;
    sampledWrench(field, shape, rest.pose, c, 600, force, torque);
    const double lever = delta * shape.area() * rest.lever;  // the uniform part's torque scale
    EXPECT_LT(std::abs(torque), 0.01 * lever) << name;
    for (const double turn : {-0.3, 0.3}) {
      // Turned about the centre: the Fermat-Weber point stays on it.
      const da::Mat2 R = Eigen::Rotation2Dd(turn).toRotationMatrix();
      const Vec2 origin = c + R * (Vec2(rest.pose.x, rest.pose.y) - c);
      sampledWrench(field, shape, da::Pose2(origin.x(), origin.y(), rest.pose.yaw + turn), c, 300,
                    force, torque);
      EXPECT_LT(torque * turn, 0.0) << name << " " << turn;
      EXPECT_NEAR(torque, -lever * std::sin(turn), 0.01 * lever) << name << " " << turn;
    }
  }
}
