#!/usr/bin/env bash
# The test command: installs what is missing, then configures, builds and runs every test in
# three builds (docs/design.md "The test loop" has the measurements behind this layout):
#  1. Release, g++ -O3: the checks of the toolchain and the package (DELTAARRAY_UNIT_TESTS=OFF,
#     tests/CMakeLists.txt): the compile-fail tests (their diagnostics), the package tests (an
#     installed and an added consumer project; the installed one includes every header), the
#     replay page in headless Chromium, the compiled mode (DELTAARRAY_COMPILED_LIB,
#     core/compiled_lib.hpp) against the header-only one, the batched field's bits under
#     AVX2/AVX-512.
#  2. Release, clang -O1: the examples (each run in its --quick form, also under mpirun) and
#     the benchmarks' smoke runs.
#  3. AddressSanitizer + UndefinedBehaviorSanitizer with assertions on, the library as C++20,
#     compiled by clang at -O0 (programs that run long numerical loops at -O1, marked in
#     tests/: deltaarray_sanitizer_optimize): every unit-test program, run once, in the
#     compiled mode (they link deltaarray::compiled; the examples are header-only, so each run
#     tests both modes).
# The unit tests are compiled once, by clang under the sanitizers: a second, g++ -O3 build of
# them cost 610 CPU s and put the command over its 10-minute budget (842 s on 2 idle cores).
# DELTAARRAY_TEST_FULL=1 adds them to build 1 (every GoogleTest case a ctest test of its own):
# the check before a release.
# The three builds compile at the same time, and then their three test sets run at the same
# time (the examples' runs as soon as their build is done, at nice 10): the work is compiling,
# so this keeps both cores busy to the end (one build after another left a core idle while a
# build's last, longest translation units compiled). A line
# says when each build and each test set is done; their output is printed when all are; any
# failure fails the command.
# DELTAARRAY_PROGRAMS_CXX and DELTAARRAY_SANITIZE_CXX choose the compilers of builds 2 and 3
# (default clang++); JOBS the parallel jobs of each build and test set (default: the cores).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DELTAARRAY_BUILD_DIR:-$root/build}"
jobs="${JOBS:-$(nproc)}"

"$root/scripts/install-deps.sh"

step() { printf '\n==== %s ====\n' "$*"; }

# <dir> <log> <command...>: runs the command in the background, its output into <dir>/<log>
# and its exit status into <dir>/<log>.rc; says when it is done.
in_background() {
  local dir="$1" log="$2"
  shift 2
  (
    set +e
    "$@" > "$dir/$log" 2>&1
    rc=$?
    echo $rc > "$dir/$log.rc"
    echo "  $(basename "$dir"): $log done (exit $rc) at $(date +%T)"
  ) &
}
# <dir> <log> <title>: prints the output of a finished background command; fails if it failed.
report() {
  step "$3"
  cat "$1/$2"
  [ "$(cat "$1/$2.rc")" = 0 ] || { echo "FAILED: $3" >&2; return 1; }
}

step "configure: Release (g++), Release (clang), ASan + UBSan (clang)"
# Build 1. The replay page's browser test must run here: without Chromium configuring fails.
unit_tests=OFF
[ "${DELTAARRAY_TEST_FULL:-0}" = 1 ] && unit_tests=ON
cmake -S "$root" -B "$build/release" -DCMAKE_BUILD_TYPE=Release -DDELTAARRAY_REQUIRE_BROWSER=ON \
  -DDELTAARRAY_BUILD_EXAMPLES=OFF -DDELTAARRAY_BUILD_BENCHMARKS=OFF -DDELTAARRAY_COMPILED_LIB=ON \
  -DDELTAARRAY_UNIT_TESTS=$unit_tests
# Build 2: no test program; the examples and benchmarks with one precompiled header
# (deltaarray_shared_pch, cmake/DeltaarrayTargets.cmake).
# At -O1: their runs check what the examples write and refuse, not their speed, and clang -O1
# compiles them in 0.6-0.9x the CPU time of -O3 (docs/design.md "The test loop").
cmake -S "$root" -B "$build/programs" -DCMAKE_CXX_COMPILER="${DELTAARRAY_PROGRAMS_CXX:-clang++}" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DDELTAARRAY_TEST_MODULES=none -DDELTAARRAY_PROGRAMS_PCH=ON
# Build 3 finds three kinds of bug: sanitizers on every test, the library compiled as C++20
# (its concepts instead of the C++17 traits), and by a second compiler. Programs that include
# Simbody stay C++17 (Simbody 3.7's headers are not C++20 clean; cmake/DeltaarrayTargets.cmake).
cmake -S "$root" -B "$build/asan" -DCMAKE_CXX_COMPILER="${DELTAARRAY_SANITIZE_CXX:-clang++}" \
  -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O0 -g0" \
  -DDELTAARRAY_SANITIZE=ON -DDELTAARRAY_CXX_STANDARD=20 -DDELTAARRAY_COMPILED_LIB=ON \
  -DDELTAARRAY_BUILD_BENCHMARKS=OFF -DDELTAARRAY_BUILD_EXAMPLES=OFF \
  -DDELTAARRAY_TEST_GRANULARITY=program

step "build: the three at once, $jobs compile jobs in all (output below when all are done)"
# One make jobserver for the three builds: exactly $jobs compilers run at any time, and a core
# freed by one build's last translation unit takes the next build's. (Three builds with
# $jobs jobs each, 3x oversubscribed, cost 20-45 % more CPU time per translation unit on the
# project's 2-core VM: caches and memory bandwidth are shared.)
printf '.PHONY: all release asan programs\nall: release asan programs\nrelease asan programs:\n\t+@$(MAKE) -C "%s/$@" > "%s/$@/build.log" 2>&1; rc=$$?; echo $$rc > "%s/$@/build.log.rc"; echo "  $@: build done (exit $$rc) at $$(date +%%T)"\n' \
  "$build" "$build" "$build" > "$build/builds.mk"
# The examples' runs start as soon as their build is done, at nice 10: the build that is still
# compiling (the sanitizers', the last) keeps the cores it uses, and the runs take the cycles
# its last translation units leave idle.
rm -f "$build"/*/build.log.rc "$build"/*/ctest.log.rc
(
  while [ ! -f "$build/programs/build.log.rc" ]; do sleep 1; done
  if [ "$(cat "$build/programs/build.log.rc")" = 0 ]; then
    in_background "$build/programs" ctest.log nice -n 10 ctest --test-dir "$build/programs" \
      -j 1 --output-on-failure
    wait
  fi
) &
programs_tests=$!
make -j "$jobs" -f "$build/builds.mk" all
failed=0
report "$build/release" build.log "Release, g++: build (toolchain and package checks)" || failed=1
report "$build/programs" build.log "Release, clang -O1: build (the examples and the benchmarks)" ||
  failed=1
report "$build/asan" build.log "ASan + UBSan, C++20, clang: build (the test suite)" || failed=1
[ "$failed" = 0 ] || { wait "$programs_tests"; exit 1; }

step "tests: the three sets at once (output below when all are done)"
# The Release set has the longest chains (install, then the package consumers; the
# compile-fail compiles) and the sanitizer set the longest programs: they get the jobs, the
# examples' runs (started above, after their build) one. At the examples' nice 10 too, so the
# three sets share the cores evenly from here (at nice 0 these two left the examples' runs the
# last set, 17 s after them).
in_background "$build/release" ctest.log nice -n 10 ctest --test-dir "$build/release" \
  -j "$jobs" --output-on-failure
in_background "$build/asan" ctest.log env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  UBSAN_OPTIONS=print_stacktrace=1 nice -n 10 ctest --test-dir "$build/asan" -j "$jobs" \
  --output-on-failure -LE compile_fail
wait
report "$build/release" ctest.log \
  "Release, g++: compile-fail, packaging, the browser test, the modes, the ISA bits" || failed=1
report "$build/programs" ctest.log \
  "Release, clang: the examples' runs and the benchmarks' smoke runs" || failed=1
report "$build/asan" ctest.log "ASan + UBSan, C++20, clang: the test suite" || failed=1
[ "$failed" = 0 ]

step "all test builds passed"
