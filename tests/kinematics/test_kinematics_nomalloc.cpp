// Proof that the array-wide hot calls never touch the heap: Eigen's own allocation guard
// (EIGEN_RUNTIME_NO_MALLOC, defined for this whole program, before any Eigen header) and a
// count of every global operator new in this program.
//
// Eigen's guard is an eigen_assert, which NDEBUG (Release) compiles out; CMake force-includes
// tests/common/eigen_no_malloc.hpp into this program, which keeps it on (it throws).

#include <Eigen/Core>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <deltaarray/kinematics/kinematics.hpp>

#include "counting_new.hpp"

namespace {

using deltaarray::PointMatrix;
using deltaarray::Vec2;
using deltaarray::Vec3;

using deltaarray::test::allocationsDuring;

PointMatrix restPoints() {
  PointMatrix rest(64, 3);
  for (int i = 0; i < 64; ++i)
    rest.row(i) << 0.0375 * (i % 8), 0.0325 * (i / 8), 0.0;
  return rest;
}

template <typename Robot>
class NoAllocation : public ::testing::Test {};
using Robots = ::testing::Types<deltaarray::RotaryDelta, deltaarray::LinearDelta>;
struct RobotNames {
  template <typename T>
  static std::string GetName(int) {
    return T::kName;
  }
};
TYPED_TEST_SUITE(NoAllocation, Robots, RobotNames);

TYPED_TEST(NoAllocation, ArrayInverseForwardVelocityAndCheckedInverse) {
  const TypeParam robot;
  const auto array = deltaarray::ArrayKinematics<TypeParam>::fromRestPoints(
      robot, restPoints(), deltaarray::paperZDefects(64, 0.004, 3));
  PointMatrix setpoints = restPoints();
  setpoints.col(2).array() += 0.002;
  setpoints(7, 0) += 1.0;  // one unreachable delta: the failure path must not allocate either
  PointMatrix q = array.makeJointMatrix();
  PointMatrix tips = array.makePointMatrix();
  deltaarray::ReachVector status = array.makeStatus();
  int failed = -1, failedFk = -1;
  const long n = allocationsDuring([&] {
    failed = array.inverse(setpoints, q, status);
    failedFk = array.forward(q, tips, status);
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(failed, 1);
  EXPECT_EQ(failedFk, 0);
  PointMatrix velocities = PointMatrix::Constant(64, 3, 0.01), qdot = q;
  EXPECT_EQ(allocationsDuring([&] { array.inverseVelocity(setpoints, velocities, qdot, status); }),
            0);
  setpoints(7, 0) -= 1.0;
  EXPECT_EQ(allocationsDuring([&] { array.inverseChecked(setpoints, q); }), 0);
  EXPECT_LT((tips.row(8) - setpoints.row(8)).norm(), 1e-12);
}

TYPED_TEST(NoAllocation, RobotWorkspaceClampAndStroke) {
  const TypeParam robot;
  const deltaarray::RobotWorkspace<TypeParam> ws(robot, 64);
  double s = 0.0;
  int clamped = 0;
  const long n = allocationsDuring([&] {
    for (int i = 0; i < 64; ++i) {
      s += ws.maxStroke(i, Vec2(std::cos(i), std::sin(i)));
      Vec3 p(0.1 * std::cos(i), 0.1 * std::sin(i), 0.001);
      clamped += ws.clamp(i, p) ? 1 : 0;
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_GT(s, 0.0);
  EXPECT_EQ(clamped, 64);
}

TEST(NoAllocationGuard, CountsAllocations) {
  // The counter itself works: a heap allocation is seen.
  EXPECT_GE(allocationsDuring([] { std::vector<int> v(100, 1); }), 1);
  // And Eigen's guard is live (it throws) even in Release.
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_THROW(
      {
        Eigen::MatrixXd m(10, 10);
        m.setZero();
      },
      std::logic_error);
  Eigen::internal::set_is_malloc_allowed(true);
}

}  // namespace
