// The discrete squeeze function of geometry/squeeze.hpp (the field sampled at the array's
// lattice points under the part) against answers known without it: averaged over the
// lattice's offsets it is the continuum torque on any lattice, a dense lattice converges to
// the continuum, and the balanced model (lattice fixed to the line, the part at the discrete
// force balance) against a brute-force enumeration of the 8x8 array's rows.
#include <deltaarray/geometry/geometry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geometry_fixtures.hpp"
#include "test_support.hpp"

namespace squeeze_discrete_test {

namespace da = deltaarray;
using da::kPi;
using da::Vec2;

constexpr double kSpacing = 0.0375;  // the 8x8 hex array's
const double kPitch = 0.5 * std::sqrt(3.0) * kSpacing;

da::PlanarShape slab() {  // 10 x 6 cm, stable long side along the line
  return da::PlanarShape::polygon(
      da::test::polygonOf({{-0.05, -0.03}, {0.05, -0.03}, {0.05, 0.03}, {-0.05, 0.03}}), 0.01, 0.1,
      2);
}

double largestTorque(const da::PlanarShape& shape) {
  double m = 0.0;
  for (int k = 0; k < 90; ++k)
    m = std::max(m, std::abs(da::squeezeTorque(shape, k * kPi / 90)));
  return m;
}

TEST(DiscreteSqueeze, AveragedOverTheOffsetsTheCoarseArraysTorqueIsTheContinuums) {
  // The mean over a uniform offset of a lattice sum is the area integral over the cell area:
  // on the 8x8 array's own lattice (about 4 points under the slab) the mean of 48 x 48 offsets
  // is the continuum torque to the offset quadrature (well under 1 % of its largest value),
  // while one offset's torque spreads by a third of it.
  const da::PlanarShape s = slab();
  const double scale = largestTorque(s);
  for (const double a : {0.2, 0.7, 1.2}) {
    const da::DiscreteSqueezeTorque t =
        da::discreteSqueezeTorque(s, a, da::SqueezeLattice::hex(kSpacing, 0.0, 0.0, 48));
    EXPECT_NEAR(t.mean, da::squeezeTorque(s, a), 0.01 * scale) << a;
    EXPECT_GT(t.spread, 0.3 * scale) << a;
    EXPECT_LE(t.minimum, t.mean);
    EXPECT_GE(t.maximum, t.mean);
  }
}

TEST(DiscreteSqueeze, ADenseLatticeConvergesToTheContinuumAndKeepsItsRests) {
  // One offset of a lattice 60 points across the slab: the error is the outline's cells,
  // O(spacing / size) = 1/60 of the torque scale.
  const da::PlanarShape s = slab();
  const double scale = largestTorque(s);
  const da::SqueezeLattice dense = da::SqueezeLattice::hex(0.1 / 60, 0.3, 0.0, 1);
  for (const double a : {0.2, 0.7, 1.2})
    EXPECT_NEAR(da::discreteSqueezeTorque(s, a, dense).mean, da::squeezeTorque(s, a), 0.02 * scale)
        << a;
  const da::SqueezeFunction c = da::squeezeFunction(s);
  const da::SqueezeFunction d = da::discreteSqueezeFunction(s, dense, 30);
  EXPECT_DOUBLE_EQ(d.period, kPi);  // symmetry order 2
  ASSERT_EQ(d.steps(), c.steps());
  EXPECT_LT(std::abs(da::wrapAngle(d.stable[0] - c.stable[0], kPi)), 1.0 * da::kRadPerDeg);
  EXPECT_LT(std::abs(da::wrapAngle(d.unstable[0] - c.unstable[0], kPi)), 1.0 * da::kRadPerDeg);
}

// The balanced model by brute force: the array's deltas at (s (c + j / 2), j pitch - pitch / 2)
// in the line's frame (the line midway between two rows), the part at (x, y), heading alpha;
// a delta supports it if PlanarShape::contains() its body-frame position; y where the force
// across the line falls through zero nearest the continuum's position (a scan, then bisection;
// the deltas on the outline at the jump carry the share that zeroes it), the torque
// (p.x - x) V.y summed, times the cell area.
double bruteForceBalancedTorque(const da::PlanarShape& shape, double alpha, int offsets,
                                double zone) {
  const Eigen::Rotation2Dd back(-alpha);
  const double cell = kSpacing * kPitch;
  auto sum = [&](double x, double y, double& force) {
    double tau = 0.0;
    force = 0.0;
    for (int j = -8; j <= 8; ++j)
      for (int c = -8; c <= 8; ++c) {
        const Vec2 p(kSpacing * (c + 0.5 * j), kPitch * j - 0.5 * kPitch);
        if (!shape.contains(back * (p - Vec2(x, y)))) continue;
        const double v = -std::clamp(2.0 * p.y() / zone, -1.0, 1.0);
        tau += (p.x() - x) * v;
        force += v;
      }
    return tau * cell;
  };
  const int n = offsets * offsets;
  const double y0 = -da::squeezeBalance(shape, alpha).offset;  // the continuum's position
  const double h = kPitch / 16.0;
  double mean = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = (k + 0.5) / n * kSpacing;
    // The fall of the force through zero nearest y0, by steps of h outwards.
    double lo = y0, hi = y0, force = 0.0;
    for (int q = 0; q < 400; ++q) {
      const int step = q % 2 == 0 ? q / 2 : -(q + 1) / 2;
      lo = y0 + step * h;
      hi = lo + h;
      double fLo = 0.0, fHi = 0.0;
      sum(x, lo, fLo);
      sum(x, hi, fHi);
      if (fLo > 0.0 && fHi <= 0.0) break;
    }
    for (int it = 0; it < 80; ++it) {
      const double y = 0.5 * (lo + hi);
      sum(x, y, force);
      (force > 0.0 ? lo : hi) = y;
    }
    // The edge deltas at the jump carry the share that zeroes the force.
    double fLo = 0.0, fHi = 0.0;
    const double tLo = sum(x, lo, fLo), tHi = sum(x, hi, fHi);
    const double share = fLo > fHi ? fLo / (fLo - fHi) : 0.0;
    mean += tLo + share * (tHi - tLo);
  }
  return mean / n;
}

TEST(DiscreteSqueeze, TheBalancedArrayMatchesABruteForceSumAndReversesTheTrianglesTorque) {
  const da::PlanarShape tri = da::benchmarkShape("triangle");
  const da::SqueezeLattice array = da::SqueezeLattice::hexRows(kSpacing, 0.5 * kPitch, kSpacing, 3);
  const double scale = largestTorque(tri);
  for (const double deg : {-10.0, -5.0, 5.0, 10.0, 25.0}) {
    const double a = deg * da::kRadPerDeg;
    const da::DiscreteSqueezeTorque t = da::discreteSqueezeTorque(tri, a, array);
    EXPECT_NEAR(t.mean, bruteForceBalancedTorque(tri, a, 3, kSpacing), 1e-6 * scale) << deg;
    EXPECT_NEAR(t.force, 0.0, 1e-12) << deg;  // the edge deltas' share balances it
    EXPECT_GT(t.supports, 7.0) << deg;        // about 9 deltas under it
  }
  // Near side-on (0 deg) the continuum turns the triangle away from 0, the array (at these
  // 9 positions along the line) towards it: the side-on rest the experiment measured. The
  // array's torque there is several times the continuum's and of either sign by position.
  for (const double deg : {-5.0, 5.0}) {
    const double a = deg * da::kRadPerDeg;
    const double discrete = bruteForceBalancedTorque(tri, a, 3, kSpacing);
    EXPECT_LT(discrete * da::squeezeTorque(tri, a), 0.0) << deg;
    EXPECT_LT(discrete * deg, 0.0) << deg;  // restoring towards 0
  }
}

TEST(DiscreteSqueeze, BadInputIsNamed) {
  const da::PlanarShape block = da::benchmarkShape("block");
  const da::SqueezeLattice ok = da::SqueezeLattice::hex(kSpacing);
  da::test::expectInvalid([&] { da::discreteSqueezeTorque(da::benchmarkShape("disc"), 0.0, ok); },
                          "discreteSqueezeTorque: expected a polygon");
  da::test::expectInvalid([&] { da::discreteSqueezeTorque(block, da::test::kNaN, ok); },
                          "discreteSqueezeTorque");
  da::SqueezeLattice flat = ok;
  flat.b = 2.0 * flat.a;
  da::test::expectInvalid([&] { da::discreteSqueezeTorque(block, 0.0, flat); },
                          "discreteSqueezeTorque: expected a lattice basis spanning the plane");
  da::SqueezeLattice nan = ok;
  nan.a.x() = da::test::kNaN;
  da::test::expectInvalid([&] { da::discreteSqueezeFunction(block, nan); },
                          "discreteSqueezeFunction");
  da::SqueezeLattice zone = ok;
  zone.linearZone = -0.01;
  da::test::expectInvalid([&] { da::discreteSqueezeFunction(block, zone); }, "linear zone");
  da::SqueezeLattice none = ok;
  none.offsets = 0;
  da::test::expectInvalid([&] { da::discreteSqueezeFunction(block, none); },
                          "expected 1..1024 lattice offsets");
  da::SqueezeLattice tilted = da::SqueezeLattice::hexRows(kSpacing, 0.0);
  tilted.a = Vec2(kSpacing, 0.001);
  da::test::expectInvalid([&] { da::discreteSqueezeFunction(block, tilted); },
                          "a balanced lattice needs its basis vector a along the line");
  da::test::expectInvalid([&] { da::discreteSqueezeFunction(block, ok, 4); },
                          "discreteSqueezeFunction: expected at least 8 samples");
  da::test::expectInvalid([&] { da::discreteSqueezeFunction(da::benchmarkShape("disc"), ok); },
                          "discreteSqueezeFunction: the squeeze function of a circle");
}

}  // namespace squeeze_discrete_test
