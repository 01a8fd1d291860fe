# Tests of the geometry module (planar shapes, convex partition, the benchmark set): one
# executable for behaviour, one for the no-allocation proof of the per-tick queries (it
# replaces the global operator new to count every heap allocation, and guards Eigen's heap in
# every translation unit, so it stays a program of its own).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/test_geometry_nomalloc.cpp)
# The second longest program under the sanitizers (53 s in the test command at d15c6de, where,
# started 17th of 40, it ended the sanitizer set 31 s after the other two): ctest starts it right
# after test_simbody's shards.
deltaarray_test(test_geometry SOURCES ${sources} COST 500)
deltaarray_test(test_geometry_nomalloc SOURCES test_geometry_nomalloc.cpp)
deltaarray_guard_allocations(test_geometry_nomalloc)
# Grid integrations over a few hundred thousand points: optimised in the sanitizer build too.
deltaarray_sanitizer_optimize(test_geometry)
