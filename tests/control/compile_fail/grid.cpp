// Must not compile: the square grid has no 3-phase colouring.
#include <deltaarray/control/array_controller.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/trajectory/trajectory.hpp>
int main() {
  using namespace deltaarray;
  ArrayController<SquareGrid<4, 4>, ThreePhase, Ellipse, UniformField> c(
      SquareGrid<4, 4>{}, ThreePhase{}, Ellipse{}, UniformField{});
  (void)c;
}
