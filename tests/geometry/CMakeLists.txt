# Tests of the geometry module (planar shapes, convex partition, the benchmark set): one
# executable for behaviour, one for the no-allocation proof of the per-tick queries (it
# replaces the global operator new to count every heap allocation, and guards Eigen's heap in
# every translation unit, so it stays a program of its own).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/test_geometry_nomalloc.cpp)
deltaarray_test(test_geometry SOURCES ${sources})
deltaarray_test(test_geometry_nomalloc SOURCES test_geometry_nomalloc.cpp)
deltaarray_guard_allocations(test_geometry_nomalloc)
# Grid integrations over a few hundred thousand points: optimised in the sanitizer build too.
deltaarray_sanitizer_optimize(test_geometry)
