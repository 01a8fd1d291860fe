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
