#pragma once
/// @file
/// MarkdownTable: a GitHub-flavoured Markdown table (table.md of the examples) built row by row.

#include <sstream>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/io/text_file.hpp"

namespace deltaarray::io {

/// A Markdown table: a header row, its `|---|` rule, then rows of the same length.
class MarkdownTable {
 public:
  /// @throws invalid_argument for an empty header.
  explicit MarkdownTable(const std::vector<std::string>& header) : columns_(header.size()) {
    DELTAARRAY_CHECK(!header.empty(), "MarkdownTable: header must not be empty");
    line(header);
    for (std::size_t k = 0; k < columns_; ++k)
      out_ << "|---";
    out_ << "|\n";
  }

  /// Appends a row of cells (text as is; a cell should not contain '|' or a newline).
  /// @throws invalid_argument if its length differs from the header's.
  void row(const std::vector<std::string>& cells) {
    DELTAARRAY_CHECK(cells.size() == columns_,
                     "MarkdownTable::row: expected " << columns_ << " cells, got " << cells.size());
    line(cells);
  }

  /// The table's text, one line per row, each ending in a newline.
  std::string str() const { return out_.str(); }
  /// Writes str() to @p path, all or nothing (writeTextAtomically()).
  /// @throws io_error naming the path if the file cannot be written.
  void save(const std::string& path) const {
    writeTextAtomically(path, str(), "MarkdownTable::save");
  }

 private:
  void line(const std::vector<std::string>& cells) {
    for (const std::string& c : cells)
      out_ << "| " << c << " ";
    out_ << "|\n";
  }

  std::size_t columns_;
  std::ostringstream out_;
};

}  // namespace deltaarray::io
