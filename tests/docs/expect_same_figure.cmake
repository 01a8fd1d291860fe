# cmake -DPROGRAM=<program> -DOUT=<file> -DCOMMITTED=<file> -P expect_same_figure.cmake: runs
# `PROGRAM OUT` and fails unless it succeeds and OUT is byte-equal to COMMITTED.
execute_process(COMMAND ${PROGRAM} ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} ${OUT} failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${COMMITTED} RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "${COMMITTED} is not what ${PROGRAM} draws now (${OUT}): rewrite it with "
    "`${PROGRAM} ${COMMITTED}` and commit it")
endif()
