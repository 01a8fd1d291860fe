file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/test_batched_tick.cpp)
deltaarray_test(test_control SOURCES ${sources})
# Every TU of this executable guards Eigen's heap allocations (see test_no_allocation.cpp).
deltaarray_guard_allocations(test_control)
# Estimators, feedback laws and anomaly scores over many ticks: optimised under sanitizers.
deltaarray_sanitizer_optimize(test_control)
# The batched tick against its per-delta definition: some fifty controller types, so most of
# the module's compile time (clang ASan+UBSan: 118 CPU s at -O1, 31 at -O0) and little run
# time (1.9 s at -O0). Its own program: built beside test_control, and at -O0 under sanitizers.
deltaarray_test(test_control_batched SOURCES test_batched_tick.cpp)
deltaarray_guard_allocations(test_control_batched)

# Template misuse must fail at compile time with a message that says what is missing.
foreach(case field trajectory grid workspace wall_field)
  add_executable(compile_fail_${case} EXCLUDE_FROM_ALL compile_fail/${case}.cpp)
  target_link_libraries(compile_fail_${case} PRIVATE deltaarray::deltaarray)
  add_test(NAME compile_fail.${case}
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_fail_${case})
endforeach()
set_tests_properties(compile_fail.field compile_fail.trajectory compile_fail.grid
  compile_fail.workspace compile_fail.wall_field PROPERTIES
  RESOURCE_LOCK deltaarray_build_tree LABELS compile_fail)
set_tests_properties(compile_fail.field PROPERTIES
  PASS_REGULAR_EXPRESSION "fourth parameter must be a VelocityField")
set_tests_properties(compile_fail.trajectory PROPERTIES
  PASS_REGULAR_EXPRESSION "third parameter must be a CyclicTrajectory")
set_tests_properties(compile_fail.grid PROPERTIES
  PASS_REGULAR_EXPRESSION "no colouring for this many phases")
set_tests_properties(compile_fail.workspace PROPERTIES
  PASS_REGULAR_EXPRESSION "fifth parameter must be a Workspace: it needs")
set_tests_properties(compile_fail.wall_field PROPERTIES
  PASS_REGULAR_EXPRESSION "a wall field needs inner")
