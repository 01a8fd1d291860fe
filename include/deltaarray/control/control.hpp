#pragma once
/// @file
/// Umbrella header of the control module: the controller and what closes its loop. The
/// per-delta anomaly score (fault diagnosis from the object's response,
/// `deltaarray/control/anomaly_score.hpp`) is included on its own: it costs as much to
/// compile as the rest of the module, and a controller does not need it.

#include "deltaarray/control/array_controller.hpp"
#include "deltaarray/control/camera_loop.hpp"
#include "deltaarray/control/feedback.hpp"
#include "deltaarray/control/footprint_activation.hpp"
#include "deltaarray/control/lift_over.hpp"
#include "deltaarray/control/part_fields.hpp"
#include "deltaarray/control/part_tracker.hpp"
#include "deltaarray/control/path_tracker.hpp"
#include "deltaarray/control/pose_estimator.hpp"
#include "deltaarray/control/pose_feedback.hpp"
#include "deltaarray/control/workspace.hpp"
