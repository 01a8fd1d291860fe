# The engine registry (deltaarray::engines, deltaarray/engines/engines.hpp): one program that
# links every engine found, and, when Simbody is, one that links Simbody alone, as a program
# built without MuJoCo is (asking it for MuJoCo must say so).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
deltaarray_test(test_engines SOURCES ${sources} ENGINES)
if(DELTAARRAY_HAS_SIMBODY)
  deltaarray_test(test_engines_simbody_only SOURCES simbody_only.cpp SIMBODY)
endif()
