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
