// The force element reuses the contact summary of a state it has just evaluated when its
// fingertip source has a revision (FingertipSource::revision(), issue 16 part 2). These tests
// guard what that reuse must never do: hand back a summary for fingertips that have moved.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <optional>

#include "test_support.hpp"

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace simbody_summary_reuse_test {

using namespace deltaarray;
using deltaarray::test::FakeController;
using deltaarray::test::nineCellSquare;
using deltaarray::test::worldOf;

using Grid = HexGrid<8, 8>;

// Every fingertip still at its cell centre, at the height *z (m).
FakeController<Grid> liftedFingertips(const Grid& grid, std::shared_ptr<double> z) {
  return FakeController<Grid>(grid, [=](double, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << grid.center(i).x(), grid.center(i).y(), *z;
      V.row(i).setZero();
    }
  });
}

TEST(SimbodySummaryReuse, ASummaryFollowsTheControllerAfterInvalidation) {
  const Grid grid(0.0375);
  auto z = std::make_shared<double>(0.0);
  FakeController<Grid> ctrl = liftedFingertips(grid, z);
  simbody::ArraySimulator<FakeController<Grid>> sim(ctrl, worldOf(nineCellSquare(grid)));
  ObjectStart start;
  start.position = grid.bounds().center();
  const SimTK::State state =
      sim.engine().makeState(sim.startState(start));  // bottom on the fingertip tops
  const ContactSummary before = sim.engine().contactSummary(state);
  EXPECT_EQ(sim.engine().contactSummary(state).maxPenetration,
            before.maxPenetration);  // same state
  // The same state after the fingertips rose 0.5 mm: 0.5 mm deeper, a larger force.
  *z = 5e-4;
  sim.invalidateFingertipCache();
  const ContactSummary after = sim.engine().contactSummary(state);
  EXPECT_GT(after.contacts, 0);
  EXPECT_NEAR(after.maxPenetration, before.maxPenetration + 5e-4, 1e-9);
  EXPECT_GT(after.normalForce, before.normalForce + 1.0);
  // And back: the summary of the first fingertips again, bit for bit.
  *z = 0.0;
  sim.invalidateFingertipCache();
  EXPECT_EQ(sim.engine().contactSummary(state).normalForce, before.normalForce);
}

// A source without a revision (the default): nothing is reused, whatever the state.
class MovingSource final : public FingertipSource {
 public:
  explicit MovingSource(const Grid& grid) : grid_(grid) {}
  int fingertipCount() const override { return Grid::kSize; }
  void fingertips(double, PointMatrix& P, PointMatrix& V) const override {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << grid_.center(i).x(), grid_.center(i).y(), z;
      V.row(i).setZero();
    }
  }
  double z = 0.0;  // m

 private:
  Grid grid_;
};

TEST(SimbodySummaryReuse, ASourceWithoutRevisionIsAskedEveryTime) {
  const Grid grid(0.0375);
  const ObjectSpec plate = nineCellSquare(grid);
  MovingSource source(grid);
  EXPECT_FALSE(static_cast<const FingertipSource&>(source).revision().has_value());
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Body::Rigid body(
      SimTK::MassProperties(plate.mass, SimTK::Vec3(0), SimTK::Inertia(1e-4, 1e-4, 2e-4)));
  SimTK::MobilizedBody::Free object(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
  auto* contact = new simbody::FingertipContactForce(object, plate, 0.006, {}, source);
  SimTK::Force::Custom(forces, contact);  // owns contact
  SimTK::State state = system.realizeTopology();
  const Vec2 c = grid.bounds().center();
  // Bottom 0.1 mm into fingertips of radius 6 mm at z = 0.
  object.setQToFitTranslation(state, SimTK::Vec3(c.x(), c.y(), 0.006 + 0.005 - 1e-4));
  system.realize(state, SimTK::Stage::Velocity);
  const ContactSummary low = contact->summarize(state);
  source.z = 2e-4;
  const ContactSummary high = contact->summarize(state);
  EXPECT_GT(low.contacts, 0);
  EXPECT_NEAR(low.maxPenetration, 1e-4, 1e-9);
  EXPECT_NEAR(high.maxPenetration, 3e-4, 1e-9);
}

}  // namespace simbody_summary_reuse_test
