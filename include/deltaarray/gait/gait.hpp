#pragma once
/// @file
/// Umbrella header of the gait module.

#include "deltaarray/gait/phase_partition.hpp"
#include "deltaarray/gait/phase_partition_traits.hpp"
