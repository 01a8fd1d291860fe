#pragma once
/// @file
/// Umbrella header of the control module.

#include "deltaarray/control/array_controller.hpp"
#include "deltaarray/control/feedback.hpp"
#include "deltaarray/control/footprint_activation.hpp"
#include "deltaarray/control/workspace.hpp"
