# deltaarray::mpi (include/deltaarray/mpi/): built when MPI is found. The unit tests run alone
# and under the MPI launcher with 2 ranks; the failure driver checks that a rank that throws,
# or ranks that disagree on their jobs, end every rank with a non-zero exit and no hang.
#
# Not in the sanitizer build: Open MPI's own start-up allocations that it never frees
# (opal/pmix/hwloc internals) are reported as leaks by LeakSanitizer, which no suppression
# list of ours keeps stable across Open MPI versions; the code under test is the same.
if(NOT DELTAARRAY_HAS_MPI OR DELTAARRAY_SANITIZE)
  return()
endif()

deltaarray_program(test_mpi SOURCES test_mpi.cpp LIBS deltaarray::mpi GTest::gtest)
deltaarray_program(mpi_failure_driver SOURCES failure_driver.cpp LIBS deltaarray::mpi)

deltaarray_mpi_launch(launch2 2)
add_test(NAME mpi.unit.np1 COMMAND test_mpi)
add_test(NAME mpi.unit.np2 COMMAND ${launch2} $<TARGET_FILE:test_mpi> ${MPIEXEC_POSTFLAGS})
set_tests_properties(mpi.unit.np1 mpi.unit.np2 PROPERTIES LABELS "unit;mpi" TIMEOUT 60
  ENVIRONMENT "${DELTAARRAY_MPI_TEST_ENV}")

foreach(mode throw mismatch abort)
  add_test(NAME mpi.failure.${mode}
    COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${launch2}" -DDRIVER=$<TARGET_FILE:mpi_failure_driver>
      -DMODE=${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
  set_tests_properties(mpi.failure.${mode} PROPERTIES LABELS "unit;mpi" TIMEOUT 60
    ENVIRONMENT "${DELTAARRAY_MPI_TEST_ENV}")
endforeach()
