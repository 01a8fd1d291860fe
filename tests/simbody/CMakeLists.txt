# Physical validation of the Simbody adapter. One executable; its cases are registered with
# ctest one by one. Total runtime in Release: see docs/physics.md (well under a minute).
if(NOT DELTAARRAY_UNIT_TESTS)
  return()  # unit tests only
endif()
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# The longest program (74 s under the sanitizers in the test command at 78bea0a, whose
# sanitizer set then ended 20 s after the other two): two shards, which ctest starts first.
deltaarray_test(test_simbody SOURCES ${sources} SIMBODY SHARDS 2 COST 1000)
# test_simbody_nomalloc.cpp proves our part of a force evaluation allocates nothing: every TU
# guards Eigen's heap (as test_control's), and its counting operator new is program-wide
# (tests/common/counting_new.hpp, included once).
deltaarray_guard_allocations(test_simbody)
deltaarray_sanitizer_optimize(test_simbody)  # whole rollouts
# part_contact_malloc.cpp counts every malloc, libccd's (C) included, by replacing glibc's:
# its own program (the replacement is program-wide), on Linux and unsanitized only (the
# sanitizers replace malloc themselves).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT DELTAARRAY_SANITIZE)
  deltaarray_test(test_simbody_part_contact_malloc
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/part_contact_malloc.cpp SIMBODY)
endif()
