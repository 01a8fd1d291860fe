#pragma once
/// @file
/// Manufacturing defects as per-delta base offsets (paper Sec. VI).

#include <cstdint>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// The paper's z-defect model: each delta's base is offset vertically by a constant drawn
/// uniformly from (-halfRange, halfRange); the paper uses halfRange = d2 / 4.
/// @param size number of deltas (>= 0).
/// @param halfRange m, >= 0.
/// @param seed the draw's seed; equal seeds give equal offsets.
/// @return size x 3 offsets (x and y zero), for ArrayController::setBaseOffsets.
/// @throws invalid_argument for a negative size or a negative or non-finite range.
inline PointMatrix uniformZDefects(int size, double halfRange, std::uint64_t seed) {
  DELTAARRAY_CHECK(size >= 0, "uniformZDefects: size must be >= 0, got " << size);
  checkNonNegative(halfRange, "uniformZDefects", "halfRange (m)");
  Rng rng(seed);
  PointMatrix out = PointMatrix::Zero(size, 3);
  for (int i = 0; i < size; ++i)
    out(i, 2) = rng.uniform(-halfRange, halfRange);
  return out;
}

}  // namespace deltaarray
