#pragma once
/// @file
/// Umbrella header of the control module.

#include "deltaarray/control/anomaly_score.hpp"
#include "deltaarray/control/array_controller.hpp"
#include "deltaarray/control/camera_loop.hpp"
#include "deltaarray/control/feedback.hpp"
#include "deltaarray/control/footprint_activation.hpp"
#include "deltaarray/control/lift_over.hpp"
#include "deltaarray/control/path_tracker.hpp"
#include "deltaarray/control/pose_estimator.hpp"
#include "deltaarray/control/pose_feedback.hpp"
#include "deltaarray/control/workspace.hpp"
