# cmake -DFIRST=<program> -DSECOND=<program> -P compare_outputs.cmake: runs both programs and
# fails unless both succeed with the same output.
foreach(program IN ITEMS FIRST SECOND)
  execute_process(COMMAND ${${program}} OUTPUT_VARIABLE out_${program} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${${program}} failed (${rc})")
  endif()
endforeach()
if(NOT out_FIRST STREQUAL out_SECOND)
  message(FATAL_ERROR "${FIRST} and ${SECOND} print different results:\n"
    "${out_FIRST}\n---\n${out_SECOND}")
endif()
message(STATUS "the same results:\n${out_FIRST}")
