// Must not compile: a "trajectory" without sample(psi) / stroke().
#include <deltaarray/deltaarray.hpp>
struct NotATrajectory {
  double period() const { return 1.0; }
};
int main() {
  using namespace deltaarray;
  ArrayController<HexGrid<4, 4>, TwoPhase, NotATrajectory, UniformField> c(
      HexGrid<4, 4>{}, TwoPhase{}, NotATrajectory{}, UniformField{});
  (void)c;
}
