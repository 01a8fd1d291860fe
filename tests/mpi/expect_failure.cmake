cmake_minimum_required(VERSION 3.21)
# Runs ${LAUNCH} ${DRIVER} ${MODE} (2 ranks, failure_driver.cpp) and requires a non-zero
# exit within 30 s and, per mode, the messages that show each rank learnt what went wrong.
execute_process(COMMAND ${LAUNCH} ${DRIVER} ${MODE}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 30)
set(all "${out}${err}")
message(STATUS "exit: ${rc}\n${all}")
if(rc STREQUAL "0")
  message(FATAL_ERROR "${MODE}: expected a non-zero exit, got 0")
endif()
if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "${MODE}: expected the ranks to exit, got '${rc}' (a hang?)")
endif()
if(MODE STREQUAL "throw")
  set(expect
    "rank 0: mpi_failure_driver: a job of the 6 failed; rank 1: job 4 asked to fail"
    "rank 1: mpi_failure_driver: a job of the 6 failed; rank 1: job 4 asked to fail"
    "rank 0 exits with 3" "rank 1 exits with 3")
elseif(MODE STREQUAL "mismatch")
  set(expect
    "rank 0: deltaarray::mpi::runTranslations: the 2 ranks must build the same job list"
    "rank 1 has 6 jobs \\(fingerprint 0x[0-9a-f]+\\) where rank 0 has 6 \\(fingerprint 0x[0-9a-f]+\\): same size, different jobs \\(this is rank 0\\)"
    "same size, different jobs \\(this is rank 1\\)"
    "rank 0 exits with 3" "rank 1 exits with 3")
else()
  set(expect "rank 1: rank-local failure" "rank 1: aborting every rank")
endif()
foreach(e IN LISTS expect)
  if(NOT all MATCHES "${e}")
    message(FATAL_ERROR "${MODE}: expected output matching '${e}'")
  endif()
endforeach()
if(all MATCHES "outcomes\n")
  message(FATAL_ERROR "${MODE}: a rank went on as if nothing had failed")
endif()
