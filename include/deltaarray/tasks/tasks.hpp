#pragma once
/// @file
/// Umbrella header of the tasks module (engine-agnostic parts).

#include "deltaarray/tasks/evaluation.hpp"
#include "deltaarray/tasks/fault_conditions.hpp"
#include "deltaarray/tasks/gait_episode.hpp"
#include "deltaarray/tasks/metric_table.hpp"
#include "deltaarray/tasks/multi_part_plan.hpp"
#include "deltaarray/tasks/pose_task.hpp"
#include "deltaarray/tasks/statistics.hpp"
#include "deltaarray/tasks/translation_task.hpp"
#include "deltaarray/tasks/wall_contacts.hpp"
#include "deltaarray/tasks/wall_design.hpp"
#include "deltaarray/tasks/wall_sampling.hpp"
