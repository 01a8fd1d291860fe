// Must not compile: the square grid has no 3-phase colouring.
#include <deltaarray/deltaarray.hpp>
int main() {
  using namespace deltaarray;
  ArrayController<SquareGrid<4, 4>, ThreePhase, Ellipse, UniformField> c(
      SquareGrid<4, 4>{}, ThreePhase{}, Ellipse{}, UniformField{});
  (void)c;
}
