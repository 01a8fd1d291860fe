# deltaarray::mpi (include/deltaarray/mpi/): built when MPI is found. The unit tests run alone
# and under the MPI launcher with 2 ranks; the failure driver checks that a rank that throws,
# or ranks that disagree on their jobs, end every rank with a non-zero exit and no hang.
#
# In the sanitizer build they run with AddressSanitizer and UBSan but without LeakSanitizer:
# Open MPI never frees part of what MPI_Init allocates (libmpi, open-pal, hwloc, and MCA
# plugins it has unloaded by exit, which LSan reports as "<unknown module>", so a suppression
# list cannot name them: about 120 kB in 3300 allocations with Open MPI 4.1.4).
#
# The serializer's byte packing needs no MPI: its tests are built in every build.
deltaarray_test(test_mpi_serialize SOURCES test_serialize.cpp)

if(NOT DELTAARRAY_HAS_MPI OR NOT DELTAARRAY_UNIT_TESTS)
  return()
endif()
set(env ${DELTAARRAY_MPI_TEST_ENV})
if(DELTAARRAY_SANITIZE)
  list(APPEND env ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
endif()

deltaarray_program(test_mpi SOURCES test_mpi.cpp LIBS deltaarray::mpi GTest::gtest)
deltaarray_program(mpi_failure_driver SOURCES failure_driver.cpp LIBS deltaarray::mpi)
# Whole rollouts on the kinematic test engine: at -O0 under the sanitizers test_mpi ran 31 s
# on each of its two launches (the test command, 2026-12-25).
deltaarray_sanitizer_optimize(test_mpi)
# Both run their rollouts on the kinematic test engine (tests/common).
target_include_directories(test_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_include_directories(mpi_failure_driver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)

deltaarray_mpi_launch(launch2 2)
add_test(NAME mpi.unit.np1 COMMAND test_mpi)
add_test(NAME mpi.unit.np2 COMMAND ${launch2} $<TARGET_FILE:test_mpi> ${MPIEXEC_POSTFLAGS})
set_tests_properties(mpi.unit.np1 mpi.unit.np2 PROPERTIES LABELS "unit;mpi" TIMEOUT 60
  ENVIRONMENT "${env}")

foreach(mode throw mismatch abort)
  add_test(NAME mpi.failure.${mode}
    COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${launch2}" -DDRIVER=$<TARGET_FILE:mpi_failure_driver>
      -DMODE=${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
  set_tests_properties(mpi.failure.${mode} PROPERTIES LABELS "unit;mpi" TIMEOUT 60
    ENVIRONMENT "${env}")
endforeach()
