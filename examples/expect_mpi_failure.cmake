cmake_minimum_required(VERSION 3.21)
# Runs ${COMMAND} (an MPI launch) and requires a non-zero exit within 60 s (no hang) and
# output matching every regular expression of the list ${EXPECT}.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
  TIMEOUT 60)
set(all "${out}${err}")
message(STATUS "exit: ${rc}\n${all}")
if(rc STREQUAL "0")
  message(FATAL_ERROR "expected a non-zero exit, got 0")
endif()
if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "expected the ranks to exit, got '${rc}' (a hang?)")
endif()
foreach(e IN LISTS EXPECT)
  if(NOT all MATCHES "${e}")
    message(FATAL_ERROR "expected output matching '${e}'")
  endif()
endforeach()
