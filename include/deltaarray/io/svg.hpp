#pragma once
/// @file
/// Minimal SVG and CSV writers for figures: array maps (cells, arrows, paths) and line plots.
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

namespace deltaarray::io {

/// Writes @p text to @p path. @throws std::runtime_error naming the path if it fails.
inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("deltaarray::io::writeText: cannot write " + path);
}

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

/// An SVG canvas drawing in world coordinates (m, y up) mapped to pixels with equal aspect.
class SvgCanvas {
 public:
  /// @param world the region to show; @param widthPx image width; margin in pixels.
  /// @throws invalid_argument for an empty region or non-positive sizes.
  SvgCanvas(const Box2& world, double widthPx = 800.0, double marginPx = 40.0,
            double extraBottomPx = 0.0)
      : world_(world), margin_(marginPx) {
    DELTAARRAY_CHECK(!world.isEmpty() && world.sizes().minCoeff() > 0.0,
                     "SvgCanvas: world region must have positive width and height");
    checkPositive(widthPx, "SvgCanvas", "widthPx");
    checkNonNegative(marginPx, "SvgCanvas", "marginPx");
    scale_ = (widthPx - 2 * marginPx) / world.sizes().x();
    width_ = widthPx;
    height_ = world.sizes().y() * scale_ + 2 * marginPx + extraBottomPx;
  }

  double width() const { return width_; }
  double height() const { return height_; }
  /// Pixels per metre.
  double scale() const { return scale_; }

  /// Pixel position of world point @p p.
  Vec2 px(const Vec2& p) const {
    return {margin_ + (p.x() - world_.min().x()) * scale_,
            margin_ + (world_.max().y() - p.y()) * scale_};
  }

  void polygon(const std::vector<Vec2>& pts, const std::string& fill,
               const std::string& stroke = "#555", double strokeWidth = 1.0, double opacity = 1.0) {
    body_ << "<polygon points=\"";
    for (const Vec2& p : pts)
      body_ << fmt(px(p).x()) << ',' << fmt(px(p).y()) << ' ';
    body_ << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << strokeWidth
          << "\" fill-opacity=\"" << opacity << "\"/>\n";
  }

  /// A circle of radius @p radius metres.
  void circle(const Vec2& c, double radius, const std::string& fill,
              const std::string& stroke = "none", double opacity = 1.0) {
    body_ << "<circle cx=\"" << fmt(px(c).x()) << "\" cy=\"" << fmt(px(c).y()) << "\" r=\""
          << fmt(std::max(radius * scale_, 0.5)) << "\" fill=\"" << fill << "\" stroke=\"" << stroke
          << "\" fill-opacity=\"" << opacity << "\"/>\n";
  }

  void line(const Vec2& a, const Vec2& b, const std::string& stroke, double width = 1.0,
            const std::string& dash = "") {
    body_ << "<line x1=\"" << fmt(px(a).x()) << "\" y1=\"" << fmt(px(a).y()) << "\" x2=\""
          << fmt(px(b).x()) << "\" y2=\"" << fmt(px(b).y()) << "\" stroke=\"" << stroke
          << "\" stroke-width=\"" << width << '"';
    if (!dash.empty()) body_ << " stroke-dasharray=\"" << dash << '"';
    body_ << "/>\n";
  }

  /// An arrow from @p a to @p b (world) with a head scaled to the stroke width.
  void arrow(const Vec2& a, const Vec2& b, const std::string& stroke, double width = 1.5) {
    line(a, b, stroke, width);
    const Vec2 pa = px(a), pb = px(b);
    const Vec2 d = pb - pa;
    const double len = d.norm();
    if (len < 1e-9) return;
    const Vec2 u = d / len, n(-u.y(), u.x());
    const double head = std::min(4.0 + 2.0 * width, 0.5 * len);
    const Vec2 l = pb - head * u + 0.5 * head * n, r = pb - head * u - 0.5 * head * n;
    body_ << "<polygon points=\"" << fmt(pb.x()) << ',' << fmt(pb.y()) << ' ' << fmt(l.x()) << ','
          << fmt(l.y()) << ' ' << fmt(r.x()) << ',' << fmt(r.y()) << "\" fill=\"" << stroke
          << "\"/>\n";
  }

  void polyline(const std::vector<Vec2>& pts, const std::string& stroke, double width = 1.5,
                double opacity = 1.0) {
    body_ << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << width
          << "\" stroke-opacity=\"" << opacity << "\" points=\"";
    for (const Vec2& p : pts)
      body_ << fmt(px(p).x()) << ',' << fmt(px(p).y()) << ' ';
    body_ << "\"/>\n";
  }

  /// Text at world point @p p (anchor: start, middle, end).
  void text(const Vec2& p, const std::string& s, double sizePx = 12.0,
            const std::string& anchor = "start", const std::string& fill = "#222") {
    textPx(px(p), s, sizePx, anchor, fill);
  }

  /// Text at pixel position @p p.
  void textPx(const Vec2& p, const std::string& s, double sizePx = 12.0,
              const std::string& anchor = "start", const std::string& fill = "#222") {
    body_ << "<text x=\"" << fmt(p.x()) << "\" y=\"" << fmt(p.y()) << "\" font-size=\"" << sizePx
          << "\" font-family=\"sans-serif\" text-anchor=\"" << anchor << "\" fill=\"" << fill
          << "\">" << xmlEscape(s) << "</text>\n";
  }

  /// The complete SVG document.
  std::string str() const {
    std::ostringstream out;
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(width_) << "\" height=\""
        << fmt(height_) << "\" viewBox=\"0 0 " << fmt(width_) << ' ' << fmt(height_)
        << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << body_.str() << "</svg>\n";
    return out.str();
  }

  /// Writes the document. @throws std::runtime_error if the file cannot be written.
  void save(const std::string& path) const { writeText(path, str()); }

 private:
  static std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
  }

  Box2 world_;
  double margin_, scale_ = 1.0, width_ = 0.0, height_ = 0.0;
  std::ostringstream body_;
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
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << widthPx << "\" height=\""
      << heightPx << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    for (const auto& sh : shades_)
      o << "<rect x=\"" << X(std::max(sh.a, x0)) << "\" y=\"" << T << "\" width=\""
        << std::max(0.0, X(std::min(sh.b, x1)) - X(std::max(sh.a, x0))) << "\" height=\"" << H
        << "\" fill=\"" << sh.color << "\" fill-opacity=\"0.35\"/>\n";
    o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W << "\" height=\"" << H
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
    for (int k = 0; k <= 5; ++k) {
      const double xv = x0 + (x1 - x0) * k / 5, yv = y0 + (y1 - y0) * k / 5;
      o << "<line x1=\"" << X(xv) << "\" y1=\"" << T + H << "\" x2=\"" << X(xv) << "\" y2=\""
        << T + H + 5 << "\" stroke=\"#333\"/>\n<text x=\"" << X(xv) << "\" y=\"" << T + H + 18
        << "\" font-size=\"11\" font-family=\"sans-serif\" text-anchor=\"middle\">" << tick(xv)
        << "</text>\n";
      o << "<line x1=\"" << L - 5 << "\" y1=\"" << Y(yv) << "\" x2=\"" << L << "\" y2=\"" << Y(yv)
        << "\" stroke=\"#333\"/>\n<text x=\"" << L - 8 << "\" y=\"" << Y(yv) + 4
        << "\" font-size=\"11\" font-family=\"sans-serif\" text-anchor=\"end\">" << tick(yv)
        << "</text>\n";
    }
    o << "<text x=\"" << L + W / 2 << "\" y=\"" << 22
      << "\" font-size=\"14\" font-family=\"sans-serif\" text-anchor=\"middle\">"
      << xmlEscape(title_) << "</text>\n";
    o << "<text x=\"" << L + W / 2 << "\" y=\"" << heightPx - 10
      << "\" font-size=\"12\" font-family=\"sans-serif\" text-anchor=\"middle\">"
      << xmlEscape(xLabel_) << "</text>\n";
    o << "<text transform=\"translate(16," << T + H / 2
      << ") rotate(-90)\" font-size=\"12\" font-family=\"sans-serif\" text-anchor=\"middle\">"
      << xmlEscape(yLabel_) << "</text>\n";
    for (std::size_t s = 0; s < series_.size(); ++s) {
      const auto& se = series_[s];
      const char* c = paletteColor(static_cast<int>(s));
      o << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.8\" points=\"";
      for (std::size_t k = 0; k < se.x.size(); ++k)
        if (std::isfinite(se.x[k]) && std::isfinite(se.y[k]))
          o << X(se.x[k]) << ',' << Y(se.y[k]) << ' ';
      o << "\"/>\n";
      if (se.markers)
        for (std::size_t k = 0; k < se.x.size(); ++k)
          if (std::isfinite(se.x[k]) && std::isfinite(se.y[k]))
            o << "<circle cx=\"" << X(se.x[k]) << "\" cy=\"" << Y(se.y[k]) << "\" r=\"3\" fill=\""
              << c << "\"/>\n";
      const double ly = T + 14 + 18.0 * static_cast<double>(s);
      o << "<line x1=\"" << L + W + 10 << "\" y1=\"" << ly << "\" x2=\"" << L + W + 30 << "\" y2=\""
        << ly << "\" stroke=\"" << c << "\" stroke-width=\"2\"/>\n<text x=\"" << L + W + 35
        << "\" y=\"" << ly + 4 << "\" font-size=\"11\" font-family=\"sans-serif\">"
        << xmlEscape(se.name) << "</text>\n";
    }
    o << "</svg>\n";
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

/// A CSV table built row by row; numbers written with full precision.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header) : columns_(header.size()) {
    DELTAARRAY_CHECK(!header.empty(), "CsvWriter: header must not be empty");
    for (std::size_t k = 0; k < header.size(); ++k)
      out_ << (k ? "," : "") << header[k];
    out_ << '\n';
  }
  /// Appends a row. @throws invalid_argument if its length differs from the header's.
  void row(const std::vector<double>& values) {
    DELTAARRAY_CHECK(values.size() == columns_,
                     "CsvWriter::row: expected " << columns_ << " values, got " << values.size());
    char buf[40];
    for (std::size_t k = 0; k < values.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.17g", values[k]);
      out_ << (k ? "," : "") << buf;
    }
    out_ << '\n';
  }
  std::string str() const { return out_.str(); }
  void save(const std::string& path) const { writeText(path, str()); }

 private:
  std::size_t columns_;
  std::ostringstream out_;
};

}  // namespace deltaarray::io
