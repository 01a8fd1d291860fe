// A downstream program: uses both grid topologies through the installed/added package.
// fwd.hpp first: its declarations must agree with the definitions that follow.
#include <deltaarray/fwd.hpp>
// clang-format off
#ifdef CONSUMER_HEADERS_IT_USES
// add_subdirectory: the targets and include paths, with the headers this program uses (an
// installed tree that lacks a header is find_package's part, which includes them all; the
// umbrella costs about 17 of this program's 22 CPU s with g++ -O3).
#include <deltaarray/control/control.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/trajectory/trajectory.hpp>
#else
#include <deltaarray/deltaarray.hpp>
#endif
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
