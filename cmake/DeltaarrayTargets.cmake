# Helpers for the project's own tests, benchmarks and examples. Not installed, not exported:
# warnings and sanitizers apply to our targets only and never leak to users.

add_library(deltaarray_dev_flags INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(deltaarray_dev_flags INTERFACE
    -Wall -Wextra -Wpedantic -Wconversion -Wshadow)
  if(DELTAARRAY_SANITIZE)
    target_compile_options(deltaarray_dev_flags INTERFACE
      -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(deltaarray_dev_flags INTERFACE -fsanitize=address,undefined)
  endif()
endif()

# The compiled mode's library is ours too: the same warnings and sanitizers.
if(TARGET deltaarray_compiled)
  target_link_libraries(deltaarray_compiled PRIVATE $<BUILD_INTERFACE:deltaarray_dev_flags>)
  if(DELTAARRAY_SANITIZE)
    # It holds the training loops and the estimator (src/): unoptimised under the sanitizers
    # they ran test_learning_nn 148 s instead of 11 (the test command, 2026-12-25), as
    # deltaarray_sanitizer_optimize (tests/) says of the programs that run such loops.
    target_compile_options(deltaarray_compiled PRIVATE -O1)
  endif()
endif()

# deltaarray_program(<name> SOURCES <src>... [SIMBODY] [MUJOCO] [ENGINES] [HEADER_ONLY]
#                    [LIBS <lib>...]): SIMBODY and MUJOCO link one engine, ENGINES every engine
# found (deltaarray::engines, for deltaarray/engines/engines.hpp). With DELTAARRAY_COMPILED_LIB
# ON our programs are built in the compiled mode (they link deltaarray::compiled,
# core/compiled_lib.hpp) unless HEADER_ONLY.
function(deltaarray_program name)
  cmake_parse_arguments(ARG "SIMBODY;MUJOCO;ENGINES;HEADER_ONLY" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # Simbody 3.7's own headers do not compile as C++20 (its Vec/Mat comparison operators become
  # ambiguous with the rewritten candidates of C++20's operator==), so programs that include
  # them stay C++17 whatever DELTAARRAY_CXX_STANDARD says.
  set(standard ${DELTAARRAY_CXX_STANDARD})
  if(ARG_SIMBODY OR (ARG_ENGINES AND DELTAARRAY_HAS_SIMBODY))
    set(standard 17)
  endif()
  set_target_properties(${name} PROPERTIES CXX_STANDARD ${standard}
    CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_link_libraries(${name} PRIVATE deltaarray::deltaarray deltaarray_dev_flags ${ARG_LIBS})
  if(TARGET deltaarray::compiled AND NOT ARG_HEADER_ONLY)
    target_link_libraries(${name} PRIVATE deltaarray::compiled)
  endif()
  if(ARG_SIMBODY)
    target_link_libraries(${name} PRIVATE deltaarray::simbody)
  endif()
  if(ARG_MUJOCO)
    target_link_libraries(${name} PRIVATE deltaarray::mujoco)
  endif()
  if(ARG_ENGINES)
    target_link_libraries(${name} PRIVATE deltaarray::engines)
  endif()
endfunction()

# deltaarray_shared_pch(<target>): with DELTAARRAY_PROGRAMS_PCH (and Simbody found), <target>
# compiles with the programs' one precompiled header: the library's umbrellas, the engines of
# deltaarray::engines and, when built, deltaarray::mpi. The first target given builds it, the
# others reuse it, so each gets the flags that header needs: every engine and MPI linked, C++17
# (Simbody 3.7's headers are not C++20 clean, deltaarray_program).
# Measured with clang 14 on the project's 2-core VM: fault_detection.cpp 25.8 -> 18.0 CPU s and
# hybrid_walls.cpp 22.1 -> 14.0 at -O3, the header itself 13 s; at -O1 bench_simbody.cpp
# 15.4 -> 10.5, bench_mujoco.cpp 13.8 -> 9.4, bench_learning.cpp 13.8 -> 10.1, bench_control.cpp
# 13.5 -> 11.7 (bench_kinematics.cpp, 3 s, is left out: it includes little). A header of the
# third-party libraries alone saves 1-3 s. With g++ 12 it saves nothing (its 680 MB header takes
# as long to load as the headers to parse). The test command's clang build of the examples and
# benchmarks turns it on; off, each program compiles as written, so a forgotten include is
# noticed.
option(DELTAARRAY_PROGRAMS_PCH
  "Compile the Simbody examples and the benchmarks with one precompiled header" OFF)
function(deltaarray_shared_pch target)
  if(NOT DELTAARRAY_PROGRAMS_PCH OR NOT DELTAARRAY_HAS_SIMBODY)
    return()
  endif()
  target_link_libraries(${target} PRIVATE deltaarray::engines)
  if(DELTAARRAY_HAS_MPI)
    target_link_libraries(${target} PRIVATE deltaarray::mpi)
  endif()
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17)
  get_property(owner GLOBAL PROPERTY deltaarray_pch_owner)
  if(owner)
    target_precompile_headers(${target} REUSE_FROM ${owner})
    return()
  endif()
  set_property(GLOBAL PROPERTY deltaarray_pch_owner ${target})
  set(headers <deltaarray/deltaarray.hpp> <deltaarray/control/anomaly_score.hpp>
    <deltaarray/learning/learning.hpp> <deltaarray/tasks/tasks.hpp>
    <deltaarray/engines/engines.hpp>)
  if(DELTAARRAY_HAS_MPI)
    list(APPEND headers <deltaarray/mpi/mpi.hpp>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()

# deltaarray_mpi_launch(<out-var> <ranks>): the command line that starts <ranks> ranks with
# the MPI launcher FindMPI found, for tests. Open MPI refuses more ranks than cores unless
# oversubscribed (CI has 2 cores shared with other jobs), and refuses to run as root unless
# allowed: DELTAARRAY_MPI_TEST_ENV holds the environment that allows it (CI runs as root;
# newer versions read the variables, older ones the flag, so both are given when root).
if(DELTAARRAY_HAS_MPI)
  set(DELTAARRAY_MPI_IS_OPENMPI OFF)
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE launcher_version
    ERROR_QUIET TIMEOUT 10)
  if(launcher_version MATCHES "Open MPI|OpenRTE")
    set(DELTAARRAY_MPI_IS_OPENMPI ON)
  endif()
  set(DELTAARRAY_MPI_TEST_ENV "")
  if(DELTAARRAY_MPI_IS_OPENMPI)
    set(DELTAARRAY_MPI_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
      OMPI_MCA_rmaps_base_oversubscribe=1)
  endif()
endif()
function(deltaarray_mpi_launch out ranks)
  set(cmd ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks})
  if(DELTAARRAY_MPI_IS_OPENMPI)
    list(APPEND cmd --oversubscribe)
    execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(uid STREQUAL "0")
      list(APPEND cmd --allow-run-as-root)
    endif()
  endif()
  set(${out} ${cmd} ${MPIEXEC_PREFLAGS} PARENT_SCOPE)
endfunction()
