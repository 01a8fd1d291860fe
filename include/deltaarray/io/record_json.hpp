#pragma once
/// @file
/// A record as JSON, derived from its field list (core/fields.hpp): writeFields() writes every
/// field the record lists, under the list's name, in the list's order; readFields() reads the
/// same text back. Nothing here names a member, so a field added to a record (and to its
/// fields(), which the record's static_assert demands) is written and read without a change
/// here: the JSON cannot fall behind the record as a hand-written encoder can.
///
/// The encoding of a member, by its type:
///   - bool: true / false; an integer: its digits (exact); a floating-point number: the
///     shortest text that reads back to the same double (io/json.hpp), null if not finite
///     (a record's numbers are finite; null reads back as NaN);
///   - an enum: the name toString() gives it ("left_array"); read back by the enumerator whose
///     toString() matches, among the values 0 to kMaxEnumerators - 1 (the library's enums
///     count from 0 without gaps);
///   - std::string: a JSON string (UTF-8: io/json.hpp refuses other bytes);
///   - an Eigen vector: an array of its coefficients; any other Eigen matrix: an array of its
///     rows, each an array (an empty matrix: []);
///   - Eigen::Quaterniond: [w, x, y, z] (the order trajectory.csv writes, not Eigen's
///     storage order);
///   - std::vector of any of these, and ObjectTrajectory: an array of the elements;
///   - a record that lists its fields: an object, member by member (recursively).
///
///     io::JsonWriter w;
///     io::writeFields(w, episode);  // {"status":"ok","refused":false,"message":"",...}
///     GaitEpisode back;
///     io::readFields(io::Json::parse(w.str()), back);  // back's fields equal episode's
///
/// The numbers round-trip bit for bit (finite ones; -0.0 included), so readFields() of
/// writeFields() gives the record back exactly.

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/io/json.hpp"
#include "deltaarray/sim/object_trajectory.hpp"

namespace deltaarray::io {

/// The enumerator values readFields() tries for an enum's name (see the file comment).
inline constexpr int kMaxEnumerators = 256;

/// Writes @p record as a JSON object: each of its fields (T::fields()) under its name, in
/// the list's order, encoded as the file comment says.
/// @throws invalid_argument if a string member is not valid UTF-8 (JsonWriter::string).
template <typename Record>
void writeFields(JsonWriter& w, const Record& record);

/// writeFields() of @p record as a Json value (e.g. a member of a summary.json).
/// @throws invalid_argument as writeFields().
template <typename Record>
Json recordJson(const Record& record);

/// Reads @p record from @p json, a JSON object as writeFields() writes it: every field the
/// record lists, and nothing else.
/// @param where the caller's name, first in every message.
/// @throws invalid_argument "<where>: <path>: expected ..., got ..." (path: the member, e.g.
///   `fingertips[2].depths`) for a missing or unknown member, a value of the wrong type or
///   size, an integer out of its member's range, or an enum name no enumerator has.
template <typename Record>
void readFields(const Json& json, Record& record, const char* where = "readFields");

}  // namespace deltaarray::io

namespace deltaarray::detail {

template <typename T>
struct is_std_vector : std::false_type {};
template <typename T, typename A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};

template <typename T>
inline constexpr bool is_eigen_matrix_v = std::is_base_of_v<Eigen::MatrixBase<T>, T>;

/// The JSON type's name, for messages.
inline const char* jsonTypeName(io::Json::Type t) {
  switch (t) {
    case io::Json::Type::kNull:
      return "null";
    case io::Json::Type::kBoolean:
      return "a boolean";
    case io::Json::Type::kNumber:
      return "a number";
    case io::Json::Type::kString:
      return "a string";
    case io::Json::Type::kArray:
      return "an array";
    case io::Json::Type::kObject:
      return "an object";
  }
  return "unknown";
}

/// @throws invalid_argument "<where>: <path>: expected <what>, got <type>" unless @p j is of
///   type @p t.
inline void expectJsonType(const io::Json& j, io::Json::Type t, const char* what,
                           const std::string& path, const char* where) {
  DELTAARRAY_CHECK(j.type() == t, where << ": " << path << ": expected " << what << ", got "
                                        << jsonTypeName(j.type()));
}

template <typename T>
void writeJsonValue(io::JsonWriter& w, const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    w.boolean(v);
  } else if constexpr (std::is_integral_v<T>) {
    static_assert(std::is_signed_v<T> || sizeof(T) < sizeof(long long),
                  "writeFields: a 64-bit unsigned member does not fit a long long");
    w.integer(static_cast<long long>(v));
  } else if constexpr (std::is_floating_point_v<T>) {
    w.number(static_cast<double>(v));
  } else if constexpr (std::is_enum_v<T>) {
    w.string(toString(v));
  } else if constexpr (std::is_same_v<T, std::string>) {
    w.string(v);
  } else if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
    w.open('[');
    w.number(v.w());
    w.number(v.x());
    w.number(v.y());
    w.number(v.z());
    w.close(']');
  } else if constexpr (is_eigen_matrix_v<T>) {
    w.open('[');
    if constexpr (T::ColsAtCompileTime == 1) {
      for (Eigen::Index i = 0; i < v.size(); ++i)
        w.number(v[i]);
    } else {
      for (Eigen::Index i = 0; i < v.rows(); ++i) {
        w.open('[');
        for (Eigen::Index c = 0; c < v.cols(); ++c)
          w.number(v(i, c));
        w.close(']');
      }
    }
    w.close(']');
  } else if constexpr (is_std_vector<T>::value || std::is_same_v<T, ObjectTrajectory>) {
    w.open('[');
    for (const auto& item : v)
      writeJsonValue(w, item);
    w.close(']');
  } else if constexpr (has_fields_v<T>) {
    io::writeFields(w, v);
  } else {
    static_assert(has_fields_v<T>,
                  "writeFields: a member of a type io/record_json.hpp cannot "
                  "encode (see its file comment for the types it takes)");
  }
}

/// The number of @p j as a double: null (a non-finite number written) reads as NaN.
inline double readJsonDouble(const io::Json& j, const std::string& path, const char* where) {
  if (j.type() == io::Json::Type::kNull) return std::numeric_limits<double>::quiet_NaN();
  expectJsonType(j, io::Json::Type::kNumber, "a number", path, where);
  return j.number();
}

template <typename T>
void readJsonValue(const io::Json& j, T& v, const std::string& path, const char* where) {
  using io::Json;
  if constexpr (std::is_same_v<T, bool>) {
    expectJsonType(j, Json::Type::kBoolean, "a boolean", path, where);
    v = j.boolean();
  } else if constexpr (std::is_integral_v<T>) {
    expectJsonType(j, Json::Type::kNumber, "an integer", path, where);
    const double x = j.number();
    constexpr auto kLo = static_cast<double>(std::numeric_limits<T>::lowest());
    constexpr auto kHi = static_cast<double>(std::numeric_limits<T>::max());
    DELTAARRAY_CHECK(std::floor(x) == x && x >= kLo && x <= kHi,
                     where << ": " << path << ": expected an integer in [" << kLo << ", " << kHi
                           << "], got " << x);
    v = static_cast<T>(j.integer());
  } else if constexpr (std::is_floating_point_v<T>) {
    v = static_cast<T>(readJsonDouble(j, path, where));
  } else if constexpr (std::is_enum_v<T>) {
    expectJsonType(j, Json::Type::kString, "an enumerator's name", path, where);
    for (int k = 0; k < io::kMaxEnumerators; ++k)
      if (j.string() == toString(static_cast<T>(k))) {
        v = static_cast<T>(k);
        return;
      }
    DELTAARRAY_CHECK(false, where << ": " << path << ": expected an enumerator's name (toString), "
                                  << "got '" << j.string() << "'");
  } else if constexpr (std::is_same_v<T, std::string>) {
    expectJsonType(j, Json::Type::kString, "a string", path, where);
    v = j.string();
  } else if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
    expectJsonType(j, Json::Type::kArray, "an array [w, x, y, z]", path, where);
    DELTAARRAY_CHECK(j.size() == 4, where << ": " << path << ": expected 4 numbers [w, x, y, z], "
                                          << "got " << j.size());
    const auto at = [&](std::size_t k) {
      return readJsonDouble(j.at(k), path + "[" + std::to_string(k) + "]", where);
    };
    v = Eigen::Quaterniond(at(0), at(1), at(2), at(3));
  } else if constexpr (is_eigen_matrix_v<T>) {
    expectJsonType(j, Json::Type::kArray, "an array", path, where);
    const auto n = static_cast<Eigen::Index>(j.size());
    const auto element = [&](std::size_t k) { return path + "[" + std::to_string(k) + "]"; };
    if constexpr (T::ColsAtCompileTime == 1) {
      DELTAARRAY_CHECK(
          T::RowsAtCompileTime == Eigen::Dynamic || n == T::RowsAtCompileTime,
          where << ": " << path << ": expected " << T::RowsAtCompileTime << " numbers, got " << n);
      v.resize(n);
      for (Eigen::Index i = 0; i < n; ++i)
        v[i] = readJsonDouble(j.at(static_cast<std::size_t>(i)),
                              element(static_cast<std::size_t>(i)), where);
    } else {
      DELTAARRAY_CHECK(
          T::RowsAtCompileTime == Eigen::Dynamic || n == T::RowsAtCompileTime,
          where << ": " << path << ": expected " << T::RowsAtCompileTime << " rows, got " << n);
      Eigen::Index cols = T::ColsAtCompileTime == Eigen::Dynamic ? 0 : T::ColsAtCompileTime;
      if (T::ColsAtCompileTime == Eigen::Dynamic && n > 0) {
        expectJsonType(j.at(0), Json::Type::kArray, "a row (an array)", element(0), where);
        cols = static_cast<Eigen::Index>(j.at(0).size());
      }
      v.resize(n, cols);
      for (Eigen::Index i = 0; i < n; ++i) {
        const Json& row = j.at(static_cast<std::size_t>(i));
        const std::string rowPath = element(static_cast<std::size_t>(i));
        expectJsonType(row, Json::Type::kArray, "a row (an array)", rowPath, where);
        DELTAARRAY_CHECK(static_cast<Eigen::Index>(row.size()) == cols,
                         where << ": " << rowPath << ": expected a row of " << cols
                               << " numbers, got " << row.size());
        for (Eigen::Index c = 0; c < cols; ++c)
          v(i, c) = readJsonDouble(row.at(static_cast<std::size_t>(c)),
                                   rowPath + "[" + std::to_string(c) + "]", where);
      }
    }
  } else if constexpr (is_std_vector<T>::value) {
    expectJsonType(j, Json::Type::kArray, "an array", path, where);
    v.clear();
    v.resize(j.size());
    for (std::size_t k = 0; k < j.size(); ++k)
      readJsonValue(j.at(k), v[k], path + "[" + std::to_string(k) + "]", where);
  } else if constexpr (std::is_same_v<T, ObjectTrajectory>) {
    expectJsonType(j, Json::Type::kArray, "an array of samples", path, where);
    v.clear();
    v.reserve(j.size());
    for (std::size_t k = 0; k < j.size(); ++k) {
      ObjectSample s;
      readJsonValue(j.at(k), s, path + "[" + std::to_string(k) + "]", where);
      v.push_back(s);  // checks the samples as a rollout's
    }
  } else if constexpr (has_fields_v<T>) {
    expectJsonType(j, Json::Type::kObject, "an object", path, where);
    std::size_t known = 0;
    forEachField(v, [&](const char* name, auto& member) {
      const std::string memberPath = path.empty() ? name : path + "." + name;
      DELTAARRAY_CHECK(j.contains(name), where << ": " << (path.empty() ? "the record" : path)
                                               << ": expected a member '" << name << "', got none");
      readJsonValue(j.at(name), member, memberPath, where);
      ++known;
    });
    if (known != j.size())
      for (const auto& member : j.members()) {
        bool listed = false;
        forEachField(
            v, [&](const char* name, const auto&) { listed = listed || member.first == name; });
        DELTAARRAY_CHECK(listed, where << ": " << (path.empty() ? "the record" : path)
                                       << ": expected only the record's fields, got a member '"
                                       << member.first << "'");
      }
    DELTAARRAY_CHECK(known == j.size(), where << ": " << (path.empty() ? "the record" : path)
                                              << ": expected " << known << " members, got "
                                              << j.size() << " (a member given twice)");
  } else {
    static_assert(has_fields_v<T>,
                  "readFields: a member of a type io/record_json.hpp cannot "
                  "decode (see its file comment for the types it takes)");
  }
}

}  // namespace deltaarray::detail

namespace deltaarray::io {

template <typename Record>
void writeFields(JsonWriter& w, const Record& record) {
  static_assert(has_fields_v<Record>,
                "writeFields: the record must list its fields (core/fields.hpp)");
  w.open('{');
  forEachField(record, [&](const char* name, const auto& member) {
    w.key(name);
    deltaarray::detail::writeJsonValue(w, member);
  });
  w.close('}');
}

template <typename Record>
Json recordJson(const Record& record) {
  JsonWriter w("recordJson");
  writeFields(w, record);
  return Json::parse(w.str());
}

template <typename Record>
void readFields(const Json& json, Record& record, const char* where) {
  static_assert(has_fields_v<Record>,
                "readFields: the record must list its fields (core/fields.hpp)");
  deltaarray::detail::readJsonValue(json, record, "", where);
}

}  // namespace deltaarray::io
