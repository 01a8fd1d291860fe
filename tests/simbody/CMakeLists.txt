# Physical validation of the Simbody adapter. One executable; its cases are registered with
# ctest one by one. Total runtime in Release: see docs/physics.md (well under a minute).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
deltaarray_test(test_simbody SOURCES ${sources} SIMBODY)
