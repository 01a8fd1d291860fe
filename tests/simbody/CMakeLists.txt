# Physical validation of the Simbody adapter. One executable; its cases are registered with
# ctest one by one. Total runtime in Release: see docs/physics.md (well under a minute).
deltaarray_test(test_simbody SOURCES test_simbody_physics.cpp test_simbody_input.cpp
                test_simbody_mesh.cpp SIMBODY)
deltaarray_test(test_simbody_airborne SOURCES test_simbody_airborne.cpp SIMBODY)
