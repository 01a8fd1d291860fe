#pragma once
/// @file
/// Workspace models: where a delta's fingertip may go, used by ArrayController to saturate
/// strokes and clamp setpoints.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "deltaarray/core/detail/simd.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/core/workspace_traits.hpp"
#include "deltaarray/grid/grid_traits.hpp"

namespace deltaarray {

/// The paper's workspace (Sec. III): the prism above the delta's cell polygon, between
/// zMin and zMax relative to the rest height. Offsets are from the delta's rest point.
///
/// A model of the Workspace interface (deltaarray/core/workspace_traits.hpp); any other model
/// can replace it, e.g. a robot's real reachable set from the kinematics module.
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
    if (m > reach_ * (1.0 + kEdgeTolerance)) {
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

  /// Batched clamp() of deltas first .. first + n - 1 (the optional Workspace API,
  /// deltaarray/core/workspace_traits.hpp): the same result as clamp() row by row, @p moved(k)
  /// its return value for row k; returns how many moved. One vectorised pass finds whether any
  /// row is outside (the support function's maximum over the block and z's range); only then
  /// are rows clamped one by one. Allocation-free.
  /// @throws invalid_argument for @p moved and @p p of different sizes or a negative @p first.
  int clamp(int first, Eigen::Ref<Eigen::ArrayX3d> p, Eigen::Ref<FlagArray> moved) const {
    DELTAARRAY_CHECK(moved.rows() == p.rows() && first >= 0,
                     "CellPrismWorkspace::clamp: expected moved with as many rows as p ("
                         << p.rows() << ") and first >= 0, got " << moved.rows() << " rows, first "
                         << first);
    if (p.rows() == 0) return 0;
    // One pass in SIMD packets flags rows outside the inscribed disk |p_xy| <= R (inside it
    // the support function max_k n_k . p_xy is at most R, to rounding far inside the edge
    // tolerance) or outside [zMin, zMax]; a NaN flags too (and takes the row-by-row path,
    // which treats it as clamp() does). Only past the disk do the faces decide, as in clamp().
    namespace simd = detail::simd;
    const int n = static_cast<int>(p.rows());
    const double* x = p.col(0).data();
    const double* y = p.col(1).data();
    const double* z = p.col(2).data();
    const double r2 = reach_ * reach_;
    auto outsideZ = [&](auto lane, int k) {
      using T = decltype(lane);
      const T pz = simd::load<T>(z + k);
      return simd::por(simd::pcmp_lt_or_nan(pz, simd::set1<T>(zMin_)),
                       simd::pcmp_lt_or_nan(simd::set1<T>(zMax_), pz));
    };
    bool inside = !simd::anyLane(n, [&](auto lane, int k) {
      using T = decltype(lane);
      const T px = simd::load<T>(x + k), py = simd::load<T>(y + k);
      return simd::por(outsideZ(lane, k),
                       simd::pcmp_lt_or_nan(simd::set1<T>(r2),
                                            simd::padd(simd::pmul(px, px), simd::pmul(py, py))));
    });
    if (!inside && !simd::anyLane(n, outsideZ)) {
      // z inside everywhere, p_xy beyond the disk somewhere: the faces decide.
      const double limit = reach_ * (1.0 + kEdgeTolerance);
      inside = true;
      for (std::size_t f = 0; inside && f < used_; ++f) {
        const double nx = normals_[f].x(), ny = normals_[f].y();
        inside = !simd::anyLane(n, [&](auto lane, int k) {
          using T = decltype(lane);
          const T dot = simd::padd(simd::pmul(simd::set1<T>(nx), simd::load<T>(x + k)),
                                   simd::pmul(simd::set1<T>(ny), simd::load<T>(y + k)));
          return simd::pcmp_lt_or_nan(simd::set1<T>(limit), symmetric_ ? simd::pabs(dot) : dot);
        });
      }
    }
    if (inside) {
      moved.setConstant(false);
      return 0;
    }
    int count = 0;
    for (Eigen::Index k = 0; k < p.rows(); ++k) {
      Vec3 q(p(k, 0), p(k, 1), p(k, 2));
      moved(k) = clamp(first + static_cast<int>(k), q);
      if (moved(k)) {
        p.row(k) = q.transpose().array();
        ++count;
      }
    }
    return count;
  }

  /// The derivative of clamp() at offset @p p along @p v: d/dh clamp(p + h v) at h = 0+,
  /// m/s (the Workspace contract, deltaarray/core/workspace_traits.hpp).
  ///
  /// The clamp is a product of a horizontal and a vertical map, and so is its derivative;
  /// on an edge of the prism (a wall face and the floor or ceiling) both parts apply at once.
  /// Horizontally the clamp scales x = p_xy by R / m(x), where m(x) = max_k n_k . x is the
  /// cell's support function (n_k the face normals, R = inradius()). With
  /// a = max_k n_k . v_xy over the faces active at x (those attaining m; two at a vertex):
  /// - inside, m < R: v_xy;
  /// - on the boundary, m = R up to the clamp's relative tolerance 1e-12:
  ///   v_xy - x max(a, 0) / m: inward motion is kept, the outward part is removed along x
  ///   (the clamp's pull direction), which leaves the motion along the active face;
  /// - outside, m > R: (R / m) (v_xy - x a / m), tangent to the active face.
  /// Vertically: v_z between zMin and zMax, min(v_z, 0) on zMax, max(v_z, 0) on zMin, 0
  /// beyond them.
  /// @throws invalid_argument for a non-finite @p p or @p v.
  Vec3 clampVelocity(int /*index*/, const Vec3& p, const Vec3& v) const {
    checkAllFinite(p, "CellPrismWorkspace::clampVelocity", "offset p (m)");
    checkAllFinite(v, "CellPrismWorkspace::clampVelocity", "velocity v (m/s)");
    Vec3 out = v;
    const Vec2 x = p.head<2>(), vxy = v.head<2>();
    const double m = support(x);
    if (m >= reach_ * (1.0 - kEdgeTolerance)) {
      double a = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < kFaces; ++k) {
        if (normals_[k].dot(x) >= m - kEdgeTolerance * reach_)
          a = std::max(a, normals_[k].dot(vxy));
      }
      if (m > reach_ * (1.0 + kEdgeTolerance)) {
        out.head<2>() = (reach_ / m) * (vxy - x * (a / m));
      } else if (a > 0.0) {
        out.head<2>() = vxy - x * (a / m);
      }
    }
    if (p.z() > zMax_ || p.z() < zMin_) {
      out.z() = 0.0;
    } else if (p.z() == zMax_) {
      out.z() = std::min(v.z(), 0.0);
    } else if (p.z() == zMin_) {
      out.z() = std::max(v.z(), 0.0);
    }
    return out;
  }

 private:
  // Relative tolerance of the cell's edge: points within it of the edge are on it.
  static constexpr double kEdgeTolerance = 1e-12;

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
