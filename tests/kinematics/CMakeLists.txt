# Kinematics tests: one executable for behaviour, one for the no-allocation proof (it replaces
# the global operator new to count every heap allocation, so it must stay its own program).
# Registered with the prefix "kinematics." so that `ctest -R kinematics` selects them all.
foreach(name test_kinematics test_kinematics_nomalloc)
  deltaarray_program(${name} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp
    LIBS GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
  deltaarray_register_gtest(${name} PREFIX "kinematics.")
endforeach()
deltaarray_guard_allocations(test_kinematics_nomalloc)

# A type that is not a DeltaRobot must fail at compile time with a message naming what is
# missing.
add_executable(compile_fail_kinematics EXCLUDE_FROM_ALL compile_fail/not_a_robot.cpp)
target_link_libraries(compile_fail_kinematics PRIVATE deltaarray::deltaarray)
add_test(NAME kinematics.compile_fail.not_a_robot
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target compile_fail_kinematics)
set_tests_properties(kinematics.compile_fail.not_a_robot PROPERTIES
  PASS_REGULAR_EXPRESSION "this type is not a DeltaRobot: it needs `Reach inverse"
  LABELS compile_fail RESOURCE_LOCK deltaarray_build_tree)
