// Several parts on one array (issue 28, item 2): each delta belongs to at most one part, is
// driven by that part's field (PartFields) and follows that part's hold; deltas under no part
// park, and deltas under two are a counted conflict, never a tie broken silently.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "test_support.hpp"

namespace da = deltaarray;

namespace part_activation_test {

using Grid = da::HexGrid<8, 8>;
using Fields = da::PartFields<da::UniformField>;
using MultiController = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, Fields>;
using PlainController = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField>;

constexpr int kNone = da::FootprintActivation::kNoPart;
constexpr int kConflict = da::FootprintActivation::kConflict;

// A plate two spacings square: it covers about four delta centres.
const da::ObjectSpec kPlate = da::ObjectSpec::cuboid(0.07, 0.07, 0.01, 0.05);
const da::Ellipse kGait({0.008, 0.004, 0.5});

da::UniformField fieldOf(int part) {
  return part == 0 ? da::UniformField::fromAngle(0.4, 0.05)
                   : da::UniformField::fromAngle(2.5, 0.03);
}

MultiController twoParts(const da::FootprintActivationOptions& options = {}) {
  MultiController c(Grid{}, da::TwoPhase{}, kGait, Fields({fieldOf(0), fieldOf(1)}, Grid::kSize));
  c.setActivation(da::FootprintActivation({kPlate, kPlate}, options));
  return c;
}

PlainController plainOf(int part) {
  return PlainController(Grid{}, da::TwoPhase{}, kGait, fieldOf(part));
}

bool under(const Grid& grid, int i, const da::Pose2& pose, double margin = 0.0) {
  return kPlate.footprintSignedDistance(pose.position(), pose.yaw, grid.center(i)) >= margin;
}

// A pose at fractions (fx, fy) of the array's extent.
da::Pose2 at(const Grid& grid, double fx, double fy, double yaw) {
  const da::Box2 b = grid.bounds();
  return da::Pose2(b.min().x() + fx * (b.max().x() - b.min().x()),
                   b.min().y() + fy * (b.max().y() - b.min().y()), yaw);
}

TEST(PartActivation, EachDeltaRunsItsOwnersFieldAndTheOthersPark) {
  MultiController c = twoParts();
  const Grid& grid = c.grid();
  const std::array<da::Pose2, 2> poses{at(grid, 0.25, 0.3, 0.2), at(grid, 0.75, 0.7, -0.4)};
  const da::PartsObservation seen = c.observeParts(0.0, poses, true);
  EXPECT_EQ(seen.conflicts, 0);
  EXPECT_EQ(seen.uncovered, 0);
  const PlainController plain[2] = {plainOf(0), plainOf(1)};
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  std::array<int, 2> owned{0, 0};
  std::array<da::PointMatrix, 2> pk{p, p}, vk{p, p};
  for (double t : {0.0, 0.13, 0.77}) {
    const da::TickReport r = c.setpoints(t, p, v);
    for (std::size_t k = 0; k < 2; ++k)
      plain[k].setpoints(t, pk[k], vk[k]);
    owned = {0, 0};
    for (int i = 0; i < Grid::kSize; ++i) {
      const bool a = under(grid, i, poses[0]), b = under(grid, i, poses[1]);
      ASSERT_FALSE(a && b) << i;  // far apart
      const int part = a ? 0 : b ? 1 : kNone;
      EXPECT_EQ(c.activation().owner(i), part) << i;
      EXPECT_EQ(c.activation().claim(i), part) << i;
      EXPECT_EQ(c.field().owner(i), part) << i;
      if (part == kNone) {
        EXPECT_EQ(p.row(i), (c.restPoint(i) - da::Vec3(0, 0, 0.010)).transpose()) << i;
        EXPECT_EQ(v.row(i).norm(), 0.0) << i;
        continue;
      }
      const auto k = static_cast<std::size_t>(part);
      ++owned[k];
      // Exactly the one-part controller of that part's field, without activation.
      EXPECT_EQ(p.row(i), pk[k].row(i)) << i;
      EXPECT_EQ(v.row(i), vk[k].row(i)) << i;
    }
    EXPECT_EQ(r.parked, Grid::kSize - owned[0] - owned[1]);
    EXPECT_EQ(r.conflicts, 0);
  }
  EXPECT_GE(owned[0], 2);
  EXPECT_GE(owned[1], 2);
  EXPECT_EQ(c.activation().covered(0), owned[0]);
  EXPECT_EQ(c.activation().covered(1), owned[1]);
  EXPECT_EQ(c.activation().partStatus(0), da::PartStatus::kCarried);
}

TEST(PartActivation, ADeltaUnderTwoFootprintsParksAndIsCounted) {
  MultiController c = twoParts();
  const Grid& grid = c.grid();
  // One spacing apart: the plates overlap by a spacing, some centres lie under both.
  const da::Pose2 a = at(grid, 0.5, 0.5, 0.0);
  const da::Pose2 b(a.x + grid.spacing(), a.y, 0.0);
  const std::array<da::Pose2, 2> poses{a, b};
  int both = 0, one = 0;
  for (int i = 0; i < Grid::kSize; ++i) {
    both += under(grid, i, a) && under(grid, i, b);
    one += under(grid, i, a) != under(grid, i, b);
  }
  ASSERT_GT(both, 0);
  ASSERT_GT(one, 0);
  const da::PartsObservation seen = c.observeParts(0.0, poses, true);
  EXPECT_EQ(seen.conflicts, both);
  EXPECT_EQ(c.activation().conflicts(), both);
  da::PointMatrix p = c.makeSetpointMatrix();
  const da::TickReport r = c.setpoints(0.2, p);
  EXPECT_EQ(r.conflicts, both);
  EXPECT_EQ(r.parked, Grid::kSize - one);  // the conflicts park
  for (int i = 0; i < Grid::kSize; ++i) {
    const bool ua = under(grid, i, a), ub = under(grid, i, b);
    if (ua && ub) {
      EXPECT_EQ(c.activation().claim(i), kConflict) << i;
      EXPECT_TRUE(c.activation().conflicted(i)) << i;
      EXPECT_EQ(c.activation().owner(i), kNone) << i;
      EXPECT_EQ(c.activationWeight(i, 0.2), 0.0) << i;
    } else {
      EXPECT_FALSE(c.activation().conflicted(i)) << i;
      EXPECT_EQ(c.activation().owner(i), ua ? 0 : ub ? 1 : kNone) << i;
    }
  }
  // Each part's count includes its conflicts: what it covers, not what it owns.
  EXPECT_EQ(c.activation().covered(0) + c.activation().covered(1), one + 2 * both);
}

TEST(PartActivation, APartOffTheArrayIsThatPartsStatusNotAnError) {
  MultiController c = twoParts();
  const da::Pose2 on = at(c.grid(), 0.5, 0.5, 0.0);
  const std::array<da::Pose2, 2> poses{on, da::Pose2(2.0, 2.0, 0.0)};
  const da::PartsObservation seen = c.observeParts(0.0, poses, true);
  EXPECT_EQ(seen.uncovered, 1);
  EXPECT_EQ(c.activation().partStatus(0), da::PartStatus::kCarried);
  EXPECT_EQ(c.activation().partStatus(1), da::PartStatus::kUncovered);
  EXPECT_EQ(c.activation().covered(1), 0);
  int owned = 0;
  for (int i = 0; i < Grid::kSize; ++i) {
    EXPECT_NE(c.activation().owner(i), 1) << i;
    owned += c.activation().owner(i) == 0;
  }
  EXPECT_GE(owned, 2);  // part 0 is carried on
}

// Part 0 leaves its deltas and part 1, half a spacing behind it, arrives on them while they
// still blend out of part 0's gait: each delta's setpoint is continuous in time (sampled
// densely, and across every observation), and a delta changes hands only parked.
TEST(PartActivation, ADeltaChangesHandsThroughItsParkingPointContinuously) {
  da::FootprintActivationOptions options;
  options.blendTime = 0.3;
  MultiController c = twoParts(options);
  const Grid& grid = c.grid();
  const double s = grid.spacing();
  const da::Pose2 home = at(grid, 0.5, 0.5, 0.0);
  // Both move up at 5 spacings/s from t = 0.2 s, part 1 2.5 spacings behind part 0 (half a
  // spacing between the two-spacing plates: no conflict): part 0 for 3 spacings, part 1 onto
  // home. A delta part 0's trailing edge leaves is claimed by part 1 0.1 s later, a third of
  // the way through its blend out.
  auto poseAt = [&](double t) {
    const double run = 5.0 * s * std::max(0.0, t - 0.2);
    return std::array<da::Pose2, 2>{
        da::Pose2(home.x, home.y + std::min(run, 3.0 * s), 0.0),
        da::Pose2(home.x, home.y - 2.5 * s + std::min(run, 2.5 * s), 0.0)};
  };
  constexpr double kTick = 0.02, kSample = 0.001;
  c.observeParts(0.0, poseAt(0.0), true);
  std::vector<int> firstOwner(Grid::kSize), lastOwner(Grid::kSize);
  for (int i = 0; i < Grid::kSize; ++i)
    firstOwner[static_cast<std::size_t>(i)] = c.activation().owner(i);
  da::PointMatrix p = c.makeSetpointMatrix(), before = p, previous = p, v = p;
  c.setpoints(kTick - kSample, previous);  // the sample before the first below
  double worstStep = 0.0, fastest = 0.0;
  int handovers = 0, conflicts = 0, waited = 0;
  for (double t = kTick; t < 2.5; t += kTick) {
    c.setpoints(t, before);
    std::vector<int> owners(Grid::kSize);
    std::vector<double> weights(Grid::kSize);
    for (int i = 0; i < Grid::kSize; ++i) {
      owners[static_cast<std::size_t>(i)] = c.activation().owner(i);
      weights[static_cast<std::size_t>(i)] = c.activationWeight(i, t);
    }
    conflicts += c.observeParts(t, poseAt(t)).conflicts;
    for (int i = 0; i < Grid::kSize; ++i)  // claimed by part 1, still blending out of part 0's
      waited += c.activation().claim(i) == 1 && c.activation().owner(i) == 0;
    c.setpoints(t, p);
    EXPECT_EQ(p, before) << "the observation at t " << t << " moved a setpoint";
    for (int i = 0; i < Grid::kSize; ++i) {
      const int was = owners[static_cast<std::size_t>(i)], now = c.activation().owner(i);
      if (was == now) continue;
      EXPECT_EQ(weights[static_cast<std::size_t>(i)], 0.0)
          << "delta " << i << " changed hands from " << was << " to " << now << " at t " << t
          << " while in a gait";
      if (was >= 0 && now >= 0) ++handovers;
    }
    // Densely between observations: no jump (a gait-to-parking step is ~1 cm).
    for (double u = t; u < t + kTick - 1e-12; u += kSample) {
      c.setpoints(u, p, v);
      worstStep = std::max(worstStep, (p - previous).cwiseAbs().maxCoeff());
      fastest = std::max(fastest, v.cwiseAbs().maxCoeff());
      previous = p;
    }
  }
  for (int i = 0; i < Grid::kSize; ++i)
    lastOwner[static_cast<std::size_t>(i)] = c.activation().owner(i);
  EXPECT_EQ(conflicts, 0);
  // The deltas under home went from part 0 to part 1.
  int passed = 0;
  for (int i = 0; i < Grid::kSize; ++i) {
    if (!under(grid, i, home)) continue;
    EXPECT_EQ(firstOwner[static_cast<std::size_t>(i)], 0) << i;
    EXPECT_EQ(lastOwner[static_cast<std::size_t>(i)], 1) << i;
    ++passed;
  }
  EXPECT_GE(passed, 2);
  EXPECT_GT(waited, 0);     // the case this test is for happened
  EXPECT_GT(handovers, 0);  // from part 0 to part 1 at one observation: parked (checked above)
  // A step within one sample is bounded by the fastest setpoint speed seen (about 0.1 m/s).
  EXPECT_LT(fastest, 0.5);
  EXPECT_LT(worstStep, 2.0 * fastest * kSample);
}

TEST(PartActivation, OnePartHoldsWhileTheOtherRunsItsGait) {
  MultiController c = twoParts();
  const Grid& grid = c.grid();
  const std::array<da::Pose2, 2> poses{at(grid, 0.25, 0.3, 0.0), at(grid, 0.75, 0.7, 0.0)};
  c.observeParts(0.0, poses, true);
  c.holdPart(0, 0.0, true, true);
  EXPECT_TRUE(c.partHolding(0));
  EXPECT_FALSE(c.partHolding(1));
  EXPECT_FALSE(c.holding());  // the controller's own hold is not part 0's
  EXPECT_EQ(c.partHoldWeight(0, 0.1), 1.0);
  EXPECT_EQ(c.partHoldWeight(1, 0.1), 0.0);
  const PlainController gait = plainOf(1);
  da::PointMatrix p = c.makeSetpointMatrix(), v = p, pg = p, vg = p;
  int held = 0, running = 0;
  for (double t : {0.1, 0.37}) {
    const da::TickReport r = c.setpoints(t, p, v);
    gait.setpoints(t, pg, vg);
    held = running = 0;
    for (int i = 0; i < Grid::kSize; ++i) {
      const int owner = c.activation().owner(i);
      if (owner == 0) {
        ++held;
        EXPECT_EQ(p.row(i), (c.restPoint(i) + da::Vec3(0, 0, c.holdHeight())).transpose()) << i;
        EXPECT_EQ(v.row(i).norm(), 0.0) << i;
      } else if (owner == 1) {
        ++running;
        EXPECT_EQ(p.row(i), pg.row(i)) << i;
        EXPECT_EQ(v.row(i), vg.row(i)) << i;
      }
    }
    EXPECT_EQ(r.held, held);
  }
  EXPECT_GE(held, 2);
  EXPECT_GE(running, 2);
  // hold() holds every part.
  c.hold(0.4, true, true);
  EXPECT_TRUE(c.partHolding(1));
}

TEST(PartActivation, EachPoseFeedbackDecidesItsOwnPartsHold) {
  using Law = da::PoseFeedback;
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PartFields<Law>>;
  const Grid grid;
  const da::Pose2 goal0 = at(grid, 0.25, 0.3, 0.1), goal1 = at(grid, 0.75, 0.7, -0.2);
  Controller c(grid, da::TwoPhase{}, kGait,
               da::PartFields<Law>({Law(goal0, 0.05, 0.05), Law(goal1, 0.05, 0.05)}, Grid::kSize));
  c.setActivation(da::FootprintActivation({kPlate, kPlate}, {}));
  // Part 0 at its goal, part 1 a spacing off its goal.
  const std::array<da::Pose2, 2> poses{goal0, da::Pose2(goal1.x - grid.spacing(), goal1.y, 0.0)};
  for (int k = 0; k < 2; ++k)
    c.field().part(k).measure(poses[static_cast<std::size_t>(k)]);
  ASSERT_TRUE(c.field().part(0).holding());
  ASSERT_FALSE(c.field().part(1).holding());
  c.observeParts(0.0, poses, true);
  EXPECT_TRUE(c.partHolding(0));
  EXPECT_FALSE(c.partHolding(1));
  da::PointMatrix p = c.makeSetpointMatrix();
  c.setpoints(0.3, p);
  int held = 0, moving = 0;
  for (int i = 0; i < Grid::kSize; ++i) {
    const int owner = c.activation().owner(i);
    const double dz = p(i, 2) - c.restPoint(i).z();
    if (owner == 0) {
      held += dz == c.holdHeight();
    } else if (owner == 1) {
      const da::Vec2 asked = c.field().part(1).velocity(i, c.center(i));
      EXPECT_EQ(c.field().velocity(i, c.center(i)), asked) << i;
      EXPECT_GT(asked.norm(), 0.0) << i;
      moving += (p.row(i).head<2>() - c.restPoint(i).head<2>().transpose()).norm() > 0.0;
    } else {
      EXPECT_EQ(c.field().velocity(i, c.center(i)), da::Vec2::Zero()) << i;  // unowned: zero
    }
  }
  EXPECT_GE(held, 2);
  EXPECT_GE(moving, 1);
}

TEST(PartActivation, OneFieldThatHoldsHoldsEveryPartAsObserveObjectDoes) {
  using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PoseFeedback>;
  const Grid grid;
  const da::Pose2 goal = at(grid, 0.5, 0.5, 0.2);
  Controller c(grid, da::TwoPhase{}, kGait, da::PoseFeedback(goal, 0.05, 0.05));
  c.setActivation(da::FootprintActivation({kPlate}, {}));
  c.field().measure(goal);
  ASSERT_TRUE(c.field().holding());
  const std::array<da::Pose2, 1> poses{goal};
  c.observeParts(0.0, poses, true);
  EXPECT_TRUE(c.holding());
  EXPECT_TRUE(c.partHolding(0));
  EXPECT_EQ(c.partHoldWeight(0, 0.1), 1.0);
}

// One part through the multi-part path (PartFields of one field, observeParts) is the one-part
// controller (observeObject), bit for bit, through blends, conflicts aside, and a hold.
TEST(PartActivation, OnePartThroughTheMultiPartPathIsTheOnePartController) {
  da::FootprintActivationOptions options;
  options.margin = -0.005;
  options.blendTime = 0.3;
  using OneController =
      da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::PartFields<da::UniformField>>;
  OneController multi(Grid{}, da::TwoPhase{}, kGait,
                      da::PartFields<da::UniformField>({fieldOf(0)}, Grid::kSize));
  multi.setActivation(da::FootprintActivation({kPlate}, options));
  PlainController one = plainOf(0);
  one.setActivation(da::FootprintActivation(kPlate, options));
  const da::Pose2 start = at(one.grid(), 0.5, 0.5, 0.3);
  da::PointMatrix p1 = one.makeSetpointMatrix(), v1 = p1, p2 = p1, v2 = p1;
  for (int k = 0; k < 200; ++k) {
    const double t = 0.02 * k;
    const std::array<da::Pose2, 1> pose{da::Pose2(start.x + 0.03 * std::sin(0.8 * t),
                                                  start.y + 0.02 * std::sin(1.1 * t),
                                                  start.yaw + 0.5 * std::sin(0.4 * t))};
    one.observeObject(t, pose[0].position(), pose[0].yaw, k == 0);
    multi.observeParts(t, pose, k == 0);
    if (k == 80 || k == 140) {
      one.hold(t, k == 80);
      multi.hold(t, k == 80);
    }
    const da::TickReport r1 = one.setpoints(t + 0.007, p1, v1);
    const da::TickReport r2 = multi.setpoints(t + 0.007, p2, v2);
    ASSERT_EQ(p1, p2) << "t " << t;
    ASSERT_EQ(v1, v2) << "t " << t;
    EXPECT_EQ(r1.parked, r2.parked);
    EXPECT_EQ(r1.blending, r2.blending);
    EXPECT_EQ(r1.held, r2.held);
  }
}

TEST(PartActivation, RejectsBadInput) {
  MultiController c = twoParts();
  const da::Pose2 on = at(c.grid(), 0.5, 0.5, 0.0);
  const std::array<da::Pose2, 1> onePose{on};
  da::test::expectInvalid([&] { c.observeParts(0.0, onePose); },
                          "FootprintActivation::observeParts: expected 2 poses (one per part), "
                          "got 1");
  const std::array<da::Pose2, 2> nan{on, da::Pose2(da::test::kNaN, 0.0, 0.0)};
  da::test::expectInvalid([&] { c.observeParts(0.0, nan); },
                          "FootprintActivation::observeParts: part pose must be finite");
  da::test::expectInvalid([&] { c.observeObject(0.0, on.position(), 0.0); },
                          "FootprintActivation::observe: expected one part, got 2");
  da::test::expectInvalid([&] { c.holdPart(2, 0.0, true); }, "ArrayController::holdPart: part");
  // An activation for another number of parts than the field has.
  da::test::expectInvalid([&] { c.setActivation(da::FootprintActivation(kPlate)); },
                          "ArrayController::setActivation: expected an activation of 2 parts");
  MultiController none(Grid{}, da::TwoPhase{}, kGait,
                       Fields({fieldOf(0), fieldOf(1)}, Grid::kSize));
  const std::array<da::Pose2, 2> two{on, on};
  da::test::expectInvalid([&] { none.observeParts(0.0, two); },
                          "ArrayController::observeParts: expected footprint activation");
  da::test::expectInvalid([&] { Fields({}, Grid::kSize); },
                          "PartFields: expected at least one field");
  da::test::expectInvalid([&] { da::FootprintActivation(std::vector<da::ObjectSpec>{}, {}); },
                          "FootprintActivation: expected at least one part");
  // A bad observation changes nothing.
  const std::array<da::Pose2, 2> good{at(c.grid(), 0.25, 0.3, 0.0), at(c.grid(), 0.75, 0.7, 0.0)};
  c.observeParts(0.0, good, true);
  da::PointMatrix p0 = c.makeSetpointMatrix(), p1 = p0;
  c.setpoints(0.5, p0);
  EXPECT_THROW(c.observeParts(0.1, nan), da::invalid_argument);
  c.setpoints(0.5, p1);
  EXPECT_EQ(p0, p1);
}

}  // namespace part_activation_test
