// io/text_file.hpp: every writer writes its file whole or not at all, and says why it could
// not. A full disk is simulated two ways: /dev/full (Linux), and a writer whose stream fails
// part way, as an ofstream's does when write() returns ENOSPC.
#include <deltaarray/core/error.hpp>
#include <deltaarray/io/io.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace text_file_test {

namespace da = deltaarray;
namespace fs = std::filesystem;

struct Folder {
  fs::path path;
  explicit Folder(const std::string& name)
      : path(fs::temp_directory_path() / ("deltaarray-text-file-" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path), {}));
  }
};

std::string contentOf(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

// The io_error that @p f throws (its what()), failing the test if it throws none.
template <typename F>
std::string ioErrorOf(F&& f) {
  try {
    f();
  } catch (const da::io_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected deltaarray::io_error";
  return "";
}

TEST(WriteFileAtomically, WritesTheWholeFileAndLeavesNoTemporary) {
  const Folder dir("whole");
  const std::string big(100000, 'x');  // more than a stream buffer
  da::io::writeTextAtomically((dir.path / "a.txt").string(), big);
  EXPECT_EQ(contentOf(dir.path / "a.txt"), big);
  da::io::writeTextAtomically((dir.path / "a.txt").string(), "short");
  EXPECT_EQ(contentOf(dir.path / "a.txt"), "short");
  EXPECT_EQ(dir.entries(), 1u);
}

// The failure an ofstream shows on a full disk: badbit part way through the content, after
// some of it may have reached the temporary file. The target keeps its old content.
TEST(WriteFileAtomically, AFailingStreamThrowsAndLeavesTheOldFileIntact) {
  const Folder dir("failing");
  const fs::path target = dir.path / "summary.json";
  writeFile(target, "old content");
  const std::string message = ioErrorOf([&] {
    da::io::writeFileAtomically(
        target.string(),
        [](std::ostream& os) {
          os << std::string(20000, 'y');  // beyond the buffer: some bytes are on disk
          os.setstate(std::ios::badbit);
          os << "tail";
        },
        "Test::save");
  });
  EXPECT_EQ(message.rfind("Test::save: cannot write " + target.string() + ": writing failed", 0),
            0u)
      << message;
  EXPECT_EQ(contentOf(target), "old content");
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left
  // A new file that fails is not created at all.
  const fs::path fresh = dir.path / "fresh.csv";
  ioErrorOf([&] {
    da::io::writeFileAtomically(fresh.string(), [](std::ostream& os) {
      os << "a,b\n";
      os.setstate(std::ios::failbit);
    });
  });
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(WriteFileAtomically, AWriterThatThrowsLeavesTheOldFileIntact) {
  const Folder dir("throws");
  const fs::path target = dir.path / "model.txt";
  writeFile(target, "old model");
  EXPECT_THROW(da::io::writeFileAtomically(target.string(),
                                           [](std::ostream& os) {
                                             os << "half a model";
                                             throw std::logic_error("writer gave up");
                                           }),
               std::logic_error);
  EXPECT_EQ(contentOf(target), "old model");
  // A writer that throws because its stream failed (nn::save checks its stream) reports a
  // write failure: io_error naming the path.
  const std::string message = ioErrorOf([&] {
    da::io::writeFileAtomically(
        target.string(),
        [](std::ostream& os) {
          os.setstate(std::ios::badbit);
          throw std::runtime_error("writer saw its stream fail");
        },
        "Test::save");
  });
  EXPECT_EQ(message.rfind("Test::save: cannot write " + target.string() + ": writing failed", 0),
            0u)
      << message;
  EXPECT_EQ(contentOf(target), "old model");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(WriteFileAtomically, KeepsPermissionsAndWritesThroughASymbolicLink) {
  const Folder dir("link");
  const fs::path file = dir.path / "data.csv";
  writeFile(file, "old");
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
  const fs::path link = dir.path / "link.csv";
  fs::create_symlink(file, link);
  da::io::writeTextAtomically(link.string(), "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(contentOf(file), "new");
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(dir.entries(), 2u);
}

TEST(WriteFileAtomically, AMissingFolderIsNamedInTheError) {
  const Folder dir("missing");
  const std::string path = (dir.path / "no" / "summary.json").string();
  const std::string message = ioErrorOf([&] { da::io::Json().save(path); });
  EXPECT_EQ(message.rfind("Json::save: cannot write " + path + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
}

#ifdef __linux__
// /dev/full accepts open() and fails every write with ENOSPC: what a full disk does. Before,
// Json::save checked the stream before flushing it and reported success.
TEST(WriteFileAtomically, EveryWriterFailsLoudlyOnAFullDevice) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  auto expectFull = [](const char* where, auto&& save) {
    const std::string message = ioErrorOf(save);
    EXPECT_EQ(message.rfind(std::string(where) + ": cannot write /dev/full: ", 0), 0u) << message;
    EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
  };
  da::io::Json j;
  j["seed"] = 3;
  expectFull("Json::save", [&] { j.save("/dev/full"); });
  da::io::CsvWriter csv({"a"});
  csv.row(std::vector<double>{1.0});
  expectFull("CsvWriter::save", [&] { csv.save("/dev/full"); });
  da::io::MarkdownTable md({"a"});
  expectFull("MarkdownTable::save", [&] { md.save("/dev/full"); });
  da::io::SvgWriter svg(10, 10);
  expectFull("SvgWriter::save", [&] { svg.save("/dev/full"); });
  expectFull("deltaarray::io::writeText", [] { da::io::writeText("/dev/full", "x"); });
  EXPECT_TRUE(fs::exists("/dev/full"));  // written in place: a device is never renamed over
  EXPECT_FALSE(fs::is_regular_file("/dev/full"));
}
#endif

}  // namespace text_file_test
