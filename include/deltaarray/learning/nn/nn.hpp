#pragma once
/// @file
/// The small neural networks of the learning module (namespace deltaarray::nn).

#include "deltaarray/learning/nn/activation.hpp"
#include "deltaarray/learning/nn/adam.hpp"
#include "deltaarray/learning/nn/dense.hpp"
#include "deltaarray/learning/nn/distal_teacher.hpp"
#include "deltaarray/learning/nn/inverse_models.hpp"
#include "deltaarray/learning/nn/io.hpp"
#include "deltaarray/learning/nn/layer.hpp"
#include "deltaarray/learning/nn/loss.hpp"
#include "deltaarray/learning/nn/point_inverse.hpp"
#include "deltaarray/learning/nn/reshape.hpp"
#include "deltaarray/learning/nn/sequential.hpp"
#include "deltaarray/learning/nn/sgd.hpp"
#include "deltaarray/learning/nn/standardizer.hpp"
#include "deltaarray/learning/nn/train.hpp"
#include "deltaarray/learning/nn/transpose_conv.hpp"
