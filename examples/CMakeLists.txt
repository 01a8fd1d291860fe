# Every examples/<name>.cpp is one program. Programs that need the physics engine declare it
# with a first line "// deltaarray: simbody" and are built only when Simbody is found.
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS example_sources)
  get_filename_component(stem ${src} NAME_WE)
  file(STRINGS ${src} first_line LIMIT_COUNT 1)
  if(first_line MATCHES "deltaarray: simbody")
    if(DELTAARRAY_HAS_SIMBODY)
      deltaarray_program(${stem} SOURCES ${src} SIMBODY)
    endif()
  else()
    deltaarray_program(${stem} SOURCES ${src})
  endif()
endforeach()
