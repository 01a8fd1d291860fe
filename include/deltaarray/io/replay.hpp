#pragma once
/// @file
/// A rollout's replay: one self-contained HTML page (inline JavaScript and CSS, no network,
/// no other file) that plays the rollout in any browser, also opened from disk (file://).
///
/// The page shows a top view of the array (cells by phase group, raised wall deltas, parked
/// and faulty deltas, the field as arrows that can be hidden, every fingertip coloured by its
/// height and ringed while it touches the object), the object's outline and heading, its path
/// so far, its start and goal poses; a side view along the direction of travel of the
/// fingertips under the object; the time, the rollout's status and its final error. Controls:
/// play/pause, a scrubber, speed 0.25x-4x, a tick back and forward; keys space, left/right,
/// Home/End, f (field), - and + (speed). URL options after '#', joined by '&': `tick=K`
/// (open at tick K), `speed=S`, `play`, `field=0`, `test` (the object filled opaque #ff00ff,
/// for screenshot tests). The page exports `window.replay` (frames, seek(k), state(),
/// objectPixel(k), worldToPixel(x, y), frameTimeMs(), measureFrames(n), ...) and writes its
/// state as JSON into `<pre id="replay-query">` after every drawn frame. docs/design.md,
/// "Replays", describes the page, its size and its measured frame time.
///
/// What goes in is engine-agnostic: a ReplayScene (the array, the task, the outcome) and the
/// record of a rollout (ObjectTrajectory and the FingertipRecord of
/// RolloutRequest::recordFingertips or TranslationOptions::keepRecord); replayScene() builds
/// the scene from a controller. Everything is validated before a file is opened, and the file
/// is written all or nothing (writeTextAtomically).
///
/// Size: positions are stored as integers (fingertips and cells in 0.1 mm, the object in
/// 0.01 mm, its orientation in 1e-6 of a unit quaternion, times in microseconds), fingertips
/// relative to their cell centres and as differences from the previous frame, contacts as one
/// bit per fingertip; an 8x8 array over 400 ticks takes well under 1 MB (tests/io). The data
/// is written by io/json.hpp's JsonWriter (the few non-integer numbers, such as the start and
/// goal poses, with the digits that read back to the same double; strings must be UTF-8 and
/// have '<', '>', '&' escaped).
///
/// Several parts (ReplayPart, the overloads taking a part list): part 0 is drawn as the one
/// object of a one-part page; an overlay script, only on such a page, draws every part's
/// outline, label, goal and planned path in its colour. A one-part page has no byte of it.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/pose_path.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"
#include "deltaarray/grid/grid_traits.hpp"
#include "deltaarray/io/detail/replay_page.hpp"
#include "deltaarray/io/text_file.hpp"
#include "deltaarray/sim/faults.hpp"
#include "deltaarray/sim/fingertip_record.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/object_trajectory.hpp"
#include "deltaarray/sim/rollout.hpp"

namespace deltaarray::io {

/// Everything a replay shows besides the record itself: the array, the task and the outcome.
/// World frame, SI units. Per-delta vectors hold one entry per delta, in the grid's order, or
/// none (nothing of that kind to show). Build one with replayScene() and adjust its fields.
struct ReplayScene {
  std::string title;  ///< first line of the page (and its window title)
  /// Delta (cell) centres, world x-y, m; at least one. Fingertips are drawn over them.
  std::vector<Vec2> centres;
  /// Each delta's cell outline (world x-y, m, at least 3 vertices), or none: no cells drawn.
  std::vector<std::vector<Vec2>> cells;
  double spacing = 0.0;     ///< centre-to-centre distance of neighbouring deltas, m (> 0)
  int phases = 1;           ///< number of phase groups (>= 1)
  std::vector<int> groups;  ///< phase group per delta, in [0, phases) (none: all in group 0)
  /// The field's velocity at each delta's centre, m/s (drawn as arrows): no frame, one frame
  /// (shown throughout), or one frame per sample of the record (a closed loop's field as it
  /// changed; replayFieldArrows() samples one).
  std::vector<std::vector<Vec2>> fieldFrames;
  std::vector<std::uint8_t> walls;   ///< 1 for a raised wall delta (none: no walls)
  std::vector<std::uint8_t> parked;  ///< 1 for a delta the controller parks (its fault mask)
  std::vector<FaultKind> faults;     ///< the scene's faults, unknown to the controller (none)
  ObjectSpec object;                 ///< the carried object's shape and size
  double fingertipRadius = 0.006;    ///< fingertip sphere radius, m (> 0)
  std::optional<Pose2> start;        ///< start pose (unset: the record's first sample)
  std::optional<Pose2> goal;         ///< goal pose (unset: none shown)
  bool goalHeading = true;           ///< false: the goal is a position only (a cross, no outline)
  std::string status = "ok";         ///< how the rollout ended (toString(RolloutStatus))
  std::optional<double> finalError;  ///< final distance to the goal, m (>= 0; unset: unknown)
  std::optional<double> finalHeadingError;  ///< final heading error, rad (unset: unknown)
};

/// The field of @p controller sampled at every delta centre, m/s: one entry of
/// ReplayScene::fieldFrames (for a closed loop, take one after every tick).
template <typename Controller>
std::vector<Vec2> replayFieldArrows(const Controller& controller) {
  using Grid = std::decay_t<decltype(controller.grid())>;
  assertGridTopology<Grid>();
  std::vector<Vec2> v(static_cast<std::size_t>(Grid::kSize));
  for (int i = 0; i < Grid::kSize; ++i)
    v[static_cast<std::size_t>(i)] = controller.field().velocity(i, controller.grid().center(i));
  return v;
}

/// The scene of a rollout driven by @p controller (an ArrayController: its grid's cells,
/// phase groups, walls if its field has them, the deltas its fault mask parks, and its field
/// now as one frame of arrows) carrying @p object, with the scene's faults @p sceneFaults
/// (unknown to the controller; empty: none). Start, goal, status and errors are left for the
/// caller (setReplayOutcome() fills the status and errors).
/// @throws invalid_argument for a fault set of the wrong size.
template <typename Controller>
ReplayScene replayScene(const Controller& controller, const ObjectSpec& object,
                        const FaultSet& sceneFaults = FaultSet()) {
  using Grid = std::decay_t<decltype(controller.grid())>;
  using Field = std::decay_t<decltype(controller.field())>;
  assertGridTopology<Grid>();
  sceneFaults.validate(Grid::kSize, "replayScene");
  const Grid& grid = controller.grid();
  ReplayScene s;
  s.spacing = grid.spacing();
  s.phases = Controller::kPhases;
  s.object = object;
  for (int i = 0; i < Grid::kSize; ++i) {
    s.centres.push_back(grid.center(i));
    const auto poly = grid.cellPolygon(i);
    std::vector<Vec2> cell;
    for (int k = 0; k < Grid::kCellVertices; ++k)
      cell.push_back(poly.col(k));
    s.cells.push_back(std::move(cell));
    s.groups.push_back(controller.group(i));
    if constexpr (has_walls_v<Field>) s.walls.push_back(controller.field().raised(i) ? 1 : 0);
    s.parked.push_back(controller.knownFaulty(i) ? 1 : 0);
    s.faults.push_back(sceneFaults.kind(i));
  }
  s.fieldFrames.push_back(replayFieldArrows(controller));
  return s;
}

/// Sets @p scene's status from @p status and, when it has a goal, its final errors from the
/// last sample of @p trajectory (distance, and the wrapped heading difference when the goal
/// has a heading; no symmetry: set finalHeadingError yourself for a symmetric object).
/// Nothing else changes.
inline void setReplayOutcome(ReplayScene& scene, const std::string& status,
                             const ObjectTrajectory& trajectory) {
  scene.status = status;
  if (scene.goal && !trajectory.empty()) {
    const ObjectSample& last = trajectory.back();
    scene.finalError = (last.position.head<2>() - scene.goal->position()).norm();
    if (scene.goalHeading) scene.finalHeadingError = wrapAngle(last.heading() - scene.goal->yaw);
  }
}

/// Checks @p scene and the record (@p trajectory, @p fingertips) for a replay: at least one
/// delta and per-delta vectors of one entry per delta (or none); finite, bounded numbers
/// everywhere (|coordinate| <= 1000 m); at least two samples (a rollout of at least one
/// tick); unit quaternions; one fingertip frame per sample, at the sample's time, with one
/// row per delta. @param where the caller's name, first in every message.
/// @throws invalid_argument naming @p where, what was expected and what came.
inline void validateReplay(const ReplayScene& scene, const ObjectTrajectory& trajectory,
                           const FingertipRecord& fingertips, const char* where = "validateReplay");

/// The replay's data: the JSON text the page embeds (format "deltaarray-replay", version 2;
/// the encoding is described in the file comment and in assets/replay/page.js).
/// @throws invalid_argument as validateReplay().
inline std::string replayData(const ReplayScene& scene, const ObjectTrajectory& trajectory,
                              const FingertipRecord& fingertips);

/// The whole replay page (HTML with its data, script and style inline).
/// @throws invalid_argument as validateReplay().
inline std::string replayHtml(const ReplayScene& scene, const ObjectTrajectory& trajectory,
                              const FingertipRecord& fingertips);

/// Validates everything, then writes the replay page to @p path all or nothing (a temporary
/// file beside it, renamed): a bad record or path leaves no file behind.
/// @throws invalid_argument as validateReplay() (before any file is opened);
///   std::runtime_error "writeReplay: cannot write PATH: reason" if the file cannot be written.
inline void writeReplay(const std::string& path, const ReplayScene& scene,
                        const ObjectTrajectory& trajectory, const FingertipRecord& fingertips);

/// writeReplay() of a rollout's record (RolloutRequest::recordFingertips must have been set).
inline void writeReplay(const std::string& path, const ReplayScene& scene,
                        const RolloutResult& result) {
  writeReplay(path, scene, result.trajectory, result.fingertips);
}

/// One of several parts on a replay page (replayData(scene, parts, fingertips)): its shape,
/// its record, a label, its goal and its planned path. World frame, SI units.
struct ReplayPart {
  std::string label;            ///< drawn beside the part and in the legend, e.g. "0 star"
  ObjectSpec object;            ///< the part's shape and size (its footprint outline is drawn)
  ObjectTrajectory trajectory;  ///< its record: the same sample times as every other part's
  std::optional<Pose2> goal;    ///< its goal pose, drawn as a faint outline (unset: none)
  std::vector<Vec2> planned;    ///< its planned path, world x-y, m (none: not drawn)
};

/// The polyline of @p path's positions, m: its waypoints' positions (the position moves
/// linearly between waypoints, so this is the path exactly), a waypoint at the position of
/// the one before it (a turn in place) left out. For ReplayPart::planned.
inline std::vector<Vec2> replayPlannedPath(const PosePath& path) {
  std::vector<Vec2> out;
  for (const Pose2& w : path.waypoints())
    if (out.empty() || w.position() != out.back()) out.push_back(w.position());
  return out;
}

/// The parts of a multi-part rollout: part 0 from @p result's trajectory, part k > 0 from
/// otherTrajectories[k - 1], each with @p objects[k], @p labels[k], @p goals[k] and
/// replayPlannedPath(@p paths[k]) (@p goals and @p paths may be empty: none).
/// @throws invalid_argument "replayParts: ..." when the sizes do not match the rollout's parts.
inline std::vector<ReplayPart> replayParts(const RolloutResult& result,
                                           const std::vector<ObjectSpec>& objects,
                                           const std::vector<std::string>& labels,
                                           const std::vector<Pose2>& goals,
                                           const std::vector<PosePath>& paths);

/// Checks a replay of several parts: validateReplay() of @p scene with each part's object and
/// record (part k's messages name "part k"); at least one part, and every part's samples at
/// part 0's times; finite, bounded goals and planned paths. @p scene's object, start and goal
/// are not used: each part brings its own (the page draws part 0 as the one-part page draws its
/// object, with the start outline of its first sample; its goal and the others' as the parts);
/// its status and final errors are the page's (say, the task's status and its worst part's).
/// @throws invalid_argument naming @p where, what was expected and what came.
inline void validateReplay(const ReplayScene& scene, const std::vector<ReplayPart>& parts,
                           const FingertipRecord& fingertips, const char* where = "validateReplay");

/// The data of a replay of several parts: the one-part data of part 0 (its object, its
/// trajectory; no start or goal of the scene) and a "parts" array, per part its label, outline,
/// thickness, goal, planned path and, for parts after the first, its poses.
/// @throws invalid_argument as validateReplay(scene, parts, fingertips).
inline std::string replayData(const ReplayScene& scene, const std::vector<ReplayPart>& parts,
                              const FingertipRecord& fingertips);

/// The page of a replay of several parts: the one-part page with the parts' overlay script
/// (assets/replay/parts.js), which draws every part's outline, label, faint goal and dashed
/// planned path in the part's colour. @throws as validateReplay(scene, parts, fingertips).
inline std::string replayHtml(const ReplayScene& scene, const std::vector<ReplayPart>& parts,
                              const FingertipRecord& fingertips);

/// writeReplay() of several parts: validated first, written all or nothing.
/// @throws invalid_argument as validateReplay(scene, parts, fingertips) (before any file is
///   opened); std::runtime_error "writeReplay: cannot write PATH: reason".
inline void writeReplay(const std::string& path, const ReplayScene& scene,
                        const std::vector<ReplayPart>& parts, const FingertipRecord& fingertips);

}  // namespace deltaarray::io

#include "deltaarray/io/detail/replay_impl.hpp"
