file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
deltaarray_test(test_trajectory SOURCES ${sources})
# At -O0 under the sanitizers, as the build's default (not deltaarray_sanitizer_optimize):
# clang ASan+UBSan compiles it in 8.1 CPU s and runs it in 3.9 against 15.6 and 1.9 at -O1.
