#pragma once
/// @file
/// Umbrella header of the learning module: episodic REPS over a Gaussian search
/// distribution, and small neural networks (dense, transposed convolution, Adam, ...) with
/// the paper's two inverse models. Independent of grids and physics; Eigen only.

#include "deltaarray/learning/gaussian_policy.hpp"
#include "deltaarray/learning/knn.hpp"
#include "deltaarray/learning/nn/nn.hpp"
#include "deltaarray/learning/reps.hpp"
#include "deltaarray/learning/reps_dual.hpp"
