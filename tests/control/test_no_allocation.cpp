// The control tick is a hot path: it must not touch the heap. EIGEN_RUNTIME_NO_MALLOC is
// defined for this whole test executable, so Eigen asserts on any allocation while
// set_is_malloc_allowed(false) is in force; a global operator new counts the rest.
#include <deltaarray/deltaarray.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

namespace {
std::atomic<long> gNews{0};
}  // namespace

void* operator new(std::size_t n) {
  ++gNews;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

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

TEST(NoAllocation, TheGuardItselfWorks) {
  // If the counting operator new were not in effect, the tests above would prove nothing.
  const long before = gNews.load();
  std::string s(200, 'x');  // heap-allocated (beyond any small-string buffer)
  EXPECT_EQ(s.size(), 200u);
  EXPECT_GE(gNews.load(), before + 1);
}
