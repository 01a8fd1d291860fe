# Runs one example with a bad command line and requires the named error: exit code 2 (not a
# crash, whose code or signal differs) and a line on stderr matching EXPECT.
#
#   cmake -DPROGRAM=<exe> -DARGS="--threads|-1" -DEXPECT=<regex> -P expect_usage_error.cmake
#
# ARGS separates the program's arguments with '|' (a ';' would split the ctest command); a
# ';' inside an argument is written %3B.
string(REPLACE "|" ";" args "${ARGS}")
string(REPLACE "%3B" "\\;" args "${args}")
execute_process(COMMAND "${PROGRAM}" ${args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc STREQUAL "2")
  message(FATAL_ERROR "expected exit code 2, got '${rc}'\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(NOT err MATCHES "${EXPECT}")
  message(FATAL_ERROR "stderr does not match '${EXPECT}':\n${err}")
endif()
message(STATUS "exit code 2: ${err}")
