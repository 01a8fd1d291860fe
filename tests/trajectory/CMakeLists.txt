file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
deltaarray_test(test_trajectory SOURCES ${sources})
deltaarray_sanitizer_optimize(test_trajectory)
