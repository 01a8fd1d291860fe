// deltaarray::compiled: the learning module's non-template code, compiled once
// (core/compiled_lib.hpp). Each header's definitions section is compiled by exactly one source
// of the library: this one holds learning/ (whose headers include no other compiled module).
#ifndef DELTAARRAY_COMPILING_LIB
#error "src/ is the compiled mode's library: build it with DELTAARRAY_COMPILING_LIB defined"
#endif

#include "deltaarray/learning/learning.hpp"

namespace deltaarray {
template class RepsType<NewtonDual>;
template RepsWeighting repsWeighting<NewtonDual>(const Eigen::VectorXd&, double, const NewtonDual&);
}  // namespace deltaarray
