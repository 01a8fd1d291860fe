// Figure and table writers: well-formed output, bad input rejected.
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/io/io.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "test_support.hpp"

namespace da = deltaarray;

TEST(Json, WritesNestedValuesAndNonFiniteAsNull) {
  da::io::Json j;
  j["name"] = "attractor \"ideal\"";
  j["mean"] = 0.125;
  j["missing"] = da::test::kNaN;
  j["ok"] = true;
  j["errors"] = std::vector<double>{1.0, 2.5};
  da::io::Json rows = da::io::Json::array();
  da::io::Json row;
  row["k"] = 3;
  rows.push(row);
  j["rows"] = rows;
  const std::string s = j.dump();
  EXPECT_NE(s.find("\"name\": \"attractor \\\"ideal\\\"\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"mean\": 0.125"), std::string::npos);
  EXPECT_NE(s.find("\"missing\": null"), std::string::npos);
  EXPECT_NE(s.find("\"errors\": [1, 2.5]"), std::string::npos);
  EXPECT_NE(s.find("\"k\": 3"), std::string::npos);
  da::test::expectInvalid([&] { j["mean"].push(1.0); }, "Json::push: not an array");
}

TEST(Json, ParsesWhatItWritesAndReportsWhereTextIsNotJson) {
  da::io::Json j;
  j["name"] = "tab\there \"quoted\" \\ slash";
  j["values"] = std::vector<double>{1.5, -2e-7, 0.0};
  j["nested"]["ok"] = true;
  j["nested"]["missing"] = nullptr;
  const da::io::Json back = da::io::Json::parse(j.dump());
  EXPECT_EQ(back.dump(), j.dump());
  EXPECT_EQ(back.at("name").string(), "tab\there \"quoted\" \\ slash");
  EXPECT_EQ(back.at("values").at(1).number(), -2e-7);
  EXPECT_TRUE(back.at("nested").at("ok").boolean());
  EXPECT_TRUE(back.contains("nested"));
  EXPECT_FALSE(back.contains("other"));
  // \u escapes become UTF-8, surrogate pairs too.
  EXPECT_EQ(da::io::Json::parse(R"("\u00e9\u20ac\ud83d\ude00 \/")").string(),
            "\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80 /");
  EXPECT_EQ(da::io::Json::parse(" [ ] ").size(), 0u);
  da::test::expectInvalid([] { da::io::Json::parse("[1, 2"); },
                          "Json::parse: expected ',' or ']' at offset 5, got the end of the text");
  da::test::expectInvalid([] { da::io::Json::parse("{\"a\" 1}"); },
                          "Json::parse: expected ':' at offset 5, got '1}'");
  da::test::expectInvalid([] { da::io::Json::parse("01"); },
                          "Json::parse: expected the end of the text at offset 1");
  da::test::expectInvalid([] { da::io::Json::parse("NaN"); },
                          "Json::parse: expected a value at offset 0");
  da::test::expectInvalid([] { da::io::Json::parse("\"a\nb\""); }, "an escaped control character");
  da::test::expectInvalid([] { da::io::Json::parse(std::string(300, '[')); },
                          "256 levels of nesting");
  da::test::expectInvalid([&] { back.at("other"); }, "Json::at: no member 'other'");
}

TEST(Csv, RowsMustMatchTheHeader) {
  da::io::CsvWriter csv({"a", "b"});
  csv.row({1.0, 0.1});
  EXPECT_EQ(csv.str(), "a,b\n1,0.10000000000000001\n");
  da::test::expectInvalid([&] { csv.row({1.0}); }, "CsvWriter::row: expected 2 values, got 1");
}

TEST(Svg, ArrayFigureHasOnePolygonPerCell) {
  const da::HexGrid<3, 4> grid;
  da::io::SvgCanvas svg = da::io::arrayCanvas(grid, 300.0);
  da::io::drawCells(svg, grid, [](int) { return "#ccc"; });
  svg.arrow(grid.center(0), grid.center(5), "#000");
  const std::string s = svg.str();
  std::size_t polygons = 0;
  for (std::size_t p = s.find("<polygon"); p != std::string::npos; p = s.find("<polygon", p + 1))
    ++polygons;
  EXPECT_EQ(polygons, 12u + 1u);  // cells + the arrow head
  EXPECT_EQ(s.rfind("</svg>"), s.size() - 7);
  // y is flipped: a higher world point is drawn higher (smaller pixel y).
  EXPECT_LT(svg.px(grid.center(grid.index(2, 0))).y(), svg.px(grid.center(0)).y());
  da::test::expectInvalid([] { da::io::SvgCanvas(da::Box2(da::Vec2(0, 0), da::Vec2(0, 1))); },
                          "SvgCanvas: world region must have positive width and height");
  const da::Box2 unit(da::Vec2(0, 0), da::Vec2(1, 1));
  da::test::expectInvalid([&] { da::io::SvgCanvas(unit, 60.0, 40.0); },
                          "SvgCanvas: widthPx 60 leaves no room inside margins of 40 px");
}

TEST(LinePlot, SeriesLengthsMustMatch) {
  da::io::LinePlot plot("t", "x", "y");
  plot.add("a", {0, 1, 2}, {1, 4, 9}, true);
  plot.shadeX(0.5, 1.5);
  const std::string s = plot.str();
  EXPECT_NE(s.find("<polyline"), std::string::npos);
  EXPECT_NE(s.find(">a</text>"), std::string::npos);
  da::test::expectInvalid([&] { plot.add("b", {0, 1}, {1}); }, "LinePlot::add");
}

TEST(Json, CountsBecomeAnObjectInKeyOrder) {
  da::io::Json j;
  j["statuses"] = std::map<std::string, int>{{"tipped", 2}, {"ok", 7}};
  EXPECT_EQ(j.dump(), "{\n  \"statuses\": {\n    \"ok\": 7,\n    \"tipped\": 2\n  }\n}\n");
  EXPECT_EQ(da::io::Json(std::map<std::string, int>{}).dump(), "{}\n");
}

TEST(Markdown, TableHasAHeaderRuleAndRowsOfTheHeadersLength) {
  da::io::MarkdownTable md({"policy", "error (mm)"});
  md.row({"attractor", "1.0 ± 0.5"});
  EXPECT_EQ(md.str(), "| policy | error (mm) |\n|---|---|\n| attractor | 1.0 ± 0.5 |\n");
  da::test::expectInvalid([&] { md.row({"x"}); }, "MarkdownTable::row: expected 2 cells, got 1");
  da::test::expectInvalid([] { da::io::MarkdownTable({}); },
                          "MarkdownTable: header must not be empty");
}
