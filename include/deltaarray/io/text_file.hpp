#pragma once
/// @file
/// Writing a whole text file, with a named error instead of a silent failure.

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace deltaarray::io {

/// Writes @p text to @p path. @throws std::runtime_error naming the path if it fails.
inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("deltaarray::io::writeText: cannot write " + path);
}

/// Writes @p text to @p path all or nothing: into a temporary file beside it (same folder,
/// so the rename cannot cross file systems), then renamed over @p path. A reader never sees
/// a half-written file, and a failure leaves neither the temporary file nor a new @p path
/// (an existing @p path stays as it was).
/// @param where the caller's name, for the message.
/// @throws std::runtime_error "<where>: cannot write PATH: reason" if any step fails.
inline void writeTextAtomically(const std::string& path, const std::string& text,
                                const char* where = "deltaarray::io::writeTextAtomically") {
  namespace fs = std::filesystem;
  const fs::path target(path);
  auto fail = [&](const std::string& reason) {
    throw std::runtime_error(std::string(where) + ": cannot write " + path + ": " + reason);
  };
  if (path.empty() || target.filename().empty()) fail("not a file name");
  std::error_code ec;
  if (fs::is_directory(target, ec)) fail("it is a directory");
  // A name no other writer picks: the target's, a clock reading and this object's address.
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  const fs::path temp =
      target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(stamp) +
                              "-" + std::to_string(reinterpret_cast<std::uintptr_t>(&text)));
  {
    std::ofstream f(temp, std::ios::binary | std::ios::trunc);
    if (!f) {
      const int err = errno;
      fail(std::generic_category().message(err));
    }
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.flush();
    if (!f) {
      const int err = errno;
      f.close();
      fs::remove(temp, ec);
      fail(std::generic_category().message(err));
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    fail(ec.message());
  }
}

}  // namespace deltaarray::io
