#pragma once
/// @file
/// Writing a whole text file, with a named error instead of a silent failure.

#include <fstream>
#include <stdexcept>
#include <string>

namespace deltaarray::io {

/// Writes @p text to @p path. @throws std::runtime_error naming the path if it fails.
inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("deltaarray::io::writeText: cannot write " + path);
}

}  // namespace deltaarray::io
