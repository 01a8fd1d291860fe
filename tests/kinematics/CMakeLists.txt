# Kinematics tests: one executable for behaviour, one for the no-allocation proof (it replaces
# the global operator new to count every heap allocation, so it must stay its own program).
# Registered with the prefix "kinematics." so that `ctest -R kinematics` selects them all.
if(DELTAARRAY_UNIT_TESTS)
  foreach(name test_kinematics test_kinematics_nomalloc)
    deltaarray_program(${name} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp
      LIBS GTest::gtest GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
    deltaarray_register_gtest(${name} PREFIX "kinematics.")
  endforeach()
  deltaarray_guard_allocations(test_kinematics_nomalloc)
endif()

# A type that is not a DeltaRobot must fail at compile time with a message naming what is
# missing.
deltaarray_compile_fail(kinematics.compile_fail.not_a_robot compile_fail/not_a_robot.cpp
  "this type is not a DeltaRobot: it needs `Reach inverse")
