find_package(benchmark REQUIRED)

# deltaarray_bench(<name> SOURCES <src>... [SIMBODY] [SMOKE_ARGS <arg>...]): a Google
# Benchmark program, plus a ctest smoke run (tiny min time, and SMOKE_ARGS, e.g. a filter) so a
# benchmark that crashes fails the test suite. Every benchmark but bench_kinematics (which
# includes little) shares the programs' precompiled header (deltaarray_shared_pch).
function(deltaarray_bench name)
  cmake_parse_arguments(BENCH "" "" "SMOKE_ARGS" ${ARGN})
  deltaarray_program(${name} ${BENCH_UNPARSED_ARGUMENTS}
    LIBS benchmark::benchmark benchmark::benchmark_main)
  if(NOT name STREQUAL "bench_kinematics")
    deltaarray_shared_pch(${name})
  endif()
  if(DELTAARRAY_BUILD_TESTS)
    add_test(NAME bench_smoke.${name}
      COMMAND ${name} --benchmark_min_time=0.001 --benchmark_repetitions=1 ${BENCH_SMOKE_ARGS})
    set_tests_properties(bench_smoke.${name} PROPERTIES LABELS bench TIMEOUT 600)
  endif()
endfunction()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS bench_sources)
  get_filename_component(stem ${src} NAME_WE)
  if(stem MATCHES "^bench_simbody")
    if(DELTAARRAY_HAS_SIMBODY)
      # The rotation convergence set (270 rollouts, Iterations(1)) would take minutes: the
      # smoke run keeps one row per gait (scene 0, the default setting). Of the accuracy
      # sweeps it keeps a row per integrator of the rollout and the loosest of the convergence
      # set (the others: 14 s of the smoke run's 19, measured on the project's idle VM), and of
      # the parallel rollouts the two-thread row (each row is about 1.2 s of wall time at -O1).
      deltaarray_bench(${stem} SOURCES ${src} SIMBODY
        SMOKE_ARGS "--benchmark_filter=-BM_SimbodyRotation.*(scene:[1-9]|setting:[1-9])|BM_SimbodyConvergence/(3/[^3]|0/)|BM_SimbodyRollout8x8/(3/(15|20)|0/(20|25|30|40))|BM_SimbodyParallelRollouts/[14]/")
    endif()
  elseif(stem MATCHES "^bench_mujoco")
    if(DELTAARRAY_HAS_MUJOCO)
      # Beside Simbody's numbers on the same scenes when Simbody is found too. The scenes come
      # from the MuJoCo tests' helpers (tests/mujoco/mujoco_support.hpp).
      set(engines MUJOCO)
      if(DELTAARRAY_HAS_SIMBODY)
        list(APPEND engines SIMBODY)
      endif()
      # The smoke run keeps one row of the sweep (the default setting).
      deltaarray_bench(${stem} SOURCES ${src} ${engines}
        SMOKE_ARGS "--benchmark_filter=-BM_MujocoSweep/([^5]|5[^0]|500/[^1]|500/1[0-9])")
      target_include_directories(${stem} PRIVATE ${PROJECT_SOURCE_DIR}/tests/mujoco)
    endif()
  elseif(NOT DELTAARRAY_CORE_ONLY OR NOT stem MATCHES "^bench_tasks")
    deltaarray_bench(${stem} SOURCES ${src})
  endif()
endforeach()
