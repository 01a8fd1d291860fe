#pragma once
/// @file
/// Umbrella header of the field module.

#include "deltaarray/field/compose.hpp"
#include "deltaarray/field/field_traits.hpp"
#include "deltaarray/field/fields.hpp"
#include "deltaarray/field/probe.hpp"
#include "deltaarray/field/schedule.hpp"
#include "deltaarray/field/squeeze.hpp"
#include "deltaarray/field/twist.hpp"
#include "deltaarray/field/wall_table.hpp"
#include "deltaarray/field/walls.hpp"
