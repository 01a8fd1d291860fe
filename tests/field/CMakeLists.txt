file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
deltaarray_test(test_field SOURCES ${sources})

# The batched fields against their per-point definition, bit for bit, also with the wider
# packets of AVX2 (4 doubles) and AVX-512 (8; Eigen wants -mfma beside -mavx512f): the
# default build targets the x86-64 baseline (SSE2, 2 doubles), and Eigen's packet primitives
# differ between the widths (issue 25: pnegate). One small source each (seconds to compile),
# built where the build machine runs the instructions (the test machines are the build
# machines; elsewhere the program is left out).
include(CheckCXXSourceRuns)
foreach(isa avx2 avx512)
  if(isa STREQUAL "avx2")
    set(flags -mavx2)
    set(feature avx2)
  else()
    set(flags -mavx512f -mfma)
    set(feature avx512f)
  endif()
  string(REPLACE ";" " " CMAKE_REQUIRED_FLAGS "${flags}")
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"${feature}\") ? 0 : 1; }"
    DELTAARRAY_RUNS_${isa})
  unset(CMAKE_REQUIRED_FLAGS)
  if(DELTAARRAY_RUNS_${isa})
    deltaarray_program(test_field_${isa}
      SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_batched_field_bits.cpp
      LIBS GTest::gtest GTest::gtest_main)
    target_compile_options(test_field_${isa} PRIVATE ${flags})
    deltaarray_register_gtest(test_field_${isa} PREFIX "${isa}.")
  endif()
endforeach()
