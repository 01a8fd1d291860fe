#pragma once
/// @file
/// Drawing an array: its cells, coloured per delta, on an SvgCanvas.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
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

/// Draws a per-delta score on @p grid's cells: white (score 0 or less) to full red (the top
/// score), and writes the positive scores of at least @p labelShare x the top one on their
/// cells with two decimals. All zero (nothing scored) draws every cell white. @p scores holds one
/// finite value per delta.
template <typename Grid>
void drawDeltaScores(SvgCanvas& canvas, const Grid& grid, const std::vector<double>& scores,
                     double labelShare = 0.25) {
  assertGridTopology<Grid>();
  DELTAARRAY_CHECK(scores.size() == std::size_t(Grid::kSize),
                   "drawDeltaScores: scores must hold one value per delta ("
                       << Grid::kSize << "), got " << scores.size());
  for (std::size_t i = 0; i < scores.size(); ++i)
    DELTAARRAY_CHECK(std::isfinite(scores[i]), "drawDeltaScores: score of delta "
                                                   << i << " must be finite, got " << scores[i]);
  checkInRange(labelShare, 0.0, 1.0, "drawDeltaScores", "labelShare");
  const double top = std::max(1e-9, *std::max_element(scores.begin(), scores.end()));
  char buf[16];
  drawCells(canvas, grid, [&](int i) {
    const double share = std::clamp(scores[std::size_t(i)] / top, 0.0, 1.0);  // colour only
    const int g = 255 - static_cast<int>(200.0 * share);
    std::snprintf(buf, sizeof buf, "#ff%02x%02x", g, g);
    return std::string(buf);
  });
  for (int i = 0; i < Grid::kSize; ++i) {
    if (scores[std::size_t(i)] < labelShare * top || scores[std::size_t(i)] <= 0.0) continue;
    std::snprintf(buf, sizeof buf, "%.2f", scores[std::size_t(i)]);
    canvas.text(grid.center(i) - Vec2(0.0, 0.004), buf, 10, "middle");
  }
}

}  // namespace deltaarray::io
