#pragma once
/// @file
/// Drawing a rollout over its array on an SvgCanvas (array_figure.hpp): the field the
/// controller ran, the object's footprint at a sample, its path, and marks for goals.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/io/svg.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/object_trajectory.hpp"

namespace deltaarray::io {

/// An arrow at every delta centre along @p field's velocity there, its length @p maxLength
/// (a fraction of the spacing) for speeds of @p fullSpeed m/s and more, shorter below.
/// @throws invalid_argument for a non-positive fullSpeed or maxLength.
template <typename Grid, typename Field>
void drawFieldArrows(SvgCanvas& canvas, const Grid& grid, const Field& field,
                     double fullSpeed = 0.1, double maxLength = 0.4,
                     const std::string& colour = "#9aa5b1") {
  assertGridTopology<Grid>();
  checkPositive(fullSpeed, "drawFieldArrows", "fullSpeed (m/s)");
  checkPositive(maxLength, "drawFieldArrows", "maxLength (spacings)");
  for (int i = 0; i < Grid::kSize; ++i) {
    const Vec2 c = grid.center(i);
    const Vec2 v = field.velocity(i, c);
    if (!(v.norm() > 0.0)) continue;  // no motion (or a non-finite one): no arrow
    const double length = std::min(1.0, v.norm() / fullSpeed) * maxLength * grid.spacing();
    canvas.arrow(c, c + v.normalized() * length, colour, 1.0);
  }
}

/// The footprint of @p object at the pose of @p sample (its x-y position and heading).
inline void drawFootprint(SvgCanvas& canvas, const ObjectSpec& object, const ObjectSample& sample,
                          const std::string& fill, const std::string& stroke, double opacity = 1.0,
                          const std::string& dash = "") {
  canvas.polygon(object.footprintOutline(sample.position.head<2>(), sample.heading()), fill, stroke,
                 1.5, opacity, dash);
}

/// The footprint of @p object at @p pose (centre, m; heading, rad).
inline void drawFootprint(SvgCanvas& canvas, const ObjectSpec& object, const Pose2& pose,
                          const std::string& fill, const std::string& stroke, double opacity = 1.0,
                          const std::string& dash = "") {
  canvas.polygon(object.footprintOutline(pose.position(), pose.yaw), fill, stroke, 1.5, opacity,
                 dash);
}

/// A heading mark: a line of @p length (m) from the centre of @p sample along its body x axis
/// projected on the plane.
inline void drawHeading(SvgCanvas& canvas, const ObjectSample& sample, double length,
                        const std::string& colour, double width = 2.0) {
  const Vec2 c = sample.position.head<2>();
  const double yaw = sample.heading();
  canvas.line(c, c + length * Vec2(std::cos(yaw), std::sin(yaw)), colour, width);
}

/// How far the heading mark of @p object reaches (m): from the centre along body +x to the
/// outline's farthest crossing of that half-axis: half a cuboid's sizeX, a disk's radius, a
/// polygon's edge or vertex there (a star's tip or notch, not its bounding circle); 0 for a
/// polygon whose outline does not cross the half-axis. The replay page (assets/replay/page.js)
/// draws its mark by the same rule.
inline double headingMarkLength(const ObjectSpec& object) {
  if (object.shape != ObjectShape::kPolygon) return 0.5 * object.sizeX;
  const Polygon2& v = object.planarShape->vertices();
  double length = 0.0;
  for (Eigen::Index k = 0; k < v.cols(); ++k) {
    const Vec2 a = v.col(k), b = v.col((k + 1) % v.cols());
    if ((a.y() <= 0.0) == (b.y() <= 0.0)) continue;  // half-open: a vertex on the axis once
    length = std::max(length, a.x() + (b.x() - a.x()) * (0.0 - a.y()) / (b.y() - a.y()));
  }
  return length;
}

/// The footprint of @p object at @p sample's pose with its heading mark (drawFootprint and
/// drawHeading, the mark from the centre to the outline along the body x axis:
/// headingMarkLength()).
inline void drawPose(SvgCanvas& canvas, const ObjectSpec& object, const ObjectSample& sample,
                     const std::string& fill, const std::string& stroke, double opacity = 1.0,
                     const std::string& dash = "") {
  drawFootprint(canvas, object, sample, fill, stroke, opacity, dash);
  drawHeading(canvas, sample, headingMarkLength(object), stroke);
}

/// drawPose() of an object lying level at @p pose (centre, m; heading, rad), e.g. a goal.
inline void drawPose(SvgCanvas& canvas, const ObjectSpec& object, const Pose2& pose,
                     const std::string& fill, const std::string& stroke, double opacity = 1.0,
                     const std::string& dash = "") {
  ObjectSample s;
  s.position << pose.position(), 0.0;
  s.orientation = Eigen::AngleAxisd(pose.yaw, Vec3::UnitZ());
  drawPose(canvas, object, s, fill, stroke, opacity, dash);
}

/// The x-y path of @p trajectory, with a dot on every @p dotEvery-th sample (0: none).
/// @throws invalid_argument for a negative dotEvery.
inline void drawPath(SvgCanvas& canvas, const ObjectTrajectory& trajectory,
                     const std::string& colour = "#111", double width = 1.6, int dotEvery = 0) {
  DELTAARRAY_CHECK(dotEvery >= 0, "drawPath: dotEvery must be >= 0, got " << dotEvery);
  std::vector<Vec2> path;
  for (std::size_t k = 0; k < trajectory.size(); ++k)
    path.push_back(trajectory[k].position.head<2>());
  canvas.polyline(path, colour, width);
  for (std::size_t k = 0; dotEvery > 0 && k < path.size(); k += static_cast<std::size_t>(dotEvery))
    canvas.circle(path[k], 1.1 * width / canvas.scale(), colour);
}

/// A cross of half-size @p halfPx pixels at world point @p p (e.g. a goal).
inline void drawCross(SvgCanvas& canvas, const Vec2& p, const std::string& colour = "#d62728",
                      double halfPx = 7.0, double width = 2.5) {
  const Vec2 d = Vec2(halfPx, halfPx) / canvas.scale();
  canvas.line(p - d, p + d, colour, width);
  canvas.line(p + Vec2(-d.x(), d.y()), p + Vec2(d.x(), -d.y()), colour, width);
}

}  // namespace deltaarray::io
