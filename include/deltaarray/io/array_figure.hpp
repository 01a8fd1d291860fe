#pragma once
/// @file
/// Drawing an array: its cells, coloured per delta, on an SvgCanvas.

#include <string>
#include <vector>

#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/io/svg.hpp"

namespace deltaarray::io {

/// A canvas framing @p grid's cells with a margin of @p marginM metres around them.
template <typename Grid>
SvgCanvas arrayCanvas(const Grid& grid, double widthPx = 700.0, double marginM = 0.01,
                      double extraBottomPx = 0.0) {
  assertGridTopology<Grid>();
  Box2 box = grid.bounds();
  box.min().array() -= marginM;
  box.max().array() += marginM;
  return SvgCanvas(box, widthPx, 20.0, extraBottomPx);
}

/// Draws every cell of @p grid, filled with @p fillOf(index) (an SVG colour string).
template <typename Grid, typename FillOf>
void drawCells(SvgCanvas& canvas, const Grid& grid, FillOf&& fillOf, double opacity = 1.0) {
  assertGridTopology<Grid>();
  for (int i = 0; i < Grid::kSize; ++i) {
    const auto poly = grid.cellPolygon(i);
    std::vector<Vec2> pts;
    for (int k = 0; k < Grid::kCellVertices; ++k)
      pts.push_back(poly.col(k));
    canvas.polygon(pts, fillOf(i), "#777", 0.8, opacity);
  }
}

}  // namespace deltaarray::io
