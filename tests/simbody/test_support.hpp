#pragma once
// Shared helpers of the Simbody adapter tests.

#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/sim.hpp>
#include <deltaarray/simbody/simbody.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <cmath>
#include <functional>
#include <utility>

namespace deltaarray::test {

/// A controller stand-in: any setpoint function over a real grid.
template <typename Grid>
class FakeController {
 public:
  using Fn = std::function<void(double, PointMatrix&, PointMatrix&)>;
  FakeController(Grid grid, Fn fn) : grid_(std::move(grid)), fn_(std::move(fn)) {}
  const Grid& grid() const { return grid_; }
  void setpoints(double t, PointMatrix& P, PointMatrix& V) const { fn_(t, P, V); }

 private:
  Grid grid_;
  Fn fn_;
};

/// The paper's object (Sec. VI): a flat square of about nine cells in area.
template <typename Grid>
ObjectSpec nineCellSquare(const Grid& grid, double mass = 0.1) {
  const double side = std::sqrt(9.0 * grid.cellArea());
  return ObjectSpec::cuboid(side, side, 0.01, mass);
}

/// The default world carrying @p object (faults, offsets and the rest at their defaults).
inline World worldOf(const ObjectSpec& object) {
  World world;
  world.object = object;
  return world;
}

/// Every fingertip still at its cell centre, z = 0: a plate put down on them comes to rest.
template <typename Grid>
FakeController<Grid> stillFingertips(const Grid& grid) {
  return FakeController<Grid>(grid, [=](double, PointMatrix& P, PointMatrix& V) {
    for (int i = 0; i < Grid::kSize; ++i) {
      P.row(i) << grid.center(i).x(), grid.center(i).y(), 0.0;
      V.row(i).setZero();
    }
  });
}

/// Centre of the array's bounds.
template <typename Grid>
Vec2 arrayCentre(const Grid& grid) {
  return grid.bounds().center();
}

}  // namespace deltaarray::test
