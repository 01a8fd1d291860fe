// Must not compile: a wall field (raised(), wallOffset(), mask()) without inner(), the field
// without its walls (issue 25: it used to fail deep inside the tick, or not at all until a
// wall design read it, with no message naming it).
#include <deltaarray/control/array_controller.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/trajectory/trajectory.hpp>
struct WallsWithoutInner {
  deltaarray::WallMask mask_{16};
  deltaarray::Vec2 velocity(int, const deltaarray::Vec2&) const { return {0.05, 0.0}; }
  bool raised(int index) const { return mask_.raised(index); }
  deltaarray::Vec2 wallOffset(int index) const { return mask_.offset(index); }
  const deltaarray::WallMask& mask() const { return mask_; }
};
int main() {
  using namespace deltaarray;
  ArrayController<HexGrid<4, 4>, TwoPhase, Ellipse, WallsWithoutInner> c(
      HexGrid<4, 4>{}, TwoPhase{}, Ellipse{}, WallsWithoutInner{});
  (void)c;
}
