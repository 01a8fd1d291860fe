#pragma once
/// @file
/// CsvWriter: a CSV table built row by row, numbers written with full precision; recordsCsv:
/// the same table from the records of a summary (a JSON array of flat objects), so that a
/// result file and its CSV are written from one source.

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/io/json.hpp"
#include "deltaarray/io/text_file.hpp"

namespace deltaarray::io {

/// A CSV table built row by row; numbers written with full precision.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header) : columns_(header.size()) {
    DELTAARRAY_CHECK(!header.empty(), "CsvWriter: header must not be empty");
    for (std::size_t k = 0; k < header.size(); ++k)
      out_ << (k ? "," : "") << header[k];
    out_ << '\n';
  }
  /// Appends a row. @throws invalid_argument if its length differs from the header's.
  void row(const std::vector<double>& values) {
    DELTAARRAY_CHECK(values.size() == columns_,
                     "CsvWriter::row: expected " << columns_ << " values, got " << values.size());
    char buf[40];
    for (std::size_t k = 0; k < values.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.17g", values[k]);
      out_ << (k ? "," : "") << buf;
    }
    out_ << '\n';
  }
  std::string str() const { return out_.str(); }
  /// Writes str() to @p path, all or nothing (writeTextAtomically()).
  /// @throws io_error naming the path if the file cannot be written.
  void save(const std::string& path) const { writeTextAtomically(path, str(), "CsvWriter::save"); }

 private:
  std::size_t columns_;
  std::ostringstream out_;
};

/// A CSV table of @p records, an array of objects with the same keys in the same order (the
/// header: the first record's keys). Numbers are written with full precision, booleans as 1
/// and 0, strings as they are, null (a missing result) as an empty field.
/// @throws invalid_argument if @p records is not an array of objects whose keys match, or a
///   field is an array, an object, or a string holding a comma, a quote or a line break.
inline std::string recordsCsv(const Json& records) {
  const auto& rows = records.items();
  DELTAARRAY_CHECK(!rows.empty(), "recordsCsv: expected at least one record, got none");
  std::vector<std::string> header;
  for (const auto& kv : rows.front().members())
    header.push_back(kv.first);
  std::ostringstream out;
  for (std::size_t k = 0; k < header.size(); ++k)
    out << (k ? "," : "") << header[k];
  out << '\n';
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto& fields = rows[r].members();
    DELTAARRAY_CHECK(fields.size() == header.size(), "recordsCsv: record "
                                                         << r << " has " << fields.size()
                                                         << " fields, expected " << header.size());
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const auto& [key, value] = fields[k];
      DELTAARRAY_CHECK(key == header[k], "recordsCsv: record " << r << " has field '" << key
                                                               << "' where '" << header[k]
                                                               << "' was expected");
      out << (k ? "," : "");
      switch (value.type()) {
        case Json::Type::kNull:
          break;
        case Json::Type::kBoolean:
          out << (value.boolean() ? 1 : 0);
          break;
        case Json::Type::kNumber: {
          char buf[40];
          std::snprintf(buf, sizeof buf, "%.17g", value.number());
          if (std::isfinite(value.number())) out << buf;
          break;
        }
        case Json::Type::kString:
          DELTAARRAY_CHECK(value.string().find_first_of(",\"\n\r") == std::string::npos,
                           "recordsCsv: field '" << key << "' of record " << r
                                                 << " holds a comma, quote or line break: '"
                                                 << value.string() << "'");
          out << value.string();
          break;
        default:
          DELTAARRAY_CHECK(false, "recordsCsv: field '" << key << "' of record " << r
                                                        << " is an array or an object");
      }
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace deltaarray::io
