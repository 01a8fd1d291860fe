// Must not compile: a "trajectory" without sample(psi) / stroke().
#include <deltaarray/control/array_controller.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/trajectory/trajectory.hpp>
struct NotATrajectory {
  double period() const { return 1.0; }
};
int main() {
  using namespace deltaarray;
  ArrayController<HexGrid<4, 4>, TwoPhase, NotATrajectory, UniformField> c(
      HexGrid<4, 4>{}, TwoPhase{}, NotATrajectory{}, UniformField{});
  (void)c;
}
