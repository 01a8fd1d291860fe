// deltaarray: simbody
/// @file
/// Gait-pattern study (paper Sec. IV-A, Figs. 3 and 4) in the Simbody simulator.
///
/// Part 1 (Fig. 3): a square object of about nine cells is translated across the 8x8 hex
/// array by a uniform field with 2-, 3- and 4-phase gaits in several directions; we record
/// its path, vertical motion, acceleration and attitude. Part 2 (Fig. 4): the object's side
/// is swept so that its area goes from 2 to 16 times one delta's cell; for each gait and size
/// we record vertical deviation, acceleration and max roll/pitch/yaw deviation, and whether
/// the object tipped or fell.
///
///   gait_comparison [--quick] [--out DIR] [--threads N]
///
/// Writes DIR/runs.csv (one line per rollout), DIR/fig3_gaits.svg, DIR/fig4_sizes.svg and
/// DIR/summary.json (every plotted number). --quick runs a reduced study (< 1 min).

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/simbody/simbody.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace {

using namespace deltaarray;
using deltaarray::io::SvgWriter;
using Grid = HexGrid<8, 8>;

constexpr double kFieldSpeed = 0.05;  // m/s: fingertip speed at the top of the stroke
constexpr double kThickness = 0.01;   // m
constexpr double kDensity = 1000.0;   // kg/m^3 (a light plastic plate)
constexpr double kSkip = 0.5;         // s of settling excluded from the metrics

struct Task {
  int study = 0;  // 1: gaits x directions (Fig. 3), 2: gaits x sizes (Fig. 4)
  int phases = 2;
  double thetaDeg = 0.0;
  double areaCells = 9.0;
  int ticks = 80;
};

struct Outcome {
  Task task;
  RolloutStatus status = RolloutStatus::kOk;
  int ticksCompleted = 0;
  std::optional<ObjectMetrics> metrics;
  double maxTiltSeen = 0.0;  // over the recorded samples, also for failed rollouts
  std::vector<Vec3> path;    // x, y, z per tick
  std::vector<double> t;
};

template <typename Partition>
Outcome run(const Task& task) {
  const Grid grid(Grid::kDefaultSpacing);
  const double theta = task.thetaDeg * kPi / 180.0;
  const Vec2 dir(std::cos(theta), std::sin(theta));
  ArrayController<Grid, Partition, Ellipse, UniformField> ctrl(
      grid, Partition{}, Ellipse{}, UniformField::fromAngle(theta, kFieldSpeed));
  const double side = std::sqrt(task.areaCells * grid.cellArea());
  const ObjectSpec obj =
      ObjectSpec::cuboid(side, side, kThickness, kDensity * side * side * kThickness);
  simbody::ArraySimulator<decltype(ctrl)> sim(ctrl, obj);
  RolloutRequest rq;
  // Start behind the centre so that the path crosses the middle of the array (the fastest
  // gait travels at about 45 mm/s: the object stays over the array).
  const double travel = 0.045 * task.ticks * sim.tickLength();
  rq.start.position = grid.bounds().center() - 0.5 * travel * dir;
  rq.ticks = task.ticks;
  rq.metrics.direction = dir;
  rq.metrics.spacing = grid.spacing();
  rq.metrics.skipTime = kSkip;
  const RolloutResult r = sim.rollout(rq);
  Outcome o;
  o.task = task;
  o.status = r.status;
  o.ticksCompleted = r.ticksCompleted;
  o.metrics = r.metrics;
  for (const ObjectSample& s : r.trajectory) {
    o.path.push_back(s.position);
    o.t.push_back(s.t);
    const Mat3 R = s.orientation.toRotationMatrix();
    o.maxTiltSeen = std::max(o.maxTiltSeen, std::acos(std::clamp(R(2, 2), -1.0, 1.0)));
  }
  return o;
}

Outcome runAny(const Task& t) {
  switch (t.phases) {
    case 2:
      return run<TwoPhase>(t);
    case 3:
      return run<ThreePhase>(t);
    default:
      return run<FourPhase>(t);
  }
}

// ---- plotting -----------------------------------------------------------------------------

const char* gaitColour(int phases) {
  return phases == 2 ? "#1f77b4" : phases == 3 ? "#ff7f0e" : "#2ca02c";
}

struct Series {
  std::string name, colour;
  std::vector<double> x, y;
  std::vector<bool> failed;  // drawn as a red cross at the top of the panel
};

double niceStep(double range) {
  const double raw = range / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

/// A line plot of @p series in the box (X, Y, W, H) px.
void linePlot(SvgWriter& svg, double X, double Y, double W, double H, const std::string& title,
              const std::string& xlabel, const std::string& ylabel,
              const std::vector<Series>& series, std::optional<double> vline = std::nullopt,
              bool markers = true) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      if (!std::isfinite(s.y[i])) continue;
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) return;
  if (!std::isfinite(y0)) y0 = 0.0, y1 = 1.0;
  if (y0 > 0.0 && y0 < 0.5 * y1) y0 = 0.0;
  if (y1 - y0 < 1e-12) y1 = y0 + 1.0;
  if (x1 - x0 < 1e-12) x1 = x0 + 1.0;
  const double ys = niceStep(y1 - y0);
  y0 = std::floor(y0 / ys) * ys;
  y1 = std::ceil(y1 / ys) * ys;
  const double L = X + 55, R = X + W - 10, T = Y + 55, B = Y + H - 40;
  auto px = [&](double x, double y) {
    return Vec2(L + (x - x0) / (x1 - x0) * (R - L), B - (y - y0) / (y1 - y0) * (B - T));
  };
  svg.rect(L, T, R - L, B - T, "none", "#888", 0.8);
  svg.text(0.5 * (L + R), Y + 15, title, 13, "middle");
  for (double v = y0; v <= y1 + 1e-9 * ys; v += ys) {
    const Vec2 p = px(x0, v);
    svg.line(L - 4, p.y(), R, p.y(), "#eee", 0.8);
    svg.text(L - 6, p.y() + 4, fmt(v), 10, "end");
  }
  const double xs = niceStep(x1 - x0);
  for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-9 * xs; v += xs) {
    const Vec2 p = px(v, y0);
    svg.line(p.x(), B, p.x(), B + 4, "#888", 0.8);
    svg.text(p.x(), B + 16, fmt(v), 10, "middle");
  }
  svg.text(0.5 * (L + R), B + 32, xlabel, 11, "middle");
  svg.text(X + 12, 0.5 * (T + B), ylabel, 11, "middle", "#222", -90);
  if (vline) {
    const Vec2 p = px(*vline, y0);
    svg.line(p.x(), T, p.x(), B, "#999", 1.0, "stroke-dasharray=\"4,3\"");
    svg.text(p.x() + 3, B - 6, "paper: 8x", 9, "start", "#777");
  }
  double legendY = T + 12;
  for (const Series& s : series) {
    std::vector<Vec2> pts;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const bool failed = i < s.failed.size() && s.failed[i];
      if (failed) {  // a cross in the series colour above the panel, one row per series
        const Vec2 p =
            px(s.x[i], y1) - Vec2(0.0, 6.0 + 9.0 * static_cast<double>(&s - series.data()));
        svg.line(p.x() - 4, p.y() - 4, p.x() + 4, p.y() + 4, s.colour, 1.8);
        svg.line(p.x() - 4, p.y() + 4, p.x() + 4, p.y() - 4, s.colour, 1.8);
        continue;
      }
      if (!std::isfinite(s.y[i])) continue;
      pts.push_back(px(s.x[i], s.y[i]));
    }
    svg.path(pts, false, "none", s.colour, 1.6);
    if (markers)
      for (const Vec2& p : pts)
        svg.circle(p.x(), p.y(), 2.5, s.colour);
    if (s.name.empty()) continue;  // no legend entry
    svg.line(R - 70, legendY - 4, R - 55, legendY - 4, s.colour, 2.0);
    svg.text(R - 50, legendY, s.name, 10);
    legendY += 13;
  }
}

/// Grouped bars: one group per label, one bar per series value.
void barPlot(SvgWriter& svg, double X, double Y, double W, double H, const std::string& title,
             const std::string& ylabel, const std::vector<std::string>& labels,
             const std::vector<double>& values, const std::vector<std::string>& colours) {
  double y1 = 0.0;
  for (double v : values)
    if (std::isfinite(v)) y1 = std::max(y1, v);
  if (y1 <= 0.0) y1 = 1.0;
  const double ys = niceStep(y1);
  y1 = std::ceil(y1 / ys) * ys;
  const double L = X + 55, R = X + W - 10, T = Y + 25, B = Y + H - 40;
  svg.rect(L, T, R - L, B - T, "none", "#888", 0.8);
  svg.text(0.5 * (L + R), Y + 15, title, 13, "middle");
  for (double v = 0.0; v <= y1 + 1e-9 * ys; v += ys) {
    const double y = B - v / y1 * (B - T);
    svg.line(L - 4, y, R, y, "#eee", 0.8);
    svg.text(L - 6, y + 4, fmt(v), 10, "end");
  }
  svg.text(X + 12, 0.5 * (T + B), ylabel, 11, "middle", "#222", -90);
  const double slot = (R - L) / static_cast<double>(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double v = std::isfinite(values[i]) ? values[i] : 0.0;
    const double h = v / y1 * (B - T);
    svg.rect(L + slot * (static_cast<double>(i) + 0.2), B - h, 0.6 * slot, h, colours[i]);
    svg.text(L + slot * (static_cast<double>(i) + 0.5), B + 16, labels[i], 11, "middle");
    svg.text(L + slot * (static_cast<double>(i) + 0.5), B - h - 4, fmt(values[i]), 10, "middle");
  }
}

// ---- output ---------------------------------------------------------------------------------

std::string jsonNumber(double v) {
  return std::isfinite(v) ? fmt(v) : "null";
}

double metricOf(const Outcome& o, int which) {
  if (!o.metrics) return std::numeric_limits<double>::quiet_NaN();
  const ObjectMetrics& m = *o.metrics;
  switch (which) {
    case 0:
      return m.maxVerticalDeviation * 1e3;  // mm
    case 1:
      return m.averageAcceleration;  // m/s^2
    case 2:
      return m.maxRollDeviation * 180.0 / kPi;
    case 3:
      return m.maxPitchDeviation * 180.0 / kPi;
    case 4:
      return m.maxYawDeviation * 180.0 / kPi;
    case 5:
      return m.averageSpeedAlong * 1e3;  // mm/s
    case 6:
      return m.maxAcceleration;  // m/s^2
    default:
      return m.headingError * 180.0 / kPi;
  }
}
const char* kMetricNames[] = {"max_vertical_deviation_mm",
                              "average_acceleration_mps2",
                              "max_roll_deg",
                              "max_pitch_deg",
                              "max_yaw_deg",
                              "average_speed_along_mmps",
                              "max_acceleration_mps2",
                              "heading_error_deg"};
constexpr int kMetrics = 8;

int gaitComparison(int argc, char** argv) {
  examples::Options opt;
  opt.out = "out/gait_comparison";
  examples::Cli cli("gait_comparison", "gait-pattern study (Sec. IV-A, Figs. 3 and 4)");
  cli.common(opt, examples::kOut | examples::kThreads | examples::kQuick).parse(argc, argv);
  const bool quick = opt.quick;
  const std::string& out = opt.out;
  const unsigned threads = opt.threads;
  const std::vector<int> gaits = {2, 3, 4};
  const std::vector<double> directions =
      quick ? std::vector<double>{0.0, 90.0} : std::vector<double>{0, 30, 60, 90, 120, 150};
  const std::vector<double> areas = quick ? std::vector<double>{2, 4, 8, 16}
                                          : std::vector<double>{2, 3, 4, 5, 6, 8, 10, 12, 14, 16};
  const std::vector<double> sizeDirections =
      quick ? std::vector<double>{0.0} : std::vector<double>{0.0, 90.0};
  const int ticks = quick ? 60 : 80;

  std::vector<Task> tasks;
  for (int g : gaits)
    for (double d : directions)
      tasks.push_back({1, g, d, 9.0, ticks});
  for (int g : gaits)
    for (double a : areas)
      for (double d : sizeDirections)
        tasks.push_back({2, g, d, a, ticks});

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Outcome> outcomes(tasks.size());
  parallelFor(static_cast<long>(tasks.size()), {threads}, [&](long i, unsigned) {
    outcomes[static_cast<std::size_t>(i)] = runAny(tasks[static_cast<std::size_t>(i)]);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::filesystem::create_directories(out);

  // runs.csv
  {
    std::ofstream csv(out + "/runs.csv");
    csv << "study,phases,theta_deg,area_cells,status,ticks";
    for (const char* n : kMetricNames)
      csv << ',' << n;
    csv << ",max_tilt_deg\n";
    for (const Outcome& o : outcomes) {
      csv << (o.task.study == 1 ? "gaits" : "sizes") << ',' << o.task.phases << ','
          << o.task.thetaDeg << ',' << o.task.areaCells << ',' << toString(o.status) << ','
          << o.ticksCompleted;
      for (int m = 0; m < kMetrics; ++m) {
        const double v = metricOf(o, m);
        csv << ',';
        if (std::isfinite(v)) csv << v;  // empty field: no valid metric (rollout failed)
      }
      csv << ',' << o.maxTiltSeen * 180.0 / kPi << '\n';
    }
  }

  // Aggregates: per gait, means over directions (study 1) and over directions per area (2).
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    int n = 0;
    for (double x : v)
      if (std::isfinite(x)) s += x, ++n;
    return n ? s / n : std::numeric_limits<double>::quiet_NaN();
  };
  std::vector<std::vector<double>> gaitMean(gaits.size(), std::vector<double>(kMetrics));
  std::vector<int> gaitFailed(gaits.size(), 0);
  for (std::size_t g = 0; g < gaits.size(); ++g)
    for (int m = 0; m < kMetrics; ++m) {
      std::vector<double> v;
      for (const Outcome& o : outcomes)
        if (o.task.study == 1 && o.task.phases == gaits[g]) {
          v.push_back(metricOf(o, m));
          if (m == 0 && !o.metrics) ++gaitFailed[g];
        }
      gaitMean[g][m] = mean(v);
    }
  // sizeMean[g][a][m], sizeFailed[g][a]
  std::vector<std::vector<std::vector<double>>> sizeMean(
      gaits.size(), std::vector<std::vector<double>>(areas.size(), std::vector<double>(kMetrics)));
  std::vector<std::vector<int>> sizeFailed(gaits.size(), std::vector<int>(areas.size(), 0));
  for (std::size_t g = 0; g < gaits.size(); ++g)
    for (std::size_t a = 0; a < areas.size(); ++a)
      for (int m = 0; m < kMetrics; ++m) {
        std::vector<double> v;
        for (const Outcome& o : outcomes)
          if (o.task.study == 2 && o.task.phases == gaits[g] && o.task.areaCells == areas[a]) {
            v.push_back(metricOf(o, m));
            if (m == 0 && !o.metrics) ++sizeFailed[g][a];
          }
        sizeMean[g][a][m] = mean(v);
      }
  // Stabilisation: smallest area from which every later area of the gait has valid metrics
  // within 25 % (or 0.3 mm / 0.2 m/s^2 / 3 deg) of the largest area's value.
  std::vector<double> stableFrom(gaits.size(), std::numeric_limits<double>::quiet_NaN());
  const double absTol[] = {0.3, 0.2, 3.0, 3.0, 3.0};
  for (std::size_t g = 0; g < gaits.size(); ++g) {
    for (std::size_t a = areas.size(); a-- > 0;) {
      bool ok = sizeFailed[g][a] == 0;
      for (int m = 0; m < 5 && ok; ++m) {
        const double ref = sizeMean[g].back()[m], v = sizeMean[g][a][m];
        ok = std::isfinite(v) && std::abs(v - ref) <= std::max(0.25 * std::abs(ref), absTol[m]);
      }
      if (!ok) break;
      stableFrom[g] = areas[a];
    }
  }

  // fig3_gaits.svg: paths, z(t), and mean acceleration / vertical deviation per gait.
  {
    SvgWriter svg(1500, 430);
    std::vector<Series> paths, heights;
    for (int g : gaits)
      for (const Outcome& o : outcomes) {
        if (o.task.study != 1 || o.task.phases != g) continue;
        Series s{
            o.task.thetaDeg == 0.0 ? std::to_string(g) + "-phase" : "", gaitColour(g), {}, {}, {}};
        for (const Vec3& p : o.path)
          s.x.push_back(p.x() * 1e3), s.y.push_back(p.y() * 1e3);
        if (s.name.empty()) s.name = " ";
        paths.push_back(s);
        if (o.task.thetaDeg == 0.0) {
          Series h{std::to_string(g) + "-phase", gaitColour(g), o.t, {}, {}};
          for (const Vec3& p : o.path)
            h.y.push_back(p.z() * 1e3);
          heights.push_back(h);
        }
      }
    // Keep one legend entry per gait.
    for (Series& s : paths)
      if (s.name == " ") s.name.clear();
    linePlot(svg, 0, 0, 380, 420, "object paths (all directions)", "x (mm)", "y (mm)", paths,
             std::nullopt, false);
    linePlot(svg, 380, 0, 420, 420, "object height, direction 0 deg", "t (s)", "z (mm)", heights,
             std::nullopt, false);
    std::vector<std::string> labels, colours;
    std::vector<double> acc, vdev;
    for (std::size_t g = 0; g < gaits.size(); ++g) {
      labels.push_back(std::to_string(gaits[g]) + "-phase");
      colours.push_back(gaitColour(gaits[g]));
      acc.push_back(gaitMean[g][1]);
      vdev.push_back(gaitMean[g][0]);
    }
    barPlot(svg, 800, 0, 350, 420, "mean acceleration", "m/s^2", labels, acc, colours);
    barPlot(svg, 1150, 0, 350, 420, "max vertical deviation", "mm", labels, vdev, colours);
    svg.save(out + "/fig3_gaits.svg");
  }
  // fig4_sizes.svg: metric vs object area / cell area, one line per gait.
  {
    SvgWriter svg(1750, 395);
    const char* titles[] = {"max vertical deviation", "mean acceleration", "max roll deviation",
                            "max pitch deviation", "max yaw deviation"};
    const char* units[] = {"mm", "m/s^2", "deg", "deg", "deg"};
    for (int m = 0; m < 5; ++m) {
      std::vector<Series> series;
      for (std::size_t g = 0; g < gaits.size(); ++g) {
        Series s{std::to_string(gaits[g]) + "-phase", gaitColour(gaits[g]), areas, {}, {}};
        for (std::size_t a = 0; a < areas.size(); ++a) {
          s.y.push_back(sizeMean[g][a][m]);
          s.failed.push_back(sizeFailed[g][a] > 0);
        }
        series.push_back(s);
      }
      linePlot(svg, 350.0 * m, 0, 350, 370, titles[m], "object area / cell area", units[m], series,
               8.0);
    }
    svg.text(10, 388,
             "crosses above a panel: that gait tipped, fell or diverged at that size "
             "(no valid metric)",
             11);
    svg.save(out + "/fig4_sizes.svg");
  }
  // summary.json: every plotted number.
  {
    std::ofstream js(out + "/summary.json");
    js << "{\n  \"quick\": " << (quick ? "true" : "false") << ",\n  \"ticks\": " << ticks
       << ",\n  \"tick_length_s\": 0.05,\n  \"field_speed_mps\": " << kFieldSpeed
       << ",\n  \"skip_time_s\": " << kSkip << ",\n  \"rollouts\": " << outcomes.size()
       << ",\n  \"wall_s\": " << fmt(wall) << ",\n  \"gaits\": {\n";
    for (std::size_t g = 0; g < gaits.size(); ++g) {
      js << "    \"" << gaits[g] << "\": {\"failed\": " << gaitFailed[g];
      for (int m = 0; m < kMetrics; ++m)
        js << ", \"mean_" << kMetricNames[m] << "\": " << jsonNumber(gaitMean[g][m]);
      js << "}" << (g + 1 < gaits.size() ? "," : "") << "\n";
    }
    js << "  },\n  \"sizes\": {\n    \"area_cells\": [";
    for (std::size_t a = 0; a < areas.size(); ++a)
      js << (a ? ", " : "") << areas[a];
    js << "],\n";
    for (std::size_t g = 0; g < gaits.size(); ++g) {
      js << "    \"" << gaits[g] << "\": {\"stable_from_area_cells\": " << jsonNumber(stableFrom[g])
         << ", \"failed\": [";
      for (std::size_t a = 0; a < areas.size(); ++a)
        js << (a ? ", " : "") << sizeFailed[g][a];
      js << "]";
      for (int m = 0; m < kMetrics; ++m) {
        js << ", \"" << kMetricNames[m] << "\": [";
        for (std::size_t a = 0; a < areas.size(); ++a)
          js << (a ? ", " : "") << jsonNumber(sizeMean[g][a][m]);
        js << "]";
      }
      js << "}" << (g + 1 < gaits.size() ? "," : "") << "\n";
    }
    js << "  },\n  \"runs\": [\n";
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      const Outcome& o = outcomes[i];
      js << "    {\"study\": \"" << (o.task.study == 1 ? "gaits" : "sizes")
         << "\", \"phases\": " << o.task.phases << ", \"theta_deg\": " << o.task.thetaDeg
         << ", \"area_cells\": " << o.task.areaCells << ", \"status\": \"" << toString(o.status)
         << "\", \"ticks\": " << o.ticksCompleted;
      for (int m = 0; m < kMetrics; ++m)
        js << ", \"" << kMetricNames[m] << "\": " << jsonNumber(metricOf(o, m));
      js << ", \"max_tilt_deg\": " << jsonNumber(o.maxTiltSeen * 180.0 / kPi) << "}"
         << (i + 1 < outcomes.size() ? "," : "") << "\n";
    }
    js << "  ]\n}\n";
  }

  std::printf("gait_comparison%s: %zu rollouts in %.1f s wall on %u threads\n",
              quick ? " --quick" : "", outcomes.size(), wall, threads);
  std::printf("Fig. 3 (9-cell square, mean over %zu directions):\n", directions.size());
  std::printf(
      "  gait  failed  speed mm/s  vdev mm  mean acc  max acc  roll deg  pitch deg  yaw deg\n");
  for (std::size_t g = 0; g < gaits.size(); ++g)
    std::printf("  %d     %d       %7.2f     %6.3f   %7.3f   %7.3f   %6.2f    %6.2f     %6.2f\n",
                gaits[g], gaitFailed[g], gaitMean[g][5], gaitMean[g][0], gaitMean[g][1],
                gaitMean[g][6], gaitMean[g][2], gaitMean[g][3], gaitMean[g][4]);
  std::printf("Fig. 4 (area / cell area; x = tipped, fell or left the array):\n");
  for (std::size_t g = 0; g < gaits.size(); ++g) {
    std::printf("  %d-phase vdev mm:", gaits[g]);
    for (std::size_t a = 0; a < areas.size(); ++a) {
      if (sizeFailed[g][a])
        std::printf("  %4.0f:x", areas[a]);
      else
        std::printf("  %4.0f:%.2f", areas[a], sizeMean[g][a][0]);
    }
    std::printf("   stable from %s cells\n", jsonNumber(stableFrom[g]).c_str());
  }
  std::printf("wrote %s/runs.csv, fig3_gaits.svg, fig4_sizes.svg, summary.json\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("gait_comparison", [&] { return gaitComparison(argc, argv); });
}
