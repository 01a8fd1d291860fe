#!/usr/bin/env bash
# The test command: installs what is missing, then configures, builds and runs every test in
# three builds: Release (all tests, benchmark smoke runs, examples, packaging), AddressSanitizer
# + UndefinedBehaviorSanitizer (the test suite, assertions on), and the core tests as C++20.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DELTAARRAY_BUILD_DIR:-$root/build}"
jobs="${JOBS:-$(nproc)}"

"$root/scripts/install-deps.sh"

step() { printf '\n==== %s ====\n' "$*"; }

step "Release: all tests, benchmark smoke runs, examples, packaging"
cmake -S "$root" -B "$build/release" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build/release" -j "$jobs"
ctest --test-dir "$build/release" -j "$jobs" --output-on-failure

step "ASan + UBSan: the test suite with assertions enabled"
cmake -S "$root" -B "$build/asan" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g0" \
  -DDELTAARRAY_SANITIZE=ON -DDELTAARRAY_BUILD_BENCHMARKS=OFF -DDELTAARRAY_BUILD_EXAMPLES=OFF
cmake --build "$build/asan" -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir "$build/asan" -j "$jobs" --output-on-failure -LE compile_fail

step "C++20: the core tests (Eigen only)"
cmake -S "$root" -B "$build/cxx20" -DCMAKE_BUILD_TYPE=Release -DDELTAARRAY_CXX_STANDARD=20 \
  -DDELTAARRAY_CORE_ONLY=ON -DDELTAARRAY_BUILD_BENCHMARKS=OFF -DDELTAARRAY_BUILD_EXAMPLES=OFF
cmake --build "$build/cxx20" -j "$jobs"
ctest --test-dir "$build/cxx20" -j "$jobs" --output-on-failure -LE compile_fail

step "all test builds passed"
