// A batched field's velocities() against its per-point velocity(), bit for bit, the sign of a
// zero included (issue 25, D4: Eigen 3.4's pnegate is 0 - x for AVX and AVX-512 packets, so
// RadialAttractor::velocities() gave +0 where velocity() gives -0). Compiled in test_field
// for the build's instruction set, and again on its own with -mavx2 and -mavx512f -mfma
// (test_field_avx2, test_field_avx512: tests/field/CMakeLists.txt), where the packets are 4
// and 8 doubles wide.
#include <deltaarray/field/field.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

namespace batched_field_bits {

namespace da = deltaarray;
using da::Vec2;

// Whether a and b have the same bits.
bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(BatchedFieldBits, RadialAttractorVelocitiesHaveTheScalarBitsAndSignsOfZero) {
  std::string isa = "scalar";
  if (da::detail::simd::kWidth > 1) isa = std::to_string(da::detail::simd::kWidth) + " wide";
  const Vec2 c(0.03, -0.02);
  const da::RadialAttractor field(c, 2.0, 3.0);
  // At the centre velocity() is -(k (p - c)) = -(+0) = -0 in both components.
  EXPECT_TRUE(std::signbit(field.velocity(0, c).x()));
  EXPECT_TRUE(std::signbit(field.velocity(0, c).y()));
  // 21 points (whole packets of 2, 4 and 8 and a tail): on the centre, on one of its axes,
  // and either side of it.
  constexpr int n = 21;
  Eigen::ArrayX2d p(n, 2), out(n, 2);
  for (int i = 0; i < n; ++i) {
    const double dx = (i % 3 == 0) ? 0.0 : 0.001 * (i - 10);
    const double dy = (i % 4 == 0) ? 0.0 : -0.002 * (i - 7);
    p(i, 0) = c.x() + dx;
    p(i, 1) = c.y() + dy;
  }
  int negativeZeros = 0;
  field.velocities(0, p, out);
  for (int i = 0; i < n; ++i) {
    const Vec2 expected = field.velocity(i, Vec2(p(i, 0), p(i, 1)));
    for (int k = 0; k < 2; ++k) {
      EXPECT_TRUE(sameBits(out(i, k), expected(k)))
          << isa << ": point " << i << " component " << k << ": got " << out(i, k) << " (sign "
          << std::signbit(out(i, k)) << "), expected " << expected(k) << " (sign "
          << std::signbit(expected(k)) << ")";
      if (expected(k) == 0.0 && std::signbit(expected(k))) ++negativeZeros;
    }
  }
  EXPECT_GE(negativeZeros, 10);  // the case is exercised, in packet lanes and in the tail
}

}  // namespace batched_field_bits
