// Must not compile: a "field" without velocity(int, Vec2).
#include <deltaarray/control/array_controller.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/trajectory/trajectory.hpp>
struct NotAField {
  double speed() const { return 1.0; }
};
int main() {
  using namespace deltaarray;
  ArrayController<HexGrid<4, 4>, TwoPhase, Ellipse, NotAField> c(HexGrid<4, 4>{}, TwoPhase{},
                                                                 Ellipse{}, NotAField{});
  (void)c;
}
