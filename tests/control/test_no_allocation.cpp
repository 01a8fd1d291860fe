// The control tick is a hot path: it must not touch the heap. This program is built with
// Eigen's allocation guard live in every build type (tests/common/eigen_no_malloc.hpp:
// an Eigen allocation while set_is_malloc_allowed(false) throws), and a global operator new
// counts every other allocation.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "counting_new.hpp"

using deltaarray::test::gNews;

namespace da = deltaarray;

namespace {
template <typename Controller>
void expectTickDoesNotAllocate(const Controller& c) {
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  c.setpoints(0.0, p, v);  // warm-up: any lazy static initialisation happens here
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 100; ++k) {
    c.setpoints(0.01 * k, p);
    c.setpoints(0.01 * k, p, v);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
}
}  // namespace

TEST(NoAllocation, AttractorTickOnHexAndSquare) {
  expectTickDoesNotAllocate(
      da::ArrayController<da::HexGrid<8, 8>, da::TwoPhase, da::Ellipse, da::RadialAttractor>(
          da::HexGrid<8, 8>{}, da::TwoPhase{}, da::Ellipse{},
          da::RadialAttractor(da::Vec2(0.1, 0.1))));
  expectTickDoesNotAllocate(
      da::ArrayController<da::SquareGrid<8, 8>, da::FourPhase, da::Ellipse, da::UniformField>(
          da::SquareGrid<8, 8>{}, da::FourPhase{}, da::Ellipse{}, da::UniformField{}));
}

TEST(NoAllocation, GaussianProfileTableAndWallsTick) {
  using Grid = da::HexGrid<8, 8>;
  const Grid grid;
  auto table = da::GridTableField<Grid>::sample(grid, da::RadialAttractor(da::Vec2(0.1, 0.1)));
  da::WallMask mask(Grid::kSize);
  mask.raise(3);
  expectTickDoesNotAllocate(da::ArrayController<Grid, da::ThreePhase, da::GaussianZTrajectory<10>,
                                                da::WithWalls<da::GridTableField<Grid>>>(
      grid, da::ThreePhase{}, da::GaussianZTrajectory<10>::fromEllipse(da::Ellipse{}),
      da::withWalls(table, mask)));
}

TEST(NoAllocation, TheGuardsThemselvesWork) {
  // If either guard were not in effect, the tests above would prove nothing.
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_THROW(
      {
        Eigen::MatrixXd m(20, 20);
        m.setZero();
      },
      std::logic_error);
  Eigen::internal::set_is_malloc_allowed(true);
  const long before = gNews.load();
  std::string s(200, 'x');  // heap-allocated (beyond any small-string buffer)
  EXPECT_EQ(s.size(), 200u);
  EXPECT_GE(gNews.load(), before + 1);
}

TEST(NoAllocation, FootprintActivatedTickAndObservation) {
  using Grid = da::HexGrid<8, 8>;
  da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::RadialAttractor> c(
      Grid{}, da::TwoPhase{}, da::Ellipse{}, da::RadialAttractor(da::Vec2(0.1, 0.1)));
  c.setActivation(da::FootprintActivation(da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1)));
  const da::Vec2 start = c.grid().bounds().center();
  c.observeObject(0.0, start, 0.0, true);
  da::PointMatrix p = c.makeSetpointMatrix(), v = p;
  c.setpoints(0.0, p, v);
  const long before = gNews.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 1; k < 100; ++k) {
    c.observeObject(0.05 * k, start + da::Vec2(0.0005 * k, 0.0), 0.01 * k);
    c.setpoints(0.05 * k + 0.01, p);
    c.setpoints(0.05 * k + 0.02, p, v);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(gNews.load(), before);
}
