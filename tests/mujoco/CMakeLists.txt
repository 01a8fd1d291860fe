# The MuJoCo engine (deltaarray::mujoco): its contract and its physics, the latter also
# against the Simbody engine on the same scenes when Simbody is found. One executable.
if(NOT DELTAARRAY_UNIT_TESTS)
  return()  # unit tests only
endif()
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(DELTAARRAY_HAS_SIMBODY)
  deltaarray_test(test_mujoco SOURCES ${sources} MUJOCO SIMBODY)  # DELTAARRAY_HAVE_SIMBODY
else()
  deltaarray_test(test_mujoco SOURCES ${sources} MUJOCO)
endif()
deltaarray_sanitizer_optimize(test_mujoco)  # whole rollouts
# test_mujoco_nomalloc.cpp proves the hot path allocates nothing: every TU guards Eigen's heap
# (as test_simbody's), and its counting operator new is program-wide.
deltaarray_guard_allocations(test_mujoco)
