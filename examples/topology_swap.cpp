// deltaarray-ctest:
// The same control code for two topologies: a one-word change swaps the grid.
//
// runOn<Grid>() is written once; it compiles for HexGrid and SquareGrid alike, and for the
// partitions each supports. It carries a uniform field through one gait cycle and reports
// each array's geometry and how far the fingertips of one phase group travel.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace da = deltaarray;

constexpr int kCycleSamples = 100;  // setpoints over the gait cycle

template <typename Grid, int Phases>
void runOn(const char* name, const std::string& out) {
  const Grid grid;
  da::ArrayController<Grid, da::PhasePartition<Phases>, da::Ellipse, da::UniformField> c(
      grid, da::PhasePartition<Phases>{}, da::Ellipse{},
      da::UniformField::fromAngle(da::kPi / 6, 0.05));  // 30 degrees, 0.05 m/s
  da::PointMatrix p = c.makeSetpointMatrix();
  std::vector<da::Vec2> path;
  double top = -1e9;
  for (int k = 0; k <= kCycleSamples; ++k) {
    c.setpoints(c.period() * k / double(kCycleSamples), p);
    path.emplace_back(p(0, 0), p(0, 1));
    top = std::max(top, p(0, 2));
  }
  std::printf(
      "%-12s %d phases: %3d deltas, cell area %.3g m^2, array %.3f x %.3f m, "
      "delta 0 lifts to %.4f m\n",
      name, Phases, Grid::kSize, grid.cellArea(), grid.bounds().sizes().x(),
      grid.bounds().sizes().y(), top);
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 400.0);
  da::io::drawCells(svg, grid, [&](int i) { return c.group(i) == 0 ? "#9ecae1" : "#eeeeee"; });
  svg.polyline(path, "#d62728", 2.0);
  svg.save(out + "/" + name + "_" + std::to_string(Phases) + "phase.svg");
}

namespace {

int exampleMain(int argc, char** argv) {
  const auto opt = examples::parseCommon("topology_swap", argc, argv, "out/topology_swap",
                                         "topology_swap: one control code, two grid topologies");
  runOn<da::HexGrid<8, 8>, 2>("hex8x8", opt.out);
  runOn<da::HexGrid<8, 8>, 3>("hex8x8", opt.out);
  runOn<da::SquareGrid<8, 8>, 2>("square8x8", opt.out);
  runOn<da::SquareGrid<8, 8>, 4>("square8x8", opt.out);
  std::printf("wrote SVGs to %s\n", opt.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("topology_swap", [&] { return exampleMain(argc, argv); });
}
