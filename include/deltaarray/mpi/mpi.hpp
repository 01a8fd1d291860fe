#pragma once
/// @file
/// deltaarray::mpi (target deltaarray::mpi, built when MPI is found): rollouts, datasets and
/// evaluations spread over the ranks of an MPI job, bit-identical to a single process.
/// The only module that includes <mpi.h>; the core never pulls it in.

#include "deltaarray/mpi/distribute.hpp"
#include "deltaarray/mpi/environment.hpp"
#include "deltaarray/mpi/rollouts.hpp"
#include "deltaarray/mpi/serialize.hpp"
