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

# deltaarray_test(<name> SOURCES <src>... [SIMBODY] [LIBS ...]): one test executable whose
# GoogleTest cases are registered with ctest one by one.
function(deltaarray_test name)
  deltaarray_program(${name} ${ARGN} LIBS GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common)
  if(DELTAARRAY_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)
endfunction()

# deltaarray_guard_allocations(<target>): every TU of <target> sees Eigen with
# EIGEN_RUNTIME_NO_MALLOC and an eigen_assert that throws, also in Release where NDEBUG
# would compile the guard out (tests/common/eigen_no_malloc.hpp, force-included first).
function(deltaarray_guard_allocations target)
  target_compile_options(${target} PRIVATE
    -include ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common/eigen_no_malloc.hpp)
endfunction()

# Every module's tests live in tests/<module>/ (mirroring include/deltaarray/<module>/).
# ("all": every directory here with a CMakeLists.txt, so a new module's tests are built in an
# existing build tree too; simbody/ and package/ have their own conditions below).
set(DELTAARRAY_TEST_MODULES "all"
  CACHE STRING "Modules whose tests are built (tests/<module>/; all: every one)")
set(modules ${DELTAARRAY_TEST_MODULES})
if(modules STREQUAL "all")
  file(GLOB entries RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  set(modules "")
  foreach(entry IN LISTS entries)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${entry} AND NOT entry MATCHES "^(simbody|package|common)$")
      list(APPEND modules ${entry})
    endif()
  endforeach()
endif()
foreach(module IN LISTS modules)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(DELTAARRAY_HAS_SIMBODY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/simbody/CMakeLists.txt)
  add_subdirectory(simbody)
endif()
if(NOT DELTAARRAY_CORE_ONLY AND NOT DELTAARRAY_SANITIZE)
  add_subdirectory(package)
endif()
