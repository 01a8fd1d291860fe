file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/test_batched_tick.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_control_loops.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_part_tracker.cpp)
deltaarray_test(test_control SOURCES ${sources})
# Every TU of this executable guards Eigen's heap allocations (see test_no_allocation.cpp).
deltaarray_guard_allocations(test_control)
# The closed loops over many ticks (pose feedback from many starts, its speed budget, the
# anomaly monitor) in a small program of their own, optimised under the sanitizers, and the
# rest of the module's cases at the sanitizer build's -O0 (clang ASan+UBSan, CPU s to compile
# + run: the one program at -O1 108.7 + 4.3; split, 34.7 + 8.8 at -O0 and 29.5 + 3.4 at -O1).
# At -O0 the four loops took 94 % of the one program's 78.8 s run.
deltaarray_test(test_control_loops SOURCES test_control_loops.cpp)
deltaarray_sanitizer_optimize(test_control_loops)
# The part tracker (issue 28: one camera, many parts) needs only the camera and the estimator,
# not the controllers: a small program of its own, its allocations counted (counting_new.hpp).
deltaarray_test(test_part_tracker SOURCES test_part_tracker.cpp)
deltaarray_guard_allocations(test_part_tracker)
# The batched tick against its per-delta definition: some fifty controller types, so most of
# the module's compile time (clang ASan+UBSan: 118 CPU s at -O1, 31 at -O0) and little run
# time (1.9 s at -O0). Its own program: built beside test_control, and at -O0 under sanitizers.
deltaarray_test(test_control_batched SOURCES test_batched_tick.cpp)
deltaarray_guard_allocations(test_control_batched)

# Template misuse must fail at compile time with a message that says what is missing.
deltaarray_compile_fail(compile_fail.field compile_fail/field.cpp
  "fourth parameter must be a VelocityField")
deltaarray_compile_fail(compile_fail.trajectory compile_fail/trajectory.cpp
  "third parameter must be a CyclicTrajectory")
deltaarray_compile_fail(compile_fail.grid compile_fail/grid.cpp
  "no colouring for this many phases")
deltaarray_compile_fail(compile_fail.workspace compile_fail/workspace.cpp
  "fifth parameter must be a Workspace: it needs")
deltaarray_compile_fail(compile_fail.wall_field compile_fail/wall_field.cpp
  "a wall field needs inner")
