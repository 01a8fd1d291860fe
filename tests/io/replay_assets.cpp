/// @file
/// replay_assets: the replay page's real files (assets/replay/page.html, page.css, page.js)
/// and the overlay of a page of several parts (parts.js) inlined into
/// include/deltaarray/io/detail/replay_page.hpp, so that the installed header
/// stays self-contained and the page's script and style stay files that their own tools check
/// (ctest io.replay_page_js runs `node --check` on page.js and parts.js).
///
/// page.html is the page with five marks: `@TITLE@` and `@DATA@` where io::writeReplay puts the
/// title and the data, a line `@STYLE@` for page.css, a line `@SCRIPT@` for page.js and a line
/// `@PARTS@` where a page of several parts has parts.js in a script element (a one-part page
/// has nothing there, so its bytes do not depend on parts.js). The header holds the stretches
/// of text around the title, the data and the parts' script, and that script, each as string
/// literals of at most kMaxLiteral bytes, cut at line ends (some compilers limit a literal's
/// length: MSVC to about 16 kB).
///
/// Usage: replay_assets [--write] ROOT
///   Without --write: exit 0 when ROOT's header is what ROOT's assets give, else exit 1 saying
///   so (the header was edited by hand, or an asset changed and the header was not rewritten).
///   With --write: rewrite the header. Exit 2 for bad usage or a malformed asset.

#include <cstddef>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "deltaarray/io/text_file.hpp"

#include "../common/check_tool.hpp"

namespace fs = std::filesystem;

namespace {

using deltaarray::test::readText;

constexpr std::size_t kMaxLiteral = 16000;
const std::string kDelimiter = "deltaarray_page";

/// @p text with its one mark @p mark replaced by @p with. @throws if the mark is not there once.
std::string replaceOnce(const std::string& text, const std::string& mark, const std::string& with) {
  const std::size_t at = text.find(mark);
  if (at == std::string::npos || text.find(mark, at + 1) != std::string::npos)
    throw std::runtime_error("page.html must hold '" + mark + "' exactly once");
  return text.substr(0, at) + with + text.substr(at + mark.size());
}

/// @p text cut into pieces of at most kMaxLiteral bytes, at line ends.
std::vector<std::string> pieces(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.size();
    if (end - begin > kMaxLiteral) {
      end = text.rfind('\n', begin + kMaxLiteral - 1);
      if (end == std::string::npos || end < begin) throw std::runtime_error("a line over 16 kB");
      ++end;
    }
    out.push_back(text.substr(begin, end - begin));
    begin = end;
  }
  return out;
}

/// One array of raw string literals named @p name holding @p text.
std::string literalArray(const std::string& name, const std::string& text, const std::string& doc) {
  if (text.find(")" + kDelimiter + "\"") != std::string::npos)
    throw std::runtime_error("an asset holds the literal's delimiter )" + kDelimiter + "\"");
  std::string out = "/// " + doc + "\ninline constexpr const char* " + name + "[] = {\n";
  for (const std::string& p : pieces(text))
    out += "    R\"" + kDelimiter + "(" + p + ")" + kDelimiter + "\",\n";
  return out + "};\n";
}

std::string header(const fs::path& root) {
  const fs::path assets = root / "assets" / "replay";
  std::string page = readText(assets / "page.html");
  page = replaceOnce(page, "@STYLE@\n", readText(assets / "page.css"));
  page = replaceOnce(page, "@SCRIPT@\n", readText(assets / "page.js"));
  const std::size_t title = page.find("@TITLE@");
  const std::size_t data = page.find("@DATA@");
  const std::size_t parts = page.find("@PARTS@\n");
  if (title == std::string::npos || data == std::string::npos || parts == std::string::npos ||
      data < title || parts < data || page.find("@PARTS@", parts + 1) != std::string::npos)
    throw std::runtime_error("page.html must hold @TITLE@, then @DATA@, then a line @PARTS@");
  std::string out =
      "#pragma once\n"
      "/// @file\n"
      "/// The replay page (io/replay.hpp), inlined from assets/replay/page.html, page.css and\n"
      "/// page.js by tests/io/replay_assets.cpp: edit those files, then run\n"
      "/// `replay_assets --write .` (ctest io.replay_assets fails while this header and the\n"
      "/// assets differ). Not API.\n"
      "///\n"
      "/// The page is kReplayPageBeforeTitle, the title (HTML-escaped), kReplayPageBeforeData,\n"
      "/// the JSON of replayData(), kReplayPageAfterData, on a page of several parts\n"
      "/// kReplayPageParts (the overlay script, assets/replay/parts.js), and kReplayPageEnd;\n"
      "/// each an array of pieces to append in order. The data's encoding is documented in\n"
      "/// assets/replay/page.js and parts.js.\n"
      "\n"
      "namespace deltaarray::detail {\n\n";
  out += literalArray("kReplayPageBeforeTitle", page.substr(0, title),
                      "From the page's start to its title.");
  out += "\n";
  out += literalArray("kReplayPageBeforeData", page.substr(title + 7, data - title - 7),
                      "From the title's end to the data: the style, the page's body.");
  out += "\n";
  out += literalArray("kReplayPageAfterData", page.substr(data + 6, parts - data - 6),
                      "From the data's end to the script's end.");
  out += "\n";
  out +=
      literalArray("kReplayPageParts", "<script>\n" + readText(assets / "parts.js") + "</script>\n",
                   "Only on a page of several parts: the parts' overlay script.");
  out += "\n";
  out += literalArray("kReplayPageEnd", page.substr(parts + 8), "The page's end.");
  return out + "\n}  // namespace deltaarray::detail\n";
}

}  // namespace

int main(int argc, char** argv) {
  const auto args = deltaarray::test::parseCheckToolArgs(argc, argv, "replay_assets", "ROOT");
  if (!args) return 2;
  const bool write = args->write;
  try {
    const fs::path root = args->dir;
    const fs::path target = root / "include" / "deltaarray" / "io" / "detail" / "replay_page.hpp";
    const std::string expected = header(root);
    const bool current = fs::exists(target) && readText(target) == expected;
    if (write && !current)
      deltaarray::io::writeTextAtomically(target.string(), expected, "replay_assets");
    if (!write && !current) {
      std::cerr << "replay_assets: " << target.string()
                << " is not what assets/replay/ gives; edit the assets, not the header, and run "
                   "replay_assets --write "
                << root.string() << "\n";
      return 1;
    }
    std::cout << "replay_assets: " << target.string()
              << (current ? " is current\n" : " rewritten\n");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "replay_assets: " << e.what() << "\n";
    return 2;
  }
}
