#pragma once
/// @file
/// Umbrella header of the core module: types, errors and checks, seeded random numbers,
/// planar poses, twists and pose paths, the physical ranges of positions, times and speeds.

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/core/fixed_list.hpp"
#include "deltaarray/core/interrupt.hpp"
#include "deltaarray/core/parallel.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/pose_path.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/stopwatch.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/core/version.hpp"
#include "deltaarray/core/workspace_traits.hpp"
