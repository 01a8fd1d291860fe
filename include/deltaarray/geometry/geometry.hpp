#pragma once
/// @file
/// Umbrella header of the geometry module: planar parts as outlines extruded to a thickness
/// (PlanarShape: simple polygons, convex or not, and exact circles), their exact mass
/// properties, outline queries (inside, signed distance, closest point), symmetry, convex
/// pieces for engines that need them, sphere (fingertip) contact with the extruded solid, and
/// the ten-shape benchmark set, and the squeeze and universal-field predictions of sensorless
/// orienting (squeeze.hpp). Depends on core only.

#include "deltaarray/geometry/benchmark_shapes.hpp"
#include "deltaarray/geometry/convex_partition.hpp"
#include "deltaarray/geometry/polygon.hpp"
#include "deltaarray/geometry/shape.hpp"
#include "deltaarray/geometry/shape_gap.hpp"
#include "deltaarray/geometry/sphere_contact.hpp"
#include "deltaarray/geometry/squeeze.hpp"
