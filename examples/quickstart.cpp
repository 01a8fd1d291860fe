// deltaarray-ctest:
// Quick start: an 8 x 8 hexagonal delta array driven by a radial attractor (paper Sec. VI).
//
// Prints a few fingertip setpoints and draws the array: the phase groups of the 2-, 3- and
// 4-phase gaits (the paper's Fig. 2) and the attractor's field arrows over the 2-phase groups
// (Fig. 7, left).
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

#include "common/cli.hpp"

namespace da = deltaarray;

namespace {

const char* kGroupFill[] = {"#9ecae1", "#fdae6b", "#a1d99b", "#dadaeb"};

template <int Phases>
void drawPartition(const da::HexGrid8x8& grid, const std::string& path) {
  const da::PhasePartition<Phases> partition;
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 420.0, 0.01, 24.0);
  da::io::drawCells(svg, grid, [&](int i) { return kGroupFill[partition.group(grid, i)]; });
  for (int i = 0; i < grid.size(); ++i)
    svg.text(grid.center(i) - da::Vec2(0, 0.004), std::to_string(partition.group(grid, i)), 11,
             "middle");
  svg.textPx(da::Vec2(svg.width() / 2, svg.height() - 8), std::to_string(Phases) + "-phase gait",
             14, "middle");
  svg.save(path);
}

int exampleMain(int argc, char** argv) {
  const auto opt =
      examples::parseCommon("quickstart", argc, argv, "out/quickstart",
                            "quickstart: an 8x8 hex delta array with a radial attractor");
  using Grid = da::HexGrid8x8;
  const Grid grid;  // 37.5 mm spacing, as the published hardware
  const da::Vec2 goal = grid.center(grid.index(5, 5));

  // Everything the controller is made of is a type: swap any of them at compile time. The
  // type, ArrayController<Grid, TwoPhase, Ellipse, RadialAttractor>, is deduced.
  // The gait: an ellipse of half-amplitudes d1 = 8 mm, d2 = 4 mm, 0.5 s a cycle; the
  // attractor's gains kx = ky = 2 1/s.
  da::ArrayController controller(grid, da::TwoPhase{}, da::Ellipse({0.008, 0.004, 0.5}),
                                 da::RadialAttractor(goal, 2.0, 2.0));

  da::PointMatrix setpoints = controller.makeSetpointMatrix();
  const auto report = controller.setpoints(0.1, setpoints);
  std::printf("8x8 hex array, radial attractor at (%.4f, %.4f) m, 2-phase ellipse gait\n", goal.x(),
              goal.y());
  std::printf("setpoints at t = 0.1 s (%d clamped):\n", report.clamped);
  for (int i : {0, 1, 8, 27, 63})  // a corner, its neighbours, near the middle, the far corner
    std::printf("  delta %2d (row %d, col %d): (%+.5f, %+.5f, %+.5f) m\n", i, grid.rowCol(i).row,
                grid.rowCol(i).col, setpoints(i, 0), setpoints(i, 1), setpoints(i, 2));

  drawPartition<2>(grid, opt.out + "/phases_2.svg");
  drawPartition<3>(grid, opt.out + "/phases_3.svg");
  drawPartition<4>(grid, opt.out + "/phases_4.svg");

  // The field: one arrow per delta, the longest 0.8 spacings long.
  double vmax = 0.0;
  for (int i = 0; i < grid.size(); ++i)
    vmax = std::max(vmax, controller.field().velocity(i, grid.center(i)).norm());
  const double arrowScale = 0.8 * grid.spacing() / vmax;
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 560.0, 0.012);
  da::io::drawCells(
      svg, grid, [&](int i) { return kGroupFill[controller.group(i)]; }, 0.6);
  da::io::CsvWriter csv({"delta", "row", "col", "x", "y", "vx", "vy", "group", "sx", "sy", "sz"});
  for (int i = 0; i < grid.size(); ++i) {
    const da::Vec2 c = grid.center(i);
    const da::Vec2 v = controller.field().velocity(i, c);
    svg.arrow(c, c + arrowScale * v, "#333", 1.4);
    csv.row({double(i), double(grid.rowCol(i).row), double(grid.rowCol(i).col), c.x(), c.y(), v.x(),
             v.y(), double(controller.group(i)), setpoints(i, 0), setpoints(i, 1),
             setpoints(i, 2)});
  }
  svg.circle(goal, 0.003, "#d62728");
  svg.save(opt.out + "/attractor_field.svg");
  csv.save(opt.out + "/attractor_field.csv");
  std::printf("wrote %s/{phases_2,phases_3,phases_4,attractor_field}.svg and attractor_field.csv\n",
              opt.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("quickstart", [&] { return exampleMain(argc, argv); });
}
