#pragma once
/// @file
/// CsvWriter: a CSV table built row by row, numbers written with full precision.

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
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
  void save(const std::string& path) const { writeText(path, str()); }

 private:
  std::size_t columns_;
  std::ostringstream out_;
};

}  // namespace deltaarray::io
