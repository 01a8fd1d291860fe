#pragma once
/// @file
/// Several parts through one camera (issue 28, item 4): a PartTracker keeps one track per part,
/// each with its shape class and its own PoseEstimator, and associates every frame's detections
/// (sim/camera.hpp MultiPartCamera) with the tracks by shape class and by distance from each
/// track's pose predicted to the frame's capture time, with an optimal gated assignment;
/// countIdentitySwaps scores the association against the camera's ground truth; and
/// MultiPartCameraLoop is CameraLoop (control/camera_loop.hpp) for N parts.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "deltaarray/control/pose_estimator.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/sim/camera.hpp"

namespace deltaarray {

/// What a PartTracker knows of a part before the camera sees it: its shape class (the label
/// the camera's detector gives that shape, PartDetection::shapeClass), its symmetry and where
/// the controller put it.
struct TrackedPart {
  int shapeClass = 0;  ///< the detector's label of the part's shape (>= 0)
  /// The footprint's rotational symmetry (it looks the same after a turn of 2 pi / symmetry:
  /// a square 4, ObjectSpec::symmetryOrder(); 0: continuous, a disk; >= 0). Headings are
  /// compared up to it, since a detector cannot tell the equivalent headings apart.
  int symmetry = 1;
  Pose2 start;  ///< world_T_part at the tracker's start time (x, y, m; heading, rad)
};

/// What a PartTracker compares a detection with.
enum class AssociationReference {
  /// The track's pose predicted by its estimator to the frame's capture time (the tracker's
  /// method).
  kPredicted,
  /// The track's last fused measurement as it was, no prediction: the naive
  /// nearest-to-last-measurement baseline, for comparison only (it swaps identities when two
  /// alike parts pass each other fast or through dropouts; docs/design.md has the measured
  /// counts).
  kLastMeasurement
};

/// Settings of a PartTracker.
struct PartTrackerOptions {
  /// Each track's filter (noise model and maxAge: a track with no detection for longer than
  /// maxAge is lost).
  PoseEstimatorOptions estimator;
  /// The association gate, m (> 0): a detection whose distance from a track (below) is larger
  /// matches no track. The default 2 cm is 40 camera noise deviations and about half the
  /// array's 37.5 mm spacing; the assignment, not the gate, keeps a neighbour's detection
  /// away. Measured on two alike parts passing at 0.5 spacing (docs/design.md): 1 cm lost up
  /// to 4 of 200 tracks at 0.2 m/s and 30 % dropouts, 2 cm none, and neither swapped.
  double gate = 0.02;
  /// How fast the gate widens while a track goes without a detection, m/s (>= 0): a track whose
  /// last detection was captured a time a before the frame gates at gate + gateGrowth a. An
  /// unmodelled change of velocity (a part that starts or stops) of up to gateGrowth is still
  /// caught after a run of dropped frames, where a fixed gate would lose the track for good
  /// (measured with a fixed 1 cm gate: a part accelerating at 0.33 m/s^2 from rest behind three
  /// dropped frames). The default 0.05 m/s widens it by 1.7 mm per frame at 30 Hz.
  double gateGrowth = 0.05;
  /// The length a heading difference counts as, m per rad (>= 0): the distance of a detection
  /// from a track is sqrt(dx^2 + dy^2 + (headingLength e)^2) with e the heading difference up
  /// to the shape's symmetry. The default 0.057 m/rad is the camera's position noise over its
  /// heading noise (0.5 mm / 0.5 degree): both errors count alike, and a turn of 10 degrees
  /// alone reaches half the gate.
  double headingLength = 0.0005 / (0.5 * kPi / 180.0);
  /// What a detection is compared with (kPredicted; kLastMeasurement is the baseline).
  AssociationReference reference = AssociationReference::kPredicted;

  /// @throws invalid_argument for invalid estimator options, a gate that is not finite and
  ///   > 0, or a gateGrowth or headingLength that is not finite and >= 0.
  void validate() const {
    estimator.validate();
    checkPositive(gate, "PartTrackerOptions", "gate (m)");
    checkNonNegative(gateGrowth, "PartTrackerOptions", "gateGrowth (m/s)");
    checkNonNegative(headingLength, "PartTrackerOptions", "headingLength (m/rad)");
  }
};

/// What PartTracker::update did with one frame.
struct FrameAssociation {
  double captureTime = 0.0;  ///< the frame's capture time, s
  std::int64_t frame = 0;    ///< its number
  /// True when the frame was captured before the tracker's start time and not used (frames
  /// in flight when the tracks were started); every track coasts then.
  bool skipped = false;
  /// Per detection, in the frame's order: the track it was fused into, or -1 (unmatched).
  std::vector<int> trackOfDetection;
  /// Per track: the index in the frame of the detection fused into it, or -1 (coasting).
  std::vector<int> detectionOfTrack;
  std::size_t matched = 0;              ///< tracks that took a detection
  std::size_t unmatchedDetections = 0;  ///< detections no track took
  std::size_t coasting = 0;             ///< tracks that took none (predicted on)
};

/// N part tracks fed by one camera's frames (MultiPartCamera): each track has its part's shape
/// class and symmetry and its own PoseEstimator, started at the pose where the controller put
/// the part. Per frame (update) the detections are associated with the tracks:
///
/// - only a detection of a track's shape class may match it;
/// - the distance of detection z from track i is
///   @code
///   d^2 = (z_x - r_x)^2 + (z_y - r_y)^2 + (L symmetricHeadingError(z_yaw - r_yaw, s_i))^2
///   @endcode
///   with r the track's pose predicted to the frame's capture time (its estimate there: the
///   camera's latency and any dropped frames predicted through), L the headingLength and s_i
///   the part's symmetry; its gate is g_i = gate + gateGrowth a_i, a_i the time since the
///   capture of the track's last detection; a pair with d > g_i may not match;
/// - per shape class the assignment minimises the sum of (d / g_i)^2 over the matched pairs
///   plus 1/2 per unmatched track and per unmatched detection (a pair inside the gate is
///   worth matching unless it prevents better pairs), exactly, by the Hungarian method (Kuhn 1955,
///   Munkres 1957; the O(n^3) shortest-augmenting-path form) on the (tracks + detections)-square
///   matrix that adds a "no detection" column per track and a "no track" row per detection.
///   Chosen over an enumeration of permutations: its time is bounded (n^3 for n = tracks +
///   detections of a class, 4096 steps for 8 and 8) whatever the gate lets through, where an
///   enumeration with pruning degrades to 9^8 branches when many pairs are inside the gate.
///   Its workspace is sized at construction for the capacities, so update() never allocates;
/// - ties are broken deterministically: the detections of a class are put in a canonical
///   order first (by x, then y, then heading, then report index), so that the association
///   does not depend on the order the camera reported them in, and among assignments of equal
///   cost the method keeps the one its fixed scan order reaches first (a track halfway between
///   two detections takes the one first in the canonical order).
///
/// A matched track fuses its detection, whose heading is first moved to the equivalent (under
/// the symmetry) nearest the track's: a track of a square keeps a continuous heading. A track
/// without a detection coasts (its estimator predicts on); one that has had none for longer
/// than the estimator's maxAge is lost (lost(), lostReason()) and takes no detection from then
/// on (measured: lost tracks whose gate had widened over two seconds took the other part's
/// detections; docs/design.md): the loop stops with a status, or start() begins anew.
///
/// With AssociationReference::kLastMeasurement, r is the track's last fused measurement
/// instead: the naive baseline, which the tests and docs/design.md compare.
///
/// Frames must come in capture order (one camera's, as deliver() hands them out). Track i
/// follows part i of the list it was started with (countIdentitySwaps relies on it).
class PartTracker {
 public:
  /// An empty tracker that can hold up to @p capacity tracks and @p detectionCapacity
  /// detections per frame (0: as many as tracks; more when the camera may see parts that are
  /// not tracked): start() gives it its tracks.
  /// @throws invalid_argument for invalid @p options or a capacity of 0.
  PartTracker(const PartTrackerOptions& options, std::size_t capacity,
              std::size_t detectionCapacity = 0)
      : options_(options),
        capacity_(capacity),
        detectionCapacity_(detectionCapacity == 0 ? capacity : detectionCapacity) {
    options.validate();
    DELTAARRAY_CHECK(capacity > 0, "PartTracker: capacity must be >= 1 (parts), got 0");
    estimators_.assign(capacity, PoseEstimator(options.estimator));
    parts_.reserve(capacity);
    classes_.reserve(capacity);
    association_.trackOfDetection.reserve(detectionCapacity_);
    association_.detectionOfTrack.reserve(capacity);
    predicted_.resize(capacity);
    gate2_.resize(capacity);
    order_.resize(detectionCapacity_);
    rows_.resize(capacity);
    cols_.resize(detectionCapacity_);
    const std::size_t k = capacity + detectionCapacity_;  // tracks + detections of one class
    cost_.resize(k * k);
    u_.resize(k + 1);
    v_.resize(k + 1);
    minv_.resize(k + 1);
    p_.resize(k + 1);
    way_.resize(k + 1);
    used_.resize(k + 1);
  }

  /// A tracker of @p parts (capacity and detection capacity parts.size()) started at
  /// @p startTime (s).
  /// @throws invalid_argument as the constructor and start().
  PartTracker(const PartTrackerOptions& options, const std::vector<TrackedPart>& parts,
              double startTime)
      : PartTracker(options, parts.empty() ? 1 : parts.size()) {
    start(parts, startTime);
  }

  /// Forgets every track and starts one per part of @p parts[0 .. n) at @p startTime (s), at
  /// the part's start pose (fused as a measurement at startTime: the controller put it there).
  /// Allocation-free.
  /// @throws invalid_argument for no parts, more parts than the capacity, a negative shape
  ///   class or symmetry, a start pose outside the position range or a startTime outside the
  ///   time range (core/ranges.hpp); nothing is changed then.
  void start(const TrackedPart* parts, std::size_t n, double startTime) {
    checkTime(startTime, "PartTracker::start", "startTime (s)");
    DELTAARRAY_CHECK(n >= 1 && n <= capacity_, "PartTracker::start: expected 1 to "
                                                   << capacity_
                                                   << " parts (the tracker's capacity), got " << n);
    for (std::size_t i = 0; i < n; ++i) {
      DELTAARRAY_CHECK(parts[i].shapeClass >= 0, "PartTracker::start: shape class of part "
                                                     << i << " must be >= 0, got "
                                                     << parts[i].shapeClass);
      DELTAARRAY_CHECK(parts[i].symmetry >= 0, "PartTracker::start: symmetry of part "
                                                   << i << " must be >= 0 (0: continuous), got "
                                                   << parts[i].symmetry);
      checkPose(parts[i].start, "PartTracker::start", "start pose");
    }
    parts_.assign(parts, parts + n);
    classes_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (!knownClass(parts[i].shapeClass)) classes_.push_back(parts[i].shapeClass);
    }
    for (std::size_t i = 0; i < n; ++i) {
      estimators_[i].reset(startTime);
      PoseMeasurement fix;
      fix.captureTime = startTime;
      fix.arrivalTime = startTime;
      fix.pose = parts[i].start;
      fix.frame = -1;  // not a camera frame
      estimators_[i].update(fix);
    }
    startTime_ = startTime;
    lastCapture_ = -std::numeric_limits<double>::infinity();
    // Cleared field by field: assigning a new FrameAssociation would drop the reserved storage.
    association_.captureTime = startTime;
    association_.frame = -1;
    association_.skipped = false;
    association_.trackOfDetection.clear();
    association_.detectionOfTrack.assign(n, -1);
    association_.matched = 0;
    association_.unmatchedDetections = 0;
    association_.coasting = n;
  }

  /// start(parts.data(), parts.size(), startTime).
  void start(const std::vector<TrackedPart>& parts, double startTime) {
    start(parts.data(), parts.size(), startTime);
  }

  /// Associates @p frame's detections with the tracks and fuses the matched ones (see the
  /// class); returns what it did (valid until the next update() or start()). A frame
  /// captured before the start time is skipped. Allocation-free.
  /// @throws invalid_argument before start(), for more detections than detectionCapacity(), a frame
  ///   time outside the time range or an arrival before the capture, a frame captured before
  ///   the previous one, a detected pose outside the position range, or a shape class no
  ///   track has; nothing is changed then.
  const FrameAssociation& update(const DetectionFrame& frame) {
    checkFrame(frame);
    const std::size_t nTracks = parts_.size(), nDet = frame.size();
    FrameAssociation& a = association_;
    a.captureTime = frame.captureTime;
    a.frame = frame.frame;
    a.trackOfDetection.assign(nDet, -1);
    a.detectionOfTrack.assign(nTracks, -1);
    lastCapture_ = frame.captureTime;
    a.skipped = frame.captureTime < startTime_;
    if (!a.skipped) {
      for (std::size_t i = 0; i < nTracks; ++i) {
        predicted_[i] = reference(i, frame.captureTime);
        const double age = frame.captureTime - estimators_[i].time();
        const double g = options_.gate + options_.gateGrowth * (age > 0.0 ? age : 0.0);
        gate2_[i] = g * g;
      }
      canonicalOrder(frame);
      for (int c : classes_)
        associateClass(c, frame);
      for (std::size_t i = 0; i < nTracks; ++i) {
        const int j = a.detectionOfTrack[i];
        if (j < 0) continue;
        PoseMeasurement m;
        m.captureTime = frame.captureTime;
        m.arrivalTime = frame.arrivalTime;
        m.frame = frame.frame;
        m.pose = frame[static_cast<std::size_t>(j)].measurement.pose;
        // The equivalent heading nearest the track's: the filter's heading stays continuous.
        const double own = estimators_[i].estimate(frame.captureTime).yaw;
        m.pose.yaw = wrapAngle(own + symmetricHeadingError(m.pose.yaw - own, parts_[i].symmetry));
        estimators_[i].update(m);
      }
    }
    a.matched = 0;
    for (int j : a.detectionOfTrack)
      a.matched += j >= 0 ? 1 : 0;
    a.coasting = nTracks - a.matched;
    a.unmatchedDetections = nDet - a.matched;
    return a;
  }

  /// The number of tracks.
  std::size_t size() const { return parts_.size(); }
  /// The most tracks (and detections per frame) it can hold.
  std::size_t capacity() const { return capacity_; }
  /// The most detections a frame may have.
  std::size_t detectionCapacity() const { return detectionCapacity_; }
  /// Part @p i as it was started. @throws invalid_argument for @p i outside [0, size()).
  const TrackedPart& part(std::size_t i) const {
    checkTrack(i, "PartTracker::part");
    return parts_[i];
  }
  /// Track @p i's filter. @throws invalid_argument for @p i outside [0, size()).
  const PoseEstimator& estimator(std::size_t i) const {
    checkTrack(i, "PartTracker::estimator");
    return estimators_[i];
  }
  /// Track @p i's pose predicted to @p t (s, >= the capture time of its last detection).
  /// @throws invalid_argument for @p i outside [0, size()), and as PoseEstimator::estimate.
  Pose2 estimate(std::size_t i, double t) const { return estimator(i).estimate(t); }
  /// True when track @p i has had no detection for longer than the estimator's maxAge at
  /// @p t (s). @throws invalid_argument for @p i outside [0, size()) or a @p t outside the
  ///   time range.
  bool lost(std::size_t i, double t) const { return estimator(i).lost(t); }
  /// Why the tracking cannot go on at @p t (s): the first track with no detection for longer
  /// than maxAge, or nothing (as CameraLoop::lostReason).
  /// @throws invalid_argument for a @p t outside the time range.
  std::optional<std::string> lostReason(double t) const {
    checkTime(t, "PartTracker::lostReason", "time t (s)");
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      if (!estimators_[i].lost(t)) continue;
      std::ostringstream os;
      os << "part track " << i << " (shape class " << parts_[i].shapeClass
         << ") lost: no detection for " << estimators_[i].age(t) << " s at t = " << t
         << " s (maxAge " << options_.estimator.maxAge << " s)";
      return os.str();
    }
    return std::nullopt;
  }
  /// What the last update() did.
  const FrameAssociation& lastAssociation() const { return association_; }
  const PartTrackerOptions& options() const { return options_; }

 private:
  static constexpr const char* kUpdate = "PartTracker::update";

  bool knownClass(int c) const {
    for (int k : classes_) {
      if (k == c) return true;
    }
    return false;
  }

  void checkTrack(std::size_t i, const char* where) const {
    checkIndex(static_cast<long>(i), static_cast<long>(parts_.size()), where, "track index");
  }

  void checkFrame(const DetectionFrame& f) const {
    DELTAARRAY_CHECK(!parts_.empty(), kUpdate << ": no tracks (call start() first)");
    DELTAARRAY_CHECK(f.size() <= detectionCapacity_,
                     kUpdate << ": expected at most " << detectionCapacity_
                             << " detections per frame (the detection capacity), got " << f.size());
    DELTAARRAY_CHECK(f.size() == 0 || f.detections != nullptr,
                     kUpdate << ": a frame of " << f.size() << " detections without their storage");
    checkTime(f.captureTime, kUpdate, "frame captureTime (s)");
    checkTime(f.arrivalTime, kUpdate, "frame arrivalTime (s)");
    DELTAARRAY_CHECK(f.arrivalTime >= f.captureTime,
                     kUpdate << ": a frame arrives after its capture, got arrivalTime "
                             << f.arrivalTime << " s before captureTime " << f.captureTime << " s");
    DELTAARRAY_CHECK(f.captureTime >= lastCapture_,
                     kUpdate << ": frames must come in capture order, got captureTime "
                             << f.captureTime << " s after " << lastCapture_ << " s");
    for (const PartDetection& d : f) {
      checkPose(d.measurement.pose, kUpdate, "detected pose");
      DELTAARRAY_CHECK(knownClass(d.shapeClass), kUpdate << ": expected a shape class of the "
                                                            "tracked parts, got "
                                                         << d.shapeClass << " (no track has it)");
    }
  }

  Pose2 reference(std::size_t i, double t) const {
    const PoseEstimator& e = estimators_[i];
    if (options_.reference == AssociationReference::kLastMeasurement)
      return e.lastMeasurement().pose;
    return e.estimate(t < e.time() ? e.time() : t);
  }

  // order_[0 .. nDet): the detections by class, x, y, heading, report index.
  void canonicalOrder(const DetectionFrame& f) {
    const std::size_t n = f.size();
    auto before = [&f](std::size_t a, std::size_t b) {
      const PartDetection &da = f[a], &db = f[b];
      if (da.shapeClass != db.shapeClass) return da.shapeClass < db.shapeClass;
      const Pose2 &pa = da.measurement.pose, &pb = db.measurement.pose;
      if (pa.x != pb.x) return pa.x < pb.x;
      if (pa.y != pb.y) return pa.y < pb.y;
      if (pa.yaw != pb.yaw) return pa.yaw < pb.yaw;
      return a < b;
    };
    for (std::size_t i = 0; i < n; ++i) {  // insertion sort: a few detections, no allocation
      std::size_t j = i;
      for (; j > 0 && before(i, order_[j - 1]); --j)
        order_[j] = order_[j - 1];
      order_[j] = i;
    }
  }

  double distance2(std::size_t track, const Pose2& z) const {
    const Pose2& r = predicted_[track];
    const double dx = z.x - r.x, dy = z.y - r.y;
    const double dh =
        options_.headingLength * symmetricHeadingError(z.yaw - r.yaw, parts_[track].symmetry);
    return dx * dx + dy * dy + dh * dh;
  }

  // The gated optimal assignment of class c's detections to its tracks.
  void associateClass(int c, const DetectionFrame& f) {
    std::size_t nt = 0, nd = 0;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      // A lost track takes no detection: its prediction no longer says where its part is, and
      // its widened gate would take whichever alike part came by.
      if (parts_[i].shapeClass == c && !estimators_[i].lost(f.captureTime)) rows_[nt++] = i;
    }
    for (std::size_t k = 0; k < f.size(); ++k) {
      const std::size_t j = order_[k];
      if (f[j].shapeClass == c) cols_[nd++] = j;
    }
    if (nd == 0) return;
    const std::size_t n = nt + nd;
    const double miss = 0.5;
    // Larger than the cost of any assignment without it (at most n misses): never chosen.
    const double forbidden = 4.0 * static_cast<double>(n) + 1.0;
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t k = 0; k < n; ++k) {
        double& e = cost_[r * n + k];
        if (r < nt && k < nd) {
          const std::size_t track = rows_[r];
          const double d2 = distance2(track, f[cols_[k]].measurement.pose);
          e = d2 <= gate2_[track] ? d2 / gate2_[track] : forbidden;
        } else if (r < nt || k < nd) {
          e = miss;  // a track without a detection, or a detection without a track
        } else {
          e = 0.0;  // no track, no detection
        }
      }
    }
    hungarian(n);
    for (std::size_t k = 1; k <= nd; ++k) {  // p_[k]: the row (1-based) of detection column k
      const std::size_t r = static_cast<std::size_t>(p_[k]) - 1;
      if (r >= nt || cost_[r * n + (k - 1)] == forbidden) continue;
      association_.detectionOfTrack[rows_[r]] = static_cast<int>(cols_[k - 1]);
      association_.trackOfDetection[cols_[k - 1]] = static_cast<int>(rows_[r]);
    }
  }

  // The Hungarian method on the n x n matrix cost_ (row-major), shortest augmenting paths with
  // potentials u, v: p_[column] is the row assigned to it (1-based; 0 is the virtual column).
  void hungarian(std::size_t n) {
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j <= n; ++j) {
      u_[j] = 0.0;
      v_[j] = 0.0;
      p_[j] = 0;
      way_[j] = 0;
    }
    for (std::size_t i = 1; i <= n; ++i) {
      p_[0] = static_cast<int>(i);
      std::size_t j0 = 0;
      for (std::size_t j = 0; j <= n; ++j) {
        minv_[j] = inf;
        used_[j] = 0;
      }
      do {
        used_[j0] = 1;
        const auto i0 = static_cast<std::size_t>(p_[j0]);
        double delta = inf;
        std::size_t j1 = 0;
        for (std::size_t j = 1; j <= n; ++j) {
          if (used_[j]) continue;
          const double cur = cost_[(i0 - 1) * n + (j - 1)] - u_[i0] - v_[j];
          if (cur < minv_[j]) {
            minv_[j] = cur;
            way_[j] = static_cast<int>(j0);
          }
          if (minv_[j] < delta) {
            delta = minv_[j];
            j1 = j;
          }
        }
        for (std::size_t j = 0; j <= n; ++j) {
          if (used_[j]) {
            u_[static_cast<std::size_t>(p_[j])] += delta;
            v_[j] -= delta;
          } else {
            minv_[j] -= delta;
          }
        }
        j0 = j1;
      } while (p_[j0] != 0);
      do {
        const auto j1 = static_cast<std::size_t>(way_[j0]);
        p_[j0] = p_[j1];
        j0 = j1;
      } while (j0 != 0);
    }
  }

  PartTrackerOptions options_;
  std::size_t capacity_ = 0;
  std::size_t detectionCapacity_ = 0;
  std::vector<PoseEstimator> estimators_;  // capacity; the first size() are the tracks
  std::vector<TrackedPart> parts_;
  std::vector<int> classes_;  // the distinct shape classes, in the parts' order
  double startTime_ = 0.0;
  double lastCapture_ = -std::numeric_limits<double>::infinity();
  FrameAssociation association_;
  // Workspace, sized at construction.
  std::vector<Pose2> predicted_;
  std::vector<std::size_t> order_, rows_, cols_;
  std::vector<double> gate2_;  // per track, this frame's squared gate
  std::vector<double> cost_, u_, v_, minv_;
  std::vector<int> p_, way_;
  std::vector<char> used_;
};

/// How many tracks of @p association took a detection of another part than their own (track i
/// follows part i: the tracker was started with the parts in the camera's order), by the
/// detections' ground truth (PartDetection::truePart, which only scoring may read). A
/// swapped identity is a failure (issue 28).
/// @throws invalid_argument when @p association is not of @p frame (another frame number or
///   detection count).
inline std::size_t countIdentitySwaps(const FrameAssociation& association,
                                      const DetectionFrame& frame) {
  DELTAARRAY_CHECK(
      association.frame == frame.frame && association.trackOfDetection.size() == frame.size(),
      "countIdentitySwaps: expected the association of frame "
          << frame.frame << " (" << frame.size() << " detections), got one of frame "
          << association.frame << " (" << association.trackOfDetection.size() << " detections)");
  std::size_t swaps = 0;
  for (std::size_t i = 0; i < association.detectionOfTrack.size(); ++i) {
    const int j = association.detectionOfTrack[i];
    if (j >= 0 && frame[static_cast<std::size_t>(j)].truePart != static_cast<int>(i)) ++swaps;
  }
  return swaps;
}

/// A MultiPartCameraLoop's settings: the camera, the tracker and the hold policy.
struct MultiPartCameraLoopOptions {
  CameraOptions camera;
  PartTrackerOptions tracker;
  HoldPolicy hold = HoldPolicy::kUnset;  ///< must be stated when the camera is slower than the tick

  /// @throws invalid_argument for bad camera or tracker options, or a camera slower than
  ///   @p tickLength (s) without a stated hold policy (checkCameraLoop).
  void validate(double tickLength) const {
    camera.validate();
    tracker.validate();
    checkCameraLoop(camera, hold, tickLength);
  }
};

/// CameraLoop for N parts: a MultiPartCamera fed the true poses every tick, its frames
/// associated and fused by a PartTracker, and per part the pose the law acts on under the
/// hold policy. It also counts identity swaps from the camera's ground truth (scoring only:
/// the estimates never use it). Allocation-free per step after construction.
class MultiPartCameraLoop {
 public:
  /// A loop over @p parts (part i is the i-th true pose given to step(); the camera labels it
  /// with its shapeClass) whose tracks start at their start poses at @p startTime (s) and
  /// whose camera draws from @p seed (replacing options.camera.seed).
  /// @throws invalid_argument as MultiPartCameraLoopOptions::validate(@p tickLength),
  ///   PartTracker::start and the MultiPartCamera constructor.
  MultiPartCameraLoop(const MultiPartCameraLoopOptions& options,
                      const std::vector<TrackedPart>& parts, double tickLength, double startTime,
                      std::uint64_t seed)
      : options_(checked(options, tickLength)),
        camera_(withSeed(options.camera, seed), classesOf(parts)),
        tracker_(options.tracker, parts, startTime),
        poses_(parts.size()) {
    if (options_.hold == HoldPolicy::kUnset) options_.hold = HoldPolicy::kPredict;  // fast camera
  }

  /// Feeds the true poses @p truths[0 .. n) at time @p t (s) to the camera, associates and
  /// fuses every frame delivered by then, and returns per part the pose the law acts on, or
  /// nothing for a part whose track is lost (lostReason() says why). The vector is the loop's
  /// own (valid until the next step). Allocation-free.
  /// @throws invalid_argument as MultiPartCamera::observe and deliver, and for a @p t before
  ///   the start time.
  const std::vector<std::optional<Pose2>>& step(double t, const Pose2* truths, std::size_t n) {
    camera_.observe(t, truths, n);
    camera_.deliver(t, [this](const DetectionFrame& f) {
      swaps_ += static_cast<std::int64_t>(countIdentitySwaps(tracker_.update(f), f));
    });
    for (std::size_t i = 0; i < poses_.size(); ++i) {
      if (tracker_.lost(i, t)) {
        poses_[i].reset();
      } else {
        poses_[i] = tracker_.estimator(i).poseFor(t, options_.hold);
      }
    }
    return poses_;
  }
  /// step(t, truths.data(), truths.size()).
  const std::vector<std::optional<Pose2>>& step(double t, const std::vector<Pose2>& truths) {
    return step(t, truths.data(), truths.size());
  }

  /// Why the loop cannot go on at @p t (PartTracker::lostReason), or nothing.
  std::optional<std::string> lostReason(double t) const { return tracker_.lostReason(t); }
  /// Tracks that took another part's detection, summed over every frame so far (scoring).
  std::int64_t identitySwaps() const { return swaps_; }
  const PartTracker& tracker() const { return tracker_; }
  const MultiPartCamera& camera() const { return camera_; }

 private:
  static const MultiPartCameraLoopOptions& checked(const MultiPartCameraLoopOptions& o,
                                                   double tickLength) {
    o.validate(tickLength);
    return o;
  }
  static CameraOptions withSeed(CameraOptions o, std::uint64_t seed) {
    o.seed = seed;
    return o;
  }
  static std::vector<int> classesOf(const std::vector<TrackedPart>& parts) {
    std::vector<int> c;
    for (const TrackedPart& p : parts)
      c.push_back(p.shapeClass);
    return c;
  }

  MultiPartCameraLoopOptions options_;
  MultiPartCamera camera_;
  PartTracker tracker_;
  std::vector<std::optional<Pose2>> poses_;
  std::int64_t swaps_ = 0;
};

}  // namespace deltaarray
