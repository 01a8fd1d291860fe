file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile_inputs.cpp)
deltaarray_test(test_core SOURCES ${sources})
deltaarray_sanitizer_optimize(test_core)
# Hostile finite inputs across the modules (issue 25, D3): its own program, so that test_core
# stays a test of the core headers alone.
deltaarray_test(test_hostile SOURCES test_hostile_inputs.cpp)
