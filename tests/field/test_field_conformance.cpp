// One conformance suite for every VelocityField model (the contract in
// deltaarray/field/field_traits.hpp): finite velocities over the whole array, no side
// effects, each model's documented law, its finite-difference Jacobian in the position and
// its saturation bound, and consistent walls.
#include <deltaarray/control/feedback.hpp>
#include <deltaarray/control/pose_feedback.hpp>
#include <deltaarray/core/random.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/grid/grid.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "test_support.hpp"

namespace da = deltaarray;
using da::Mat2;
using da::Vec2;

namespace field_conformance {

using Grid = da::HexGrid<8, 8>;
using Table = da::GridTableField<Grid>;
using Sum = da::SumField<da::UniformField, da::RadialAttractor>;
using Scaled = da::ScaledField<da::RadialAttractor>;
using Walled = da::WithWalls<da::RadialAttractor>;

// Each model: a typical instance, its documented law V(index, p), the law's Jacobian dV/dp
// and the bound of |V| (infinity when unbounded).
template <typename F>
struct Case;
template <>
struct Case<da::UniformField> {
  static da::UniformField make() { return da::UniformField(Vec2(0.03, -0.04)); }
  static Vec2 law(const da::UniformField& f, int, const Vec2&) { return f.velocity(); }
  static Mat2 jacobian(const da::UniformField&, const Vec2&) { return Mat2::Zero(); }
  static double maxSpeed(const da::UniformField& f) { return f.velocity().norm(); }
};
template <>
struct Case<da::RadialAttractor> {
  static da::RadialAttractor make() { return da::RadialAttractor(Vec2(0.11, 0.09), 2.5, 0.7); }
  // V = -K (p - p_e), K = diag(kx, ky) (paper Sec. VI).
  static Vec2 law(const da::RadialAttractor& f, int, const Vec2& p) {
    return Vec2(-f.gains().x() * (p.x() - f.center().x()),
                -f.gains().y() * (p.y() - f.center().y()));
  }
  static Mat2 jacobian(const da::RadialAttractor& f, const Vec2&) {
    return -f.gains().asDiagonal().toDenseMatrix();
  }
  static double maxSpeed(const da::RadialAttractor&) {
    return std::numeric_limits<double>::infinity();
  }
};
template <>
struct Case<Table> {
  static Table make() {
    Table t;
    da::Rng rng(5);
    for (int i = 0; i < Grid::kSize; ++i)
      t.set(i, Vec2(0.05 * rng.normal(), 0.05 * rng.normal()));
    return t;
  }
  // Entry (row, col) belongs to delta row * Cols + col, whatever the position.
  static Vec2 law(const Table& f, int i, const Vec2&) { return f.table().row(i).transpose(); }
  static Mat2 jacobian(const Table&, const Vec2&) { return Mat2::Zero(); }
  static double maxSpeed(const Table& f) { return f.table().rowwise().norm().maxCoeff(); }
};
template <>
struct Case<Sum> {
  static Sum make() {
    return da::sum(Case<da::UniformField>::make(), Case<da::RadialAttractor>::make());
  }
  static Vec2 law(const Sum& f, int i, const Vec2& p) {
    return Case<da::UniformField>::law(f.first(), i, p) +
           Case<da::RadialAttractor>::law(f.second(), i, p);
  }
  static Mat2 jacobian(const Sum& f, const Vec2& p) {
    return Case<da::UniformField>::jacobian(f.first(), p) +
           Case<da::RadialAttractor>::jacobian(f.second(), p);
  }
  static double maxSpeed(const Sum&) { return std::numeric_limits<double>::infinity(); }
};
template <>
struct Case<Scaled> {
  static Scaled make() { return da::scaled(Case<da::RadialAttractor>::make(), -0.4); }
  static Vec2 law(const Scaled& f, int i, const Vec2& p) {
    return f.factor() * Case<da::RadialAttractor>::law(f.inner(), i, p);
  }
  static Mat2 jacobian(const Scaled& f, const Vec2& p) {
    return f.factor() * Case<da::RadialAttractor>::jacobian(f.inner(), p);
  }
  static double maxSpeed(const Scaled&) { return std::numeric_limits<double>::infinity(); }
};
template <>
struct Case<Walled> {
  static Walled make() {
    const Grid grid;
    da::WallMask mask =
        da::WallMask::fromCells(grid, grid.lineOfCells(Vec2(0.0, 0.1), Vec2(0.3, 0.1)));
    mask.raise(3, Vec2(0.002, -0.001));
    return da::withWalls(Case<da::RadialAttractor>::make(), mask);
  }
  // Wall deltas leave the gait, but the field still answers for them.
  static Vec2 law(const Walled& f, int i, const Vec2& p) {
    return Case<da::RadialAttractor>::law(f.inner(), i, p);
  }
  static Mat2 jacobian(const Walled& f, const Vec2& p) {
    return Case<da::RadialAttractor>::jacobian(f.inner(), p);
  }
  static double maxSpeed(const Walled&) { return std::numeric_limits<double>::infinity(); }
};
template <>
struct Case<da::PositionFeedback> {
  static da::PositionFeedback make() {
    da::PositionFeedback f(Vec2(0.12, 0.1), 3.0, 0.05);
    f.measure(Vec2(0.02, 0.03));  // far from the goal: the cap is active
    return f;
  }
  // The same command K (goal - p_measured), capped, at every delta and position.
  static Vec2 law(const da::PositionFeedback& f, int, const Vec2&) {
    return f.commandFor(Vec2(0.02, 0.03));
  }
  static Mat2 jacobian(const da::PositionFeedback&, const Vec2&) { return Mat2::Zero(); }
  static double maxSpeed(const da::PositionFeedback& f) { return f.maxSpeed(); }
};

template <>
struct Case<da::TwistField> {
  static da::TwistField make() { return da::TwistField(Vec2(0.01, -0.02), 0.3, Vec2(0.1, 0.12)); }
  // A rigid planar twist: V = v + omega x (p - c).
  static Vec2 law(const da::TwistField& f, int, const Vec2& p) {
    const Vec2 r = p - f.center();
    return f.velocity() + f.omega() * Vec2(-r.y(), r.x());
  }
  static Mat2 jacobian(const da::TwistField& f, const Vec2&) {
    return (Mat2() << 0.0, -f.omega(), f.omega(), 0.0).finished();
  }
  static double maxSpeed(const da::TwistField&) { return std::numeric_limits<double>::infinity(); }
};
template <>
struct Case<da::PoseFeedback> {
  static da::PoseFeedback make() {
    da::PoseFeedback f(da::Pose2(0.15, 0.12, 1.0), 0.05, 0.07);
    f.measure(da::Pose2(0.08, 0.1, -0.5));  // far in position and heading: both caps act
    return f;
  }
  // The command twist about the measured centre, its lever arm capped at the footprint
  // radius R: V = v + omega x r, r = (p - c) min(1, R / |p - c|).
  static Vec2 arm(const da::PoseFeedback& f, const Vec2& p) {
    const Vec2 d = p - f.center();
    return d.norm() > f.footprintRadius() ? Vec2(d * (f.footprintRadius() / d.norm())) : d;
  }
  static Vec2 law(const da::PoseFeedback& f, int, const Vec2& p) {
    const Vec2 r = arm(f, p);
    return f.command().v + f.command().omega * Vec2(-r.y(), r.x());
  }
  static Mat2 jacobian(const da::PoseFeedback& f, const Vec2& p) {
    const Vec2 d = p - f.center();
    const Mat2 cross = (Mat2() << 0.0, -f.command().omega, f.command().omega, 0.0).finished();
    if (d.norm() <= f.footprintRadius()) return cross;
    const Vec2 u = d.normalized();  // d(R d / |d|)/dp = R / |d| (I - u u^T)
    return cross * (f.footprintRadius() / d.norm()) * (Mat2::Identity() - u * u.transpose());
  }
  static double maxSpeed(const da::PoseFeedback& f) { return f.maxSpeed(); }
};

using Probed = da::ProbedField<da::PoseFeedback>;
template <>
struct Case<Probed> {
  static Probed make() {
    da::ProbeOptions o;
    o.amplitude = 0.01;
    o.seed = 3;
    Probed f(Case<da::PoseFeedback>::make(), o);
    f.setTime(1.3);
    return f;
  }
  // The wrapped law plus the delta's probe, constant in the position.
  static Vec2 law(const Probed& f, int i, const Vec2& p) {
    return Case<da::PoseFeedback>::law(f.inner(), i, p) + f.offset(i);
  }
  static Mat2 jacobian(const Probed& f, const Vec2& p) {
    return Case<da::PoseFeedback>::jacobian(f.inner(), p);
  }
  static double maxSpeed(const Probed& f) { return f.inner().maxSpeed() + f.options().amplitude; }
};

// The fields of sensorless orienting (field/squeeze.hpp, issue 30).
template <>
struct Case<da::SqueezeField> {
  // A linear zone 40 mm wide, so the law is Lipschitz and the Jacobian defined off its edges.
  static da::SqueezeField make() {
    return da::SqueezeField(Vec2(0.14, 0.11), Vec2(0.8, 0.3), 0.03, 0.04);
  }
  // V = -speed clamp(2 d / w, -1, 1) n, d = n . (p - q), n the direction turned +90 deg.
  static Vec2 law(const da::SqueezeField&, int, const Vec2& p) {
    const Vec2 u = Vec2(0.8, 0.3).normalized();
    const Vec2 n(-u.y(), u.x());
    const double d = n.dot(p - Vec2(0.14, 0.11));
    return -0.03 * std::clamp(2.0 * d / 0.04, -1.0, 1.0) * n;
  }
  static Mat2 jacobian(const da::SqueezeField& f, const Vec2& p) {
    if (std::abs(f.signedDistance(p)) >= 0.5 * f.linearZone()) return Mat2::Zero();
    return -f.speed() * (2.0 / f.linearZone()) * f.normal() * f.normal().transpose();
  }
  static double maxSpeed(const da::SqueezeField& f) { return f.speed(); }
};
template <>
struct Case<da::UnitRadialField> {
  static da::UnitRadialField make() { return da::UnitRadialField(Vec2(0.13, 0.12), 0.025, 0.03); }
  // V = -speed (p - c) / max(|p - c|, r0).
  static Vec2 law(const da::UnitRadialField& f, int, const Vec2& p) {
    const Vec2 d = p - f.center();
    return -f.speed() * d / std::max(d.norm(), f.coreRadius());
  }
  static Mat2 jacobian(const da::UnitRadialField& f, const Vec2& p) {
    const Vec2 d = p - f.center();
    if (d.norm() <= f.coreRadius()) return -f.speed() / f.coreRadius() * Mat2::Identity();
    const Vec2 u = d.normalized();
    return -f.speed() / d.norm() * (Mat2::Identity() - u * u.transpose());
  }
  static double maxSpeed(const da::UnitRadialField& f) { return f.speed(); }
};
using Universal = da::UniversalField;
template <>
struct Case<Universal> {
  // A core of 30 mm (so the finite differences stay off the centre's 1 / r curvature).
  static Universal make() {
    return da::universalField(Vec2(0.13, 0.12), 0.025, Vec2(0.002, -0.001), 0.03);
  }
  static Vec2 law(const Universal& f, int i, const Vec2& p) {
    return Case<da::UnitRadialField>::law(f.first(), i, p) + f.second().velocity();
  }
  static Mat2 jacobian(const Universal& f, const Vec2& p) {
    return Case<da::UnitRadialField>::jacobian(f.first(), p);
  }
  static double maxSpeed(const Universal& f) {
    return f.first().speed() + f.second().velocity().norm();
  }
};
using Schedule = da::FieldSchedule<da::SqueezeField>;
template <>
struct Case<Schedule> {
  // Three squeezes of 2 s; at 2.5 s the second (60 deg) runs.
  static Schedule make() {
    Schedule s = da::squeezeSchedule({0.0, da::kPi / 3.0, 2.0}, 2.0, Vec2(0.15, 0.12), 0.03, 0.02);
    s.setTime(2.5);
    return s;
  }
  static Vec2 law(const Schedule&, int, const Vec2& p) {
    const Vec2 n(-std::sin(da::kPi / 3.0), std::cos(da::kPi / 3.0));
    const double d = n.dot(p - Vec2(0.15, 0.12));
    return -0.03 * std::clamp(2.0 * d / 0.02, -1.0, 1.0) * n;
  }
  static Mat2 jacobian(const Schedule& f, const Vec2& p) {
    return Case<da::SqueezeField>::jacobian(f.stage(1).field, p);
  }
  static double maxSpeed(const Schedule& f) { return f.stage(1).field.speed(); }
};

}  // namespace field_conformance

template <typename F>
class FieldConformance : public ::testing::Test {
 protected:
  using Case = field_conformance::Case<F>;
  const field_conformance::Grid grid;
  const F field = Case::make();
};

using FieldTypes =
    ::testing::Types<da::UniformField, da::RadialAttractor, field_conformance::Table,
                     field_conformance::Sum, field_conformance::Scaled, field_conformance::Walled,
                     da::PositionFeedback, da::TwistField, da::PoseFeedback,
                     field_conformance::Probed, da::SqueezeField, da::UnitRadialField,
                     field_conformance::Universal, field_conformance::Schedule>;
TYPED_TEST_SUITE(FieldConformance, FieldTypes);

TYPED_TEST(FieldConformance, SatisfiesTheFieldTrait) {
  static_assert(da::is_velocity_field_v<TypeParam>);
  da::assertVelocityField<TypeParam>();
#ifdef __cpp_concepts
  static_assert(da::concepts::VelocityField<TypeParam>);
#endif
  static_assert(!da::is_velocity_field_v<int>);
}

TYPED_TEST(FieldConformance, FiniteAndFollowingItsLawOverTheWholeArray) {
  da::Rng rng(2);
  const da::Box2 box = this->grid.bounds();
  for (int i = 0; i < field_conformance::Grid::kSize; ++i) {
    const Vec2 c = this->grid.center(i);
    const Vec2 r(rng.uniform(box.min().x(), box.max().x()),
                 rng.uniform(box.min().y(), box.max().y()));
    for (const Vec2& p : {c, r}) {
      const Vec2 v = this->field.velocity(i, p);
      ASSERT_TRUE(v.allFinite()) << "delta " << i;
      EXPECT_EQ(this->field.velocity(i, p), v);  // no side effects
      const Vec2 law = TestFixture::Case::law(this->field, i, p);
      EXPECT_LT((v - law).norm(), 1e-15 + 1e-13 * law.norm())
          << "delta " << i << " at " << p.transpose();
      EXPECT_LE(v.norm(), TestFixture::Case::maxSpeed(this->field) * (1 + 1e-12));
    }
  }
}

TYPED_TEST(FieldConformance, JacobianInThePositionMatchesFiniteDifferences) {
  // Central differences: truncation ~ h^2 |d3V| (the pose feedback's lever arm bends beyond
  // the footprint radius), rounding ~ 1e-16 |V| / h; h = 1e-6 keeps both under 1e-10.
  const double h = 1e-6;
  for (int i = 0; i < field_conformance::Grid::kSize; i += 5) {
    const Vec2 c = this->grid.center(i);
    const Mat2 J = TestFixture::Case::jacobian(this->field, c);
    Mat2 fd;
    for (int k = 0; k < 2; ++k) {
      const Vec2 e = h * Vec2::Unit(k);
      fd.col(k) = (this->field.velocity(i, c + e) - this->field.velocity(i, c - e)) / (2 * h);
    }
    EXPECT_LT((fd - J).cwiseAbs().maxCoeff(), 1e-9) << "delta " << i << "\n" << fd << "\nvs\n" << J;
  }
}

TYPED_TEST(FieldConformance, WallsAreConsistentWhereTheFieldHasThem) {
  if constexpr (da::has_walls_v<TypeParam>) {
    // The whole wall-field API the controller and the wall designs use (issue 25).
    static_assert(da::is_wall_field_v<TypeParam>);
#ifdef __cpp_concepts
    static_assert(da::concepts::WallField<TypeParam>);
#endif
    int raised = 0;
    for (int i = 0; i < field_conformance::Grid::kSize; ++i) {
      EXPECT_TRUE(this->field.wallOffset(i).allFinite());
      if (this->field.raised(i)) {
        ++raised;
      } else {
        EXPECT_EQ(this->field.wallOffset(i), Vec2::Zero()) << "delta " << i;
      }
    }
    EXPECT_EQ(raised, this->field.mask().count());
    EXPECT_GT(raised, 1);
  } else {
    static_assert(!da::has_walls_v<TypeParam> && !da::is_wall_field_v<TypeParam>);
  }
}

namespace field_conformance {
// The fields whose batched velocities() the library provides (the rest take the per-point
// fallback of fieldVelocities).
template <typename F>
constexpr bool kBatched =
    !std::is_same_v<F, da::PositionFeedback> && !std::is_same_v<F, da::PoseFeedback>;
}  // namespace field_conformance

TYPED_TEST(FieldConformance, BatchedVelocitiesEqualVelocityRowByRowBitForBit) {
  static_assert(da::has_batch_velocities_v<TypeParam> == field_conformance::kBatched<TypeParam>);
  constexpr int kSize = field_conformance::Grid::kSize;
  da::Rng rng(4);
  const da::Box2 box = this->grid.bounds();
  Eigen::ArrayX2d points(kSize, 2);
  for (int i = 0; i < kSize; ++i) {
    // Odd rows at the delta centres, even rows anywhere over the array.
    const Vec2 p = i % 2 ? this->grid.center(i)
                         : Vec2(rng.uniform(box.min().x(), box.max().x()),
                                rng.uniform(box.min().y(), box.max().y()));
    points.row(i) = p.transpose().array();
  }
  // Blocks of every length that leaves a SIMD tail, at several starts, up to the whole array.
  int checked = 0;
  for (int n : {1, 2, 3, 5, 7, 16, 31, kSize}) {
    for (int first = 0; first + n <= kSize; first += std::max(n, 9)) {
      Eigen::ArrayX2d out = Eigen::ArrayX2d::Constant(n, 2, -7.0);
      da::fieldVelocities(this->field, first, points.middleRows(first, n), out);
      for (int k = 0; k < n; ++k) {
        const int i = first + k;
        const Vec2 v = this->field.velocity(i, Vec2(points(i, 0), points(i, 1)));
        // Bit for bit, but where the build contracts multiply-adds (test_support.hpp): then
        // to a few ulp of 1 m/s, above every term of these fields.
        const double scale = 1.0 + v.norm();
        EXPECT_TRUE(da::test::sameUpToContraction(out(k, 0), v.x(), scale))
            << "delta " << i << ", block " << first << "+" << n;
        EXPECT_TRUE(da::test::sameUpToContraction(out(k, 1), v.y(), scale))
            << "delta " << i << ", block " << first << "+" << n;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 4 * kSize);
  // Blocks of different sizes are bad input.
  Eigen::ArrayX2d wrong(3, 2);
  da::test::expectInvalid([&] { da::fieldVelocities(this->field, 0, points.topRows(4), wrong); },
                          "as many rows");
}

TEST(BatchedVelocities, CompositionsOfBatchedAndPerPointFieldsBeyondOneChunk) {
  // A sum of a batched and a per-point field, scaled, over more rows than SumField's stack
  // chunk (64): each row as velocity() gives it.
  const da::PoseFeedback pose = field_conformance::Case<da::PoseFeedback>::make();
  const auto f =
      da::scaled(da::sum(da::TwistField(Vec2(0.01, -0.02), 0.3, Vec2(0.1, 0.12)), pose), -1.5);
  static_assert(da::has_batch_velocities_v<decltype(f)>);
  static_assert(!da::has_batch_velocities_v<da::PoseFeedback>);
  const int n = 150;
  Eigen::ArrayX2d points(n, 2), out(n, 2);
  da::Rng rng(8);
  for (int k = 0; k < n; ++k)
    points.row(k) << rng.uniform(-0.1, 0.4), rng.uniform(-0.1, 0.4);
  da::fieldVelocities(f, 5, points, out);
  for (int k = 0; k < n; ++k) {
    const Vec2 v = f.velocity(5 + k, Vec2(points(k, 0), points(k, 1)));
    EXPECT_TRUE(da::test::sameUpToContraction(out(k, 0), v.x(), 1.0 + v.norm())) << k;
    EXPECT_TRUE(da::test::sameUpToContraction(out(k, 1), v.y(), 1.0 + v.norm())) << k;
  }
}

TEST(BatchedVelocities, TableRowsOutsideTheArrayAreRejected) {
  const field_conformance::Table table = field_conformance::Case<field_conformance::Table>::make();
  Eigen::ArrayX2d points = Eigen::ArrayX2d::Zero(10, 2), out(10, 2);
  da::test::expectInvalid([&] { table.velocities(60, points, out); }, "GridTableField::velocities");
  da::test::expectInvalid([&] { table.velocities(-1, points, out); }, "GridTableField::velocities");
  table.velocities(54, points, out);  // rows 54 .. 63: the last ten
  EXPECT_EQ(Vec2(out.row(9).transpose()), table.velocity(63, Vec2::Zero()));
}
