#pragma once
/// @file
/// The benchmark set of planar parts: the ten shapes the newer delta-array work moves to SE(2)
/// poses (block, cross, diamond, hexagon, star, triangle, parallelogram, semicircle,
/// trapezium, disc), each sized to the area of the 9-cell plate of today's tasks, 10 mm
/// thick, 0.1 kg. Their outlines on the array: docs/figures/shapes/benchmark_shapes.svg.
///
/// Sizes (each outline scaled to kBenchmarkShapeArea) and symmetry orders:
/// - block: square, side 104.69 mm (today's plate); 4.
/// - cross: plus sign, span 140.46 mm, arms 46.82 mm wide (a third of the span); 4.
/// - diamond: rhombus of 60 and 120 degree corners, side 112.50 mm, diagonals 194.86 mm
///   (along x) and 112.50 mm; 2.
/// - hexagon: regular, circumradius 64.95 mm (112.50 mm across flats), corners on +-x; 6.
/// - star: a regular pentagram's outline, tips at 98.81 mm, inner corners at 37.74 mm
///   (cos 72 deg / cos 36 deg of the tips'), a tip on +y; 5.
/// - triangle: equilateral, side 159.10 mm, a corner on +y; 3.
/// - parallelogram: base 148.06 mm along x, height 74.03 mm, the top edge 74.03 mm further
///   along +x (45 degree sides); 2.
/// - semicircle: radius 83.60 mm, the arc in 32 equal chords (sagitta 0.10 mm), the flat side
///   along x; 1.
/// - trapezium: isosceles, bases 156.07 mm (bottom) and 78.03 mm (top), height 93.64 mm; 1.
/// - disc: an exact circle, radius 59.07 mm; continuous (PlanarShape::kContinuousSymmetry).
///
/// Each outline is built from its proportions and scaled to the area exactly; the millimetres
/// above are those sizes rounded (tests/geometry checks them). Body frames are at the
/// centroids (PlanarShape): the semicircle's and the trapezium's lie off the middle of their
/// bounding boxes, towards the flat side and the long base.

#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/polygon.hpp"
#include "deltaarray/geometry/shape.hpp"

namespace deltaarray {

/// Area of every benchmark outline, m^2: nine cells of the paper's array (8 x 8 hexagonal,
/// 37.5 mm spacing; a cell is the regular hexagon of inradius spacing / 2, area
/// sqrt(3) / 2 spacing^2), the footprint of the 9-cell plate today's tasks carry.
inline constexpr double kBenchmarkShapeArea = 9.0 * 0.86602540378443864676 * 0.0375 * 0.0375;
/// Thickness of every benchmark part, m.
inline constexpr double kBenchmarkShapeThickness = 0.01;
/// Mass of every benchmark part, kg.
inline constexpr double kBenchmarkShapeMass = 0.1;

/// The benchmark shapes' names, in the order of the list above.
inline const std::array<const char*, 10>& benchmarkShapeNames() {
  static const std::array<const char*, 10> kNames = {
      "block",    "cross",         "diamond",    "hexagon",   "star",
      "triangle", "parallelogram", "semicircle", "trapezium", "disc"};
  return kNames;
}

namespace detail {

/// The regular outline of @p count vertices at radius @p radius, vertex k at angle
/// @p startAngle + 2 pi k / count (rad), counter-clockwise.
inline Polygon2 regularOutline(int count, double radius, double startAngle) {
  Polygon2 v(2, count);
  for (int k = 0; k < count; ++k) {
    const double a = startAngle + kTwoPi * k / count;
    v.col(k) = radius * Vec2(std::cos(a), std::sin(a));
  }
  return v;
}

/// The outline of benchmark shape @p name (not the disc) in its proportions, at any size.
inline Polygon2 benchmarkOutlineProportions(const std::string& name) {
  Polygon2 v;
  if (name == "block") {
    v.resize(2, 4);
    v << -1, 1, 1, -1,  //
        -1, -1, 1, 1;
  } else if (name == "cross") {  // span 3, arms 1 wide
    v.resize(2, 12);
    v << 1.5, 1.5, 0.5, 0.5, -0.5, -0.5, -1.5, -1.5, -0.5, -0.5, 0.5, 0.5,  //
        -0.5, 0.5, 0.5, 1.5, 1.5, 0.5, 0.5, -0.5, -0.5, -1.5, -1.5, -0.5;
  } else if (name == "diamond") {  // side 1: diagonals sqrt(3) and 1
    const double half = 0.5 * std::sqrt(3.0);
    v.resize(2, 4);
    v << half, 0, -half, 0,  //
        0, 0.5, 0, -0.5;
  } else if (name == "hexagon") {
    v = regularOutline(6, 1.0, 0.0);
  } else if (name == "star") {  // tips at radius 1, inner corners at cos 72 / cos 36
    const double inner = std::cos(0.4 * kPi) / std::cos(0.2 * kPi);
    v.resize(2, 10);
    for (int k = 0; k < 10; ++k) {
      const double a = 0.5 * kPi + 0.2 * kPi * k;
      v.col(k) = (k % 2 == 0 ? 1.0 : inner) * Vec2(std::cos(a), std::sin(a));
    }
  } else if (name == "triangle") {
    v = regularOutline(3, 1.0, 0.5 * kPi);
  } else if (name == "parallelogram") {  // base 2, height 1, top shifted by 1
    v.resize(2, 4);
    v << 0, 2, 3, 1,  //
        0, 0, 1, 1;
  } else if (name == "semicircle") {  // radius 1, the arc in 32 chords
    constexpr int kChords = 32;
    v.resize(2, kChords + 1);
    for (int k = 0; k <= kChords; ++k) {
      const double a = kPi * k / kChords;
      v.col(k) = Vec2(std::cos(a), std::sin(a));
    }
  } else if (name == "trapezium") {  // bases 1 and 0.5, height 0.6
    v.resize(2, 4);
    v << -0.5, 0.5, 0.25, -0.25,  //
        0, 0, 0.6, 0.6;
  }
  return v;
}

/// The symmetry order of benchmark shape @p name (not the disc).
inline int benchmarkSymmetryOrder(const std::string& name) {
  if (name == "block" || name == "cross") return 4;
  if (name == "diamond" || name == "parallelogram") return 2;
  if (name == "hexagon") return 6;
  if (name == "star") return 5;
  if (name == "triangle") return 3;
  return 1;  // semicircle, trapezium: a mirror line only
}

}  // namespace detail

/// Benchmark shape @p name (benchmarkShapeNames(); the list in this file's comment): area
/// kBenchmarkShapeArea, thickness kBenchmarkShapeThickness, mass kBenchmarkShapeMass, its
/// symmetry order declared (and so checked by PlanarShape::polygon). The disc is an exact
/// circle (PlanarShape::circle), the others polygons.
/// @throws invalid_argument naming benchmarkShape and listing the names for an unknown name.
inline PlanarShape benchmarkShape(const std::string& name) {
  bool known = false;
  for (const char* n : benchmarkShapeNames())
    known = known || name == n;
  if (!known) {
    std::ostringstream names;
    const char* separator = "";
    for (const char* n : benchmarkShapeNames()) {
      names << separator << n;
      separator = ", ";
    }
    DELTAARRAY_CHECK(false,
                     "benchmarkShape: expected one of " << names.str() << ", got '" << name << "'");
  }
  if (name == "disc")
    return PlanarShape::circle(std::sqrt(kBenchmarkShapeArea / kPi), kBenchmarkShapeThickness,
                               kBenchmarkShapeMass);
  const Polygon2 proportions = detail::benchmarkOutlineProportions(name);
  const double scale = std::sqrt(kBenchmarkShapeArea / (0.5 * twiceSignedArea(proportions)));
  return PlanarShape::polygon(scale * proportions, kBenchmarkShapeThickness, kBenchmarkShapeMass,
                              detail::benchmarkSymmetryOrder(name));
}

}  // namespace deltaarray
