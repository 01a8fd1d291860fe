#pragma once
/// @file
/// Definitions of io/replay.hpp: validation and the data encoding. Not API.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "deltaarray/core/fields.hpp"
#include "deltaarray/io/json.hpp"
#include "deltaarray/io/replay.hpp"

namespace deltaarray::detail {

/// Quantisation steps of the replay data ("units" in the JSON).
inline constexpr double kReplayLengthUnit = 1e-4;  ///< fingertips, cells, centres: 0.1 mm
inline constexpr double kReplayPoseUnit = 1e-5;    ///< the object's position: 0.01 mm
inline constexpr double kReplayQuatUnit = 1e-6;    ///< unit quaternion components
inline constexpr double kReplayTimeUnit = 1e-6;    ///< times: 1 us
inline constexpr double kReplaySpeedUnit = 1e-4;   ///< field velocities: 0.1 mm/s
/// Largest |coordinate| accepted, m: keeps every quantised value well inside 2^53 (exact in
/// a JavaScript number) and rejects a record that blew up while staying finite.
inline constexpr double kReplayMaxCoordinate = 1000.0;

/// round(v / unit) as an integer (v already checked finite and bounded).
inline long long replayQuantise(double v, double unit) {
  return static_cast<long long>(std::llround(v / unit));
}

/// Text for HTML: & < > " escaped.
inline std::string replayHtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

/// One bit per delta as a hexadecimal string: character j holds deltas 4j..4j+3, bit b of its
/// value delta 4j+b (set: @p bit(i)).
template <typename Bit>
std::string replayBits(std::size_t n, Bit&& bit) {
  std::string hex((n + 3) / 4, '0');
  for (std::size_t i = 0; i < n; ++i)
    if (bit(i)) {
      const int v = (hex[i / 4] <= '9' ? hex[i / 4] - '0' : hex[i / 4] - 'a' + 10) |
                    (1 << static_cast<int>(i % 4));
      hex[i / 4] = "0123456789abcdef"[v];
    }
  return hex;
}

inline bool replayBounded(double v) {
  return std::isfinite(v) && std::abs(v) <= kReplayMaxCoordinate;
}

}  // namespace deltaarray::detail

namespace deltaarray::io {

inline void validateReplay(const ReplayScene& scene, const ObjectTrajectory& trajectory,
                           const FingertipRecord& fingertips, const char* where) {
  using deltaarray::detail::replayBounded;
  const std::size_t n = scene.centres.size();
  DELTAARRAY_CHECK(n >= 1, where << ": expected at least one delta (scene.centres), got none");
  auto perDelta = [&](std::size_t size, const char* what) {
    DELTAARRAY_CHECK(size == 0 || size == n, where << ": " << what << " must have one entry per "
                                                   << "delta (" << n << ") or none, got " << size);
  };
  for (std::size_t i = 0; i < n; ++i)
    DELTAARRAY_CHECK(replayBounded(scene.centres[i].x()) && replayBounded(scene.centres[i].y()),
                     where << ": scene.centres[" << i << "] must be finite, within "
                           << deltaarray::detail::kReplayMaxCoordinate << " m, got ("
                           << scene.centres[i].x() << ", " << scene.centres[i].y() << ")");
  perDelta(scene.cells.size(), "scene.cells");
  for (std::size_t i = 0; i < scene.cells.size(); ++i) {
    DELTAARRAY_CHECK(scene.cells[i].size() >= 3, where << ": scene.cells[" << i
                                                       << "] must have at least 3 vertices, got "
                                                       << scene.cells[i].size());
    for (const Vec2& v : scene.cells[i])
      DELTAARRAY_CHECK(replayBounded(v.x()) && replayBounded(v.y()),
                       where << ": scene.cells[" << i << "] must be finite, within "
                             << deltaarray::detail::kReplayMaxCoordinate << " m, got a vertex ("
                             << v.x() << ", " << v.y() << ")");
  }
  DELTAARRAY_CHECK(std::isfinite(scene.spacing) && scene.spacing > 0.0,
                   where << ": scene.spacing (m) must be finite and > 0, got " << scene.spacing);
  DELTAARRAY_CHECK(scene.phases >= 1, where << ": scene.phases must be >= 1, got " << scene.phases);
  perDelta(scene.groups.size(), "scene.groups");
  for (std::size_t i = 0; i < scene.groups.size(); ++i)
    DELTAARRAY_CHECK(scene.groups[i] >= 0 && scene.groups[i] < scene.phases,
                     where << ": scene.groups[" << i << "] must be in [0, " << scene.phases
                           << "), got " << scene.groups[i]);
  perDelta(scene.walls.size(), "scene.walls");
  perDelta(scene.parked.size(), "scene.parked");
  perDelta(scene.faults.size(), "scene.faults");
  for (std::size_t i = 0; i < scene.faults.size(); ++i)
    DELTAARRAY_CHECK(scene.faults[i] == FaultKind::kNone || scene.faults[i] == FaultKind::kDead ||
                         scene.faults[i] == FaultKind::kStuck ||
                         scene.faults[i] == FaultKind::kWeak,
                     where << ": scene.faults[" << i << "] must be a FaultKind, got "
                           << static_cast<int>(scene.faults[i]));
  try {
    scene.object.validate();
  } catch (const invalid_argument& e) {
    DELTAARRAY_CHECK(false, where << ": scene.object: " << e.what());
  }
  DELTAARRAY_CHECK(replayBounded(scene.object.sizeX) && replayBounded(scene.object.sizeY),
                   where << ": scene.object must be at most "
                         << deltaarray::detail::kReplayMaxCoordinate << " m across, got "
                         << scene.object.sizeX << " x " << scene.object.sizeY << " m");
  DELTAARRAY_CHECK(
      std::isfinite(scene.fingertipRadius) && scene.fingertipRadius > 0.0,
      where << ": scene.fingertipRadius (m) must be finite and > 0, got " << scene.fingertipRadius);
  auto checkPose = [&](const std::optional<Pose2>& p, const char* what) {
    DELTAARRAY_CHECK(!p || (replayBounded(p->x) && replayBounded(p->y) && std::isfinite(p->yaw)),
                     where << ": " << what << " must be a finite pose within "
                           << deltaarray::detail::kReplayMaxCoordinate << " m, got (" << p->x
                           << ", " << p->y << ", " << p->yaw << ")");
  };
  checkPose(scene.start, "scene.start");
  checkPose(scene.goal, "scene.goal");
  DELTAARRAY_CHECK(
      !scene.finalError || (std::isfinite(*scene.finalError) && *scene.finalError >= 0),
      where << ": scene.finalError (m) must be finite and >= 0 (or unset), got "
            << *scene.finalError);
  DELTAARRAY_CHECK(!scene.finalHeadingError || std::isfinite(*scene.finalHeadingError),
                   where << ": scene.finalHeadingError (rad) must be finite (or unset), got "
                         << *scene.finalHeadingError);

  const std::size_t frames = trajectory.size();
  DELTAARRAY_CHECK(frames >= 2, where << ": expected a record of at least one tick (2 samples: "
                                      << "the start and a tick), got " << frames << " sample"
                                      << (frames == 1 ? " (zero ticks)" : "s"));
  const std::size_t fieldFrames = scene.fieldFrames.size();
  DELTAARRAY_CHECK(fieldFrames <= 1 || fieldFrames == frames,
                   where << ": scene.fieldFrames must hold no frame, one, or one per sample ("
                         << frames << "), got " << fieldFrames);
  for (std::size_t k = 0; k < fieldFrames; ++k) {
    DELTAARRAY_CHECK(scene.fieldFrames[k].size() == n,
                     where << ": scene.fieldFrames[" << k << "] must have one velocity per delta ("
                           << n << "), got " << scene.fieldFrames[k].size());
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& v = scene.fieldFrames[k][i];
      DELTAARRAY_CHECK(replayBounded(v.x()) && replayBounded(v.y()),
                       where << ": scene.fieldFrames[" << k << "][" << i
                             << "] (m/s) must be finite, got (" << v.x() << ", " << v.y() << ")");
    }
  }
  for (std::size_t k = 0; k < frames; ++k) {
    const ObjectSample& s = trajectory[k];
    DELTAARRAY_CHECK(
        s.allFinite() && replayBounded(s.position.x()) && replayBounded(s.position.y()) &&
            replayBounded(s.position.z()),
        where << ": trajectory sample " << k << " (t = " << s.t << " s) must be finite, within "
              << deltaarray::detail::kReplayMaxCoordinate << " m, got position (" << s.position.x()
              << ", " << s.position.y() << ", " << s.position.z() << ")");
    DELTAARRAY_CHECK(std::abs(s.orientation.norm() - 1.0) <= 1e-6,
                     where << ": trajectory sample " << k << " must have a unit quaternion, got "
                           << "norm " << s.orientation.norm());
    DELTAARRAY_CHECK(k == 0 || s.t > trajectory[k - 1].t,
                     where << ": trajectory times must increase, got " << s.t << " s after "
                           << trajectory[k - 1].t << " s at sample " << k);
  }
  DELTAARRAY_CHECK(
      fingertips.size() == frames,
      where << ": expected one fingertip frame per trajectory sample (" << frames << "), got "
            << fingertips.size()
            << (fingertips.empty() ? " (hint: RolloutRequest::recordFingertips)" : ""));
  for (std::size_t k = 0; k < frames; ++k) {
    const FingertipFrame& f = fingertips[k];
    DELTAARRAY_CHECK(static_cast<std::size_t>(f.positions.rows()) == n && f.positions.cols() == 3 &&
                         static_cast<std::size_t>(f.depths.size()) == n,
                     where << ": fingertip frame " << k << " must have " << n
                           << " fingertips (one per delta: positions " << n << " x 3, depths " << n
                           << "), got positions " << f.positions.rows() << " x "
                           << f.positions.cols() << ", depths " << f.depths.size());
    const double t = trajectory[k].t;
    DELTAARRAY_CHECK(std::abs(f.t - t) <= 1e-9 * std::max(1.0, std::abs(t)),
                     where << ": fingertip frame " << k << " must be at its sample's time " << t
                           << " s, got " << f.t << " s");
    for (Eigen::Index i = 0; i < f.positions.rows(); ++i) {
      for (Eigen::Index c = 0; c < 3; ++c)
        DELTAARRAY_CHECK(replayBounded(f.positions(i, c)),
                         where << ": fingertip " << i << " of frame " << k << " (t = " << t
                               << " s) must be finite, within "
                               << deltaarray::detail::kReplayMaxCoordinate << " m, got ("
                               << f.positions(i, 0) << ", " << f.positions(i, 1) << ", "
                               << f.positions(i, 2) << ")");
      DELTAARRAY_CHECK(std::isfinite(f.depths[i]), where << ": depth of fingertip " << i
                                                         << " of frame " << k
                                                         << " must be finite, got " << f.depths[i]);
    }
    DELTAARRAY_CHECK(f.activation.size() == 0 || static_cast<std::size_t>(f.activation.size()) == n,
                     where << ": fingertip frame " << k
                           << " must have no activation weight or one per delta (" << n << "), got "
                           << f.activation.size());
    for (Eigen::Index i = 0; i < f.activation.size(); ++i)
      DELTAARRAY_CHECK(std::isfinite(f.activation[i]),
                       where << ": activation weight of delta " << i << " of frame " << k
                             << " must be finite, got " << f.activation[i]);
  }
}

// The replay's data is a derived view of the record, not every field: of an ObjectSample the
// time and the pose (t, position, orientation; quantised), of a FingertipFrame the positions,
// contacts (from depths) and footprint activation (the asleep bits; t is checked equal to the
// sample's). Left out on purpose: the object's velocities, acceleration, contact count and
// normal force, the fingertips' forces, normals and contact points (the page does not draw
// them). A field added to either record stops the build here until it is written or named as
// left out, with the format's version raised if the page must read it (core/fields.hpp).
static_assert(fieldsAre<ObjectSample>("t", "position", "orientation", "linearVelocity",
                                      "angularVelocity", "linearAcceleration", "contacts",
                                      "normalForce"),
              "replayData: ObjectSample's fields changed: decide whether the replay shows the new "
              "one, then update this list (io/detail/replay_impl.hpp)");
static_assert(fieldsAre<FingertipFrame>("t", "positions", "forces", "normals", "points", "depths",
                                        "activation"),
              "replayData: FingertipFrame's fields changed: decide whether the replay shows the "
              "new one, then update this list (io/detail/replay_impl.hpp)");

}  // namespace deltaarray::io

namespace deltaarray::detail {

/// "outline": @p object's footprint vertices (body frame, m, counter-clockwise, full precision):
/// ObjectSpec::footprintOutline at the origin, so the replay draws the outline the SVG figures
/// and the footprint queries use (a disk as its 48-gon).
inline void replayOutline(io::JsonWriter& o, const ObjectSpec& object) {
  o.key("outline");
  o.open('[');
  for (const Vec2& v : object.footprintOutline(Vec2::Zero(), 0.0)) {
    o.open('[');
    o.number(v.x());
    o.number(v.y());
    o.close(']');
  }
  o.close(']');
}

/// "pose": per sample of @p trajectory x, y, z (pose units) and qw, qx, qy, qz (quaternion units).
inline void replayPoses(io::JsonWriter& o, const ObjectTrajectory& trajectory) {
  o.key("pose");
  o.open('[');
  for (const ObjectSample& s : trajectory) {
    for (int c = 0; c < 3; ++c)
      o.integer(replayQuantise(s.position[c], kReplayPoseUnit));
    const Eigen::Quaterniond q = s.orientation.normalized();
    o.integer(replayQuantise(q.w(), kReplayQuatUnit));
    o.integer(replayQuantise(q.x(), kReplayQuatUnit));
    o.integer(replayQuantise(q.y(), kReplayQuatUnit));
    o.integer(replayQuantise(q.z(), kReplayQuatUnit));
  }
  o.close(']');
}

/// The replay's data of a validated record, @p more (called with the writer) adding keys
/// before the final '}': nothing for a one-part page, the parts of a multi-part one.
template <typename More>
std::string replayJson(const io::ReplayScene& scene, const ObjectTrajectory& trajectory,
                       const FingertipRecord& fingertips, More&& more) {
  using namespace deltaarray::io;
  using deltaarray::detail::replayQuantise;
  const std::size_t n = scene.centres.size(), frames = trajectory.size();
  // Compact, and '<', '>', '&' escaped in strings: the text sits in the page's script
  // element, which no title may close.
  JsonWriter o("replayData", true);
  o.open('{');
  o.key("format");
  o.string("deltaarray-replay");
  o.key("version");
  o.integer(2);
  o.key("title");
  o.string(scene.title);
  o.key("deltas");
  o.integer(static_cast<long long>(n));
  o.key("frames");
  o.integer(static_cast<long long>(frames));
  o.key("units");
  o.open('{');
  o.key("length");
  o.number(deltaarray::detail::kReplayLengthUnit);
  o.key("pose");
  o.number(deltaarray::detail::kReplayPoseUnit);
  o.key("quaternion");
  o.number(deltaarray::detail::kReplayQuatUnit);
  o.key("time");
  o.number(deltaarray::detail::kReplayTimeUnit);
  o.key("speed");
  o.number(deltaarray::detail::kReplaySpeedUnit);
  o.close('}');
  o.key("spacing");
  o.number(scene.spacing);
  o.key("tipRadius");
  o.number(scene.fingertipRadius);

  // The array: centres (length units), cells as offsets from their centres.
  std::vector<long long> cx(n), cy(n);
  o.key("centres");
  o.open('[');
  for (std::size_t i = 0; i < n; ++i) {
    cx[i] = replayQuantise(scene.centres[i].x(), deltaarray::detail::kReplayLengthUnit);
    cy[i] = replayQuantise(scene.centres[i].y(), deltaarray::detail::kReplayLengthUnit);
    o.integer(cx[i]);
    o.integer(cy[i]);
  }
  o.close(']');
  o.key("cells");
  o.open('[');
  for (const std::vector<Vec2>& cell : scene.cells) {
    o.open('[');
    const std::size_t i = static_cast<std::size_t>(&cell - scene.cells.data());
    for (const Vec2& v : cell) {
      o.integer(replayQuantise(v.x(), deltaarray::detail::kReplayLengthUnit) - cx[i]);
      o.integer(replayQuantise(v.y(), deltaarray::detail::kReplayLengthUnit) - cy[i]);
    }
    o.close(']');
  }
  o.close(']');
  o.key("phases");
  o.integer(scene.phases);
  o.key("groups");
  o.open('[');
  for (int g : scene.groups)
    o.integer(g);
  o.close(']');
  auto indices = [&](const char* key, auto&& pick) {
    o.key(key);
    o.open('[');
    for (std::size_t i = 0; i < n; ++i)
      if (pick(i)) o.integer(static_cast<long long>(i));
    o.close(']');
  };
  indices("walls", [&](std::size_t i) { return !scene.walls.empty() && scene.walls[i] != 0; });
  indices("parked", [&](std::size_t i) { return !scene.parked.empty() && scene.parked[i] != 0; });
  // Every fault kind as sim/faults.hpp's table describes it: the page draws and names a kind
  // from these fields alone, so a new kind needs nothing here nor in the page.
  o.key("faults");
  o.open('[');
  for (const FaultKindInfo& kind : kFaultKinds) {
    o.open('{');
    o.key("name");
    o.string(kind.name);
    o.key("colour");
    o.string(kind.colour);
    o.key("mark");
    o.string(kind.mark);
    o.key("meaning");
    o.string(kind.meaning);
    indices("deltas",
            [&](std::size_t i) { return !scene.faults.empty() && scene.faults[i] == kind.kind; });
    o.close('}');
  }
  o.close(']');

  // The task and the outcome.
  o.key("object");
  o.open('{');
  o.key("shape");
  o.string(scene.object.shape == ObjectShape::kDisk     ? "disk"
           : scene.object.shape == ObjectShape::kCuboid ? "cuboid"
                                                        : "polygon");
  o.key("sizeX");
  o.number(scene.object.sizeX);
  o.key("sizeY");
  o.number(scene.object.sizeY);
  o.key("thickness");
  o.number(scene.object.thickness);
  replayOutline(o, scene.object);  // the page draws every shape from these vertices
  o.close('}');
  auto pose = [&](const char* key, const std::optional<Pose2>& p) {
    o.key(key);
    if (!p) return o.null();
    o.open('[');
    o.number(p->x);
    o.number(p->y);
    o.number(p->yaw);
    o.close(']');
  };
  const ObjectSample& first = trajectory.front();
  pose("start", scene.start ? scene.start : Pose2(first.position.head<2>(), first.heading()));
  pose("goal", scene.goal);
  o.key("goalHeading");
  o.boolean(scene.goalHeading);
  o.key("status");
  o.string(scene.status);
  o.key("finalError");
  o.number(scene.finalError);
  o.key("finalHeadingError");
  o.number(scene.finalHeadingError);

  // The record. Times and the object's pose per sample; times as differences.
  o.key("t");
  o.open('[');
  long long lastT = 0;
  for (const ObjectSample& s : trajectory) {
    const long long q = replayQuantise(s.t, deltaarray::detail::kReplayTimeUnit);
    o.integer(q - lastT);
    lastT = q;
  }
  o.close(']');
  replayPoses(o, trajectory);
  // Fingertips: x, y from the cell centre and z, in length units; each frame as its
  // difference from the previous one (the first from zero), so a still fingertip costs "0".
  o.key("tips");
  o.open('[');
  std::vector<long long> last(3 * n, 0);
  for (const FingertipFrame& f : fingertips) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      const long long q[3] = {
          replayQuantise(f.positions(r, 0), deltaarray::detail::kReplayLengthUnit) - cx[i],
          replayQuantise(f.positions(r, 1), deltaarray::detail::kReplayLengthUnit) - cy[i],
          replayQuantise(f.positions(r, 2), deltaarray::detail::kReplayLengthUnit)};
      for (std::size_t c = 0; c < 3; ++c) {
        o.integer(q[c] - last[3 * i + c]);
        last[3 * i + c] = q[c];
      }
    }
  }
  o.close(']');
  // Contacts: one string of bits (replayBits()) per frame, set: touching (depth > 0).
  o.key("contacts");
  o.open('[');
  for (const FingertipFrame& f : fingertips)
    o.string(deltaarray::detail::replayBits(
        n, [&](std::size_t i) { return f.touching(static_cast<int>(i)); }));
  o.close(']');
  // Deltas parked by footprint activation (FingertipFrame::parked()), bits per frame; no
  // string at all when no frame holds activation weights.
  o.key("asleep");
  o.open('[');
  const bool anyActivation =
      std::any_of(fingertips.begin(), fingertips.end(),
                  [](const FingertipFrame& f) { return f.activation.size() > 0; });
  if (anyActivation)
    for (const FingertipFrame& f : fingertips)
      o.string(deltaarray::detail::replayBits(
          n, [&](std::size_t i) { return f.parked(static_cast<int>(i)); }));
  o.close(']');
  // The field: frames of vx, vy per delta, each the difference from the previous frame.
  o.key("field");
  o.open('[');
  std::vector<long long> lastV(2 * n, 0);
  for (const std::vector<Vec2>& frame : scene.fieldFrames) {
    o.open('[');
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < 2; ++c) {
        const long long q = replayQuantise(frame[i][static_cast<Eigen::Index>(c)],
                                           deltaarray::detail::kReplaySpeedUnit);
        o.integer(q - lastV[2 * i + c]);
        lastV[2 * i + c] = q;
      }
    o.close(']');
  }
  o.close(']');
  more(o);
  o.close('}');
  return std::move(o.str());
}

/// The page around @p data titled @p title, with the parts' overlay script when @p parts.
inline std::string replayPage(const std::string& title, const std::string& data, bool parts) {
  std::string html;
  html.reserve(data.size() + 50000);
  for (const char* piece : kReplayPageBeforeTitle)
    html += piece;
  html += replayHtmlEscape(title.empty() ? "deltaarray replay" : title);
  for (const char* piece : kReplayPageBeforeData)
    html += piece;
  html += data;
  for (const char* piece : kReplayPageAfterData)
    html += piece;
  if (parts)
    for (const char* piece : kReplayPageParts)
      html += piece;
  for (const char* piece : kReplayPageEnd)
    html += piece;
  return html;
}

/// @p scene as the one-part page of @p parts' part 0 shows it: its object, no start (its first
/// sample) and no goal (the overlay draws every part's).
inline io::ReplayScene replayPartScene(const io::ReplayScene& scene, const io::ReplayPart& part) {
  io::ReplayScene s = scene;
  s.object = part.object;
  s.start.reset();
  s.goal.reset();
  return s;
}

}  // namespace deltaarray::detail

namespace deltaarray::io {

inline std::string replayData(const ReplayScene& scene, const ObjectTrajectory& trajectory,
                              const FingertipRecord& fingertips) {
  validateReplay(scene, trajectory, fingertips, "replayData");
  return deltaarray::detail::replayJson(scene, trajectory, fingertips, [](JsonWriter&) {});
}

inline std::string replayHtml(const ReplayScene& scene, const ObjectTrajectory& trajectory,
                              const FingertipRecord& fingertips) {
  return deltaarray::detail::replayPage(scene.title, replayData(scene, trajectory, fingertips),
                                        false);
}

inline void writeReplay(const std::string& path, const ReplayScene& scene,
                        const ObjectTrajectory& trajectory, const FingertipRecord& fingertips) {
  validateReplay(scene, trajectory, fingertips, "writeReplay");
  writeTextAtomically(path, replayHtml(scene, trajectory, fingertips), "writeReplay");
}

}  // namespace deltaarray::io

namespace deltaarray::io {

inline std::vector<ReplayPart> replayParts(const RolloutResult& result,
                                           const std::vector<ObjectSpec>& objects,
                                           const std::vector<std::string>& labels,
                                           const std::vector<Pose2>& goals,
                                           const std::vector<PosePath>& paths) {
  const std::size_t n = 1 + result.otherTrajectories.size();
  auto sized = [&](std::size_t size, const char* what, bool optional) {
    DELTAARRAY_CHECK(size == n || (optional && size == 0), "replayParts: expected one entry of "
                                                               << what << " per part (" << n
                                                               << (optional ? ") or none" : ")")
                                                               << ", got " << size);
  };
  sized(objects.size(), "objects", false);
  sized(labels.size(), "labels", false);
  sized(goals.size(), "goals", true);
  sized(paths.size(), "paths", true);
  std::vector<ReplayPart> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    out[k].label = labels[k];
    out[k].object = objects[k];
    out[k].trajectory = k == 0 ? result.trajectory : result.otherTrajectories[k - 1];
    if (!goals.empty()) out[k].goal = goals[k];
    if (!paths.empty()) out[k].planned = replayPlannedPath(paths[k]);
  }
  return out;
}

inline void validateReplay(const ReplayScene& scene, const std::vector<ReplayPart>& parts,
                           const FingertipRecord& fingertips, const char* where) {
  using deltaarray::detail::kReplayMaxCoordinate;
  using deltaarray::detail::replayBounded;
  DELTAARRAY_CHECK(!parts.empty(), where << ": expected at least one part, got none");
  const ObjectTrajectory& first = parts[0].trajectory;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const ReplayPart& p = parts[k];
    const std::string at = std::string(where) + ": part " + std::to_string(k);
    DELTAARRAY_CHECK(p.trajectory.size() == first.size(),
                     at << " must have as many samples as part 0 (" << first.size() << "), got "
                        << p.trajectory.size());
    // Before the record's checks: a part off part 0's clock is the part's fault, not its
    // fingertip frames'.
    for (std::size_t i = 0; i < first.size(); ++i)
      DELTAARRAY_CHECK(
          std::abs(p.trajectory[i].t - first[i].t) <= 1e-9 * std::max(1.0, std::abs(first[i].t)),
          at << ": sample " << i << " must be at part 0's time " << first[i].t << " s, got "
             << p.trajectory[i].t << " s");
    validateReplay(deltaarray::detail::replayPartScene(scene, p), p.trajectory, fingertips,
                   at.c_str());
    DELTAARRAY_CHECK(
        !p.goal ||
            (replayBounded(p.goal->x) && replayBounded(p.goal->y) && std::isfinite(p.goal->yaw)),
        at << ": goal must be a finite pose within " << kReplayMaxCoordinate << " m, got ("
           << p.goal->x << ", " << p.goal->y << ", " << p.goal->yaw << ")");
    for (std::size_t i = 0; i < p.planned.size(); ++i)
      DELTAARRAY_CHECK(replayBounded(p.planned[i].x()) && replayBounded(p.planned[i].y()),
                       at << ": planned[" << i << "] must be finite, within "
                          << kReplayMaxCoordinate << " m, got (" << p.planned[i].x() << ", "
                          << p.planned[i].y() << ")");
  }
}

inline std::string replayData(const ReplayScene& scene, const std::vector<ReplayPart>& parts,
                              const FingertipRecord& fingertips) {
  validateReplay(scene, parts, fingertips, "replayData");
  using deltaarray::detail::kReplayPoseUnit;
  using deltaarray::detail::replayQuantise;
  // Per part: its label, outline (body frame, m, as "object"'s), thickness, goal, planned path
  // (x, y in pose units) and, after part 0 (the page's "pose"), its poses as "pose" is.
  return deltaarray::detail::replayJson(deltaarray::detail::replayPartScene(scene, parts[0]),
                                        parts[0].trajectory, fingertips, [&](JsonWriter& o) {
                                          o.key("parts");
                                          o.open('[');
                                          for (const ReplayPart& p : parts) {
                                            o.open('{');
                                            o.key("label");
                                            o.string(p.label);
                                            deltaarray::detail::replayOutline(o, p.object);
                                            o.key("thickness");
                                            o.number(p.object.thickness);
                                            o.key("goal");
                                            if (p.goal) {
                                              o.open('[');
                                              o.number(p.goal->x);
                                              o.number(p.goal->y);
                                              o.number(p.goal->yaw);
                                              o.close(']');
                                            } else {
                                              o.null();
                                            }
                                            o.key("planned");
                                            o.open('[');
                                            for (const Vec2& v : p.planned) {
                                              o.integer(replayQuantise(v.x(), kReplayPoseUnit));
                                              o.integer(replayQuantise(v.y(), kReplayPoseUnit));
                                            }
                                            o.close(']');
                                            if (&p != &parts[0])
                                              deltaarray::detail::replayPoses(o, p.trajectory);
                                            o.close('}');
                                          }
                                          o.close(']');
                                        });
}

inline std::string replayHtml(const ReplayScene& scene, const std::vector<ReplayPart>& parts,
                              const FingertipRecord& fingertips) {
  return deltaarray::detail::replayPage(scene.title, replayData(scene, parts, fingertips), true);
}

inline void writeReplay(const std::string& path, const ReplayScene& scene,
                        const std::vector<ReplayPart>& parts, const FingertipRecord& fingertips) {
  validateReplay(scene, parts, fingertips, "writeReplay");
  writeTextAtomically(path, replayHtml(scene, parts, fingertips), "writeReplay");
}

}  // namespace deltaarray::io
