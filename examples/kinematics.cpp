// deltaarray-ctest:
// Joint commands for one gait cycle of an 8 x 8 hexagonal array of rotary deltas, and an SVG
// of one delta's reachable workspace with its gait ellipse drawn inside.
//
// The controller (ArrayController) clamps fingertips to the robots' real workspace
// (RobotWorkspace, intersected with the cell prism), and ArrayKinematics turns the setpoints
// into joint angles for the whole array in one call. Output: CSV on stdout
// (step, t, delta, q0, q1, q2 in degrees), lines starting with '#' are comments.
//
//   kinematics [--out DIR] [--steps N] [--linear]
//     --out DIR   where to write workspace.svg (default ./out/kinematics)
//     --steps N   samples per gait cycle (default 8)
//     --linear    use the linear delta instead of the rotary one

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>

#include <deltaarray/control/array_controller.hpp>
#include <deltaarray/field/fields.hpp>
#include <deltaarray/gait/phase_partition.hpp>
#include <deltaarray/grid/hex_grid.hpp>
#include <deltaarray/io/text_file.hpp>
#include <deltaarray/kinematics/kinematics.hpp>
#include <deltaarray/trajectory/ellipse.hpp>

#include "common/cli.hpp"

namespace {

using namespace deltaarray;

using Grid = HexGrid<8, 8>;

constexpr int kSliceSamples = 360;    // points of each workspace slice's outline
constexpr int kEllipseSamples = 180;  // segments of the drawn gait ellipse
constexpr double kPanelSize = 420;    // px, each of the two square panels

// Polyline of (horizontal, z) points in mm, as SVG path data in the panel's pixel frame.
std::string pathData(const Eigen::Matrix<double, Eigen::Dynamic, 2>& pts, double x0, double y0,
                     double scale, bool close) {
  std::string d;
  char buf[64];
  for (int j = 0; j < pts.rows(); ++j) {
    std::snprintf(buf, sizeof buf, "%s%.2f,%.2f ", j == 0 ? "M" : "L", x0 + scale * pts(j, 0),
                  y0 - scale * pts(j, 1));
    d += buf;
  }
  if (close) d += "Z";
  return d;
}

// One panel: a workspace slice (points in mm in the panel plane), the cell limits and the
// ellipse. (cx, cy) is the pixel position of the rest point.
template <typename Robot>
void writeSvg(const std::string& file, const Robot& robot, const Vec3& rest, double theta,
              double stroke, double lift, double cellStroke, double zMin, double zMax) {
  const double scale = 7.0;  // px per mm
  const Vec3 u(std::cos(theta), std::sin(theta), 0.0);
  const PointMatrix vs = verticalSlice(robot, rest, theta, kSliceSamples);
  const PointMatrix hs = horizontalSlice(robot, rest, kSliceSamples);
  Eigen::Matrix<double, Eigen::Dynamic, 2> v(vs.rows(), 2);            // vertical slice: along u, z
  Eigen::Matrix<double, Eigen::Dynamic, 2> h(hs.rows(), 2);            // horizontal slice: x, y
  Eigen::Matrix<double, Eigen::Dynamic, 2> e(kEllipseSamples + 1, 2);  // the gait ellipse
  for (int j = 0; j < vs.rows(); ++j) {
    const Vec3 d = vs.row(j).transpose() - rest;
    v(j, 0) = 1e3 * d.dot(u);
    v(j, 1) = 1e3 * d.z();
  }
  for (int j = 0; j < hs.rows(); ++j) {
    h(j, 0) = 1e3 * (hs(j, 0) - rest.x());
    h(j, 1) = 1e3 * (hs(j, 1) - rest.y());
  }
  for (int j = 0; j <= kEllipseSamples; ++j) {
    const double psi = kTwoPi * j / double(kEllipseSamples);
    e(j, 0) = 1e3 * stroke * std::cos(psi);
    e(j, 1) = 1e3 * lift * std::sin(psi);
  }
  const double w = kPanelSize;
  const double ht = kPanelSize;
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << 2 * w << "\" height=\"" << ht
      << "\" viewBox=\"0 0 " << 2 * w << " " << ht << "\" font-family=\"sans-serif\" "
      << "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // Left: vertical slice through the rest point along the push direction.
  const double cx = w / 2;
  const double cy = ht / 2;
  out << "<text x=\"10\" y=\"18\">" << Robot::kName << ": vertical slice along theta = " << theta
      << " rad (mm; z up)</text>\n";
  out << "<path d=\"" << pathData(v, cx, cy, scale, true)
      << "\" fill=\"#dbe9f6\" stroke=\"#2b6cb0\" stroke-width=\"1.5\"/>\n";
  out << "<rect x=\"" << cx - scale * 1e3 * cellStroke << "\" y=\"" << cy - scale * 1e3 * zMax
      << "\" width=\"" << 2 * scale * 1e3 * cellStroke << "\" height=\""
      << scale * 1e3 * (zMax - zMin)
      << "\" fill=\"none\" stroke=\"#718096\" stroke-dasharray=\"4 3\"/>\n";
  out << "<path d=\"" << pathData(e, cx, cy, scale, true)
      << "\" fill=\"none\" stroke=\"#c53030\" stroke-width=\"2\"/>\n";
  out << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"3\" fill=\"black\"/>\n";
  // Right: horizontal slice at the rest height.
  const double hx = w + w / 2;
  out << "<text x=\"" << w + 10 << "\" y=\"18\">horizontal slice at the rest height (mm)</text>\n";
  out << "<path d=\"" << pathData(h, hx, cy, scale, true)
      << "\" fill=\"#dbe9f6\" stroke=\"#2b6cb0\" stroke-width=\"1.5\"/>\n";
  out << "<line x1=\"" << hx - scale * 1e3 * stroke * u.x() << "\" y1=\""
      << cy + scale * 1e3 * stroke * u.y() << "\" x2=\"" << hx + scale * 1e3 * stroke * u.x()
      << "\" y2=\"" << cy - scale * 1e3 * stroke * u.y()
      << "\" stroke=\"#c53030\" stroke-width=\"2\"/>\n";
  out << "<circle cx=\"" << hx << "\" cy=\"" << cy << "\" r=\"3\" fill=\"black\"/>\n";
  out << "<text x=\"10\" y=\"" << ht - 10
      << "\">blue: reachable set; red: gait ellipse; dashed: cell prism</text>\n</svg>\n";
  deltaarray::io::writeText(file, out.str());  // all or nothing, a named error if it fails
}

template <typename Robot>
int run(const Robot& robot, const std::string& outDir, int steps) {
  const Grid grid;
  const double theta = 0.5;  // push direction, rad
  ControllerOptions options;
  options.restHeight = 0.0;
  // Wall fingertips (unused by a uniform field) must still lie inside the workspace.
  options.wallHeight = 0.5 * rayReach(robot, robot.homePosition(), Vec3::UnitZ());
  // The fingertip workspace: the robot's reachable set around its home pose, inside the cell.
  using Workspace = RobotWorkspace<Robot, CellPrismWorkspace<Grid>>;
  Workspace workspace(robot, Grid::kSize, robot.homePosition(),
                      CellPrismWorkspace<Grid>(grid, options.zMin, options.zMax));
  ArrayController<Grid, PhasePartition<2>, Ellipse, UniformField, Workspace> controller(
      grid, PhasePartition<2>{}, Ellipse{}, UniformField::fromAngle(theta, 0.15), workspace,
      options);

  PointMatrix rest(Grid::kSize, 3);
  for (int i = 0; i < Grid::kSize; ++i)
    rest.row(i) = controller.restPoint(i).transpose();
  const auto array = ArrayKinematics<Robot>::fromRestPoints(robot, rest);

  PointMatrix setpoints = controller.makeSetpointMatrix();
  PointMatrix commands = array.makeJointMatrix();
  ReachVector status = array.makeStatus();
  const bool rotary = std::strcmp(Robot::kName, "RotaryDelta") == 0;
  const double unit = rotary ? kDegPerRad : 1e3;  // degrees or mm
  const EllipseAmplitudes largest = largestEllipse(robot, robot.homePosition(), 0.4);
  std::printf("# %s 8x8 hex array, 2-phase gait, ellipse d1 %.1f mm d2 %.1f mm, theta %.2f rad\n",
              Robot::kName, 1e3 * controller.trajectory().stroke(),
              1e3 * controller.trajectory().lift(), theta);
  std::printf("# largest reachable ellipse of aspect 0.4 around home: d1 %.2f mm, d2 %.2f mm\n",
              1e3 * largest.d1, 1e3 * largest.d2);
  const char* const unitName = rotary ? "deg" : "mm";
  std::printf("step,t_s,delta,q0_%s,q1_%s,q2_%s\n", unitName, unitName, unitName);
  int unreachable = 0;
  int clamped = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = controller.period() * k / steps;
    clamped += controller.setpoints(t, setpoints).clamped;
    unreachable += array.inverse(setpoints, commands, status);
    for (int i = 0; i < Grid::kSize; ++i)
      std::printf("%d,%.4f,%d,%.4f,%.4f,%.4f\n", k, t, i, unit * commands(i, 0),
                  unit * commands(i, 1), unit * commands(i, 2));
  }
  std::printf("# %d setpoints clamped by the workspace, %d unreachable\n", clamped, unreachable);

  std::filesystem::create_directories(outDir);
  const std::string svg = outDir + "/workspace.svg";
  const Vec2 u(std::cos(theta), std::sin(theta));
  const double stroke = std::min(controller.trajectory().stroke(), workspace.maxStroke(0, u));
  writeSvg(svg, robot, robot.homePosition(), theta, stroke, controller.trajectory().lift(),
           workspace.bound().maxStroke(0, u), options.zMin, options.zMax);
  std::printf("# wrote %s\n", svg.c_str());
  return unreachable == 0 ? 0 : 1;
}

int kinematics(int argc, char** argv) {
  std::string outDir = "./out/kinematics";
  unsigned steps = 8;
  bool linear = false;
  examples::Cli cli("kinematics", "joint commands for one gait cycle of an 8 x 8 delta array");
  cli.out(outDir, "where workspace.svg goes")
      .integer("--steps", steps, 1u, 100000u, "N", "samples per gait cycle")
      .flag("--linear", linear, "use the linear delta instead of the rotary one");
  cli.parse(argc, argv);
  const int n = static_cast<int>(steps);
  return linear ? run(deltaarray::LinearDelta{}, outDir, n)
                : run(deltaarray::RotaryDelta{}, outDir, n);
}

}  // namespace

int main(int argc, char** argv) {
  return examples::run("kinematics", [&] { return kinematics(argc, argv); });
}
