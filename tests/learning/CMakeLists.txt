# Tests of the learning module (REPS, Gaussian policy, neural networks). Two executables
# keep compile time low; the network tests guard Eigen's heap allocations in every TU
# (deltaarray_guard_allocations) so a test can forbid them, also in Release.
deltaarray_test(test_learning_reps SOURCES test_gaussian_policy.cpp test_reps.cpp)
deltaarray_test(test_learning_nn
  SOURCES test_nn_layers.cpp test_nn_training.cpp test_nn_io.cpp)
deltaarray_guard_allocations(test_learning_nn)
deltaarray_sanitizer_optimize(test_learning_reps)
deltaarray_sanitizer_optimize(test_learning_nn)
