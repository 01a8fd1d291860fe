// The friction curve of FingertipContactForce (ContactModel's static and dynamic friction): a
// plate resting 0.1 mm deep on one fingertip that slides under it at a chosen speed; the
// tangential force over the normal force is mu(s) of the class documentation.

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace simbody_friction_test {

using namespace deltaarray;

// One fingertip under the plate's centre, sliding along +x at `speed` (m/s).
class SlidingTip final : public FingertipSource {
 public:
  int fingertipCount() const override { return 1; }
  void fingertips(double, PointMatrix& P, PointMatrix& V) const override {
    P.row(0) << 0.0, 0.0, -0.005 - 0.006 + 1e-4;  // 0.1 mm into the plate's bottom
    V.row(0) << speed, 0.0, 0.0;
  }
  double speed = 0.0;
};

// |tangential force| / normal force on the plate at slip speed @p speed.
double frictionRatio(const ContactModel& model, double speed) {
  const ObjectSpec plate = ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);
  SlidingTip source;
  source.speed = speed;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Body::Rigid body(
      SimTK::MassProperties(plate.mass, SimTK::Vec3(0), SimTK::Inertia(1e-4, 1e-4, 2e-4)));
  SimTK::MobilizedBody::Free object(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
  auto* contact = new simbody::FingertipContactForce(object, plate, 0.006, model, source);
  SimTK::Force::Custom(forces, contact);  // owns contact
  SimTK::State state = system.realizeTopology();
  system.realize(state, SimTK::Stage::Velocity);
  FingertipFrame frame;
  const ContactSummary s = contact->summarize(state, &frame);
  EXPECT_EQ(s.contacts, 1);
  const double fn = frame.normalForce(0);
  EXPECT_GT(fn, 0.0);
  const Vec3 f = frame.forces.row(0).transpose();
  const Vec3 n = frame.normals.row(0).transpose();
  const Vec3 ft = f - f.dot(n) * n;
  EXPECT_GT(ft.x(), 0.0);  // the plate is dragged along with the fingertip
  return ft.norm() / fn;
}

ContactModel model(double staticFriction, double dynamicFriction) {
  ContactModel m;
  m.staticFriction = staticFriction;
  m.dynamicFriction = dynamicFriction;
  return m;
}

TEST(SimbodyFriction, EqualCoefficientsAreRegularizedCoulomb) {
  const ContactModel m = model(0.6, 0.6);  // the default
  const double vtr = m.transitionVelocity;
  // mu s (2 - s) below the transition velocity, mu above.
  EXPECT_NEAR(frictionRatio(m, 0.25 * vtr), 0.6 * 0.25 * 1.75, 1e-12);
  EXPECT_NEAR(frictionRatio(m, 0.5 * vtr), 0.6 * 0.5 * 1.5, 1e-12);
  EXPECT_NEAR(frictionRatio(m, 2.0 * vtr), 0.6, 1e-12);
  EXPECT_NEAR(frictionRatio(m, 100.0 * vtr), 0.6, 1e-12);
}

TEST(SimbodyFriction, StaticAboveDynamicPeaksAtTheTransitionAndFallsToDynamic) {
  const ContactModel m = model(0.9, 0.6);
  const double vtr = m.transitionVelocity;
  EXPECT_NEAR(frictionRatio(m, 0.5 * vtr), 0.9 * 0.5 * 1.5, 1e-12);  // mu_s s (2 - s)
  EXPECT_NEAR(frictionRatio(m, vtr), 0.9, 1e-12);                    // the peak: mu_s
  EXPECT_NEAR(frictionRatio(m, 2.0 * vtr), 0.6 + 0.3 / 2.0, 1e-12);  // the excess halved
  EXPECT_NEAR(frictionRatio(m, 3.0 * vtr), 0.6 + 0.3 / 5.0, 1e-12);
  EXPECT_NEAR(frictionRatio(m, 1e3 * vtr), 0.6, 1e-6);  // slides at mu_d
  // Continuous with zero slope at s = 1: just either side, within O(ds^2) of the peak.
  const double below = frictionRatio(m, (1.0 - 1e-4) * vtr);
  const double above = frictionRatio(m, (1.0 + 1e-4) * vtr);
  EXPECT_NEAR(below, 0.9, 1e-7);
  EXPECT_NEAR(above, 0.9, 1e-7);
  EXPECT_LT(below, 0.9);
  EXPECT_LT(above, 0.9);
  // Falling all the way: a sliding plate pulls less the faster it slides.
  EXPECT_GT(frictionRatio(m, 1.5 * vtr), frictionRatio(m, 4.0 * vtr));
}

}  // namespace simbody_friction_test
