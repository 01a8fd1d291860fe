// CameraLoop: the camera fed the truth, its frames fused, the pose to act on; a stream that
// stops is reported.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "deltaarray/control/camera_loop.hpp"

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace camera_loop_test {

using namespace deltaarray;

Pose2 truthAt(double t) {
  return Pose2(0.05 + 0.02 * t, 0.10 - 0.01 * t, 0.3 + 0.2 * t);
}

CameraLoopOptions noiseless() {
  CameraLoopOptions o;
  o.camera.positionNoise = 1e-9;
  o.camera.headingNoise = 1e-9;
  o.estimator.positionNoise = 1e-9;
  o.estimator.headingNoise = 1e-9;
  o.hold = HoldPolicy::kPredict;
  return o;
}

TEST(CameraLoop, NothingBeforeTheFirstFrameArrivesThenThePresentPose) {
  CameraLoop loop(noiseless(), 0.01, 7);
  // 30 Hz, 50 ms latency: the frame captured at 0 arrives at 0.05.
  EXPECT_FALSE(loop.step(0.0, truthAt(0.0)));
  EXPECT_FALSE(loop.step(0.04, truthAt(0.04)));
  ASSERT_TRUE(loop.step(0.05, truthAt(0.05)));
  std::optional<Pose2> seen;
  for (int k = 6; k <= 200; ++k)
    seen = loop.step(0.01 * k, truthAt(0.01 * k));
  ASSERT_TRUE(seen);
  // Predicted through the 50 ms latency: the present pose, not the one 50 ms ago (which is
  // 1.1 mm and 0.01 rad away).
  EXPECT_LT((seen->position() - truthAt(2.0).position()).norm(), 1e-4);
  EXPECT_LT(std::abs(wrapAngle(seen->yaw - truthAt(2.0).yaw)), 2e-3);
  EXPECT_FALSE(loop.lostReason(2.0));
}

TEST(CameraLoop, AStoppedStreamIsLostWithAReason) {
  CameraLoop loop(noiseless(), 0.01, 7);
  for (int k = 0; k <= 100; ++k)
    loop.step(0.01 * k, truthAt(0.01 * k));
  const double lastCapture = loop.estimator().time();
  EXPECT_FALSE(loop.lostReason(lastCapture + 0.49));
  const auto why = loop.lostReason(lastCapture + 0.51);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("camera stream lost"), std::string::npos) << *why;
}

TEST(CameraLoop, SeededAndASlowCameraNeedsAHoldPolicy) {
  CameraLoopOptions o;
  o.hold = HoldPolicy::kPredict;
  CameraLoop a(o, 0.01, 3), b(o, 0.01, 3), c(o, 0.01, 4);
  std::optional<Pose2> pa, pb, pc;
  for (int k = 0; k <= 50; ++k) {
    pa = a.step(0.01 * k, truthAt(0.01 * k));
    pb = b.step(0.01 * k, truthAt(0.01 * k));
    pc = c.step(0.01 * k, truthAt(0.01 * k));
  }
  ASSERT_TRUE(pa && pb && pc);
  EXPECT_EQ(pa->x, pb->x);
  EXPECT_NE(pa->x, pc->x);
  CameraLoopOptions slow;
  slow.camera.rate = 10.0;  // slower than a 50 ms tick
  try {
    CameraLoop bad(slow, 0.05, 1);
    FAIL() << "expected invalid_argument";
  } catch (const invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hold"), std::string::npos) << e.what();
  }
  slow.hold = HoldPolicy::kHoldLast;
  EXPECT_NO_THROW(CameraLoop(slow, 0.05, 1));
}

}  // namespace camera_loop_test
