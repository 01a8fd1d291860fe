#pragma once
// Command-line options shared by the examples: --out DIR, --seed N, --threads N, --quick.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

namespace examples {

struct Options {
  std::string out;         // output folder (created)
  std::uint64_t seed = 1;  // every random draw derives from it
  unsigned threads = 0;    // 0: all cores
  bool quick = false;      // reduced run (CI)
};

// Parses the common options; prints usage and exits on --help or on a bad option.
inline Options parse(int argc, char** argv, const std::string& defaultOut,
                     const std::string& description) {
  Options o;
  o.out = defaultOut;
  auto usage = [&](int code) {
    (code ? std::cerr : std::cout)
        << description << "\n\nusage: " << argv[0]
        << " [--out DIR] [--seed N] [--threads N] [--quick]\n"
        << "  --out DIR    where CSV, SVG and JSON results go (default " << defaultOut << ")\n"
        << "  --seed N     seed of every random draw (default 1)\n"
        << "  --threads N  worker threads (default: all cores)\n"
        << "  --quick      a reduced run\n";
    std::exit(code);
  };
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::cerr << argv[0] << ": " << a << " needs a value\n";
        usage(2);
      }
      return argv[++k];
    };
    try {
      if (a == "--out") {
        o.out = value();
      } else if (a == "--seed") {
        o.seed = std::stoull(value());
      } else if (a == "--threads") {
        o.threads = static_cast<unsigned>(std::stoul(value()));
      } else if (a == "--quick") {
        o.quick = true;
      } else if (a == "--help" || a == "-h") {
        usage(0);
      } else {
        std::cerr << argv[0] << ": unknown option " << a << "\n";
        usage(2);
      }
    } catch (const std::exception&) {
      std::cerr << argv[0] << ": bad value for " << a << "\n";
      usage(2);
    }
  }
  if (o.threads == 0) o.threads = std::max(1u, std::thread::hardware_concurrency());
  std::filesystem::create_directories(o.out);
  return o;
}

}  // namespace examples
