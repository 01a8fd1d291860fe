# Physical validation of the Simbody adapter. One executable; its cases are registered with
# ctest one by one. Total runtime in Release: see docs/physics.md (well under a minute).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(FILTER sources EXCLUDE REGEX "test_simbody_nomalloc\\.cpp$")
deltaarray_test(test_simbody SOURCES ${sources} SIMBODY)

# The no-allocation proof replaces the global operator new (tests/common/counting_new.hpp), so
# it is its own program, with Eigen's allocation guard on in every TU.
deltaarray_test(test_simbody_nomalloc
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_simbody_nomalloc.cpp SIMBODY)
deltaarray_guard_allocations(test_simbody_nomalloc)
