// deltaarray::compiled: the control module's non-template code (the pose estimator),
// compiled once (core/compiled_lib.hpp). Each header's definitions section is compiled by
// exactly one source of the library.
#ifndef DELTAARRAY_COMPILING_LIB
#error "src/ is the compiled mode's library: build it with DELTAARRAY_COMPILING_LIB defined"
#endif

#include "deltaarray/control/pose_estimator.hpp"
