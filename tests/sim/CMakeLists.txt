deltaarray_test(test_sim SOURCES test_sim_metrics.cpp test_sim_geometry.cpp)
