#pragma once
/// @file
/// Writing a whole file all or nothing, with a named error instead of a silent failure.
///
/// Every writer of the library (Json, Csv, Markdown, SVG figures, the replay page, trajectory
/// CSV, network files) goes through writeFileAtomically(): the bytes go into a temporary file
/// beside the target, the stream is flushed and closed and its state checked after each, and
/// only then is the temporary renamed over the target. A full disk, a missing folder or a
/// failing stream throws deltaarray::io_error naming the path and the reason, and leaves no
/// partial file: the target keeps its previous content (or stays absent) and the temporary is
/// removed. It lives in core/ (it needs nothing but core/error.hpp) so that every layer can
/// write files: sim/ and learning/ too, which must not include io/ (docs/design.md "Layers");
/// io/text_file.hpp gives the same functions their io:: names. Not done: fsync (a power cut right
/// after the rename may still lose the new file on some file systems; a crash of the program
/// cannot).

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <system_error>
#include <utility>

#include "deltaarray/core/error.hpp"

namespace deltaarray {

namespace detail {

/// "where: cannot write PATH: reason" as an io_error.
[[noreturn]] inline void throwWriteError(const char* where, const std::string& path,
                                         const std::string& reason) {
  throw io_error(std::string(where) + ": cannot write " + path + ": " + reason);
}

/// The reason of a failed stream operation: errno's text when the C library set it.
inline std::string streamFailure(int err, const char* what) {
  return err != 0 ? std::string(what) + ": " + std::generic_category().message(err)
                  : std::string(what);
}

/// Runs @p write on @p f, then flushes and closes it, checking the stream after each step;
/// returns "" or the reason of the first failure. An exception from @p write propagates,
/// unless the stream had failed: a writer that checks its own stream (nn::save) throws on a
/// full disk, and that is the stream's failure, reported as such.
template <typename Writer>
std::string writeAndClose(std::ofstream& f, Writer& write) {
  errno = 0;
  try {
    write(static_cast<std::ostream&>(f));
  } catch (...) {
    if (f) throw;
  }
  if (!f) return streamFailure(errno, "writing failed");
  errno = 0;
  f.flush();  // a buffered tail is only written (and can only fail) here
  if (!f) return streamFailure(errno, "flushing failed");
  errno = 0;
  f.close();
  if (f.fail()) return streamFailure(errno, "closing failed");
  return {};
}

}  // namespace detail

/// Writes what @p write puts into a stream to the file @p path, all or nothing (see the file
/// comment): into `<path>.tmp-<unique>` in the same folder (so the rename cannot cross file
/// systems), flushed, closed and checked, then renamed over @p path, keeping an existing
/// file's permissions. A symbolic link is followed (the file it names is replaced, the link
/// stays). A target that exists and is neither a regular file nor a folder (a device such as
/// /dev/null or /dev/full, a pipe) is written in place, with the same checks: it cannot be
/// replaced by a rename.
/// @param path the file to write.
/// @param write callable `void(std::ostream&)` that writes the content; it may set the stream's
///   failbit/badbit to report a failure, or throw.
/// @param where the caller's name, for the message.
/// @throws io_error "<where>: cannot write PATH: reason" if any step fails (the folder is
///   missing, the disk is full, the stream failed, the rename failed), also when @p write
///   throws after its stream failed; any other exception thrown by @p write propagates
///   unchanged. Either way no temporary file is left and @p path is as it was before the call.
template <typename Writer>
void writeFileAtomically(const std::string& path, Writer&& write,
                         const char* where = "deltaarray::io::writeFileAtomically") {
  namespace fs = std::filesystem;
  fs::path target(path);
  if (path.empty() || target.filename().empty())
    detail::throwWriteError(where, path, "not a file name");
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);  // follows symbolic links
  if (fs::is_directory(status)) detail::throwWriteError(where, path, "it is a directory");
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    std::ofstream f(target, std::ios::binary);
    if (!f) detail::throwWriteError(where, path, detail::streamFailure(errno, "cannot open"));
    const std::string failure = detail::writeAndClose(f, write);
    if (!failure.empty()) detail::throwWriteError(where, path, failure);
    return;
  }
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    const fs::path resolved = fs::canonical(target, ec);
    if (!ec) target = resolved;
  }
  // A name no other writer picks: the clock, a per-process counter and this call's frame.
  static std::atomic<unsigned long> counter{0};
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  const std::string unique = std::to_string(stamp) + "-" + std::to_string(++counter) + "-" +
                             std::to_string(reinterpret_cast<std::uintptr_t>(&target));
  const fs::path temp = target.parent_path() / (target.filename().string() + ".tmp-" + unique);
  auto removeTemp = [&] {
    std::error_code ignored;
    fs::remove(temp, ignored);
  };
  std::string failure;
  {
    errno = 0;
    std::ofstream f(temp, std::ios::binary | std::ios::trunc);
    if (!f) detail::throwWriteError(where, path, std::generic_category().message(errno));
    try {
      failure = detail::writeAndClose(f, write);
    } catch (...) {
      f.close();
      removeTemp();
      throw;
    }
  }
  if (failure.empty() && fs::is_regular_file(status))
    fs::permissions(temp, status.permissions(), ec);  // the replaced file's, not the umask's
  if (failure.empty()) {
    fs::rename(temp, target, ec);
    if (ec) failure = "renaming the temporary file failed: " + ec.message();
  }
  if (!failure.empty()) {
    removeTemp();
    detail::throwWriteError(where, path, failure);
  }
}

/// Writes @p text to @p path all or nothing (writeFileAtomically()).
/// @param where the caller's name, for the message.
/// @throws io_error "<where>: cannot write PATH: reason" if any step fails; @p path is then
///   as it was.
inline void writeTextAtomically(const std::string& path, const std::string& text,
                                const char* where = "deltaarray::io::writeTextAtomically") {
  writeFileAtomically(
      path,
      [&text](std::ostream& os) {
        os.write(text.data(), static_cast<std::streamsize>(text.size()));
      },
      where);
}

/// Writes @p text to @p path all or nothing (writeTextAtomically()).
/// @throws io_error "deltaarray::io::writeText: cannot write PATH: reason" if it fails.
inline void writeText(const std::string& path, const std::string& text) {
  writeTextAtomically(path, text, "deltaarray::io::writeText");
}

}  // namespace deltaarray
