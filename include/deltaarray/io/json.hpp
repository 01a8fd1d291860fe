#pragma once
/// @file
/// A small JSON value for result summaries (summary.json). Non-finite numbers are written as
/// null: JSON has no NaN, and a missing result must not read as a number. Json::parse reads
/// such text back (and any other JSON text: RFC 8259).

#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <locale>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/io/text_file.hpp"

namespace deltaarray::io {

/// A JSON value: null, bool, number, string, array or object (keys keep insertion order).
class Json {
 public:
  enum class Type { kNull, kBoolean, kNumber, kString, kArray, kObject };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::kBoolean), bool_(b) {}
  Json(double v) : type_(Type::kNumber), number_(v) {}
  Json(int v) : Json(static_cast<double>(v)) {}
  Json(long v) : Json(static_cast<double>(v)) {}
  Json(unsigned v) : Json(static_cast<double>(v)) {}
  Json(unsigned long v) : Json(static_cast<double>(v)) {}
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

  Type type() const { return type_; }
  /// The number of a number value. @throws invalid_argument for other types.
  double number() const {
    DELTAARRAY_CHECK(type_ == Type::kNumber, "Json::number: not a number");
    return number_;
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
  /// numbers become doubles, \u escapes UTF-8, duplicate keys are kept in order).
  /// @throws invalid_argument "Json::parse: expected ... at offset N, got ..." for text that
  ///   is not JSON.
  static Json parse(const std::string& text) {
    std::size_t pos = 0;
    Json v = parseValue(text, pos, 0);
    skipSpace(text, pos);
    if (pos != text.size()) parseError(text, pos, "the end of the text");
    return v;
  }

  /// Serialised text with two-space indentation.
  std::string dump() const {
    std::ostringstream o;
    write(o, 0);
    o << '\n';
    return o.str();
  }

  /// Writes the text. @throws std::runtime_error if the file cannot be written.
  void save(const std::string& path) const { writeText(path, dump()); }

 private:
  void write(std::ostringstream& o, int indent) const {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    switch (type_) {
      case Type::kNull:
        o << "null";
        break;
      case Type::kBoolean:
        o << (bool_ ? "true" : "false");
        break;
      case Type::kNumber:
        if (!std::isfinite(number_)) {
          o << "null";
        } else {
          char buf[40];
          std::snprintf(buf, sizeof buf, "%.10g", number_);
          o << buf;
        }
        break;
      case Type::kString:
        o << '"' << escape(string_) << '"';
        break;
      case Type::kArray: {
        bool flat = true;
        for (const auto& it : items_)
          flat = flat && it.type_ != Type::kArray && it.type_ != Type::kObject;
        o << '[';
        for (std::size_t k = 0; k < items_.size(); ++k) {
          if (k) o << (flat ? ", " : ",");
          if (!flat) o << '\n' << pad;
          items_[k].write(o, indent + 2);
        }
        if (!flat && !items_.empty())
          o << '\n' << std::string(static_cast<std::size_t>(indent), ' ');
        o << ']';
        break;
      }
      case Type::kObject: {
        o << '{';
        for (std::size_t k = 0; k < members_.size(); ++k) {
          o << (k ? ",\n" : "\n") << pad << '"' << escape(members_[k].first) << "\": ";
          members_[k].second.write(o, indent + 2);
        }
        if (!members_.empty()) o << '\n' << std::string(static_cast<std::size_t>(indent), ' ');
        o << '}';
        break;
      }
    }
  }

  // ---- parsing (parse()) ----
  static constexpr int kMaxDepth = 256;  // nesting bound: a deep text cannot overflow the stack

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
  static Json parseValue(const std::string& t, std::size_t& pos, int depth) {
    if (depth > kMaxDepth) parseError(t, pos, "at most 256 levels of nesting");
    skipSpace(t, pos);
    if (pos >= t.size()) parseError(t, pos, "a value");
    const char c = t[pos];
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
    return Json(parseNumber(t, pos));
  }
  static double parseNumber(const std::string& t, std::size_t& pos) {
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
    if (pos < t.size() && t[pos] == '.') {
      ++pos;
      if (!digits()) parseError(t, pos, "a digit");
    }
    if (pos < t.size() && (t[pos] == 'e' || t[pos] == 'E')) {
      ++pos;
      if (pos < t.size() && (t[pos] == '+' || t[pos] == '-')) ++pos;
      if (!digits()) parseError(t, pos, "a digit");
    }
    std::istringstream in(t.substr(begin, pos - begin));
    in.imbue(std::locale::classic());
    double v = 0.0;
    in >> v;  // out of range: +-HUGE_VAL or 0, as JSON leaves it to the reader
    return v;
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
          if (cp >= 0xD800 && cp < 0xDC00 && t.compare(pos, 2, "\\u") == 0) {  // a surrogate pair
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

  static std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (c == '\n') {
        out += "\\n";
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        out += buf;
      } else {
        out += c;
      }
    }
    return out;
  }

  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

}  // namespace deltaarray::io
