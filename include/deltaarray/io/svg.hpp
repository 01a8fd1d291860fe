#pragma once
/// @file
/// Figures for the examples: SvgCanvas (array maps in world coordinates), drawn with
/// SvgWriter's primitives (svg_writer.hpp). Charts: plot.hpp; tables: csv.hpp; summaries:
/// json.hpp.
///
/// Not a plotting library: just enough to draw the paper's kinds of figures from examples
/// without a dependency. Nothing here is used on a hot path.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/io/svg_writer.hpp"

namespace deltaarray::io {

/// An SVG canvas drawing in world coordinates (m, y up) mapped to pixels with equal aspect;
/// the primitives are SvgWriter's.
class SvgCanvas {
 public:
  /// @param world the region to show; @param widthPx image width; margin in pixels.
  /// @throws invalid_argument for an empty region or non-positive sizes.
  SvgCanvas(const Box2& world, double widthPx = 800.0, double marginPx = 40.0,
            double extraBottomPx = 0.0)
      : world_(checkedWorld(world)),
        margin_(marginPx),
        scale_((checkedWidth(widthPx, marginPx) - 2 * marginPx) / world.sizes().x()),
        out_(widthPx, world.sizes().y() * scale_ + 2 * marginPx + extraBottomPx) {}

  double width() const { return out_.width(); }
  double height() const { return out_.height(); }
  /// Pixels per metre.
  double scale() const { return scale_; }

  /// Pixel position of world point @p p.
  Vec2 px(const Vec2& p) const {
    return {margin_ + (p.x() - world_.min().x()) * scale_,
            margin_ + (world_.max().y() - p.y()) * scale_};
  }

  /// A closed polygon; @p dash an SVG dash pattern for its outline ("6,4"), empty: solid.
  void polygon(const std::vector<Vec2>& pts, const std::string& fill,
               const std::string& stroke = "#555", double strokeWidth = 1.0, double opacity = 1.0,
               const std::string& dash = "") {
    out_.path(toPx(pts), true, fill, stroke, strokeWidth,
              opacityAttr("fill-opacity", opacity) +
                  (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\""));
  }

  /// A circle of radius @p radius metres (at least half a pixel).
  void circle(const Vec2& c, double radius, const std::string& fill,
              const std::string& stroke = "none", double opacity = 1.0) {
    const Vec2 p = px(c);
    out_.circle(p.x(), p.y(), std::max(radius * scale_, 0.5), fill, stroke, 1.0,
                opacityAttr("fill-opacity", opacity));
  }

  void line(const Vec2& a, const Vec2& b, const std::string& stroke, double width = 1.0,
            const std::string& dash = "") {
    const Vec2 pa = px(a), pb = px(b);
    out_.line(pa.x(), pa.y(), pb.x(), pb.y(), stroke, width,
              dash.empty() ? "" : "stroke-dasharray=\"" + dash + "\"");
  }

  /// An arrow from @p a to @p b (world) with a head scaled to the stroke width.
  void arrow(const Vec2& a, const Vec2& b, const std::string& stroke, double width = 1.5) {
    const Vec2 pa = px(a), pb = px(b);
    out_.arrow(pa.x(), pa.y(), pb.x(), pb.y(), stroke, width);
  }

  void polyline(const std::vector<Vec2>& pts, const std::string& stroke, double width = 1.5,
                double opacity = 1.0) {
    out_.path(toPx(pts), false, "none", stroke, width, opacityAttr("stroke-opacity", opacity));
  }

  /// Text at world point @p p (anchor: start, middle, end).
  void text(const Vec2& p, const std::string& s, double sizePx = 12.0,
            const std::string& anchor = "start", const std::string& fill = "#222") {
    textPx(px(p), s, sizePx, anchor, fill);
  }

  /// Text at pixel position @p p.
  void textPx(const Vec2& p, const std::string& s, double sizePx = 12.0,
              const std::string& anchor = "start", const std::string& fill = "#222") {
    out_.text(p.x(), p.y(), s, sizePx, anchor, fill);
  }

  /// The complete SVG document.
  std::string str() const { return out_.str(); }

  /// Writes the document, all or nothing (SvgWriter::save()).
  /// @throws io_error naming the path if the file cannot be written.
  void save(const std::string& path) const { out_.save(path); }

 private:
  static const Box2& checkedWorld(const Box2& world) {
    DELTAARRAY_CHECK(!world.isEmpty() && world.sizes().minCoeff() > 0.0,
                     "SvgCanvas: world region must have positive width and height");
    return world;
  }
  static double checkedWidth(double widthPx, double marginPx) {
    checkPositive(widthPx, "SvgCanvas", "widthPx");
    checkNonNegative(marginPx, "SvgCanvas", "marginPx");
    DELTAARRAY_CHECK(widthPx > 2 * marginPx, "SvgCanvas: widthPx "
                                                 << widthPx << " leaves no room inside margins of "
                                                 << marginPx << " px");
    return widthPx;
  }
  static std::string opacityAttr(const char* name, double opacity) {
    if (opacity == 1.0) return "";
    std::ostringstream a;
    a << name << "=\"" << opacity << '"';
    return a.str();
  }
  std::vector<Vec2> toPx(const std::vector<Vec2>& pts) const {
    std::vector<Vec2> out;
    out.reserve(pts.size());
    for (const Vec2& p : pts)
      out.push_back(px(p));
    return out;
  }

  Box2 world_;
  double margin_, scale_;
  SvgWriter out_;
};

}  // namespace deltaarray::io
