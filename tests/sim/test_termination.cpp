// The stop rules (sim/termination.hpp), without an engine: each rule fires on the sample that
// breaks it, in the documented order, and only then.
#include <gtest/gtest.h>

#include <cmath>

#include "deltaarray/sim/sim.hpp"
#include "test_support.hpp"

namespace termination_test {

using namespace deltaarray;

constexpr double kR = 0.006;  // fingertip radius, m

TerminationContext onArray() {
  TerminationContext c;
  c.arrayBounds = Box2(Vec2(0.0, 0.0), Vec2(0.3, 0.3));
  c.lowestFingertipZ = 0.0;
  c.fingertipRadius = kR;
  c.maxPenetration = 0.001;
  return c;
}

ObjectSample levelAt(const Vec3& p) {
  ObjectSample s;
  s.position = p;
  return s;
}

TEST(Termination, AnOrdinarySampleGoesOn) {
  EXPECT_FALSE(checkTermination(levelAt(Vec3(0.15, 0.15, 0.011)), onArray(), {}));
  // Exactly at a threshold still goes on.
  TerminationContext c = onArray();
  c.maxPenetration = 0.75 * kR;
  EXPECT_FALSE(checkTermination(levelAt(Vec3(0.15, 0.15, -kR)), c, {}));
}

TEST(Termination, DeepPenetrationIsDivergence) {
  TerminationContext c = onArray();
  c.maxPenetration = 0.76 * kR;
  const auto t = checkTermination(levelAt(Vec3(0.15, 0.15, 0.011)), c, {});
  ASSERT_TRUE(t);
  EXPECT_EQ(t->status, RolloutStatus::kDiverged);
  EXPECT_NE(t->message.find("exceeds the bound 0.004500 m"), std::string::npos) << t->message;
  TerminationOptions loose;
  loose.maxPenetrationFraction = 0.8;
  EXPECT_FALSE(checkTermination(levelAt(Vec3(0.15, 0.15, 0.011)), c, loose));
}

TEST(Termination, LeavingTheBoundsIsLeftArray) {
  for (const Vec3& p : {Vec3(-0.001, 0.1, 0.011), Vec3(0.1, 0.301, 0.011)}) {
    const auto t = checkTermination(levelAt(p), onArray(), {});
    ASSERT_TRUE(t);
    EXPECT_EQ(t->status, RolloutStatus::kLeftArray);
  }
}

TEST(Termination, LeaningPastTheTipAngleIsTipped) {
  ObjectSample s = levelAt(Vec3(0.15, 0.15, 0.011));
  s.orientation = Eigen::AngleAxisd(kPi / 3.0 - 1e-3, Vec3::UnitX());
  EXPECT_FALSE(checkTermination(s, onArray(), {}));
  s.orientation = Eigen::AngleAxisd(kPi / 3.0 + 1e-3, Vec3::UnitY());
  const auto t = checkTermination(s, onArray(), {});
  ASSERT_TRUE(t);
  EXPECT_EQ(t->status, RolloutStatus::kTipped);
  EXPECT_EQ(t->message, "the object tipped over");
}

TEST(Termination, FallingBelowTheFingertipsIsTipped) {
  TerminationContext c = onArray();
  c.lowestFingertipZ = 0.004;
  const auto t = checkTermination(levelAt(Vec3(0.15, 0.15, 0.004 - kR - 1e-6)), c, {});
  ASSERT_TRUE(t);
  EXPECT_EQ(t->status, RolloutStatus::kTipped);
  EXPECT_EQ(t->message, "the object fell below the fingertips");
}

TEST(Termination, DivergenceIsReportedBeforeLeavingOrTipping) {
  TerminationContext c = onArray();
  c.maxPenetration = kR;
  ObjectSample s = levelAt(Vec3(0.5, 0.5, -1.0));
  s.orientation = Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitX());
  EXPECT_EQ(checkTermination(s, c, {})->status, RolloutStatus::kDiverged);
  c.maxPenetration = 0.0;
  EXPECT_EQ(checkTermination(s, c, {})->status, RolloutStatus::kLeftArray);
}

TEST(Termination, OptionsRejectWhatCannotBeAThreshold) {
  TerminationOptions o;
  o.validate();
  for (const double bad : {0.0, -0.1, kPi + 0.01, test::kNaN}) {
    o.tipAngle = bad;
    test::expectInvalid([&] { o.validate(); }, "TerminationOptions: tipAngle must be in (0, pi]");
  }
  o = TerminationOptions{};
  for (const double bad : {0.0, -1.0, test::kInf, test::kNaN}) {
    o.maxPenetrationFraction = bad;
    test::expectInvalid([&] { o.validate(); }, "maxPenetrationFraction must be finite and > 0");
  }
}

}  // namespace termination_test
