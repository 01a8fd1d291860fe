#pragma once
/// @file
/// Workspace models: where a delta's fingertip may go, used by ArrayController to saturate
/// strokes and clamp setpoints.

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/core/workspace_traits.hpp"
#include "deltaarray/grid/grid_traits.hpp"

namespace deltaarray {

/// The paper's workspace (Sec. III): the prism above the delta's cell polygon, between
/// zMin and zMax relative to the rest height. Offsets are from the delta's rest point.
///
/// Workspace API (any type with these members can replace it, e.g. a robot's real reachable
/// set from the kinematics module):
/// @code
/// double maxStroke(int index, const Vec2& u) const;  // largest s >= 0 with s u reachable, m
/// bool clamp(int index, Vec3& p) const;              // moves p into the workspace;
///                                                    // true when p changed
/// double minReach(int index) const;                  // optional: reach in every
///                                                    // direction, m (a fast path)
/// @endcode
template <typename Grid>
class CellPrismWorkspace {
 public:
  static constexpr std::size_t kFaces = static_cast<std::size_t>(Grid::kCellVertices);

  /// @param grid the array's topology (its cells give the horizontal extent).
  /// @param zMin, zMax vertical range relative to the rest height, m (zMin < zMax; the rest
  ///        point z = 0 must lie inside: zMin <= 0 <= zMax).
  /// @param margin horizontal clearance from the cell edges, m (e.g. the fingertip radius),
  ///        0 <= margin < cell inradius.
  /// @throws invalid_argument for ranges that violate the above or non-finite values.
  CellPrismWorkspace(const Grid& grid, double zMin, double zMax, double margin = 0.0)
      : zMin_(zMin), zMax_(zMax) {
    assertGridTopology<Grid>();
    checkFinite(zMin, "CellPrismWorkspace", "zMin (m)");
    checkFinite(zMax, "CellPrismWorkspace", "zMax (m)");
    DELTAARRAY_CHECK(zMin <= 0.0 && zMax >= 0.0 && zMin < zMax,
                     "CellPrismWorkspace: expected zMin <= 0 <= zMax and zMin < zMax, got zMin "
                         << zMin << ", zMax " << zMax);
    DELTAARRAY_CHECK(std::isfinite(margin) && margin >= 0.0 && margin < grid.cellInradius(),
                     "CellPrismWorkspace: margin must be in [0, " << grid.cellInradius()
                                                                  << ") m, got " << margin);
    reach_ = grid.cellInradius() - margin;
    // A centrally symmetric cell (normal k + F/2 = -normal k, as for hexagons and squares)
    // needs only half its normals: max_k n_k . v = max_{k < F/2} |n_k . v|.
    const auto& n = grid.cellFaceNormals();
    symmetric_ = kFaces % 2 == 0;
    for (std::size_t k = 0; symmetric_ && k < kFaces / 2; ++k)
      symmetric_ = (n[k] + n[k + kFaces / 2]).norm() < 1e-12;
    used_ = symmetric_ ? kFaces / 2 : kFaces;
    for (std::size_t k = 0; k < kFaces; ++k)
      normals_[k] = n[k];
  }

  double zMin() const { return zMin_; }
  double zMax() const { return zMax_; }
  /// Distance from the centre to each (shrunk) cell edge, m.
  double inradius() const { return reach_; }

  /// Reach in every direction (the inradius): strokes up to it need no maxStroke() call.
  double minReach(int /*index*/) const { return reach_; }

  /// Largest horizontal excursion along unit @p u that stays in the cell, m.
  double maxStroke(int /*index*/, const Vec2& u) const { return reach_ / support(u); }

  /// Scales the horizontal part of @p p radially back into the cell (keeps its direction)
  /// and clips z to [zMin, zMax]. Returns true when anything moved.
  bool clamp(int /*index*/, Vec3& p) const {
    bool moved = false;
    const Vec2 xy = p.head<2>();
    const double m = support(xy);
    // A relative tolerance: a stroke saturated at maxStroke lands on the edge up to rounding.
    if (m > reach_ * (1.0 + 1e-12)) {
      p.head<2>() *= reach_ / m;
      moved = true;
    }
    if (p.z() < zMin_) {
      p.z() = zMin_;
      moved = true;
    } else if (p.z() > zMax_) {
      p.z() = zMax_;
      moved = true;
    }
    return moved;
  }

 private:
  // max_k n_k . v: the polygon's gauge times the inradius.
  double support(const Vec2& v) const {
    double m = 0.0;
    if (symmetric_) {
      for (std::size_t k = 0; k < used_; ++k)
        m = std::max(m, std::abs(normals_[k].x() * v.x() + normals_[k].y() * v.y()));
    } else {
      for (std::size_t k = 0; k < used_; ++k)
        m = std::max(m, normals_[k].x() * v.x() + normals_[k].y() * v.y());
    }
    return m;
  }

  std::array<Vec2, kFaces> normals_;
  std::size_t used_ = kFaces;
  bool symmetric_ = false;
  double reach_ = 0.0;
  double zMin_, zMax_;
};

}  // namespace deltaarray
