# Tests of the learning module (REPS, Gaussian policy, neural networks). Two executables
# keep compile time low; the network tests guard Eigen's heap allocations in every TU
# (deltaarray_guard_allocations) so a test can forbid them, also in Release.
deltaarray_test(test_learning_reps SOURCES test_gaussian_policy.cpp test_reps.cpp test_knn.cpp)
deltaarray_test(test_learning_nn
  SOURCES test_nn_layers.cpp test_nn_training.cpp test_nn_io.cpp)
deltaarray_guard_allocations(test_learning_nn)
# The network tests run long loops (at -O0 under the sanitizers 99 s against 8.5); the REPS
# program stays at the build's -O0: clang ASan+UBSan compiles it in 12.9 CPU s and runs it in
# 7.5 against 26.0 and 1.9 at -O1.
deltaarray_sanitizer_optimize(test_learning_nn)

# The two modes give the same results, bit for bit (core/compiled_lib.hpp): one program built
# header-only and against deltaarray::compiled, their outputs compared. Where the build has the
# compiled mode (DELTAARRAY_COMPILED_LIB), unsanitized (the test command's g++ build; its
# sanitizer build is in the compiled mode too, and would only compare the same two programs
# again, instrumented, for 21 more CPU s of compiling).
if(TARGET deltaarray::compiled AND NOT DELTAARRAY_SANITIZE)
  deltaarray_program(learning_modes_compiled SOURCES modes_results.cpp)
  deltaarray_program(learning_modes_header_only SOURCES modes_results.cpp HEADER_ONLY)
  add_test(NAME learning.modes_agree COMMAND ${CMAKE_COMMAND}
    -DFIRST=$<TARGET_FILE:learning_modes_header_only>
    -DSECOND=$<TARGET_FILE:learning_modes_compiled>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)
  set_tests_properties(learning.modes_agree PROPERTIES LABELS unit)
endif()
