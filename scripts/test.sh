#!/usr/bin/env bash
# The test command: installs what is missing, then configures, builds and runs every test in
# two builds: Release (all tests, the replay page in headless Chromium, benchmark smoke runs,
# examples, packaging), and
# AddressSanitizer + UndefinedBehaviorSanitizer with assertions on, the library as C++20,
# compiled by clang (the Release build by g++: two compilers accept the code; clang compiles
# the sanitizer build in about 0.6x g++'s CPU time, measured on test_control's translation unit,
# docs/design.md "The test loop"; DELTAARRAY_SANITIZE_CXX=g++ uses g++).
# The Release tests run while the second build compiles; a failure is reported (and the
# script stops) once that build is done.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DELTAARRAY_BUILD_DIR:-$root/build}"
jobs="${JOBS:-$(nproc)}"

"$root/scripts/install-deps.sh"

step() { printf '\n==== %s ====\n' "$*"; }

# A build's tests run in the background while the next build compiles (the test runs leave a
# core idle for long stretches: single long cases, linking); their output is printed, and
# their result checked, before the script goes on.
tests_in_background() {  # <build dir> [ctest args...]
  local dir="$1"
  shift
  (
    set +e
    ctest --test-dir "$dir" -j "$jobs" --output-on-failure "$@" > "$dir/ctest.log" 2>&1
    echo $? > "$dir/ctest.rc"
  ) &
  background_tests=$!
}
finish_tests() {  # <build dir> <title>
  wait "$background_tests" || true
  step "$2"
  cat "$1/ctest.log"
  [ "$(cat "$1/ctest.rc")" = 0 ]
}

step "Release: build (tests, benchmarks, examples)"
# The replay page's browser test must run here: without Chromium configuring fails.
cmake -S "$root" -B "$build/release" -DCMAKE_BUILD_TYPE=Release -DDELTAARRAY_REQUIRE_BROWSER=ON
cmake --build "$build/release" -j "$jobs"
tests_in_background "$build/release"

step "ASan + UBSan, C++20, clang: build (the test suite with assertions enabled)"
# One build finds three kinds of bug: sanitizers on every test, the library compiled as C++20
# (its concepts instead of the C++17 traits), and by a second compiler. Programs that include
# Simbody stay C++17 (Simbody 3.7's headers are not C++20 clean; cmake/DeltaarrayTargets.cmake).
cmake -S "$root" -B "$build/asan" -DCMAKE_CXX_COMPILER="${DELTAARRAY_SANITIZE_CXX:-clang++}" \
  -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g0" \
  -DDELTAARRAY_SANITIZE=ON -DDELTAARRAY_CXX_STANDARD=20 \
  -DDELTAARRAY_BUILD_BENCHMARKS=OFF -DDELTAARRAY_BUILD_EXAMPLES=OFF \
  -DDELTAARRAY_TEST_GRANULARITY=program
cmake --build "$build/asan" -j "$jobs"
finish_tests "$build/release" "Release: all tests, benchmark smoke runs, examples, packaging"
step "ASan + UBSan, C++20, clang: the test suite"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir "$build/asan" -j "$jobs" --output-on-failure -LE compile_fail

step "all test builds passed"
