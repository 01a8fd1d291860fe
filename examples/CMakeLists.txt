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
  set(example_args_attractor_accuracy --quick)
  set(example_args_hybrid_walls --quick)
  foreach(stem quickstart topology_swap kinematics translate gait_comparison learn_gait
      attractor_accuracy hybrid_walls)
    if(TARGET ${stem})
      add_test(NAME example.${stem}
        COMMAND ${stem} --out ${CMAKE_BINARY_DIR}/example-out/${stem} ${example_args_${stem}})
      set_tests_properties(example.${stem} PROPERTIES LABELS example TIMEOUT 600)
    endif()
  endforeach()
  if(TARGET translate)
    # The main job closed on the measured object: must end within 0.1 spacings (3.75 mm).
    add_test(NAME example.translate_feedback
      COMMAND translate --feedback --out ${CMAKE_BINARY_DIR}/example-out/translate_feedback)
    # (A pass needs the error line below 0.100 spacings with an ok status; the exit code alone
    # is not enough under PASS_REGULAR_EXPRESSION, so the line must end right after it.)
    set_tests_properties(example.translate_feedback PROPERTIES LABELS example TIMEOUT 600
      PASS_REGULAR_EXPRESSION "= 0\\.0[0-9][0-9] delta spacings\n")
    # A goal off the array is bad input: a clear message, not a rollout.
    add_test(NAME example.translate_goal_off_array
      COMMAND translate --goal 1,1 --out ${CMAKE_BINARY_DIR}/example-out/translate_off)
    set_tests_properties(example.translate_goal_off_array PROPERTIES LABELS example
      PASS_REGULAR_EXPRESSION "translate: --goal must lie on the array, got \\(1, 1\\) m"
      FAIL_REGULAR_EXPRESSION "translate: translate:")
  endif()
endif()
