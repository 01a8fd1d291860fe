// Must not compile: a "workspace" from before the clamp derivative joined the contract: it
// clamps, but has no clampVelocity(int, Vec3, Vec3).
#include <deltaarray/control/array_controller.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/trajectory/trajectory.hpp>
struct OldWorkspace {
  double maxStroke(int, const deltaarray::Vec2&) const { return 0.01; }
  bool clamp(int, deltaarray::Vec3&) const { return false; }
};
int main() {
  using namespace deltaarray;
  ArrayController<HexGrid<4, 4>, TwoPhase, Ellipse, UniformField, OldWorkspace> c(
      HexGrid<4, 4>{}, TwoPhase{}, Ellipse{}, UniformField{}, OldWorkspace{}, ControllerOptions{});
  (void)c;
}
