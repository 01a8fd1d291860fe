// recordsCsv (io/csv.hpp): a summary's records as a CSV table, from one source.
#include <deltaarray/io/csv.hpp>
#include <deltaarray/io/json.hpp>

#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"

namespace da = deltaarray;

TEST(RecordsCsv, WritesOneLinePerRecordWithMissingResultsEmpty) {
  da::io::Json rows = da::io::Json::array();
  for (int k = 0; k < 2; ++k) {
    da::io::Json& r = rows.push(da::io::Json::object()).back();
    r["study"] = k ? "sizes" : "gaits";
    r["ok"] = k == 0;
    r["value"] = k ? da::test::kNaN : 0.1;
    r["none"] = nullptr;
  }
  EXPECT_EQ(da::io::recordsCsv(rows),
            "study,ok,value,none\ngaits,1,0.10000000000000001,\nsizes,0,,\n");
}

TEST(RecordsCsv, RejectsRecordsThatAreNotOneFlatTable) {
  da::io::Json rows = da::io::Json::array();
  rows.push(da::io::Json::object()).back()["a"] = 1;
  rows.push(da::io::Json::object()).back()["b"] = 1;
  da::test::expectInvalid([&] { da::io::recordsCsv(rows); },
                          "recordsCsv: record 1 has field 'b' where 'a' was expected");
  da::io::Json nested = da::io::Json::array();
  nested.push(da::io::Json::object()).back()["a"] = std::vector<double>{1.0};
  da::test::expectInvalid([&] { da::io::recordsCsv(nested); },
                          "recordsCsv: field 'a' of record 0 is an array or an object");
  da::io::Json comma = da::io::Json::array();
  comma.push(da::io::Json::object()).back()["a"] = "x,y";
  da::test::expectInvalid([&] { da::io::recordsCsv(comma); },
                          "recordsCsv: field 'a' of record 0 holds a comma, quote or line break");
  da::test::expectInvalid([] { da::io::recordsCsv(da::io::Json::array()); },
                          "recordsCsv: expected at least one record, got none");
  da::test::expectInvalid([] { da::io::recordsCsv(da::io::Json(1.0)); },
                          "Json::items: not an array");
}
