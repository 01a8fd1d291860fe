# A full disk must fail loudly (D3c): translate writes summary.json into a symbolic link to
# /dev/full, whose every write fails with ENOSPC as a full file system's does; the run must
# end with exit code 2 and the error naming the file and the reason, not "wrote ...".
#
#   cmake -DPROGRAM=<translate> -DOUT=<folder> -P expect_full_disk.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
file(CREATE_LINK /dev/full "${OUT}/summary.json" SYMBOLIC)
execute_process(COMMAND "${PROGRAM}" --ticks 5 --out "${OUT}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
set(expect "Json::save: cannot write ${OUT}/summary.json: [a-z ]+: No space left on device")
if(NOT rc STREQUAL "2" OR NOT err MATCHES "${expect}" OR out MATCHES "wrote ${OUT}:")
  message(FATAL_ERROR "expected exit code 2 and '${expect}', got '${rc}'\n"
    "stdout:\n${out}\nstderr:\n${err}")
endif()
message(STATUS "exit code 2: ${err}")
