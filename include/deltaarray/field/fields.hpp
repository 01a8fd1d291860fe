#pragma once
/// @file
/// Velocity fields: uniform, radial attractor, per-delta table (paper Sec. IV, VI).

#include <cmath>

#include "deltaarray/core/detail/simd.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// The same velocity everywhere: translation in one direction (paper Sec. IV-A).
class UniformField {
 public:
  /// @param velocity desired object velocity, m/s (finite).
  /// @throws invalid_argument for a non-finite velocity.
  explicit UniformField(const Vec2& velocity = Vec2(0.05, 0.0)) { setVelocity(velocity); }

  /// From a direction angle (rad, from +x) and a speed (m/s, >= 0).
  /// @throws invalid_argument for a non-finite angle or a negative or non-finite speed.
  static UniformField fromAngle(double theta, double speed) {
    checkFinite(theta, "UniformField::fromAngle", "direction theta (rad)");
    checkNonNegative(speed, "UniformField::fromAngle", "speed (m/s)");
    return UniformField(speed * Vec2(std::cos(theta), std::sin(theta)));
  }

  void setVelocity(const Vec2& velocity) {
    DELTAARRAY_CHECK(velocity.allFinite(),
                     "UniformField: velocity must be finite, got (" << velocity.transpose() << ")");
    v_ = velocity;
  }
  const Vec2& velocity() const { return v_; }

  Vec2 velocity(int /*index*/, const Vec2& /*world_p*/) const { return v_; }

  /// Batched velocity() of deltas first .. first + n - 1 (field_traits.hpp).
  /// @throws invalid_argument for blocks of different sizes or a negative @p first.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    checkVelocityBlock(first, world_p.rows(), out.rows(), -1, "UniformField::velocities");
    out.col(0).setConstant(v_.x());
    out.col(1).setConstant(v_.y());
  }

 private:
  Vec2 v_;
};

/// Radial attractor V = -K (p - p_e), K = diag(kx, ky) (paper Sec. VI).
///
/// Drives an object towards the equilibrium point p_e; kx, ky are in 1/s.
class RadialAttractor {
 public:
  /// @param center equilibrium point (x_e, y_e), world frame, m.
  /// @param kx, ky gains, 1/s, > 0.
  /// @throws invalid_argument for a non-finite centre or non-positive gains.
  RadialAttractor(const Vec2& center = Vec2::Zero(), double kx = 2.0, double ky = 2.0) {
    setCenter(center);
    setGains(kx, ky);
  }

  void setCenter(const Vec2& center) {
    DELTAARRAY_CHECK(center.allFinite(),
                     "RadialAttractor: center must be finite, got (" << center.transpose() << ")");
    c_ = center;
  }
  void setGains(double kx, double ky) {
    checkPositive(kx, "RadialAttractor", "gain kx (1/s)");
    checkPositive(ky, "RadialAttractor", "gain ky (1/s)");
    k_ = Vec2(kx, ky);
  }
  const Vec2& center() const { return c_; }
  const Vec2& gains() const { return k_; }

  Vec2 velocity(int /*index*/, const Vec2& p) const { return -k_.cwiseProduct(p - c_); }

  /// Batched velocity() of deltas first .. first + n - 1 (field_traits.hpp): the same bits.
  /// @throws invalid_argument for blocks of different sizes or a negative @p first.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    checkVelocityBlock(first, world_p.rows(), out.rows(), -1, "RadialAttractor::velocities");
    // Both components in one pass (core/detail/simd.hpp), each as velocity() computes it.
    namespace simd = detail::simd;
    const double *const x = world_p.col(0).data(), *const y = world_p.col(1).data();
    double *const vx = out.col(0).data(), *const vy = out.col(1).data();
    const double kx = k_.x(), ky = k_.y(), cx = c_.x(), cy = c_.y();
    simd::forEachLane(static_cast<int>(world_p.rows()), [&](auto lane, int i) {
      using T = decltype(lane);
      simd::store(vx + i,
                  simd::pnegate(simd::pmul(simd::set1<T>(kx),
                                           simd::psub(simd::load<T>(x + i), simd::set1<T>(cx)))));
      simd::store(vy + i,
                  simd::pnegate(simd::pmul(simd::set1<T>(ky),
                                           simd::psub(simd::load<T>(y + i), simd::set1<T>(cy)))));
    });
  }

 private:
  Vec2 c_;
  Vec2 k_;
};

/// A velocity per delta, from two Rows x Cols arrays (Vx, Vy): what the paper's learned
/// inverse models output (Sec. VI-A). Entry (row, col) belongs to delta row * Cols + col.
template <typename Grid>
class GridTableField {
 public:
  static constexpr int kRows = Grid::kRows, kCols = Grid::kCols, kSize = Grid::kSize;
  /// Per-delta velocities, one row per delta (vx, vy), m/s.
  using Table = Eigen::Matrix<double, Eigen::Dynamic, 2>;

  /// A zero field.
  GridTableField() : v_(Table::Zero(kSize, 2)) {}

  /// @param vx, vy Rows x Cols arrays of velocity components, m/s.
  /// @throws invalid_argument for the wrong shape or non-finite entries.
  template <typename DX, typename DY>
  GridTableField(const Eigen::MatrixBase<DX>& vx, const Eigen::MatrixBase<DY>& vy)
      : GridTableField() {
    set(vx, vy);
  }

  /// Samples any other field at the delta centres of @p grid: the table that reproduces it.
  template <typename Field>
  static GridTableField sample(const Grid& grid, const Field& field) {
    assertVelocityField<Field>();
    GridTableField out;
    for (int i = 0; i < kSize; ++i)
      out.v_.row(i) = field.velocity(i, grid.center(i)).transpose();
    checkAllFinite(out.v_, "GridTableField::sample", "sampled field");
    return out;
  }

  /// Replaces the table. @throws invalid_argument for the wrong shape or non-finite entries.
  template <typename DX, typename DY>
  void set(const Eigen::MatrixBase<DX>& vx, const Eigen::MatrixBase<DY>& vy) {
    checkShape(vx, kRows, kCols, "GridTableField::set", "vx");
    checkShape(vy, kRows, kCols, "GridTableField::set", "vy");
    checkAllFinite(vx, "GridTableField::set", "vx");
    checkAllFinite(vy, "GridTableField::set", "vy");
    for (int r = 0; r < kRows; ++r)
      for (int c = 0; c < kCols; ++c)
        v_.row(r * kCols + c) << vx(r, c), vy(r, c);
  }

  /// Sets delta @p index's velocity. @throws invalid_argument for a bad index or value.
  void set(int index, const Vec2& v) {
    checkIndex(index, kSize, "GridTableField::set", "index");
    DELTAARRAY_CHECK(v.allFinite(),
                     "GridTableField::set: velocity must be finite, got (" << v.transpose() << ")");
    v_.row(index) = v.transpose();
  }

  /// Vx or Vy as a Rows x Cols array (@p component 0 or 1).
  Eigen::MatrixXd component(int component) const {
    checkIndex(component, 2, "GridTableField::component", "component");
    Eigen::MatrixXd out(kRows, kCols);
    for (int r = 0; r < kRows; ++r)
      for (int c = 0; c < kCols; ++c)
        out(r, c) = v_(r * kCols + c, component);
    return out;
  }
  const Table& table() const { return v_; }

  Vec2 velocity(int index, const Vec2& /*world_p*/) const {
    DELTAARRAY_ASSERT(index >= 0 && index < kSize);
    return v_.row(index).transpose();
  }

  /// Batched velocity() of deltas first .. first + n - 1 (field_traits.hpp): rows of the table.
  /// @throws invalid_argument for blocks of different sizes or rows outside the array.
  void velocities(int first, const Eigen::Ref<const Eigen::ArrayX2d>& world_p,
                  Eigen::Ref<Eigen::ArrayX2d> out) const {
    checkVelocityBlock(first, world_p.rows(), out.rows(), kSize, "GridTableField::velocities");
    out = v_.middleRows(first, world_p.rows()).array();
  }

 private:
  Table v_;
};

}  // namespace deltaarray
