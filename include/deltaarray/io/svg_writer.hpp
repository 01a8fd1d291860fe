#pragma once
/// @file
/// SvgWriter: SVG primitives in pixel coordinates, the one place deltaarray writes SVG markup.
/// Multi-panel figures use it directly; SvgCanvas (svg.hpp), LinePlot and BarPlot (plot.hpp)
/// draw through it.
///
/// Not a plotting library: just enough to draw the paper's kinds of figures from examples
/// without a dependency. Nothing here is used on a hot path.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/io/text_file.hpp"

namespace deltaarray::io {

/// A colour from a categorical palette (index wraps).
inline const char* paletteColor(int i) {
  static const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                  "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return kColors[((i % 8) + 8) % 8];
}

/// Escapes text for an SVG/XML text node or attribute.
inline std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Builds an SVG document from primitives in pixel coordinates (origin top left, y down).
///
/// Strings passed as text are escaped; colours and styles are inserted verbatim (pass CSS
/// colours such as "#1f77b4" or "none").
class SvgWriter {
 public:
  /// @param width, height canvas size in px (> 0).
  /// @throws invalid_argument unless both sizes are finite and > 0.
  SvgWriter(double width, double height) : width_(width), height_(height) {
    checkPositive(width, "SvgWriter", "width (px)");
    checkPositive(height, "SvgWriter", "height (px)");
  }

  double width() const { return width_; }
  double height() const { return height_; }

  /// Axis-aligned rectangle with top-left corner (x, y), px; @p extra is inserted verbatim as
  /// further attributes.
  void rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& stroke = "none", double strokeWidth = 1.0,
            const std::string& extra = "") {
    body_ << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << w << "\" height=\"" << h
          << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << strokeWidth
          << "\" " << extra << "/>\n";
  }
  /// Straight segment; @p extra is inserted verbatim as further attributes.
  void line(double x1, double y1, double x2, double y2, const std::string& stroke,
            double strokeWidth = 1.0, const std::string& extra = "") {
    body_ << "<line x1=\"" << x1 << "\" y1=\"" << y1 << "\" x2=\"" << x2 << "\" y2=\"" << y2
          << "\" stroke=\"" << stroke << "\" stroke-width=\"" << strokeWidth << "\" " << extra
          << "/>\n";
  }
  /// Circle of radius @p r centred at (cx, cy), px.
  void circle(double cx, double cy, double r, const std::string& fill,
              const std::string& stroke = "none", double strokeWidth = 1.0,
              const std::string& extra = "") {
    body_ << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << r << "\" fill=\"" << fill
          << "\" stroke=\"" << stroke << "\" stroke-width=\"" << strokeWidth << "\" " << extra
          << "/>\n";
  }
  /// Polygon (closed) or polyline (open) through @p pts (px).
  void path(const std::vector<Vec2>& pts, bool closed, const std::string& fill,
            const std::string& stroke, double strokeWidth = 1.0, const std::string& extra = "") {
    if (pts.empty()) return;
    body_ << (closed ? "<polygon" : "<polyline") << " points=\"";
    for (const Vec2& p : pts)
      body_ << p.x() << ',' << p.y() << ' ';
    body_ << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << strokeWidth
          << "\" " << extra << "/>\n";
  }
  /// Text at (x, y); @p anchor is "start", "middle" or "end".
  void text(double x, double y, const std::string& s, double size = 12.0,
            const std::string& anchor = "start", const std::string& fill = "#222",
            double rotateDeg = 0.0) {
    body_ << "<text x=\"" << x << "\" y=\"" << y << "\" font-family=\"sans-serif\" font-size=\""
          << size << "\" text-anchor=\"" << anchor << "\" fill=\"" << fill << "\"";
    if (rotateDeg != 0.0)
      body_ << " transform=\"rotate(" << rotateDeg << ' ' << x << ' ' << y << ")\"";
    body_ << '>' << escape(s) << "</text>\n";
  }
  /// An arrow from (x1, y1) to (x2, y2) with a head scaled to the stroke width.
  void arrow(double x1, double y1, double x2, double y2, const std::string& stroke,
             double strokeWidth = 1.0) {
    line(x1, y1, x2, y2, stroke, strokeWidth);
    const double dx = x2 - x1, dy = y2 - y1, len = std::hypot(dx, dy);
    if (len < 1e-9) return;
    const double ux = dx / len, uy = dy / len, h = std::min(4.0 + 2.0 * strokeWidth, 0.5 * len);
    path({Vec2(x2, y2), Vec2(x2 - h * ux + 0.5 * h * uy, y2 - h * uy - 0.5 * h * ux),
          Vec2(x2 - h * ux - 0.5 * h * uy, y2 - h * uy + 0.5 * h * ux)},
         true, stroke, "none");
  }

  /// The whole document.
  std::string str() const {
    std::ostringstream os;
    os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\""
       << height_ << "\" viewBox=\"0 0 " << width_ << ' ' << height_ << "\">\n"
       << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
       << body_.str() << "</svg>\n";
    return os.str();
  }

  /// Writes the document to @p filename, all or nothing (writeTextAtomically()).
  /// @throws io_error naming the path if it cannot.
  void save(const std::string& filename) const {
    writeTextAtomically(filename, str(), "SvgWriter::save");
  }

  /// XML-escapes @p s.
  static std::string escape(const std::string& s) { return xmlEscape(s); }

 private:
  double width_, height_;
  std::ostringstream body_;
};

}  // namespace deltaarray::io
