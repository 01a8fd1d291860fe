find_package(GTest REQUIRED)
include(GoogleTest)

# deltaarray_test(<name> SOURCES <src>... [SIMBODY] [LIBS ...]): one test executable whose
# GoogleTest cases are registered with ctest one by one.
function(deltaarray_test name)
  deltaarray_program(${name} ${ARGN} LIBS GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common)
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
set(DELTAARRAY_TEST_MODULES "core;grid;gait;trajectory;field;control;kinematics;learning;sim;tasks;io"
  CACHE STRING "Modules whose tests are built (tests/<module>/)")
foreach(module IN LISTS DELTAARRAY_TEST_MODULES)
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
