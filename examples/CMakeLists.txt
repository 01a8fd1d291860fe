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

# Every example runs in ctest (the experiments in their reduced --quick form), so an example
# that crashes or rejects its own defaults fails the suite. Outputs go to the build tree.
if(DELTAARRAY_BUILD_TESTS)
  set(example_args_quickstart "")
  set(example_args_topology_swap "")
  set(example_args_kinematics "")
  set(example_args_translate "")
  set(example_args_gait_comparison --quick)
  set(example_args_learn_gait --quick)
  foreach(stem quickstart topology_swap kinematics translate gait_comparison learn_gait)
    if(TARGET ${stem})
      add_test(NAME example.${stem}
        COMMAND ${stem} --out ${CMAKE_BINARY_DIR}/example-out/${stem} ${example_args_${stem}})
      set_tests_properties(example.${stem} PROPERTIES LABELS example TIMEOUT 600)
    endif()
  endforeach()
endif()
