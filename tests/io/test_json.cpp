// io/json.hpp: numbers round-trip exactly, out-of-range numbers, nesting and invalid UTF-8
// are named errors.
#include <deltaarray/io/io.hpp>

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

#include "test_support.hpp"

namespace json_test {

namespace da = deltaarray;
using da::io::Json;

std::uint64_t bitsOf(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// A value's text without dump()'s final newline.
std::string textOf(const Json& j) {
  const std::string s = j.dump();
  return s.substr(0, s.size() - 1);
}

// Before: "%.10g", so 0.1 + 0.2, 1/3 and 12345678901 came back as other numbers.
TEST(JsonNumbers, DoublesRoundTripBitForBit) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           0.1 + 0.2,
                           1e-300,
                           12345678901.0,
                           -0.0,
                           0.0,
                           DBL_MAX,
                           -DBL_MAX,
                           DBL_MIN,
                           std::numeric_limits<double>::denorm_min(),
                           9007199254740993.0,  // 2^53 + 1 rounds to 2^53: still exact
                           9007199254740994.0,
                           1e21,
                           -2.5e-7,
                           3.141592653589793,
                           123456.789};
  for (double x : values) {
    const Json back = Json::parse(textOf(Json(x)));
    EXPECT_EQ(bitsOf(back.number()), bitsOf(x)) << textOf(Json(x));
    EXPECT_EQ(back.dump(), Json(x).dump());
  }
  // Shortest round-trip text, integers without exponent.
  EXPECT_EQ(textOf(Json(0.1)), "0.1");
  EXPECT_EQ(textOf(Json(1.0 / 3.0)), "0.3333333333333333");
  EXPECT_EQ(textOf(Json(0.1 + 0.2)), "0.30000000000000004");
  EXPECT_EQ(textOf(Json(12345678901.0)), "12345678901");
  EXPECT_EQ(textOf(Json(-0.0)), "-0");
  EXPECT_EQ(textOf(Json(DBL_MAX)), "1.7976931348623157e+308");
  EXPECT_EQ(textOf(Json(std::nan(""))), "null");
}

// Before: translate --seed 12345678901 wrote "seed": 1.23456789e+10.
TEST(JsonNumbers, IntegersKeepEveryDigit) {
  const std::uint64_t seed = 12345678901u;
  EXPECT_EQ(textOf(Json(seed)), "12345678901");
  const std::uint64_t biggest = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(textOf(Json(biggest)), "18446744073709551615");
  const long long smallest = std::numeric_limits<long long>::min();
  EXPECT_EQ(textOf(Json(smallest)), "-9223372036854775808");
  EXPECT_EQ(textOf(Json(9007199254740993LL)), "9007199254740993");  // 2^53 + 1: no double
  for (const char* text : {"12345678901", "18446744073709551615", "-9223372036854775808",
                           "9007199254740993", "0", "-1"})
    EXPECT_EQ(textOf(Json::parse(text)), text);
  EXPECT_EQ(Json::parse("9007199254740993").integer(), 9007199254740993LL);
  EXPECT_EQ(Json::parse("-9223372036854775808").integer(), smallest);
  EXPECT_EQ(Json::parse("3.0").integer(), 3);
  EXPECT_EQ(Json::parse("12345678901").number(), 12345678901.0);
  // Beyond 64 bits an integer is a double.
  EXPECT_EQ(Json::parse("18446744073709551616").number(), 18446744073709551616.0);
  da::test::expectInvalid([] { Json::parse("0.5").integer(); },
                          "Json::integer: not an integer in the range of long long, got 0.5");
  da::test::expectInvalid([] { Json::parse("18446744073709551615").integer(); },
                          "Json::integer: not an integer");
  EXPECT_EQ(bitsOf(Json::parse("-0").number()), bitsOf(-0.0));
}

// Before: 1e400 parsed as DBL_MAX although the header said +-HUGE_VAL; JSON cannot hold
// infinity, and the library never passes a non-finite number along silently.
TEST(JsonNumbers, NumbersBeyondTheRangeOfDoubleAreAnError) {
  da::test::expectInvalid(
      [] { Json::parse("1e400"); },
      "Json::parse: expected a number within the range of double (JSON cannot hold infinity) "
      "at offset 0, got '1e400'");
  da::test::expectInvalid([] { Json::parse("[1, -1e400]"); }, "range of double");
  da::test::expectInvalid([] { Json::parse("1" + std::string(400, '0')); }, "range of double");
  // Too small for a double: 0 (or a subnormal), the nearest double, as JSON allows.
  EXPECT_EQ(Json::parse("1e-400").number(), 0.0);
  EXPECT_EQ(Json::parse("5e-324").number(), std::numeric_limits<double>::denorm_min());
}

// Before: the limit counted values, not levels, so 257 nested arrays were accepted.
TEST(JsonParse, NestingIsLimitedToMaxDepthLevels) {
  static_assert(Json::kMaxDepth == 256);
  const int n = Json::kMaxDepth;
  const std::string deepest = std::string(n, '[') + std::string(n, ']');
  EXPECT_EQ(Json::parse(deepest).size(), 1u);
  da::test::expectInvalid([&] { Json::parse("[" + deepest + "]"); },
                          "Json::parse: expected at most 256 levels of nesting (Json::kMaxDepth) "
                          "at offset 256");
  std::string objects;
  for (int k = 0; k < n; ++k)
    objects += "{\"a\":";
  EXPECT_NO_THROW(Json::parse(objects + "1" + std::string(n, '}')));
  da::test::expectInvalid([&] { Json::parse(objects + "[1]" + std::string(n, '}')); },
                          "256 levels of nesting");
}

// Before: any byte >= 0x80 was copied into the string unchecked.
TEST(JsonParse, InvalidUtf8IsRejected) {
  EXPECT_EQ(Json::parse("\"\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xf4\x8f\xbf\xbf\"").string(),
            "\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xf4\x8f\xbf\xbf");
  const char* bad[] = {
      "\xc0\xaf",          // overlong '/'
      "\xe0\x80\xaf",      // overlong, three bytes
      "\xf0\x80\x80\xaf",  // overlong, four bytes
      "\xed\xa0\x80",      // a surrogate, U+D800
      "\xed\xbf\xbf",      // U+DFFF
      "\xf4\x90\x80\x80",  // beyond U+10FFFF
      "\xe2\x82",          // truncated
      "\xf0\x9f\x98",      // truncated
      "\x80",              // a lone continuation byte
      "\xff",
  };
  for (const char* b : bad) {
    da::test::expectInvalid([&] { Json::parse(std::string("\"ab") + b + "\""); },
                            "Json::parse: expected valid UTF-8 at offset 3");
    EXPECT_EQ(Json::invalidUtf8(std::string("ab") + b), 2u);
  }
  da::test::expectInvalid([] { Json::parse("{\"k\xc0\":1}"); }, "valid UTF-8 at offset 3");
  // \u escapes: a surrogate must be a high one followed by a low one.
  da::test::expectInvalid([] { Json::parse(R"("\udc00")"); },
                          "expected a high surrogate before a low one at offset 1");
  da::test::expectInvalid([] { Json::parse(R"("\ud800")"); },
                          "expected a low surrogate after a high one at offset 7");
  da::test::expectInvalid([] { Json::parse(R"("\ud800x")"); }, "a low surrogate after a high");
  da::test::expectInvalid([] { Json::parse(R"("\ud800\u0041")"); }, "a low surrogate");
}

TEST(JsonDump, RefusesToWriteInvalidUtf8) {
  Json j;
  j["ok"] = "\xc3\xa9";
  EXPECT_NO_THROW(j.dump());
  j["bad"] = std::string("caf\xc3");
  da::test::expectInvalid(
      [&] { j.dump(); },
      "Json::dump: strings must be valid UTF-8, got byte 0xc3 at offset 3 of a 4-byte string");
  Json k;
  k["\xed\xa0\x80"] = 1;
  da::test::expectInvalid([&] { k.dump(); }, "Json::dump: strings must be valid UTF-8");
}

// The compact writer (the replay page's record) writes numbers and strings as Json does.
TEST(JsonWriter, WritesCompactTextWithJsonsNumbersAndStrings) {
  da::io::JsonWriter w;
  w.open('{');
  w.key("n");
  w.open('[');
  w.integer(12345678901LL);
  w.number(0.1 + 0.2);
  w.number(-0.0);
  w.number(std::optional<double>());
  w.number(std::nan(""));
  w.boolean(true);
  w.close(']');
  w.key("s");
  w.string("a\"b\\c\nd\t<&>");
  w.close('}');
  EXPECT_EQ(w.str(), R"({"n":[12345678901,0.30000000000000004,-0,null,null,true],)"
                     R"("s":"a\"b\\c\nd\u0009<&>"})");
  const Json back = Json::parse(w.str());
  EXPECT_EQ(back.at("n").at(1).number(), 0.1 + 0.2);
  EXPECT_EQ(back.at("s").string(), "a\"b\\c\nd\t<&>");
  Json same;
  same["s"] = "a\"b\\c\nd\t<&>";
  EXPECT_NE(same.dump().find(R"("a\"b\\c\nd\u0009<&>")"), std::string::npos) << same.dump();
  // In an HTML page no string may open or close an element.
  da::io::JsonWriter html("Test", true);
  html.string("</script><b>&");
  EXPECT_EQ(html.str(), R"("\u003c/script\u003e\u003cb\u003e\u0026")");
  EXPECT_EQ(Json::parse(html.str()).string(), "</script><b>&");
  da::io::JsonWriter bad("Test");
  da::test::expectInvalid([&] { bad.string("\xff"); },
                          "Test: strings must be valid UTF-8, got byte 0xff at offset 0");
}

}  // namespace json_test
