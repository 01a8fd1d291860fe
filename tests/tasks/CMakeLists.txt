file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
deltaarray_test(test_tasks SOURCES ${sources})
# Whole rollouts on the kinematic test engine (tests/common/kinematic_engine.hpp): at -O0 under
# the sanitizers the program ran 76 s (the test command, 2026-12-25).
deltaarray_sanitizer_optimize(test_tasks)
