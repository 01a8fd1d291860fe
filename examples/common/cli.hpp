#pragma once
/// @file
/// The one command-line parser of the examples: every flag is declared once, with its type,
/// range, unit and help line, and parsed strictly; and run(), the frame of every example's
/// main (errors to exit codes, Ctrl-C, the MPI session of distributed.hpp).
///
/// Example plumbing, not library API: the flags, their spelling, the exit codes and the output
/// folder are the example programs' conventions (their ctest cases and docs rely on them); a
/// program built on the library brings its own command line. What the examples compute goes
/// through the library.
///
///     int main(int argc, char** argv) {
///       return examples::run("translate", [&] {
///         examples::Options opt;
///         opt.out = "out/translate";
///         std::optional<deltaarray::Vec2> goal;
///         examples::Cli cli("translate", "the main job (Sec. VI)");
///         cli.common(opt, examples::kOut | examples::kSeed).point("--goal", goal, "m", "goal");
///         cli.parse(argc, argv);  // --help: prints usage and exits 0
///         ...
///         return 0;
///       });
///     }
///
/// Values are checked whole: an unsigned integer is digits only and within its range (no
/// sign, no wrap-around: "-1" and "99999999999" for a 32-bit count are errors), a number is
/// finite and within its range, a point "x,y" has exactly two finite components, and
/// nothing may follow a value ("0.1junk"). Every error names the program and the flag,
///
///     translate: --goal expects two numbers x,y in m, got '0.1,0.1junk'
///
/// and run() turns it, and any other exception, into that line on stderr and exit code 2.
///
/// --threads is capped at kMaxThreads (256): a worker thread builds its own simulator, and
/// more threads than that only cost memory on any machine the examples target; the default
/// is every hardware thread, at most the cap. The output folder (--out) is created, and
/// checked to be writable, when the command line is parsed, so a bad --out fails at once
/// with "--out: cannot create directory X: reason" instead of after the run.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <deltaarray/core/interrupt.hpp>
#include <deltaarray/core/types.hpp>

#include "distributed.hpp"

namespace examples {

/// Largest accepted --threads (see the file comment).
inline constexpr unsigned kMaxThreads = 256;

/// A bad command line or output folder; what() is the whole message, program name first.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The options most examples share.
struct Options {
  std::string out;         ///< output folder (created by the parser)
  std::uint64_t seed = 1;  ///< every random draw derives from it
  unsigned threads = 0;    ///< worker threads; 0 before parsing: all cores, at most kMaxThreads
  bool quick = false;      ///< reduced run (CI)
  /// --replay N: write the replay page of task N (report::TaskReplay); unset: none.
  std::optional<unsigned> replay;
};

/// Which common options Cli::common() declares.
enum CommonFlags : unsigned {
  kOut = 1u << 0,      ///< --out DIR
  kSeed = 1u << 1,     ///< --seed N
  kThreads = 1u << 2,  ///< --threads N
  kQuick = 1u << 3,    ///< --quick
  kAllCommon = kOut | kSeed | kThreads | kQuick,
  kReplay = 1u << 4,  ///< --replay N (not in kAllCommon: only the experiments that write one)
};

/// Every hardware thread, at least 1 and at most kMaxThreads.
inline unsigned defaultThreads() {
  return std::clamp(std::thread::hardware_concurrency(), 1u, kMaxThreads);
}

/// Creates @p dir (and parents) and checks that a file can be written in it.
/// @throws UsageError "<program>: --out: cannot create directory DIR: reason" otherwise.
inline void prepareOutputDirectory(const std::string& program, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw UsageError(program + ": --out: cannot create directory " + dir + ": " + ec.message());
  if (!std::filesystem::is_directory(dir, ec))
    throw UsageError(program + ": --out: " + dir + " is not a directory");
  const std::filesystem::path probe = std::filesystem::path(dir) / ".deltaarray-write-probe";
  {
    std::ofstream os(probe);
    if (!os) {
      const int err = errno;
      throw UsageError(program + ": --out: cannot write to directory " + dir + ": " +
                       std::generic_category().message(err));
    }
  }
  std::filesystem::remove(probe, ec);
}

/// A pose given on the command line: a position, and a heading if one was given.
struct PoseArg {
  deltaarray::Vec2 position = deltaarray::Vec2::Zero();
  std::optional<double> yawDeg;  ///< degrees, as typed
};

/// A declarative parser: declare each flag with the variable it sets (holding its default),
/// then parse(). Flags may be repeated (the last wins); there are no positional arguments.
class Cli {
 public:
  /// @param program name used in messages and usage. @param description first usage line.
  Cli(std::string program, std::string description)
      : program_(std::move(program)), description_(std::move(description)) {}
  // The declared flags refer to this object: neither copied nor moved.
  Cli(const Cli&) = delete;
  Cli& operator=(const Cli&) = delete;

  /// A switch without a value: sets @p target to true.
  Cli& flag(const std::string& name, bool& target, const std::string& help) {
    return add(name, "", help, false, [&target](const std::string&) { target = true; });
  }

  /// An unsigned integer in [@p lo, @p hi]: digits only, no sign, no wrap-around.
  template <typename UInt>
  Cli& integer(const std::string& name, UInt& target, UInt lo, UInt hi, const std::string& metavar,
               const std::string& help) {
    static_assert(std::is_integral_v<UInt> && std::is_unsigned_v<UInt>,
                  "Cli::integer takes an unsigned integer type");
    return add(name, metavar,
               help + ", in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (default " +
                   std::to_string(target) + ")",
               true, [this, name, &target, lo, hi](const std::string& v) {
                 target = static_cast<UInt>(parseUnsigned(name, v, lo, hi));
               });
  }

  /// As integer(), for a value without a default (unset unless given).
  template <typename UInt>
  Cli& integer(const std::string& name, std::optional<UInt>& target, UInt lo, UInt hi,
               const std::string& metavar, const std::string& help) {
    static_assert(std::is_integral_v<UInt> && std::is_unsigned_v<UInt>,
                  "Cli::integer takes an unsigned integer type");
    return add(name, metavar,
               help + ", in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", true,
               [this, name, &target, lo, hi](const std::string& v) {
                 target = static_cast<UInt>(parseUnsigned(name, v, lo, hi));
               });
  }

  /// A finite number in [@p lo, @p hi] (unit @p unit, may be empty).
  Cli& real(const std::string& name, double& target, double lo, double hi, const std::string& unit,
            const std::string& help) {
    return add(name, "X",
               help + ", in" + rangeText(lo, hi, unit) + " (default " + number(target) + ")", true,
               [this, name, &target, lo, hi, unit](const std::string& v) {
                 target = parseReal(name, v, lo, hi, unit);
               });
  }
  /// As real(), for a value without a fixed default (the program picks one when unset).
  Cli& real(const std::string& name, std::optional<double>& target, double lo, double hi,
            const std::string& unit, const std::string& help) {
    return add(name, "X", help + ", in" + rangeText(lo, hi, unit), true,
               [this, name, &target, lo, hi, unit](const std::string& v) {
                 target = parseReal(name, v, lo, hi, unit);
               });
  }

  /// A point "x,y": exactly two finite numbers separated by one comma (unit @p unit).
  Cli& point(const std::string& name, std::optional<deltaarray::Vec2>& target,
             const std::string& unit, const std::string& help) {
    return add(name, "X,Y", help, true, [this, name, &target, unit](const std::string& v) {
      target = parsePoint(name, v, unit);
    });
  }

  /// A planar pose "x,y" or "x,y,yaw" (@p unit for x and y, degrees for yaw); the yaw stays
  /// unset when only x,y is given.
  Cli& pose(const std::string& name, std::optional<PoseArg>& target, const std::string& unit,
            const std::string& help) {
    return add(
        name, "X,Y[,YAW_DEG]", help, true, [this, name, &target, unit](const std::string& v) {
          std::vector<std::optional<double>> parts;
          for (std::size_t begin = 0;;) {
            const std::size_t comma = v.find(',', begin);
            parts.push_back(
                wholeNumber(v.substr(begin, comma == std::string::npos ? comma : comma - begin)));
            if (comma == std::string::npos) break;
            begin = comma + 1;
          }
          bool ok = parts.size() == 2 || parts.size() == 3;
          for (const auto& p : parts)
            ok = ok && p.has_value();
          if (!ok)
            fail(name + " expects x,y or x,y,yaw (" + unit + ", " + unit + ", deg), got '" + v +
                 "'");
          PoseArg a;
          a.position = deltaarray::Vec2(*parts[0], *parts[1]);
          if (parts.size() == 3) a.yawDeg = *parts[2];
          target = a;
        });
  }

  /// A string (any non-empty value).
  Cli& text(const std::string& name, std::string& target, const std::string& metavar,
            const std::string& help) {
    return add(name, metavar, help + " (default " + target + ")", true,
               [this, name, metavar, &target](const std::string& v) {
                 if (v.empty()) fail(name + " expects a non-empty " + metavar + ", got ''");
                 target = v;
               });
  }

  /// One of @p choices (e.g. --policy pose|attractor|feedback).
  Cli& choice(const std::string& name, std::string& target, const std::vector<std::string>& choices,
              const std::string& help) {
    return oneOf(name, choices, help + " (default " + target + ")",
                 [&target](const std::string& v) { target = v; });
  }

  /// As choice(), for a value without a default (unset unless given).
  Cli& choice(const std::string& name, std::optional<std::string>& target,
              const std::vector<std::string>& choices, const std::string& help) {
    return oneOf(name, choices, help, [&target](const std::string& v) { target = v; });
  }

  /// Points "x1,y1;x2,y2;..." (unit @p unit): at least @p minCount pairs of finite numbers,
  /// pairs separated by ';', the numbers of a pair by one ','. Unset unless given.
  Cli& points(const std::string& name, std::optional<std::vector<deltaarray::Vec2>>& target,
              std::size_t minCount, const std::string& unit, const std::string& help) {
    return add(name, "X1,Y1;X2,Y2;...", help, true,
               [this, name, &target, minCount, unit](const std::string& v) {
                 std::vector<deltaarray::Vec2> out;
                 for (std::size_t begin = 0;;) {
                   const std::size_t semi = v.find(';', begin);
                   const std::string pair =
                       v.substr(begin, semi == std::string::npos ? semi : semi - begin);
                   const std::size_t comma = pair.find(',');
                   std::optional<double> x, y;
                   if (comma != std::string::npos) {
                     x = wholeNumber(pair.substr(0, comma));
                     y = wholeNumber(pair.substr(comma + 1));
                   }
                   if (!x || !y)
                     fail(name + " expects points x1,y1;x2,y2;... (" + unit + "), got '" + pair +
                          "' in '" + v + "'");
                   out.emplace_back(*x, *y);
                   if (semi == std::string::npos) break;
                   begin = semi + 1;
                 }
                 if (out.size() < minCount)
                   fail(name + " expects at least " + std::to_string(minCount) +
                        " points x1,y1;x2,y2;... (" + unit + "), got " +
                        std::to_string(out.size()) + " in '" + v + "'");
                 target = std::move(out);
               });
  }

  /// The output folder --out DIR: parse() creates it and checks that it is writable.
  Cli& out(std::string& dir, const std::string& help) {
    text("--out", dir, "DIR", help);
    outDir_ = &dir;
    return *this;
  }

  /// Declares the common options selected by @p which (CommonFlags) on @p o. Unset
  /// o.threads becomes defaultThreads(); with kOut, parse() creates and checks o.out.
  Cli& common(Options& o, unsigned which = kAllCommon) {
    if (which & kOut) out(o.out, "where CSV, SVG and JSON results go");
    if (which & kSeed)
      integer<std::uint64_t>("--seed", o.seed, 0, std::numeric_limits<std::uint64_t>::max(), "N",
                             "seed of every random draw");
    if (which & kThreads) {
      if (o.threads == 0) o.threads = defaultThreads();
      integer("--threads", o.threads, 1u, kMaxThreads, "N",
              "worker threads (the default is every hardware thread)");
    }
    if (which & kQuick) flag("--quick", o.quick, "a reduced run (as CI does)");
    if (which & kReplay)
      integer<unsigned>("--replay", o.replay, 0u, 1000000u, "N",
                        "write replay*.html, the replay page of task N (0-based)");
    return *this;
  }

  /// The usage text.
  std::string usage() const {
    constexpr std::size_t kLineWidth = 92;   // characters of the synopsis before a wrap
    constexpr std::size_t kHelpColumn = 18;  // where a flag's help starts
    std::ostringstream os;
    os << program_ << ": " << description_ << "\n\n";
    std::string line = "usage: " + program_;
    const std::size_t indent = line.size();
    for (const Spec& s : specs_) {
      const std::string item = " [" + s.name + (s.takesValue ? " " + s.metavar : "") + "]";
      if (line.size() + item.size() > kLineWidth) {
        os << line << '\n';
        line = std::string(indent, ' ');
      }
      line += item;
    }
    os << line << '\n';
    for (const Spec& s : specs_) {
      std::string head = "  " + s.name + (s.takesValue ? " " + s.metavar : "");
      head.resize(std::max<std::size_t>(head.size() + 2, kHelpColumn), ' ');
      os << head << s.help << '\n';
    }
    os << "  --help          this text\n";
    return os.str();
  }

  /// Parses the command line. --help / -h prints usage() and exits with code 0.
  /// @throws UsageError on an unknown flag, a missing or bad value, or an unusable --out.
  void parse(int argc, char** argv) {
    for (int k = 1; k < argc; ++k) {
      const std::string a = argv[k];
      if (a == "--help" || a == "-h") {
        std::cout << usage();
        std::exit(0);
      }
      const Spec* spec = find(a);
      if (!spec) fail("unknown option '" + a + "' (see --help)");
      if (!spec->takesValue) {
        spec->apply("");
        continue;
      }
      if (k + 1 >= argc) fail(a + " expects " + spec->metavar + ", got nothing");
      spec->apply(argv[++k]);
    }
    if (Session* session = Session::current()) {  // under MPI (distributed.hpp)
      session->agreeOnCommandLine(program_, std::vector<std::string>(argv + 1, argv + argc));
      if (outDir_ && session->rank() != 0) *outDir_ = session->scratchFor(program_);
    }
    if (outDir_) prepareOutputDirectory(program_, *outDir_);
  }

  /// Throws UsageError "<program>: @p what".
  [[noreturn]] void fail(const std::string& what) const {
    throw UsageError(program_ + ": " + what);
  }

 private:
  struct Spec {
    std::string name;
    std::string metavar;
    std::string help;
    bool takesValue;
    std::function<void(const std::string&)> apply;
  };

  // A value that must be one of @p choices (the usage line lists them, a|b|c), then @p set.
  template <typename Set>
  Cli& oneOf(const std::string& name, const std::vector<std::string>& choices,
             const std::string& help, Set set) {
    std::string list;
    for (const std::string& c : choices)
      list += (list.empty() ? "" : "|") + c;
    return add(name, list, help, true, [this, name, list, choices, set](const std::string& v) {
      if (std::find(choices.begin(), choices.end(), v) == choices.end())
        fail(name + " expects one of " + list + ", got '" + v + "'");
      set(v);
    });
  }

  Cli& add(const std::string& name, const std::string& metavar, const std::string& help,
           bool takesValue, std::function<void(const std::string&)> apply) {
    if (find(name)) fail("internal error: option " + name + " declared twice");
    specs_.push_back(Spec{name, metavar, help, takesValue, std::move(apply)});
    return *this;
  }
  const Spec* find(const std::string& name) const {
    for (const Spec& s : specs_)
      if (s.name == name) return &s;
    return nullptr;
  }

  static std::string number(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  static std::string rangeText(double lo, double hi, const std::string& unit) {
    return " [" + number(lo) + ", " + number(hi) + "]" + (unit.empty() ? "" : " " + unit);
  }

  std::uint64_t parseUnsigned(const std::string& name, const std::string& v, std::uint64_t lo,
                              std::uint64_t hi) const {
    const std::string expected =
        name + " expects an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const bool digits =
        !v.empty() && std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits) fail(expected + ", got '" + v + "'");
    errno = 0;
    char* end = nullptr;
    const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
    if (errno == ERANGE || *end != '\0' || x < lo || x > hi)
      fail(expected + ", got '" + v + "'" + (errno == ERANGE ? " (too large)" : ""));
    return static_cast<std::uint64_t>(x);
  }

  // One finite number that fills all of @p v, or nothing.
  static std::optional<double> wholeNumber(const std::string& v) {
    if (v.empty() || std::isspace(static_cast<unsigned char>(v.front()))) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
      return std::nullopt;
    return x;
  }

  double parseReal(const std::string& name, const std::string& v, double lo, double hi,
                   const std::string& unit) const {
    const std::optional<double> x = wholeNumber(v);
    if (!x || *x < lo || *x > hi)
      fail(name + " expects a finite number in" + rangeText(lo, hi, unit) + ", got '" + v + "'");
    return *x;
  }

  deltaarray::Vec2 parsePoint(const std::string& name, const std::string& v,
                              const std::string& unit) const {
    const std::size_t comma = v.find(',');
    std::optional<double> x;
    std::optional<double> y;
    if (comma != std::string::npos) {
      x = wholeNumber(v.substr(0, comma));
      y = wholeNumber(v.substr(comma + 1));
    }
    if (!x || !y)
      fail(name + " expects two numbers x,y" + (unit.empty() ? "" : " in " + unit) + ", got '" + v +
           "'");
    return deltaarray::Vec2(*x, *y);
  }

  std::string program_;
  std::string description_;
  std::vector<Spec> specs_;
  std::string* outDir_ = nullptr;
};

/// Runs an example's body (a callable returning the exit code): any exception becomes
/// "<program>: <what>" on stderr and exit code 2 (a message that already starts with
/// "<program>: " is printed as is). Under an MPI launcher the body runs on every rank
/// (distributed.hpp: only rank 0 writes; an error on one rank ends them all).
/// While the body runs, Ctrl-C asks it to stop (deltaarray/core/interrupt.hpp), and a body
/// that was interrupted ends with exit code 130 and "<program>: ...interrupted (Ctrl-C)..." on
/// stderr: after its batches of rollouts stopped early (the files it then wrote are whole, with
/// "interrupted": true in summary.json), or when a loop whose partial result is no result
/// (gait episodes, REPS, training, an MPI batch) threw interrupted_error (no file is written
/// after it).
template <typename Body>
int run(const std::string& program, Body&& body) noexcept {
  std::unique_ptr<Session> session;
  const deltaarray::InterruptHandler handler;
  try {
    session = std::make_unique<Session>();
    const int code = std::forward<Body>(body)();
    if (!deltaarray::interruptRequested()) return code;
    std::cerr << program << ": " << deltaarray::kInterrupted
              << ": the run stopped early; the files it wrote are whole but hold a partial "
                 "run (summary.json: \"interrupted\": true)\n";
    return deltaarray::kInterruptedExitCode;
  } catch (const deltaarray::interrupted_error& e) {
    const std::string message =
        program + ": " + e.what() + ": the run stopped; the step it was in wrote no file";
#if DELTAARRAY_EXAMPLES_MPI
    // Thrown on this rank alone (not agreed by the ranks): end them all.
    if (session && session->distributed() && !deltaarray::mpi::isCollective(e))
      return session->fail(message, &e);
#endif
    std::cerr << message << '\n';
    return deltaarray::kInterruptedExitCode;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    const std::string prefix = program + ": ";
    const std::string message = what.compare(0, prefix.size(), prefix) == 0 ? what : prefix + what;
    if (session) return session->fail(message, &e);
    std::cerr << message << '\n';
  } catch (...) {
    if (session) return session->fail(program + ": unknown exception", nullptr);
    std::cerr << program << ": unknown exception\n";
  }
  return 2;
}

/// The common options only, for examples that need no others: --out DIR (default
/// @p defaultOut; created), --seed, --threads, --quick and --help (prints usage, exits 0).
/// @param description usage line (a leading "<program>: " is dropped: usage() adds it).
/// @param which the common options the program takes (CommonOption bits).
/// @throws UsageError on a bad command line (run() reports it).
inline Options parseCommon(const std::string& program, int argc, char** argv,
                           const std::string& defaultOut, const std::string& description,
                           unsigned which = kAllCommon) {
  std::string about = description;
  if (about.compare(0, program.size() + 2, program + ": ") == 0)
    about = about.substr(program.size() + 2);
  Options o;
  o.out = defaultOut;
  Cli cli(program, about);
  cli.common(o, which);
  cli.parse(argc, argv);
  return o;
}

}  // namespace examples
