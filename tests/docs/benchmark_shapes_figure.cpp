/// @file
/// benchmark_shapes_figure: draws the ten benchmark shapes (geometry/benchmark_shapes.hpp),
/// each on the 8 x 8 hexagonal array at 37.5 mm spacing, centred on the array at heading 0,
/// with its centroid (the body origin) marked: docs/figures/shapes/benchmark_shapes.svg.
///
/// Usage: benchmark_shapes_figure OUT.svg. ctest runs it into the build tree and compares the
/// result with the committed figure (docs.benchmark_shapes_figure), so the figure cannot drift
/// from the shapes.

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "deltaarray/geometry/geometry.hpp"
#include "deltaarray/grid/hex_grid.hpp"
#include "deltaarray/io/svg.hpp"

namespace da = deltaarray;

namespace {

constexpr int kColumns = 5;
constexpr double kGapM = 0.02;     // between panels
constexpr double kLabelM = 0.035;  // below each panel, for its name

std::vector<da::Vec2> pointsOf(const da::Polygon2& polygon, const da::Vec2& offset) {
  std::vector<da::Vec2> out;
  for (Eigen::Index k = 0; k < polygon.cols(); ++k)
    out.push_back(polygon.col(k) + offset);
  return out;
}

// One colour a shape: io's palette has eight, the set ten.
const char* fillOf(int index) {
  static const char* kExtra[] = {"#bcbd22", "#7f7f7f"};
  return index < 8 ? da::io::paletteColor(index) : kExtra[(index - 8) % 2];
}

std::string labelOf(const char* name, const da::PlanarShape& shape) {
  const std::string symmetry = shape.hasContinuousSymmetry()
                                   ? std::string("continuous")
                                   : std::to_string(shape.symmetryOrder()) + "-fold";
  return std::string(name) + " (" + symmetry + ")";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: benchmark_shapes_figure OUT.svg\n";
    return 2;
  }
  try {
    const da::HexGrid<8, 8> grid(0.0375);
    const da::Box2 array = grid.bounds();
    const da::Vec2 panel = array.sizes() + da::Vec2(kGapM, kGapM + kLabelM);
    const int rows = (static_cast<int>(da::benchmarkShapeNames().size()) + kColumns - 1) / kColumns;
    const da::Box2 world(da::Vec2::Zero(), da::Vec2(kColumns * panel.x(), rows * panel.y()));
    da::io::SvgCanvas canvas(world, 1500.0, 20.0);
    int index = 0;
    for (const char* name : da::benchmarkShapeNames()) {
      const int row = index / kColumns;
      const int column = index % kColumns;
      // Panel corner: the array's lower left cell corner, rows from the top down.
      const da::Vec2 corner(column * panel.x() + 0.5 * kGapM,
                            (rows - 1 - row) * panel.y() + kLabelM + 0.5 * kGapM);
      const da::Vec2 offset = corner - array.min();
      for (int i = 0; i < da::HexGrid<8, 8>::kSize; ++i)
        canvas.polygon(pointsOf(grid.cellPolygon(i), offset), "#f2f2f2", "#bbbbbb", 0.6);
      const da::PlanarShape shape = da::benchmarkShape(name);
      const da::Vec2 centre = array.center() + offset;
      canvas.polygon(pointsOf(shape.outline(), centre), fillOf(index), "#333333", 1.2, 0.55);
      canvas.circle(centre, 0.0025, "#222222");
      canvas.text(da::Vec2(centre.x(), corner.y() - 0.6 * kLabelM), labelOf(name, shape), 16.0,
                  "middle");
      ++index;
    }
    canvas.save(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "benchmark_shapes_figure: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
