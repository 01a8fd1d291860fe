#pragma once
/// @file
/// Charts for the examples' figures: LinePlot (named series over shared axes) and BarPlot
/// (one bar per label). Each draws into a box of an SvgWriter, so several make one
/// multi-panel figure, or saves itself as a figure of its own:
///
///     io::SvgWriter svg(800, 400);
///     io::LinePlot paths("object paths", "x (mm)", "y (mm)");
///     paths.add({"2-phase", xs, ys, "#1f77b4"});
///     paths.draw(svg, {0, 0, 400, 400});
///     io::BarPlot speed("mean speed", "mm/s");
///     speed.add("2-phase", 31.2, "#1f77b4");
///     speed.draw(svg, {400, 0, 400, 400});
///     svg.save("fig.svg");
///
/// Not a plotting library: just enough for the paper's kinds of figures. Nothing here is on a
/// hot path.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/io/svg_writer.hpp"
#include "deltaarray/io/text_file.hpp"

namespace deltaarray::io {

/// Where a chart is drawn in its figure, pixels (origin top left).
struct PixelBox {
  double x = 0.0;
  double y = 0.0;
  double width = 640.0;
  double height = 400.0;
};

/// One series of a LinePlot.
struct PlotSeries {
  std::string name;          ///< legend entry; empty: none
  std::vector<double> x, y;  ///< points; a non-finite y leaves a gap
  std::string colour;        ///< SVG colour; empty: the palette colour of its index
  bool markers = false;      ///< a dot on every point
  /// A point with a non-finite y is a failure (e.g. its rollout failed), drawn as a cross in
  /// the series colour above the panel (one row per series), not as a gap.
  bool missingAsFailed = false;
};

namespace detail {

/// A round tick step (1, 2 or 5 times a power of ten) giving about five ticks over @p range.
inline double niceStep(double range) {
  const double raw = range / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw * (1.0 - 1e-12)) return m * p;
  return 10.0 * p;
}

inline std::string tickLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

inline void checkBox(const PixelBox& b, const char* where) {
  DELTAARRAY_CHECK(std::isfinite(b.x) && std::isfinite(b.y) && b.width > 120.0 &&
                       b.height > 120.0 && std::isfinite(b.width) && std::isfinite(b.height),
                   where << ": the box must be finite and at least 120 x 120 px, got (" << b.x
                         << ", " << b.y << ", " << b.width << " x " << b.height << ")");
}

/// The tick values of [lo, hi] at @p step, rounded outwards to whole steps.
inline std::vector<double> ticks(double lo, double hi, double step) {
  std::vector<double> out;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    out.push_back(v);
  return out;
}

}  // namespace detail

/// A line plot: named series over shared axes, round ticks, a legend, optional shaded x
/// intervals and a dashed reference line.
class LinePlot {
 public:
  LinePlot(std::string title, std::string xLabel, std::string yLabel)
      : title_(std::move(title)), xLabel_(std::move(xLabel)), yLabel_(std::move(yLabel)) {}

  /// Adds @p series. @throws invalid_argument for mismatched lengths.
  LinePlot& add(PlotSeries series) {
    DELTAARRAY_CHECK(series.x.size() == series.y.size(), "LinePlot::add: x and y lengths differ ("
                                                             << series.x.size() << " vs "
                                                             << series.y.size() << ")");
    series_.push_back(std::move(series));
    return *this;
  }
  /// Adds a series in the palette colour. @throws invalid_argument for mismatched lengths.
  LinePlot& add(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                bool markers = false) {
    return add(PlotSeries{name, x, y, "", markers, false});
  }

  /// Shades the x interval [a, b] (e.g. a contact period).
  LinePlot& shadeX(double a, double b, const std::string& colour = "#f2d36b") {
    shades_.push_back({a, b, colour});
    return *this;
  }

  /// A dashed vertical line at @p x, labelled @p label (e.g. the paper's value).
  LinePlot& referenceX(double x, std::string label) {
    DELTAARRAY_CHECK(std::isfinite(x), "LinePlot::referenceX: x must be finite, got " << x);
    references_.push_back({x, std::move(label)});
    return *this;
  }

  /// The y axis starts at zero when the data's minimum lies in (0, half its maximum).
  LinePlot& yFromZero(bool on = true) {
    yFromZero_ = on;
    return *this;
  }

  /// The legend goes inside the panel's top right corner instead of a margin right of it.
  LinePlot& legendInside(bool on = true) {
    legendInside_ = on;
    return *this;
  }

  /// Draws the plot into @p box of @p svg. @throws invalid_argument for a box under 120 px.
  void draw(SvgWriter& svg, const PixelBox& box) const {
    detail::checkBox(box, "LinePlot::draw");
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const auto& s : series_)
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        if (!std::isfinite(s.x[k])) continue;
        x0 = std::min(x0, s.x[k]);
        x1 = std::max(x1, s.x[k]);
        if (!std::isfinite(s.y[k]) || failedAt(s, k)) continue;
        y0 = std::min(y0, s.y[k]);
        y1 = std::max(y1, s.y[k]);
      }
    for (const auto& r : references_)
      x0 = std::min(x0, r.x), x1 = std::max(x1, r.x);
    if (!(x0 <= x1)) x0 = 0.0, x1 = 1.0;
    if (!(y0 <= y1)) y0 = 0.0, y1 = 1.0;
    if (yFromZero_ && y0 > 0.0 && y0 < 0.5 * y1) y0 = 0.0;
    if (x1 - x0 < 1e-300) x0 -= 0.5, x1 += 0.5;
    if (y1 - y0 < 1e-300) y0 -= 0.5, y1 += 0.5;
    const double ys = detail::niceStep(y1 - y0), xs = detail::niceStep(x1 - x0);
    y0 = std::floor(y0 / ys + 1e-9) * ys;
    y1 = std::ceil(y1 / ys - 1e-9) * ys;

    int legendRows = 0;
    for (const auto& s : series_)
      legendRows += s.name.empty() ? 0 : 1;
    int failedRows = 0;
    for (const auto& s : series_)
      for (std::size_t k = 0; k < s.x.size(); ++k)
        if (failedAt(s, k)) {
          ++failedRows;
          break;
        }
    const double L = box.x + 62.0;
    const double R = box.x + box.width - (legendInside_ || legendRows == 0 ? 12.0 : 140.0);
    const double T = box.y + 34.0 + 9.0 * failedRows;
    const double B = box.y + box.height - 44.0;
    auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * (R - L); };
    auto Y = [&](double y) { return B - (y - y0) / (y1 - y0) * (B - T); };

    for (const auto& sh : shades_) {
      const double a = X(std::max(sh.a, x0)), b = X(std::min(sh.b, x1));
      if (b > a) svg.rect(a, T, b - a, B - T, sh.colour, "none", 1.0, "fill-opacity=\"0.35\"");
    }
    svg.rect(L, T, R - L, B - T, "none", "#888", 0.8);
    svg.text(0.5 * (L + R), box.y + 18.0, title_, 13, "middle");
    for (double v : detail::ticks(y0, y1, ys)) {
      svg.line(L - 4, Y(v), R, Y(v), "#eee", 0.8);
      svg.text(L - 7, Y(v) + 4, detail::tickLabel(v), 10, "end");
    }
    for (double v : detail::ticks(x0, x1, xs)) {
      svg.line(X(v), B, X(v), B + 4, "#888", 0.8);
      svg.text(X(v), B + 16, detail::tickLabel(v), 10, "middle");
    }
    svg.text(0.5 * (L + R), B + 34, xLabel_, 11, "middle");
    svg.text(box.x + 14, 0.5 * (T + B), yLabel_, 11, "middle", "#222", -90.0);
    for (const auto& r : references_) {
      svg.line(X(r.x), T, X(r.x), B, "#999", 1.0, "stroke-dasharray=\"4,3\"");
      svg.text(X(r.x) + 3, B - 6, r.label, 9, "start", "#777");
    }

    double legendY = T + 14.0;
    const double legendX = legendInside_ ? R - 78.0 : R + 10.0;
    int failedRow = 0;
    for (std::size_t s = 0; s < series_.size(); ++s) {
      const PlotSeries& se = series_[s];
      const std::string colour = se.colour.empty() ? paletteColor(static_cast<int>(s)) : se.colour;
      std::vector<Vec2> pts;
      bool anyFailed = false;
      for (std::size_t k = 0; k < se.x.size(); ++k) {
        if (failedAt(se, k)) {
          anyFailed = true;
          const double cx = X(se.x[k]), cy = T - 6.0 - 9.0 * failedRow;
          svg.line(cx - 4, cy - 4, cx + 4, cy + 4, colour, 1.8);
          svg.line(cx - 4, cy + 4, cx + 4, cy - 4, colour, 1.8);
        } else if (std::isfinite(se.x[k]) && std::isfinite(se.y[k])) {
          pts.emplace_back(X(se.x[k]), Y(se.y[k]));
        }
      }
      failedRow += anyFailed ? 1 : 0;
      svg.path(pts, false, "none", colour, 1.6);
      if (se.markers)
        for (const Vec2& p : pts)
          svg.circle(p.x(), p.y(), 2.5, colour);
      if (se.name.empty()) continue;
      svg.line(legendX, legendY - 4, legendX + 16, legendY - 4, colour, 2.0);
      svg.text(legendX + 21, legendY, se.name, 10);
      legendY += 13.0;
    }
  }

  /// The plot as an SVG document of its own.
  std::string str(double widthPx = 640.0, double heightPx = 400.0) const {
    SvgWriter svg(widthPx, heightPx);
    draw(svg, {0.0, 0.0, widthPx, heightPx});
    return svg.str();
  }

  /// Writes the plot, all or nothing (writeTextAtomically()).
  /// @throws io_error naming the path if the file cannot be written.
  void save(const std::string& path, double widthPx = 640.0, double heightPx = 400.0) const {
    writeTextAtomically(path, str(widthPx, heightPx), "LinePlot::save");
  }

 private:
  static bool failedAt(const PlotSeries& s, std::size_t k) {
    return s.missingAsFailed && std::isfinite(s.x[k]) && !std::isfinite(s.y[k]);
  }
  struct Shade {
    double a, b;
    std::string colour;
  };
  struct Reference {
    double x;
    std::string label;
  };
  std::string title_, xLabel_, yLabel_;
  std::vector<PlotSeries> series_;
  std::vector<Shade> shades_;
  std::vector<Reference> references_;
  bool yFromZero_ = false;
  bool legendInside_ = false;
};

/// A bar chart: one bar per label, its value written above it; a non-finite value (no result)
/// draws no bar and is written "n/a".
class BarPlot {
 public:
  BarPlot(std::string title, std::string yLabel)
      : title_(std::move(title)), yLabel_(std::move(yLabel)) {}

  /// Adds a bar; @p colour empty: the palette colour of its index.
  /// @throws invalid_argument for a negative value (bars start at zero).
  BarPlot& add(std::string label, double value, std::string colour = "") {
    DELTAARRAY_CHECK(!(value < 0.0),
                     "BarPlot::add: bar '" << label << "' must not be negative, got " << value);
    bars_.push_back({std::move(label), value, std::move(colour)});
    return *this;
  }

  /// Draws the chart into @p box of @p svg. @throws invalid_argument for a box under 120 px
  /// or a chart without bars.
  void draw(SvgWriter& svg, const PixelBox& box) const {
    detail::checkBox(box, "BarPlot::draw");
    DELTAARRAY_CHECK(!bars_.empty(), "BarPlot::draw: '" << title_ << "' has no bars");
    double y1 = 0.0;
    for (const Bar& b : bars_)
      if (std::isfinite(b.value)) y1 = std::max(y1, b.value);
    if (y1 <= 0.0) y1 = 1.0;
    const double ys = detail::niceStep(y1);
    y1 = std::ceil(y1 / ys - 1e-9) * ys;
    const double L = box.x + 62.0, R = box.x + box.width - 12.0, T = box.y + 34.0,
                 B = box.y + box.height - 44.0;
    svg.rect(L, T, R - L, B - T, "none", "#888", 0.8);
    svg.text(0.5 * (L + R), box.y + 18.0, title_, 13, "middle");
    for (double v : detail::ticks(0.0, y1, ys)) {
      const double y = B - v / y1 * (B - T);
      svg.line(L - 4, y, R, y, "#eee", 0.8);
      svg.text(L - 7, y + 4, detail::tickLabel(v), 10, "end");
    }
    svg.text(box.x + 14, 0.5 * (T + B), yLabel_, 11, "middle", "#222", -90.0);
    const double slot = (R - L) / static_cast<double>(bars_.size());
    for (std::size_t i = 0; i < bars_.size(); ++i) {
      const Bar& b = bars_[i];
      const double mid = L + slot * (static_cast<double>(i) + 0.5);
      const double h = std::isfinite(b.value) ? b.value / y1 * (B - T) : 0.0;
      const std::string colour = b.colour.empty() ? paletteColor(static_cast<int>(i)) : b.colour;
      if (h > 0.0) svg.rect(mid - 0.3 * slot, B - h, 0.6 * slot, h, colour);
      svg.text(mid, B + 16, b.label, 11, "middle");
      svg.text(mid, B - h - 4, std::isfinite(b.value) ? detail::tickLabel(b.value) : "n/a", 10,
               "middle");
    }
  }

  /// The chart as an SVG document of its own.
  std::string str(double widthPx = 400.0, double heightPx = 400.0) const {
    SvgWriter svg(widthPx, heightPx);
    draw(svg, {0.0, 0.0, widthPx, heightPx});
    return svg.str();
  }

  /// Writes the chart, all or nothing (writeTextAtomically()).
  /// @throws io_error naming the path if the file cannot be written.
  void save(const std::string& path, double widthPx = 400.0, double heightPx = 400.0) const {
    writeTextAtomically(path, str(widthPx, heightPx), "BarPlot::save");
  }

 private:
  struct Bar {
    std::string label;
    double value;
    std::string colour;
  };
  std::string title_, yLabel_;
  std::vector<Bar> bars_;
};

/// A heat map of @p values (rows x columns, each in [0, 1]; NaN: no value, grey): a cell per
/// value coloured from red (0) to green (1) with the value written in it, row labels on the
/// left, column labels on top, @p title above.
/// @throws invalid_argument for ragged rows, label counts that do not match, or a finite value
///   outside [0, 1].
inline SvgWriter heatMap(const std::vector<std::vector<double>>& values,
                         const std::vector<std::string>& rowLabels,
                         const std::vector<std::string>& columnLabels, const std::string& title) {
  constexpr const char* kWhere = "heatMap";
  DELTAARRAY_CHECK(values.size() == rowLabels.size(), kWhere << ": expected one label per row ("
                                                             << values.size() << "), got "
                                                             << rowLabels.size());
  const std::size_t cols = columnLabels.size();
  for (std::size_t r = 0; r < values.size(); ++r) {
    DELTAARRAY_CHECK(values[r].size() == cols, kWhere << ": row " << r << " has "
                                                      << values[r].size() << " values, expected "
                                                      << cols);
    for (double v : values[r])
      DELTAARRAY_CHECK(!std::isfinite(v) || (v >= 0.0 && v <= 1.0),
                       kWhere << ": values must be in [0, 1] or NaN, got " << v << " in row " << r);
  }
  const double cw = 110.0, ch = 18.0, left = 260.0, top = 70.0;
  SvgWriter svg(left + cw * static_cast<double>(cols) + 20.0,
                top + ch * static_cast<double>(values.size()) + 20.0);
  svg.text(10.0, 20.0, title, 14.0);
  for (std::size_t c = 0; c < cols; ++c)
    svg.text(left + cw * (static_cast<double>(c) + 0.5), top - 8.0, columnLabels[c], 11.0,
             "middle");
  for (std::size_t r = 0; r < values.size(); ++r) {
    const double y = top + ch * static_cast<double>(r);
    svg.text(left - 6.0, y + 13.0, rowLabels[r], 10.0, "end");
    for (std::size_t c = 0; c < cols; ++c) {
      const double v = values[r][c];
      char fill[8] = "#bbbbbb";
      if (std::isfinite(v))
        std::snprintf(fill, sizeof fill, "#%02x%02x40",
                      static_cast<int>(std::lround(220 * (1 - v))),
                      static_cast<int>(std::lround(40 + 170 * v)));
      const double x = left + cw * static_cast<double>(c);
      svg.rect(x, y, cw - 2.0, ch - 2.0, fill);
      char label[16] = "n/a";
      if (std::isfinite(v)) std::snprintf(label, sizeof label, "%.2f", v);
      svg.text(x + 0.5 * cw, y + 13.0, label, 10.0, "middle", "#fff");
    }
  }
  return svg;
}

/// heatMap() as the SVG file @p path.
/// @throws as heatMap(); std::runtime_error if the file cannot be written.
inline void saveHeatMap(const std::string& path, const std::vector<std::vector<double>>& values,
                        const std::vector<std::string>& rowLabels,
                        const std::vector<std::string>& columnLabels, const std::string& title) {
  heatMap(values, rowLabels, columnLabels, title).save(path);
}

}  // namespace deltaarray::io
