#pragma once
/// @file
/// A small JSON value for result summaries (summary.json). Non-finite numbers are written as
/// null: JSON has no NaN, and a missing result must not read as a number.

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/io/svg.hpp"

namespace deltaarray::io {

/// A JSON value: null, bool, number, string, array or object (keys keep insertion order).
class Json {
 public:
  enum class Type { null, boolean, number, string, array, object };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::boolean), bool_(b) {}
  Json(double v) : type_(Type::number), number_(v) {}
  Json(int v) : Json(static_cast<double>(v)) {}
  Json(long v) : Json(static_cast<double>(v)) {}
  Json(unsigned v) : Json(static_cast<double>(v)) {}
  Json(unsigned long v) : Json(static_cast<double>(v)) {}
  Json(const char* s) : type_(Type::string), string_(s) {}
  Json(std::string s) : type_(Type::string), string_(std::move(s)) {}
  Json(const std::vector<double>& v) : type_(Type::array) {
    for (double x : v)
      items_.emplace_back(x);
  }

  static Json array() {
    Json j;
    j.type_ = Type::array;
    return j;
  }
  static Json object() {
    Json j;
    j.type_ = Type::object;
    return j;
  }

  Type type() const { return type_; }
  /// The number of a number value. @throws invalid_argument for other types.
  double number() const {
    DELTAARRAY_CHECK(type_ == Type::number, "Json::number: not a number");
    return number_;
  }

  /// Appends to an array. @throws invalid_argument if this is not an array.
  Json& push(Json v) {
    DELTAARRAY_CHECK(type_ == Type::array, "Json::push: not an array");
    items_.push_back(std::move(v));
    return *this;
  }

  /// Member @p key of an object, created (null) if absent. A null value becomes an object.
  /// @throws invalid_argument if this is neither an object nor null.
  Json& operator[](const std::string& key) {
    if (type_ == Type::null) type_ = Type::object;
    DELTAARRAY_CHECK(type_ == Type::object, "Json::operator[]: not an object (key " << key << ")");
    for (auto& kv : members_)
      if (kv.first == key) return kv.second;
    members_.emplace_back(key, Json());
    return members_.back().second;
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
      case Type::null:
        o << "null";
        break;
      case Type::boolean:
        o << (bool_ ? "true" : "false");
        break;
      case Type::number:
        if (!std::isfinite(number_)) {
          o << "null";
        } else {
          char buf[40];
          std::snprintf(buf, sizeof buf, "%.10g", number_);
          o << buf;
        }
        break;
      case Type::string:
        o << '"' << escape(string_) << '"';
        break;
      case Type::array: {
        bool flat = true;
        for (const auto& it : items_)
          flat = flat && it.type_ != Type::array && it.type_ != Type::object;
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
      case Type::object: {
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

  Type type_ = Type::null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

}  // namespace deltaarray::io
