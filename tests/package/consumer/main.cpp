// A downstream program: uses both grid topologies through the installed/added package.
// fwd.hpp first: its declarations must agree with the definitions that follow.
#include <deltaarray/fwd.hpp>
// clang-format off
#include <deltaarray/deltaarray.hpp>
// clang-format on

#include <cstdio>

template <typename Grid>
int run(const char* name) {
  using namespace deltaarray;
  ArrayController<Grid, PhasePartition<2>, Ellipse, RadialAttractor> controller(
      Grid{}, PhasePartition<2>{}, Ellipse{}, RadialAttractor{Vec2(0.1, 0.1), 2.0, 2.0});
  PointMatrix setpoints = controller.makeSetpointMatrix();
  controller.setpoints(0.1, setpoints);
  std::printf("%s: %d deltas, first setpoint (%.4f, %.4f, %.4f)\n", name, Grid::kSize,
              setpoints(0, 0), setpoints(0, 1), setpoints(0, 2));
  return setpoints.allFinite() && setpoints.rows() == Grid::kSize ? 0 : 1;
}

int main() {
  return run<deltaarray::HexGrid<8, 8>>("hex 8x8") |
         run<deltaarray::SquareGrid<8, 8>>("square 8x8");
}
