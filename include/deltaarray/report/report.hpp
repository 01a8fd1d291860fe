#pragma once
/// @file
/// Umbrella header of the report module: translation results as summary entries and figures
/// (not part of deltaarray.hpp, like io/).

#include "deltaarray/report/paper.hpp"
#include "deltaarray/report/pose_report.hpp"
#include "deltaarray/report/task_replay.hpp"
#include "deltaarray/report/translation_report.hpp"
#include "deltaarray/report/wall_report.hpp"
