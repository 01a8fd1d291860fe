#pragma once
/// @file
/// A small JSON value for result summaries (summary.json). Non-finite numbers are written as
/// null: JSON has no NaN, and a missing result must not read as a number. Json::parse reads
/// such text back (and any other JSON text: RFC 8259).
///
/// Numbers round-trip exactly: an integer given as one (int, long, std::uint64_t, ...) is
/// written with all its digits, a double with the fewest significant digits (at most 17) that
/// read back to the same double, so `Json::parse(Json(x).dump()).number() == x` bit for bit
/// for every finite x (-0.0 included). Text is UTF-8: parse() rejects invalid UTF-8 (overlong
/// forms, surrogates, truncated sequences, lone \u surrogates), and dump() refuses to write a
/// string that is not valid UTF-8.

#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <locale>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/io/text_file.hpp"

namespace deltaarray::detail {

/// The length (1 to 4) of the valid UTF-8 sequence at @p s[@p i], 0 if there is none
/// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF, no truncation).
inline std::size_t jsonUtf8Length(const std::string& s, std::size_t i) {
  auto at = [&](std::size_t k) {
    return i + k < s.size() ? static_cast<unsigned>(static_cast<unsigned char>(s[i + k])) : 0u;
  };
  auto next = [&](std::size_t k, unsigned lo, unsigned hi) { return at(k) >= lo && at(k) <= hi; };
  const unsigned c = at(0);
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return next(1, 0x80, 0xBF) ? 2 : 0;  // C0, C1: overlong
  if (c >= 0xE0 && c <= 0xEF) {
    const unsigned lo = c == 0xE0 ? 0xA0 : 0x80;  // E0 80-9F: overlong
    const unsigned hi = c == 0xED ? 0x9F : 0xBF;  // ED A0-BF: surrogates
    return next(1, lo, hi) && next(2, 0x80, 0xBF) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    const unsigned lo = c == 0xF0 ? 0x90 : 0x80;  // F0 80-8F: overlong
    const unsigned hi = c == 0xF4 ? 0x8F : 0xBF;  // F4 90-: beyond U+10FFFF
    return next(1, lo, hi) && next(2, 0x80, 0xBF) && next(3, 0x80, 0xBF) ? 4 : 0;
  }
  return 0;  // a continuation byte, or F5-FF
}

/// @p text (a valid JSON number) as a double; NaN if it is beyond the range of double.
inline double jsonReadDouble(const std::string& text) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double v = 0.0;
  in >> v;  // overflow sets failbit (and v to +-DBL_MAX); underflow gives 0 or a subnormal
  return in.fail() || !std::isfinite(v) ? std::numeric_limits<double>::quiet_NaN() : v;
}

/// Appends the JSON text of @p v: null if it is not finite, the integer digits when it holds
/// an integer below 2^53 (-0.0 as -0), else the shortest of %.15g, %.16g, %.17g that reads
/// back to the same double (17 always does). Locale-independent.
inline void appendJsonDouble(std::string& out, double v) {
  constexpr double kTwo53 = 9007199254740992.0;
  if (!std::isfinite(v)) {
    out += "null";
  } else if (v == 0.0) {
    out += std::signbit(v) ? "-0" : "0";
  } else if (std::floor(v) == v && std::fabs(v) < kTwo53) {
    out += std::to_string(static_cast<long long>(v));
  } else {
    std::string text;
    for (int digits = 15; digits <= 17; ++digits) {
      std::ostringstream o;
      o.imbue(std::locale::classic());
      o << std::setprecision(digits) << v;
      text = o.str();
      if (jsonReadDouble(text) == v) break;
    }
    out += text;
  }
}

/// Appends @p s as a quoted JSON string: '"' and '\\' escaped, a newline as \\n, other
/// control characters as \\u00XX; with @p htmlSafe also '<', '>' and '&', so the text cannot
/// close or open an element of the HTML page it is embedded in.
/// @throws invalid_argument "<where>: strings must be valid UTF-8, got byte 0xXX at offset
///   N of a K-byte string": JSON text is UTF-8, and a byte sequence cannot be escaped into it.
inline void appendJsonString(std::string& out, const std::string& s, const char* where,
                             bool htmlSafe = false) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = jsonUtf8Length(s, i);
    DELTAARRAY_CHECK(n != 0, where << ": strings must be valid UTF-8, got byte 0x" << std::hex
                                   << static_cast<unsigned>(static_cast<unsigned char>(s[i]))
                                   << std::dec << " at offset " << i << " of a " << s.size()
                                   << "-byte string");
    i += n;
  }
  out += '"';
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (u < 0x20 || (htmlSafe && (c == '<' || c == '>' || c == '&'))) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(u));
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

}  // namespace deltaarray::detail

namespace deltaarray::io {

/// A JSON value: null, bool, number, string, array or object (keys keep insertion order).
class Json {
 public:
  enum class Type { kNull, kBoolean, kNumber, kString, kArray, kObject };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::kBoolean), bool_(b) {}
  Json(double v) : type_(Type::kNumber), number_(v) {}
  /// An integer, written with all its digits (not rounded to a double).
  Json(long long v)
      : type_(Type::kNumber), number_(static_cast<double>(v)), exact_(Exact::kSigned), signed_(v) {}
  Json(int v) : Json(static_cast<long long>(v)) {}
  Json(long v) : Json(static_cast<long long>(v)) {}
  /// An unsigned integer, written with all its digits (up to 2^64 - 1).
  Json(unsigned long long v) : type_(Type::kNumber), number_(static_cast<double>(v)) {
    if (v <= static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
      exact_ = Exact::kSigned;
      signed_ = static_cast<long long>(v);
    } else {
      exact_ = Exact::kUnsigned;
      unsigned_ = v;
    }
  }
  Json(unsigned v) : Json(static_cast<unsigned long long>(v)) {}
  Json(unsigned long v) : Json(static_cast<unsigned long long>(v)) {}
  Json(const char* s) : type_(Type::kString), string_(s) {}
  Json(std::string s) : type_(Type::kString), string_(std::move(s)) {}
  Json(const std::vector<double>& v) : type_(Type::kArray) {
    for (double x : v)
      items_.emplace_back(x);
  }
  /// An object of counts, e.g. outcomes per status name (keys in the map's order).
  Json(const std::map<std::string, int>& counts) : type_(Type::kObject) {
    for (const auto& [key, count] : counts)
      members_.emplace_back(key, Json(count));
  }

  static Json array() {
    Json j;
    j.type_ = Type::kArray;
    return j;
  }
  static Json object() {
    Json j;
    j.type_ = Type::kObject;
    return j;
  }

  /// Deepest nesting of arrays and objects parse() accepts (a top-level `[]` is 1 level): a
  /// deeper text cannot overflow the stack.
  static constexpr int kMaxDepth = 256;

  Type type() const { return type_; }
  /// The number of a number value (an integer beyond 2^53 rounded to the nearest double).
  /// @throws invalid_argument for other types.
  double number() const {
    DELTAARRAY_CHECK(type_ == Type::kNumber, "Json::number: not a number");
    return number_;
  }
  /// The exact value of an integral number in the range of long long (given as an integer,
  /// parsed from digits without fraction or exponent, or a double holding an integer).
  /// @throws invalid_argument for other types, fractions and integers out of that range.
  long long integer() const {
    DELTAARRAY_CHECK(type_ == Type::kNumber, "Json::integer: not a number");
    if (exact_ == Exact::kSigned) return signed_;
    constexpr double kTwo63 = 9223372036854775808.0;
    DELTAARRAY_CHECK(
        exact_ == Exact::kNone && std::floor(number_) == number_ && number_ >= -kTwo63 &&
            number_ < kTwo63,
        "Json::integer: not an integer in the range of long long, got " << formatNumber());
    return static_cast<long long>(number_);
  }

  /// The text of a string value. @throws invalid_argument for other types.
  const std::string& string() const {
    DELTAARRAY_CHECK(type_ == Type::kString, "Json::string: not a string");
    return string_;
  }
  /// The value of a boolean. @throws invalid_argument for other types.
  bool boolean() const {
    DELTAARRAY_CHECK(type_ == Type::kBoolean, "Json::boolean: not a boolean");
    return bool_;
  }
  /// The last element of an array. @throws invalid_argument if this is not a non-empty array.
  Json& back() {
    DELTAARRAY_CHECK(type_ == Type::kArray && !items_.empty(), "Json::back: not a non-empty array");
    return items_.back();
  }
  /// The elements of an array. @throws invalid_argument for other types.
  const std::vector<Json>& items() const {
    DELTAARRAY_CHECK(type_ == Type::kArray, "Json::items: not an array");
    return items_;
  }
  /// The (key, value) members of an object, in insertion order.
  /// @throws invalid_argument for other types.
  const std::vector<std::pair<std::string, Json>>& members() const {
    DELTAARRAY_CHECK(type_ == Type::kObject, "Json::members: not an object");
    return members_;
  }

  /// Appends to an array. @throws invalid_argument if this is not an array.
  Json& push(Json v) {
    DELTAARRAY_CHECK(type_ == Type::kArray, "Json::push: not an array");
    items_.push_back(std::move(v));
    return *this;
  }

  /// Member @p key of an object, created (null) if absent. A null value becomes an object.
  /// @throws invalid_argument if this is neither an object nor null.
  Json& operator[](const std::string& key) {
    if (type_ == Type::kNull) type_ = Type::kObject;
    DELTAARRAY_CHECK(type_ == Type::kObject, "Json::operator[]: not an object (key " << key << ")");
    for (auto& kv : members_)
      if (kv.first == key) return kv.second;
    members_.emplace_back(key, Json());
    return members_.back().second;
  }

  /// The number of members of an object or elements of an array (0 for other types).
  std::size_t size() const {
    return type_ == Type::kObject ? members_.size() : type_ == Type::kArray ? items_.size() : 0;
  }
  /// Whether this is an object with member @p key.
  bool contains(const std::string& key) const {
    if (type_ != Type::kObject) return false;
    for (const auto& kv : members_)
      if (kv.first == key) return true;
    return false;
  }
  /// Member @p key of an object. @throws invalid_argument if this is not an object or has no
  ///   such member.
  const Json& at(const std::string& key) const {
    DELTAARRAY_CHECK(type_ == Type::kObject, "Json::at: not an object (key " << key << ")");
    for (const auto& kv : members_)
      if (kv.first == key) return kv.second;
    DELTAARRAY_CHECK(false, "Json::at: no member '" << key << "'");
    return *this;  // not reached
  }
  /// Element @p index of an array. @throws invalid_argument for other types or a bad index.
  const Json& at(std::size_t index) const {
    DELTAARRAY_CHECK(type_ == Type::kArray, "Json::at: not an array (index " << index << ")");
    DELTAARRAY_CHECK(index < items_.size(),
                     "Json::at: index must be in [0, " << items_.size() << "), got " << index);
    return items_[index];
  }

  /// The value of JSON text @p text (RFC 8259: one value, surrounded by white space only;
  /// numbers become doubles, and integers without fraction or exponent that fit in 64 bits
  /// keep their exact value (integer()); \u escapes become UTF-8; duplicate keys are kept in
  /// order).
  /// @throws invalid_argument "Json::parse: expected ... at offset N, got ..." for text that
  ///   is not JSON, for a number beyond the range of double (such as 1e400: JSON cannot hold
  ///   infinity, and it is not silently made +-HUGE_VAL or DBL_MAX; a number too small for a
  ///   double becomes 0 or a subnormal, as JSON allows), for nesting deeper than kMaxDepth and
  ///   for strings that are not valid UTF-8.
  static Json parse(const std::string& text) {
    std::size_t pos = 0;
    Json v = parseValue(text, pos, 0);
    skipSpace(text, pos);
    if (pos != text.size()) parseError(text, pos, "the end of the text");
    return v;
  }

  /// Serialised text with two-space indentation.
  /// @throws invalid_argument "Json::dump: ..." if a string or key is not valid UTF-8.
  std::string dump() const {
    std::string o;
    write(o, 0);
    o += '\n';
    return o;
  }

  /// Writes dump() to @p path, all or nothing (writeTextAtomically()).
  /// @throws io_error "Json::save: cannot write PATH: reason" if the file cannot be written
  ///   (@p path is then as it was); invalid_argument as dump().
  void save(const std::string& path) const { writeTextAtomically(path, dump(), "Json::save"); }

  /// The offset of the first byte of @p s that does not begin a valid UTF-8 sequence
  /// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF, no truncated
  /// sequence), or std::string::npos if all of @p s is valid UTF-8.
  static std::size_t invalidUtf8(const std::string& s) {
    for (std::size_t i = 0; i < s.size();) {
      const std::size_t n = deltaarray::detail::jsonUtf8Length(s, i);
      if (n == 0) return i;
      i += n;
    }
    return std::string::npos;
  }

 private:
  void write(std::string& o, int indent) const {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    switch (type_) {
      case Type::kNull:
        o += "null";
        break;
      case Type::kBoolean:
        o += bool_ ? "true" : "false";
        break;
      case Type::kNumber:
        o += formatNumber();
        break;
      case Type::kString:
        deltaarray::detail::appendJsonString(o, string_, "Json::dump");
        break;
      case Type::kArray: {
        bool flat = true;
        for (const auto& it : items_)
          flat = flat && it.type_ != Type::kArray && it.type_ != Type::kObject;
        o += '[';
        for (std::size_t k = 0; k < items_.size(); ++k) {
          if (k) o += flat ? ", " : ",";
          if (!flat) o += '\n' + pad;
          items_[k].write(o, indent + 2);
        }
        if (!flat && !items_.empty())
          o += '\n' + std::string(static_cast<std::size_t>(indent), ' ');
        o += ']';
        break;
      }
      case Type::kObject: {
        o += '{';
        for (std::size_t k = 0; k < members_.size(); ++k) {
          o += (k ? ",\n" : "\n") + pad;
          deltaarray::detail::appendJsonString(o, members_[k].first, "Json::dump");
          o += ": ";
          members_[k].second.write(o, indent + 2);
        }
        if (!members_.empty()) o += '\n' + std::string(static_cast<std::size_t>(indent), ' ');
        o += '}';
        break;
      }
    }
  }

  /// The number's text: all digits of an integer, else appendJsonDouble().
  std::string formatNumber() const {
    if (exact_ == Exact::kSigned) return std::to_string(signed_);
    if (exact_ == Exact::kUnsigned) return std::to_string(unsigned_);
    std::string text;
    deltaarray::detail::appendJsonDouble(text, number_);
    return text;
  }

  // ---- parsing (parse()) ----

  [[noreturn]] static void parseError(const std::string& text, std::size_t pos,
                                      const char* expected) {
    std::ostringstream o;
    o << "Json::parse: expected " << expected << " at offset " << pos << ", got ";
    if (pos >= text.size())
      o << "the end of the text";
    else
      o << "'" << text.substr(pos, 12) << "'";
    throw invalid_argument(o.str());
  }
  static void skipSpace(const std::string& t, std::size_t& pos) {
    while (pos < t.size() && (t[pos] == ' ' || t[pos] == '\t' || t[pos] == '\n' || t[pos] == '\r'))
      ++pos;
  }
  static bool consume(const std::string& t, std::size_t& pos, const char* word) {
    const std::size_t n = std::char_traits<char>::length(word);
    if (t.compare(pos, n, word) != 0) return false;
    pos += n;
    return true;
  }
  // @p depth: the number of arrays and objects around the value at @p pos.
  static Json parseValue(const std::string& t, std::size_t& pos, int depth) {
    skipSpace(t, pos);
    if (pos >= t.size()) parseError(t, pos, "a value");
    const char c = t[pos];
    if ((c == '{' || c == '[') && depth + 1 > kMaxDepth)
      parseError(t, pos, "at most 256 levels of nesting (Json::kMaxDepth)");
    if (c == '{') {
      Json o = object();
      ++pos;
      skipSpace(t, pos);
      if (pos < t.size() && t[pos] == '}') return ++pos, o;
      for (;;) {
        skipSpace(t, pos);
        if (pos >= t.size() || t[pos] != '"') parseError(t, pos, "a member name");
        std::string key = parseString(t, pos);
        skipSpace(t, pos);
        if (pos >= t.size() || t[pos] != ':') parseError(t, pos, "':'");
        ++pos;
        o.members_.emplace_back(std::move(key), parseValue(t, pos, depth + 1));
        skipSpace(t, pos);
        if (pos < t.size() && t[pos] == ',') {
          ++pos;
          continue;
        }
        if (pos < t.size() && t[pos] == '}') return ++pos, o;
        parseError(t, pos, "',' or '}'");
      }
    }
    if (c == '[') {
      Json a = array();
      ++pos;
      skipSpace(t, pos);
      if (pos < t.size() && t[pos] == ']') return ++pos, a;
      for (;;) {
        a.items_.push_back(parseValue(t, pos, depth + 1));
        skipSpace(t, pos);
        if (pos < t.size() && t[pos] == ',') {
          ++pos;
          continue;
        }
        if (pos < t.size() && t[pos] == ']') return ++pos, a;
        parseError(t, pos, "',' or ']'");
      }
    }
    if (c == '"') return Json(parseString(t, pos));
    if (consume(t, pos, "true")) return Json(true);
    if (consume(t, pos, "false")) return Json(false);
    if (consume(t, pos, "null")) return Json();
    return parseNumber(t, pos);
  }
  static Json parseNumber(const std::string& t, std::size_t& pos) {
    // The grammar first (strtod alone would take "inf", hex and a leading '+').
    const std::size_t begin = pos;
    auto digits = [&] {
      const std::size_t from = pos;
      while (pos < t.size() && t[pos] >= '0' && t[pos] <= '9')
        ++pos;
      return pos > from;
    };
    if (pos < t.size() && t[pos] == '-') ++pos;
    if (pos < t.size() && t[pos] == '0')
      ++pos;
    else if (!digits())
      parseError(t, begin, "a value");
    bool integral = true;
    if (pos < t.size() && t[pos] == '.') {
      ++pos;
      integral = false;
      if (!digits()) parseError(t, pos, "a digit");
    }
    if (pos < t.size() && (t[pos] == 'e' || t[pos] == 'E')) {
      ++pos;
      integral = false;
      if (pos < t.size() && (t[pos] == '+' || t[pos] == '-')) ++pos;
      if (!digits()) parseError(t, pos, "a digit");
    }
    const std::string text = t.substr(begin, pos - begin);
    const bool negative = text[0] == '-';
    if (integral && text != "-0") {  // "-0" is the double -0.0
      // The exact value while it fits in 64 bits (a seed, a count), a double beyond.
      unsigned long long magnitude = 0;
      bool fits = true;
      constexpr unsigned long long kMax = std::numeric_limits<unsigned long long>::max();
      for (std::size_t k = negative ? 1 : 0; k < text.size() && fits; ++k) {
        const auto d = static_cast<unsigned long long>(text[k] - '0');
        fits = magnitude <= (kMax - d) / 10;
        magnitude = magnitude * 10 + d;
      }
      constexpr auto kMaxSigned =
          static_cast<unsigned long long>(std::numeric_limits<long long>::max());
      if (fits && !negative) return Json(magnitude);
      if (fits && magnitude <= kMaxSigned) return Json(-static_cast<long long>(magnitude));
      if (fits && magnitude == kMaxSigned + 1) return Json(std::numeric_limits<long long>::min());
    }
    const double v = deltaarray::detail::jsonReadDouble(text);
    if (std::isnan(v))
      parseError(t, begin, "a number within the range of double (JSON cannot hold infinity)");
    return Json(v);
  }
  static std::string parseString(const std::string& t, std::size_t& pos) {
    ++pos;  // the opening quote
    std::string out;
    for (;;) {
      if (pos >= t.size()) parseError(t, pos, "'\"'");
      const char c = t[pos++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20)
        parseError(t, pos - 1, "an escaped control character");
      if (static_cast<unsigned char>(c) >= 0x80) {
        const std::size_t n = deltaarray::detail::jsonUtf8Length(t, pos - 1);
        if (n == 0) parseError(t, pos - 1, "valid UTF-8");
        out.append(t, pos - 1, n);
        pos += n - 1;
        continue;
      }
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos >= t.size()) parseError(t, pos, "an escape");
      const char e = t[pos++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned long cp = parseHex4(t, pos);
          if (cp >= 0xDC00 && cp < 0xE000)  // a surrogate is not a character: UTF-8 has none
            parseError(t, pos - 6, "a high surrogate before a low one");
          if (cp >= 0xD800 && cp < 0xDC00) {  // a surrogate pair
            if (t.compare(pos, 2, "\\u") != 0)
              parseError(t, pos, "a low surrogate after a high one");
            pos += 2;
            const unsigned long low = parseHex4(t, pos);
            if (low < 0xDC00 || low >= 0xE000) parseError(t, pos - 4, "a low surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          appendUtf8(out, cp);
          break;
        }
        default:
          parseError(t, pos - 1, "one of \" \\ / b f n r t u after '\\'");
      }
    }
  }
  static unsigned long parseHex4(const std::string& t, std::size_t& pos) {
    unsigned long v = 0;
    for (int k = 0; k < 4; ++k, ++pos) {
      if (pos >= t.size() || !std::isxdigit(static_cast<unsigned char>(t[pos])))
        parseError(t, pos, "four hexadecimal digits");
      const char h = t[pos];
      v = v * 16 + static_cast<unsigned long>(h <= '9' ? h - '0' : (h | 0x20) - 'a' + 10);
    }
    return v;
  }
  static void appendUtf8(std::string& out, unsigned long cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  // An integer given or parsed as one keeps its exact value beside number_.
  enum class Exact : unsigned char { kNone, kSigned, kUnsigned };
  Exact exact_ = Exact::kNone;
  long long signed_ = 0;
  unsigned long long unsigned_ = 0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

/// Appends compact JSON text (no white space) to a string as it is produced, with the numbers
/// and strings written exactly as Json writes them: for large generated data (the replay
/// page's record, io/replay.hpp) where a Json tree would cost a node per number. The caller
/// keeps the structure well formed (a key before each member value, matching closes).
///
///     JsonWriter w;
///     w.open('{');
///     w.key("t");
///     w.open('[');
///     w.integer(0);
///     w.number(0.05);
///     w.close(']');
///     w.close('}');  // w.str() == R"({"t":[0,0.05]})"
class JsonWriter {
 public:
  /// @param where the caller's name, for a string that is not valid UTF-8.
  /// @param htmlSafe escape '<', '>' and '&' in strings too (text inside an HTML page).
  explicit JsonWriter(const char* where = "JsonWriter", bool htmlSafe = false)
      : where_(where), htmlSafe_(htmlSafe) {}

  /// The text so far.
  std::string& str() { return s_; }
  /// A member name (plain text, escaped as a string). @throws invalid_argument if not UTF-8.
  void key(const std::string& k) {
    comma();
    deltaarray::detail::appendJsonString(s_, k, where_, htmlSafe_);
    s_ += ':';
    fresh_ = true;
  }
  /// Opens an object ('{') or an array ('[').
  void open(char c) {
    comma();
    s_ += c;
    fresh_ = true;
  }
  /// Closes an object ('}') or an array (']').
  void close(char c) {
    s_ += c;
    fresh_ = false;
  }
  /// An integer, every digit.
  void integer(long long v) {
    comma();
    s_ += std::to_string(v);
  }
  /// A double as Json writes it (null if not finite; shortest text that reads back exactly).
  void number(double v) {
    comma();
    deltaarray::detail::appendJsonDouble(s_, v);
  }
  /// @p v, or null when it is empty.
  void number(const std::optional<double>& v) {
    if (v)
      number(*v);
    else
      null();
  }
  void boolean(bool v) {
    comma();
    s_ += v ? "true" : "false";
  }
  void null() {
    comma();
    s_ += "null";
  }
  /// A string. @throws invalid_argument if @p v is not valid UTF-8.
  void string(const std::string& v) {
    comma();
    deltaarray::detail::appendJsonString(s_, v, where_, htmlSafe_);
  }

 private:
  void comma() {
    if (!fresh_) s_ += ',';
    fresh_ = false;
  }
  std::string s_;
  bool fresh_ = true;
  const char* where_;
  bool htmlSafe_;
};

}  // namespace deltaarray::io
