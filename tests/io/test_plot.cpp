// Charts (io/plot.hpp): where things are drawn, failures marked, bad input rejected.
#include <deltaarray/field/field.hpp>
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/array_figure.hpp>
#include <deltaarray/io/plot.hpp>
#include <deltaarray/io/rollout_figure.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace da = deltaarray;

namespace plot_test {

/// Every value of attribute @p name in the elements <@p tag ...> of @p svg, in order.
std::vector<double> attributes(const std::string& svg, const std::string& tag,
                               const std::string& name) {
  std::vector<double> out;
  const std::regex element("<" + tag + "[^>]*>");
  const std::regex attribute(" " + name + "=\"([-0-9.e]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element);
       it != std::sregex_iterator(); ++it) {
    std::smatch m;
    const std::string e = it->str();
    if (std::regex_search(e, m, attribute)) out.push_back(std::stod(m[1]));
  }
  return out;
}

TEST(HeatMap, OneColouredCellPerValueWithLabelsAndBadInputRefused) {
  const std::vector<std::vector<double>> v = {{0.0, 1.0}, {0.5, std::nan("")}};
  const std::string svg = da::io::heatMap(v, {"row a", "row b"}, {"left", "right"}, "title").str();
  EXPECT_EQ(attributes(svg, "rect", "width").size(), 4u);
  EXPECT_NE(svg.find("fill=\"#dc2840\""), std::string::npos);  // 0: red
  EXPECT_NE(svg.find("fill=\"#00d240\""), std::string::npos);  // 1: green
  EXPECT_NE(svg.find("fill=\"#bbbbbb\""), std::string::npos);  // NaN: grey
  for (const char* s : {"row a", "row b", "left", "right", "title", "0.50", "n/a"})
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  da::test::expectInvalid(
      [&] {
        da::io::heatMap(v, {"one"}, {"l", "r"}, "");
      },
      "one label per row");
  da::test::expectInvalid([&] { da::io::heatMap({{0.5}}, {"a"}, {"l", "r"}, ""); }, "row 0 has 1");
  da::test::expectInvalid([&] { da::io::heatMap({{1.5, 0}}, {"a"}, {"l", "r"}, ""); }, "[0, 1]");
}

}  // namespace plot_test

TEST(PlotTicks, StepsAreOneTwoOrFiveTimesAPowerOfTenGivingAboutFiveTicks) {
  EXPECT_DOUBLE_EQ(da::io::detail::niceStep(10.0), 2.0);
  EXPECT_DOUBLE_EQ(da::io::detail::niceStep(1.0), 0.2);
  EXPECT_DOUBLE_EQ(da::io::detail::niceStep(7.3), 2.0);
  EXPECT_DOUBLE_EQ(da::io::detail::niceStep(0.049), 0.01);
  EXPECT_DOUBLE_EQ(da::io::detail::niceStep(2400.0), 500.0);
  const std::vector<double> t = da::io::detail::ticks(-0.3, 1.0, 0.2);
  ASSERT_EQ(t.size(), 7u);  // -0.2 ... 1.0
  EXPECT_NEAR(t.front(), -0.2, 1e-12);
  EXPECT_NEAR(t.back(), 1.0, 1e-12);
}

TEST(LinePlot, DrawsInsideItsBoxOfASharedFigure) {
  da::io::SvgWriter svg(800, 300);
  da::io::LinePlot left("left", "x", "y"), right("right", "x", "y");
  left.add("a", {0, 1, 2}, {0, 1, 4}, true);
  right.add("b", {0, 1, 2}, {3, 2, 1}, true);
  left.draw(svg, {0, 0, 400, 300});
  right.draw(svg, {400, 0, 400, 300});
  const std::vector<double> cx = plot_test::attributes(svg.str(), "circle", "cx");
  ASSERT_EQ(cx.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(cx[static_cast<std::size_t>(k)], 0.0);
    EXPECT_LT(cx[static_cast<std::size_t>(k)], 400.0);
    EXPECT_GT(cx[static_cast<std::size_t>(k) + 3], 400.0);
    EXPECT_LT(cx[static_cast<std::size_t>(k) + 3], 800.0);
  }
  // Equal x steps are equal pixel steps; y grows upwards.
  EXPECT_NEAR(cx[1] - cx[0], cx[2] - cx[1], 1e-9);
  const std::vector<double> cy = plot_test::attributes(svg.str(), "circle", "cy");
  EXPECT_LT(cy[2], cy[1]);
  EXPECT_LT(cy[1], cy[0]);
  // Quadratic data: the pixel rise from x = 1 to 2 is three times the one from 0 to 1.
  EXPECT_NEAR((cy[1] - cy[2]) / (cy[0] - cy[1]), 3.0, 1e-9);
}

TEST(LinePlot, MissingValuesAreGapsOrFailureCrosses) {
  const std::vector<double> x = {1, 2, 3}, y = {1.0, da::test::kNaN, 2.0};
  da::io::LinePlot gaps("t", "x", "y"), failures("t", "x", "y");
  gaps.add({"s", x, y, "#123456", true, false});
  failures.add({"s", x, y, "#123456", true, true});
  const std::string g = gaps.str(), f = failures.str();
  EXPECT_EQ(da::test::countOf(g, "<circle"), 2u);
  EXPECT_EQ(da::test::countOf(f, "<circle"), 2u);
  // A cross is two more segments in the series colour than the legend's one.
  EXPECT_EQ(da::test::countOf(g, "<line") + 2, da::test::countOf(f, "<line"));
  EXPECT_EQ(da::test::countOf(g, "stroke=\"#123456\"") + 2,
            da::test::countOf(f, "stroke=\"#123456\""));
}

TEST(LinePlot, ReferenceLineAndZeroBasedAxis) {
  da::io::LinePlot plot("t", "x", "y");
  plot.add("s", {2, 4}, {1, 6}).referenceX(8.0, "paper: 8x").yFromZero();
  const std::string s = plot.str();
  EXPECT_NE(s.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(s.find(">paper: 8x</text>"), std::string::npos);
  EXPECT_NE(s.find(">0</text>"), std::string::npos);  // y from zero: a 0 tick label
  da::test::expectInvalid([&] { plot.referenceX(da::test::kNaN, "x"); },
                          "LinePlot::referenceX: x must be finite");
  da::io::SvgWriter svg(100, 100);
  da::test::expectInvalid(
      [&] {
        plot.draw(svg, {0, 0, 100, 100});
      },
      "LinePlot::draw: the box must be finite and at least 120 x 120 px");
}

TEST(BarPlot, BarHeightsAreProportionalToTheValues) {
  da::io::BarPlot bars("speed", "mm/s");
  bars.add("a", 1.0).add("b", 2.0, "#abcdef").add("none", da::test::kNaN);
  const std::string s = bars.str();
  std::vector<double> h;
  for (const char* colour : {da::io::paletteColor(0), "#abcdef"}) {
    const std::regex bar("<rect[^>]*height=\"([-0-9.e]+)\" fill=\"" + std::string(colour) + "\"");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(s, m, bar)) << colour;
    h.push_back(std::stod(m[1]));
  }
  EXPECT_NEAR(h[1] / h[0], 2.0, 1e-9);
  EXPECT_NE(s.find(">n/a</text>"), std::string::npos);  // no result: no bar, a note
  da::test::expectInvalid([&] { bars.add("c", -1.0); },
                          "BarPlot::add: bar 'c' must not be negative, got -1");
  da::test::expectInvalid([] { da::io::BarPlot("empty", "y").str(); },
                          "BarPlot::draw: 'empty' has no bars");
}

TEST(RolloutFigure, FieldArrowsPathAndFootprintsAreDrawn) {
  const da::HexGrid<3, 4> grid;
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 300.0);
  const da::Vec2 goal = grid.center(5);
  // Zero velocity at the attractor's own centre: every delta but the one at the goal.
  da::io::drawFieldArrows(svg, grid, da::RadialAttractor(goal, 2.0, 2.0));
  const std::string arrows = svg.str();
  EXPECT_EQ(da::test::countOf(arrows, "<polygon"), 11u);  // one arrow head per moving delta
  da::ObjectTrajectory traj;
  for (int k = 0; k < 5; ++k) {
    da::ObjectSample s;
    s.t = k;
    s.position = da::Vec3(0.01 * k, 0.02, 0.01);
    traj.push_back(s);
  }
  da::io::drawPath(svg, traj, "#111", 1.6, 2);
  da::io::drawFootprint(svg, da::ObjectSpec::cuboid(0.05, 0.05, 0.01, 0.1), traj.back(), "none",
                        "#000", 1.0, "6,4");
  da::io::drawCross(svg, goal);
  const std::string s = svg.str();
  EXPECT_EQ(da::test::countOf(s, "<polyline"), 1u);
  EXPECT_EQ(da::test::countOf(s, "<circle"), 3u);  // samples 0, 2, 4
  EXPECT_EQ(da::test::countOf(s, "stroke-dasharray=\"6,4\""), 1u);
  da::test::expectInvalid([&] { da::io::drawPath(svg, traj, "#111", 1.6, -1); },
                          "drawPath: dotEvery must be >= 0, got -1");
}

TEST(RolloutFigure, APoseIsItsFootprintAndAHeadingMarkAlongBodyX) {
  const da::HexGrid<3, 4> grid;
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 300.0);
  da::ObjectSample s;
  s.position = da::Vec3(grid.bounds().center().x(), grid.bounds().center().y(), 0.01);
  s.orientation = Eigen::AngleAxisd(da::kPi / 2, da::Vec3::UnitZ());
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.04, 0.02, 0.01, 0.1);
  da::io::drawPose(svg, plate, s, "none", "#123456");
  const std::string out = svg.str();
  EXPECT_EQ(da::test::countOf(out, "<polygon"), 1u);
  const std::regex mark(
      "<line x1=\"([-0-9.e]+)\" y1=\"([-0-9.e]+)\" x2=\"([-0-9.e]+)\" y2=\"([-0-9.e]+)\" "
      "stroke=\"#123456\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, mark)) << out;
  // Heading pi / 2: the mark points up the page (pixel y falls), half the body-x side long.
  EXPECT_NEAR(std::stod(m[3]), std::stod(m[1]), 1e-6);
  EXPECT_NEAR(std::stod(m[2]) - std::stod(m[4]), 0.02 * svg.scale(), 1e-3);
}

// A polygon's heading mark reaches its outline along body +x, not its bounding circle: a
// rectangle given as a polygon's reaches where the cuboid's does; a star's (tip or notch on
// the axis) ends on its outline, at the farthest crossing; a polygon pose is drawn from its
// vertices (one <polygon> of 10 points).
TEST(RolloutFigure, APolygonsHeadingMarkEndsOnItsOutline) {
  EXPECT_EQ(da::io::headingMarkLength(da::ObjectSpec::cuboid(0.04, 0.02, 0.01, 0.1)), 0.02);
  EXPECT_EQ(da::io::headingMarkLength(da::ObjectSpec::disk(0.03, 0.01, 0.1)), 0.03);
  da::Polygon2 rect(2, 4);
  rect << -0.02, 0.02, 0.02, -0.02, -0.01, -0.01, 0.01, 0.01;
  EXPECT_NEAR(
      da::io::headingMarkLength(da::ObjectSpec::shaped(da::PlanarShape::polygon(rect, 0.01, 0.1))),
      0.02, 1e-15);
  for (const char* name : {"star", "cross", "triangle"}) {
    const da::ObjectSpec object = da::ObjectSpec::shaped(da::benchmarkShape(name));
    const double l = da::io::headingMarkLength(object);
    EXPECT_GT(l, 0.0) << name;
    EXPECT_LE(l, object.planarShape->boundingRadius()) << name;
    EXPECT_NEAR(object.footprintSignedDistanceLocal(da::Vec2(l, 0.0)), 0.0, 1e-12) << name;
    for (double beyond = 1e-6; beyond < object.planarShape->boundingRadius(); beyond += 1e-4)
      EXPECT_LT(object.footprintSignedDistanceLocal(da::Vec2(l + beyond, 0.0)), 0.0) << name;
  }
  const da::HexGrid<3, 4> grid;
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 300.0);
  da::io::drawPose(svg, da::ObjectSpec::shaped(da::benchmarkShape("star")),
                   da::Pose2(grid.bounds().center(), 0.3), "none", "#123456");
  const std::string out = svg.str();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("<polygon points=\"([^\"]*)\""))) << out;
  EXPECT_EQ(da::test::countOf(m[1].str(), ","), 10u);  // one "x,y" per vertex
}

TEST(ArrayFigure, DeltaScoresShadeTheirCellsAndLabelTheHighOnes) {
  const da::HexGrid<3, 4> grid;
  std::vector<double> scores(12, 0.0);
  scores[2] = 4.0;    // the top: full red, labelled
  scores[7] = 2.0;    // half the top: labelled
  scores[9] = 0.5;    // below a quarter of the top: shaded, not labelled
  scores[10] = -1.0;  // below zero: white
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 300.0);
  da::io::drawDeltaScores(svg, grid, scores);
  const std::string s = svg.str();
  EXPECT_EQ(da::test::countOf(s, "fill=\"#ff3737\""), 1u);  // 255 - 200
  EXPECT_EQ(da::test::countOf(s, "fill=\"#ff9b9b\""), 1u);  // 255 - 100
  EXPECT_EQ(da::test::countOf(s, "fill=\"#ffe6e6\""), 1u);  // 255 - 25
  EXPECT_EQ(da::test::countOf(s, "fill=\"#ffffff\""), 9u);  // zero and below
  EXPECT_EQ(da::test::countOf(s, ">4.00<"), 1u);
  EXPECT_EQ(da::test::countOf(s, ">2.00<"), 1u);
  EXPECT_EQ(da::test::countOf(s, ">0.50<"), 0u);
  da::test::expectInvalid(
      [&] {
        da::io::drawDeltaScores(svg, grid, {1.0, 2.0});
      },
      "drawDeltaScores: scores must hold one value per delta (12), got 2");
  scores[3] = std::nan("");
  da::test::expectInvalid([&] { da::io::drawDeltaScores(svg, grid, scores); },
                          "drawDeltaScores: score of delta 3 must be finite, got nan");
  scores[3] = 0.0;
  da::test::expectInvalid([&] { da::io::drawDeltaScores(svg, grid, scores, 1.5); },
                          "drawDeltaScores: labelShare must be in [0, 1], got 1.5");
}
