find_package(GTest REQUIRED)
include(GoogleTest)

# Test executables are unity builds: their sources compile as one translation unit, so the
# headers are parsed and the templates they share (a simulator, a controller) instantiated
# and optimised once per executable, not once per source (the three Simbody test sources: 43 s
# as one TU against 211 s apart, measured with g++ 12 -O3 on the project's 2-core VM). A
# source must therefore not define a name another source of its executable defines, also in
# an anonymous namespace. OFF builds every source on its own (to find such a clash, or an
# include a source forgot and its neighbour supplied).
option(DELTAARRAY_UNITY_TESTS "Build each test executable as one translation unit" ON)

# How ctest sees a GoogleTest program. "case": every case is a ctest test of its own
# (`ctest -R Suite.Case`, a failure reported by its name). "program": each program runs once
# with all its cases, so a failure is reported by the program and its output names the case.
# The test command's sanitizer build uses "program" (scripts/test.sh): there a process start
# costs about 0.2 s, more than most cases (664 cases: 163 s of test time per case against
# about 40 s per program, clang ASan+UBSan on the project's 2-core VM).
set(DELTAARRAY_TEST_GRANULARITY "case" CACHE STRING
  "Register GoogleTest cases with ctest one by one (case) or one test per program (program)")
set_property(CACHE DELTAARRAY_TEST_GRANULARITY PROPERTY STRINGS case program)
if(NOT DELTAARRAY_TEST_GRANULARITY MATCHES "^(case|program)$")
  message(FATAL_ERROR "DELTAARRAY_TEST_GRANULARITY must be case or program, got "
    "'${DELTAARRAY_TEST_GRANULARITY}'")
endif()

# Whether the unit-test programs are built. OFF builds only the checks that are about the
# toolchain and the package, not the library's behaviour: the compile-fail tests, the package
# consumers, the replay page in a browser, the two modes' agreement (learning.modes_agree), the
# batched field's bits under AVX2/AVX-512, the docs tables and the replay assets. The test
# command's g++ build is such a build; its sanitizer build runs the unit tests
# (scripts/test.sh; why: docs/design.md "The test loop").
option(DELTAARRAY_UNIT_TESTS "Build the unit-test programs (OFF: only the toolchain and package checks)" ON)

# deltaarray_register_gtest(<program> [PREFIX <prefix>] [SHARDS <n>] [COST <c>]): <program>'s
# cases as ctest tests (labelled unit), per DELTAARRAY_TEST_GRANULARITY. SHARDS splits a long
# program into <n> ctest tests with GoogleTest's own sharding (GTEST_TOTAL_SHARDS,
# GTEST_SHARD_INDEX: case i runs in shard i mod n), <program>.shard<i>, so `ctest -j` runs its
# parts at once; COST (ctest's property: the highest start first) goes to each (program
# granularity only; in case granularity every case is a test already).
function(deltaarray_register_gtest name)
  cmake_parse_arguments(ARG "" "PREFIX;SHARDS;COST" "" ${ARGN})
  if(DELTAARRAY_TEST_GRANULARITY STREQUAL "program")
    set(cost)
    if(ARG_COST)
      set(cost COST ${ARG_COST})
    endif()
    if(NOT ARG_SHARDS OR ARG_SHARDS LESS 2)
      add_test(NAME ${ARG_PREFIX}${name} COMMAND ${name})
      set_tests_properties(${ARG_PREFIX}${name} PROPERTIES LABELS unit TIMEOUT 1200 ${cost})
      return()
    endif()
    math(EXPR last "${ARG_SHARDS} - 1")
    foreach(i RANGE ${last})
      set(test ${ARG_PREFIX}${name}.shard${i})
      add_test(NAME ${test} COMMAND ${name})
      set_tests_properties(${test} PROPERTIES LABELS unit TIMEOUT 1200 ${cost}
        ENVIRONMENT "GTEST_TOTAL_SHARDS=${ARG_SHARDS};GTEST_SHARD_INDEX=${i}")
    endforeach()
  else()
    gtest_discover_tests(${name} TEST_PREFIX "${ARG_PREFIX}" DISCOVERY_TIMEOUT 120
      PROPERTIES LABELS unit)
  endif()
endfunction()

# deltaarray_test(<name> SOURCES <src>... [SIMBODY] [LIBS ...] [SHARDS <n>] [COST <c>]): one
# test executable whose GoogleTest cases are registered with ctest (deltaarray_register_gtest).
function(deltaarray_test name)
  if(NOT DELTAARRAY_UNIT_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "SHARDS;COST" "" ${ARGN})
  deltaarray_program(${name} ${ARG_UNPARSED_ARGUMENTS} LIBS GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common)
  if(DELTAARRAY_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  deltaarray_register_gtest(${name} SHARDS "${ARG_SHARDS}" COST "${ARG_COST}")
endfunction()

# deltaarray_compile_fail(<test> <source> <regex>): <source> (a misuse of a template) must fail
# to compile with a message matching <regex>. It is compiled directly (-fsyntax-only, the
# library's include directories, its language level), not as a target of this build tree: a
# `cmake --build` of the tree per case took 15-22 s of wall time each, one after another under
# the tree's lock (the test command, 2026-12-24).
function(deltaarray_compile_fail name source regex)
  set(includes -I${PROJECT_SOURCE_DIR}/include)
  get_target_property(eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  foreach(dir IN LISTS eigen_dirs)
    list(APPEND includes -I${dir})
  endforeach()
  add_test(NAME ${name} COMMAND ${CMAKE_CXX_COMPILER} -std=c++${DELTAARRAY_CXX_STANDARD}
    -fsyntax-only ${includes} ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  set_tests_properties(${name} PROPERTIES LABELS compile_fail PASS_REGULAR_EXPRESSION "${regex}")
endfunction()

# deltaarray_guard_allocations(<target>): every TU of <target> sees Eigen with
# EIGEN_RUNTIME_NO_MALLOC and an eigen_assert that throws, also in Release where NDEBUG
# would compile the guard out (tests/common/eigen_no_malloc.hpp, force-included first).
function(deltaarray_guard_allocations target)
  if(NOT DELTAARRAY_UNIT_TESTS)
    return()  # only unit-test programs guard their allocations
  endif()
  target_compile_options(${target} PRIVATE
    -include ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common/eigen_no_malloc.hpp)
endfunction()

# deltaarray_sanitizer_optimize(<target>): <target>'s cases run long numerical loops (training,
# rollouts, estimators over many ticks), so a sanitizer build optimises it (-O1) whatever its
# flags say. The test command compiles the sanitizer build at -O0 (scripts/test.sh): clang
# ASan+UBSan at -O0 takes 0.2-0.5x the CPU time of -O1 to compile (test_control 53 against 230
# CPU s, test_tasks 13 against 28), but Eigen unoptimised runs 7-14x slower (test_simbody 174
# against 23 s, test_learning_nn 99 against 8.5 s); measured on the project's 2-core VM.
function(deltaarray_sanitizer_optimize target)
  if(DELTAARRAY_SANITIZE AND DELTAARRAY_UNIT_TESTS)
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

# Every module's tests live in tests/<module>/ (mirroring include/deltaarray/<module>/).
# "all": every directory here with a CMakeLists.txt (a new module's tests are built in an
# existing build tree too), simbody/ when Simbody is found, mujoco/ when MuJoCo is found,
# engines/ when either is (deltaarray::engines) and package/ (the consumer projects) unless the
# build is sanitized or core-only; "none": no test program, only the
# runs of the examples and benchmarks (DELTAARRAY_BUILD_TESTS registers them: the test
# command's second Release build); or a list of directories.
set(DELTAARRAY_TEST_MODULES "all" CACHE STRING
  "Test directories built (tests/<module>/; all: every one, none: only example and benchmark runs)")
set(modules ${DELTAARRAY_TEST_MODULES})
if(modules STREQUAL "none")
  set(modules "")
elseif(modules STREQUAL "all")
  file(GLOB entries RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  set(modules "")
  foreach(entry IN LISTS entries)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${entry} AND NOT entry MATCHES "^(simbody|mujoco|engines|package|common)$")
      list(APPEND modules ${entry})
    endif()
  endforeach()
  if(DELTAARRAY_HAS_SIMBODY)
    list(APPEND modules simbody)
  endif()
  if(DELTAARRAY_HAS_MUJOCO)
    list(APPEND modules mujoco)
  endif()
  if(TARGET deltaarray::engines)
    list(APPEND modules engines)
  endif()
  if(NOT DELTAARRAY_CORE_ONLY AND NOT DELTAARRAY_SANITIZE)
    list(APPEND modules package)
  endif()
endif()
foreach(module IN LISTS modules)
  if(module STREQUAL "simbody" AND NOT DELTAARRAY_HAS_SIMBODY)
    continue()  # listed by name, but the build has no Simbody target
  endif()
  if(module STREQUAL "mujoco" AND NOT DELTAARRAY_HAS_MUJOCO)
    continue()  # listed by name, but the build has no MuJoCo target
  endif()
  if(module STREQUAL "engines" AND NOT TARGET deltaarray::engines)
    continue()  # listed by name, but the build has no engine
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
