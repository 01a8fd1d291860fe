#pragma once
/// @file
/// Figures for the examples: SvgCanvas (array maps in world coordinates) and LinePlot, drawn
/// with SvgWriter's primitives (svg_writer.hpp). Tables: csv.hpp; summaries: json.hpp.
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

  void polygon(const std::vector<Vec2>& pts, const std::string& fill,
               const std::string& stroke = "#555", double strokeWidth = 1.0, double opacity = 1.0) {
    out_.path(toPx(pts), true, fill, stroke, strokeWidth, opacityAttr("fill-opacity", opacity));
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

  /// Writes the document. @throws std::runtime_error if the file cannot be written.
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

/// A line plot: several named series over shared axes, with ticks and a legend.
class LinePlot {
 public:
  LinePlot(std::string title, std::string xLabel, std::string yLabel)
      : title_(std::move(title)), xLabel_(std::move(xLabel)), yLabel_(std::move(yLabel)) {}

  /// Adds a series. @throws invalid_argument for mismatched lengths.
  void add(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
           bool markers = false) {
    DELTAARRAY_CHECK(x.size() == y.size(), "LinePlot::add: x and y lengths differ ("
                                               << x.size() << " vs " << y.size() << ")");
    series_.push_back({name, x, y, markers});
  }

  /// Shades the x interval [a, b] (e.g. a contact period).
  void shadeX(double a, double b, const std::string& color = "#f2d36b") {
    shades_.push_back({a, b, color});
  }

  std::string str(double widthPx = 640.0, double heightPx = 400.0) const {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& s : series_)
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
        x0 = std::min(x0, s.x[k]);
        x1 = std::max(x1, s.x[k]);
        y0 = std::min(y0, s.y[k]);
        y1 = std::max(y1, s.y[k]);
      }
    if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (x1 - x0 < 1e-300) x1 = x0 + 1;
    if (y1 - y0 < 1e-300) y1 = y0 + 1, y0 -= 1;
    const double pad = 0.05 * (y1 - y0);
    y0 -= pad;
    y1 += pad;
    const double L = 70, R = 150, T = 36, B = 50;
    const double W = widthPx - L - R, H = heightPx - T - B;
    auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * W; };
    auto Y = [&](double y) { return T + (y1 - y) / (y1 - y0) * H; };
    SvgWriter o(widthPx, heightPx);
    for (const auto& sh : shades_)
      o.rect(X(std::max(sh.a, x0)), T, std::max(0.0, X(std::min(sh.b, x1)) - X(std::max(sh.a, x0))),
             H, sh.color, "none", 1.0, "fill-opacity=\"0.35\"");
    o.rect(L, T, W, H, "none", "#333");
    for (int k = 0; k <= 5; ++k) {
      const double xv = x0 + (x1 - x0) * k / 5, yv = y0 + (y1 - y0) * k / 5;
      o.line(X(xv), T + H, X(xv), T + H + 5, "#333");
      o.text(X(xv), T + H + 18, tick(xv), 11, "middle");
      o.line(L - 5, Y(yv), L, Y(yv), "#333");
      o.text(L - 8, Y(yv) + 4, tick(yv), 11, "end");
    }
    o.text(L + W / 2, 22, title_, 14, "middle");
    o.text(L + W / 2, heightPx - 10, xLabel_, 12, "middle");
    o.text(16, T + H / 2, yLabel_, 12, "middle", "#222", -90.0);
    for (std::size_t s = 0; s < series_.size(); ++s) {
      const auto& se = series_[s];
      const char* c = paletteColor(static_cast<int>(s));
      std::vector<Vec2> pts;
      for (std::size_t k = 0; k < se.x.size(); ++k)
        if (std::isfinite(se.x[k]) && std::isfinite(se.y[k]))
          pts.emplace_back(X(se.x[k]), Y(se.y[k]));
      o.path(pts, false, "none", c, 1.8);
      if (se.markers)
        for (const Vec2& p : pts)
          o.circle(p.x(), p.y(), 3, c);
      const double ly = T + 14 + 18.0 * static_cast<double>(s);
      o.line(L + W + 10, ly, L + W + 30, ly, c, 2);
      o.text(L + W + 35, ly + 4, se.name, 11);
    }
    return o.str();
  }

  /// Writes the plot. @throws std::runtime_error if the file cannot be written.
  void save(const std::string& path, double widthPx = 640.0, double heightPx = 400.0) const {
    writeText(path, str(widthPx, heightPx));
  }

 private:
  static std::string tick(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
  }
  struct Series {
    std::string name;
    std::vector<double> x, y;
    bool markers;
  };
  struct Shade {
    double a, b;
    std::string color;
  };
  std::string title_, xLabel_, yLabel_;
  std::vector<Series> series_;
  std::vector<Shade> shades_;
};

}  // namespace deltaarray::io
