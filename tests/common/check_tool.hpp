#pragma once
// What the check-or-rewrite tools of tests/ share (docs/docs_tables.cpp, io/replay_assets.cpp):
// each reads files, computes what a committed file must hold, and either checks it (exit 0
// or 1) or rewrites it (--write); exit 2 for bad usage or unreadable input.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace deltaarray::test {

/// The whole text of @p path. @throws std::runtime_error naming the path if it cannot be read.
inline std::string readText(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A tool's command line: `[--write] DIR`.
struct CheckToolArgs {
  bool write = false;         ///< rewrite instead of check
  std::filesystem::path dir;  ///< the folder it works on
};

/// Parses `[--write] DIR`; prints "usage: @p name [--write] @p what" and returns nothing when
/// the command line is not that.
inline std::optional<CheckToolArgs> parseCheckToolArgs(int argc, char** argv, const char* name,
                                                       const char* what) {
  const bool write = argc == 3 && std::string(argv[1]) == "--write";
  if (!(argc == 2 || write)) {
    std::cerr << "usage: " << name << " [--write] " << what << "\n";
    return std::nullopt;
  }
  return CheckToolArgs{write, argv[argc - 1]};
}

}  // namespace deltaarray::test
