# Every examples/<name>.cpp is one program, and its own first lines say how it is built and run:
#   // deltaarray: simbody        it needs the physics engine: built only when Simbody is found
#   // deltaarray-ctest: ARGS     ctest runs it as example.<name> with ARGS (its --quick form)
# so adding an example is adding its file: it is built, run in ctest and its command line
# checked (example.cli.unknown_flag_<name>) with no list here to extend.
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(example_stems "")
set(simbody_example_stems "")
foreach(src IN LISTS example_sources)
  get_filename_component(stem ${src} NAME_WE)
  file(STRINGS ${src} tags REGEX "^// deltaarray(-ctest)?:")
  set(needs_simbody OFF)
  set(ctest_args_${stem} "")
  set(has_ctest_line OFF)
  foreach(tag IN LISTS tags)
    if(tag MATCHES "^// deltaarray: simbody$")
      set(needs_simbody ON)
    elseif(tag MATCHES "^// deltaarray-ctest:(.*)$")
      separate_arguments(ctest_args_${stem} UNIX_COMMAND "${CMAKE_MATCH_1}")
      set(has_ctest_line ON)
    else()
      message(FATAL_ERROR "${src}: unknown tag '${tag}' (expected '// deltaarray: simbody' or "
        "'// deltaarray-ctest: ARGS')")
    endif()
  endforeach()
  if(NOT has_ctest_line)
    message(FATAL_ERROR "${src}: no '// deltaarray-ctest: ARGS' line (the arguments of its ctest "
      "run, possibly none; examples/CMakeLists.txt)")
  endif()
  if(needs_simbody)
    if(NOT DELTAARRAY_HAS_SIMBODY)
      continue()
    endif()
    # The physics examples run on every engine found (--engine, deltaarray/engines/engines.hpp;
    # Simbody is their default).
    deltaarray_program(${stem} SOURCES ${src} ENGINES)
    list(APPEND simbody_example_stems ${stem})
  else()
    deltaarray_program(${stem} SOURCES ${src})
  endif()
  list(APPEND example_stems ${stem})
  # Under an MPI launcher the experiments share their rollouts (common/distributed.hpp).
  if(DELTAARRAY_HAS_MPI)
    target_link_libraries(${stem} PRIVATE deltaarray::mpi)
    target_compile_definitions(${stem} PRIVATE DELTAARRAY_EXAMPLES_MPI=1)
  endif()
endforeach()

# The Simbody examples parse the same headers: with DELTAARRAY_PROGRAMS_PCH they share one
# precompiled header with the benchmarks (deltaarray_shared_pch, cmake/DeltaarrayTargets.cmake).
foreach(stem IN LISTS simbody_example_stems)
  deltaarray_shared_pch(${stem})
endforeach()

# Every example runs in ctest (the experiments in their reduced --quick form), so an example
# that crashes or rejects its own defaults fails the suite. Outputs go to the build tree.
if(DELTAARRAY_BUILD_TESTS)
  foreach(stem IN LISTS example_stems)
    add_test(NAME example.${stem}
      COMMAND ${stem} --out ${CMAKE_BINARY_DIR}/example-out/${stem} ${ctest_args_${stem}})
    set_tests_properties(example.${stem} PROPERTIES LABELS example TIMEOUT 600)
  endforeach()
  if(TARGET translate)
    # The main job (pose feedback with footprint activation, the default policy) must end
    # within 0.05 spacings and 1 degree of its goal pose; position feedback within 0.1
    # spacings. (A pass needs the error lines with an ok status; the exit code alone is not
    # enough under PASS_REGULAR_EXPRESSION, so the lines must end right after the numbers.)
    set_tests_properties(example.translate PROPERTIES
      PASS_REGULAR_EXPRESSION "final heading error -?0\\.[0-9]+ deg\nfinal error [0-9.]+ m = 0\\.0[0-4][0-9] delta spacings\n")
    add_test(NAME example.translate_feedback
      COMMAND translate --policy feedback --out ${CMAKE_BINARY_DIR}/example-out/translate_feedback)
    set_tests_properties(example.translate_feedback PROPERTIES LABELS example TIMEOUT 600
      PASS_REGULAR_EXPRESSION "= 0\\.0[0-9][0-9] delta spacings\n")
    # The main job on MuJoCo (--engine, deltaarray/engines/engines.hpp) meets the same goal
    # (about 1.6 CPU s).
    if(DELTAARRAY_HAS_MUJOCO)
      add_test(NAME example.translate_mujoco
        COMMAND translate --engine mujoco --out ${CMAKE_BINARY_DIR}/example-out/translate_mujoco)
      set_tests_properties(example.translate_mujoco PROPERTIES LABELS example TIMEOUT 600
        PASS_REGULAR_EXPRESSION "final heading error -?0\\.[0-9]+ deg\nfinal error [0-9.]+ m = 0\\.0[0-4][0-9] delta spacings\n")
    endif()
    # A world the engine cannot represent is refused before anything runs, with the engine's
    # named error: tested where each engine refuses (tests/mujoco/test_mujoco_engine.cpp: a
    # polygon object). hybrid_walls' force-limited world, refused by MuJoCo until its
    # depthAtForce, now runs on it (--quick: 25-47 s with rollouts of 200 ticks, too long for
    # the test command's runs).
    # An engine the program does not know is a usage error naming the flag and the choices.
    add_test(NAME example.translate_unknown_engine
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:translate>
        "-DARGS=--engine|bullet|--out|${CMAKE_BINARY_DIR}/example-out/translate_bullet"
        "-DEXPECT=translate: --engine expects one of simbody.mujoco, got 'bullet'"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_usage_error.cmake)
    set_tests_properties(example.translate_unknown_engine PROPERTIES LABELS example TIMEOUT 60)
    # --shape takes the ten benchmark names and lists them; --polygon a simple counter-clockwise
    # outline that fits on the array at every heading, and --symmetry an order it has, else a
    # usage error naming the flag (each exits before anything runs).
    set(_translate_usage
      "unknown_shape|--shape|blob|translate: --shape expects one of block.cross.diamond.hexagon.star.triangle.parallelogram.semicircle.trapezium.disc, got 'blob'"
      "polygon_too_few|--polygon|0,0%3B0.05,0|translate: --polygon expects at least 3 points x1,y1.x2,y2.* got 2"
      "polygon_not_numbers|--polygon|0,0%3B0.05,zero%3B0,0.05|translate: --polygon expects points x1,y1.x2,y2.* got '0.05,zero'"
      "polygon_self_intersecting|--polygon|0,0%3B0.06,0.04%3B0.06,0%3B0,0.05|translate: --polygon expects a simple counter-clockwise outline: PlanarShape::polygon: expected a simple outline \\(no self-intersection\\)"
      "polygon_non_finite|--polygon|0,0%3Bnan,0%3B0,0.05|translate: --polygon expects points x1,y1.x2,y2.* got 'nan,0'"
      "polygon_repeated_vertex|--polygon|0,0%3B0.05,0%3B0.05,0%3B0,0.05|translate: --polygon expects a simple counter-clockwise outline: PlanarShape::polygon: expected distinct vertices, got vertices 1 and 2"
      "polygon_zero_area|--polygon|0,0%3B0.05,0%3B0.1,0|translate: --polygon expects a simple counter-clockwise outline: PlanarShape::polygon: expected an outline of positive area, got area 0"
      "polygon_clockwise|--polygon|0,0%3B0,0.05%3B0.05,0|translate: --polygon expects a simple counter-clockwise outline: PlanarShape::polygon: expected a counter-clockwise outline"
      "shape_and_polygon|--shape|star|--polygon|0,0%3B0.05,0%3B0,0.05|translate: --shape and --polygon are exclusive"
      "polygon_too_large|--polygon|-0.3,-0.3%3B0.3,-0.3%3B0.3,0.3%3B-0.3,0.3|translate: --polygon: the object's polygon footprint of 4 vertices \\(area 0.36 m\\^2, bounding radius 0.424264 m\\) does not fit on the array of 64 deltas .* at every heading"
      "polygon_symmetry_missing|--polygon|-0.05,-0.05%3B0.05,-0.05%3B0.05,0.05%3B-0.05,0.05|--symmetry|3|translate: --symmetry 3 expects an order the --polygon outline has: PlanarShape::polygon: expected the declared symmetry order 3"
      "symmetry_without_polygon|--shape|star|--symmetry|5|translate: --symmetry declares --polygon's symmetry order, got no --polygon")
    foreach(_case IN LISTS _translate_usage)
      string(FIND "${_case}" "|" _bar)
      string(SUBSTRING "${_case}" 0 ${_bar} _name)
      math(EXPR _bar "${_bar} + 1")
      string(SUBSTRING "${_case}" ${_bar} -1 _rest)
      string(FIND "${_rest}" "|translate: " _at REVERSE)
      string(SUBSTRING "${_rest}" 0 ${_at} _args)
      math(EXPR _at "${_at} + 1")
      string(SUBSTRING "${_rest}" ${_at} -1 _expect)
      add_test(NAME example.translate_${_name}
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:translate>
          "-DARGS=${_args}|--out|${CMAKE_BINARY_DIR}/example-out/translate_${_name}"
          "-DEXPECT=${_expect}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_usage_error.cmake)
      set_tests_properties(example.translate_${_name} PROPERTIES LABELS example TIMEOUT 60)
    endforeach()
    # The paper's open-loop attractor runs too (no accuracy asked of it here).
    add_test(NAME example.translate_attractor
      COMMAND translate --policy attractor --out ${CMAKE_BINARY_DIR}/example-out/translate_attractor)
    set_tests_properties(example.translate_attractor PROPERTIES LABELS example TIMEOUT 600)
    # A goal whose footprint leaves the array is bad input: a clear message, not a rollout.
    add_test(NAME example.translate_goal_off_array
      COMMAND translate --goal 1,1 --out ${CMAKE_BINARY_DIR}/example-out/translate_off)
    set_tests_properties(example.translate_goal_off_array PROPERTIES LABELS example
      PASS_REGULAR_EXPRESSION "translate: --goal must keep the object's whole footprint on the array; at \\(1, 1\\) m"
      FAIL_REGULAR_EXPRESSION "translate: translate:")
    # Near the edge the centre is on the array but a corner is not.
    add_test(NAME example.translate_goal_footprint_off
      COMMAND translate --goal 0.03,0.03,45 --out ${CMAKE_BINARY_DIR}/example-out/translate_edge)
    set_tests_properties(example.translate_goal_footprint_off PROPERTIES LABELS example
      PASS_REGULAR_EXPRESSION "translate: --goal must keep the object's whole footprint on the array; at \\(0.03, 0.03\\) m, heading 45 deg it reaches")
    # Far away is outside the library's position range (a lattice index rounded through an int
    # once wrapped (1e300, 1e300) onto cell 0).
    add_test(NAME example.translate_goal_far_away
      COMMAND translate --goal 1e300,1e300 --out ${CMAKE_BINARY_DIR}/example-out/translate_far)
    set_tests_properties(example.translate_goal_far_away PROPERTIES LABELS example
      PASS_REGULAR_EXPRESSION "translate: --goal must have x and y within \\+-1000 m \\(the library's position range, core/ranges.hpp\\), got \\(1e\\+300, 1e\\+300")
    # A full disk (a link to /dev/full) fails with the file and the reason, exit code 2; Ctrl-C
    # stops the run and says so (exit code 130, "interrupted": true). Linux: /dev/full, kill.
    if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
      add_test(NAME example.translate_full_disk
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:translate>
          -DOUT=${CMAKE_BINARY_DIR}/example-out/translate_full
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_full_disk.cmake)
      add_test(NAME example.translate_interrupted
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:translate>
          -DOUT=${CMAKE_BINARY_DIR}/example-out/translate_interrupted
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_interrupt.cmake)
      set_tests_properties(example.translate_full_disk example.translate_interrupted PROPERTIES
        LABELS example TIMEOUT 300)
    endif()
  endif()

  # Under mpirun -np 2 (one thread per rank) a quick experiment writes the same files as one
  # (--replay 1: the replayed task lies in rank 1's block, its page is still rank 0's)
  # process on two threads: summary.json without its wall-clock time (wall_seconds) and
  # thread count (threads), every other file byte for byte (expect_same_under_mpi.cmake).
  # The one process is example.pose_control's own run (its ctest line is that run's
  # arguments, --threads 2 included: a fixture), so the quick run is not computed a third
  # time (3.1 CPU s, clang -O1).
  # Ranks started with different seeds fail, every one of them, without hanging.
  if(DELTAARRAY_HAS_MPI AND TARGET pose_control)
    string(REPLACE ";--threads;2" "" mpi_args "${ctest_args_pose_control}")
    if(mpi_args STREQUAL ctest_args_pose_control OR NOT mpi_args MATCHES "--replay;1")
      message(FATAL_ERROR "examples/pose_control.cpp: its ctest line must end in --threads 2 and "
        "replay task 1 (example.mpi.pose_control compares that run with 2 ranks), got "
        "'${ctest_args_pose_control}'")
    endif()
    # That run starts from an empty directory, so that only its own files are compared.
    add_test(NAME example.pose_control.clear_out
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_BINARY_DIR}/example-out/pose_control)
    set_tests_properties(example.pose_control.clear_out PROPERTIES LABELS example
      FIXTURES_SETUP pose_control_out)
    set_tests_properties(example.pose_control PROPERTIES FIXTURES_REQUIRED pose_control_out
      FIXTURES_SETUP pose_control_single)
    deltaarray_mpi_launch(launch2 2)
    add_test(NAME example.mpi.pose_control
      COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${launch2}" -DPROGRAM=$<TARGET_FILE:pose_control>
        "-DARGS=${mpi_args}" -DSINGLE=${CMAKE_BINARY_DIR}/example-out/pose_control
        -DOUT=${CMAKE_BINARY_DIR}/example-out/mpi_pose_control
        "-DIGNORE=wall_seconds;threads" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_same_under_mpi.cmake)
    set_tests_properties(example.mpi.pose_control PROPERTIES FIXTURES_REQUIRED pose_control_single)
    deltaarray_mpi_launch(launch1 1)  # rank 0 with --seed 1, rank 1 with --seed 2
    set(mismatch_out ${CMAKE_BINARY_DIR}/example-out/mpi_mismatch)
    add_test(NAME example.mpi.seed_mismatch
      COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${launch1};$<TARGET_FILE:pose_control>;--quick;--seed;1;--out;${mismatch_out};:;${MPIEXEC_NUMPROC_FLAG};1;$<TARGET_FILE:pose_control>;--quick;--seed;2;--out;${mismatch_out}"
        "-DEXPECT=pose_control: the 2 ranks must build the same command line, got rank 1 has 5 arguments .*: same size, different arguments \\(this is rank 0\\) \\(rank 0 of 2\\);\\(this is rank 1\\) \\(rank 1 of 2\\)"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_failure.cmake)
    set_tests_properties(example.mpi.pose_control example.mpi.seed_mismatch PROPERTIES
      LABELS "example;mpi" TIMEOUT 300 ENVIRONMENT "${DELTAARRAY_MPI_TEST_ENV}")
  endif()

  # Bad command lines (common/cli.hpp): one case per class of bad flag, each requiring exit
  # code 2 and the message that names the program and the flag (expect_usage_error.cmake).
  function(example_usage_error name program args expect)
    if(TARGET ${program})
      add_test(NAME example.cli.${name}
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> "-DARGS=${args}"
          "-DEXPECT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_usage_error.cmake)
      set_tests_properties(example.cli.${name} PROPERTIES LABELS "example;cli" TIMEOUT 60)
    endif()
  endfunction()
  set(not_a_dir ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/out)  # a path under a file
  example_usage_error(negative_threads attractor_accuracy "--threads|-1"
    "attractor_accuracy: --threads expects an integer in \\[1, 256\\], got '-1'")
  example_usage_error(negative_seed learn_gait "--seed|-5"
    "learn_gait: --seed expects an integer in \\[0, [0-9]+\\], got '-5'")
  example_usage_error(wrapped_threads gait_comparison "--threads|99999999999"
    "gait_comparison: --threads expects an integer in \\[1, 256\\], got '99999999999'")
  example_usage_error(too_large_seed quickstart "--seed|18446744073709551616"
    "quickstart: --seed expects an integer in \\[0, 18446744073709551615\\], got '18446744073709551616' \\(too large\\)")
  example_usage_error(trailing_garbage translate "--goal|0.1,0.1junk"
    "translate: --goal expects x,y or x,y,yaw \\(m, m, deg\\), got '0.1,0.1junk'")
  example_usage_error(trailing_garbage_integer kinematics "--steps|8x"
    "kinematics: --steps expects an integer in \\[1, 100000\\], got '8x'")
  example_usage_error(wrong_component_count translate "--goal|0.1,0.1,7,8"
    "translate: --goal expects x,y or x,y,yaw \\(m, m, deg\\), got '0.1,0.1,7,8'")
  example_usage_error(unknown_policy translate "--policy|magic"
    "translate: --policy expects one of pose\\|attractor\\|feedback, got 'magic'")
  example_usage_error(non_numeric translate "--gain|fast"
    "translate: --gain expects a finite number in \\[0.001, 1000\\] 1/s, got 'fast'")
  example_usage_error(non_finite translate "--start|nan,0"
    "translate: --start expects two numbers x,y in m, got 'nan,0'")
  example_usage_error(replay_out_of_range pose_control "--quick|--replay|2|--out|${CMAKE_BINARY_DIR}/example-out/pose_control_bad"
    "pose_control: TaskReplay: expected a job number below 2, got 2")
  example_usage_error(task_out_of_range shapes "--shape|parallelogram|--task|20|--out|${CMAKE_BINARY_DIR}/example-out/shapes_bad"
    "shapes: --task expects a task number below 20, got 20")
  example_usage_error(missing_value topology_swap "--out"
    "topology_swap: --out expects DIR, got nothing")
  foreach(stem attractor_accuracy hybrid_walls learn_gait translate)
    example_usage_error(unwritable_out_${stem} ${stem} "--out|${not_a_dir}"
      "${stem}: --out: cannot create directory .*CMakeLists.txt/out: ")
  endforeach()
  foreach(stem IN LISTS example_stems)
    example_usage_error(unknown_flag_${stem} ${stem} "--bogus"
      "${stem}: unknown option '--bogus' \\(see --help\\)")
  endforeach()
endif()
