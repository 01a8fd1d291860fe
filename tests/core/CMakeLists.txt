file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile_inputs.cpp)
deltaarray_test(test_core SOURCES ${sources})
deltaarray_sanitizer_optimize(test_core)
# Hostile finite inputs across the modules (issue 25, D3): its own program, which builds beside
# test_core; in test_core's unity build it saved no compile time (44 CPU s against 18 + 25,
# g++ Release, measured on the project's 2-core VM).
deltaarray_test(test_hostile SOURCES test_hostile_inputs.cpp)
